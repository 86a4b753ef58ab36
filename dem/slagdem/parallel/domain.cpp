#include "slagdem/parallel/domain.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "slagdem/parallel/particle_record.hpp"

namespace slagdem::parallel {

void merge_saved(NeighborList::Saved& into, const NeighborList::Saved& more, int history_size) {
  if (more.keys.empty()) return;
  const auto h = static_cast<std::size_t>(history_size);
  NeighborList::Saved out;
  out.keys.reserve(into.keys.size() + more.keys.size());
  out.values.reserve(into.values.size() + more.values.size());
  std::size_t a = 0, b = 0;
  while (a < into.keys.size() || b < more.keys.size()) {
    const bool take_a = b == more.keys.size() || (a < into.keys.size() && into.keys[a] <= more.keys[b]);
    if (take_a) {
      if (b < more.keys.size() && more.keys[b] == into.keys[a]) ++b;  // the same contact from both sides
      out.keys.push_back(into.keys[a]);
      out.values.insert(out.values.end(), into.values.begin() + static_cast<std::ptrdiff_t>(a * h),
                        into.values.begin() + static_cast<std::ptrdiff_t>((a + 1) * h));
      ++a;
    } else {
      out.keys.push_back(more.keys[b]);
      out.values.insert(out.values.end(), more.values.begin() + static_cast<std::ptrdiff_t>(b * h),
                        more.values.begin() + static_cast<std::ptrdiff_t>((b + 1) * h));
      ++b;
    }
  }
  into = std::move(out);
}

std::size_t Domain::migrate(Particles& p, std::size_t n_owned, NeighborList::Saved& saved, int history_size) {
  truncate_particles(p, n_owned);
  const int nproc = comm_.size();
  const int me = comm_.rank();
  // the azimuth histogram (and last, the number of particles of all processes)
  std::vector<std::int64_t> hist(rebalance_ ? kHistogramBins + 1 : 1, 0);
  if (rebalance_)
    for (std::size_t i = 0; i < n_owned; ++i) ++hist[static_cast<std::size_t>(Sectors::bin(Sectors::azimuth(p.x_build[i]), kHistogramBins))];
  hist.back() = static_cast<std::int64_t>(n_owned);
  comm_.sum(hist);
  const std::int64_t total = hist.back();
  if (rebalance_) {
    hist.pop_back();
    sectors_ = Sectors::balanced(hist, nproc);
  }
  // where each owned particle goes
  std::vector<int> dest(n_owned);
  std::vector<std::pair<std::int64_t, int>> leaving;  // (id, process), sorted by id below
  std::vector<std::uint32_t> keep;
  keep.reserve(n_owned);
  for (std::size_t i = 0; i < n_owned; ++i) {
    dest[i] = sectors_.owner(p.x_build[i]);
    if (dest[i] == me) keep.push_back(static_cast<std::uint32_t>(i));
    else leaving.emplace_back(p.id[i], dest[i]);
  }
  const auto p_count = static_cast<std::size_t>(nproc);
  std::vector<std::string> send(p_count);
  for (std::size_t i = 0; i < n_owned; ++i)
    if (dest[i] != me) {
      std::string& b = send[static_cast<std::size_t>(dest[i])];
      put<char>(b, 'P');
      pack_particle(p, i, b);
    }
  // the histories of the leaving particles' pairs go with them (to each end's new process once)
  std::sort(leaving.begin(), leaving.end());
  const auto h = static_cast<std::size_t>(history_size);
  auto dest_of = [&](std::int64_t id) {
    const auto it = std::lower_bound(leaving.begin(), leaving.end(), std::make_pair(id, -1));
    return it != leaving.end() && it->first == id ? it->second : -1;
  };
  for (std::size_t k = 0; k < saved.keys.size() && !leaving.empty(); ++k) {
    const std::uint64_t key = saved.keys[k];
    const int da = dest_of(static_cast<std::int64_t>(key >> 32));
    const int db = dest_of(static_cast<std::int64_t>(key & 0xffffffffu));
    auto put_pair = [&](int d) {
      std::string& b = send[static_cast<std::size_t>(d)];
      put<char>(b, 'H');
      put(b, key);
      b.append(reinterpret_cast<const char*>(saved.values.data() + k * h), h * sizeof(double));
    };
    if (da >= 0) put_pair(da);
    if (db >= 0 && db != da) put_pair(db);
  }
  migrated_ += static_cast<std::int64_t>(leaving.size());
  keep_particles(p, keep);
  const std::vector<std::string> recv = comm_.all_to_all(send);
  NeighborList::Saved more;
  std::vector<std::pair<std::uint64_t, std::size_t>> order;  // received histories by key
  std::vector<double> values;
  for (int r = 0; r < nproc; ++r) {
    const std::string& b = recv[static_cast<std::size_t>(r)];
    std::size_t pos = 0;
    while (pos < b.size()) {
      const char tag = get<char>(b, pos);
      if (tag == 'P') {
        unpack_particle(b, pos, p, density_);
      } else if (tag == 'H') {
        const auto key = get<std::uint64_t>(b, pos);
        order.emplace_back(key, values.size());
        const std::size_t at = values.size();
        values.resize(at + h);
        std::memcpy(values.data() + at, b.data() + pos, h * sizeof(double));
        pos += h * sizeof(double);
      } else {
        throw std::logic_error("parallel::Domain::migrate: damaged message");
      }
    }
  }
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && order[k].first == order[k - 1].first) continue;
    more.keys.push_back(order[k].first);
    more.values.insert(more.values.end(), values.begin() + static_cast<std::ptrdiff_t>(order[k].second),
                       values.begin() + static_cast<std::ptrdiff_t>(order[k].second + h));
  }
  merge_saved(saved, more, history_size);
  // every particle is on exactly one process (a check of this bookkeeping, one sum per build)
  if (comm_.sum(static_cast<std::int64_t>(p.size())) != total)
    throw std::logic_error("parallel::Domain::migrate: particles were lost or duplicated between processes");
  return p.size();
}

