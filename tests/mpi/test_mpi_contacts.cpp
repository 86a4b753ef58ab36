// Contacts across sub-domain boundaries of the domain decomposition (run with mpirun on 2-4
// processes; also runs on one). Two spheres collide obliquely with high friction (the tangential
// spring sticks, so the tangential force is the accumulated history k_t xi) while they sit on both
// sides of a sector boundary, or drift across it so that one and then the other changes process in
// the middle of the contact (the neighbour skin is small, so the list is rebuilt every ~20 steps). A
// third case slides a sphere along the cylinder wall across a boundary (its wall history moves).
// Every step the tangential force on each sphere is compared with an independent integration of
// the two-body problem written from the README's contact law, and the run is compared bit for bit
// with the same system on one process. The test also checks that the scenario happened (the pair
// straddled the boundary, a sphere changed process while touching) and that forgetting the history
// at that moment would have been caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../test_support.hpp"
#include "slagdem/parallel/comm.hpp"
#include "slagdem/parallel/domain.hpp"

namespace slagdem::test {
namespace {

using parallel::Comm;

// ---------------------------------------------------------------------------------------------
// Reference: velocity Verlet of spheres of the reference material with Hertz normal force,
// damping, and the `history` tangential spring with its Coulomb limit (README: Physics), pair and
// cylinder-wall contacts, no rolling friction, cohesion or body force. Written for this test.
struct RefBody {
  Vec3 x, v, w, f = Vec3::Zero(), t = Vec3::Zero();
};

struct Reference {
  double R = kRadius, Rc = 0.02, dt = 1e-8, e_pp = 0.5, mu_pp = 5e3, e_pw = 0.5, mu_pw = 5e3;
  std::vector<RefBody> b;
  Vec3 xi_pair = Vec3::Zero();
  std::vector<Vec3> xi_wall;
  Vec3 ft_pair = Vec3::Zero();  // last tangential force of the pair on body 0 [N]
  std::vector<Vec3> ft_wall;    // last tangential wall force on each body [N]
  bool forget_now = false;      // test of the test: forget every history at the next force evaluation

  double m() const { return sphere_mass(R); }
  double inertia() const { return sphere_inertia(R); }

  // one contact: n from the partner towards i, overlap d, relative velocity vr, lever arms ci, cj,
  // spins wi, wj, effective radius and mass; returns the force on i, updates xi, adds torques
  static Vec3 contact(const Vec3& n, double d, const Vec3& vr, double ci, double cj, const Vec3& wi, const Vec3& wj,
                      double rs, double ms, double ys, double gs, double e, double mu, double dt, Vec3& xi,
                      Vec3& ti, Vec3& tj, Vec3& ft_out) {
    const double beta = std::log(e) / std::sqrt(std::log(e) * std::log(e) + pi * pi);
    const double sn = 2.0 * ys * std::sqrt(rs * d), st = 8.0 * gs * std::sqrt(rs * d);
    const double kn = 4.0 / 3.0 * ys * std::sqrt(rs * d), kt = st;
    const double gn = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(sn * ms);
    const double gt = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(st * ms);
    const double vn = vr.dot(n);
    const double fn = kn * d - gn * vn;
    const Vec3 vt = vr - vn * n + n.cross(ci * wi + cj * wj);
    xi += vt * dt;
    xi -= xi.dot(n) * n;
    Vec3 ft = -kt * xi;
    if (ft.norm() > mu * std::fabs(fn)) {
      ft *= mu * std::fabs(fn) / ft.norm();
      xi = -ft / kt;
    } else {
      ft -= gt * vt;
    }
    ti -= ci * n.cross(ft);
    tj -= cj * n.cross(ft);
    ft_out = ft;
    return fn * n + ft;
  }

  void forces() {
    const double ys = y_star(), gs = g_star();
    for (RefBody& q : b) q.f.setZero(), q.t.setZero();
    if (forget_now) {
      xi_pair.setZero();
      for (Vec3& x : xi_wall) x.setZero();
      forget_now = false;
    }
    ft_pair.setZero();
    if (b.size() == 2) {
      const Vec3 d = b[0].x - b[1].x;
      const double dist = d.norm(), delta = 2.0 * R - dist;
      if (delta > 0.0) {
        const Vec3 f = contact(d / dist, delta, b[0].v - b[1].v, R - 0.5 * delta, R - 0.5 * delta, b[0].w, b[1].w,
                               0.5 * R, 0.5 * m(), ys, gs, e_pp, mu_pp, dt, xi_pair, b[0].t, b[1].t, ft_pair);
        b[0].f += f;
        b[1].f -= f;
      } else {
        xi_pair.setZero();
      }
    }
    xi_wall.resize(b.size(), Vec3::Zero());
    ft_wall.assign(b.size(), Vec3::Zero());
    for (std::size_t i = 0; i < b.size(); ++i) {
      const double rho = std::hypot(b[i].x.x(), b[i].x.y());
      const double delta = R - (Rc - rho);
      if (delta <= 0.0) {
        xi_wall[i].setZero();
        continue;
      }
      const Vec3 n(-b[i].x.x() / rho, -b[i].x.y() / rho, 0.0);
      Vec3 unused = Vec3::Zero();
      b[i].f += contact(n, delta, b[i].v, R - 0.5 * delta, 0.0, b[i].w, Vec3::Zero(), R, m(), ys_wall(), gs_wall(),
                        e_pw, mu_pw, dt, xi_wall[i], b[i].t, unused, ft_wall[i]);
    }
  }
  // particle and wall of the same reference material
  static double ys_wall() { return y_star(); }
  static double gs_wall() { return g_star(); }

