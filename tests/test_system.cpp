// Whole-system properties of the DEM core:
//  - Newton's third law for every pair force and the angular-momentum balance of the torques,
//    for every model combination;
//  - a collision does not depend on which particle is i (ids swapped);
//  - linear momentum of an isolated colliding cluster is conserved to round-off;
//  - an elastic, frictionless periodic slice conserves energy over 1e5 steps;
//  - the swirl body force (eqs. 10-11) against the analytic solution and an RK4 integration.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <array>
#include <complex>
#include <cstdio>
#include <random>

#include "slagdem/contact/registry.hpp"
#include "slagdem/insertion.hpp"
#include "slagdem/system.hpp"
#include "test_support.hpp"

namespace slagdem {
namespace {

using namespace slagdem::test;

// Random overlapping pairs (unequal radii, random velocities and spins, some across the periodic
// boundary), one force evaluation each, for every rolling x cohesion model:
//  f_i = -f_j exactly (the force loop applies -f to j), and
//  tau_i + tau_j + x_i x f_i + x_j x f_j = 0 (x_j the minimum image of j next to i): the tangential
//  torques are -(R_i - delta/2) n x F_t and -(R_j - delta/2) n x F_t, whose sum is -(d) n x F_t and
//  cancels (x_i - x_j) x F_t exactly in exact arithmetic; the rolling torques are equal and opposite.
TEST(NewtonThirdLaw, PairForcesAndTorqueBalanceAllModels) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int evaluated = 0;
  for (const auto rolling : contact::rolling_models)
    for (const auto cohesion : contact::cohesion_models)
      for (int k = 0; k < 20; ++k) {
        Case c = make_case(Coeffs{0.05 + 0.9 * u(rng), 0.6 * u(rng), 0.5 * u(rng), 1e5 * (1 + 100 * u(rng))}, Coeffs{},
                           std::string(rolling), std::string(cohesion));
        std::vector<Body> b(2);
        b[0].r = 5e-5 + 1e-4 * u(rng);
        b[1].r = 5e-5 + 1e-4 * u(rng);
        const double delta = (0.01 + 0.19 * u(rng)) * std::min(b[0].r, b[1].r);
        const Vec3 n = random_unit(rng);
        // near the z boundary for every other sample, so the pair crosses it
        b[0].x = Vec3(0.001 * (u(rng) - 0.5), 0.001 * (u(rng) - 0.5), k % 2 ? 0.0009 + 0.0001 * u(rng) : 0.0005);
        b[1].x = b[0].x - (b[0].r + b[1].r - delta) * n;
        if (b[1].x.z() >= c.domain.z_max) b[1].x.z() -= 0.001;
        if (b[1].x.z() < c.domain.z_min) b[1].x.z() += 0.001;
        for (Body& q : b) {
          q.v = 2.0 * u(rng) * random_unit(rng);
          q.w = 2000.0 * u(rng) * random_unit(rng);
        }
        System s = make_system(c, b);
        s.step();  // a second evaluation, now with tangential (and rolling) history
        const Particles& p = s.particles();
        ASSERT_EQ(s.counts().pair_contacts, 1) << rolling << " " << cohesion << " " << k;
        ++evaluated;
        EXPECT_EQ(p.f[0], Vec3(-p.f[1])) << rolling << " " << cohesion;
        const Vec3 xj = p.x[0] - min_image(p.x[0], p.x[1], c);
        const Vec3 l = p.torque[0] + p.torque[1] + p.x[0].cross(p.f[0]) + xj.cross(p.f[1]);
        const double scale = p.x[0].norm() * p.f[0].norm() + p.torque[0].norm() + p.torque[1].norm();
        EXPECT_LT(l.norm(), 1e-12 * scale) << rolling << " " << cohesion << " " << k;
      }
  EXPECT_EQ(evaluated, 4 * 3 * 20);
}

// The same oblique, spinning two-particle collision (friction, rolling, cohesion, unequal radii)
// with the ids swapped: the pair is listed under the other particle, so n, the relative velocity
// and the tangential history all change sign. The trajectories must agree to round-off.
TEST(NewtonThirdLaw, CollisionIndependentOfWhichParticleIsI) {
  for (const char* rolling : {"cdt", "epsd2", "cdt_noreverse"}) {
    Case c = make_case(Coeffs{0.5, 0.3, 0.2, 1e6}, Coeffs{}, rolling, "sjkr", 1e-9);
    std::vector<Body> b(2);
    b[0].r = 1e-4;
    b[1].r = 0.7e-4;
    b[0].x = Vec3(-1.0e-4, 0.2e-4, 0.0005);
    b[1].x = b[0].x + (b[0].r + b[1].r + 1e-7) * Vec3(1.0, -0.15, 0.1).normalized();  // 0.1 um apart
    b[0].v = Vec3(0.6, -0.1, 0.3);
    b[1].v = Vec3(-0.5, 0.2, -0.4);
    b[0].w = Vec3(300, -200, 100);
    b[1].w = Vec3(-100, 500, 250);
    std::vector<Body> swapped = b;
    swapped[0].id = 2;
    swapped[1].id = 1;
    System s1 = make_system(c, b), s2 = make_system(c, swapped);
    double worst = 0.0;
    bool bitwise = true;
    std::int64_t contact_steps = 0;
    for (int k = 0; k < 6000; ++k) {
      s1.step();
      s2.step();
      contact_steps += s1.counts().pair_contacts;
      ASSERT_EQ(s1.counts().pair_contacts, s2.counts().pair_contacts);
      const Particles &p1 = s1.particles(), &p2 = s2.particles();
      for (std::size_t i = 0; i < 2; ++i) {
        const std::size_t j = index_of_id(p2, p1.id[i] == 1 ? 2 : 1);  // the same physical particle
        ASSERT_LT(j, 2u);
        const auto cmp = [&](const Vec3& a, const Vec3& bb, double scale) {
          worst = std::max(worst, (a - bb).norm() / scale);
          bitwise = bitwise && a == bb;
        };
        cmp(p1.x[i], p2.x[j], 1e-3);
        cmp(p1.v[i], p2.v[j], 1.0);
        cmp(p1.omega[i], p2.omega[j], 1000.0);
      }
    }
    std::printf("  %s: %lld contact steps, largest relative difference %.3e, bitwise identical: %s\n", rolling,
                static_cast<long long>(contact_steps), worst, bitwise ? "yes" : "no");
    EXPECT_GT(contact_steps, 500);
    EXPECT_LT(worst, 1e-14);
  }
}

// ~50 particles in a loose random cluster near the axis, random velocities ~1 m/s, every model
// on (friction, cdt rolling, sjkr cohesion, e = 0.5), no body force: total linear momentum
// conserved to round-off over 20,000 steps full of collisions.
TEST(MomentumConservation, IsolatedCollidingCluster) {
  Case c = make_case(Coeffs{0.5, 0.3, 0.1, 1e5}, Coeffs{0.5, 0.3, 0.1, 1e5}, "cdt", "sjkr");
  c.domain.z_max = 0.002;
  std::mt19937_64 rng(5);
  // a cube lattice of 4 x 4 x 3 = 48 sites, spacing 2.02 R, radii 0.8-1 R, random velocities and spins
  std::vector<Body> b;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) {
        Body q;
        q.r = kRadius * (0.8 + 0.2 * (u(rng) + 1.0) / 2.0);
        q.x = Vec3(2.02 * kRadius * (i - 1.5), 2.02 * kRadius * (j - 1.5), 0.001 + 2.02 * kRadius * (k - 1));
        q.v = Vec3(u(rng), u(rng), u(rng)) + Vec3(0.2, -0.1, 0.3);
        q.w = 500.0 * Vec3(u(rng), u(rng), u(rng));
        b.push_back(q);
      }
  System s = make_system(c, b);
  const Vec3 p0 = s.momentum();
  double scale = 0.0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) scale += s.particles().mass[i] * s.particles().v[i].norm();
  std::int64_t contacts = 0;
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    s.step();
    contacts += s.counts().pair_contacts;
    worst = std::max(worst, (s.momentum() - p0).norm() / scale);
    ASSERT_EQ(s.counts().wall_contacts, 0);
  }
  // (collisions estimated from the contact-steps: a pair contact at ~1 m/s lasts ~150 steps)
  std::printf("  %lld pair-contact steps (~%lld collisions); largest |P - P0| / sum m|v| = %.3e\n",
              static_cast<long long>(contacts), static_cast<long long>(contacts / 150), worst);
  EXPECT_GT(contacts, 50 * 150);
  EXPECT_LT(worst, 1e-12);
}

