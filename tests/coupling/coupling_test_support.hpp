// Shared helpers of the coupling tests: reference drag formulas written out from the literature in
// their force / per-volume form (independently of coupling/src/drag.cpp), a minimal DEM (fluid force
// as a kick, then a drift), a frozen uniform gas and a 0-D implicit gas per cell.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "slagdem/coupling/coupling_loop.hpp"

namespace slagdem::coupling::test {

inline constexpr double kRho = 5.0;     // gas density of the reference case [kg/m^3]
inline constexpr double kMu = 5e-5;     // gas viscosity [Pa s]
inline constexpr double kRadius = 1e-4; // particle radius [m]
inline constexpr double kRhoP = 1100.0; // particle density [kg/m^3]
inline constexpr double kPiT = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Reference beta [kg/s] of the drag on one sphere of diameter d at slip w and gas fraction a,
// written as the literature writes each law (force F_d = beta w, or a per-volume coefficient
// beta_vol with F_d = beta_vol V_p / phi w).
inline double ref_cd_single_sphere(double re) {  // Schiller-Naumann / Wen-Yu
  return re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
}

inline double ref_beta(const std::string& law, double d, double w, double a, double rho = kRho,
                       double mu = kMu) {
  const double phi = 1.0 - a;
  const double vp = kPiT * d * d * d / 6.0;
  const double area = kPiT * d * d / 4.0;
  if (law == "SchillerNaumann") {  // F = C_D rho A w^2 / 2, Re without alpha
    const double re = rho * d * w / mu;
    return 0.5 * ref_cd_single_sphere(re) * rho * area * w;
  }
  const double re = a * rho * d * w / mu;
  if (law == "DiFelice") {  // F = C_D rho A alpha^2 w^2 / 2 * alpha^-chi
    const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2.0);
    return 0.5 * cd * rho * area * a * a * w * std::pow(a, -chi);
  }
  if (law == "Gidaspow") {  // per volume of mixture, then per particle V_p / phi
    double bvol;
    if (a <= 0.8)
      bvol = 150.0 * phi * phi * mu / (a * d * d) + 1.75 * phi * rho * w / d;
    else
      bvol = 0.75 * ref_cd_single_sphere(re) * a * phi * rho * w / d * std::pow(a, -2.65);
    return bvol * vp / phi;
  }
  if (law == "KochHill") {  // beta_vol = 18 mu alpha^2 phi / d^2 (F0 + F3 Re / 2)
    const double f0 = phi < 0.4 ? (1.0 + 3.0 * std::sqrt(phi / 2.0) + 135.0 / 64.0 * phi * std::log(phi) + 16.14 * phi) /
                                      (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * std::pow(phi, 3))
                                : 10.0 * phi / std::pow(a, 3);
    const double f3 = 0.0673 + 0.212 * phi + 0.0232 / std::pow(a, 5);
    const double bvol = 18.0 * mu * a * a * phi / (d * d) * (f0 + 0.5 * f3 * re);
    return bvol * vp / phi;
  }
  if (law == "Beetstra") {  // F_d = 3 pi mu d (alpha w) F(phi, Re)
    const double f = 10.0 * phi / (a * a) + a * a * (1.0 + 1.5 * std::sqrt(phi)) +
                     0.413 * re / (24.0 * a * a) * (1.0 / a + 3.0 * a * phi + 8.4 * std::pow(re, -0.343)) /
                         (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -(1.0 + 4.0 * phi) / 2.0));
    return 3.0 * kPiT * mu * d * (a * w) * f / w;
  }
  throw std::invalid_argument("ref_beta: " + law);
}

// The coupling's view of particles held in separate arrays.
inline ParticleArrays particle_arrays(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                                      const std::vector<double>& r, const std::vector<double>& m) {
  ParticleArrays p;
  p.n = x.size();
  p.x = x.data();
  p.v = v.data();
  p.radius = r.data();
  p.mass = m.data();
  return p;
}

// ---------------------------------------------------------------------------------------------
// Minimal DEM: per step the fluid force as a kick of the whole step, then the drift (no contacts).
class KickDriftDem final : public DemStepper {
 public:
  std::vector<Vec3> x, v, f;
  std::vector<double> r, m;
  void add(const Vec3& xi, const Vec3& vi, double ri, double mi) {
    x.push_back(xi);
    v.push_back(vi);
    r.push_back(ri);
    m.push_back(mi);
  }
  ParticleArrays particles() const override { return particle_arrays(x, v, r, m); }
  void step(double dt, FluidForce& fluid) override {
    f.resize(x.size());
    fluid.evaluate(particles(), dt, f.data());
    for (std::size_t i = 0; i < x.size(); ++i) {
      v[i] += f[i] * (dt / m[i]);
      x[i] += dt * v[i];
    }
  }
  void add_velocity(const Vec3* dv) override {
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += dv[i];
  }
  Vec3 momentum() const {
    Vec3 s = Vec3::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) s += m[i] * v[i];
    return s;
  }
};

// A gas that does not change (a uniform stream for one-way tests).
class FrozenGas final : public GasSolver {
 public:
  explicit FrozenGas(std::vector<Vec3> u) : u_(std::move(u)) {}
  const Vec3* velocity() const override { return u_.data(); }
  void advance(const ExchangeFields&, double) override {}

 private:
  std::vector<Vec3> u_;
};

// 0-D gas per cell with the implicit exchange solved exactly:
//   rho alpha (u^{n+1} - u^n) / dt_g = K (U_s - u^{n+1})
class CellwiseGas final : public GasSolver {
 public:
  CellwiseGas(std::vector<Vec3> u, double rho) : u_(std::move(u)), rho_(rho) {}
  const Vec3* velocity() const override { return u_.data(); }
  void advance(const ExchangeFields& ex, double dt) override {
    last_alpha_ = ex.alpha;
    for (std::size_t c = 0; c < u_.size(); ++c) {
      const double ra = rho_ * ex.alpha[c];
      u_[c] = (ra * u_[c] + dt * ex.K[c] * ex.Us[c]) / (ra + dt * ex.K[c]);
    }
  }
  const std::vector<Vec3>& u() const { return u_; }
  const std::vector<double>& last_alpha() const { return last_alpha_; }

 private:
  std::vector<Vec3> u_;
  double rho_;
  std::vector<double> last_alpha_;
};

}  // namespace slagdem::coupling::test
