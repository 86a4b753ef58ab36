#include "slagdem/run/gather.hpp"

#include <algorithm>
#include <cstring>

#include "slagdem/parallel/domain.hpp"
#include "slagdem/parallel/particle_record.hpp"

namespace slagdem::parallel {

std::unique_ptr<System> gather_system(const System& s, NeighborList::Saved* pair_histories) {
  const bool with_history = pair_histories != nullptr;
  const Domain* d = s.domain();
  if (d == nullptr) return nullptr;
  const Comm& comm = d->comm();
  const Particles& p = s.particles();
  std::string mine;
  put<std::uint64_t>(mine, s.owned_count());
  for (std::size_t i = 0; i < s.owned_count(); ++i) pack_particle(p, i, mine);
  const std::vector<std::string> parts = comm.gather(mine);
  std::string impacts(reinterpret_cast<const char*>(s.impacts().data()), s.impacts().size() * sizeof(WallImpact));
  const std::vector<std::string> impact_parts = comm.gather(impacts);
  std::vector<std::string> history_parts;
  const int h = s.history_size();
  if (with_history) {
    const NeighborList::Saved saved = s.neighbor_list().save_history(p);
    std::string b;
    put<std::uint64_t>(b, saved.keys.size());
    b.append(reinterpret_cast<const char*>(saved.keys.data()), saved.keys.size() * sizeof(std::uint64_t));
    b.append(reinterpret_cast<const char*>(saved.values.data()), saved.values.size() * sizeof(double));
    history_parts = comm.gather(b);
  }
  const ContactCounts totals = s.total_counts();
  if (!comm.root()) return nullptr;

  const Case& c = s.config();
  std::vector<double> density;
  for (const Material& m : c.materials) density.push_back(m.density);
  Particles all;
  all.n_walls = p.n_walls;
  std::size_t total = 0;
  for (const std::string& b : parts) {
    std::size_t pos = 0;
    total += get<std::uint64_t>(b, pos);
  }
  reserve_particles(all, total);
  for (const std::string& b : parts) {
    std::size_t pos = sizeof(std::uint64_t);
    while (pos < b.size()) unpack_particle(b, pos, all, density);
  }
  auto image = std::make_unique<System>(c);
  image->set_particles(std::move(all));
  if (with_history) {
    NeighborList::Saved& saved = *pair_histories;
    saved = {};
    for (const std::string& b : history_parts) {
      std::size_t pos = 0;
      const auto n = get<std::uint64_t>(b, pos);
      NeighborList::Saved one;
      one.keys.resize(n);
      one.values.resize(n * static_cast<std::size_t>(h));
      std::memcpy(one.keys.data(), b.data() + pos, n * sizeof(std::uint64_t));
      pos += n * sizeof(std::uint64_t);
      std::memcpy(one.values.data(), b.data() + pos, one.values.size() * sizeof(double));
      merge_saved(saved, one, h);
    }
  }
  // the record of the whole run: this process's clock and counters, the totals of the counts, every
  // process's impacts in the order they happened (by step, then particle id)
  RunRecord rec = s.record();
  rec.counts = totals;
  rec.impacts.clear();
  for (const std::string& b : impact_parts) {
    const std::size_t n = b.size() / sizeof(WallImpact);
    const std::size_t at = rec.impacts.size();
    rec.impacts.resize(at + n);
    std::memcpy(static_cast<void*>(rec.impacts.data() + at), b.data(), n * sizeof(WallImpact));
  }
  std::stable_sort(rec.impacts.begin(), rec.impacts.end(), [](const WallImpact& a, const WallImpact& b) {
    return a.step != b.step ? a.step < b.step : a.id < b.id;
  });
  image->restore(std::move(rec));
  return image;
}

}  // namespace slagdem::parallel
