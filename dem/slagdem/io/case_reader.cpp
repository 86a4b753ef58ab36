// Case-file reader, validator, `--set` overrides and resolved-YAML writer, all driven by the key
// table (case_keys.cpp: every key, its place in the Case, unit and rule; case_reader.hpp: the contract).
#include "slagdem/io/case_reader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <variant>

#include "slagdem/io/case_keys.hpp"

namespace slagdem::io {
namespace {

namespace fs = std::filesystem;
constexpr double inf = std::numeric_limits<double>::infinity();
using Keys = std::vector<std::string_view>;

// ---------------------------------------------------------------- small helpers

std::size_t levenshtein(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      diag = up;
    }
  }
  return row[b.size()];
}


// "did you mean 'x'? " for the valid name nearest to `key` (edit distance, or containment), else "".
std::string suggestion(std::string_view key, const Keys& valid) {
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (auto v : valid)
    if (const auto d = levenshtein(key, v); d < best_d) best_d = d, best = v;
  if (best_d > std::max<std::size_t>(2, key.size() / 3)) {
    best = {};
    for (auto v : valid)
      if (key.size() >= 3 && (v.find(key) != v.npos || key.find(v) != key.npos)) { best = v; break; }
  }
  return best.empty() ? std::string() : fmt::format("did you mean '{}'? ", best);
}

std::string trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return std::string(s);
}

// A scalar as shown in messages (long ones cut).
std::string show(std::string_view s) {
  return s.size() <= 40 ? std::string(s) : std::string(s.substr(0, 37)) + "...";
}

std::string describe(const YAML::Node& n) {
  if (n.IsNull()) return "nothing";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  return fmt::format("'{}'", show(n.Scalar()));
}

// A quoted YAML scalar ("1100") is a string, not a number (yaml-cpp tags non-plain scalars "!").
bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

// A plain YAML float: decimal/exponent notation or .inf/.nan; NaN for values beyond double range.
std::optional<double> parse_double(std::string_view s) {
  std::string lower(s);
  for (auto& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == ".inf" || lower == "+.inf") return inf;
  if (lower == "-.inf") return -inf;
  if (lower == ".nan") return std::numeric_limits<double>::quiet_NaN();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (p != s.data() + s.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) return std::numeric_limits<double>::quiet_NaN();
  if (ec != std::errc()) return std::nullopt;
  return v;
}

// Material names: letters, digits, '_' ('-' joins a pair, '.' separates --set paths).
bool valid_material_name(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
  });
}

std::optional<YAML::Node> find_key(const YAML::Node& map, std::string_view key) {
  if (!map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  return std::nullopt;
}

// "A-B" -> {A, B}; nullopt unless exactly one '-'.
std::optional<std::pair<std::string, std::string>> split_pair(std::string_view s) {
  const auto dash = s.find('-');
  if (dash == s.npos || s.find('-', dash + 1) != s.npos) return std::nullopt;
  return std::pair{std::string(s.substr(0, dash)), std::string(s.substr(dash + 1))};
}

// ---------------------------------------------------------------- messages

// A key path an override set (or a section it created), the override's text and the value it set.
struct Override {
  std::string path, text;
  std::optional<YAML::Node> value;
};

class Reader {
 public:
  Reader(std::string file, std::vector<Override> ov) : file_(std::move(file)), ov_(std::move(ov)) {}

  const std::string& file() const { return file_; }

  // "--set <text>" for a value an override set (or a path inside what it set or created),
  // else "<file>:<line>:<column>" (1-based).
  std::string where(const YAML::Node& n, std::string_view path) const {
    for (auto it = ov_.rbegin(); it != ov_.rend(); ++it)
      if (path == it->path || (path.starts_with(it->path) && path[it->path.size()] == '.') ||
          (it->value && n.is(*it->value)))
        return "--set " + it->text;
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return file_;
    return fmt::format("{}:{}:{}", file_, m.line + 1, m.column + 1);
  }

  // The message format of every rule: "<where>: <what> at key '<path>'; <allowed>".
  [[noreturn]] void fail(const YAML::Node& n, std::string_view path, std::string_view what,
                         std::string_view allowed) const {
    throw InputError(fmt::format("{}: {} at key '{}'; {}", where(n, path), what, path, allowed));
  }

  // Remembers where a key was written (Case::positions).
  void record(const YAML::Node& n, const std::string& path) const { positions_[path] = where(n, path); }
  std::map<std::string, std::string, std::less<>> positions() const { return positions_; }

 private:
  std::string file_;
  std::vector<Override> ov_;
  mutable std::map<std::string, std::string, std::less<>> positions_;
};

// ---------------------------------------------------------------- typed values

// Rule: numbers are plain finite scalars within their range.
// `at` positions the messages: the value, or its key when the value is empty.
double as_number(const Reader& r, const YAML::Node& v, const YAML::Node& at, const std::string& path, const Range& range) {
  const std::string allowed = range.text().empty() ? "must be a finite number" : "must be a number" + range.text();
  if (!v.IsScalar()) r.fail(at, path, fmt::format("expected a number, got {}", describe(v)), allowed);
  if (is_quoted(v))
    r.fail(at, path, fmt::format("expected a number, got the quoted string \"{}\"", show(v.Scalar())),
           allowed + " (write it without quotes)");
  const auto d = parse_double(v.Scalar());
  if (!d) r.fail(at, path, fmt::format("expected a number, got '{}'", show(v.Scalar())), allowed);
  if (!std::isfinite(*d)) r.fail(at, path, fmt::format("value '{}' is not a finite number", show(v.Scalar())), allowed);
  if (!range.contains(*d)) r.fail(at, path, fmt::format("value {} is out of range", show(v.Scalar())), allowed);
  return *d;
}

// Rule: integers are written as integers (6050, also 1e6 or 6050.0, never 6050.5), >= lo.
template <class T>
T as_integer(const Reader& r, const YAML::Node& v, const YAML::Node& at, const std::string& path, T lo) {
  const std::string allowed = fmt::format("must be an integer >= {}", lo);
  if (!v.IsScalar()) r.fail(at, path, fmt::format("expected an integer, got {}", describe(v)), allowed);
  if (is_quoted(v))
    r.fail(at, path, fmt::format("expected an integer, got the quoted string \"{}\"", show(v.Scalar())),
           allowed + " (write it without quotes)");
  std::string_view s = v.Scalar();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  T out{};
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty()) {
    const auto d = parse_double(v.Scalar());
    if (!d || !std::isfinite(*d) || std::floor(*d) != *d)
      r.fail(at, path, fmt::format("expected an integer, got '{}'", show(v.Scalar())), allowed);
    if (*d < static_cast<double>(lo)) r.fail(at, path, fmt::format("value {} is out of range", show(v.Scalar())), allowed);
    if (std::fabs(*d) > 9.007199254740992e15 || *d >= static_cast<double>(std::numeric_limits<T>::max()))
      r.fail(at, path, fmt::format("value {} is too large", show(v.Scalar())), allowed);
    out = static_cast<T>(*d);
  }
  if (out < lo) r.fail(at, path, fmt::format("value {} is out of range", show(v.Scalar())), allowed);
  return out;
}

