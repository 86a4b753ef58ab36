// Random insertion in a cylinder (insert_random_cylinder): exact count, no overlap (periodic
// minimum image in z), inside R_ins, reproducible from the seed, the study's 60,500 particles, and
// the error that says how many fit. The ordered start (insert_lattice_cylinder): the same checks,
// evenly spaced layers with equal shares, one in-plane spacing, an even fill of the cylinder.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "slagdem/insertion.hpp"
#include "test_support.hpp"

namespace slagdem {
namespace {

using namespace slagdem::test;

Case insertion_case(std::int64_t n, double r_ins, double z_max, std::uint64_t seed, ZBoundary zb = ZBoundary::periodic) {
  Case c = make_case(Coeffs{}, Coeffs{});
  c.domain.cylinder_radius = 0.02;
  c.domain.z_min = 0.0;
  c.domain.z_max = z_max;
  c.domain.z_boundary = zb;
  c.particles.count = n;
  c.particles.radius = kRadius;
  c.particles.insertion.radius = r_ins;
  c.particles.insertion.seed = seed;
  return c;
}

// Smallest centre distance over all pairs relative to r_i + r_j, with the periodic minimum image in z.
// Exact: centres are binned in x-y columns of width 2 r_max spanning the whole height, and every pair
// of particles in neighbouring columns (all z) is examined, so no pair closer than 2 r_max is missed.
double min_gap_ratio(const Particles& p, const Case& c, std::size_t* pairs_examined = nullptr) {
  const std::size_t n = p.size();
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  double lo = 0.0;
  for (const Vec3& x : p.x) lo = std::max({lo, std::fabs(x.x()), std::fabs(x.y())});
  const double w = 2.0 * rmax;
  const int nc = std::max(1, static_cast<int>(std::ceil(2.0 * lo / w)) + 1);
  auto col = [&](double v) { return std::clamp(static_cast<int>((v + lo) / w), 0, nc - 1); };
  std::vector<std::vector<std::size_t>> cols(static_cast<std::size_t>(nc) * nc);
  for (std::size_t i = 0; i < n; ++i) cols[static_cast<std::size_t>(col(p.x[i].y()) * nc + col(p.x[i].x()))].push_back(i);
  double worst = 1e300;
  std::size_t examined = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = col(p.x[i].x()), cy = col(p.x[i].y());
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = cx + dx, jy = cy + dy;
        if (jx < 0 || jy < 0 || jx >= nc || jy >= nc) continue;
        for (const std::size_t j : cols[static_cast<std::size_t>(jy * nc + jx)]) {
          if (j <= i) continue;
          ++examined;
          worst = std::min(worst, min_image(p.x[i], p.x[j], c).norm() / (p.radius[i] + p.radius[j]));
        }
      }
  }
  if (pairs_examined) *pairs_examined = examined;
  return worst;
}

void check_inserted(const Particles& p, const Case& c) {
  const std::size_t n = static_cast<std::size_t>(c.particles.count);
  ASSERT_EQ(p.size(), n);
  const double r_ins = c.particles.insertion.radius;
  const bool periodic = c.domain.z_boundary == ZBoundary::periodic;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(p.id[i], static_cast<std::int64_t>(i + 1));
    ASSERT_EQ(p.radius[i], c.particles.radius);
    ASSERT_EQ(p.material[i], c.material_index(c.particles.material));
    ASSERT_EQ(p.v[i], Vec3::Zero());
    ASSERT_EQ(p.omega[i], Vec3::Zero());
    // wholly inside the insertion cylinder
    ASSERT_LE(std::hypot(p.x[i].x(), p.x[i].y()) + p.radius[i], r_ins * (1 + 1e-14)) << i;
    if (periodic) {
      ASSERT_GE(p.x[i].z(), c.domain.z_min);
      ASSERT_LT(p.x[i].z(), c.domain.z_max);
    } else {
      ASSERT_GE(p.x[i].z(), c.domain.z_min + p.radius[i]);
      ASSERT_LE(p.x[i].z(), c.domain.z_max - p.radius[i]);
    }
  }
  EXPECT_GE(min_gap_ratio(p, c), 1.0);
}

TEST(Insertion, ExactCountNoOverlapInsideCylinder) {
  for (const ZBoundary zb : {ZBoundary::periodic, ZBoundary::walls}) {
    const Case c = insertion_case(2500, 0.004, 0.001, 42, zb);  // solid fraction 0.21 (0.26 of the centres' slab with walls)
    const Particles p = insert_random_cylinder(c);
    check_inserted(p, c);
    // the periodic case really uses the boundary: some pairs are close across it
    if (zb == ZBoundary::periodic) {
      int across = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          const Vec3 d = p.x[i] - p.x[j];
          if (std::fabs(d.z()) > 0.0005 && min_image(p.x[i], p.x[j], c).norm() < 2.2 * kRadius) ++across;
        }
      EXPECT_GT(across, 10);
    }
  }
}

