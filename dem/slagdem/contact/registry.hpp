// The one table of contact-model names a case file may use (`models:` section).
// The case reader validates against these arrays; the force kernels are selected by the same names.
#pragma once

#include <array>
#include <string_view>

namespace slagdem::contact {

// models.normal: Hertz spring-dashpot as LIGGGHTS 3.8 (DESIGN §2)
inline constexpr std::array<std::string_view, 1> normal_models{"hertz"};
// models.tangential: Mindlin spring with history and Coulomb cap (DESIGN §2)
inline constexpr std::array<std::string_view, 1> tangential_models{"history"};
// models.rolling: constant directional torque, spring-limited (LIGGGHTS epsd2), CDT that cannot
// reverse the relative rotation within one step, or off
inline constexpr std::array<std::string_view, 4> rolling_models{"none", "cdt", "epsd2", "cdt_noreverse"};
// models.cohesion: simplified JKR (A = pi a^2, LIGGGHTS), the paper's eq. 9 area, or off
inline constexpr std::array<std::string_view, 3> cohesion_models{"none", "sjkr", "paper_eq9"};

template <std::size_t N>
constexpr bool is_one_of(const std::array<std::string_view, N>& names, std::string_view name) {
  for (auto n : names)
    if (n == name) return true;
  return false;
}

}  // namespace slagdem::contact
