// Shared helpers of the slagdem verification tests: building cases and particle sets in code,
// and reference formulas written out independently of the core (README: Physics; Hertz theory) so that the
// tests compare slagdem against numbers it did not produce.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/particles.hpp"
#include "slagdem/system.hpp"
#include "slagdem/vec.hpp"

namespace slagdem::test {

// ---------------------------------------------------------------------------------------------
// Reference material of the study (the study's Section 3)
inline constexpr double kDensity = 1100.0;
inline constexpr double kYoung = 3.0e9;
inline constexpr double kPoisson = 0.37;
inline constexpr double kRadius = 1.0e-4;

// Coefficients of one pair of materials.
struct Coeffs {
  double restitution = 1.0;
  double friction = 0.0;
  double rolling_friction = 0.0;
  double cohesion = 0.0;
};

// A case with materials "particle" and "wall" (the reference material), the two interactions,
// models hertz/history/<rolling>/<cohesion>, no body force, a periodic slice of the cylinder.
inline Case make_case(const Coeffs& pp, const Coeffs& pw, const std::string& rolling = "none",
                      const std::string& cohesion = "none", double dt = 1.0e-8) {
  Case c;
  c.name = "test";
  c.materials = {Material{"particle", kDensity, kYoung, kPoisson}, Material{"wall", kDensity, kYoung, kPoisson}};
  c.interactions = {
      Interaction{"particle", "particle", pp.restitution, pp.friction, pp.rolling_friction, pp.cohesion},
      Interaction{"particle", "wall", pw.restitution, pw.friction, pw.rolling_friction, pw.cohesion}};
  c.wall_material = "wall";
  c.models.normal = "hertz";
  c.models.tangential = "history";
  c.models.rolling = rolling;
  c.models.cohesion = cohesion;
  c.body_force.type = BodyForceType::none;
  c.time.dt = dt;
  c.time.steps = 1;
  c.neighbor.skin = 5.0e-5;
  c.domain.cylinder_radius = 0.02;
  c.domain.z_min = 0.0;
  c.domain.z_max = 0.001;
  c.domain.z_boundary = ZBoundary::periodic;
  c.particles.count = 0;
  c.particles.radius = kRadius;
  c.particles.material = "particle";
  return c;
}

// One particle to put in a test system.
struct Body {
  Vec3 x = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();
  double r = kRadius;
  int material = 0;
  std::int64_t id = 0;  // 0: index + 1
};

inline Particles make_particles(const std::vector<Body>& bodies, int walls) {
  Particles p;
  p.resize(bodies.size(), walls);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    p.id[i] = bodies[i].id != 0 ? bodies[i].id : static_cast<std::int64_t>(i + 1);
    p.x[i] = bodies[i].x;
    p.v[i] = bodies[i].v;
    p.omega[i] = bodies[i].w;
    p.radius[i] = bodies[i].r;
    p.material[i] = bodies[i].material;
  }
  return p;
}

inline int walls_of(const Case& c) { return c.domain.z_boundary == ZBoundary::periodic ? 1 : 3; }

// A system holding the bodies, set up (list built, initial forces computed).
inline System make_system(const Case& c, const std::vector<Body>& bodies) {
  System s(c);
  s.set_particles(make_particles(bodies, walls_of(c)));
  s.setup();
  return s;
}

inline std::size_t index_of_id(const Particles& p, std::int64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return p.size();
}

// ---------------------------------------------------------------------------------------------
// Independent reference formulas (README: Physics; Hertz theory), written from the specification.

inline double sphere_mass(double r, double rho = kDensity) { return rho * 4.0 / 3.0 * pi * r * r * r; }
inline double sphere_inertia(double r, double rho = kDensity) { return 0.4 * sphere_mass(r, rho) * r * r; }

// 1/Y* = (1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j for two bodies of the reference material
inline double y_star() { return 1.0 / (2.0 * (1.0 - kPoisson * kPoisson) / kYoung); }
// 1/G* = 2(2-nu_i)(1+nu_i)/Y_i + 2(2-nu_j)(1+nu_j)/Y_j (Mindlin)
inline double g_star() { return 1.0 / (2.0 * 2.0 * (2.0 - kPoisson) * (1.0 + kPoisson) / kYoung); }