TEST(Insertion, UniformInTheCylinder) {
  const Case c = insertion_case(4000, 0.02, 0.002, 5);
  const Particles p = insert_random_cylinder(c);
  check_inserted(p, c);
  // uniform in the disc of centres (radius R_ins - R): half of them inside radius (R_ins - R)/sqrt(2);
  // z uniform: mean at the middle. Binomial / uniform standard errors, 4 sigma.
  const double rc = 0.02 - kRadius;
  std::size_t inner = 0, right = 0;
  double zmean = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    inner += std::hypot(p.x[i].x(), p.x[i].y()) < rc / std::sqrt(2.0);
    right += p.x[i].x() > 0.0;
    zmean += p.x[i].z() / static_cast<double>(p.size());
  }
  const double n = static_cast<double>(p.size());
  EXPECT_NEAR(inner / n, 0.5, 4 * std::sqrt(0.25 / n));
  EXPECT_NEAR(right / n, 0.5, 4 * std::sqrt(0.25 / n));
  EXPECT_NEAR(zmean, 0.001, 4 * 0.002 / std::sqrt(12.0 * n));
}

// The same seed places the same particles; another seed places none at the same place.
void expect_seeded(Particles (*insert)(const Case&), double r_ins) {
  const Particles a = insert(insertion_case(2000, r_ins, 0.001, 7));
  const Particles b = insert(insertion_case(2000, r_ins, 0.001, 7));
  const Particles d = insert(insertion_case(2000, r_ins, 0.001, 8));
  ASSERT_EQ(a.size(), 2000u);
  ASSERT_EQ(b.size(), 2000u);
  ASSERT_EQ(d.size(), 2000u);
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]) << i;
    same += (a.x[i] == d.x[i]);
  }
  EXPECT_EQ(same, 0u);
}

TEST(Insertion, ReproducibleFromTheSeed) { expect_seeded(insert_random_cylinder, 0.003); }

// The study's setup (the study's Section 3): 60,500 spheres of 100 um in R_ins = 5 mm, z in [0, 0.01] m periodic
// (solid fraction 0.32). LIGGGHTS 3.8's insert/pack placed only 56,077 of them.
// Random sequential insertion needs many tries per sphere near the end at this solid fraction: with
// seed 1, 1,000 tries per particle place 50,526, 10,000 place 58,078, 100,000 place all 60,500 (measured),
// so the test asks for 1,000,000 (the case default at the time of writing) explicitly.
TEST(Insertion, StudySixtyThousandFiveHundred) {
  Case c = insertion_case(60500, 0.005, 0.01, 1);
  c.particles.insertion.max_attempts_per_particle = 1000000;
  const auto t0 = std::chrono::steady_clock::now();
  const Particles p = insert_random_cylinder(c);
  const double t_ins = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t examined = 0;
  check_inserted(p, c);
  const double gap = min_gap_ratio(p, c, &examined);
  const double phi = 60500.0 * 4.0 / 3.0 * pi * std::pow(kRadius, 3) / (pi * 0.005 * 0.005 * 0.01);
  std::printf("  60,500 particles inserted in %.2f s (max_attempts_per_particle = %d); solid fraction %.4f; "
              "min centre distance %.6f (2R); %zu pairs examined\n",
              t_ins, c.particles.insertion.max_attempts_per_particle, phi, gap, examined);
  EXPECT_GE(gap, 1.0);
  EXPECT_NEAR(phi, 0.3227, 1e-3);
}

// An impossible count: InsertionError, whose message says how many fit; and that many do fit
// (the same seed places the same first particles, so asking for exactly that many succeeds).
TEST(Insertion, ImpossibleCountSaysHowManyFit) {
  Case c = insertion_case(5000, 0.002, 0.001, 3);  // 5000 spheres would be 167 % of the volume
  c.particles.insertion.max_attempts_per_particle = 200;
  std::int64_t placed = -1;
  std::string msg;
  try {
    (void)insert_random_cylinder(c);
  } catch (const InsertionError& e) {
    placed = e.placed;
    msg = e.what();
  }
  ASSERT_GT(placed, 0) << "no InsertionError";
  EXPECT_LT(placed, 5000);
  EXPECT_NE(msg.find("only " + std::to_string(placed) + " of the 5000"), std::string::npos) << msg;
  std::printf("  message: %s\n", msg.c_str());
  Case fit = c;
  fit.particles.count = placed;
  const Particles p = insert_random_cylinder(fit);
  check_inserted(p, fit);
  // the region too small for one sphere
  Case tiny = insertion_case(1, 0.5 * kRadius, 0.001, 1);
  EXPECT_THROW((void)insert_random_cylinder(tiny), InsertionError);
}