std::string as_text(const Reader& r, const YAML::Node& v, const YAML::Node& at, const std::string& path,
                    std::string_view allowed) {
  if (!v.IsScalar()) r.fail(at, path, fmt::format("expected a string, got {}", describe(v)), allowed);
  return v.Scalar();
}

// ---------------------------------------------------------------- one map of keys

// A map section with a fixed set of valid keys. Rule: unknown and repeated keys are errors.
// An absent or empty (null) section is an empty map: every key takes its default.
class Section {
 public:
  Section(const Reader& r, const YAML::Node* node, const YAML::Node& anchor, std::string path,
          std::string context, Keys keys)
      : r_(r), node_(node && !node->IsNull() ? *node : anchor), path_(std::move(path)), keys_(std::move(keys)) {
    if (!node || node->IsNull()) return;
    const std::string p = path_.empty() ? std::string("(top level)") : path_;
    if (!node->IsMap())
      r.fail(*node, p, fmt::format("expected a map of keys, got {}", describe(*node)), fmt::format("valid keys: {}", fmt::join(keys_, ", ")));
    for (auto it = node->begin(); it != node->end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar()) r.fail(k, p, "a key must be a plain name", fmt::format("valid keys: {}", fmt::join(keys_, ", ")));
      const std::string key = k.Scalar();
      if (std::find(keys_.begin(), keys_.end(), key) == keys_.end())
        throw InputError(fmt::format("{}: unknown key '{}' {}; {}valid keys: {}", r.where(k, sub(key)), key, context,
                                     suggestion(key, keys_), fmt::join(keys_, ", ")));
      for (const auto& f : fields_)
        if (f.key == key)
          r.fail(k, sub(key), fmt::format("key '{}' repeated (first at {})", key, r.where(f.k, sub(key))),
                 "give each key once");
      fields_.push_back({key, k, it->second, it->second.IsNull() ? k : it->second});
      r.record(fields_.back().loc, sub(key));
    }
  }

  std::string sub(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }
  const YAML::Node& node() const { return node_; }
  const YAML::Node* find(std::string_view key) const {
    for (const auto& f : fields_)
      if (f.key == key) return &f.v;
    return nullptr;
  }
  // Where messages about `key` point: its value (its key if the value is empty), else this section.
  const YAML::Node& at(std::string_view key) const {
    for (const auto& f : fields_)
      if (f.key == key) return f.loc;
    return node_;
  }
  [[noreturn]] void missing(std::string_view key, std::string_view allowed) const {
    // a quote left open swallows the lines after it, the missing key among them (the line breaks
    // folded into spaces): point at the quote
    const std::string swallowed = fmt::format("{}:", key);
    for (const auto& f : fields_) {
      if (!f.v.IsScalar() || !is_quoted(f.v)) continue;
      const std::string& text = f.v.Scalar();
      for (std::size_t k = text.find(swallowed); k != std::string::npos; k = text.find(swallowed, k + 1))
        if (k > 0 && std::isspace(static_cast<unsigned char>(text[k - 1])))
          r_.fail(f.loc, sub(f.key),
                  fmt::format("a quoted value that runs on over the lines after it, through the required key '{}'",
                              sub(key)),
                  "close the quote where the value ends");
    }
    r_.fail(node_, sub(key), "missing required key", allowed);
  }

  Section section(std::string_view key, Keys keys) const {
    const YAML::Node* n = find(key);
    return Section(r_, n, at(key), sub(key), fmt::format("in '{}'", sub(key)), std::move(keys));
  }
  std::optional<double> opt_number(std::string_view key, const Range& range) const {
    const YAML::Node* v = find(key);
    return v ? std::optional(as_number(r_, *v, at(key), sub(key), range)) : std::nullopt;
  }
  double number(std::string_view key, double def, const Range& range) const {
    return opt_number(key, range).value_or(def);
  }
  double required(std::string_view key, const Range& range, std::string_view what) const {
    const YAML::Node* v = find(key);
    if (!v) missing(key, fmt::format("give {} (a number{})", what, range.text()));
    return as_number(r_, *v, at(key), sub(key), range);
  }
  template <class T>
  std::optional<T> opt_integer(std::string_view key, T lo) const {
    const YAML::Node* v = find(key);
    return v ? std::optional<T>(as_integer<T>(r_, *v, at(key), sub(key), lo)) : std::nullopt;
  }
  template <class T>
  T integer(std::string_view key, T def, T lo) const {
    return opt_integer<T>(key, lo).value_or(def);
  }
  std::string text(std::string_view key, std::string def, std::string_view allowed) const {
    const YAML::Node* v = find(key);
    return v ? as_text(r_, *v, at(key), sub(key), allowed) : def;
  }
  // Rule: a model or enum name is one of `choices` (listed in the message).
  template <class C>
  std::string choice(std::string_view key, std::string def, const C& choices) const {
    const YAML::Node* v = find(key);
    if (!v) return def;
    const std::string allowed = fmt::format("valid: {}", fmt::join(choices, ", "));
    const std::string s = as_text(r_, *v, at(key), sub(key), allowed);
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
      const Keys names(choices.begin(), choices.end());
      r_.fail(*v, sub(key), fmt::format("unknown value '{}'", s), suggestion(s, names) + allowed);
    }
    return s;
  }

 private:
  struct Field {
    std::string key;
    YAML::Node k, v, loc;  // loc: v, or k when v is empty (an empty value's mark is the next token)
  };
  const Reader& r_;
  YAML::Node node_;
  std::string path_;
  Keys keys_;
  std::vector<Field> fields_;
};