  void step() {
    const double h = 0.5 * dt;
    for (RefBody& q : b) {
      q.v += h / m() * q.f;
      q.w += h / inertia() * q.t;
      q.x += dt * q.v;
    }
    forces();
    for (RefBody& q : b) {
      q.v += h / m() * q.f;
      q.w += h / inertia() * q.t;
    }
  }
};

// ---------------------------------------------------------------------------------------------
// The decomposed system: K equal sectors (fixed, so that a boundary is where the test puts it).
struct Observation {
  Vec3 x[2], f[2];
  int owner[2] = {-1, -1};
};

Case contact_case(double skin) {
  Case c = make_case(Coeffs{0.5, 5e3, 0.0, 0.0}, Coeffs{0.5, 5e3, 0.0, 0.0});
  c.neighbor.skin = skin;
  c.neighbor.sort_every = 3;
  return c;
}

// Position, force and owning process of each body after every step, gathered on every process.
std::vector<Observation> run_decomposed(const Case& c, const std::vector<Body>& bodies, int steps) {
  const Comm& comm = Comm::world();
  parallel::Domain dom(comm);
  dom.fix_sectors(parallel::Sectors::equal(comm.size()));
  System s(c);
  s.attach(&dom);
  s.set_particles(comm.root() ? make_particles(bodies, walls_of(c)) : make_particles({}, walls_of(c)));
  s.setup();
  std::vector<Observation> out;
  for (int k = 0; k < steps; ++k) {
    s.advance(1);
    std::vector<double> v(2 * 7, 0.0);
    const Particles& p = s.particles();
    for (std::size_t i = 0; i < s.owned_count(); ++i) {
      const auto b = static_cast<std::size_t>(p.id[i] - 1);
      for (int d = 0; d < 3; ++d) v[7 * b + static_cast<std::size_t>(d)] = p.x[i][d], v[7 * b + 3 + static_cast<std::size_t>(d)] = p.f[i][d];
      v[7 * b + 6] = comm.rank() + 1;
    }
    comm.sum(v);  // each body is owned by one process: the others add zeros
    Observation o;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      o.x[b] = Vec3(v[7 * b], v[7 * b + 1], v[7 * b + 2]);
      o.f[b] = Vec3(v[7 * b + 3], v[7 * b + 4], v[7 * b + 5]);
      o.owner[b] = static_cast<int>(v[7 * b + 6]) - 1;
    }
    out.push_back(o);
  }
  return out;
}

std::vector<Observation> run_one_process(const Case& c, const std::vector<Body>& bodies, int steps) {
  System s = make_system(c, bodies);
  std::vector<Observation> out;
  for (int k = 0; k < steps; ++k) {
    s.advance(1);
    Observation o;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const std::size_t i = index_of_id(s.particles(), static_cast<std::int64_t>(b + 1));
      o.x[b] = s.particles().x[i];
      o.f[b] = s.particles().f[i];
    }
    out.push_back(o);
  }
  return out;
}

Reference reference_of(const std::vector<Body>& bodies) {
  Reference r;
  for (const Body& q : bodies) r.b.push_back({q.x, q.v, q.w});
  r.forces();
  return r;
}

// Rotates x-y of a configuration built about the positive x axis to the azimuth phi.
Vec3 rot(const Vec3& a, double phi) {
  return Vec3(std::cos(phi) * a.x() - std::sin(phi) * a.y(), std::sin(phi) * a.x() + std::cos(phi) * a.y(), a.z());
}

// the sector boundary the scenarios sit on: the lower edge of sector 1 (the positive x axis for 2)
double boundary_azimuth() {
  const Comm& comm = Comm::world();
  return comm.size() > 1 ? parallel::Sectors::equal(comm.size()).lower[1] : 0.0;
}

