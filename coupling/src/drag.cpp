// Drag laws (formulas and sources in drag.hpp and coupling/README.md).
#include "slagdem/coupling/drag.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "slagdem/coupling/types.hpp"

namespace slagdem::coupling {
namespace {

void check(const DragInput& in, const char* law) {
  if (!(in.diameter > 0.0) || !(in.slip_speed >= 0.0) || !(in.alpha > 0.0 && in.alpha <= 1.0) ||
      !(in.rho_g > 0.0) || !(in.mu_g > 0.0) || !std::isfinite(in.slip_speed) ||
      !std::isfinite(in.diameter)) {
    std::ostringstream s;
    s << law << " drag: needs d > 0, slip >= 0, 0 < alpha <= 1, rho_g > 0, mu_g > 0 (got d = "
      << in.diameter << ", slip = " << in.slip_speed << ", alpha = " << in.alpha
      << ", rho_g = " << in.rho_g << ", mu_g = " << in.mu_g << ")";
    throw std::domain_error(s.str());
  }
}

double volume_of_diameter(double d) { return kPi * d * d * d / 6.0; }

// Single-sphere C_D w (Schiller-Naumann with the 0.44 plateau) written so that it is finite at w = 0:
// 24/Re (1 + 0.15 Re^0.687) w = 24 mu / (rho d_eff) (1 + ...), Re = rho d_eff w / mu.
double cd_times_w_sn(double re, double w, double mu_over_rho_d) {
  if (re < 1000.0) return 24.0 * mu_over_rho_d * (1.0 + 0.15 * std::pow(re, 0.687));
  return 0.44 * w;
}

class SchillerNaumann final : public DragLaw {
 public:
  static constexpr const char* kName = "SchillerNaumann";
  const char* name() const override { return kName; }
  double beta(const DragInput& in) const override {
    check(in, name());
    const double d = in.diameter, w = in.slip_speed;
    const double re = in.rho_g * d * w / in.mu_g;  // single sphere: no alpha
    const double cdw = cd_times_w_sn(re, w, in.mu_g / (in.rho_g * d));
    return kPi / 8.0 * cdw * in.rho_g * d * d;
  }
};

class DiFelice final : public DragLaw {
 public:
  static constexpr const char* kName = "DiFelice";
  const char* name() const override { return kName; }
  double beta(const DragInput& in) const override {
    check(in, name());
    const double d = in.diameter, w = in.slip_speed, a = in.alpha;
    const double re = a * in.rho_g * d * w / in.mu_g;
    // C_D w = (0.63 sqrt(w) + 4.8 sqrt(w/Re))^2 with w/Re = mu / (alpha rho d): finite at w = 0
    const double root = 0.63 * std::sqrt(w) + 4.8 * std::sqrt(in.mu_g / (a * in.rho_g * d));
    const double cdw = root * root;
    // chi -> 3.7 as Re -> 0 (log10 -> -inf); written out to avoid log10(0)
    const double chi =
        re > 0.0 ? 3.7 - 0.65 * std::exp(-0.5 * (1.5 - std::log10(re)) * (1.5 - std::log10(re))) : 3.7;
    return kPi / 8.0 * cdw * in.rho_g * d * d * std::pow(a, 2.0 - chi);
  }
};

class Gidaspow final : public DragLaw {
 public:
  static constexpr const char* kName = "Gidaspow";
  const char* name() const override { return kName; }
  double beta(const DragInput& in) const override {
    check(in, name());
    const double d = in.diameter, w = in.slip_speed, a = in.alpha, phi = 1.0 - a;
    const double vp = volume_of_diameter(d);
    if (a <= 0.8) {  // Ergun (alpha = 0.8 itself on this side, as CFDEMcoupling)
      return vp * (150.0 * phi * in.mu_g / (a * d * d) + 1.75 * in.rho_g * w / d);
    }
    // Wen & Yu
    const double re = a * in.rho_g * d * w / in.mu_g;
    const double cdw = cd_times_w_sn(re, w, in.mu_g / (a * in.rho_g * d));
    return vp * 0.75 * cdw * in.rho_g * std::pow(a, -1.65) / d;
  }
};

class KochHill final : public DragLaw {
 public:
  static constexpr const char* kName = "KochHill";
  const char* name() const override { return kName; }
  double beta(const DragInput& in) const override {
    check(in, name());
    const double d = in.diameter, w = in.slip_speed, a = in.alpha, phi = 1.0 - a;
    const double re = a * in.rho_g * d * w / in.mu_g;
    double f0;
    if (phi < 0.4) {
      const double phi_ln_phi = phi > 0.0 ? phi * std::log(phi) : 0.0;
      f0 = (1.0 + 3.0 * std::sqrt(phi / 2.0) + 135.0 / 64.0 * phi_ln_phi + 16.14 * phi) /
           (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi);
    } else {
      f0 = 10.0 * phi / (a * a * a);
    }
    const double f3 = 0.0673 + 0.212 * phi + 0.0232 / std::pow(a, 5);
    const double vp = volume_of_diameter(d);
    return 18.0 * in.mu_g * vp / (d * d) * a * a * (f0 + 0.5 * f3 * re);
  }
};

class Beetstra final : public DragLaw {
 public:
  static constexpr const char* kName = "Beetstra";
  const char* name() const override { return kName; }
  double beta(const DragInput& in) const override {
    check(in, name());
    const double d = in.diameter, w = in.slip_speed, a = in.alpha, phi = 1.0 - a;
    const double re = a * in.rho_g * d * w / in.mu_g;
    double f = 10.0 * phi / (a * a) + a * a * (1.0 + 1.5 * std::sqrt(phi));
    if (re > 0.0) {  // the inertial term vanishes as Re -> 0
      f += 0.413 * re / (24.0 * a * a) * (1.0 / a + 3.0 * a * phi + 8.4 * std::pow(re, -0.343)) /
           (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -0.5 * (1.0 + 4.0 * phi)));
    }
    return 3.0 * kPi * in.mu_g * d * a * f;
  }
};

// The registry of the drag laws: each law's name (its kName) and how to make it, in the order of
// drag_law_names().
struct RegisteredLaw {
  const char* name;
  std::unique_ptr<DragLaw> (*make)();
};

template <class Law>
std::unique_ptr<DragLaw> make_law() {
  return std::make_unique<Law>();
}

constexpr RegisteredLaw kDragLaws[] = {
    {SchillerNaumann::kName, &make_law<SchillerNaumann>},
    {DiFelice::kName, &make_law<DiFelice>},
    {Gidaspow::kName, &make_law<Gidaspow>},
    {KochHill::kName, &make_law<KochHill>},
    {Beetstra::kName, &make_law<Beetstra>},
};

}  // namespace

std::vector<std::string> drag_law_names() {
  std::vector<std::string> names;
  for (const auto& law : kDragLaws) names.emplace_back(law.name);
  return names;
}

std::unique_ptr<DragLaw> make_drag_law(const std::string& name) {
  for (const auto& law : kDragLaws)
    if (name == law.name) return law.make();
  throw std::invalid_argument("unknown drag law '" + name + "'; valid names: " + joined_names(drag_law_names()));
}

InteractionModel parse_interaction_model(const std::string& name) {
  return parse_choice(kInteractionModels, name, "interaction model", " (Zhou et al. 2010; B is the default)");
}

const char* to_string(InteractionModel m) { return choice_name(kInteractionModels, m); }

}  // namespace slagdem::coupling