// ---------------------------------------------------------------- the case

constexpr std::array<std::string_view, 3> end_keys{"end_tstar", "end_time", "steps"};
const std::string ends_allowed = "give exactly one of time.end_tstar (t*), time.end_time (s), time.steps";

std::string resolve_path(const std::string& raw, const std::string& case_file) {
  fs::path p(raw);
  if (p.is_relative()) p = fs::path(case_file).parent_path() / p;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  return (ec ? p : abs).lexically_normal().string();
}

// The valid keys of a section of the key table, in table order.
Keys names_in(std::string_view section) {
  Keys out;
  for (const Key* k : keys_in(section)) out.push_back(k->name());
  return out;
}

template <class T>
constexpr bool is_optional = false;
template <class T>
constexpr bool is_optional<std::optional<T>> = true;

// Reads every key of the key table (case_keys.cpp) into a Case, in table order: each section's
// valid keys and each key's own rule come from its row. Keeps the sections, for the rules across
// keys that follow (their messages point at the keys).
class TableReader {
 public:
  TableReader(const Reader& r, const YAML::Node& root, Case& c) : r_(r), c_(c) {
    const Section& top = sections_.emplace("", Section(r, &root, root, "", "at the top level", names_in(""))).first->second;
    read(top, "");
  }

  // The section at `path` of the table ("" = the top level).
  const Section& section(std::string_view path) const { return sections_.find(path)->second; }

 private:
  // The keys of the table's `section` in the map `s`; `entry`: the index of a collection's entry.
  void read(const Section& s, std::string_view section, std::size_t entry = 0) {
    for (const Key* k : keys_in(section)) {
      switch (k->kind) {
        case Kind::section: {
          const Section& sub = sections_.emplace(std::string(k->path), s.section(k->name(), names_in(k->path))).first->second;
          read(sub, k->path);
          break;
        }
        case Kind::materials: read_materials(s, *k); break;
        case Kind::entries: read_interactions(s, *k); break;
        case Kind::pair: break;  // an entry's name: read with the entry
        default: std::visit([&](const auto& place) { read_key(s, *k, place, entry); }, k->place);
      }
    }
  }

  std::string materials_list() const {
    std::vector<std::string> names;
    for (const auto& m : c_.materials) names.push_back(m.name);
    return fmt::format("materials: {}", fmt::join(names, ", "));
  }

