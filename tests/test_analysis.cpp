// Tests of the wall-layer analysis (slagdem/analysis): every metric on synthetic states with a
// known answer, worked out here independently of the code under test. Suite names start with
// "analysis_" so that `ctest -R analysis` selects them (with the end-to-end test analysis_compare).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "slagdem/analysis/analyze.hpp"
#include "slagdem/analysis/equilibrium.hpp"
#include "slagdem/analysis/metrics.hpp"
#include "slagdem/analysis/snapshot.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/output.hpp"
#include "slagdem/system.hpp"

namespace fs = std::filesystem;
using namespace slagdem;
using namespace slagdem::analysis;

namespace {

constexpr double R = 1.0e-4;     // particle radius
constexpr double Rc = 0.02;      // cylinder radius
constexpr double kRho = 1100.0;  // density

Case test_case(double lz = 0.001, bool periodic = true) {
  Case c;
  c.name = "analysis-test";
  c.materials = {Material{"particle", kRho, 3e9, 0.37}, Material{"wall", kRho, 3e9, 0.37}};
  c.interactions = {Interaction{"particle", "particle", 0.9, 0.3, 0.0, 0.0},
                    Interaction{"particle", "wall", 0.9, 0.3, 0.0, 0.0}};
  c.wall_material = "wall";
  c.models.rolling = "none";
  c.models.cohesion = "none";
  c.domain.cylinder_radius = Rc;
  c.domain.z_min = 0.0;
  c.domain.z_max = lz;
  c.domain.z_boundary = periodic ? ZBoundary::periodic : ZBoundary::walls;
  c.particles.radius = R;
  c.body_force.type = BodyForceType::swirl;  // r' = 0.019 m: W = R_c - r' = 1 mm
  c.time.dt = 1e-8;
  c.time.steps = 1;
  return c;
}

Vec3 cyl(double rho, double theta, double z) { return Vec3(rho * std::cos(theta), rho * std::sin(theta), z); }

void add(Snapshot& s, const Vec3& x, const Vec3& v = Vec3::Zero(), const Vec3& w = Vec3::Zero(), double r = R) {
  s.add(static_cast<std::int64_t>(s.size() + 1), x, v, w, r, 0);
}

double sphere_volume(double r) { return 4.0 / 3.0 * pi * r * r * r; }
// two equal circles of radius a at distance d
double lens_equal(double a, double d) {
  if (d >= 2 * a) return 0.0;
  return 2 * a * a * std::acos(d / (2 * a)) - 0.5 * d * std::sqrt(4 * a * a - d * d);
}

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("slagdem-test-analysis-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Geometry

TEST(analysis_geometry, LensAreaOfEqualCircles) {
  for (double d : {0.0, 0.3, 1.0, 1.7, 1.99, 2.0, 2.5})
    EXPECT_NEAR(disc_lens_area(1.0, d, 1.0), d == 0.0 ? pi : lens_equal(1.0, d), 1e-12) << d;
  EXPECT_NEAR(disc_lens_area(0.5, 0.2, 2.0), pi * 0.25, 1e-15);  // small one inside
  EXPECT_NEAR(disc_lens_area(3.0, 0.5, 1.0), pi, 1e-15);         // big one covers
}

TEST(analysis_geometry, SphereInCoaxialCylinderIsExact) {
  // a sphere on the axis: V(rho < b) = 4pi/3 (R^3 - (R^2 - b^2)^(3/2)) for b < R
  for (double b : {0.1, 0.4, 0.7, 0.95, 0.999}) {
    const double exact = 4.0 * pi / 3.0 * (1.0 - std::pow(1.0 - b * b, 1.5));
    EXPECT_NEAR(sphere_volume_inside_cylinder(0.0, 1.0, b), exact, 1e-9 * sphere_volume(1.0)) << b;
  }
  EXPECT_DOUBLE_EQ(sphere_volume_inside_cylinder(0.0, 1.0, 1.0), sphere_volume(1.0));
}

TEST(analysis_geometry, SphereCutByAFarCylinderIsACap) {
  // radius 1e5 of the cylinder: the cut is a plane to 5e-6 of the sphere's size
  const double big = 1.0e5;
  for (double h : {0.05, 0.3, 1.0, 1.6, 1.95}) {  // cap height beyond the cylinder
    const double rho_c = big - 1.0 + h;        // sphere reaches out to rho_c + 1 = big + h
    const double outside = sphere_volume(1.0) - sphere_volume_inside_cylinder(rho_c, 1.0, big);
    EXPECT_NEAR(outside, cap_volume(1.0, h), 2e-5 * sphere_volume(1.0)) << h;
  }
}

// ---------------------------------------------------------------------------------------------
// A perfect two-layer hexagonal ring on the wall

namespace {

struct HexRing {
  Snapshot s;
  Case c;
  int n_theta = 0, n_rows = 6;
  std::size_t n1 = 0;        // particles per layer
  double rho1 = 0, rho2 = 0, dtheta = 0, dz = 0, lz = 0;
  double wall_overlap = 0.01 * R;
};

HexRing make_hex_ring() {
  HexRing h;
  h.rho1 = Rc - R + h.wall_overlap;  // touching the wall by 1 % of R
  const double target = 2.0 * R * (1.0 - 0.002);  // centre distances of neighbours: slightly overlapping
  h.n_theta = static_cast<int>(std::ceil(pi / std::asin(0.5 * target / h.rho1)));
  h.dtheta = 2.0 * pi / h.n_theta;
  const double c1 = 2.0 * h.rho1 * std::sin(0.5 * h.dtheta);      // in-row neighbour distance
  const double chalf = 2.0 * h.rho1 * std::sin(0.25 * h.dtheta);  // half a step in theta
  h.dz = std::sqrt(c1 * c1 - chalf * chalf);                      // next row: the same distance
  h.lz = h.n_rows * h.dz;
  h.c = test_case(h.lz);
  // second layer over the up-pointing hollows; rho2 so that the farthest support is at `target`
  auto dist_side = [&](double r2) {
    return std::sqrt(h.rho1 * h.rho1 + r2 * r2 - 2 * h.rho1 * r2 * std::cos(0.5 * h.dtheta) + h.dz * h.dz / 9.0);
  };
  auto dist_top = [&](double r2) { return std::sqrt((h.rho1 - r2) * (h.rho1 - r2) + 4.0 * h.dz * h.dz / 9.0); };
  double lo = h.rho1 - 2.0 * R, hi = h.rho1 - 0.5 * R;  // f(lo) > 0 > f(hi)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::max(dist_side(mid), dist_top(mid)) > target ? lo : hi) = mid;
  }
  h.rho2 = hi;
  for (int j = 0; j < h.n_rows; ++j)
    for (int i = 0; i < h.n_theta; ++i) add(h.s, cyl(h.rho1, (i + 0.5 * (j % 2)) * h.dtheta, j * h.dz));
  h.n1 = h.s.size();
  for (int j = 0; j < h.n_rows; ++j)
    for (int i = 0; i < h.n_theta; ++i)
      add(h.s, cyl(h.rho2, (i + 0.5 + 0.5 * (j % 2)) * h.dtheta, j * h.dz + h.dz / 3.0));
  return h;
}

}  // namespace

TEST(analysis_hex_ring, ContactsLayersCoverageSolidFraction) {
  const HexRing h = make_hex_ring();
  Options o;  // 40 bins of d/4
  const Context ctx = make_context(h.c, h.s, o);
  ASSERT_NEAR(ctx.diameter, 2 * R, 1e-12 * R);
  ASSERT_NEAR(ctx.near_wall_width, 1e-3, 1e-12);
  const SnapshotAnalysis a = analyze_snapshot(h.s, ctx, o);
  const std::size_t n = h.s.size();
  const double d = 2 * R;

  // contacts: 6 in the layer + 3 in the other layer, every particle; the first layer on the wall
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(a.contacts.pair_count[i], 9) << "particle " << i;
  EXPECT_DOUBLE_EQ(a.coordination, 9.0);
  EXPECT_EQ(a.touching_wall, static_cast<std::int64_t>(h.n1));
  EXPECT_DOUBLE_EQ(a.wall_contacts_per_particle, 0.5);
  EXPECT_DOUBLE_EQ(a.coordination_touching, 9.0);
  EXPECT_EQ(a.rattlers, 0);
  EXPECT_EQ(a.cluster_count, 1);
  EXPECT_EQ(a.largest_cluster, static_cast<std::int64_t>(n));
  EXPECT_EQ(a.wall_connected_clusters, 1);

  // layer thickness: two close-packed layers -> 2 layers by every definition
  const double s1 = Rc - h.rho1, s2 = Rc - h.rho2;
  EXPECT_NEAR(a.layer.h90, s2 + R, 1e-15);                           // the second layer's far side
  EXPECT_NEAR(a.layer.h_connected, s1 + s2, 1e-15);                  // 2 x mean of the two layers
  EXPECT_NEAR(a.layer.extent_connected, s2 + R, 1e-15);
  EXPECT_NEAR(a.layer.layers_h90, 2.0, 0.02);
  EXPECT_NEAR(a.layer.layers_connected, 2.0, 0.02);
  EXPECT_EQ(a.layer.layers_peaks, 2);
  EXPECT_EQ(std::lround(a.layer.layers_half), 2);
  // half-peak: in the plane picture the second layer's area fraction falls to half of the peak
  // where (s - s2)^2 = R^2 / 2
  EXPECT_NEAR(a.layer.h_half, s2 + R / std::sqrt(2.0), o.bin_width * d);

  // wall coverage: the first layer's discs (radius R) at (theta R_c, z), overlapping a little
  const double u_row = Rc * h.dtheta;
  const double d_diag = std::hypot(0.5 * u_row, h.dz);
  const double covered = h.n1 * (pi * R * R - lens_equal(R, u_row) - 2 * lens_equal(R, d_diag));
  const double expect_cov = covered / (2 * pi * Rc * h.lz);
  EXPECT_NEAR(a.layer.coverage, expect_cov, 2e-3 * expect_cov);
  EXPECT_GT(expect_cov, 0.85);

  // solid fraction of the first-layer shell 0 <= s < d: layer one minus its caps behind the wall,
  // plus the caps of layer two that reach below s = d (plane caps; curvature is < 1e-3 here)
  const double v1 = h.n1 * (sphere_volume(R) - cap_volume(R, h.wall_overlap)) + h.n1 * cap_volume(R, 3 * R - s2);
  const double shell = pi * (Rc * Rc - (Rc - d) * (Rc - d)) * h.lz;
  EXPECT_NEAR(a.layer.first_layer_solid_fraction, v1 / shell, 3e-3 * v1 / shell);
  EXPECT_NEAR(a.layer.first_layer_void_fraction, 1 - v1 / shell, 3e-3 * v1 / shell);
  // a shell holding both layers whole holds exactly their volume
  const double s_out = s2 + 1.5 * R;
  const double both = 2 * h.n1 * sphere_volume(R) - h.n1 * cap_volume(R, h.wall_overlap);
  EXPECT_NEAR(shell_solid_fraction(h.s, ctx, 0.0, s_out) * pi * (Rc * Rc - (Rc - s_out) * (Rc - s_out)) * h.lz, both,
              1e-4 * both);

  // the fine profile against the plane-cap picture, bin by bin
  for (const ProfileBin& b : a.profile) {
    double v = 0.0;
    for (double sc : {s1, s2}) {
      auto below = [&](double s) { return cap_volume(R, std::clamp(s - (sc - R), 0.0, 2 * R)); };  // part with s' < s
      v += h.n1 * (below(b.s_out) - below(b.s_in));
    }
    EXPECT_NEAR(b.solid_fraction, v / b.volume, 0.01 * std::max(0.1, v / b.volume)) << "bin at " << b.s_in / d << " d";
  }
  // number density: every centre in its bin
  std::int64_t counted = 0;
  for (const ProfileBin& b : a.profile) counted += b.count;
  EXPECT_EQ(counted, static_cast<std::int64_t>(n));
  EXPECT_EQ(a.profile[static_cast<std::size_t>(s1 / (o.bin_width * d))].count, static_cast<std::int64_t>(h.n1));
  EXPECT_EQ(a.profile[static_cast<std::size_t>(s2 / (o.bin_width * d))].count, static_cast<std::int64_t>(h.n1));

  // shares
  EXPECT_EQ(a.in_body_force_region, 0);
  EXPECT_EQ(a.in_near_wall_region, static_cast<std::int64_t>(n));
}

// ---------------------------------------------------------------------------------------------
// A uniform random gas: flat profiles

TEST(analysis_gas, FlatProfilesWithinStatistics) {
  const Case c = test_case();
  Snapshot s;
  std::mt19937_64 rng(7);
  const double d = 2 * R;
  const double rho_a = Rc - 12 * d, rho_b = Rc - 2 * d;  // gas between 2 d and 12 d from the wall
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double rho = std::sqrt(rho_a * rho_a + (rho_b * rho_b - rho_a * rho_a) * u01(rng));  // uniform in area
    const double th = 2 * pi * u01(rng);
    const Vec3 v(2.0 * u01(rng), 0.0, 0.0);  // |v| uniform in [0, 2): mean 1
    add(s, cyl(rho, th, 0.001 * u01(rng)), v);
  }
  Options o;
  o.bins = 28;
  o.bin_width = 0.5;
  const Context ctx = make_context(c, s, o);
  const auto prof = radial_profiles(s, ctx, o.bins, o.bin_width * d);
  const double vol = pi * (rho_b * rho_b - rho_a * rho_a) * 0.001;
  const double n_exp = n / vol;
  const double phi_exp = n_exp * sphere_volume(R);
  int checked = 0;
  for (const ProfileBin& b : prof) {
    const double expect_count = n_exp * b.volume;
    if (b.s_in >= 2 * d && b.s_out <= 12 * d + 1e-12) {  // wholly inside the gas
      EXPECT_NEAR(static_cast<double>(b.count), expect_count, 5 * std::sqrt(expect_count)) << b.s_in / d;
      EXPECT_NEAR(b.number_density, n_exp, 5 * std::sqrt(expect_count) / b.volume);
      EXPECT_NEAR(b.mean_speed, 1.0, 5 * (2.0 / std::sqrt(12.0)) / std::sqrt(expect_count));
      ++checked;
    }
    if (b.s_in >= 2 * d + R && b.s_out <= 12 * d - R) {  // spheres wholly inside the gas region
      EXPECT_NEAR(b.solid_fraction, phi_exp, 5 * phi_exp / std::sqrt(expect_count)) << b.s_in / d;
    }
    if (b.s_out <= 2 * d - R || b.s_in >= 12 * d + R) {
      EXPECT_EQ(b.count, 0);
      EXPECT_EQ(b.solid_fraction, 0.0);
    }
  }
  EXPECT_EQ(checked, 20);
  // total sphere volume is conserved by the binning (all spheres are inside the profile range)
  double vsum = 0.0;
  for (const ProfileBin& b : prof) vsum += b.solid_fraction * b.volume;
  EXPECT_NEAR(vsum, n * sphere_volume(R), 1e-6 * n * sphere_volume(R));

