// The coupling loop hands the gas what it takes from the particles, over every coupling interval: the
// momentum drag gives the particles (measured from their velocities, the drag sub-steps and the
// end-of-interval kick included) equals the momentum the exchange term takes from a cell-wise mock gas
// (measured from the velocities it solved for, sum of rho_g alpha V du over cells), to 1e-8 relative;
// for every drag law, both interaction models, both void fraction models and both interpolations, on a
// periodic box with particles crossing cells and on the cylinder slice. The mock gas applies the
// exchange term as written, so this checks the loop, not a gas solver: that slagdemFoam's equation
// applies it is the independent test openfoam_coupled_MomentumConservation (tests/openfoam).
// One-way coupling leaves the gas alone. K_sl and U_s have the values of their definition, also
// through the kernel smoothing.
#include <cmath>
#include <ostream>
#include <random>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "coupling_test_support.hpp"

namespace slagdem::coupling {

// readable parameter values in the test names that CTest lists
void PrintTo(InteractionModel m, std::ostream* os) { *os << "model " << to_string(m); }
void PrintTo(VoidFractionModel m, std::ostream* os) { *os << to_string(m); }
void PrintTo(Interpolation m, std::ostream* os) { *os << to_string(m); }

namespace {

using namespace test;

double particle_mass() { return kRhoP * 4.0 / 3.0 * kPiT * kRadius * kRadius * kRadius; }

Vec3 gas_momentum(const CellMesh& mesh, const std::vector<Vec3>& u, const std::vector<double>& alpha) {
  Vec3 s = Vec3::Zero();
  for (std::size_t c = 0; c < u.size(); ++c) s += kRho * alpha[c] * mesh.cell_volume(static_cast<CellId>(c)) * u[c];
  return s;
}

struct Worst {
  double balance = 0.0;  // |dP_particles + dP_gas| / |dP_gas|, measured
  double report = 0.0;   // the loop's own P and G against the measured ones
  double kick = 0.0;     // |kicks| / |dP_gas|: the end-of-interval kick is not negligible
};

// Run `intervals` coupling intervals and check the balance of each.
Worst run_and_check(const CellMesh& mesh, KickDriftDem& dem, CellwiseGas& gas, const CouplingSettings& s,
                    int intervals) {
  CouplingLoop loop(mesh, s, dem, gas);
  Worst worst;
  for (int k = 0; k < intervals; ++k) {
    const Vec3 p0 = dem.momentum();
    const std::vector<Vec3> u0 = gas.u();
    const IntervalReport rep = loop.advance();
    const Vec3 dp = dem.momentum() - p0;
    // the gas's momentum change with the alpha it was given for this step
    const Vec3 dg = gas_momentum(mesh, gas.u(), gas.last_alpha()) - gas_momentum(mesh, u0, gas.last_alpha());
    const double scale = dg.norm();
    EXPECT_GT(scale, 0.0);
    worst.balance = std::max(worst.balance, (dp + dg).norm() / scale);
    worst.report = std::max({worst.report, (rep.particle_drag_impulse - dp).norm() / scale,
                             (rep.gas_exchange - dg).norm() / scale});
    worst.kick = std::max(worst.kick, (rep.particle_drag_impulse - rep.dem_impulse).norm() / scale);
  }
  return worst;
}

// 400 particles in the cylinder slice rho < R, 0 <= z < h: a quarter pressed into the wall, the rest
// within rho < inner; azimuthal and axial motion only, so that none leaves in the few intervals run.
KickDriftDem slice_particles(double R, double h, double inner) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0), sym(-1.0, 1.0);
  KickDriftDem dem;
  for (int i = 0; i < 400; ++i) {
    const double rho = (i % 4 == 0) ? R - 0.7 * kRadius : inner * std::sqrt(u01(rng));
    const double th = 2.0 * kPiT * u01(rng);
    const Vec3 er(std::cos(th), std::sin(th), 0.0), et(-std::sin(th), std::cos(th), 0.0);
    dem.add(rho * er + Vec3(0, 0, h * u01(rng)), 0.05 * sym(rng) * et + Vec3(0, 0, 0.05 * sym(rng)), kRadius,
            particle_mass());
  }
  return dem;
}

