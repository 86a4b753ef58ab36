#include "slagdem/run/summary.hpp"

#include <algorithm>
#include <vector>

#include <nlohmann/json.hpp>

#include "slagdem/io/checkpoint.hpp"
#include "slagdem/parallel/comm.hpp"
#include "slagdem/parallel/domain.hpp"
#include "slagdem/system.hpp"

namespace slagdem {

namespace {

using Json = nlohmann::ordered_json;

// The decomposition's entries (collective): per process the particles and ghosts at the end, the
// seconds spent computing and communicating (waiting included) in the time loop.
void add_parallel(Json& j, const System& s, const Segment& seg) {
  const parallel::Domain* dom = s.domain();
  if (dom == nullptr) return;
  const parallel::Comm& comm = dom->comm();
  const double mine[4] = {static_cast<double>(s.owned_count()), static_cast<double>(dom->ghost_count()),
                          seg.wall_seconds - s.communication_seconds(), s.communication_seconds()};
  const std::vector<double> all = comm.all_gather(mine, 4);
  const std::int64_t migrated = comm.sum(dom->migrated());
  const std::size_t procs = all.size() / 4;
  const auto column = [&](int k) {
    std::vector<double> v(procs);
    for (std::size_t r = 0; r < procs; ++r) v[r] = all[4 * r + static_cast<std::size_t>(k)];
    return v;
  };
  const auto counts = [&](int k) {
    std::vector<std::int64_t> v;
    for (double x : column(k)) v.push_back(static_cast<std::int64_t>(x));
    return v;
  };
  // the largest over the mean (1: balanced)
  const auto imbalance = [&](int k) {
    const std::vector<double> v = column(k);
    double mx = 0.0, sum = 0.0;
    for (double x : v) mx = std::max(mx, x), sum += x;
    return sum > 0.0 ? mx * static_cast<double>(procs) / sum : 1.0;
  };
  j["processes"] = comm.size();
  j["decomposition"] = "azimuthal sectors, balanced by particle count at every neighbour build";
  j["particles_per_process"] = counts(0);
  j["ghosts_per_process"] = counts(1);
  j["compute_seconds_per_process"] = column(2);
  j["communication_seconds_per_process"] = column(3);
  j["imbalance_particles"] = imbalance(0);
  j["imbalance_compute_seconds"] = imbalance(2);
  j["migrations_this_segment"] = migrated;
}

}  // namespace

std::string summary_json(const System& s, const Case& c, const Derived& d, const io::OutputSchedule& sch,
                         const Segment& seg) {
  const Energies e = s.energies();
  const ContactCounts cc = s.total_counts();
  const std::int64_t n = s.total_particles();
  const double rate =
      seg.wall_seconds > 0 ? static_cast<double>(seg.steps) * static_cast<double>(n) / seg.wall_seconds : 0.0;
  Json j;
  j["name"] = c.name;
  j["particles"] = n;
  j["steps"] = s.step_count();
  j["dt"] = c.time.dt;
  j["time"] = s.time();
  // (a run without t* — no swirl body force, as a coupled run's DEM — has null for both)
  j["t_star"] = d.t_star > 0 ? Json(d.t_star) : Json(nullptr);
  j["t_over_tstar"] = d.t_star > 0 ? Json(s.time() / d.t_star) : Json(nullptr);
  j["models"] = {{"normal", c.models.normal},
                 {"tangential", c.models.tangential},
                 {"rolling", c.models.rolling},
                 {"cohesion", c.models.cohesion}};
  j["steps_this_segment"] = seg.steps;
  // a try-out run ended before the end it was asked for (run_step_limit)
  if (seg.shortened_by > 0) j["shortened_by_max_steps"] = seg.shortened_by;
  j["wall_seconds"] = seg.wall_seconds;
  j["particle_steps_per_second"] = rate;
  j["max_kinetic_energy"] = sch.max_kinetic_energy;
  j["max_kinetic_energy_time"] = sch.max_kinetic_energy_time;
  j["final_kinetic_energy"] = e.total();
  j["final_kinetic_energy_translational"] = e.translational;
  j["final_kinetic_energy_rotational"] = e.rotational;
  j["pair_impacts"] = cc.pair_impacts;
  j["wall_impacts"] = cc.wall_impacts;
  j["pair_contacts"] = cc.pair_contacts;
  j["wall_contacts"] = cc.wall_contacts;
  j["neighbor_builds"] = s.neighbor_list().builds;
  j["particle_sorts"] = s.sorts();
  add_parallel(j, s, seg);
  // (a case name that is not UTF-8 is written with replacement characters)
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace slagdem
