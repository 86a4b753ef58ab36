// Void fraction: the particles' volume is conserved on the cells (sum (1 - alpha) V = sum V_p) for
// both models, on a Cartesian box and on the cylinder slice with particles at the wall; the
// 'divided' split puts the right share into each cell.
#include <cmath>
#include <random>
#include <string>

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

}  // namespace
}  // namespace slagdem::coupling