// A swirl u_theta = 10 m/s * r / R plus an axial part, on the cells.
std::vector<Vec3> slice_swirl(const CellMesh& mesh, double R) {
  std::vector<Vec3> u(mesh.n_cells());
  for (std::size_t c = 0; c < u.size(); ++c) {
    const Vec3 xc = mesh.cell_centre(static_cast<CellId>(c));
    u[c] = 10.0 / R * Vec3(-xc.y(), xc.x(), 0.0) + Vec3(0, 0, 0.3);
  }
  return u;
}

using Combo = std::tuple<std::string, InteractionModel, VoidFractionModel, Interpolation>;
class TwoWayBalance : public ::testing::TestWithParam<Combo> {};

TEST_P(TwoWayBalance, LoopGivesTheGasWhatItTakesFromTheParticles) {
  const auto [law, model, vfm, interp] = GetParam();
  // periodic box of 3 x 3 x 3 cells of 1 mm, 200 particles moving fast enough to cross cells
  const CartesianMesh mesh(Vec3::Zero(), Vec3::Constant(3e-3), {3, 3, 3}, {true, true, true});
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0), sym(-1.0, 1.0);
  KickDriftDem dem;
  for (int i = 0; i < 200; ++i)
    dem.add(Vec3(3e-3 * u01(rng), 3e-3 * u01(rng), 3e-3 * u01(rng)), Vec3(3 * sym(rng), 3 * sym(rng), 3 * sym(rng)),
            kRadius, particle_mass());
  std::vector<Vec3> u(mesh.n_cells());
  for (auto& ui : u) ui = Vec3(2.0, -1.0, 0.5) + Vec3(sym(rng), sym(rng), sym(rng));
  CellwiseGas gas(u, kRho);
  CouplingSettings s;
  s.drag_law = law;
  s.model = model;
  s.void_fraction = vfm;
  s.interpolation = interp;
  s.two_way = true;
  s.dem_dt = 1e-5;
  s.dem_steps_per_gas_step = 20;  // dt_g = 2e-4 s: a particle at 3 m/s moves 0.6 mm per interval
  const Worst w = run_and_check(mesh, dem, gas, s, 12);
  EXPECT_LT(w.balance, 1e-8);
  EXPECT_LT(w.report, 1e-8);
  EXPECT_GT(w.kick, 1e-6);  // the bookkeeping is exact only with the kick: it is not a no-op here
  std::printf("[ balance  ] %-16s %s %-8s %-9s  |dP + dG| / |dG| = %.1e  report %.1e  kick %.1e\n", law.c_str(),
              to_string(model), to_string(vfm), to_string(interp), w.balance, w.report, w.kick);
}

INSTANTIATE_TEST_SUITE_P(
    AllCombinations, TwoWayBalance,
    ::testing::Combine(::testing::ValuesIn(drag_law_names()),  // the registry
                       ::testing::Values(InteractionModel::A, InteractionModel::B),
                       ::testing::Values(VoidFractionModel::Centre, VoidFractionModel::Divided),
                       ::testing::Values(Interpolation::Cell, Interpolation::Trilinear)),
    [](const ::testing::TestParamInfo<Combo>& info) {
      return std::get<0>(info.param) + "_model" + to_string(std::get<1>(info.param)) + "_" +
             to_string(std::get<2>(info.param)) + "_" + to_string(std::get<3>(info.param));
    });

TEST(TwoWayBalanceCylinder, SwirlingSliceWithParticlesAtTheWall) {
  const double R = 0.02, h = 1e-3;
  const CylinderSliceMesh mesh(R, 0.0, h, 10, 32, 2);
  KickDriftDem dem = slice_particles(R, h, R - 2 * kRadius);
  CellwiseGas gas(slice_swirl(mesh, R), kRho);
  CouplingSettings s;  // the defaults: DiFelice, model B, divided, cell value
  s.dem_dt = 1e-6;
  s.dem_steps_per_gas_step = 50;
  const Worst w = run_and_check(mesh, dem, gas, s, 5);
  EXPECT_LT(w.balance, 1e-8);
  EXPECT_LT(w.report, 1e-8);
  for (const Vec3& x : dem.x) ASSERT_LT(std::hypot(x.x(), x.y()), R);
  std::printf("[ balance  ] cylinder slice, defaults  |dP + dG| / |dG| = %.1e  report %.1e  kick %.1e\n", w.balance,
              w.report, w.kick);
}

