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

  static void eval(const PairCoeffs& p, const Contact& c, const NormalState& ns, double* hist,
                   double dt, ContactResult& out) {
    const Vec3 vt = c.vr - ns.vn * c.n;
    const Vec3 wr = c.cri * c.wi + c.crj * c.wj;
    const Vec3 vtr = vt + c.n.cross(wr);
    Vec3 xi(hist[0] + vtr.x() * dt, hist[1] + vtr.y() * dt, hist[2] + vtr.z() * dt);
    xi -= xi.dot(c.n) * c.n;
    Vec3 ft = -ns.kt * xi;
    const double ft_shear = ns.kt * xi.norm();
    const double ft_limit = p.friction * std::fabs(ns.fn);
    if (ft_shear > ft_limit) {
      if (ft_shear > 0.0) {
        ft *= ft_limit / ft_shear;
        xi = -ft / ns.kt;
      } else {
        ft.setZero();
      }
    } else {
      ft -= ns.gammat * vtr;
    }
    hist[0] = xi.x();
    hist[1] = xi.y();
    hist[2] = xi.z();
    const Vec3 nxf = c.n.cross(ft);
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
