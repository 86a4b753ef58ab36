// The keys of a case file, each declared once (the table is in case_keys.cpp): its path, its place in
// the Case, its unit, its own rule (range, integer minimum, choices, ...) and a one-line description.
// Derived from the table: the reader's valid keys per section and each key's own checks
// (case_reader.cpp; the rules that involve several keys stay code there, after the table), the
// resolved-case writer, and the reference of `slagdem keys` (docs/case-keys.md, kept in step by a test).
// A key's default is its member initialiser in the Case (case.hpp), reached through the same place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "slagdem/case.hpp"

namespace slagdem::io {

// An interval of numbers; text() as messages and the reference state it (" > 0", " in (0, 1]", "").
struct Range {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  constexpr bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const;
};
inline constexpr Range any_number{};
inline constexpr Range positive{0.0, std::numeric_limits<double>::infinity(), true, false};
inline constexpr Range non_negative{0.0, std::numeric_limits<double>::infinity(), false, false};

// Where a key's value lives: the field, given the case and, for the keys of one entry of
// materials.<name>.* or interactions[].*, the entry's index (0 and unused otherwise).
template <class T>
struct Access {
  T& (*ref)(Case&, std::size_t);
  const T& (*get)(const Case&, std::size_t);
};

// An enum field, read and written by its name in the case file.
struct NamedAccess {
  std::string_view (*get)(const Case&, std::size_t);
  void (*set)(Case&, std::size_t, std::string_view);  // `name` is one of the key's choices
};

// A collection's entries (materials, interactions): how many, and each one's name
// (the material's name; the pair "A-B").
struct Entries {
  std::size_t (*size)(const Case&);
  std::string (*name)(const Case&, std::size_t);
};

using Place = std::variant<std::monostate, Access<double>, Access<int>, Access<std::int64_t>, Access<std::uint64_t>,
                           Access<std::string>, Access<std::optional<double>>, Access<std::optional<std::int64_t>>,
                           NamedAccess, Entries>;

enum class Kind {
  section,    // a map of keys; its keys are the rows "<path>.<key>"
  materials,  // a map of named entries; their keys are the rows "<path>.<name>.<key>"
  entries,    // a list of entries; their keys are the rows "<path>[].<key>"
  pair,       // the "A-B" that names an entry of interactions (its value is the entry's name)
  number,     // a finite number in `range`
  integer,    // an integer >= `min`
  text,       // a non-empty string
  choice,     // one of `choices`
  material,   // the name of a defined material
  path,       // a file path, relative to the case file's folder; empty = none
};

struct Key {
  std::string_view path;  // dotted; "<name>" and "[]" stand for the entries of materials and interactions
  Kind kind = Kind::section;
  std::string_view unit;  // SI unit; "-" for a number without one; "" for sections, names and paths
  std::string_view doc;   // one line; of a required key, the thing "give <doc>[ in <unit>]" asks for
  Place place{};
  Range range{};                               // number
  std::int64_t min = 0;                        // integer
  std::span<const std::string_view> choices{};  // choice: in the order messages list them
  bool required = false;                       // no default: the reader asks for it
  bool negative_is_unset = false;              // integer: a value < 0 means "not given" and is not written
  std::string_view also{};                     // the rule involving other keys, in words (code in the reader)

  // the last part of the path; the path of its section ("" at the top level)
  constexpr std::string_view name() const {
    const auto dot = path.rfind('.');
    return dot == path.npos ? path : path.substr(dot + 1);
  }
  constexpr std::string_view parent() const {
    const auto dot = path.rfind('.');
    return dot == path.npos ? std::string_view() : path.substr(0, dot);
  }
};

// The table, in the order of the resolved case (and of the "valid keys" of messages).
std::span<const Key> case_keys();

// The rows directly inside `section` ("" = the top level, "domain", "materials.<name>", "interactions[]").
std::vector<const Key*> keys_in(std::string_view section);

// The section path of one entry of a collection row: "materials.<name>", "interactions[]".
std::string entry_path(const Key& collection);

// The reference of every key (markdown): `slagdem keys`, docs/case-keys.md.
std::string case_keys_reference();

}  // namespace slagdem::io
