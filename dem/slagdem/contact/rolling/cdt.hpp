// Rolling model `cdt` (constant directional torque), as LIGGGHTS 3.8 (rolling_model_cdt):
//   w_r = w_i - w_j (w_i against a wall),
//   M_r = mu_r (k_n delta) R* w_r/|w_r|, then its component along n removed;
//   torque -M_r on i, +M_r on j. The force is the elastic normal force only; against a wall
//   R* = R_i. Note: LIGGGHTS normalises by the full |w_r| before removing the normal part, so
//   a spin component about n shortens the torque; slagdem does the same. Normalising the tangential
//   part instead would differ only when w_r has a component along n.
// See Ai et al., Powder Technol. 206 (2011) 269 (model A).
#pragma once

#include <cmath>

#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

struct RollingCdt {
  static constexpr const char* name = "cdt";
  static constexpr int history_size = 0;

  // (zero where |w_i - w_j| is not > 0)
  template <class P, class V>
  static V torque(const P& p, const ContactT<V>& c, const NormalStateT<V>& ns) {
    const V wr = c.wi - c.wj;
    const num_t<V> mag = wr.norm();
    const auto spinning = mag > 0.0;
    V m = quotient_where(spinning, p.rolling_friction * ns.kn * c.delta * c.reff, mag) * wr;
    m -= m.dot(c.n) * c.n;
    return select(spinning, m, V(V::Zero()));
  }

  template <class P, class V, class H>
  static void eval(const P& p, const ContactT<V>& c, const NormalStateT<V>& ns, H, double,
                   ContactResultT<V>& out) {
    const V m = torque(p, c, ns);
    out.torque_i -= m;
    out.torque_j += m;
  }
};

// Rolling model `cdt_noreverse` (slagdem's own): the cdt torque, capped so that within one
// time step it can at most stop the tangential relative rotation, never reverse it. With the
// study's mu_r = 5e3 the plain cdt torque reverses the spin every step at dt = 1e-8 s and the
// particle chatters; this variant removes that time-step artefact while giving the same
// torque whenever the cdt torque would not overshoot.
struct RollingCdtNoReverse {
  static constexpr const char* name = "cdt_noreverse";
  static constexpr int history_size = 0;

  template <class P, class V, class H>
  static void eval(const P& p, const ContactT<V>& c, const NormalStateT<V>& ns, H, double dt,
                   ContactResultT<V>& out) {
    V m = RollingCdt::torque(p, c, ns);
    const num_t<V> mmag = m.norm();
    V wr = c.wi - c.wj;
    wr -= wr.dot(c.n) * c.n;
    // change of the relative rotation over one step under torque m: dt (1/I_i + 1/I_j) |m|
    const num_t<V> cap = wr.norm() / (dt * (c.inv_inertia_i + c.inv_inertia_j));
    const auto capped = (mmag > 0.0) & (mmag > cap);
    m = select(capped, V(m * quotient_where(capped, cap, mmag)), m);
    out.torque_i -= m;
    out.torque_j += m;
  }
};

}  // namespace slagdem::contact
