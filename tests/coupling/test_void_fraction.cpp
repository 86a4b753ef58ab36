// Void fraction: the particles' volume is conserved on the cells (sum (1 - alpha) V = sum V_p) for
// both models, on a Cartesian box and on the cylinder slice with particles at the wall; the
// 'divided' split puts the right share into each cell; the kernel smoothing of the solid volume is its
// formula, keeps the volume, and turns a point solid into the filter's Gaussian.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coupling_test_support.hpp"
#include "slagdem/coupling/void_fraction.hpp"

namespace slagdem::coupling {
namespace {

struct Cloud {
  std::vector<Vec3> x, v;
  std::vector<double> r, m;
  ParticleArrays view() const { return test::particle_arrays(x, v, r, m); }
  void add(const Vec3& xi, double ri) {
    x.push_back(xi);
    v.push_back(Vec3::Zero());
    r.push_back(ri);
    m.push_back(1.0);
  }
  double volume() const {
    double s = 0.0;
    for (double ri : r) s += 4.0 / 3.0 * 3.14159265358979323846 * ri * ri * ri;
    return s;
  }
};

double solid_on_cells(const CellMesh& mesh, const VoidFraction& vf) {
  double s = 0.0;
  for (std::size_t c = 0; c < mesh.n_cells(); ++c) s += (1.0 - vf.alpha[c]) * mesh.cell_volume(static_cast<CellId>(c));
  return s;
}

TEST(VoidFraction, ModelNames) {
  EXPECT_EQ(parse_void_fraction_model("centre"), VoidFractionModel::Centre);
  EXPECT_EQ(parse_void_fraction_model("divided"), VoidFractionModel::Divided);
  try {
    parse_void_fraction_model("center");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("centre"), std::string::npos);
    EXPECT_NE(m.find("divided"), std::string::npos);
  }
}

TEST(VoidFraction, DividedPointsAreEqualVolumeMedians) {
  const auto& p = divided_unit_points();
  ASSERT_EQ(p.size(), 29u);
  EXPECT_EQ(p[0], Vec3::Zero());
  Vec3 sum = Vec3::Zero();
  int inner = 0, outer = 0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    sum += p[k];
    const double r = p[k].norm();
    if (std::abs(r - std::cbrt(8.0 / 29.0)) < 1e-15) ++inner;
    if (std::abs(r - std::cbrt(22.0 / 29.0)) < 1e-15) ++outer;
  }
  EXPECT_EQ(inner, 14);
  EXPECT_EQ(outer, 14);
  EXPECT_LT(sum.norm(), 1e-14);  // symmetric: the split does not shift the centre of volume
}

TEST(VoidFraction, VolumeConservedOnPeriodicAndBoundedBoxes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (bool periodic : {true, false}) {
    const CartesianMesh mesh(Vec3(0, 0, 0), Vec3(2e-3, 1.5e-3, 1e-3), {5, 4, 3}, {periodic, periodic, periodic});
    Cloud cl;
    for (int i = 0; i < 500; ++i) {
      const double r = 5e-5 + 1e-4 * u01(rng);
      cl.add(Vec3(2e-3 * u01(rng), 1.5e-3 * u01(rng), 1e-3 * u01(rng)), r);
    }
    for (auto model : {VoidFractionModel::Centre, VoidFractionModel::Divided}) {
      VoidFraction vf;
      compute_void_fraction(mesh, model, cl.view(), vf);
      EXPECT_NEAR(solid_on_cells(mesh, vf) / cl.volume(), 1.0, 1e-10) << to_string(model) << " periodic=" << periodic;
      if (model == VoidFractionModel::Divided && !periodic) {
        EXPECT_GT(vf.reassigned_points, 0u);
      }
      if (periodic) {
        EXPECT_EQ(vf.reassigned_points, 0u);
      }
    }
  }
}

TEST(VoidFraction, VolumeConservedOnTheCylinderWithParticlesAtTheWall) {
  const double R = 0.02, rp = 1e-4;
  const CylinderSliceMesh mesh(R, 0.0, 1e-3, 20, 64, 2);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Cloud cl;
  for (int i = 0; i < 3000; ++i) {
    // half of them pressed into the wall by 0.4 R_p (the DEM stops at 0.5 R_p), the rest anywhere
    const double rho = (i % 2 == 0) ? R - 0.6 * rp : (R - rp) * std::sqrt(u01(rng));
    const double th = 2.0 * 3.14159265358979323846 * u01(rng);
    cl.add(Vec3(rho * std::cos(th), rho * std::sin(th), 1e-3 * u01(rng)), rp);
  }
  double cell_sum = 0.0;
  for (std::size_t c = 0; c < mesh.n_cells(); ++c) cell_sum += mesh.cell_volume(static_cast<CellId>(c));
  EXPECT_NEAR(cell_sum / (3.14159265358979323846 * R * R * 1e-3), 1.0, 1e-13);
  for (auto model : {VoidFractionModel::Centre, VoidFractionModel::Divided}) {
    VoidFraction vf;
    compute_void_fraction(mesh, model, cl.view(), vf);
    EXPECT_NEAR(solid_on_cells(mesh, vf) / cl.volume(), 1.0, 1e-10) << to_string(model);
    EXPECT_GT(vf.min_alpha, 0.0);
    if (model == VoidFractionModel::Divided) {
      // at least one outer-shell point of each wall particle is beyond the wall (every direction is
      // within 36.2 degrees of one of the 14, and 0.912 cos 36.2 deg = 0.736 > 0.6)
      EXPECT_GE(vf.reassigned_points, 1500u);
    }
  }
}

