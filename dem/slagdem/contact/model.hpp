// A contact model: the sub-models composed in one fixed order
//   normal -> cohesion -> tangential (Coulomb limit on the normal force without cohesion) -> rolling
// (LIGGGHTS 3.8's order). The choice is made once per run: `with_model` turns the case's model
// names (registry.hpp) into one of these types and calls a generic function with it, so the pair loop is
// compiled for that combination with every sub-model inlined: no virtual call or string test
// per contact.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "slagdem/case.hpp"
#include "slagdem/contact/contact.hpp"
#include "slagdem/contact/pair_coeffs.hpp"
#include "slagdem/contact/registry.hpp"

namespace slagdem::contact {

template <class Normal, class Tangential, class Rolling, class Cohesion>
struct Model {
  using normal_type = Normal;
  using tangential_type = Tangential;
  using rolling_type = Rolling;
  using cohesion_type = Cohesion;
  // doubles of history per contact: the tangential part first, then the rolling part
  static constexpr int history_size = Tangential::history_size + Rolling::history_size;

  // One contact (PairCoeffs, Contact, double* history) or two in lanes (PairCoeffs2, ContactT<lanes2::V3>,
  // lanes2::Hist2): the same formulas, the same bits per contact (lane_math.hpp).
  template <class P, class V, class H>
  static ContactResultT<V> evaluate(const P& p, const ContactT<V>& c, H hist, double dt) {
    ContactResultT<V> out;
    const NormalStateT<V> ns = Normal::eval(p, c);
    out.f_i = ns.fn * c.n;
    Cohesion::eval(p, c, out);
    Tangential::eval(p, c, ns, hist, dt, out);
    Rolling::eval(p, c, ns, hist + Tangential::history_size, dt, out);
    return out;
  }
};

namespace detail {
// Calls f(T{}) for the T of the list whose name is `name`.
template <class R, class F, class... T>
R select(TypeList<T...>, std::string_view name, const char* what, F&& f) {
  R out{};
  bool found = false;
  ((!found && name == std::string_view(T::name) ? (out = f(T{}), found = true) : false), ...);
  if (!found) throw std::invalid_argument("unknown " + std::string(what) + " model '" + std::string(name) + "'");
  return out;
}
}  // namespace detail

// Calls f(Model<...>{}) for the models named in the case and returns its result (type R).
template <class R, class F>
R with_model(const Models& m, F&& f) {
  using detail::select;
  return select<R>(NormalModels{}, m.normal, "normal", [&](auto n) {
    return select<R>(TangentialModels{}, m.tangential, "tangential", [&](auto t) {
      return select<R>(RollingModels{}, m.rolling, "rolling", [&](auto r) {
        return select<R>(CohesionModels{}, m.cohesion, "cohesion", [&](auto c) {
          return f(Model<decltype(n), decltype(t), decltype(r), decltype(c)>{});
        });
      });
    });
  });
}

}  // namespace slagdem::contact
