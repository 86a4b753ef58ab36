// Single collisions run through the full System (neighbour list, force loop, velocity Verlet),
// measured against analytic contact mechanics (Hertz theory):
//  - Hertz elastic impact: peak force and duration, pair and wall, 0.1 / 1 / 10 m/s;
//  - normal restitution = epsilon for every speed, pair and wall;
//  - Coulomb friction: a sliding grazing impact gives tangential impulse = mu x normal impulse;
//    a sticking impact never has a spring force above mu |F_n|;
//  - rolling friction cdt: the spin of a sphere pressed on the wall decays at mu_r k_n delta R / I.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "slagdem/case.hpp"
#include "slagdem/system.hpp"
#include "test_support.hpp"

namespace slagdem {
namespace {

using namespace slagdem::test;

constexpr double kRc = 0.02;    // cylinder radius of the test cases
constexpr double kZ0 = 0.0005;  // mid-slice
constexpr double kWallGap = 1e-12;  // see wall_impact_system

struct Impact {
  double peak_force = 0.0;     // largest |F| on particle 0 during the contact [N]
  double duration = 0.0;       // contact time, end interpolated linearly in the overlap [s]
  double vn_before = 0.0;      // normal approach speed [m/s] (> 0)
  double vn_after = 0.0;       // normal separation speed [m/s] (> 0 when it bounced)
  std::int64_t steps = 0;
  bool ended = false;
};

// Overlap of the test's contact, computed from positions: pair (particles 0 and 1) or wall (particle 0).
double overlap(const System& s, bool wall) {
  const Particles& p = s.particles();
  if (wall) return p.radius[0] - (kRc - std::hypot(p.x[0].x(), p.x[0].y()));
  return p.radius[0] + p.radius[1] - (p.x[0] - p.x[1]).norm();
}

// Normal speed: pair, along x (particle 0 at -x moves +x); wall, radial (particle 0 on +x axis).
double normal_velocity(const System& s, bool wall) {
  const Particles& p = s.particles();
  return wall ? p.v[0].x() : p.v[0].x() - p.v[1].x();
}

Impact run_impact(System& s, bool wall, std::int64_t max_steps) {
  Impact out;
  out.vn_before = normal_velocity(s, wall);
  double d_prev = overlap(s, wall);
  double t_prev = 0.0;
  bool started = false;
  for (std::int64_t k = 1; k <= max_steps; ++k) {
    s.step();
    const double d = overlap(s, wall);
    const bool in_contact = wall ? s.counts().wall_contacts > 0 : s.counts().pair_contacts > 0;
    if (in_contact) {
      started = true;
      out.peak_force = std::max(out.peak_force, s.particles().f[0].norm());
    }
    if (started && !in_contact) {
      // contact ended between t_prev (overlap d_prev > 0) and now (d <= 0)
      out.duration = t_prev + s.dt() * d_prev / (d_prev - d) - (wall ? kWallGap / out.vn_before : 0.0);
      out.vn_after = -normal_velocity(s, wall);
      out.steps = k;
      out.ended = true;
      return out;
    }
    d_prev = d;
    t_prev = s.time();
  }
  return out;
}

// Two equal spheres head-on, touching at t = 0, each at v/2 towards the other.
System pair_impact_system(double v, const Coeffs& pp, double dt, const std::string& rolling = "none") {
  Case c = make_case(pp, Coeffs{}, rolling, "none", dt);
  std::vector<Body> b(2);
  b[0].x = Vec3(-kRadius, 0, kZ0);
  b[0].v = Vec3(0.5 * v, 0, 0);
  b[1].x = Vec3(kRadius, 0, kZ0);
  b[1].v = Vec3(-0.5 * v, 0, 0);
  return make_system(c, b);
}

// One sphere on the +x axis, moving radially out at v, its surface kWallGap from the cylinder wall at
// t = 0. (Placed exactly at R_c - R, the rounding of R_c - rho can give an overlap of 1e-20 m and,
// through the damping's delta^(1/4), a force at t = 0; the gap avoids that. It is far below v dt.)
System wall_impact_system(double v, const Coeffs& pw, double dt, const Vec3& v_tangential = Vec3::Zero()) {
  Case c = make_case(Coeffs{}, pw, "none", "none", dt);
  std::vector<Body> b(1);
  b[0].x = Vec3(kRc - kRadius - kWallGap, 0, kZ0);
  b[0].v = Vec3(v, 0, 0) + v_tangential;
  return make_system(c, b);
}

HertzImpact pair_reference(double v) {
  const double m = sphere_mass(kRadius);
  return HertzImpact{y_star(), 0.5 * kRadius, 0.5 * m, v};
}
HertzImpact wall_reference(double v) { return HertzImpact{y_star(), kRadius, sphere_mass(kRadius), v}; }

// ---------------------------------------------------------------------------------------------

TEST(HertzImpactReference, ContactTimeConstant) {
  // the exact constant of t_c = C (m*^2/(R* Y*^2 v))^(1/5) and the handbook constant 2.87
  EXPECT_NEAR(HertzImpact::tc_constant(), 2.86827, 1e-5);
  EXPECT_LT(std::fabs(2.87 / HertzImpact::tc_constant() - 1.0), 1e-3);
  // the two forms of t_c agree
  const HertzImpact h = wall_reference(1.0);
  EXPECT_NEAR(h.t_c(), h.t_c_from_delta(), 1e-12 * h.t_c());
  // Reference material, particle-wall, 1 m/s: t_c = 1.6866 us by the formula of Hertz theory.
  // A figure sometimes quoted for this case, "t_c ~ 1.85 us (~185 steps)", does not follow from
  // the formula (2.87 (m^2/(R Y*^2 v))^(1/5) = 1.6876 us with m = 4.608e-9 kg, R = 1e-4 m,
  // Y* = 1.7379e9 Pa); it is 9.7 % too long. The simulation below gives 1.6866 us.
  EXPECT_NEAR(h.t_c(), 1.6866e-6, 0.0002e-6);
  // slagdem's derived number (printed by `slagdem check`) uses 2.87: within 0.1 % of exact
  Case c = make_case(Coeffs{}, Coeffs{});
  EXPECT_NEAR(derive(c).hertz_contact_time_wall_1ms, h.t_c(), 1e-3 * h.t_c());
}

struct ImpactCase {
  bool wall;
  double v;
};

class HertzElasticImpact : public ::testing::TestWithParam<ImpactCase> {};

TEST_P(HertzElasticImpact, PeakForceAndDuration) {
  const auto [wall, v] = GetParam();
  const HertzImpact ref = wall ? wall_reference(v) : pair_reference(v);
  const double dt = ref.t_c() / 2000.0;
  const Coeffs elastic{1.0, 0.0, 0.0, 0.0};
  System s = wall ? wall_impact_system(v, elastic, dt) : pair_impact_system(v, elastic, dt);
  const Impact im = run_impact(s, wall, 4000);
  ASSERT_TRUE(im.ended);
  const double ef = im.peak_force / ref.f_max() - 1.0;
  const double et = im.duration / ref.t_c() - 1.0;
  std::printf("  %s v = %5.2f m/s: F_max %.6e N (ref %.6e, err %+.2e)  t_c %.6e s (ref %.6e, err %+.2e)  e %.8f\n",
              wall ? "wall" : "pair", v, im.peak_force, ref.f_max(), ef, im.duration, ref.t_c(), et,
              im.vn_after / im.vn_before);
  EXPECT_LT(std::fabs(ef), 0.01);
  EXPECT_LT(std::fabs(et), 0.01);
  // tighter, to catch small systematic errors (e.g. a wrong effective radius or mass gives several %)
  EXPECT_LT(std::fabs(ef), 1e-4);
  EXPECT_LT(std::fabs(et), 1e-3);
  // elastic: the normal speed is given back
  EXPECT_NEAR(im.vn_after / im.vn_before, 1.0, 1e-4);
  if (wall && v == 1.0) {
    EXPECT_NEAR(im.duration, 1.6866e-6, 0.01 * 1.6866e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(PairAndWall, HertzElasticImpact,
                         ::testing::Values(ImpactCase{false, 0.1}, ImpactCase{false, 1.0}, ImpactCase{false, 10.0},
                                           ImpactCase{true, 0.1}, ImpactCase{true, 1.0}, ImpactCase{true, 10.0}));

// ---------------------------------------------------------------------------------------------

TEST(NormalRestitution, EqualsEpsilonAtEverySpeed) {
  double worst = 0.0;
  for (const bool wall : {false, true})
    for (const double e : {0.1, 0.3, 0.5, 0.7, 0.9})
      for (const double v : {0.1, 1.0, 10.0}) {
        const HertzImpact ref = wall ? wall_reference(v) : pair_reference(v);
        const double dt = ref.t_c() / 2000.0;
        const Coeffs co{e, 0.0, 0.0, 0.0};
        System s = wall ? wall_impact_system(v, co, dt) : pair_impact_system(v, co, dt);
        const Impact im = run_impact(s, wall, 20000);
        ASSERT_TRUE(im.ended) << (wall ? "wall" : "pair") << " e=" << e << " v=" << v;
        const double got = im.vn_after / im.vn_before;
        const double err = got / e - 1.0;
        worst = std::max(worst, std::fabs(err));
        std::printf("  %s e = %.1f v = %5.2f m/s: measured %.7f (rel. err %+.2e), t_c/t_c,elastic %.4f\n",
                    wall ? "wall" : "pair", e, v, got, err, im.duration / ref.t_c());
        EXPECT_LT(std::fabs(err), 0.005) << (wall ? "wall" : "pair") << " e=" << e << " v=" << v;
      }
  std::printf("  worst relative restitution error %.2e\n", worst);
}

// ---------------------------------------------------------------------------------------------
// Coulomb friction

// Grazing wall impact: v_n = 1 m/s, v_t = 10 m/s along z, mu = 0.3, elastic (e = 1, so gamma_t = 0).
// The contact slides throughout (the contact-point speed falls by at most (1 + m R^2/I) mu (1 + e) v_n
// = 2.1 m/s), so the tangential impulse is mu times the normal impulse. Velocity Verlet gives
// dv = dt/m sum_k f_k over the contact's steps (the force is zero before and after), so the impulses
// are sums of f dt, and they are what changed the velocity.
struct SlidingImpact {
  double jt = 0.0, jn = 0.0, jn_abs = 0.0;            // over the whole contact
  double jt_slide = 0.0, jn_abs_slide = 0.0;          // over the steps at the Coulomb limit
  int steps = 0, sliding = 0, over_limit = 0;
  double worst_over = 0.0;                            // max |F_t| / (mu |F_n|)
  Vec3 dv = Vec3::Zero();
  double m = 0.0;
};

SlidingImpact grazing_impact(double e, double mu, double vn, double vt) {
  const HertzImpact ref = wall_reference(vn);
  const double dt = ref.t_c() / 2000.0;
  System s = wall_impact_system(vn, Coeffs{e, mu, 0.0, 0.0}, dt, Vec3(0, 0, vt));
  SlidingImpact out;
  out.m = s.particles().mass[0];
  const Vec3 v0 = s.particles().v[0];
  for (int k = 0; k < 20000; ++k) {
    s.step();
    if (s.counts().wall_contacts == 0) {
      if (out.steps > 0) break;
      continue;
    }
    ++out.steps;
    const Vec3 f = s.particles().f[0];
    const Vec3 x = s.particles().x[0];
    const Vec3 n = -Vec3(x.x(), x.y(), 0).normalized();  // wall normal at the particle, -e_rho
    const double fn = f.dot(n);
    const Vec3 ft = f - fn * n;
    out.jn += fn * dt;
    out.jn_abs += std::fabs(fn) * dt;
    out.jt += ft.z() * dt;
    out.worst_over = std::max(out.worst_over, ft.norm() / (mu * std::fabs(fn)));
    if (std::fabs(ft.norm() - mu * std::fabs(fn)) <= 1e-9 * std::fabs(fn)) {
      ++out.sliding;
      out.jt_slide += ft.z() * dt;
      out.jn_abs_slide += std::fabs(fn) * dt;
    } else if (ft.norm() > mu * std::fabs(fn)) {
      ++out.over_limit;
    }
  }
  out.dv = s.particles().v[0] - v0;
  return out;
}

TEST(CoulombFriction, SlidingImpactTangentialImpulseIsMuTimesNormal) {
  const double mu = 0.3;
  const SlidingImpact r = grazing_impact(1.0, mu, 1.0, 10.0);
  const double ratio = -r.jt / (mu * r.jn);
  std::printf("  e = 1: J_t = %.9e N s, mu J_n = %.9e N s, ratio %.10f; sliding %d/%d steps; |dv_z/dv_x| = %.8f\n",
              -r.jt, mu * r.jn, ratio, r.sliding, r.steps, std::fabs(r.dv.z() / r.dv.x()));
  ASSERT_GT(r.steps, 1000);
  EXPECT_NEAR(ratio, 1.0, 0.01);
  EXPECT_NEAR(ratio, 1.0, 1e-9);
  EXPECT_EQ(r.sliding, r.steps);
  EXPECT_LE(r.worst_over, 1.0 + 1e-9);
  EXPECT_NEAR(r.jn, r.jn_abs, 1e-15 * r.jn);  // elastic: F_n >= 0 throughout
  EXPECT_NEAR(r.m * r.dv.z(), r.jt, 1e-6 * std::fabs(r.jt));
  EXPECT_NEAR(-r.m * r.dv.x(), r.jn, 1e-6 * std::fabs(r.jn));
  EXPECT_NEAR(std::fabs(r.dv.z() / r.dv.x()), mu, 1e-6 * mu);
  EXPECT_NEAR(r.dv.x(), -2.0, 1e-4);  // elastic bounce
}

// The same grazing impact with damping (e = 0.5). The model of README: Physics / LIGGGHTS 3.8 adds the
// tangential damping -gamma_t v_t whenever the spring part k_t |xi| is below mu |F_n|, without capping
// the sum. At the first steps of an impact F_n is mostly damping (gamma_n ~ delta^(1/4) while
// k_n delta ~ delta^(3/2)) and k_t |xi| = k_t v_t dt is far below mu |F_n|, so the "sticking" branch is
// taken and gamma_t v_t (v_t = 10 m/s) gives |F_t| of several mu |F_n|; likewise in the last steps.
// Measured: the tangential impulse exceeds mu int |F_n| by 9 %. This is the specified (LIGGGHTS)
// behaviour, not an implementation error, so it is pinned here rather than treated as a failure:
//  - on every step at the limit, |F_t| = mu |F_n| exactly (and the impulse over those steps is
//    mu x the normal impulse over them),
//  - the steps above the limit are only the first and last few of the contact,
//  - the total tangential impulse exceeds mu int |F_n| (by 9-10 %; the exact excess depends on how
//    the first steps resolve the onset, e.g. 1.0932 or 1.0989 for a start 0 or 1e-12 m off the wall).
TEST(CoulombFriction, SlidingImpactWithDampingLiggghtsExcess) {
  const double mu = 0.3;
  const SlidingImpact r = grazing_impact(0.5, mu, 1.0, 10.0);
  const double ratio = -r.jt / (mu * r.jn_abs);
  const double ratio_slide = -r.jt_slide / (mu * r.jn_abs_slide);
  std::printf("  e = 0.5: J_t / (mu int|F_n|) = %.6f over the contact, %.12f over the %d of %d steps at the limit; "
              "%d steps above the limit, max |F_t|/(mu|F_n|) = %.2f\n",
              ratio, ratio_slide, r.sliding, r.steps, r.over_limit, r.worst_over);
  ASSERT_GT(r.steps, 1000);
  EXPECT_NEAR(ratio_slide, 1.0, 1e-9);
  EXPECT_EQ(r.sliding + r.over_limit, r.steps);
  EXPECT_LT(r.over_limit, r.steps / 50);
  EXPECT_NEAR(r.m * r.dv.z(), r.jt, 1e-6 * std::fabs(r.jt));
  EXPECT_GT(ratio, 1.05);  // the LIGGGHTS-model excess (see above)
  EXPECT_LT(ratio, 1.15);
}

// Sticking contacts: nearly normal impacts with mu = 1 at v_t / v_n = 0.01, 0.1, 0.3 (the last two
// stick, then slip partially, then stick again). The elastic case (gamma_t = 0) must never have
// |F_t| > mu |F_n|; with damping (e < 1) the damping term is added only while sticking, so it is the
// spring part k_t |xi| (xi read from the wall history) that must never exceed mu |F_n|, with
// k_t = 8 G* sqrt(R delta) computed here from the overlap.
TEST(CoulombFriction, StickingImpactNeverExceedsLimit) {
  for (const double e : {1.0, 0.5})
    for (const double vt : {0.01, 0.1, 0.3}) {
      const double mu = 1.0, vn = 1.0;
      const HertzImpact ref = wall_reference(vn);
      const double dt = ref.t_c() / 2000.0;
      System s = wall_impact_system(vn, Coeffs{e, mu, 0.0, 0.0}, dt, Vec3(0, vt, vt) / std::sqrt(2.0));
      int contact_steps = 0, stick_steps = 0;
      double worst_total = 0.0, worst_spring = 0.0, max_ft = 0.0, max_limit = 0.0;
      for (int k = 0; k < 10000; ++k) {
        s.step();
        if (s.counts().wall_contacts == 0) {
          if (contact_steps > 0) break;
          continue;
        }
        ++contact_steps;
        Particles& p = s.particles();
        const Vec3 x = p.x[0];
        // overlap as the wall loop computes it (at the last steps delta is ~1e-12 m, where a different
        // rounding of R_c - rho would change k_t by parts in 1e6)
        const double rho = std::sqrt(x.x() * x.x() + x.y() * x.y());
        const Vec3 n = -Vec3(x.x(), x.y(), 0) / rho;
        const double delta = p.radius[0] - (kRc - rho);
        const double fn = p.f[0].dot(n);
        const Vec3 ft = p.f[0] - fn * n;
        const double* h = p.wall_hist(0, kCylinder);
        const Vec3 xi(h[0], h[1], h[2]);
        const double kt = 8.0 * g_star() * std::sqrt(p.radius[0] * delta);
        const double limit = mu * std::fabs(fn);
        worst_spring = std::max(worst_spring, kt * xi.norm() / limit);
        worst_total = std::max(worst_total, ft.norm() / limit);
        max_ft = std::max(max_ft, ft.norm());
        max_limit = std::max(max_limit, limit);
        if (kt * xi.norm() < 0.999 * limit) ++stick_steps;
        EXPECT_LE(kt * xi.norm(), limit * (1 + 1e-9)) << "e " << e << " vt " << vt << " step " << k;
        if (e == 1.0) {
          EXPECT_LE(ft.norm(), limit * (1 + 1e-9)) << "vt " << vt << " step " << k;
        }
      }
      std::printf("  e = %.1f, v_t = %.2f: %d contact steps, %d sticking; max k_t|xi|/(mu|F_n|) = %.9f, "
                  "max |F_t|/(mu|F_n|) = %.4f, max |F_t| / max mu|F_n| = %.3f\n",
                  e, vt, contact_steps, stick_steps, worst_spring, worst_total, max_ft / max_limit);
      ASSERT_GT(contact_steps, 1000);
      EXPECT_GT(stick_steps, contact_steps / 2);                // the test does exercise sticking
      if (vt >= 0.1) {
        EXPECT_GT(max_ft, 0.05 * max_limit);  // with a sizeable tangential force
      }
    }
}

// ---------------------------------------------------------------------------------------------
// ContactCounts::pair_impacts / wall_impacts are "contacts that started, cumulative": one collision
// must count once, whatever the friction and the impact angle.
TEST(ContactCounts, OneImpactPerCollision) {
  const double v = 1.0, dt = wall_reference(v).t_c() / 500.0;
  struct Run { const char* what; bool wall; Coeffs co; Vec3 vt; };
  for (const Run& r : {Run{"pair, head-on, mu = 0.3", false, Coeffs{0.5, 0.3, 0, 0}, Vec3::Zero()},
                       Run{"pair, head-on, mu = 0", false, Coeffs{0.5, 0.0, 0, 0}, Vec3::Zero()},
                       Run{"wall, oblique, mu = 0.3", true, Coeffs{0.5, 0.3, 0, 0}, Vec3(0, 0, 0.5)},
                       Run{"wall, oblique, mu = 0", true, Coeffs{0.5, 0.0, 0, 0}, Vec3(0, 0, 0.5)},
                       Run{"wall, head-on, mu = 0.3", true, Coeffs{0.5, 0.3, 0, 0}, Vec3::Zero()}}) {
    System s = r.wall ? wall_impact_system(v, r.co, dt, r.vt) : pair_impact_system(v, r.co, dt);
    const Impact im = run_impact(s, r.wall, 5000);
    ASSERT_TRUE(im.ended) << r.what;
    const std::int64_t n = r.wall ? s.counts().wall_impacts : s.counts().pair_impacts;
    std::printf("  %-26s %lld impact(s) counted over a %lld-step contact\n", r.what, static_cast<long long>(n),
                static_cast<long long>(im.steps - 1));
    EXPECT_EQ(n, 1) << r.what;
  }
}

// ---------------------------------------------------------------------------------------------
// Rolling friction cdt, dynamic: a sphere pressed on the cylinder wall by a purely radial body force
// (swirl with a = 0, cut-off beyond the wall), at its equilibrium overlap, spinning about z (tangent
// to the wall), friction 0: only the rolling torque acts, -mu_r k_n delta R w/|w|, and with
// I = 0.4 m R^2 the spin falls at mu_r k_n delta R / I.
TEST(RollingFrictionCdt, SpinDecaysAtMuRKnDeltaROverI) {
  const double mur = 0.3, wb = 1000.0, dt = 1e-8, w0 = 5000.0;
  Case c = make_case(Coeffs{}, Coeffs{0.5, 0.0, mur, 0.0}, "cdt", "none", dt);
  c.body_force.type = BodyForceType::swirl;
  c.body_force.omega = wb;
  c.body_force.tangential_ratio = 0.0;
  c.body_force.cutoff_radius = 0.03;
  const double r = kRadius, m = sphere_mass(r), I = sphere_inertia(r);
  // equilibrium: 4/3 Y* sqrt(R) delta^1.5 = m wb^2 (Rc - R + delta)
  double delta = 0.0;
  for (int it = 0; it < 50; ++it)
    delta = std::pow(m * wb * wb * (kRc - r + delta) / (4.0 / 3.0 * y_star() * std::sqrt(r)), 2.0 / 3.0);
  std::vector<Body> b(1);
  b[0].x = Vec3(kRc - r + delta, 0, kZ0);
  b[0].w = Vec3(0, 0, w0);
  System s = make_system(c, b);
  const int n = 1000;
  auto torque_of = [&](const System& sys) {
    const double d = sys.particles().radius[0] - (kRc - std::hypot(sys.particles().x[0].x(), sys.particles().x[0].y()));
    return mur * hertz_force(y_star(), r, d) * r;
  };
  double sum = 0.5 * torque_of(s);
  for (int k = 1; k <= n; ++k) {
    s.step();
    ASSERT_EQ(s.counts().wall_contacts, 1);
    sum += (k == n ? 0.5 : 1.0) * torque_of(s);
    // the torque is about -z only
    const Vec3 t = s.particles().torque[0];
    EXPECT_LT(std::hypot(t.x(), t.y()), 1e-12 * std::fabs(t.z()));
    EXPECT_LT(t.z(), 0.0);
  }
  const double dw = s.particles().omega[0].z() - w0;
  const double expect = -sum * dt / I;
  const double nominal = -mur * m * wb * wb * (kRc - r + delta) * r / I * (n * dt);
  std::printf("  spin change %.9e rad/s, expected %.9e (rel. err %.2e); nominal rate mu_r m a R / I gives %.6e\n",
              dw, expect, dw / expect - 1.0, nominal);
  EXPECT_NEAR(dw, expect, 1e-9 * std::fabs(expect));
  EXPECT_NEAR(dw, nominal, 1e-3 * std::fabs(nominal));
  EXPECT_GT(s.particles().omega[0].z(), 0.0);
  // no tangential force, no translation along the wall
  EXPECT_EQ(s.particles().x[0].y(), 0.0);
  EXPECT_EQ(s.particles().v[0].z(), 0.0);
}

// Particle-particle cdt through the system: two spheres held in contact with cohesion would drift;
// instead a single force evaluation on an overlapping pair with opposite spins: torques equal and
// opposite and of magnitude mu_r k_n delta R*.
TEST(RollingFrictionCdt, PairTorquesEqualAndOppositeInSystem) {
  const double mur = 0.2, delta = 1e-6;
  Case c = make_case(Coeffs{0.9, 0.0, mur, 0.0}, Coeffs{}, "cdt", "none");
  std::vector<Body> b(2);
  b[0].x = Vec3(0, 0, kZ0);
  b[1].x = Vec3(0, 2 * kRadius - delta, kZ0);
  b[0].w = Vec3(100, 0, 30);
  b[1].w = Vec3(-100, 0, -20);
  System s = make_system(c, b);
  const Vec3 t0 = s.particles().torque[0], t1 = s.particles().torque[1];
  EXPECT_EQ(t0 + t1, Vec3::Zero());
  const double expect = mur * hertz_force(y_star(), 0.5 * kRadius, delta) * 0.5 * kRadius;
  // w_r = (200, 0, 50), tangential to n = -y: torque on 0 along -w_r
  EXPECT_NEAR(t0.norm(), expect, 1e-9 * expect);
  EXPECT_NEAR(t0.normalized().dot(-Vec3(200, 0, 50).normalized()), 1.0, 1e-12);
}

}  // namespace
}  // namespace slagdem
