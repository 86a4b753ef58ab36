// Drag laws of the coupling layer: the coefficient beta [kg/s] of the drag on ONE particle,
//     F_d = beta (u_g - v_p),
// from the particle diameter d, the slip speed w = |u_g - v_p|, the gas volume fraction alpha of the
// particle's cell, rho_g and mu_g. beta is the drag as the law states it (the "model A" drag of
// Zhou et al. 2010); what the particle and the gas finally get depends on the interaction model
// (InteractionModel below: model B divides by alpha).
//
// Notation: phi = 1 - alpha (solid fraction), V_p = pi d^3 / 6, Stokes drag 3 pi mu d.
// Two Reynolds numbers appear:  Re_s = rho_g d w / mu_g  (single sphere, no alpha)  and
//                               Re   = alpha rho_g d w / mu_g  (superficial slip alpha w).
//
// "SchillerNaumann" — Schiller & Naumann (1933), single sphere, no alpha dependence; Re_s:
//     C_D = 24/Re_s (1 + 0.15 Re_s^0.687) for Re_s < 1000, C_D = 0.44 for Re_s >= 1000,
//     beta = (pi/8) C_D rho_g d^2 w  (= 3 pi mu d (1 + 0.15 Re_s^0.687) below Re_s = 1000).
// "DiFelice" — Di Felice (1994), Int. J. Multiphase Flow 20, 153, as in Zhou et al. (2010) and
//     CFDEMcoupling's DiFeliceDrag; Re:
//     C_D = (0.63 + 4.8 Re^-1/2)^2,  chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),
//     beta = (pi/8) C_D rho_g d^2 w alpha^2 alpha^-chi  (the single-sphere Dallavalle drag at alpha = 1).
// "Gidaspow" — Gidaspow (1994), Multiphase Flow and Fluidization, per particle as in Zhu et al.
//     (2007, Chem. Eng. Sci. 62, 3378) and MFIX/CFDEMcoupling; Re:
//     alpha <= 0.8 (Ergun 1952):   beta = V_p [150 phi mu_g / (alpha d^2) + 1.75 rho_g w / d]
//     alpha >  0.8 (Wen & Yu 1966): C_D = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 (Re >= 1000),
//                                   beta = V_p (3/4) C_D rho_g w alpha^-1.65 / d.
//     The two branches do not meet at alpha = 0.8 (the law jumps there; kept as published).
// "KochHill" — Hill, Koch & Ladd (2001, J. Fluid Mech. 448, 213 and 243), Koch & Hill (2001, Annu.
//     Rev. Fluid Mech. 33, 619) in the form of van Buijtenen et al. (2011, Chem. Eng. Sci. 66, 2368)
//     used by CFDEMcoupling's KochHillDrag; Re:
//     F0 = (1 + 3 sqrt(phi/2) + 135/64 phi ln phi + 16.14 phi) / (1 + 0.681 phi - 8.48 phi^2 + 8.16 phi^3)
//          for phi < 0.4,  F0 = 10 phi / alpha^3  for phi >= 0.4,
//     F3 = 0.0673 + 0.212 phi + 0.0232 / alpha^5,
//     beta = 18 mu_g V_p / d^2 * alpha^2 (F0 + F3 Re / 2)   (-> 3 pi mu d at phi -> 0, Re -> 0).
// "Beetstra" — Beetstra, van der Hoef & Kuipers (2007, AIChE J. 53, 489), eq. 16, monodisperse, as in
//     CFDEMcoupling's BeetstraDrag; Re:
//     F = 10 phi/alpha^2 + alpha^2 (1 + 1.5 sqrt(phi))
//         + 0.413 Re / (24 alpha^2) * (1/alpha + 3 alpha phi + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1+4 phi)/2),
//     beta = 3 pi mu_g d alpha F   (-> 3 pi mu d at phi -> 0, Re -> 0).
//
// Every law needs 0 < alpha <= 1, d > 0, w >= 0, rho_g > 0, mu_g > 0 (std::domain_error otherwise)
// and is finite at w = 0.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "slagdem/coupling/choices.hpp"

namespace slagdem::coupling {

struct DragInput {
  double diameter = 0.0;    // d [m]
  double slip_speed = 0.0;  // w = |u_g - v_p| [m/s]
  double alpha = 1.0;       // gas volume fraction of the particle's cell
  double rho_g = 5.0;       // [kg/m^3]
  double mu_g = 5e-5;       // [Pa s]
};

class DragLaw {
 public:
  virtual ~DragLaw() = default;
  virtual const char* name() const = 0;
  // beta [kg/s] of F_d = beta (u_g - v_p), the law's drag (model A form)
  virtual double beta(const DragInput& in) const = 0;
};

// The registry of the drag laws is the table of (name, law) in drag.cpp, the only place where their
// names are spelt (the gas solver's reader of dragLaw, its messages and the tests take them from
// here). The registered names, in the table's order (the order of the list above).
std::vector<std::string> drag_law_names();
// The law of that name (exact spelling); std::invalid_argument listing the valid names otherwise.
std::unique_ptr<DragLaw> make_drag_law(const std::string& name);

// ---------------------------------------------------------------------------------------------
// Interaction model (Zhou, Kuang, Chu & Yu, J. Fluid Mech. 661 (2010) 482-510).
//
//   model B (default; the paper's set III, drag only): the particle gets F_p = (beta/alpha)(u_g - v_p)
//     (+ buoyancy -rho_g V_p g when gravity is on); the gas momentum equation has -grad p (not
//     alpha grad p) and the exchange -K_sl (u_g - U_s) with K_sl built from beta/alpha.
//   model A (the paper's set II): the particle gets F_p = beta (u_g - v_p) - V_p grad p; the gas has
//     -alpha grad p and the exchange -K_sl (u_g - U_s) with K_sl built from beta.
//
// In both models the exchange term carries exactly the drag part, so the momentum bookkeeping of the
// coupling loop is the same; the pressure-gradient / buoyancy part is balanced through the gas's
// pressure term. (Dividing by alpha in model B follows the paper's derivation of set III from set I;
// MFIX and CFDEMcoupling do the same.)
enum class InteractionModel { A, B };

// The registry of the interaction models' names (choices.hpp).
inline constexpr NamedChoice<InteractionModel> kInteractionModels[] = {
    {InteractionModel::A, "A"},
    {InteractionModel::B, "B"},
};

InteractionModel parse_interaction_model(const std::string& name);  // a name of kInteractionModels
const char* to_string(InteractionModel m);

// beta of the particle's drag under the model: beta (A) or beta / alpha (B).
inline double effective_beta(InteractionModel m, double beta_law, double alpha) {
  return m == InteractionModel::B ? beta_law / alpha : beta_law;
}

}  // namespace slagdem::coupling