  // One key by its row: absent -> the value in the Case stays (its default).
  template <class P>
  void read_key(const Section& s, const Key& k, const P& place, std::size_t entry) {
    const std::string_view key = k.name();
    if constexpr (std::is_same_v<P, NamedAccess>) {  // an enum, by name
      place.set(c_, entry, s.choice(key, std::string(place.get(c_, entry)), k.choices));
    } else if constexpr (!std::is_same_v<P, std::monostate> && !std::is_same_v<P, Entries>) {
      auto& v = place.ref(c_, entry);
      using T = std::remove_cvref_t<decltype(v)>;
      if constexpr (std::is_same_v<T, double>) {
        v = k.required ? s.required(key, k.range, k.unit == "-" ? std::string(k.doc) : fmt::format("{} in {}", k.doc, k.unit))
                       : s.number(key, v, k.range);
      } else if constexpr (std::is_same_v<T, std::optional<double>>) {
        v = s.opt_number(key, k.range);
      } else if constexpr (is_optional<T>) {
        v = s.opt_integer<typename T::value_type>(key, static_cast<typename T::value_type>(k.min));
      } else if constexpr (std::is_integral_v<T>) {
        v = s.integer<T>(key, v, static_cast<T>(k.min));
      } else if (k.kind == Kind::text) {  // Rule: a text is not empty.
        v = s.text(key, v, fmt::format("a non-empty {}", key));
        if (v.empty()) r_.fail(s.at(key), s.sub(key), fmt::format("empty {}", key), fmt::format("give a non-empty {}", key));
      } else if (k.kind == Kind::choice) {
        v = s.choice(key, v, k.choices);
      } else if (k.kind == Kind::material) {  // Rule: a referenced material must be defined.
        v = s.text(key, v, materials_list());
        if (c_.material_index(v) < 0)
          r_.fail(s.at(key), s.sub(key), fmt::format("'{}' is not a defined material", v), materials_list());
      } else if (k.kind == Kind::path) {  // relative to the case file's folder; stored absolute
        if (const std::string raw = s.text(key, "", "a file path"); !raw.empty()) v = resolve_path(raw, r_.file());
      }
    }
  }

  // materials: a non-empty map name -> the keys of materials.<name>
  void read_materials(const Section& top, const Key& k) {
    const std::string entry = entry_path(k);
    const std::string mats_allowed = fmt::format("a map of material name -> {{{}}}", fmt::join(names_in(entry), ", "));
    const YAML::Node* mats = top.find(k.path);
    if (!mats) top.missing(k.path, "give " + mats_allowed);
    if (!mats->IsMap() || mats->size() == 0)
      r_.fail(top.at(k.path), top.sub(k.path),
              fmt::format("expected {}, got {}", mats_allowed, mats->IsMap() ? "an empty map" : describe(*mats)),
              "define at least one material");
    for (auto it = mats->begin(); it != mats->end(); ++it) {
      const YAML::Node key = it->first, v = it->second;
      const std::string name = key.IsScalar() ? key.Scalar() : std::string();
      const std::string path = fmt::format("{}.{}", k.path, name);
      if (!valid_material_name(name))
        r_.fail(key, path, fmt::format("invalid material name '{}'", name),
                "material names may contain only letters, digits and '_' (no '-': it joins the two names of a pair, "
                "as in particle-wall)");
      if (c_.material_index(name) >= 0)
        r_.fail(key, path, fmt::format("material '{}' repeated", name), "define each material once");
      const Section m(r_, &v, key, path, fmt::format("in '{}'", path), names_in(entry));
      c_.materials.push_back(Material{.name = name});
      read(m, entry, c_.materials.size() - 1);
    }
  }

  // interactions: a list of entries, each named by its pair A-B of defined materials; symmetric,
  // each pair once
  void read_interactions(const Section& top, const Key& k) {
    const std::string entry = entry_path(k);
    std::vector<std::string> shown;  // "pair: A-B, restitution, ..."
    for (const Key* e : keys_in(entry))
      shown.push_back(e->kind == Kind::pair ? fmt::format("{}: {}", e->name(), e->unit) : std::string(e->name()));
    const std::string int_keys_text = fmt::format("{}", fmt::join(shown, ", "));
    const std::string mats_list = materials_list();
    const YAML::Node* ints = top.find(k.path);
    if (!ints) top.missing(k.path, fmt::format("give a list of entries {{{}}}", int_keys_text));
    if (!ints->IsSequence())
      r_.fail(top.at(k.path), top.sub(k.path), fmt::format("expected a list of pair entries, got {}", describe(*ints)),
              fmt::format("write one '- {{{}}}' line per pair", int_keys_text));
    std::vector<std::pair<YAML::Node, std::string>> pair_nodes;  // for the repeated-pair message
    std::size_t index = 0;
    for (auto it = ints->begin(); it != ints->end(); ++it, ++index) {
      const YAML::Node e = *it;
      const auto pair_node = find_key(e, "pair");
      const std::string written = pair_node && pair_node->IsScalar() ? pair_node->Scalar() : std::string();
      const std::string idx = fmt::format("{}[{}]", k.path, index);
      const Section s(r_, &e, e, written.empty() ? idx : fmt::format("{}.{}", k.path, written),
                      written.empty() ? "in " + idx : fmt::format("in {} (pair {})", idx, written), names_in(entry));
      const YAML::Node* pn = s.find("pair");
      if (!pn) s.missing("pair", "each entry names its two materials, e.g. pair: particle-wall; " + mats_list);
      const std::string pair = as_text(r_, *pn, s.at("pair"), s.sub("pair"), "a pair name A-B; " + mats_list);
      const auto ab = split_pair(pair);
      if (!ab)
        r_.fail(*pn, s.sub("pair"), fmt::format("pair '{}' is not of the form A-B", pair),
                "write two material names joined by '-', e.g. particle-wall; " + mats_list);
      for (const auto& m : {ab->first, ab->second})
        if (c_.material_index(m) < 0)
          r_.fail(*pn, s.sub("pair"), fmt::format("pair '{}' names the undefined material '{}'", pair, m), mats_list);
      for (const auto& [prev_node, prev_path] : pair_nodes) {
        const auto prev = split_pair(prev_node.Scalar());
        if ((prev->first == ab->first && prev->second == ab->second) || (prev->first == ab->second && prev->second == ab->first))
          r_.fail(*pn, s.sub("pair"), fmt::format("pair '{}' repeated (first at {})", pair, r_.where(prev_node, prev_path)),
                  "each pair of materials appears once; the table is symmetric, B-A is the same pair as A-B");
      }
      pair_nodes.emplace_back(*pn, s.sub("pair"));
      c_.interactions.push_back(Interaction{.material_a = ab->first, .material_b = ab->second});
      read(s, entry, c_.interactions.size() - 1);
    }
  }