TEST(VoidFraction, SharesOfAParticleAtACellFace) {
  // cells of 1 mm; a particle centred just left of the face x = 1 mm between cells 0 and 1
  const CartesianMesh mesh(Vec3(0, 0, 0), Vec3(2e-3, 1e-3, 1e-3), {2, 1, 1}, {false, false, false});
  Cloud cl;
  cl.add(Vec3(1e-3 - 1e-12, 5e-4, 5e-4), 1e-4);
  const double vp = cl.volume(), vc = 1e-9;
  VoidFraction vf;
  compute_void_fraction(mesh, VoidFractionModel::Centre, cl.view(), vf);
  EXPECT_NEAR(vf.solid_volume[0] / vp, 1.0, 1e-15);
  EXPECT_EQ(vf.solid_volume[1], 0.0);
  EXPECT_NEAR((1.0 - vf.alpha[0]) * vc / vp, 1.0, 1e-12);
  compute_void_fraction(mesh, VoidFractionModel::Divided, cl.view(), vf);
  // points with a +x component: the +x axis and 4 diagonals in each of 2 shells = 10 of 29
  EXPECT_NEAR(vf.solid_volume[1] / vp, 10.0 / 29.0, 1e-14);
  EXPECT_NEAR(vf.solid_volume[0] / vp, 19.0 / 29.0, 1e-14);
  EXPECT_EQ(vf.particle_cell[0], 0);
}

TEST(VoidFraction, ParticleOutsideTheMeshIsAnError) {
  const CylinderSliceMesh mesh(0.02, 0.0, 1e-3, 4, 8, 1);
  Cloud cl;
  cl.add(Vec3(0.0, 0.0, 5e-4), 1e-4);
  cl.add(Vec3(0.0201, 0.0, 5e-4), 1e-4);
  VoidFraction vf;
  try {
    compute_void_fraction(mesh, VoidFractionModel::Divided, cl.view(), vf);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("particle 1"), std::string::npos) << e.what();
  }
}

// The smoothed solid volume of a direct evaluation of KernelSmoothing's formula (every pair of cells,
// every image within reach; no buckets).
std::vector<double> smoothed_directly(const CellMesh& mesh, double sigma, const std::vector<double>& s) {
  const std::size_t n = mesh.n_cells();
  const double cut2 = 9.0 * sigma * sigma;
  std::vector<Vec3> images{Vec3::Zero()};
  for (const Vec3& t : mesh.periodic_translations()) {
    std::vector<Vec3> more;
    for (const Vec3& b : images)
      for (int k = -20; k <= 20; ++k) more.push_back(b + static_cast<double>(k) * t);
    images.swap(more);
  }
  std::vector<double> out(n, 0.0), g(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3 xj = mesh.cell_centre(static_cast<CellId>(j));
    double norm = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      g[i] = 0.0;
      for (const Vec3& t : images) {
        const double d2 = (mesh.cell_centre(static_cast<CellId>(i)) - xj - t).squaredNorm();
        if (d2 < cut2) g[i] += std::exp(-d2 / (2.0 * sigma * sigma));
      }
      norm += mesh.cell_volume(static_cast<CellId>(i)) * g[i];
    }
    for (std::size_t i = 0; i < n; ++i) out[i] += mesh.cell_volume(static_cast<CellId>(i)) * g[i] / norm * s[j];
  }
  return out;
}

double total(const std::vector<double>& v) {
  double t = 0.0;
  for (double x : v) t += x;
  return t;
}

// On the cylinder slice (cells of unequal volume, periodic in z with two layers, so that images count)
// the smoothed solid volume is the formula's, and the solid volume is kept.
TEST(VoidFractionSmoothing, IsTheKernelFormulaOnTheCylinderSlice) {
  const CylinderSliceMesh mesh(0.02, 0.0, 1e-3, 12, 24, 2);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<double> s(mesh.n_cells());
  for (std::size_t c = 0; c < s.size(); ++c) s[c] = u01(rng) < 0.3 ? u01(rng) * mesh.cell_volume(static_cast<CellId>(c)) : 0.0;
  for (const double sigma : {3.7e-4, 1.3e-3, 4.1e-3}) {  // (no centre at exactly 3 sigma from another)
    const KernelSmoothing sm(mesh, sigma);
    std::vector<double> got = s;
    sm.apply(got);
    const std::vector<double> want = smoothed_directly(mesh, sigma, s);
    double worst = 0.0;
    for (std::size_t c = 0; c < s.size(); ++c) {
      EXPECT_GE(got[c], 0.0);
      worst = std::max(worst, std::abs(got[c] - want[c]) / mesh.cell_volume(static_cast<CellId>(c)));
    }
    EXPECT_LT(worst, 1e-12) << "sigma " << sigma;
    EXPECT_NEAR(total(got) / total(s), 1.0, 1e-13) << "sigma " << sigma;
  }
}

