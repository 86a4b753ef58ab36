// The neighbour list against a literal all-pairs O(n^2) search (periodic minimum image in z):
// static random configurations (dense, dilute, polydisperse, across the periodic boundary with the
// one-layer and three-layer grids, near the cylinder wall, with plane z walls), the list kept over a
// run with many rebuilds and particle re-sorts, and contact history carried through a rebuild.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "slagdem/insertion.hpp"
#include "slagdem/system.hpp"
#include "test_support.hpp"

namespace slagdem {
namespace {

using namespace slagdem::test;
using PairSet = std::set<std::pair<std::int64_t, std::int64_t>>;

// Builds the list for `bodies` (overlaps allowed: no forces are computed) and checks it against
// the all-pairs search with cut-off r_i + r_j + skin, and the wall candidate lists against a direct test.
void check_static(const Case& c, const std::vector<Body>& bodies, const char* what) {
  System s(c);
  s.set_particles(make_particles(bodies, walls_of(c)));
  s.rebuild(false);
  const Particles& p = s.particles();
  const double skin = c.neighbor.skin;
  std::size_t dup = 0;
  const PairSet got = list_pairs(s, &dup);
  const PairSet want = all_pairs_within(p.x_build, p, c, skin);
  EXPECT_EQ(dup, 0u) << what;
  EXPECT_EQ(got.size(), want.size()) << what;
  EXPECT_TRUE(got == want) << what;
  // every pair stored once, under the particle of the lower id
  const NeighborList& nl = s.neighbor_list();
  for (std::size_t i = 0; i + 1 < nl.offsets.size(); ++i)
    for (std::uint32_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) EXPECT_LT(p.id[i], p.id[nl.neighbors[k]]);
  // contacting pairs are a subset
  const PairSet contacts = all_pairs_within(p.x, p, c, 0.0);
  for (const auto& q : contacts) EXPECT_TRUE(got.count(q)) << what;
  // wall candidates: every particle whose surface is within the skin of the wall
  std::set<std::uint32_t> cyl, zlo, zhi;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::hypot(p.x[i].x(), p.x[i].y()) > c.domain.cylinder_radius - p.radius[i] - skin) cyl.insert(i);
    if (c.domain.z_boundary == ZBoundary::walls) {
      if (p.x[i].z() - c.domain.z_min < p.radius[i] + skin) zlo.insert(i);
      if (c.domain.z_max - p.x[i].z() < p.radius[i] + skin) zhi.insert(i);
    }
  }
  EXPECT_TRUE(std::set<std::uint32_t>(s.wall_candidates(kCylinder).begin(), s.wall_candidates(kCylinder).end()) == cyl) << what;
  EXPECT_TRUE(std::set<std::uint32_t>(s.wall_candidates(kZMin).begin(), s.wall_candidates(kZMin).end()) == zlo) << what;
  EXPECT_TRUE(std::set<std::uint32_t>(s.wall_candidates(kZMax).begin(), s.wall_candidates(kZMax).end()) == zhi) << what;
  std::printf("  %-46s n = %5zu: %6zu listed pairs (%zu in contact), %zu wall candidates, grid %dx%dx%d\n", what,
              p.size(), got.size(), contacts.size(), cyl.size(), nl.grid.nx, nl.grid.ny, nl.grid.nz);
  // a non-trivial configuration
  EXPECT_GT(want.size(), 0u) << what;
}

std::vector<Body> uniform_bodies(std::mt19937_64& rng, std::size_t n, double rc, double z0, double z1, double rmin,
                                 double rmax) {
  std::uniform_real_distribution<double> ur(rmin, rmax);
  std::vector<Body> b(n);
  for (Body& q : b) {
    q.r = ur(rng);
    q.x = random_in_cylinder(rng, rc - q.r, z0, z1);
  }
  return b;
}