  const Reader& r_;
  Case& c_;
  std::map<std::string, Section, std::less<>> sections_;
};

// The keys by the table, then the rules across keys.
Case read_tree(const Reader& r, const YAML::Node& root) {
  Case c;
  const TableReader t(r, root, c);
  const Section &top = t.section(""), &ds = t.section("domain"), &ps = t.section("particles"),
                &is = t.section("particles.insertion"), &bs = t.section("body_force"), &ts = t.section("time"),
                &os = t.section("output");
  const DomainSpec& D = c.domain;
  Insertion& I = c.particles.insertion;
  const double R = c.particles.radius;

  // domain: z_max > z_min
  if (!(D.z_max > D.z_min))
    r.fail(ds.at("z_max"), ds.sub("z_max"), fmt::format("z_max {} is not above z_min {}", D.z_max, D.z_min),
           "z_max must be > z_min");

  // insertion from a file: the file exists; count omitted -> -1 (the file decides)
  if (I.type == InsertionType::file) {
    if (I.path.empty()) is.missing("path", "insertion type file needs the particle CSV's path (relative to the case file)");
    std::error_code ec;
    if (!fs::is_regular_file(I.path, ec))
      r.fail(is.at("path"), is.sub("path"), fmt::format("particle file '{}' not found", I.path),
             "give an existing CSV file; a relative path is relative to the case file's folder");
    if (!ps.find("count")) c.particles.count = -1;
  }

  // geometry
  if (!(R < D.cylinder_radius))
    r.fail(ps.at("radius"), ps.sub("radius"), fmt::format("particle radius {} does not fit in the cylinder (radius {})", R, D.cylinder_radius),
           "must be < domain.cylinder_radius");
  if (D.z_max - D.z_min < 2.0 * R)
    r.fail(ds.at("z_max"), ds.sub("z_max"), fmt::format("domain height {} is less than a particle diameter {}", D.z_max - D.z_min, 2.0 * R),
           "z_max - z_min must be >= 2 particles.radius");
  if (I.type != InsertionType::file && I.radius < R)
    r.fail(is.at("radius"), is.sub("radius"), fmt::format("insertion radius {} is smaller than the particle radius {}", I.radius, R),
           "need particles.insertion.radius >= particles.radius");
  if (I.type != InsertionType::file && I.radius + R > D.cylinder_radius * (1.0 + 1e-12))  // equality allowed
    r.fail(is.at("radius"), is.sub("radius"),
           fmt::format("insertion radius {} + particle radius {} exceeds the cylinder radius {}", I.radius, R, D.cylinder_radius),
           "need particles.insertion.radius + particles.radius <= domain.cylinder_radius");

  // interactions: the pairs in use are required
  const std::string& pm = c.particles.material;
  const std::string& wm = c.wall_material;
  for (const auto& need : {std::pair{pm, pm}, std::pair{pm, wm}}) {
    const std::string& a = need.first;  // not a structured binding: clang 14 cannot capture those
    const std::string& b = need.second;
    const bool found = std::any_of(c.interactions.begin(), c.interactions.end(), [&](const Interaction& in) {
      return (in.material_a == a && in.material_b == b) || (in.material_a == b && in.material_b == a);
    });
    if (!found)
      r.fail(top.at("interactions"), "interactions", fmt::format("missing pair {}-{}", a, b),
             fmt::format("every pair of materials in use must appear exactly once: {}-{} (particles) and {}-{} "
                         "(particles.material with wall_material)", pm, pm, pm, wm));
  }

  // body force: the swirl inside the cylinder
  const BodyForce& B = c.body_force;
  if (B.type == BodyForceType::swirl && !(B.cutoff_radius < D.cylinder_radius))
    r.fail(bs.at("cutoff_radius"), bs.sub("cutoff_radius"),
           fmt::format("cutoff_radius {} is not inside the cylinder (radius {})", B.cutoff_radius, D.cylinder_radius),
           "must be > 0 and < domain.cylinder_radius");
  // t* = sqrt(l*/a*) exists only with a swirl that turns (the study's Section 3); without one, a case
  // may give its t* (time.t_star)
  const TimeSpec& T = c.time;
  const bool swirl_tstar = B.type == BodyForceType::swirl && B.omega > 0.0;
  if (T.t_star && swirl_tstar)
    r.fail(ts.at("t_star"), "time.t_star",
           fmt::format("the swirl defines t* = sqrt(l*/a*) = {:.6g} s", derive(c).t_star),
           "remove time.t_star (it is for cases without a turning swirl: body_force.type none, or omega 0)");
  const bool has_tstar = swirl_tstar || T.t_star.has_value();
  const std::string no_tstar = (B.type == BodyForceType::none ? "body_force.type is none" : "body_force.omega is 0") +
                               std::string(" and time.t_star is not given");

  // time: exactly one end
  std::vector<std::string_view> given;
  for (auto k : end_keys)
    if (ts.find(k)) given.push_back(k);
  if (given.empty()) r.fail(ts.node(), "time", "no end of the run given", ends_allowed);
  if (given.size() > 1)
    r.fail(ts.at(given[1]), ts.sub(given[1]), fmt::format("both {} and {} given", given[0], given[1]), ends_allowed);
  if (T.end_tstar && !has_tstar)
    r.fail(ts.at("end_tstar"), "time.end_tstar", fmt::format("end_tstar needs t*, which the body force defines, but {}", no_tstar),
           "use time.end_time (s) or time.steps instead, or give time.t_star");
  const double tstar = swirl_tstar ? std::sqrt(R / ((1.0 + B.tangential_ratio) * B.omega * B.omega * B.cutoff_radius))
                                   : T.t_star.value_or(0.0);
  const double run_steps = T.end_time ? *T.end_time / T.dt : T.end_tstar ? *T.end_tstar * tstar / T.dt : 0.0;
  if (run_steps > 1e15)
    r.fail(ts.at(given[0]), ts.sub(given[0]), fmt::format("the run would take {:.3g} steps", run_steps),
           "at most 1e15 steps; shorten the run or raise time.dt");

  // output: the t*-intervals need t* (default 0 without it)
  Output& O = c.output;
  for (auto [key, field] : {std::pair{"frame_every_tstar", &O.frame_every_tstar},
                            std::pair{"checkpoint_every_tstar", &O.checkpoint_every_tstar}}) {
    if (!has_tstar && !os.find(key)) *field = 0.0;
    if (*field > 0.0 && !has_tstar)
      r.fail(os.at(key), os.sub(key), fmt::format("{} needs t*, which the body force defines, but {}", key, no_tstar),
             "use 0 (only at the end of the run), or give time.t_star");
  }
  return c;
}