// Elastic Hertz impact of effective mass m*, radius R*, modulus Y* at relative speed v.
// Energy: 1/2 m* v^2 = 8/15 Y* sqrt(R*) delta_max^(5/2); duration
//   t_c = 2 (delta_max / v) * Int_0^1 dx / sqrt(1 - x^(5/2)),
//   Int = Gamma(2/5) Gamma(1/2) / (5/2 Gamma(9/10)) = 1.4716376,
// so t_c = 2.9432752 delta_max / v = 2 Int (15/16)^(2/5) (m*^2/(R* Y*^2 v))^(1/5)
//        = 2.8682657 (m*^2/(R* Y*^2 v))^(1/5).
// Hertz theory prints 2.87 for the last constant: 0.06 % above the exact 2.86827, well inside the
// tests' 1 %; the tests use the exact constant anyway. (2.9432752 is the constant of the
// form t_c = C delta_max / v, not of the (m*^2/(R* Y*^2 v))^(1/5) form.)
struct HertzImpact {
  double ystar, rstar, mstar, v;
  double delta_max() const { return std::pow(15.0 * mstar * v * v / (16.0 * ystar * std::sqrt(rstar)), 0.4); }
  double f_max() const { return 4.0 / 3.0 * ystar * std::sqrt(rstar) * std::pow(delta_max(), 1.5); }
  static double integral() { return std::tgamma(0.4) * std::tgamma(0.5) / (2.5 * std::tgamma(0.9)); }
  static double tc_constant() { return 2.0 * integral() * std::pow(15.0 / 16.0, 0.4); }
  double t_c() const { return tc_constant() * std::pow(mstar * mstar / (rstar * ystar * ystar * v), 0.2); }
  double t_c_from_delta() const { return 2.0 * integral() * delta_max() / v; }
};

// Hertz elastic normal force magnitude and potential energy at overlap d
inline double hertz_force(double ystar, double rstar, double d) {
  return d > 0.0 ? 4.0 / 3.0 * ystar * std::sqrt(rstar * d) * d : 0.0;
}
inline double hertz_energy(double ystar, double rstar, double d) {
  return d > 0.0 ? 8.0 / 15.0 * ystar * std::sqrt(rstar) * std::pow(d, 2.5) : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Geometry helpers

inline double wrap(double dz, double lz, bool periodic) {
  if (!periodic) return dz;
  // minimum image, written independently of Geometry::wrap_dz
  return dz - lz * std::round(dz / lz);
}

inline Vec3 min_image(const Vec3& a, const Vec3& b, const Case& c) {
  Vec3 d = a - b;
  d.z() = wrap(d.z(), c.domain.z_max - c.domain.z_min, c.domain.z_boundary == ZBoundary::periodic);
  return d;
}

// All pairs (lower id, higher id) whose centres are closer than r_i + r_j + extra, literal O(n^2).
inline std::set<std::pair<std::int64_t, std::int64_t>> all_pairs_within(const std::vector<Vec3>& x,
                                                                        const Particles& p, const Case& c,
                                                                        double extra) {
  std::set<std::pair<std::int64_t, std::int64_t>> out;
  const double lz = c.domain.z_max - c.domain.z_min;
  const bool per = c.domain.z_boundary == ZBoundary::periodic;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = x[i].x() - x[j].x(), dy = x[i].y() - x[j].y();
      const double dz = wrap(x[i].z() - x[j].z(), lz, per);
      const double cut = p.radius[i] + p.radius[j] + extra;
      if (dx * dx + dy * dy + dz * dz < cut * cut)
        out.emplace(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
    }
  return out;
}

// The pairs of the system's neighbour list, as (lower id, higher id).
inline std::set<std::pair<std::int64_t, std::int64_t>> list_pairs(const System& s, std::size_t* duplicates = nullptr) {
  std::set<std::pair<std::int64_t, std::int64_t>> out;
  const Particles& p = s.particles();
  const NeighborList& nl = s.neighbor_list();
  std::size_t dup = 0;
  for (std::size_t i = 0; i + 1 < nl.offsets.size(); ++i)
    for (std::uint32_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbors[k];
      if (!out.emplace(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])).second) ++dup;
    }
  if (duplicates) *duplicates = dup;
  return out;
}

// Uniform random point in a disc of radius r (by rejection) times a z range.
inline Vec3 random_in_cylinder(std::mt19937_64& rng, double r, double z0, double z1) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), uz(z0, z1);
  for (;;) {
    const double x = u(rng) * r, y = u(rng) * r;
    if (x * x + y * y <= r * r) return Vec3(x, y, uz(rng));
  }
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  return v / v.norm();
}

// Non-overlapping random bodies (simple random sequential placement written for the tests,
// independent of insert_random_cylinder), centres in a cylinder of radius rc about the axis.
inline std::vector<Body> random_bodies(std::mt19937_64& rng, std::size_t n, double rc, const Case& c,
                                       double rmin = kRadius, double rmax = kRadius, double speed = 0.0,
                                       double spin = 0.0, std::size_t max_tries = 200000) {
  std::vector<Body> b;
  std::uniform_real_distribution<double> ur(rmin, rmax), us(0.0, 1.0);
  const bool per = c.domain.z_boundary == ZBoundary::periodic;
  std::size_t tries = 0;
  while (b.size() < n && tries++ < max_tries * n) {
    Body q;
    q.r = ur(rng);
    const double z0 = per ? c.domain.z_min : c.domain.z_min + q.r;
    const double z1 = per ? c.domain.z_max : c.domain.z_max - q.r;
    q.x = random_in_cylinder(rng, rc - q.r, z0, z1);
    bool ok = true;
    for (const Body& o : b)
      if (min_image(q.x, o.x, c).norm() < q.r + o.r) { ok = false; break; }
    if (!ok) continue;
    q.v = speed * us(rng) * random_unit(rng);
    q.w = spin * us(rng) * random_unit(rng);
    b.push_back(q);
  }
  return b;
}

}  // namespace slagdem::test