// The ordered start on the slice (6,050 in R_ins = 5 mm, 1 mm) and the full case (60,500, 10 mm),
// periodic and with walls: exact count, no overlap, inside R_ins and the z range; nz layers evenly
// spaced, less than a diameter apart (interlocking), holding n / nz each (+1); every particle's nearest neighbour in its layer at one spacing s;
// the cylinder filled evenly (half of the particles inside (R_ins - R) / sqrt 2, the outermost within
// two spacings of R_ins - R).
TEST(Insertion, LatticeOrderedEvenFill) {
  for (const auto& [n, h] : {std::pair{6050, 0.001}, std::pair{60500, 0.01}})
    for (const ZBoundary zb : {ZBoundary::periodic, ZBoundary::walls}) {
      SCOPED_TRACE(std::to_string(n) + (zb == ZBoundary::periodic ? " periodic" : " walls"));
      const Case c = insertion_case(n, 0.005, h, 3, zb);
      const Particles p = insert_lattice_cylinder(c);
      check_inserted(p, c);
      std::vector<double> zs(p.x.size());
      for (std::size_t i = 0; i < p.size(); ++i) zs[i] = p.x[i].z();
      std::sort(zs.begin(), zs.end());
      zs.erase(std::unique(zs.begin(), zs.end()), zs.end());
      ASSERT_GE(zs.size(), 2u);
      const double dz = zs[1] - zs[0];
      // adjacent layers interlock (closer than a diameter) without overlapping
      EXPECT_LT(dz, 2.0 * kRadius);
      EXPECT_GE(dz, std::sqrt(2.0 / 3.0) * 2.0 * kRadius);
      for (std::size_t k = 1; k < zs.size(); ++k) EXPECT_NEAR(zs[k] - zs[k - 1], dz, 1e-12 * h);
      if (zb == ZBoundary::periodic) EXPECT_NEAR(dz * static_cast<double>(zs.size()), h, 1e-12 * h);
      // equal shares per layer; one nearest-neighbour spacing within each layer
      std::vector<std::vector<std::size_t>> layer(zs.size());
      for (std::size_t i = 0; i < p.size(); ++i)
        layer[static_cast<std::size_t>(std::lower_bound(zs.begin(), zs.end(), p.x[i].z()) - zs.begin())].push_back(i);
      std::size_t lo = p.size(), hi = 0;
      for (const auto& l : layer) lo = std::min(lo, l.size()), hi = std::max(hi, l.size());
      EXPECT_LE(hi - lo, 1u);
      double smin = 1e300, smax = 0.0;
      for (const std::size_t i : layer[0]) {
        double nearest = 1e300;
        for (const std::size_t j : layer[0])
          if (j != i) nearest = std::min(nearest, (p.x[i] - p.x[j]).norm());
        smin = std::min(smin, nearest), smax = std::max(smax, nearest);
      }
      EXPECT_GE(smin, 2.0 * kRadius);
      EXPECT_NEAR(smax / smin, 1.0, 1e-9);
      // an even fill of the disc of centres
      const double rc = 0.005 - kRadius;
      std::size_t inner = 0;
      double outer = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double rho = std::hypot(p.x[i].x(), p.x[i].y());
        inner += rho < rc / std::sqrt(2.0);
        outer = std::max(outer, rho);
      }
      EXPECT_NEAR(static_cast<double>(inner) / static_cast<double>(p.size()), 0.5, 0.02);
      EXPECT_GT(outer, rc - 2.0 * smin);
    }
}

// The seed turns and shifts the lattice: the same seed, the same start; another, another.
TEST(Insertion, LatticeFromTheSeed) { expect_seeded(insert_lattice_cylinder, 0.004); }

// More particles than a lattice at contact spacing holds: InsertionError naming the way out.
TEST(Insertion, LatticeTooManyIsAnError) {
  const Case c = insertion_case(5000, 0.002, 0.001, 3);  // 167 % of the volume
  try {
    (void)insert_lattice_cylinder(c);
    FAIL() << "no InsertionError";
  } catch (const InsertionError& e) {
    EXPECT_NE(std::string(e.what()).find("a lattice start of 5000 particles does not fit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slagdem
