// Cohesion models: an attractive normal force -c A n while the surfaces overlap (delta > 0);
// not damped and not part of the Coulomb limit (LIGGGHTS's default, tangential_reduce off).
//  `sjkr` (simplified JKR, LIGGGHTS 3.8 cohesion_model_sjkr): A = pi a^2, a the radius of the
//     circle where the two spheres' surfaces meet:
//     a^2 = -(d-ri-rj)(d+ri-rj)(d-ri+rj)(d+ri+rj) / (4 d^2); against a wall A = pi (R^2 - s^2),
//     s the centre's distance to the wall.
//  `paper_eq9`: the area printed as eq. 9 of the reference study, A = pi/4 [R^2 - (R - delta)^2],
//     with R = 2R* (= R_p for equal spheres) for a pair and R_i against a wall. For small delta it
//     is about half of the sjkr area for a pair (a quarter against a wall).
//  `none`: no cohesion.
#pragma once

#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"

namespace slagdem::contact {

struct CohesionNone {
  static constexpr const char* name = "none";
  static double area(const Contact&) { return 0.0; }
  template <class P, class V>
  static void eval(const P&, const ContactT<V>&, ContactResultT<V>&) {}
};

struct CohesionSjkr {
  static constexpr const char* name = "sjkr";
  template <class V>
  static num_t<V> area(const ContactT<V>& c) {
    if (c.wall) return pi * (c.ri * c.ri - c.dist * c.dist);
    const num_t<V> d = c.dist, ri = c.ri, rj = c.rj;
    return -pi / 4.0 * ((d - ri - rj) * (d + ri - rj) * (d - ri + rj) * (d + ri + rj)) / (d * d);
  }
  template <class P, class V>
  static void eval(const P& p, const ContactT<V>& c, ContactResultT<V>& out) {
    out.f_i -= (p.cohesion * area(c)) * c.n;
  }
};

struct CohesionPaperEq9 {
  static constexpr const char* name = "paper_eq9";
  template <class V>
  static num_t<V> area(const ContactT<V>& c) {
    const num_t<V> r = c.wall ? c.ri : 2.0 * c.reff;
    const num_t<V> rd = r - c.delta;
    return pi / 4.0 * (r * r - rd * rd);
  }
  template <class P, class V>
  static void eval(const P& p, const ContactT<V>& c, ContactResultT<V>& out) {
    out.f_i -= (p.cohesion * area(c)) * c.n;
  }
};

}  // namespace slagdem::contact