void Domain::exchange_ghosts(Particles& p, std::size_t n_owned, double skin) {
  truncate_particles(p, n_owned);
  const int nproc = comm_.size();
  const int me = comm_.rank();
  double rmax = 0.0;
  for (std::size_t i = 0; i < n_owned; ++i) rmax = std::max(rmax, p.radius[i]);
  rmax = comm_.max(rmax);
  // particles near the own sector's boundary (or the axis) may be near other sectors
  const double lo = sectors_.lower[static_cast<std::size_t>(me)];
  const double hi = me + 1 < nproc ? sectors_.lower[static_cast<std::size_t>(me) + 1] : sectors_.lower[0] + 2.0 * pi;
  const double ux0 = std::cos(lo), uy0 = std::sin(lo), ux1 = std::cos(hi), uy1 = std::sin(hi);
  std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(nproc));
  for (std::size_t i = 0; i < n_owned; ++i) {
    const Vec3& x = p.x_build[i];
    const double reach = rmax + p.radius[i] + skin;
    // inside the own sector, the distance to every other one is at least the distance to its
    // own boundary rays (or to the axis)
    auto ray = [&](double ux, double uy) {
      const double along = x.x() * ux + x.y() * uy;
      return along <= 0.0 ? std::hypot(x.x(), x.y()) : std::fabs(x.x() * uy - x.y() * ux);
    };
    if (std::min(ray(ux0, uy0), ray(ux1, uy1)) >= reach) continue;
    for (int k = 0; k < nproc; ++k)
      if (k != me && sectors_.distance(x, k) < reach) lists[static_cast<std::size_t>(k)].push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<std::string> send(static_cast<std::size_t>(nproc));
  send_peers_.clear();
  send_index_.clear();
  for (int k = 0; k < nproc; ++k) {
    const auto& l = lists[static_cast<std::size_t>(k)];
    if (l.empty()) continue;
    send_peers_.push_back(k);
    send_index_.push_back(l);
    std::string& b = send[static_cast<std::size_t>(k)];
    for (const std::uint32_t i : l) pack_ghost(p, i, b);
  }
  const std::vector<std::string> recv = comm_.all_to_all(send);
  recv_peers_.clear();
  recv_offset_.clear();
  for (int r = 0; r < nproc; ++r) {
    const std::string& b = recv[static_cast<std::size_t>(r)];
    if (b.empty()) continue;
    recv_peers_.push_back(r);
    recv_offset_.push_back(p.size() - n_owned);
    std::size_t pos = 0;
    while (pos < b.size()) unpack_ghost(b, pos, p, density_);
  }
  recv_offset_.push_back(p.size() - n_owned);
  ghosts_ = p.size() - n_owned;
  send_buf_.resize(send_peers_.size());
  for (std::size_t k = 0; k < send_peers_.size(); ++k) send_buf_[k].resize(9 * send_index_[k].size());
  recv_buf_.resize(recv_peers_.size());
  for (std::size_t k = 0; k < recv_peers_.size(); ++k) recv_buf_[k].resize(9 * (recv_offset_[k + 1] - recv_offset_[k]));
  all_ghosts_ = true;
  send_pick_.clear();
  recv_pick_.clear();
}

