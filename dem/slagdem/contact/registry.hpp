// The one registration table of contact sub-models: the type lists below. The case reader
// validates `models:` names against the name arrays derived from them (and lists them in its
// error messages); the run selects the kernel types from the same lists (model.hpp).
#pragma once

#include <array>
#include <string_view>

#include "slagdem/contact/cohesion/cohesion_models.hpp"
#include "slagdem/contact/normal/hertz.hpp"
#include "slagdem/contact/rolling/cdt.hpp"
#include "slagdem/contact/rolling/epsd2.hpp"
#include "slagdem/contact/rolling/none.hpp"
#include "slagdem/contact/tangential/history.hpp"

namespace slagdem::contact {

template <class... T>
struct TypeList {};

// models.normal: Hertz spring-dashpot as LIGGGHTS 3.8
using NormalModels = TypeList<Hertz>;
// models.tangential: Mindlin spring with history and Coulomb limit; the same with LIGGGHTS 3.8's
// bookkeeping of the history of pairs that separate and touch again before a list rebuild
using TangentialModels = TypeList<TangentialHistory, TangentialHistoryLiggghts>;
// models.rolling: off, constant directional torque (LIGGGHTS cdt), spring-limited (LIGGGHTS epsd2),
// cdt that cannot reverse the relative rotation within one step (slagdem)
using RollingModels = TypeList<RollingNone, RollingCdt, RollingEpsd2, RollingCdtNoReverse>;
// models.cohesion: off, simplified JKR (A = pi a^2, LIGGGHTS), the study's eq. 9 area
using CohesionModels = TypeList<CohesionNone, CohesionSjkr, CohesionPaperEq9>;

template <class... T>
constexpr std::array<std::string_view, sizeof...(T)> names_of(TypeList<T...>) {
  return {std::string_view(T::name)...};
}

inline constexpr auto normal_models = names_of(NormalModels{});
inline constexpr auto tangential_models = names_of(TangentialModels{});
inline constexpr auto rolling_models = names_of(RollingModels{});
inline constexpr auto cohesion_models = names_of(CohesionModels{});

template <std::size_t N>
constexpr bool is_one_of(const std::array<std::string_view, N>& names, std::string_view name) {
  for (auto n : names)
    if (n == name) return true;
  return false;
}

}  // namespace slagdem::contact