  // the cell search finds exactly the pairs an all-pairs search finds (the gas overlaps freely)
  Snapshot part;
  for (std::size_t i = 0; i < 8000; ++i) part.add(s.id[i], s.x[i], s.v[i], s.omega[i], s.radius[i], 0);
  const ContactGraph g = find_contacts(part, ctx, 0.0);
  std::set<std::pair<std::uint32_t, std::uint32_t>> brute;
  for (std::size_t i = 0; i < part.size(); ++i)
    for (std::size_t j = i + 1; j < part.size(); ++j) {
      Vec3 dd = part.x[i] - part.x[j];
      dd.z() -= 0.001 * std::round(dd.z() / 0.001);
      if (dd.squaredNorm() < 4 * R * R) brute.emplace(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;
  EXPECT_EQ(PairSet(g.pairs.begin(), g.pairs.end()), brute);
  EXPECT_GT(brute.size(), 20u);
  EXPECT_EQ(g.cylinder_contacts, 0);
  EXPECT_EQ(wall_coverage(s, ctx, g.touches_cylinder, 16), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Chains and clumps: clusters and coordination

namespace {
Snapshot chains_and_clumps(double lz) {
  Snapshot s;
  const double gap = 2 * R * (1 - 1e-3);  // touching
  // chain A: 5 in a row along x
  for (int k = 0; k < 5; ++k) add(s, Vec3(0.005 + k * gap, 0.0, 0.0005));
  // clump B: a tetrahedron of edge `gap`
  const Vec3 b0(-0.008, 0.003, 0.0005);
  add(s, b0);
  add(s, b0 + Vec3(gap, 0, 0));
  add(s, b0 + Vec3(0.5 * gap, std::sqrt(3.0) / 2 * gap, 0));
  add(s, b0 + Vec3(0.5 * gap, std::sqrt(3.0) / 6 * gap, std::sqrt(2.0 / 3.0) * gap));
  // chain C: 3 along z across the periodic boundary
  for (int k = 0; k < 3; ++k) add(s, Vec3(0.0, -0.01, std::fmod(lz - 1.5 * R + k * gap, lz)));
  // three singles
  add(s, Vec3(0.0, 0.0, 0.0005));
  add(s, Vec3(0.012, 0.0, 0.0002));
  add(s, Vec3(-0.012, -0.004, 0.0007));
  // a pair on the wall: one touching it, one on top
  add(s, cyl(Rc - 0.99 * R, 1.0, 0.0005));
  add(s, cyl(Rc - 0.99 * R - gap, 1.0, 0.0005));
  return s;
}
}  // namespace

TEST(analysis_clusters, ChainsAndClumpsPeriodic) {
  const Case c = test_case();
  const Snapshot s = chains_and_clumps(0.001);
  const Options o;
  const SnapshotAnalysis a = analyze_snapshot(s, make_context(c, s, o), o);
  EXPECT_EQ(a.n, 17);
  EXPECT_EQ(a.contacts.pairs.size(), 13u);  // 4 + 6 + 2 + 0 + 1
  EXPECT_DOUBLE_EQ(a.coordination, 26.0 / 17.0);
  EXPECT_EQ(a.contacts.cylinder_contacts, 1);
  EXPECT_DOUBLE_EQ(a.wall_contacts_per_particle, 1.0 / 17.0);
  EXPECT_DOUBLE_EQ(a.coordination_touching, 1.0);
  EXPECT_EQ(a.rattlers, 3);
  const std::vector<std::int64_t> zhist = {3, 6, 4, 4};
  EXPECT_EQ(a.coordination_hist, zhist);
  EXPECT_EQ(a.cluster_count, 7);
  EXPECT_EQ(a.largest_cluster, 5);
  EXPECT_EQ(a.wall_connected_clusters, 1);
  const std::vector<std::pair<std::int64_t, std::int64_t>> sizes = {{1, 3}, {2, 1}, {3, 1}, {4, 1}, {5, 1}};
  EXPECT_EQ(a.cluster_size_hist, sizes);
  EXPECT_DOUBLE_EQ(a.mean_cluster_size, 17.0 / 7.0);
  EXPECT_DOUBLE_EQ(a.weight_mean_cluster_size, (3 * 1 + 4 + 9 + 16 + 25) / 17.0);
  EXPECT_DOUBLE_EQ(a.share_in_clusters, 14.0 / 17.0);
  EXPECT_EQ(a.layer.connected_particles, 2);
  // particle ids 10..12 (chain C) share one cluster through the periodic boundary
  EXPECT_EQ(a.clusters.label[9], a.clusters.label[10]);
  EXPECT_EQ(a.clusters.label[10], a.clusters.label[11]);
}

TEST(analysis_clusters, NoMinimumImageWithZWalls) {
  const Case c = test_case(0.001, false);
  const Snapshot s = chains_and_clumps(0.001);
  const Options o;
  const SnapshotAnalysis a = analyze_snapshot(s, make_context(c, s, o), o);
  EXPECT_EQ(a.contacts.pairs.size(), 12u);  // chain C is cut by the walls
  EXPECT_EQ(a.cluster_count, 8);
  EXPECT_EQ(a.contacts.plane_contact_total, 1);  // its middle particle (z = 0.498 R) touches z_min
  EXPECT_DOUBLE_EQ(a.wall_contacts_per_particle, 2.0 / 17.0);
}

TEST(analysis_clusters, UnionFindOnALongChain) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i + 1 < 1000; ++i) pairs.emplace_back(i, i + 1);
  pairs.emplace_back(2000, 1500);
  const Clusters c = find_clusters(2001, pairs, {});
  std::vector<std::int64_t> sizes = c.size;
  std::sort(sizes.begin(), sizes.end());
  EXPECT_EQ(sizes.size(), 1u + 1u + 999u);  // the chain, the pair, 2001 - 1002 singles
  EXPECT_EQ(sizes.back(), 1000);
  EXPECT_EQ(c.label[0], c.label[999]);
  EXPECT_EQ(c.label[1500], c.label[2000]);
  EXPECT_NE(c.label[1500], c.label[0]);
}

// ---------------------------------------------------------------------------------------------
// Coverage

TEST(analysis_coverage, OneDiscTwoOverlappingDiscsAndThePeriodicSeam) {
  const Case c = test_case();
  Snapshot s;
  add(s, cyl(Rc - 0.9 * R, 0.3, 0.0005));
  const Options o;
  Context ctx = make_context(c, s, o);
  const double area = 2 * pi * Rc * 0.001;
  std::vector<std::uint8_t> all(10, 1);
  EXPECT_NEAR(wall_coverage(s, ctx, all, 32), pi * R * R / area, 5e-3 * pi * R * R / area);
  // a second disc at 1.2 R along z: union = 2 pi R^2 - lens
  add(s, cyl(Rc - 0.9 * R, 0.3, 0.0005 + 1.2 * R));
  const double u2 = 2 * pi * R * R - lens_equal(R, 1.2 * R);
  EXPECT_NEAR(wall_coverage(s, ctx, all, 32), u2 / area, 5e-3 * u2 / area);
  // across the z seam and across theta = pi: still whole discs
  Snapshot t;
  add(t, cyl(Rc - 0.9 * R, pi - 1e-6, 0.0));
  add(t, cyl(Rc - 0.9 * R, 2.0, 0.001 - 0.2 * R));
  EXPECT_NEAR(wall_coverage(t, ctx, all, 32), 2 * pi * R * R / area, 5e-3 * 2 * pi * R * R / area);
  // only the touching ones count
  std::vector<std::uint8_t> one = {1, 0};
  EXPECT_NEAR(wall_coverage(t, ctx, one, 32), pi * R * R / area, 5e-3 * pi * R * R / area);
}

// ---------------------------------------------------------------------------------------------
// Impacts

TEST(analysis_uniformity, EvenRandomAndHalfFilledWalls) {
  const Case c = test_case();
  const Options o;
  const int sectors = 62;  // floor(2 pi 0.02 / (10 * 2e-4))
  // 10 particles per sector at its centre angle: exactly even, cv = 0
  Snapshot even;
  for (int k = 0; k < sectors; ++k)
    for (int j = 0; j < 10; ++j) add(even, cyl(Rc - 1.5 * R, 2 * pi * (k + 0.5) / sectors, 1e-4 * j));
  Context ctx = make_context(c, even, o);
  for (std::int64_t n : azimuthal_counts(even, ctx, sectors)) EXPECT_EQ(n, 10);
  SnapshotAnalysis a = analyze_snapshot(even, ctx, o);
  EXPECT_EQ(a.layer.azimuthal_sectors, sectors);
  EXPECT_NEAR(a.layer.azimuthal_cv, 0.0, 1e-12);
  // uniform random angles: cv / (1/sqrt(mean)) = sqrt((1 - 1/sectors)) in expectation; within 15 %
  Snapshot rnd;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < 62 * 200; ++i) add(rnd, cyl(Rc - 1.5 * R, 2 * pi * u01(rng), 0.001 * u01(rng)));
  ctx = make_context(c, rnd, o);
  a = analyze_snapshot(rnd, ctx, o);
  EXPECT_NEAR(a.layer.azimuthal_cv_over_random, std::sqrt(1.0 - 1.0 / sectors), 0.15);
  // every particle in one half of the wall: counts 2 m and 0, cv = 1 (exactly, with an even number of sectors)
  Snapshot half;
  for (int k = 0; k < sectors / 2; ++k)
    for (int j = 0; j < 8; ++j) add(half, cyl(Rc - 1.5 * R, 2 * pi * (k + 0.5) / sectors, 1e-4 * j));
  ctx = make_context(c, half, o);
  a = analyze_snapshot(half, ctx, o);
  EXPECT_NEAR(a.layer.azimuthal_cv, 1.0, 1e-12);
  // particles away from the wall (s > W) do not count
  add(half, cyl(0.01, 4.0, 0.0005));
  EXPECT_EQ(azimuthal_counts(half, ctx, sectors)[static_cast<std::size_t>(4.0 / (2 * pi) * sectors)], 0);
}

TEST(analysis_impacts, SetSpeedsAndAngles) {
  const fs::path dir = temp_dir("impacts");
  {
    std::ofstream f(dir / "wall_impacts.csv");
    f << "id,step,time,x,y,z,normal_speed,tangential_speed,speed,angle_deg,wall\n";
    const double sp[] = {1.0, 2.0, 3.0, 4.0}, an[] = {30.0, 45.0, 60.0, 90.0};
    for (int k = 0; k < 4; ++k) {
      const double a = an[k] * pi / 180.0;
      f << fmt::format("{},{},{},0.02,0,0,{:.17g},{:.17g},{:.17g},{:.17g},cylinder\n", k + 1, 100 * (k + 1), 1e-6 * (k + 1),
                       sp[k] * std::sin(a), sp[k] * std::cos(a), sp[k], an[k]);
    }
  }
  const std::vector<Impact> m = read_impacts((dir / "wall_impacts.csv").string());
  ASSERT_EQ(m.size(), 4u);
  EXPECT_DOUBLE_EQ(m[1].normal_speed, 2.0 * std::sin(pi / 4));
  Options o;
  const ImpactSummary s = summarize_impacts(m, o, 1e-6);
  EXPECT_EQ(s.n, 4);
  EXPECT_EQ(s.n_cylinder, 4);
  EXPECT_DOUBLE_EQ(s.speed.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.speed.median, 2.5);
  EXPECT_DOUBLE_EQ(s.speed.max, 4.0);
  EXPECT_NEAR(s.speed.std, std::sqrt(1.25), 1e-15);
  EXPECT_DOUBLE_EQ(s.angle.mean, 56.25);
  EXPECT_DOUBLE_EQ(s.time_tstar.min, 1.0);
  EXPECT_NEAR(s.normal_speed.mean, (0.5 + 2 * std::sin(pi / 4) + 3 * std::sin(pi / 3) + 4) / 4, 1e-15);
  // histograms: 20 speed bins over [0, 4], 18 angle bins of 5 degrees
  ASSERT_EQ(s.speed_hist.counts.size(), 20u);
  ASSERT_EQ(s.angle_hist.counts.size(), 18u);
  for (std::size_t k = 0; k < 20; ++k) EXPECT_EQ(s.speed_hist.counts[k], (k == 5 || k == 10 || k == 15 || k == 19) ? 1 : 0) << k;
  for (std::size_t k = 0; k < 18; ++k) EXPECT_EQ(s.angle_hist.counts[k], (k == 6 || k == 9 || k == 12 || k == 17) ? 1 : 0) << k;
  fs::remove_all(dir);
}

TEST(analysis_impacts, ARealImpactIsRecordedAtItsSpeedAndAngle) {
  Case c = test_case();
  c.body_force.type = BodyForceType::none;
  for (double angle : {20.0, 55.0, 90.0}) {
    const double v = 1.5, a = angle * pi / 180.0;
    System sys(c);
    Particles p;
    p.resize(1, 1);
    p.id[0] = 1;
    const double th = 0.7;
    const Vec3 er(std::cos(th), std::sin(th), 0.0), ez(0, 0, 1);
    p.x[0] = (Rc - R - 2e-7) * er + Vec3(0, 0, 0.0005);
    p.v[0] = v * std::sin(a) * er + v * std::cos(a) * ez;  // towards the wall, sliding along z
    p.radius[0] = R;
    p.material[0] = 0;
    sys.set_particles(std::move(p));
    sys.setup();
    for (int k = 0; k < 2000 && sys.impacts().empty(); ++k) sys.step();
    ASSERT_EQ(sys.impacts().size(), 1u);
    const fs::path dir = temp_dir("real-impact");
    io::write_file_atomic(dir / "wall_impacts.csv", io::wall_impacts_csv(sys));
    const std::vector<Impact> m = read_impacts((dir / "wall_impacts.csv").string());
    ASSERT_EQ(m.size(), 1u);
    EXPECT_NEAR(m[0].speed, v, 1e-9);
    EXPECT_NEAR(m[0].angle_deg, angle, 1e-6);
    const ImpactSummary s = summarize_impacts(m, Options{}, 1.0);
    EXPECT_EQ(s.angle_hist.counts[static_cast<std::size_t>(std::min(17.0, std::floor(m[0].angle_deg / 5.0)))], 1);
    fs::remove_all(dir);
  }
}

// ---------------------------------------------------------------------------------------------
// Kinetic energy by region, shares

TEST(analysis_energy, SplitByRegion) {
  const Case c = test_case();
  Snapshot s;
  const double m = kRho * sphere_volume(R), I = 0.4 * m * R * R;
  add(s, cyl(Rc - 0.95 * R, 0.1, 0.0003), Vec3(1, 0, 0), Vec3(0, 0, 100));  // wall
  add(s, cyl(Rc - 0.95 * R, 2.1, 0.0003), Vec3(0, 2, 0), Vec3(10, 0, 0));   // wall
  add(s, cyl(Rc - 3 * R, 1.0, 0.0005), Vec3(0, 0, 3));                     // layer (s = 3R <= W)
  add(s, cyl(Rc - 9.9 * R, 1.0, 0.0005), Vec3(4, 0, 0), Vec3(0, 50, 0));   // layer: s just inside W
  add(s, cyl(0.01, 1.0, 0.0005), Vec3(0, 5, 0));                           // rest, rho < r'
  add(s, cyl(0.0, 0.0, 0.0005), Vec3(0, 0, 0), Vec3(0, 0, 1000));          // rest
  const Options o;
  const SnapshotAnalysis a = analyze_snapshot(s, make_context(c, s, o), o);
  EXPECT_EQ(a.energy[kWall].count, 2);
  EXPECT_EQ(a.energy[kLayer].count, 2);
  EXPECT_EQ(a.energy[kRest].count, 2);
  EXPECT_NEAR(a.energy[kWall].translational, 0.5 * m * (1 + 4), 1e-12 * m);
  EXPECT_NEAR(a.energy[kWall].rotational, 0.5 * I * (1e4 + 1e2), 1e-12 * I);
  EXPECT_NEAR(a.energy[kLayer].translational, 0.5 * m * (9 + 16), 1e-12 * m);
  EXPECT_NEAR(a.energy[kLayer].rotational, 0.5 * I * 2500, 1e-12 * I);
  EXPECT_NEAR(a.energy[kRest].translational, 0.5 * m * 25, 1e-12 * m);
  EXPECT_NEAR(a.energy[kRest].rotational, 0.5 * I * 1e6, 1e-9 * I);
  EXPECT_EQ(a.in_body_force_region, 2);
  EXPECT_EQ(a.in_near_wall_region, 4);
  EXPECT_EQ(a.touching_wall, 2);
}

// ---------------------------------------------------------------------------------------------
// Equilibrium

namespace {
// the criteria of the method applied to K = 1 - exp(-t/tau) in closed form
struct Relaxation {
  double tau, w;
  double drift(double t0) const {
    const double e = std::exp(-t0 / tau), q = 1 - std::exp(-w / tau);
    const double ma = 1 - tau / w * e * q;
    return tau / w * e * q * q / ma;
  }
  double cv(double t0) const {
    const double e = std::exp(-t0 / tau);
    const double m1 = tau / (2 * w) * e * (1 - std::exp(-2 * w / tau));         // mean of exp(-t/tau) over 2W
    const double m2 = tau / (4 * w) * e * e * (1 - std::exp(-4 * w / tau));     // mean of exp(-2t/tau)
    return std::sqrt(m2 - m1 * m1) / (1 - m1);
  }
  // first t0 with drift < a and cv < b (both fall monotonically)
  double t_eq(double a, double b) const {
    double lo = 0, hi = 50 * tau;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (drift(mid) < a && cv(mid) < b ? hi : lo) = mid;
    }
    return hi;
  }
};
}  // namespace