struct PairResult {
  int steps_touching = 0, steps_straddling = 0, owner_changes_touching = 0;
  double worst_ft = 0.0, max_ft = 0.0;  // largest |F_t - F_t,ref| and |F_t,ref| over the contact [N]
  double reset_effect = 0.0;            // largest |F_t,ref - F_t,ref with the history forgotten| [N]
  bool same_as_one_process = true;
};

// Runs a two-body scenario decomposed, on one process, and in the reference, and compares the
// tangential force on body 0 (the pair's, and with wall contacts the wall's) every step.
PairResult compare_pair(const Case& c, const std::vector<Body>& bodies, int steps) {
  const std::vector<Observation> dec = run_decomposed(c, bodies, steps);
  const std::vector<Observation> one = run_one_process(c, bodies, steps);
  Reference ref = reference_of(bodies);
  PairResult res;
  int first_change = -1, peak_at = steps / 2;
  for (int k = 0; k < steps; ++k) {
    ref.step();
    const Observation& o = dec[static_cast<std::size_t>(k)];
    const Observation& s = one[static_cast<std::size_t>(k)];
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if (o.x[b] != s.x[b] || o.f[b] != s.f[b]) res.same_as_one_process = false;
    const bool touching = ref.ft_pair.squaredNorm() > 0.0;
    if (!touching) continue;
    ++res.steps_touching;
    if (o.owner[0] != o.owner[1]) ++res.steps_straddling;
    if (k > 0) {
      const Observation& prev = dec[static_cast<std::size_t>(k - 1)];
      if (prev.owner[0] != o.owner[0] || prev.owner[1] != o.owner[1]) {
        ++res.owner_changes_touching;
        if (first_change < 0) first_change = k;
      }
    }
    // tangential part of the force on body 0: the total minus its component along the normal
    const Vec3 n = (o.x[0] - o.x[1]).normalized();
    const Vec3 ft = o.f[0] - o.f[0].dot(n) * n;
    const Vec3 ft_ref = ref.ft_pair - ref.ft_pair.dot(n) * n;
    res.worst_ft = std::max(res.worst_ft, (ft - ft_ref).norm());
    if (ft_ref.norm() > res.max_ft) res.max_ft = ft_ref.norm(), peak_at = k;
  }
  // what a history lost where the first sphere changed process (or, with no change, at the
  // largest tangential force) would have done to the force
  const int at = first_change >= 0 ? first_change : peak_at;
  Reference a = reference_of(bodies), b = reference_of(bodies);
  for (int k = 0; k < steps; ++k) {
    if (k == at) b.forget_now = true;
    a.step();
    b.step();
    res.reset_effect = std::max(res.reset_effect, (a.ft_pair - b.ft_pair).norm());
  }
  return res;
}

// Both spheres collide across the boundary and stay on their sides: the pair is computed on both
// processes, each from its own copy of the history.
TEST(DecomposedContact, PairAcrossASectorBoundaryKeepsItsHistory) {
  const double phi = boundary_azimuth(), R = kRadius, gap = 2e-7;
  const Vec3 c0(0.01, 0.0, 0.0005);
  std::vector<Body> bodies(2);
  bodies[0].x = rot(c0 + Vec3(0.0, R + gap, 0.0), phi);   // sector 1 (above the boundary)
  bodies[1].x = rot(c0 - Vec3(0.0, R + gap, 0.0), phi);   // sector 0
  bodies[0].v = rot(Vec3(1.0, -0.5, 0.3), phi);            // approach along the boundary's normal,
  bodies[1].v = rot(Vec3(1.0, 0.5, -0.3), phi);            // slide along z
  bodies[0].w = Vec3(0.0, 0.0, 2e3);
  const PairResult r = compare_pair(contact_case(5e-5), bodies, 400);
  EXPECT_GT(r.steps_touching, 100);
  if (Comm::world().size() > 1) EXPECT_EQ(r.steps_straddling, r.steps_touching) << "the pair must straddle the boundary";
  EXPECT_LT(r.worst_ft, 1e-9 * r.max_ft) << "tangential force differs from the reference";
  EXPECT_GT(r.reset_effect, 0.1 * r.max_ft) << "the scenario does not depend on the history";
  EXPECT_TRUE(r.same_as_one_process) << "positions or forces differ from the run on one process";
}