// With the kernel smoothing every transfer goes through the kernel of the particle's cell (spread
// sums, averaged velocity, averaged kick): the balance stays exact on the cylinder slice, and the
// exchange reaches cells that hold no particle.
TEST(KernelExchange, BalancesOnTheSliceAndSpreadsTheExchange) {
  const double R = 0.02, h = 1e-3;
  const CylinderSliceMesh mesh(R, 0.0, h, 10, 32, 2);
  const KickDriftDem dem = slice_particles(R, h, 0.5 * R);
  const std::vector<Vec3> u = slice_swirl(mesh, R);
  for (const double sigma : {0.0, 3e-3}) {
    KickDriftDem d = dem;
    CellwiseGas gas(u, kRho);
    CouplingSettings s;
    s.dem_dt = 1e-6;
    s.dem_steps_per_gas_step = 50;
    s.smoothing_length = sigma;
    const Worst w = run_and_check(mesh, d, gas, s, 5);
    EXPECT_LT(w.balance, 1e-8) << sigma;
    EXPECT_LT(w.report, 1e-8) << sigma;
    EXPECT_GT(w.kick, 1e-6) << sigma;
    CouplingLoop loop(mesh, s, d, gas);
    loop.advance();
    std::size_t with_k = 0, with_particles = 0;
    std::vector<int> held(mesh.n_cells(), 0);
    for (const Vec3& x : d.x) held[static_cast<std::size_t>(mesh.find_cell(x))] = 1;
    for (std::size_t c = 0; c < mesh.n_cells(); ++c) {
      with_k += loop.exchange().K[c] > 0.0;
      with_particles += held[c];
    }
    if (sigma == 0.0) EXPECT_EQ(with_k, with_particles);
    else EXPECT_GT(with_k, with_particles + 50) << with_k << " " << with_particles;
  }
}

// A particle too heavy to change its velocity v, in the middle of a periodic box of 1 mm cells with a
// gas velocity that varies from cell to cell: it feels beta (u~ - v), u~ = sum_i w_ic u_i the kernel
// average around its cell c, and each cell i gets K_i V_i dt_g = w_ic beta dt_g and
// U_s,i = u_i - (u~ - v), so that sum_i K_i V_i (U_s,i - u_i) dt_g = -beta (u~ - v) dt_g.
TEST(KernelExchange, AHeavyParticlesExchangeIsItsKernel) {
  const CartesianMesh mesh(Vec3::Zero(), Vec3(5e-3, 5e-3, 1e-3), {5, 5, 1}, {true, true, true});
  const KernelSmoothing kernel(mesh, 7e-4);
  const Vec3 v(0.4, -0.2, 0.1);
  KickDriftDem dem;
  dem.add(Vec3(2.5e-3, 2.5e-3, 5e-4), v, kRadius, 1e12);
  std::vector<Vec3> u(mesh.n_cells());
  for (std::size_t c = 0; c < u.size(); ++c) u[c] = Vec3(2.0 + 0.3 * static_cast<double>(c % 5), 0.1 * static_cast<double>(c / 5), -0.5);
  CellwiseGas gas(u, kRho);
  CouplingSettings s;
  s.drag_law = "SchillerNaumann";
  s.void_fraction = VoidFractionModel::Centre;
  s.dem_dt = 1e-6;
  s.dem_steps_per_gas_step = 10;
  s.smoothing_length = 7e-4;
  CouplingLoop loop(mesh, s, dem, gas);
  const CellId c = mesh.index(2, 2, 0);
  const KernelSmoothing::Column col = kernel.column(c);
  ASSERT_GT(col.size, 5u);
  Vec3 ut = Vec3::Zero();
  double w_cc = 0.0;
  for (std::size_t q = 0; q < col.size; ++q) {
    ut += col.weight[q] * u[static_cast<std::size_t>(col.cell[q])];
    if (col.cell[q] == c) w_cc = col.weight[q];
  }
  const double vc = 1e-9, alpha = 1.0 - w_cc * 4.0 / 3.0 * kPiT * std::pow(kRadius, 3) / vc;
  loop.advance();
  const double beta = effective_beta(s.model, ref_beta("SchillerNaumann", 2 * kRadius, (ut - v).norm(), alpha), alpha);
  const ExchangeFields& ex = loop.exchange();
  EXPECT_NEAR(ex.alpha[static_cast<std::size_t>(c)], alpha, 1e-15);
  std::vector<double> weight(mesh.n_cells(), 0.0);
  for (std::size_t q = 0; q < col.size; ++q) weight[static_cast<std::size_t>(col.cell[q])] = col.weight[q];
  for (std::size_t i = 0; i < mesh.n_cells(); ++i) {
    if (weight[i] == 0.0) {
      EXPECT_EQ(ex.K[i], 0.0) << i;
      continue;
    }
    EXPECT_NEAR(ex.K[i] * vc / (weight[i] * beta), 1.0, 1e-10) << i;
    EXPECT_LT((ex.Us[i] - (u[i] - (ut - v))).norm(), 1e-9) << i;
  }
}