TEST(analysis_equilibrium, RelaxingSignalWithNoise) {
  const double tau = 5.0, kinf = 3.0e-4, noise = 0.002;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, noise);
  std::vector<double> t, k;
  for (int i = 0; i <= 2000; ++i) {
    t.push_back(0.05 * i);
    k.push_back(kinf * (1 - std::exp(-t.back() / tau)) * (1 + g(rng)));
  }
  EquilibriumOptions o;  // W = 10, drift 0.05, cv 0.05
  const Equilibrium e = detect_equilibrium(t, k, o);
  ASSERT_TRUE(e.reached) << e.reason;
  const Relaxation rel{tau, o.window};
  const double expect = rel.t_eq(o.drift_tolerance, o.cv_tolerance);
  EXPECT_GT(expect, 9.0);  // about 10.4: the drift limit decides
  EXPECT_NEAR(e.t_eq, expect, 0.2);
  // plateau mean: mean of K over [t_eq, 100]
  const double T = 100.0;
  const double mean = kinf * (1 - tau / (T - e.t_eq) * (std::exp(-e.t_eq / tau) - std::exp(-T / tau)));
  EXPECT_NEAR(e.mean, mean, 2e-4 * kinf);
  EXPECT_LT(e.std, 0.03 * kinf);
  EXPECT_GT(e.std, noise * kinf);
  EXPECT_FALSE(e.at_rest);
  // a stricter drift limit: a later plateau, as the closed form says
  o.drift_tolerance = 0.01;
  const Equilibrium e2 = detect_equilibrium(t, k, o);
  ASSERT_TRUE(e2.reached);
  EXPECT_NEAR(e2.t_eq, rel.t_eq(0.01, 0.05), 0.3);
}

