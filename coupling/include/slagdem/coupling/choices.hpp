// The registries of the coupling layer's named choices. Each kind of choice (void fraction model,
// interaction model, interpolation; the drag laws have theirs in drag.cpp, listed by
// drag_law_names()) has one table of (value, name) here, in its header, and that table is the only
// place where its names are spelt: parse_*, to_string, the lists of valid names in the messages and
// the gas solver's readers of constant/couplingProperties (Foam::Enum, solver/slagdemFoam) are all
// made from it.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace slagdem::coupling {

template <class E>
struct NamedChoice {
  E value;
  const char* name;
};

// The names of a registry, in its order.
template <class E, std::size_t N>
std::vector<std::string> choice_names(const NamedChoice<E> (&registry)[N]) {
  std::vector<std::string> names;
  names.reserve(N);
  for (const auto& c : registry) names.emplace_back(c.name);
  return names;
}

// The names joined by single spaces ("centre divided").
inline std::string joined_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : " ") + n;
  return s;
}

// The value of `name` (exact spelling); otherwise std::invalid_argument
// "unknown <what> '<name>'; valid names: <the names><note>".
template <class E, std::size_t N>
E parse_choice(const NamedChoice<E> (&registry)[N], const std::string& name, const char* what,
               const char* note = "") {
  for (const auto& c : registry)
    if (name == c.name) return c.value;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + name +
                              "'; valid names: " + joined_names(choice_names(registry)) + note);
}

// The name of `value` ("" if the registry does not have it).
template <class E, std::size_t N>
const char* choice_name(const NamedChoice<E> (&registry)[N], E value) {
  for (const auto& c : registry)
    if (c.value == value) return c.name;
  return "";
}

}  // namespace slagdem::coupling