TEST(NeighborList, DenseAndDiluteRandomConfigurations) {
  std::mt19937_64 rng(1);
  {
    Case c = make_case(Coeffs{}, Coeffs{});
    c.domain.cylinder_radius = 0.0015;
    check_static(c, uniform_bodies(rng, 3000, 0.0015, 0.0, 0.001, 1e-4, 1e-4), "dense, monodisperse, periodic");
    check_static(c, uniform_bodies(rng, 3000, 0.0015, 0.0, 0.001, 0.5e-4, 1.5e-4), "dense, polydisperse, periodic");
  }
  {
    Case c = make_case(Coeffs{}, Coeffs{});
    check_static(c, uniform_bodies(rng, 2000, 0.02, 0.0, 0.001, 1e-4, 1e-4), "dilute, whole cylinder");
  }
  {
    Case c = make_case(Coeffs{}, Coeffs{});
    c.neighbor.skin = 2e-4;  // a large skin: more cells' worth of reach
    c.domain.cylinder_radius = 0.003;
    check_static(c, uniform_bodies(rng, 2000, 0.003, 0.0, 0.001, 0.3e-4, 1.2e-4), "large skin, polydisperse");
  }
}

// The cells' two groupings (CellGrid: by cell where the cells are few, by bucket otherwise) give the
// same list, pair for pair in the same order (the order the forces are summed in), on dense,
// dilute, polydisperse, periodic and walled configurations; and a grid of many more cells than
// particles falls back to the buckets.
TEST(NeighborList, DenseCellsAndBucketsGiveTheSameList) {
  std::mt19937_64 rng(9);
  struct Config {
    double radius, rmin, rmax, skin;
    std::size_t n;
    ZBoundary z;
  };
  for (const Config& k : {Config{0.0015, 1e-4, 1e-4, 5e-5, 3000, ZBoundary::periodic},
                          Config{0.0015, 0.5e-4, 1.5e-4, 5e-5, 3000, ZBoundary::walls},
                          Config{0.02, 1e-4, 1e-4, 5e-5, 2000, ZBoundary::periodic},
                          Config{0.003, 0.3e-4, 1.2e-4, 2e-4, 2000, ZBoundary::periodic}}) {
    Case c = make_case(Coeffs{}, Coeffs{});
    c.domain.cylinder_radius = k.radius;
    c.domain.z_boundary = k.z;
    c.neighbor.skin = k.skin;
    const std::vector<Body> b = uniform_bodies(rng, k.n, k.radius, 0.0, 0.001, k.rmin, k.rmax);
    const Particles p = make_particles(b, walls_of(c));
    const Geometry g = Geometry::of(c.domain);
    NeighborList dense, buckets;
    dense.build(p, p.x, g, k.skin, 4, NeighborList::Saved{}, p.size(), true);
    buckets.build(p, p.x, g, k.skin, 4, NeighborList::Saved{}, p.size(), false);
    ASSERT_TRUE(dense.grid.dense());
    ASSERT_FALSE(buckets.grid.dense());
    EXPECT_GT(dense.pair_count(), 50u);
    EXPECT_EQ(dense.offsets, buckets.offsets);
    EXPECT_EQ(dense.neighbors, buckets.neighbors);
    EXPECT_EQ(dense.heads, buckets.heads);
    EXPECT_EQ(dense.grid.by_cell(), buckets.grid.by_cell());
  }
  Case c = make_case(Coeffs{}, Coeffs{});
  c.domain.cylinder_radius = 0.1;  // 800 x 800 x 4 cells for 500 particles
  const std::vector<Body> b = uniform_bodies(rng, 500, 0.1, 0.0, 0.001, 1e-4, 1e-4);
  const Particles p = make_particles(b, walls_of(c));
  NeighborList nl;
  nl.build(p, p.x, Geometry::of(c.domain), c.neighbor.skin, 4, NeighborList::Saved{}, p.size(), true);
  EXPECT_FALSE(nl.grid.dense());
}