// The pair drifts across the boundary at 5 m/s while touching, tilted so that one sphere crosses
// before the other; the list is rebuilt every ~20 steps, so each changes process mid-contact,
// taking the pair's history with it.
TEST(DecomposedContact, PairMigratingMidContactKeepsItsHistory) {
  const double phi = boundary_azimuth(), R = kRadius, gap = 2e-7, tilt = 0.02;
  const Vec3 c0(0.01, -5.5e-6, 0.0005);
  const Vec3 n(std::cos(tilt), -std::sin(tilt), 0.0);  // from body 0 to body 1: body 0 is 4 um ahead in y
  std::vector<Body> bodies(2);
  bodies[0].x = rot(c0 - (R + gap) * n, phi);
  bodies[1].x = rot(c0 + (R + gap) * n, phi);
  bodies[0].v = rot(Vec3(0.0, 5.0, 0.0) + 0.5 * n + Vec3(0.0, 0.0, 0.4), phi);
  bodies[1].v = rot(Vec3(0.0, 5.0, 0.0) - 0.5 * n - Vec3(0.0, 0.0, 0.4), phi);
  const PairResult r = compare_pair(contact_case(2e-6), bodies, 400);
  EXPECT_GT(r.steps_touching, 100);
  if (Comm::world().size() > 1) {
    EXPECT_GE(r.owner_changes_touching, 2) << "both spheres must change process while touching";
    EXPECT_GT(r.steps_straddling, 0) << "the pair must straddle the boundary for a while";
  }
  EXPECT_LT(r.worst_ft, 1e-9 * r.max_ft) << "tangential force differs from the reference";
  EXPECT_GT(r.reset_effect, 0.1 * r.max_ft) << "the scenario does not depend on the history";
  EXPECT_TRUE(r.same_as_one_process) << "positions or forces differ from the run on one process";
}

// One sphere hits the cylinder wall obliquely and sticks while sliding across the boundary at
// 5 m/s: its wall history moves with it.
TEST(DecomposedContact, WallContactMigratingMidContactKeepsItsHistory) {
  const double phi = boundary_azimuth(), R = kRadius;
  const double rho = 0.02 - R - 2e-7;
  std::vector<Body> bodies(1);
  const double a0 = -1.8e-6 / rho;  // 1.8 um before the boundary: it crosses near the largest force
  bodies[0].x = rot(Vec3(rho * std::cos(a0), rho * std::sin(a0), 0.0005), phi);
  bodies[0].v = rot(Vec3(1.0, 5.0, 0.5), phi);  // towards the wall, along it and along z
  const Case c = contact_case(2e-6);
  const std::vector<Observation> dec = run_decomposed(c, bodies, 400);
  const std::vector<Observation> one = run_one_process(c, bodies, 400);
  Reference ref = reference_of(bodies), forget = reference_of(bodies);
  int touching = 0, changes = 0, change_at = -1, peak_at = 200;
  double worst = 0.0, largest = 0.0;
  bool same = true;
  for (int k = 0; k < 400; ++k) {
    ref.step();
    const Observation& o = dec[static_cast<std::size_t>(k)];
    same = same && o.x[0] == one[static_cast<std::size_t>(k)].x[0] && o.f[0] == one[static_cast<std::size_t>(k)].f[0];
    if (ref.ft_wall[0].squaredNorm() == 0.0) continue;
    ++touching;
    if (k > 0 && dec[static_cast<std::size_t>(k - 1)].owner[0] != o.owner[0]) {
      ++changes;
      if (change_at < 0) change_at = k;
    }
    const Vec3 n = -Vec3(o.x[0].x(), o.x[0].y(), 0.0).normalized();
    const Vec3 ft = o.f[0] - o.f[0].dot(n) * n;
    worst = std::max(worst, (ft - ref.ft_wall[0]).norm());
    if (ref.ft_wall[0].norm() > largest) largest = ref.ft_wall[0].norm(), peak_at = k;
  }
  Reference a = reference_of(bodies);
  double reset_effect = 0.0;
  for (int k = 0; k < 400; ++k) {
    if (k == (change_at >= 0 ? change_at : peak_at)) forget.forget_now = true;
    a.step();
    forget.step();
    reset_effect = std::max(reset_effect, (a.ft_wall[0] - forget.ft_wall[0]).norm());
  }
  EXPECT_GT(touching, 100);
  if (Comm::world().size() > 1) EXPECT_GE(changes, 1) << "the sphere must change process while touching the wall";
  EXPECT_LT(worst, 1e-9 * largest) << "tangential wall force differs from the reference";
  EXPECT_GT(reset_effect, 0.1 * largest) << "the scenario does not depend on the wall history";
  EXPECT_TRUE(same) << "positions or forces differ from the run on one process";
}

}  // namespace
}  // namespace slagdem::test

int main(int argc, char** argv) {
  slagdem::parallel::init(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  if (!slagdem::parallel::Comm::world().root() && std::getenv("SLAGDEM_TEST_ALL_OUTPUT") == nullptr) {  // one report: the others only count failures
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int status = RUN_ALL_TESTS();
  // every process's verdict: the run fails if any failed
  const std::int64_t worst = slagdem::parallel::Comm::world().max(static_cast<std::int64_t>(status));
  slagdem::parallel::finalize();
  return static_cast<int>(worst);
}
