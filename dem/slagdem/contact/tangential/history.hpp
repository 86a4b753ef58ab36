// Tangential model `history`: Mindlin spring on the accumulated tangential displacement with
// a Coulomb limit, as LIGGGHTS 3.8 (tangential_model_history).
//  xi += v_t,rel dt, then xi -= (xi.n) n (keeps xi in the tangent plane as the contact rotates);
//  F_t = -k_t xi; if |F_t| > mu |F_n| (F_n elastic + damping, no cohesion): F_t scaled onto the
//  limit, xi = -F_t/k_t, no damping; otherwise F_t -= gamma_t v_t,rel.
// v_t,rel is the relative velocity of the contact points: v_t + n x (cri w_i + crj w_j),
// with lever arms R - delta/2. Torque on i: -cri n x F_t; on j: -crj n x F_t.
#pragma once

#include <cmath>

#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

struct TangentialHistory {
  static constexpr const char* name = "history";
  static constexpr int history_size = 3;  // xi [m]
  // xi is forgotten when the contact ends
  static constexpr bool keep_after_separation = false;

  // (sliding or sticking is a select, not a branch: both are computed and one is kept)
  template <class P, class V, class H>
  static void eval(const P& p, const ContactT<V>& c, const NormalStateT<V>& ns, H hist, double dt,
                   ContactResultT<V>& out) {
    using std::fabs;
    const V vt = c.vr - ns.vn * c.n;
    const V wr = c.cri * c.wi + c.crj * c.wj;
    const V vtr = vt + c.n.cross(wr);
    V xi = load3(hist, 0) + vtr * dt;
    xi -= xi.dot(c.n) * c.n;
    const V ft_stick = -ns.kt * xi;
    const num_t<V> ft_shear = ns.kt * xi.norm();
    const num_t<V> ft_limit = p.friction * fabs(ns.fn);
    const auto slide = ft_shear > ft_limit;
    const auto positive = ft_shear > 0.0;
    const auto scaled = slide & positive;
    // sliding: F_t onto the limit, xi = -F_t/k_t (F_t = 0 and xi kept if |F_t| is 0)
    const V ft_slide = ft_stick * quotient_where(scaled, ft_limit, ft_shear);
    const V ft = select(slide, select(positive, ft_slide, V(V::Zero())), V(ft_stick - ns.gammat * vtr));
    xi = select(scaled, V(-ft_slide / select(scaled, ns.kt, num_t<V>(1.0))), xi);
    store3(hist, 0, xi);
    const V nxf = c.n.cross(ft);
    out.f_i += ft;
    out.torque_i -= c.cri * nxf;
    out.torque_j -= c.crj * nxf;
  }
};

// Tangential model `history_liggghts`: the same force, with LIGGGHTS 3.8's bookkeeping of xi:
// when a pair separates its xi is not cleared, and if the pair touches again before the next
// neighbour-list rebuild the new contact starts from the old xi (a rebuild keeps the history of
// touching pairs only). slagdem's `history` starts every contact from xi = 0. Offered to reproduce
// LIGGGHTS runs exactly (the cross-check, tools/liggghts/); the difference is a few per cent of
// the tangential force of the few pairs that touch again within one list lifetime.
struct TangentialHistoryLiggghts : TangentialHistory {
  static constexpr const char* name = "history_liggghts";
  static constexpr bool keep_after_separation = true;
};

}  // namespace slagdem::contact