TEST(NeighborList, AcrossThePeriodicBoundary) {
  std::mt19937_64 rng(2);
  // heights giving a grid of 4 layers, exactly 3 layers, and fewer than 3 (one layer + minimum image)
  for (const double lz : {0.001, 0.00075, 0.0005}) {
    Case c = make_case(Coeffs{}, Coeffs{});
    c.domain.cylinder_radius = 0.002;
    c.domain.z_max = lz;
    // particles only in the bottom and top 0.15 mm: most pairs are across the boundary
    std::vector<Body> b = uniform_bodies(rng, 800, 0.002, 0.0, 1.5e-4, 1e-4, 1e-4);
    const std::vector<Body> top = uniform_bodies(rng, 800, 0.002, lz - 1.5e-4, lz, 1e-4, 1e-4);
    b.insert(b.end(), top.begin(), top.end());
    const std::string what = "periodic boundary, lz = " + std::to_string(lz);
    check_static(c, b, what.c_str());
    // the same with a particle exactly on z_min and one just below z_max
    b[0].x.z() = 0.0;
    b[1].x = b[0].x + Vec3(0.0, 0.0, lz - 1.9e-4);
    b[1].x.z() = std::nextafter(lz, 0.0);
    check_static(c, b, (what + ", on the boundary").c_str());
  }
}

TEST(NeighborList, NearTheWallAndWithPlaneWalls) {
  std::mt19937_64 rng(3);
  {
    Case c = make_case(Coeffs{}, Coeffs{});
    c.domain.cylinder_radius = 0.005;
    std::vector<Body> b;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 2000; ++k) {
      Body q;
      q.r = 0.7e-4 + 0.6e-4 * u(rng);
      const double rho = 0.005 - q.r - 3e-4 * u(rng), th = 2 * pi * u(rng);
      q.x = Vec3(rho * std::cos(th), rho * std::sin(th), 0.001 * u(rng));
      b.push_back(q);
    }
    check_static(c, b, "annulus at the cylinder wall");
  }
  {
    Case c = make_case(Coeffs{}, Coeffs{});
    c.domain.cylinder_radius = 0.002;
    c.domain.z_boundary = ZBoundary::walls;
    check_static(c, uniform_bodies(rng, 1500, 0.002, 1e-4, 0.001 - 1e-4, 1e-4, 1e-4), "plane z walls (no wrap)");
    c.domain.z_max = 0.0005;
    check_static(c, uniform_bodies(rng, 800, 0.002, 1e-4, 0.0005 - 1e-4, 1e-4, 1e-4), "plane z walls, low slice");
  }
}

// A dense, colliding, moving system with a small skin (frequent rebuilds) and a re-sort at every
// other rebuild. After every rebuild the list must equal the all-pairs set within r_i + r_j + skin of
// the build positions; at every checked step every pair closer than r_i + r_j + skin - 2 max|x - x_build|
// (in particular every contact) must be listed, and the force loop must have found exactly the
// all-pairs contacts.
TEST(NeighborList, StaysCompleteThroughRebuildsAndSorting) {
  Case c = make_case(Coeffs{0.5, 0.3, 0.1, 0.0}, Coeffs{0.5, 0.3, 0.1, 0.0}, "cdt", "none");
  c.domain.cylinder_radius = 0.002;
  c.neighbor.skin = 1e-5;
  c.neighbor.sort_every = 2;
  c.particles.count = 800;
  c.particles.insertion.radius = 0.002;
  c.particles.insertion.seed = 17;
  Particles p0 = insert_random_cylinder(c);
  std::mt19937_64 rng(4);
  for (std::size_t i = 0; i < p0.size(); ++i) p0.v[i] = 2.0 * random_unit(rng);
  System s(c);
  s.set_particles(std::move(p0));
  s.setup();
  std::int64_t builds = s.neighbor_list().builds;
  int build_checks = 0, contact_checks = 0;
  for (int k = 1; k <= 5000; ++k) {
    s.step();
    const Particles& p = s.particles();
    if (s.neighbor_list().builds != builds) {
      builds = s.neighbor_list().builds;
      std::size_t dup = 0;
      const PairSet got = list_pairs(s, &dup);
      ASSERT_EQ(dup, 0u);
      ASSERT_TRUE(got == all_pairs_within(p.x_build, p, c, c.neighbor.skin)) << "after rebuild at step " << k;
      ++build_checks;
    }
    if (k % 50 == 0) {
      double maxd = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) maxd = std::max(maxd, (p.x[i] - p.x_build[i]).norm());
      ASSERT_LE(maxd, 0.5 * c.neighbor.skin);
      const PairSet got = list_pairs(s);
      const PairSet must = all_pairs_within(p.x, p, c, c.neighbor.skin - 2.0 * maxd);
      for (const auto& q : must) ASSERT_TRUE(got.count(q)) << "step " << k << ": pair " << q.first << "-" << q.second;
      const PairSet contacts = all_pairs_within(p.x, p, c, 0.0);
      ASSERT_EQ(static_cast<std::size_t>(s.counts().pair_contacts), contacts.size()) << "step " << k;
      std::int64_t wall = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        wall += std::hypot(p.x[i].x(), p.x[i].y()) > c.domain.cylinder_radius - p.radius[i];
      ASSERT_EQ(s.counts().wall_contacts, wall) << "step " << k;
      ++contact_checks;
    }
  }
  // ids are still 1..n, each once
  std::set<std::int64_t> ids(s.particles().id.begin(), s.particles().id.end());
  EXPECT_EQ(ids.size(), 800u);
  EXPECT_EQ(*ids.begin(), 1);
  EXPECT_EQ(*ids.rbegin(), 800);
  std::printf("  %lld builds (%d checked), %lld re-sorts, %d contact checks, %lld pair impacts\n",
              static_cast<long long>(s.neighbor_list().builds), build_checks, static_cast<long long>(s.sorts()),
              contact_checks, static_cast<long long>(s.counts().pair_impacts));
  EXPECT_GE(build_checks, 10);
  EXPECT_GE(s.sorts(), 5);
}

