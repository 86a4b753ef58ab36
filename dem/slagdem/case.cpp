// Derived numbers of a case (README: Physics; the study's Section 3; Hertz theory).
#include "slagdem/case.hpp"

#include <cmath>
#include <numbers>

namespace slagdem {

Derived derive(const Case& c) {
  constexpr double pi = std::numbers::pi;
  Derived d;
  const double R = c.particles.radius;

  // l* = R_p; a* = (1 + a) omega^2 r'; t* = sqrt(l*/a*), 0 without a (turning) swirl (the study's Section 3)
  d.l_star = R;
  if (c.body_force.type == BodyForceType::swirl) {
    const BodyForce& b = c.body_force;
    d.a_star = (1.0 + b.tangential_ratio) * b.omega * b.omega * b.cutoff_radius;
  }
  d.t_star = d.a_star > 0.0 ? std::sqrt(d.l_star / d.a_star) : c.time.t_star.value_or(0.0);

  const int ip = c.material_index(c.particles.material);
  const int iw = c.material_index(c.wall_material);
  if (ip >= 0) {
    // Rayleigh time pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = Y / (2 (1 + nu)) (README: Physics, guards)
    const Material& p = c.materials[ip];
    const double G = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
    d.rayleigh_time = pi * R * std::sqrt(p.density / G) / (0.1631 * p.poisson_ratio + 0.8766);
    d.dt_over_rayleigh = d.rayleigh_time > 0.0 ? c.time.dt / d.rayleigh_time : 0.0;
    if (iw >= 0) {
      // Hertz elastic impact on the wall at v = 1 m/s: t_c = 2.87 (m*^2 / (R* Y*^2 v))^(1/5),
      // R* = R, m* = m (wall: no curvature, infinite mass), 1/Y* = (1-nu_p^2)/Y_p + (1-nu_w^2)/Y_w (Hertz theory)
      const Material& w = c.materials[iw];
      const double y_star = 1.0 / ((1.0 - p.poisson_ratio * p.poisson_ratio) / p.youngs_modulus +
                                   (1.0 - w.poisson_ratio * w.poisson_ratio) / w.youngs_modulus);
      const double m = p.density * 4.0 / 3.0 * pi * R * R * R;
      const double v = 1.0;
      d.hertz_contact_time_wall_1ms = 2.87 * std::pow(m * m / (R * y_star * y_star * v), 0.2);
    }
  }

  // particles per m^3 of the domain; 0 while the count is not known (count = -1: the particle file decides)
  const DomainSpec& D = c.domain;
  const double volume = pi * D.cylinder_radius * D.cylinder_radius * (D.z_max - D.z_min);
  d.particles_per_m3 = c.particles.count > 0 && volume > 0.0 ? static_cast<double>(c.particles.count) / volume : 0.0;

  // total steps from whichever end is set, rounded to the nearest integer
  const TimeSpec& t = c.time;
  if (t.steps) d.total_steps = *t.steps;
  else if (t.end_time && t.dt > 0.0) d.total_steps = std::llround(*t.end_time / t.dt);
  else if (t.end_tstar && t.dt > 0.0) d.total_steps = std::llround(*t.end_tstar * d.t_star / t.dt);
  return d;
}

}  // namespace slagdem