// ---------------------------------------------------------------- overrides

// Apply "--set path.to.key=value" to the YAML tree; returns the paths each override set or created.
// Interaction entries are addressed by pair name (either order). Setting one end of the run
// (time.end_tstar | end_time | steps) removes the other two.
std::vector<Override> apply_overrides(YAML::Node& root, const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const std::string& text : sets) {
    const auto bad = [&](std::string_view what) { return InputError(fmt::format("--set {}: {}", text, what)); };
    const auto eq = text.find('=');
    if (eq == text.npos)
      throw bad("no '=' in the override; write --set path.to.key=value, e.g. --set time.end_tstar=3 or "
                "--set interactions.particle-wall.restitution=0.5");
    const std::string path = trim(std::string_view(text).substr(0, eq));
    const std::string value = trim(std::string_view(text).substr(eq + 1));
    std::vector<std::string> parts;
    for (std::size_t b = 0;;) {
      const auto e = path.find('.', b);
      parts.push_back(path.substr(b, e == path.npos ? e : e - b));
      if (e == path.npos) break;
      b = e + 1;
    }
    if (std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }))
      throw bad("the key path is empty or has an empty part; write section.key=value, e.g. domain.z_max=0.002");
    const YAML::Node val = [&] {
      try {
        return YAML::Load(value);
      } catch (const YAML::Exception& e) {
        throw bad(fmt::format("the value '{}' is not valid YAML ({}); quote a string that holds ':', '#' or brackets", value, e.msg));
      }
    }();
    if (val.IsNull()) throw bad("no value after '='; write path.to.key=value");

    YAML::Node cur = root;  // rebinding only through reset(): Node::operator= would overwrite the target
    std::string cur_path;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      const std::string& part = parts[i];
      if (cur_path == "interactions") {  // an entry, by its pair name
        std::vector<std::string> pairs;
        std::optional<YAML::Node> entry;
        std::string written;
        const auto want = split_pair(part);
        for (auto it = cur.begin(); it != cur.end(); ++it) {
          const auto pn = find_key(*it, "pair");
          if (!pn || !pn->IsScalar()) continue;
          pairs.push_back(pn->Scalar());
          const auto have = split_pair(pn->Scalar());
          if (!entry && want && have &&
              ((have->first == want->first && have->second == want->second) ||
               (have->first == want->second && have->second == want->first))) {
            entry.emplace(*it);
            written = pn->Scalar();
          }
        }
        if (!entry)
          throw bad(fmt::format("no interaction entry with pair '{}'; pairs in the case: {}", part, fmt::join(pairs, ", ")));
        cur.reset(*entry);
        cur_path += "." + written;
        continue;
      }
      const std::string next = cur_path.empty() ? part : cur_path + "." + part;
      if (!cur.IsMap() && !cur.IsNull())
        throw bad(fmt::format("'{}' is a value, not a section of keys; '{}' cannot be set inside it", cur_path, part));
      if (const auto child = find_key(cur, part)) {
        if (next == "interactions" && !child->IsSequence())
          throw bad("'interactions' is not a list in the case; its entries cannot be addressed by pair name");
        cur.reset(*child);
      } else {
        if (next == "interactions") throw bad("the case has no interactions list to address by pair name");
        cur[part] = YAML::Node(YAML::NodeType::Map);
        const YAML::Node created = cur[part];
        cur.reset(created);
        out.push_back({next, text, std::nullopt});  // a section this override created: messages inside it point here
      }
      cur_path = next;
    }
    const std::string& last = parts.back();
    if (cur_path == "interactions")
      throw bad("set one key of an entry, e.g. interactions.particle-wall.restitution=0.5");
    if (!cur.IsMap() && !cur.IsNull())
      throw bad(fmt::format("'{}' is a value, not a section of keys; '{}' cannot be set inside it", cur_path, last));
    if (cur_path == "time" && std::find(end_keys.begin(), end_keys.end(), last) != end_keys.end())
      for (auto k : end_keys)
        if (k != last && find_key(cur, k)) cur.remove(std::string(k));
    cur[last] = val;
    out.push_back({cur_path.empty() ? last : cur_path + "." + last, text, val});
  }
  return out;
}

