// Per-pair contact coefficients with the effective properties precomputed (README: Physics).
#pragma once

#include <cmath>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/contact/lane_math.hpp"
#include "slagdem/vec.hpp"

namespace slagdem::contact {

struct PairCoeffs {
  double y_eff = 0.0;     // Y*  [Pa], 1/Y* = (1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j
  double g_eff = 0.0;     // G*  [Pa], 1/G* = 2(2-nu_i)(1+nu_i)/Y_i + 2(2-nu_j)(1+nu_j)/Y_j (Mindlin)
  double beta = 0.0;      // ln(e)/sqrt(ln^2(e)+pi^2), <= 0
  double friction = 0.0;          // mu
  double rolling_friction = 0.0;  // mu_r
  double cohesion = 0.0;          // c [N/m^2]
  double restitution = 1.0;       // e (kept for reports)
};

inline PairCoeffs make_pair_coeffs(const Material& a, const Material& b, const Interaction& in) {
  PairCoeffs p;
  p.y_eff = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                   (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  p.g_eff = 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                   2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
  const double le = std::log(in.restitution);
  p.beta = le / std::sqrt(le * le + pi * pi);
  p.friction = in.friction;
  p.rolling_friction = in.rolling_friction;
  p.cohesion = in.cohesion_energy_density;
  p.restitution = in.restitution;
  return p;
}

#if defined(SLAGDEM_HAVE_LANES)
// The coefficients of two contacts, lane 0 and lane 1 (lane_math.hpp).
struct PairCoeffs2 {
  lanes2::D2 y_eff, g_eff, beta, friction, rolling_friction, cohesion;
  PairCoeffs2(const PairCoeffs& a, const PairCoeffs& b)
      : y_eff(a.y_eff, b.y_eff), g_eff(a.g_eff, b.g_eff), beta(a.beta, b.beta), friction(a.friction, b.friction),
        rolling_friction(a.rolling_friction, b.rolling_friction), cohesion(a.cohesion, b.cohesion) {}
};
#endif

// Symmetric n x n table over the case's materials.
class PairTable {
 public:
  PairTable() = default;
  explicit PairTable(const Case& c);
  const PairCoeffs& operator()(int a, int b) const { return table_[static_cast<std::size_t>(a * n_ + b)]; }
  int size() const { return n_; }
  bool defined(int a, int b) const { return set_[static_cast<std::size_t>(a * n_ + b)]; }

 private:
  int n_ = 0;
  std::vector<PairCoeffs> table_;
  std::vector<char> set_;
};

}  // namespace slagdem::contact
