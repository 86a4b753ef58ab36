// Normal model `hertz`: Hertz spring with restitution-based damping, as LIGGGHTS 3.8
// (normal_model_hertz): S_n = 2Y* sqrt(R* d), S_t = 8G* sqrt(R* d), k_n = 4/3 Y* sqrt(R* d),
// k_t = S_t, gamma_{n,t} = -2 sqrt(5/6) beta sqrt(S_{n,t} m*), F_n = k_n d - gamma_n v_n.
// The damping gives a restitution coefficient equal to e at every impact speed
// (Tsuji et al., Powder Technol. 71 (1992); constant sqrt(5/6) as in LIGGGHTS). No clamp of
// attraction at the end of a damped contact (LIGGGHTS's default `limitForce off`).
#pragma once

#include <cmath>

#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

struct Hertz {
  static constexpr const char* name = "hertz";
  static constexpr double sqrt_five_sixths = 0.91287092917527685576;

  template <class P, class V>
  static NormalStateT<V> eval(const P& p, const ContactT<V>& c) {
    using std::sqrt;
    NormalStateT<V> s;
    const num_t<V> sq = sqrt(c.reff * c.delta);
    const num_t<V> sn = 2.0 * p.y_eff * sq;
    const num_t<V> st = 8.0 * p.g_eff * sq;
    s.kn = 4.0 / 3.0 * p.y_eff * sq;
    s.kt = st;
    s.gamman = -2.0 * sqrt_five_sixths * p.beta * sqrt(sn * c.meff);
    s.gammat = -2.0 * sqrt_five_sixths * p.beta * sqrt(st * c.meff);
    s.vn = c.vr.dot(c.n);
    s.fn = s.kn * c.delta - s.gamman * s.vn;
    return s;
  }
};

}  // namespace slagdem::contact
