// Rolling model `none`: no rolling resistance.
#pragma once

#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

struct RollingNone {
  static constexpr const char* name = "none";
  static constexpr int history_size = 0;
  template <class P, class V, class H>
  static void eval(const P&, const ContactT<V>&, const NormalStateT<V>&, H, double, ContactResultT<V>&) {}
};

}  // namespace slagdem::contact