// Contact history through a forced rebuild. Two spheres on the +x axis are pressed outwards by a
// purely radial body force (swirl, a = 0), the outer one on the wall, the inner one on the outer one,
// and the inner one is given 2 cm/s along z: the pair contact (and the wall contact) stick and
// slip, with a tangential spring force of the order of mu F_n. Run A is left alone; run B gets forced
// rebuilds, with re-sorting, in the middle of the contact; in run C the pair history is wiped after the
// same rebuilds (what a lost history would do). A and B must agree to round-off; C must not.
TEST(NeighborList, ContactHistorySurvivesRebuild) {
  const double wb = 1000.0, rc = 0.02, r = kRadius;
  Case c = make_case(Coeffs{0.3, 0.3, 0.0, 0.0}, Coeffs{0.3, 0.3, 0.0, 0.0}, "none", "none", 1e-8);
  c.body_force.type = BodyForceType::swirl;
  c.body_force.omega = wb;
  c.body_force.tangential_ratio = 0.0;
  c.body_force.cutoff_radius = 0.03;
  c.neighbor.sort_every = 1;
  // near-equilibrium overlaps (the damping takes care of the rest)
  const double m = sphere_mass(r);
  const double kw = 4.0 / 3.0 * y_star() * std::sqrt(r), kp = 4.0 / 3.0 * y_star() * std::sqrt(0.5 * r);
  const double dw = std::pow(2.0 * m * wb * wb * rc / kw, 2.0 / 3.0), dp = std::pow(m * wb * wb * rc / kp, 2.0 / 3.0);
  std::vector<Body> b(2);
  b[0].x = Vec3(rc - r + dw, 0, 0.0005);                  // outer, on the wall
  b[1].x = Vec3(rc - r + dw - 2 * r + dp, 0, 0.0005);     // inner, on the outer one
  b[1].v = Vec3(0, 0, 0.02);
  System sa = make_system(c, b), sb = make_system(c, b), sc = make_system(c, b);
  auto pair_ft = [](const System& s) {
    // tangential (z) force on the inner particle (id 2); its body force and pair normal force are along x
    const Particles& p = s.particles();
    return p.f[index_of_id(p, 2)].z();
  };
  const int before = 50, after = 3000;  // at step 50 the pair's F_t is near its first peak
  for (int k = 0; k < before; ++k) {
    sa.step();
    sb.step();
    sc.step();
  }
  ASSERT_EQ(sa.counts().pair_contacts, 1);
  const double ft_before = pair_ft(sa);
  const std::int64_t sorts0 = sb.sorts();
  for (int k = 0; k < 3; ++k) {
    sb.rebuild();
    sc.rebuild();
  }
  EXPECT_GT(sb.sorts(), sorts0);  // the forced rebuilds did re-sort
  sc.forget_pair_history();
  double worst_ab = 0.0, max_ac = 0.0, max_ft = 0.0, jump_c = 0.0, ft_first = 0.0;
  for (int k = 0; k < after; ++k) {
    sa.step();
    sb.step();
    sc.step();
    ASSERT_EQ(sa.counts().pair_contacts, 1);
    const double fa = pair_ft(sa);
    if (k == 0) {
      ft_first = fa;
      jump_c = std::fabs(pair_ft(sc) - fa);
    }
    max_ft = std::max(max_ft, std::fabs(fa));
    worst_ab = std::max(worst_ab, std::fabs(pair_ft(sb) - fa));
    max_ac = std::max(max_ac, std::fabs(pair_ft(sc) - fa));
    for (std::int64_t id : {1, 2}) {
      const Particles &pa = sa.particles(), &pb = sb.particles();
      const std::size_t ia = index_of_id(pa, id), ib = index_of_id(pb, id);
      ASSERT_LT((pa.x[ia] - pb.x[ib]).norm(), 1e-16);
      ASSERT_LT((pa.v[ia] - pb.v[ib]).norm(), 1e-14);
    }
  }
  std::printf("  F_t before the rebuild %.4e N, in the step after %.4e N (max %.4e N over %d steps);\n"
              "  run B - run A: max %.3e N; history wiped (C): jump %.3e N in the step after, max difference %.3e N\n",
              ft_before, ft_first, max_ft, after, worst_ab, jump_c, max_ac);
  EXPECT_GT(std::fabs(ft_before), 1e-6);
  EXPECT_LE(worst_ab, 1e-12 * max_ft);
  EXPECT_LT(std::fabs(ft_first - ft_before), 0.05 * std::fabs(ft_before));  // continuous across the rebuild
  EXPECT_GT(jump_c, 0.5 * std::fabs(ft_first));  // the test would see a lost history
  EXPECT_GT(max_ac, 0.1 * max_ft);
}