void Domain::select_ghosts(const std::vector<std::uint32_t>& needed, std::size_t n_owned) {
  // positions within each recv peer's ghost block, sent to that peer as 4-byte integers
  recv_pick_.assign(recv_peers_.size(), {});
  std::vector<std::string> ask(static_cast<std::size_t>(comm_.size()));
  std::size_t k = 0;
  for (const std::uint32_t g : needed) {
    const std::size_t row = g - n_owned;
    while (k + 1 < recv_offset_.size() && row >= recv_offset_[k + 1]) ++k;
    recv_pick_[k].push_back(static_cast<std::uint32_t>(row - recv_offset_[k]));
  }
  for (std::size_t r = 0; r < recv_peers_.size(); ++r) {
    std::string& b = ask[static_cast<std::size_t>(recv_peers_[r])];
    b.resize(4 * recv_pick_[r].size());
    if (!recv_pick_[r].empty()) std::memcpy(b.data(), recv_pick_[r].data(), b.size());
  }
  const std::vector<std::string> asked = comm_.all_to_all(ask);
  send_pick_.assign(send_peers_.size(), {});
  for (std::size_t r = 0; r < send_peers_.size(); ++r) {
    const std::string& b = asked[static_cast<std::size_t>(send_peers_[r])];
    send_pick_[r].resize(b.size() / 4);
    if (!b.empty()) std::memcpy(send_pick_[r].data(), b.data(), b.size());
    for (const std::uint32_t m : send_pick_[r])
      if (m >= send_index_[r].size()) throw std::logic_error("select_ghosts: a process asked for a ghost it was not sent");
    send_buf_[r].resize(9 * send_pick_[r].size());
  }
  for (std::size_t r = 0; r < recv_peers_.size(); ++r) recv_buf_[r].resize(9 * recv_pick_[r].size());
  all_ghosts_ = false;
}

void Domain::start_ghost_update(const Particles& p, std::size_t) {
  for (std::size_t k = 0; k < send_peers_.size(); ++k) {
    double* b = send_buf_[k].data();
    const std::vector<std::uint32_t>& idx = send_index_[k];
    const std::size_t count = all_ghosts_ ? idx.size() : send_pick_[k].size();
    for (std::size_t m = 0; m < count; ++m) {
      const std::uint32_t i = all_ghosts_ ? idx[m] : idx[send_pick_[k][m]];
      for (int d = 0; d < 3; ++d) b[d] = p.x[i][d];
      for (int d = 0; d < 3; ++d) b[3 + d] = p.v[i][d];
      for (int d = 0; d < 3; ++d) b[6 + d] = p.omega[i][d];
      b += 9;
    }
  }
  comm_.start_exchange(send_peers_, send_buf_, recv_peers_, recv_buf_);
}

void Domain::finish_ghost_update(Particles& p, std::size_t n_owned) {
  comm_.finish_exchange();
  for (std::size_t k = 0; k < recv_peers_.size(); ++k) {
    const double* b = recv_buf_[k].data();
    const std::size_t first = n_owned + recv_offset_[k];
    const std::size_t count = all_ghosts_ ? recv_offset_[k + 1] - recv_offset_[k] : recv_pick_[k].size();
    for (std::size_t m = 0; m < count; ++m) {
      const std::size_t g = first + (all_ghosts_ ? m : recv_pick_[k][m]);
      p.x[g] = Vec3(b[0], b[1], b[2]);
      p.v[g] = Vec3(b[3], b[4], b[5]);
      p.omega[g] = Vec3(b[6], b[7], b[8]);
      p.f[g].setZero();
      p.torque[g].setZero();
      b += 9;
    }
  }
}

}  // namespace slagdem::parallel
