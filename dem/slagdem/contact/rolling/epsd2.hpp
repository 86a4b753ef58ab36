// Rolling model `epsd2` (elastic-plastic spring, no dashpot), as LIGGGHTS 3.8
// (rolling_model_epsd2; Ai et al., Powder Technol. 206 (2011), model C without damping):
//   k_r = k_t R*^2,  M_r += k_r w_r,t dt  (w_r,t: w_r with its component along n removed),
//   |M_r| <= mu_r |F_n| R* (F_n elastic + damping), torque -M_r on i, +M_r on j.
// M_r is kept per contact and forgotten when the contact ends. Against a wall LIGGGHTS uses
// the contact-point spin w_i (R - delta/2)/(R - delta) as w_r; slagdem does the same.
#pragma once

#include <cmath>

#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

struct RollingEpsd2 {
  static constexpr const char* name = "epsd2";
  static constexpr int history_size = 3;  // M_r [N m]

  template <class P, class V, class H>
  static void eval(const P& p, const ContactT<V>& c, const NormalStateT<V>& ns, H hist, double dt,
                   ContactResultT<V>& out) {
    using std::fabs;
    V wr = c.wall ? V(c.wi * (c.cri / c.dist)) : V(c.wi - c.wj);
    wr -= wr.dot(c.n) * c.n;
    const num_t<V> kr = ns.kt * c.reff * c.reff;
    V m = load3(hist, 0);
    m += (dt * kr) * wr;
    const num_t<V> mag = m.norm();
    const num_t<V> limit = fabs(ns.fn) * c.reff * p.rolling_friction;
    const auto capped = mag > limit;
    m = select(capped, V(m * quotient_where(capped, limit, mag)), m);
    store3(hist, 0, m);
    out.torque_i -= m;
    out.torque_j += m;
  }
};

}  // namespace slagdem::contact