// The same check on a many-particle state: forces of every particle (by id) in the step after forced
// re-sorting rebuilds equal those of the untouched run, up to the round-off of a different summation order.
TEST(NeighborList, ForcesUnchangedByForcedSortingRebuild) {
  Case c = make_case(Coeffs{0.5, 0.3, 0.1, 1e5}, Coeffs{0.5, 0.3, 0.1, 1e5}, "cdt", "sjkr");
  c.domain.cylinder_radius = 0.002;
  c.neighbor.sort_every = 1;
  c.particles.count = 800;
  c.particles.insertion.radius = 0.002;
  c.particles.insertion.seed = 23;
  Particles p0 = insert_random_cylinder(c);
  std::mt19937_64 rng(6);
  for (std::size_t i = 0; i < p0.size(); ++i) p0.v[i] = 1.0 * random_unit(rng);
  System sa(c), sb(c);
  sa.set_particles(p0);
  sb.set_particles(p0);
  sa.setup();
  sb.setup();
  sa.run(2000);
  sb.run(2000);
  sb.rebuild();
  sb.rebuild();
  sa.step();
  sb.step();
  ASSERT_GT(sa.counts().pair_contacts, 10);
  const Particles &pa = sa.particles(), &pb = sb.particles();
  double fmax = 0.0, tmax = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    fmax = std::max(fmax, pa.f[i].norm());
    tmax = std::max(tmax, pa.torque[i].norm());
  }
  double df = 0.0, dtq = 0.0;
  std::size_t moved = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const std::size_t j = index_of_id(pb, pa.id[i]);
    ASSERT_LT(j, pb.size());
    moved += (j != i);
    df = std::max(df, (pa.f[i] - pb.f[j]).norm());
    dtq = std::max(dtq, (pa.torque[i] - pb.torque[j]).norm());
  }
  std::printf("  %zu of %zu particles changed storage place; max |df| / max|f| = %.2e, max |dtau| / max|tau| = %.2e\n",
              moved, pa.size(), df / fmax, dtq / tmax);
  EXPECT_GT(moved, 0u);
  EXPECT_LT(df, 1e-10 * fmax);
  EXPECT_LT(dtq, 1e-10 * tmax);
}

}  // namespace
}  // namespace slagdem
