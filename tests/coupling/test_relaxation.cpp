// One particle in a uniform gas stream relaxes as the ODE of each drag law predicts:
//     m dv/dt = beta_eff(|u - v|) (u - v),   beta_eff = beta (model A) or beta / alpha (model B),
// integrated through the coupling loop (one-way, a frozen stream, the DEM's explicit kick-drift
// update) and compared with a classical RK4 solution of the ODE with 1e-5 s steps and the
// hand-written literature beta (coupling_test_support.hpp). Required: within 0.5 %.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "coupling_test_support.hpp"

namespace slagdem::coupling {
namespace {

using namespace test;

struct Result {
  double max_rel_error = 0.0;  // max over the checkpoints of |v - v_ref| / |u - v_ref|
  double final_slip_ratio = 0.0;
};

// RK4 for the slip w = u - v: dw/dt = -beta_eff(|w|) w / m.
Vec3 rk4_slip(const std::string& law, InteractionModel model, double alpha, double m, Vec3 w, double t_end,
              double h) {
  auto rhs = [&](const Vec3& s) {
    const double b = effective_beta(model, ref_beta(law, 2.0 * kRadius, s.norm(), alpha), alpha);
    return Vec3(-b / m * s);
  };
  const long steps = std::lround(t_end / h);
  for (long k = 0; k < steps; ++k) {
    const Vec3 k1 = rhs(w), k2 = rhs(w + 0.5 * h * k1), k3 = rhs(w + 0.5 * h * k2), k4 = rhs(w + h * k3);
    w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return w;
}

Result relax(const std::string& law, InteractionModel model, double box, double dt, int n_sub,
             double t_end, int checkpoints) {
  // one particle in a one-cell periodic box: alpha = 1 - V_p / box^3 stays fixed ("centre")
  const CartesianMesh mesh(Vec3::Zero(), Vec3::Constant(box), {1, 1, 1}, {true, true, true});
  const double vp = 4.0 / 3.0 * kPiT * kRadius * kRadius * kRadius;
  const double m = kRhoP * vp;
  const double alpha = 1.0 - vp / (box * box * box);
  const Vec3 u(2.0, 0.0, 0.0), v0(-0.5, 0.3, 0.1);
  KickDriftDem dem;
  dem.add(Vec3::Constant(box / 2), v0, kRadius, m);
  FrozenGas gas({u});
  CouplingSettings s;
  s.drag_law = law;
  s.model = model;
  s.void_fraction = VoidFractionModel::Centre;
  s.two_way = false;
  s.dem_dt = dt;
  s.dem_steps_per_gas_step = n_sub;
  CouplingLoop loop(mesh, s, dem, gas);
  EXPECT_NEAR(loop.void_fraction().alpha[0], alpha, 1e-15);
  Result r;
  const double t_gas = loop.gas_dt();
  const long intervals = std::lround(t_end / t_gas);
  const long every = intervals / checkpoints;
  Vec3 w_ref = u - v0;
  for (long k = 1; k <= intervals; ++k) {
    loop.advance();
    if (k % every == 0) {
      w_ref = rk4_slip(law, model, alpha, m, w_ref, every * t_gas, 1e-5 < every * t_gas ? 1e-5 : every * t_gas);
      const Vec3 v_ref = u - w_ref;
      r.max_rel_error = std::max(r.max_rel_error, (dem.v[0] - v_ref).norm() / w_ref.norm());
    }
  }
  r.final_slip_ratio = w_ref.norm() / (u - v0).norm();
  return r;
}

class Relaxation : public ::testing::TestWithParam<std::string> {};

TEST_P(Relaxation, MatchesTheOdeInBothModels) {
  const std::string law = GetParam();
  for (auto model : {InteractionModel::B, InteractionModel::A}) {
    // box 0.4 mm: alpha = 0.9346 (Gidaspow: Wen-Yu branch); 0.05 s ~ 1-3 relaxation times
    const Result r = relax(law, model, 4e-4, 1e-6, 100, 0.05, 10);
    EXPECT_LT(r.max_rel_error, 5e-3) << law << " model " << to_string(model);
    EXPECT_LT(r.final_slip_ratio, 0.5) << "the particle must actually relax in the window";
    std::printf("[ relax    ] %-16s model %s  max |v - v_ref| / |u - v_ref| = %.2e  (slip left %.3f)\n",
                law.c_str(), to_string(model), r.max_rel_error, r.final_slip_ratio);
  }
}

INSTANTIATE_TEST_SUITE_P(AllLaws, Relaxation, ::testing::ValuesIn(drag_law_names()));  // the registry

TEST(RelaxationDense, GidaspowErgunBranch) {
  // box 0.2558 mm: alpha = 0.75 < 0.8, the Ergun branch
  const double vp = 4.0 / 3.0 * kPiT * kRadius * kRadius * kRadius, box = std::cbrt(vp / 0.25);
  for (auto model : {InteractionModel::B, InteractionModel::A}) {
    const Result r = relax("Gidaspow", model, box, 1e-6, 100, 0.02, 10);
    EXPECT_LT(r.max_rel_error, 5e-3) << to_string(model);
    std::printf("[ relax    ] Gidaspow (Ergun)  model %s  max rel error %.2e (slip left %.3f)\n",
                to_string(model), r.max_rel_error, r.final_slip_ratio);
  }
}

TEST(RelaxationRealisticStep, DiFeliceAtTheDemStepOfTheStudy) {
  // the DEM's own step 1e-8 s, 100 DEM steps per gas step, 0.01 s (1e6 steps)
  const Result r = relax("DiFelice", InteractionModel::B, 4e-4, 1e-8, 100, 0.01, 5);
  EXPECT_LT(r.max_rel_error, 5e-3);
  std::printf("[ relax    ] DiFelice dt = 1e-8 s  max rel error %.2e (slip left %.3f)\n", r.max_rel_error,
              r.final_slip_ratio);
}

}  // namespace
}  // namespace slagdem::coupling