TEST(analysis_equilibrium, RampDecayAndShortSeries) {
  std::vector<double> t, ramp, decay;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(0.1 * i);
    ramp.push_back(1.0 + t.back());
    decay.push_back(std::exp(-t.back() / 2.0));
  }
  const EquilibriumOptions o;
  const Equilibrium r = detect_equilibrium(t, ramp, o);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.reason.find("not stationary"), std::string::npos) << r.reason;
  const Equilibrium d = detect_equilibrium(t, decay, o);
  ASSERT_TRUE(d.reached) << d.reason;
  EXPECT_TRUE(d.at_rest);
  // decayed below floor x max = 1e-3 within the windows: drift of exp is < 0.05 floor when ...
  // the window pair from t0 has |mB - mA| = tau/W e^{-t0/tau} (1 - e^{-W/tau})^2 < 0.05 * 1e-3
  const double tau = 2.0, w = 10.0;
  const double t_drift = -tau * std::log(0.05e-3 * w / (tau * std::pow(1 - std::exp(-w / tau), 2)));
  EXPECT_NEAR(d.t_eq, t_drift, 0.5);
  const std::vector<double> ts(t.begin(), t.begin() + 150), ks(ramp.begin(), ramp.begin() + 150);
  const Equilibrium s = detect_equilibrium(ts, ks, o);
  EXPECT_FALSE(s.reached);
  EXPECT_NE(s.reason.find("shorter"), std::string::npos) << s.reason;
}