// ---------------------------------------------------------------- writer helpers

std::string num(double v) { return fmt::format("{}", v); }  // shortest text that reads back exactly

// Double-quoted YAML scalar with escapes.
std::string yaml_quoted(std::string_view s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\', q += ch;
    else if (static_cast<unsigned char>(ch) < 0x20) q += fmt::format("\\x{:02x}", static_cast<unsigned char>(ch));
    else q += ch;
  }
  return q + "\"";
}

// Plain when it is a safe identifier-like scalar (not a YAML null), else double-quoted.
std::string str(std::string_view s) {
  const bool plain = !s.empty() && s != "null" && s != "Null" && s != "NULL" &&
                     std::isalnum(static_cast<unsigned char>(s.front())) &&
                     std::all_of(s.begin(), s.end(), [](char ch) {
                       return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' || ch == '/';
                     });
  return plain ? std::string(s) : yaml_quoted(s);
}

// The value of `k` as the resolved case writes it; nullopt for a key without a value (an optional
// end of the run, no particle file, the count a particle file decides), which is not written.
std::optional<std::string> value_text(const Key& k, const Case& c, std::size_t entry) {
  if (k.kind == Kind::pair)  // the entry's name, from its collection's row
    for (const Key& coll : case_keys())
      if (coll.kind == Kind::entries && entry_path(coll) == k.parent()) return str(std::get<Entries>(coll.place).name(c, entry));
  return std::visit(
      [&](const auto& place) -> std::optional<std::string> {
        using P = std::remove_cvref_t<decltype(place)>;
        if constexpr (std::is_same_v<P, NamedAccess>) {
          return std::string(place.get(c, entry));
        } else if constexpr (std::is_same_v<P, std::monostate> || std::is_same_v<P, Entries>) {
          return std::nullopt;
        } else {
          const auto& v = place.get(c, entry);
          using T = std::remove_cvref_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) return num(v);
          else if constexpr (std::is_same_v<T, std::optional<double>>) return v ? std::optional(num(*v)) : std::nullopt;
          else if constexpr (is_optional<T>) return v ? std::optional(fmt::format("{}", *v)) : std::nullopt;
          else if constexpr (std::is_integral_v<T>) {
            if constexpr (std::is_signed_v<T>)
              if (k.negative_is_unset && v < 0) return std::nullopt;
            return fmt::format("{}", v);
          } else if (k.kind == Kind::path) {
            return v.empty() ? std::nullopt : std::optional(yaml_quoted(v));
          } else {
            return str(v);
          }
        }
      },
      k.place);
}

bool is_map(const Key& k) { return k.kind == Kind::section || k.kind == Kind::materials || k.kind == Kind::entries; }

// The keys of a section (or of one entry of a collection) as a flow map, "{a: 1, b: 2}".
std::string flow_map(const Case& c, std::string_view section, std::size_t entry) {
  std::string s;
  for (const Key* k : keys_in(section))
    if (const auto v = value_text(*k, c, entry)) s += fmt::format("{}{}: {}", s.empty() ? "" : ", ", k->name(), *v);
  return "{" + s + "}";
}