// The drag evaluated once per M = 25 DEM steps (held for the 25 steps): momentum still balances
// exactly, and the particles end within 1e-3 of the every-step result (the drag changes by
// M dt / tau_p ~ 1e-3 between evaluations here: tau_p ~ 0.02 s at 3 m/s slip, M dt = 2.5e-5 s).
TEST(DragEvery, HeldDragBalancesAndStaysCloseToEveryStep) {
  const CartesianMesh mesh(Vec3::Zero(), Vec3(3e-3, 3e-3, 3e-3), {3, 3, 3}, {true, true, true});
  auto make = [] {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u01(0.0, 1.0), sym(-1.0, 1.0);
    KickDriftDem dem;
    for (int i = 0; i < 100; ++i)
      dem.add(Vec3(3e-3 * u01(rng), 3e-3 * u01(rng), 3e-3 * u01(rng)),
              Vec3(3 * sym(rng), 3 * sym(rng), 3 * sym(rng)), kRadius, particle_mass());
    return dem;
  };
  std::vector<Vec3> u(mesh.n_cells(), Vec3(2.0, -1.0, 0.5));
  KickDriftDem every = make(), held = make();
  CellwiseGas gas_every(u, kRho), gas_held(u, kRho);
  CouplingSettings s;
  s.dem_dt = 1e-6;
  s.dem_steps_per_gas_step = 50;
  run_and_check(mesh, every, gas_every, s, 4);
  s.dem_steps_per_drag = 25;
  const Worst w = run_and_check(mesh, held, gas_held, s, 4);
  EXPECT_LT(w.balance, 1e-8);
  double worst = 0.0;
  for (std::size_t i = 0; i < every.v.size(); ++i)
    worst = std::max(worst, (held.v[i] - every.v[i]).norm() / (u[0] - every.v[i]).norm());
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(worst, 0.0);  // it is a different scheme
  s.dem_steps_per_drag = 7;  // does not divide 50
  EXPECT_THROW(CouplingLoop(mesh, s, held, gas_held), std::invalid_argument);
  std::printf("[ held     ] drag every 25 steps: balance %.1e, largest velocity difference %.1e of the slip\n",
              w.balance, worst);
}

TEST(OneWay, GasIsLeftAloneAndParticlesFeelTheDrag) {
  const CartesianMesh mesh(Vec3::Zero(), Vec3::Constant(2e-3), {2, 2, 2}, {true, true, true});
  KickDriftDem dem;
  dem.add(Vec3(5e-4, 5e-4, 5e-4), Vec3::Zero(), kRadius, particle_mass());
  dem.add(Vec3(1.5e-3, 5e-4, 1.2e-3), Vec3(1, 0, 0), kRadius, particle_mass());
  std::vector<Vec3> u(mesh.n_cells(), Vec3(3.0, 0.0, 1.0));
  CellwiseGas gas(u, kRho);
  CouplingSettings s;
  s.two_way = false;
  s.dem_dt = 1e-5;
  s.dem_steps_per_gas_step = 10;
  CouplingLoop loop(mesh, s, dem, gas);
  const Vec3 p0 = dem.momentum();
  const IntervalReport rep = loop.advance();
  EXPECT_EQ(gas.u(), u);  // bitwise unchanged
  for (double a : gas.last_alpha()) EXPECT_EQ(a, 1.0);
  for (double k : loop.exchange().K) EXPECT_EQ(k, 0.0);
  EXPECT_EQ(rep.gas_exchange, Vec3::Zero());
  EXPECT_GT(rep.dem_impulse.norm(), 0.0);
  EXPECT_LT((dem.momentum() - p0 - rep.dem_impulse).norm() / rep.dem_impulse.norm(), 1e-12);  // no kick
}

