// Rolling model `none`: no rolling resistance.
#pragma once

#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

struct RollingNone {
  static constexpr const char* name = "none";
  static constexpr int history_size = 0;
  static void eval(const PairCoeffs&, const Contact&, const NormalState&, double*, double,
                   ContactResult&) {}
};

}  // namespace slagdem::contact
