// Micro-benchmarks of the DEM core on the study's reference setup (the study's Section 3): 60,500 particles of
// 100 um inserted at rest in R_ins = 5 mm, z in [0, 0.01] m periodic, cylinder radius 0.02 m,
// NSP-NSW coefficients, models hertz/history/cdt/sjkr, swirl body force, dt = 1e-8 s.
//
//   ForceCompute/inserted     forces of the freshly inserted state (touching at most: no contacts)
//   ForceCompute/compressed   the same positions pulled 2 % towards the centre (many contacts)
//   NeighborRebuild/nosort    a neighbour-list rebuild (binning + list + history carry-over)
//   NeighborRebuild/sort      the same with the particle re-sort by cell
//   Step/compressed           one full time step (half kick, drift, rebuild check, forces, half kick)
//   ContactKernel             the inlined contact model on 4096 pre-built pair contacts
// Counters: particles, listed pairs, contacts, and particle-steps per second where it applies.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/contact/model.hpp"
#include "slagdem/insertion.hpp"
#include "slagdem/system.hpp"

namespace {

using namespace slagdem;

Case reference_case(int sort_every = 20) {
  Case c;
  c.name = "bench-nsp-nsw";
  c.domain.cylinder_radius = 0.02;
  c.domain.z_min = 0.0;
  c.domain.z_max = 0.01;
  c.domain.z_boundary = ZBoundary::periodic;
  c.materials = {Material{"particle", 1100.0, 3.0e9, 0.37}, Material{"wall", 1100.0, 3.0e9, 0.37}};
  c.interactions = {Interaction{"particle", "particle", 0.9, 0.3, 0.0, 1.0e5},
                    Interaction{"particle", "wall", 0.9, 0.3, 0.3, 1.0e5}};
  c.wall_material = "wall";
  c.models = Models{"hertz", "history", "cdt", "sjkr"};
  c.particles.count = 60500;
  c.particles.radius = 1.0e-4;
  c.particles.material = "particle";
  c.particles.insertion.type = InsertionType::random_cylinder;
  c.particles.insertion.radius = 0.005;
  c.particles.insertion.seed = 1;
  c.body_force = BodyForce{BodyForceType::swirl, 200.0, 2.29, 0.019};
  c.time.dt = 1.0e-8;
  c.time.steps = 1;
  c.neighbor.skin = 5.0e-5;
  c.neighbor.sort_every = sort_every;
  return c;
}

// The inserted state, made once per process (the insertion takes a few seconds).
const Particles& inserted() {
  static const Particles p = insert_random_cylinder(reference_case());
  return p;
}

Particles compressed() {
  Particles p = inserted();
  // pull every centre 2 % towards the axis and the mid-plane: neighbours closer than 2R / 0.98 touch
  for (Vec3& x : p.x) {
    x.x() *= 0.98;
    x.y() *= 0.98;
    x.z() = 0.005 + 0.98 * (x.z() - 0.005);
  }
  return p;
}

void add_counters(benchmark::State& st, const System& s) {
  st.counters["particles"] = static_cast<double>(s.particles().size());
  st.counters["listed_pairs"] = static_cast<double>(s.neighbor_list().pair_count());
  st.counters["contacts"] = static_cast<double>(s.counts().pair_contacts + s.counts().wall_contacts);
}

void BM_ForceCompute(benchmark::State& st) {
  System s(reference_case());
  s.set_particles(st.range(0) == 0 ? inserted() : compressed());
  s.setup();
  for (auto _ : st) {
    s.compute_forces();
    benchmark::DoNotOptimize(s.particles().f.data());
    benchmark::ClobberMemory();
  }
  add_counters(st, s);
  st.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(s.particles().size()), benchmark::Counter::kIsIterationInvariantRate);
  st.SetLabel(st.range(0) == 0 ? "inserted" : "compressed");
}
BENCHMARK(BM_ForceCompute)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_NeighborRebuild(benchmark::State& st) {
  const bool sort = st.range(0) != 0;
  System s(reference_case(sort ? 1 : 0));
  s.set_particles(compressed());
  s.setup();
  s.step();  // some history to carry over
  for (auto _ : st) {
    s.rebuild(sort);
    benchmark::DoNotOptimize(s.neighbor_list().neighbors.data());
    benchmark::ClobberMemory();
  }
  add_counters(st, s);
  st.SetLabel(sort ? "sort" : "nosort");
}
BENCHMARK(BM_NeighborRebuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_Step(benchmark::State& st) {
  System s(reference_case());
  s.set_particles(compressed());
  s.setup();
  for (auto _ : st) {
    s.step();
    benchmark::ClobberMemory();
  }
  add_counters(st, s);
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(s.particles().size()), benchmark::Counter::kIsIterationInvariantRate);
  st.SetLabel("compressed");
}
BENCHMARK(BM_Step)->Unit(benchmark::kMillisecond);

// The contact model alone (hertz/history/cdt/sjkr, as the reference case), on random pair contacts.
void BM_ContactKernel(benchmark::State& st) {
  using M = contact::Model<contact::Hertz, contact::TangentialHistory, contact::RollingCdt, contact::CohesionSjkr>;
  const Case c = reference_case();
  const contact::PairCoeffs pc = contact::make_pair_coeffs(c.materials[0], c.materials[0], c.interactions[0]);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 1e-4, m = 1100.0 * 4.0 / 3.0 * pi * r * r * r;
  std::vector<contact::Contact> cs(4096);
  for (contact::Contact& k : cs) {
    k.n = Vec3(u(rng), u(rng), u(rng)).normalized();
    k.delta = 1e-6 * (1.5 + u(rng));
    k.dist = 2 * r - k.delta;
    k.ri = k.rj = r;
    k.reff = 0.5 * r;
    k.meff = 0.5 * m;
    k.cri = k.crj = r - 0.5 * k.delta;
    k.inv_inertia_i = k.inv_inertia_j = 1.0 / (0.4 * m * r * r);
    k.vr = Vec3(u(rng), u(rng), u(rng));
    k.wi = 1000.0 * Vec3(u(rng), u(rng), u(rng));
    k.wj = 1000.0 * Vec3(u(rng), u(rng), u(rng));
  }
  std::vector<double> hist(cs.size() * M::history_size, 0.0);
  for (auto _ : st) {
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const contact::ContactResult res = M::evaluate(pc, cs[i], &hist[i * M::history_size], 1e-8);
      sum += res.f_i + res.torque_i;
    }
    benchmark::DoNotOptimize(sum);
  }
  st.counters["contacts_per_s"] =
      benchmark::Counter(static_cast<double>(cs.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ContactKernel);

}  // namespace

BENCHMARK_MAIN();