TEST(ExchangeFields, KslAndUsOfAParticleAtConstantVelocity) {
  // a very heavy particle keeps its velocity: U_s = v_p and K_sl = beta_eff / V_cell exactly
  const double box = 1e-3;
  const CartesianMesh mesh(Vec3::Zero(), Vec3::Constant(box), {1, 1, 1}, {true, true, true});
  const Vec3 v(0.4, -0.2, 0.1), u(2.5, 0.5, -0.5);
  for (auto model : {InteractionModel::A, InteractionModel::B}) {
    KickDriftDem dem;
    dem.add(Vec3::Constant(box / 2), v, kRadius, 1e12);
    CellwiseGas gas({u}, kRho);
    CouplingSettings s;
    s.drag_law = "KochHill";
    s.model = model;
    s.void_fraction = VoidFractionModel::Centre;
    s.dem_dt = 1e-6;
    s.dem_steps_per_gas_step = 10;
    CouplingLoop loop(mesh, s, dem, gas);
    const double alpha = 1.0 - 4.0 / 3.0 * kPiT * std::pow(kRadius, 3) / std::pow(box, 3);
    loop.advance();
    const double beta = effective_beta(model, ref_beta("KochHill", 2 * kRadius, (u - v).norm(), alpha), alpha);
    EXPECT_NEAR(loop.exchange().K[0] / (beta / (box * box * box)), 1.0, 1e-10) << to_string(model);
    EXPECT_LT((loop.exchange().Us[0] - v).norm(), 1e-9);
    EXPECT_NEAR(loop.exchange().alpha[0], alpha, 1e-15);
  }
}

// A gas with a uniform pressure gradient (for model A's force on the particles).
class PressureGas final : public GasSolver {
 public:
  PressureGas(const Vec3& u, const Vec3& grad_p) : u_{u}, gp_{grad_p} {}
  const Vec3* velocity() const override { return u_.data(); }
  const Vec3* pressure_gradient() const override { return gp_.data(); }
  void advance(const ExchangeFields&, double) override {}

 private:
  std::vector<Vec3> u_, gp_;
};

TEST(FluidForce, PressureGradientInModelAAndBuoyancyInModelB) {
  // a particle at rest in gas at rest: no drag, only the model's extra force
  const CartesianMesh mesh(Vec3::Zero(), Vec3::Constant(1e-3), {1, 1, 1}, {true, true, true});
  const Vec3 grad_p(120.0, 0.0, -40.0), g(0.0, 0.0, -9.81);
  const double vp = 4.0 / 3.0 * kPiT * std::pow(kRadius, 3);
  for (auto model : {InteractionModel::A, InteractionModel::B}) {
    KickDriftDem dem;
    dem.add(Vec3::Constant(5e-4), Vec3::Zero(), kRadius, particle_mass());
    PressureGas gas(Vec3::Zero(), grad_p);
    CouplingSettings s;
    s.model = model;
    s.gravity = g;
    s.two_way = false;
    s.dem_dt = 1e-9;
    s.dem_steps_per_gas_step = 1;
    CouplingLoop loop(mesh, s, dem, gas);
    const IntervalReport rep = loop.advance();
    const Vec3 want = model == InteractionModel::A ? Vec3(-vp * grad_p) : Vec3(-kRho * vp * g);
    EXPECT_LT((dem.f[0] - want).norm(), 1e-12 * want.norm()) << to_string(model) << ": " << dem.f[0].transpose();
    EXPECT_EQ(rep.dem_impulse, Vec3::Zero());  // not part of the drag exchange
  }
}

TEST(CouplingLoopErrors, OverfullCellAndUnknownLaw) {
  const CartesianMesh mesh(Vec3::Zero(), Vec3::Constant(1.5e-4), {1, 1, 1}, {true, true, true});
  KickDriftDem dem;
  dem.add(Vec3::Constant(7.5e-5), Vec3::Zero(), kRadius, particle_mass());  // V_p > V_cell
  CellwiseGas gas({Vec3::Zero()}, kRho);
  CouplingSettings s;
  EXPECT_THROW(CouplingLoop(mesh, s, dem, gas), std::runtime_error);
  const CartesianMesh big(Vec3::Zero(), Vec3::Constant(1e-3), {1, 1, 1}, {true, true, true});
  s.drag_law = "Stokes";
  EXPECT_THROW(CouplingLoop(big, s, dem, gas), std::invalid_argument);
}

}  // namespace
}  // namespace slagdem::coupling