// Elastic (e = 1), frictionless, cohesionless periodic slice: 1000 particles in a cylinder of radius
// 3 mm, height 1 mm (solid fraction 0.15), random velocities ~1 m/s, the wall elastic and frictionless
// too. The conserved quantity is the total mechanical energy, kinetic + the Hertz elastic energy
// 8/15 Y* sqrt(R*) delta^(5/2) of the contacts open at that instant (about 0.5 % of the total is in
// open contacts at any time here, so the kinetic energy alone is not constant to 1e-4 while
// collisions go on); it must stay within 1e-4 of its start over 1e5 steps of 1e-8 s.
TEST(EnergyConservation, ElasticPeriodicSlice) {
  const int n = 1000;
  const std::int64_t steps = 100000;
  Case c = make_case(Coeffs{1.0, 0.0, 0.0, 0.0}, Coeffs{1.0, 0.0, 0.0, 0.0}, "none", "none", 1e-8);
  c.domain.cylinder_radius = 0.003;
  c.domain.z_max = 0.001;
  c.particles.count = n;
  c.particles.insertion.radius = 0.003;
  c.particles.insertion.seed = 3;
  Particles p = insert_random_cylinder(c);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0 / std::sqrt(3.0));
  for (std::size_t i = 0; i < p.size(); ++i) p.v[i] = Vec3(g(rng), g(rng), g(rng));
  System s(c);
  s.set_particles(std::move(p));
  s.setup();

  const double ys = y_star();
  auto potential = [&](const System& sys) {
    // every open contact, from positions (O(n^2), written independently of the neighbour list)
    const Particles& q = sys.particles();
    double e = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      for (std::size_t j = i + 1; j < q.size(); ++j) {
        const double d = q.radius[i] + q.radius[j] - min_image(q.x[i], q.x[j], c).norm();
        if (d > 0.0) e += hertz_energy(ys, q.radius[i] * q.radius[j] / (q.radius[i] + q.radius[j]), d);
      }
      const double dw = q.radius[i] - (c.domain.cylinder_radius - std::hypot(q.x[i].x(), q.x[i].y()));
      if (dw > 0.0) e += hertz_energy(ys, q.radius[i], dw);
    }
    return e;
  };
  const double e0 = s.energies().total() + potential(s);
  const double k0 = s.energies().total();
  double worst = 0.0, worst_k = 0.0, max_pe_frac = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  std::int64_t pair_steps = 0, wall_steps = 0;
  for (std::int64_t k = 1; k <= steps; ++k) {
    s.step();
    pair_steps += s.counts().pair_contacts;
    wall_steps += s.counts().wall_contacts;
    if (k % 1000 == 0) {
      const double kin = s.energies().total();
      const double pe = potential(s);
      worst = std::max(worst, std::fabs((kin + pe) / e0 - 1.0));
      worst_k = std::max(worst_k, std::fabs(kin / k0 - 1.0));
      max_pe_frac = std::max(max_pe_frac, pe / e0);
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // collisions estimated from the contact-steps (Hertz contact at ~1 m/s: ~150 steps pair, ~170 wall)
  std::printf("  %d particles, %lld steps in %.1f s; ~%lld pair and ~%lld wall collisions, %lld neighbour builds\n"
              "  max |E/E0 - 1| = %.3e (kinetic + elastic); max |K/K0 - 1| = %.3e (kinetic only);"
              " max elastic share %.3e; rotational energy %.3e J\n",
              n, static_cast<long long>(steps), wall_s, static_cast<long long>(pair_steps / 150),
              static_cast<long long>(wall_steps / 170), static_cast<long long>(s.neighbor_list().builds), worst,
              worst_k, max_pe_frac, s.energies().rotational);
  EXPECT_GT(pair_steps, 1000 * 150);
  EXPECT_GT(wall_steps, 10 * 170);
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(s.energies().rotational, 0.0);
}

// Swirl body force (eqs. 10-11): F/m = w^2 (x - a y, y + a x). With z = x + i y this is
// z'' = w^2 (1 + i a) z, so from rest at rho0 on the x axis z(t) = rho0 cosh(w sqrt(1 + i a) t).
// A particle released at rho0 = 5 mm is followed until it crosses r' = 0.019 m; its position at
// that step is compared with the analytic solution and with an RK4 integration (written here)
// at the same time, 1e-6 relative.
TEST(SwirlBodyForce, SingleParticleFollowsEquations10And11) {
  const double w = 200.0, a = 2.29, rc = 0.019, rho0 = 0.005, dt = 1e-8;
  Case c = make_case(Coeffs{}, Coeffs{});
  c.body_force.type = BodyForceType::swirl;
  c.body_force.omega = w;
  c.body_force.tangential_ratio = a;
  c.body_force.cutoff_radius = rc;
  c.time.dt = dt;
  std::vector<Body> b(1);
  b[0].x = Vec3(rho0, 0, 0.0005);
  System s = make_system(c, b);
  const double m = s.particles().mass[0];
  // the force itself, at the start
  EXPECT_NEAR(s.particles().f[0].x(), m * w * w * rho0, 1e-12 * m * w * w * rho0);
  EXPECT_NEAR(s.particles().f[0].y(), m * w * w * a * rho0, 1e-12 * m * w * w * a * rho0);
  std::int64_t k = 0;
  Vec3 v_prev = Vec3::Zero();
  double t_prev = 0.0;
  while (std::hypot(s.particles().x[0].x(), s.particles().x[0].y()) < rc) {
    v_prev = s.particles().v[0];
    t_prev = s.time();
    s.step();
    ++k;
    ASSERT_LT(k, 5000000);
  }
  const double t = s.time();
  const Vec3 x = s.particles().x[0];

  const std::complex<double> lam = w * std::sqrt(std::complex<double>(1.0, a));
  const std::complex<double> za = rho0 * std::cosh(lam * t);

  // RK4 on (x, y, vx, vy) with 20000 steps ending exactly at t
  std::array<double, 4> y{rho0, 0.0, 0.0, 0.0};
  auto f = [&](const std::array<double, 4>& q) {
    return std::array<double, 4>{q[2], q[3], w * w * (q[0] - a * q[1]), w * w * (q[1] + a * q[0])};
  };
  const int nrk = 20000;
  const double h = t / nrk;
  for (int i = 0; i < nrk; ++i) {
    auto add = [](const std::array<double, 4>& p, const std::array<double, 4>& d, double s_) {
      return std::array<double, 4>{p[0] + s_ * d[0], p[1] + s_ * d[1], p[2] + s_ * d[2], p[3] + s_ * d[3]};
    };
    const auto k1 = f(y), k2 = f(add(y, k1, h / 2)), k3 = f(add(y, k2, h / 2)), k4 = f(add(y, k3, h));
    for (int j = 0; j < 4; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  const double r_ana = std::abs(za);
  const double err_ana = std::hypot(x.x() - za.real(), x.y() - za.imag()) / r_ana;
  const double err_rk = std::hypot(x.x() - y[0], x.y() - y[1]) / r_ana;
  const double err_rk_ana = std::hypot(y[0] - za.real(), y[1] - za.imag()) / r_ana;
  std::printf("  crossed r' at step %lld, t = %.9e s, at (%.9e, %.9e) m\n"
              "  relative position error vs analytic %.2e, vs RK4 %.2e (RK4 vs analytic %.2e)\n",
              static_cast<long long>(k), t, x.x(), x.y(), err_ana, err_rk, err_rk_ana);
  EXPECT_LT(err_rk_ana, 1e-10);  // the two references agree
  EXPECT_LT(err_ana, 1e-6);
  EXPECT_LT(err_rk, 1e-6);
  EXPECT_EQ(x.z(), 0.0005);  // no axial part
  // velocity too, z' = rho0 lam sinh(lam t), at the last step inside r' (in the crossing step the
  // second half kick already sees the zero force beyond r', which is right but not the smooth solution)
  const std::complex<double> va = rho0 * lam * std::sinh(lam * t_prev);
  const double err_v = std::hypot(v_prev.x() - va.real(), v_prev.y() - va.imag()) / std::abs(va);
  std::printf("  relative velocity error one step before the crossing %.2e\n", err_v);
  EXPECT_LT(err_v, 1e-6);
  // past the cut-off the force is zero
  s.step();
  EXPECT_EQ(s.particles().f[0], Vec3::Zero());
}


// Dynamic pruning of the pair list (System::select_near_pairs): the force loop visits only the
// listed pairs that can touch before some particle has moved a reach from its build position.
// A dense, polydisperse, cohesive gas with friction and rolling friction in a periodic slice,
// both tangential models (history drops a contact's history at separation, history_liggghts keeps
// it until the next build), is run with pruning and with every listed pair visited: the states
// must be the same bit for bit at every step, with several list builds and selections in between
// and far fewer pairs visited than listed.
class PairPruning : public ::testing::TestWithParam<std::string> {};

TEST_P(PairPruning, SameForcesAsEveryListedPair) {
  Case c = make_case(Coeffs{0.5, 0.3, 0.2, 2e5}, Coeffs{0.5, 0.3, 0.2, 2e5}, "cdt_noreverse", "sjkr");
  c.models.tangential = GetParam();
  c.domain.cylinder_radius = 0.0015;
  c.domain.z_max = 0.001;
  std::mt19937_64 rng(21);
  const std::vector<Body> b = random_bodies(rng, 800, c.domain.cylinder_radius, c, 0.7 * kRadius, kRadius, 1.5, 2e4);
  ASSERT_EQ(b.size(), 800u);
  System pruned = make_system(c, b);
  System every = make_system(c, b);
  every.set_pair_pruning(false);
  std::int64_t pair_steps = 0, wall_steps = 0;
  std::size_t least_visited = static_cast<std::size_t>(-1);
  for (int k = 0; k < 10000; ++k) {
    pruned.step();
    every.step();
    const Particles& a = pruned.particles();
    const Particles& e = every.particles();
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.id[i], e.id[i]);
      ASSERT_TRUE(a.x[i] == e.x[i] && a.v[i] == e.v[i] && a.omega[i] == e.omega[i])
          << "particle " << a.id[i] << " differs at step " << k + 1;
    }
    ASSERT_EQ(pruned.counts().pair_contacts, every.counts().pair_contacts);
    ASSERT_EQ(pruned.counts().pair_impacts, every.counts().pair_impacts);
    ASSERT_EQ(pruned.counts().wall_contacts, every.counts().wall_contacts);
    ASSERT_EQ(every.visited_pair_count(), every.neighbor_list().pair_count());
    pair_steps += pruned.counts().pair_contacts;
    wall_steps += pruned.counts().wall_contacts;
    least_visited = std::min(least_visited, pruned.visited_pair_count());
  }
  std::printf("  %lld list builds, %lld selections; %lld pair- and %lld wall-contact steps; "
              "fewest pairs visited %zu of %zu listed\n",
              static_cast<long long>(pruned.neighbor_list().builds), static_cast<long long>(pruned.pair_selections()),
              static_cast<long long>(pair_steps), static_cast<long long>(wall_steps), least_visited,
              pruned.neighbor_list().pair_count());
  EXPECT_GE(pruned.neighbor_list().builds, 3);
  EXPECT_GT(pruned.pair_selections(), pruned.neighbor_list().builds);
  EXPECT_GT(pair_steps, 100 * 150);
  EXPECT_GT(wall_steps, 0);
  EXPECT_LT(least_visited, pruned.neighbor_list().pair_count() / 2);
}

INSTANTIATE_TEST_SUITE_P(BothTangentialModels, PairPruning, ::testing::Values("history", "history_liggghts"));

// The pass between two steps in SIMD lanes (two particles at a time, System::set_lane_pass)
// against the scalar loop: a dense, monodisperse, cohesive gas with friction and rolling friction
// under the swirl force, part of it beyond the cut-off r', an odd particle count (the last
// particle goes through the scalar loop). Run in chunks of steps (the fused pass runs between
// the steps of a chunk), the states, the step energies and the kinetic peak must be the same bit
// for bit after every chunk.
TEST(LanePass, SameStateAsTheScalarPass) {
  Case c = make_case(Coeffs{0.5, 0.3, 0.2, 2e5}, Coeffs{0.5, 0.3, 0.2, 2e5}, "cdt_noreverse", "sjkr");
  c.domain.cylinder_radius = 0.002;
  c.body_force.type = BodyForceType::swirl;
  c.body_force.omega = 2000.0;
  c.body_force.tangential_ratio = 2.29;
  c.body_force.cutoff_radius = 0.0015;
  std::mt19937_64 rng(5);
  const std::vector<Body> b = random_bodies(rng, 701, c.domain.cylinder_radius, c, kRadius, kRadius, 1.5, 2e4);
  ASSERT_EQ(b.size(), 701u);
  System lanes = make_system(c, b);
  System scalar = make_system(c, b);
  scalar.set_lane_pass(false);
#ifdef SLAGDEM_HAVE_LANES
  ASSERT_TRUE(lanes.lane_pass_active());
#endif
  ASSERT_FALSE(scalar.lane_pass_active());
  std::int64_t wall_steps = 0, pair_steps = 0;
  std::size_t beyond = 0;
  for (int k = 0; k < 400; ++k) {
    lanes.advance(50);
    scalar.advance(50);
    const Particles& a = lanes.particles();
    const Particles& e = scalar.particles();
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.id[i], e.id[i]);
      ASSERT_TRUE(a.x[i] == e.x[i] && a.v[i] == e.v[i] && a.omega[i] == e.omega[i] && a.f[i] == e.f[i] &&
                  a.torque[i] == e.torque[i])
          << "particle " << a.id[i] << " differs after " << 50 * (k + 1) << " steps";
    }
    const Energies ea = lanes.last_step_energies(), ee = scalar.last_step_energies();
    ASSERT_EQ(ea.translational, ee.translational);
    ASSERT_EQ(ea.rotational, ee.rotational);
    ASSERT_EQ(lanes.kinetic_peak().energy, scalar.kinetic_peak().energy);
    ASSERT_EQ(lanes.neighbor_list().builds, scalar.neighbor_list().builds);
    wall_steps += lanes.counts().wall_contacts;
    pair_steps += lanes.counts().pair_contacts;
    if (k == 0)
      for (const Vec3& x : a.x) beyond += x.x() * x.x() + x.y() * x.y() >= 0.0015 * 0.0015;
  }
  std::printf("  %zu of 701 particles beyond r' after 50 steps; contacts at the chunks' ends: %lld pair, %lld wall; %lld builds\n",
              beyond, static_cast<long long>(pair_steps), static_cast<long long>(wall_steps),
              static_cast<long long>(lanes.neighbor_list().builds));
  EXPECT_GT(beyond, 100u);
  EXPECT_GT(pair_steps, 400 * 2);
  EXPECT_GT(wall_steps, 200);
  EXPECT_GE(lanes.neighbor_list().builds, 3);
}

}  // namespace
}  // namespace slagdem