// Layout: a key per line; a section of plain keys as one flow map; a section holding sections as a
// block of its keys, indented; a collection as a block of entries, each one flow map.
void write_keys(std::string& o, const Case& c, std::string_view section, const std::string& indent) {
  for (const Key* k : keys_in(section)) {
    if (k->kind == Kind::section) {
      const auto inner = keys_in(k->path);
      if (std::none_of(inner.begin(), inner.end(), [](const Key* x) { return is_map(*x); })) {
        o += fmt::format("{}{}: {}\n", indent, k->name(), flow_map(c, k->path, 0));
      } else {
        o += fmt::format("{}{}:\n", indent, k->name());
        write_keys(o, c, k->path, indent + "  ");
      }
    } else if (k->kind == Kind::materials || k->kind == Kind::entries) {
      const Entries& e = std::get<Entries>(k->place);
      o += fmt::format("{}{}:\n", indent, k->name());
      for (std::size_t i = 0; i < e.size(c); ++i)
        o += fmt::format("{}  {}{}\n", indent, k->kind == Kind::materials ? str(e.name(c, i)) + ": " : "- ",
                         flow_map(c, entry_path(*k), i));
    } else if (const auto v = value_text(*k, c, 0)) {
      o += fmt::format("{}{}: {}\n", indent, k->name(), *v);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------- public API

Case parse_case(const std::string& yaml_text, const std::string& source_name, const std::vector<std::string>& overrides) {
  try {
    YAML::Node root = [&] {
      try {
        // a second document would be read by nobody: refuse it rather than ignore it. Found in the
        // text (document markers stand at the start of a line, also inside block scalars), not with
        // YAML::LoadAll, which can loop forever on some malformed directives (found by fuzzing).
        // '---' after content starts a second document; after '...' (end of the document) only
        // comments and blank lines may follow.
        bool content = false, ended = false;
        int lineno = 0;
        for (std::size_t pos = 0; pos < yaml_text.size(); ++lineno) {
          const std::size_t eol = std::min(yaml_text.find('\n', pos), yaml_text.size());
          const std::string_view line = std::string_view(yaml_text).substr(pos, eol - pos);
          pos = eol + 1;
          const std::string_view head = line.substr(0, 3);
          const bool marker = (head == "---" || head == "...") &&
                              (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
          const auto first = line.find_first_not_of(" \t\r");
          const bool blank = first == std::string_view::npos || line[first] == '#';
          if ((marker && head == "---" && (content || ended)) || (ended && !blank && !marker))
            throw InputError(fmt::format("{}:{}:1: a second YAML document (after '{}'); a case file is one document: "
                                         "remove that line and what follows, or merge it into the first",
                                         source_name, lineno + 1, ended ? "..." : "---"));
          if (marker && head == "...") ended = true;
          if (!marker && !blank && line[first] != '%') content = true;
        }
        return YAML::Load(yaml_text);
      } catch (const YAML::Exception& e) {  // rule: syntax errors with yaml-cpp's line/column
        throw InputError(fmt::format("{}:{}:{}: YAML syntax error: {}; fix the YAML syntax (indentation, ':' after each "
                                     "key, closed brackets)", source_name, e.mark.line + 1, e.mark.column + 1, e.msg));
      }
    }();
    if (root.IsNull())
      throw InputError(fmt::format("{}: the case file is empty; it needs at least materials, interactions, "
                                   "particles.radius and an end of the run in time", source_name));
    if (!root.IsMap())
      throw InputError(fmt::format("{}:{}:{}: expected a map of keys at the top level, got {}; a case file is "
                                   "'key: value' lines (name, domain, materials, ...)", source_name,
                                   root.Mark().line + 1, root.Mark().column + 1, describe(root)));
    const Reader r(source_name, apply_overrides(root, overrides));
    Case c = read_tree(r, root);
    c.source_path = source_name;
    c.positions = r.positions();
    return c;
  } catch (const YAML::Exception& e) {  // anything yaml-cpp raises past the checks above
    throw InputError(fmt::format("{}: cannot read the case: {}", source_name, e.what()));
  }
}

Case read_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(fmt::format("{}: is a folder, not a case file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the case file", path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_case(text.str(), path, overrides);
}

void check_insertion_capacity(const Case& c) {
  const ParticlesSpec& P = c.particles;
  if (P.insertion.type == InsertionType::file) return;
  // the densest packing fills pi / sqrt(18) of the volume
  const double R = P.radius, h = c.domain.z_max - c.domain.z_min;
  const double densest = P.insertion.radius * P.insertion.radius * h / (4.0 / 3.0 * R * R * R) * std::numbers::pi / std::sqrt(18.0);
  if (static_cast<double>(P.count) > densest)
    throw InputError(fmt::format("{}: {} particles of radius {} m cannot fit in the insertion cylinder (radius {} m, "
                                 "height {} m): at most {:.0f} at the densest packing at key 'particles.count'; use "
                                 "fewer particles, a larger particles.insertion.radius or a taller domain",
                                 c.where("particles.count"), P.count, R, P.insertion.radius, h, densest));
}

std::string write_case_yaml(const Case& c) {
  std::string o = "# slagdem case, resolved: every key written out (SI units; t* = sqrt(l*/a*))\n";
  write_keys(o, c, "", "");
  return o;
}

}  // namespace slagdem::io