// A point solid volume on a uniform periodic mesh becomes the Gaussian of the filter: the solid
// fraction falls as exp(-d^2 / (2 sigma^2)) with the distance d of the cell centres, its peak is
// S / sum_k V_k G (the Gaussian's integral (2 pi sigma^2)^(3/2) times 0.970709, the share of a 3-D
// Gaussian within 3 sigma, up to the lattice's discretisation), the same across the periodic faces
// as inside, and a uniform solid fraction stays uniform.
TEST(VoidFractionSmoothing, PointSolidBecomesTheFiltersGaussian) {
  const double h = 2.5e-4, sigma = 5.3e-4;  // 16 cells of h ~ sigma / 2 per side (no centre at exactly 3 sigma)
  const int n = 16;
  const CartesianMesh mesh(Vec3(0, 0, 0), Vec3(n * h, n * h, n * h), {n, n, n}, {true, true, true});
  const KernelSmoothing sm(mesh, sigma);
  const double vc = h * h * h, S = 1e-12;
  std::vector<double> s(mesh.n_cells(), 0.0);
  const CellId j = mesh.index(0, 5, 7);  // on the x = 0 face: its kernel reaches across it
  s[static_cast<std::size_t>(j)] = S;
  sm.apply(s);
  const double peak = s[static_cast<std::size_t>(j)] / vc;
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(peak * std::pow(2.0 * pi * sigma * sigma, 1.5) * 0.970709 / S, 1.0, 0.03);
  for (const auto& [i, jj, k] : {std::array<int, 3>{1, 5, 7}, {n - 1, 5, 7}, {2, 6, 7}, {n - 2, 4, 8}, {0, 5, 10}, {3, 3, 5}}) {
    const Vec3 d((i > n / 2 ? i - n : i) * h, (jj - 5) * h, (k - 7) * h);
    EXPECT_NEAR(s[static_cast<std::size_t>(mesh.index(i, jj, k))] / vc / peak, std::exp(-d.squaredNorm() / (2.0 * sigma * sigma)), 1e-12)
        << i << " " << jj << " " << k;
  }
  EXPECT_EQ(s[static_cast<std::size_t>(mesh.index(8, 5, 7))], 0.0);  // 8 cells = 3.8 sigma away: beyond the kernel
  std::vector<double> u(mesh.n_cells(), 0.3 * vc);
  sm.apply(u);
  for (double x : u) ASSERT_NEAR(x / vc, 0.3, 1e-13);
}

// A kernel width that is not a length > 0 is refused.
TEST(VoidFractionSmoothing, RefusesAWidthThatIsNotALength) {
  const CartesianMesh mesh(Vec3(0, 0, 0), Vec3(1e-3, 1e-3, 1e-3), {2, 2, 2}, {false, false, true});
  for (const double bad : {0.0, -1e-3, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(KernelSmoothing(mesh, bad), std::invalid_argument) << bad;
}

// compute_void_fraction with a smoothing: alpha is that of the smoothed solid volume, which keeps
// the particles' volume.
TEST(VoidFractionSmoothing, AlphaOfTheSmoothedSolid) {
  const CylinderSliceMesh mesh(0.02, 0.0, 1e-3, 16, 48, 1);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Cloud cl;
  for (int i = 0; i < 4000; ++i) {
    const double rho = 0.004 * std::sqrt(u01(rng)), th = 6.283185307179586 * u01(rng);
    cl.add(Vec3(rho * std::cos(th), rho * std::sin(th), 1e-3 * u01(rng)), 5e-5);
  }
  const KernelSmoothing sm(mesh, 1.3e-3);
  VoidFraction raw, smooth;
  compute_void_fraction(mesh, VoidFractionModel::Divided, cl.view(), raw);
  compute_void_fraction(mesh, VoidFractionModel::Divided, cl.view(), smooth, nullptr, &sm);
  std::vector<double> want = raw.solid_volume;
  sm.apply(want);
  for (std::size_t c = 0; c < mesh.n_cells(); ++c)
    ASSERT_NEAR(1.0 - smooth.alpha[c], want[c] / mesh.cell_volume(static_cast<CellId>(c)), 1e-15);
  EXPECT_NEAR(solid_on_cells(mesh, smooth) / cl.volume(), 1.0, 1e-12);
  EXPECT_GT(smooth.min_alpha, raw.min_alpha);
  EXPECT_EQ(smooth.particle_cell, raw.particle_cell);
}

}  // namespace
}  // namespace slagdem::coupling