TEST(analysis_peaks, CountsSeparatedPeaksOnly) {
  EXPECT_EQ(count_peaks({0, 5, 0, 0, 4, 0}), 2);
  EXPECT_EQ(count_peaks({5, 1, 4, 1, 3}), 3);
  EXPECT_EQ(count_peaks({5, 4.8, 5, 0}), 1);   // no real valley between
  EXPECT_EQ(count_peaks({5, 5, 0, 0.2, 0}), 1);  // flat top; a bump below 10 % is not a peak
  EXPECT_EQ(count_peaks({0, 0, 0}), 0);
  EXPECT_NEAR(layers_from_thickness(2.0, 2.0), 1.0, 1e-15);
  EXPECT_NEAR(layers_from_thickness(2.0 + 3 * std::sqrt(2.0 / 3.0) * 2.0, 2.0), 4.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Readers: slagdem's own .vtp and final_state.csv (with particles touching the wall)

TEST(analysis_readers, VtpAndFinalStateRoundTrip) {
  Case c = test_case();
  c.body_force.type = BodyForceType::none;
  System sys(c);
  Particles p;
  p.resize(3, 1);
  for (int i = 0; i < 3; ++i) {
    p.id[i] = 10 - i;  // not in id order
    p.x[i] = cyl(Rc - (i == 0 ? 0.9 * R : 5 * R), 0.4 * i, 0.0002 * (i + 1));
    p.v[i] = Vec3(0.1 * i, -0.2, 0.3 + i);
    p.omega[i] = Vec3(1.0 + i, 2.0, -3.0 * i);
    p.radius[i] = R * (1 + 0.1 * i);
    p.material[i] = 0;
  }
  sys.set_particles(p);
  sys.setup();
  const fs::path dir = temp_dir("readers");
  io::write_file_atomic(dir / "a.vtp", io::particle_vtp(sys));
  io::write_file_atomic(dir / "final_state.csv", io::particle_csv(sys));
  const Snapshot v = read_vtp((dir / "a.vtp").string());
  const Snapshot f = read_final_state((dir / "final_state.csv").string(), c);  // particle 10 overlaps the wall
  ASSERT_EQ(v.size(), 3u);
  ASSERT_EQ(f.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t i = 2 - k;  // files are in id order
    EXPECT_EQ(v.id[k], p.id[i]);
    EXPECT_EQ(f.id[k], p.id[i]);
    EXPECT_EQ(v.x[k], p.x[i]);
    EXPECT_EQ(v.v[k], p.v[i]);
    EXPECT_EQ(v.omega[k], p.omega[i]);
    EXPECT_EQ(v.radius[k], p.radius[i]);
    EXPECT_EQ(v.material[k], 0);
    EXPECT_EQ(f.x[k], p.x[i]);
    EXPECT_EQ(f.v[k], p.v[i]);
    EXPECT_EQ(f.omega[k], p.omega[i]);
    EXPECT_EQ(f.radius[k], p.radius[i]);
  }
  // damaged files are input errors naming the file
  std::string text;
  {
    std::ifstream in(dir / "a.vtp", std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  io::write_file_atomic(dir / "cut.vtp", text.substr(0, text.size() - 100));
  EXPECT_THROW(read_vtp((dir / "cut.vtp").string()), io::InputError);
  io::write_file_atomic(dir / "bad.vtp", "<VTKFile type=\"UnstructuredGrid\">");
  EXPECT_THROW(read_vtp((dir / "bad.vtp").string()), io::InputError);
  fs::remove_all(dir);
}

TEST(analysis_readers, NearestFrame) {
  const std::vector<FrameRef> f = {{0, 0.0, "a"}, {1000, 1e-5, "b"}, {5000, 5e-5, "c"}};
  EXPECT_EQ(nearest_frame(f, 2000, true, 1e-5, "run").path, "b");
  EXPECT_EQ(nearest_frame(f, 4000, true, 1e-5, "run").path, "c");
  EXPECT_EQ(nearest_frame(f, 0.4, false, 1e-5, "run").path, "a");
  EXPECT_EQ(nearest_frame(f, 3.1, false, 1e-5, "run").path, "c");
  EXPECT_THROW(nearest_frame({}, 1, true, 1e-5, "run"), io::InputError);
  EXPECT_THROW(nearest_frame(f, 1, false, 0.0, "run"), io::InputError);
  // outside the frames by more than half the largest gap (2000 steps, 2 t*): refused
  EXPECT_EQ(nearest_frame(f, 7000, true, 1e-5, "run").path, "c");
  EXPECT_THROW(nearest_frame(f, 7001, true, 1e-5, "run"), io::InputError);
  EXPECT_THROW(nearest_frame(f, 50.0, false, 1e-5, "run"), io::InputError);
  EXPECT_THROW(nearest_frame(f, -2.5, false, 1e-5, "run"), io::InputError);
  EXPECT_THROW(nearest_frame(f, std::nan(""), false, 1e-5, "run"), io::InputError);
}

// ---------------------------------------------------------------------------------------------
// The whole chain on a tiny run folder: analyse the hex ring written as a run

TEST(analysis_run, HexRingRunFolder) {
  const HexRing h = make_hex_ring();
  const fs::path dir = temp_dir("run");
  Case c = h.c;
  c.time.steps.reset();
  c.time.end_tstar = 1.0;
  io::write_file_atomic(dir / "case.resolved.yaml", io::write_case_yaml(c));
  {
    std::ofstream f(dir / "final_state.csv");
    f << "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n";
    for (std::size_t i = 0; i < h.s.size(); ++i)
      f << fmt::format("{},{:.17g},{:.17g},{:.17g},0,0,0,0,0,0,{:.17g},particle\n", h.s.id[i], h.s.x[i].x(), h.s.x[i].y(),
                       h.s.x[i].z(), h.s.radius[i]);
    std::ofstream e(dir / "energy.csv");
    e << "step,time,t_over_tstar,kinetic_energy,kinetic_energy_translational,kinetic_energy_rotational,pair_contacts,wall_contacts\n";
    for (int i = 0; i <= 100; ++i) e << fmt::format("{},{},{},1e-6,1e-6,0,0,0\n", i, i * 2e-6, i * 0.01);
  }
  const RunAnalysis r = analyze_run(dir.string(), FrameChoice{}, Options{}, EquilibriumOptions{});
  EXPECT_EQ(r.a.layer.layers_peaks, 2);
  EXPECT_FALSE(r.eq.reached);  // 1 t* of history is shorter than two windows
  write_analysis(r, (dir / "analysis").string());
  for (const char* name : {"analysis.json", "metrics.csv", "profiles.csv", "clusters.csv", "coordination.csv",
                           "impacts_speed.csv", "impacts_angle.csv", "energy_regions.csv", "state.csv"})
    EXPECT_TRUE(fs::is_regular_file(dir / "analysis" / name)) << name;
  const std::vector<Metric> m = read_metrics_csv((dir / "analysis" / "metrics.csv").string());
  auto get = [&](const std::string& key) {
    for (const Metric& x : m)
      if (x.key == key) return x;
    ADD_FAILURE() << key;
    return Metric{};
  };
  EXPECT_DOUBLE_EQ(get("coordination").value, 9.0);
  EXPECT_TRUE(get("pair_contacts").integer);
  EXPECT_EQ(get("pair_contacts").value, 9.0 * static_cast<double>(h.s.size()) / 2.0);
  EXPECT_NEAR(get("layers_h90").value, 2.0, 0.02);
  EXPECT_TRUE(std::isnan(get("plateau_t_over_tstar").value));
  // a missing folder and a folder that is not a run are input errors
  EXPECT_THROW(analyze_run((dir / "nope").string(), FrameChoice{}, Options{}, EquilibriumOptions{}), io::InputError);
  EXPECT_THROW(analyze_run((dir / "analysis").string(), FrameChoice{}, Options{}, EquilibriumOptions{}), io::InputError);
  EXPECT_THROW(analyze_run(dir.string(), FrameChoice{FrameChoice::Kind::step, 0}, Options{}, EquilibriumOptions{}),
               io::InputError);  // no frames
  fs::remove_all(dir);
}
