// A contact model: the sub-models composed in one fixed order
//   normal -> cohesion -> tangential (Coulomb limit on the normal force without cohesion) -> rolling
// (LIGGGHTS 3.8's order). The choice is made once per run: `with_model` turns the case's model
// names into one of these types and calls a generic function with it, so the pair loop is
// compiled for that combination with every sub-model inlined: no virtual call or string test
// per contact.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "slagdem/case.hpp"
#include "slagdem/contact/cohesion/cohesion_models.hpp"
#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/normal/hertz.hpp"
#include "slagdem/contact/pair_coeffs.hpp"
#include "slagdem/contact/rolling/cdt.hpp"
#include "slagdem/contact/rolling/epsd2.hpp"
#include "slagdem/contact/rolling/none.hpp"
#include "slagdem/contact/tangential/history.hpp"

namespace slagdem::contact {

template <class Normal, class Tangential, class Rolling, class Cohesion>
struct Model {
  using normal_type = Normal;
  using tangential_type = Tangential;
  using rolling_type = Rolling;
  using cohesion_type = Cohesion;
  // doubles of history per contact: the tangential part first, then the rolling part
  static constexpr int history_size = Tangential::history_size + Rolling::history_size;

  static ContactResult evaluate(const PairCoeffs& p, const Contact& c, double* hist, double dt) {
    ContactResult out;
    const NormalState ns = Normal::eval(p, c);
    out.f_i = ns.fn * c.n;
    Cohesion::eval(p, c, out);
    Tangential::eval(p, c, ns, hist, dt, out);
    Rolling::eval(p, c, ns, hist + Tangential::history_size, dt, out);
    return out;
  }
};

namespace detail {
template <class F, class R>
decltype(auto) with_cohesion(std::string_view name, F&& f) {
  if (name == CohesionNone::name) return f(Model<Hertz, TangentialHistory, R, CohesionNone>{});
  if (name == CohesionSjkr::name) return f(Model<Hertz, TangentialHistory, R, CohesionSjkr>{});
  if (name == CohesionPaperEq9::name) return f(Model<Hertz, TangentialHistory, R, CohesionPaperEq9>{});
  throw std::invalid_argument("unknown cohesion model '" + std::string(name) + "'");
}
}  // namespace detail

// Calls f(Model<...>{}) for the models named in the case (names from contact/registry.hpp).
template <class F>
decltype(auto) with_model(const Models& m, F&& f) {
  if (m.normal != Hertz::name) throw std::invalid_argument("unknown normal model '" + m.normal + "'");
  if (m.tangential != TangentialHistory::name)
    throw std::invalid_argument("unknown tangential model '" + m.tangential + "'");
  if (m.rolling == RollingNone::name) return detail::with_cohesion<F, RollingNone>(m.cohesion, std::forward<F>(f));
  if (m.rolling == RollingCdt::name) return detail::with_cohesion<F, RollingCdt>(m.cohesion, std::forward<F>(f));
  if (m.rolling == RollingEpsd2::name) return detail::with_cohesion<F, RollingEpsd2>(m.cohesion, std::forward<F>(f));
  if (m.rolling == RollingCdtNoReverse::name)
    return detail::with_cohesion<F, RollingCdtNoReverse>(m.cohesion, std::forward<F>(f));
  throw std::invalid_argument("unknown rolling model '" + m.rolling + "'");
}

}  // namespace slagdem::contact
