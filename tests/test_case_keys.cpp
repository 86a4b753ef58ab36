// The key table (io/case_keys.cpp) against what is built from it: the reader's valid keys and
// per-key rules, the resolved-case writer, the reference of `slagdem keys`.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/contact/registry.hpp"
#include "slagdem/io/case_keys.hpp"
#include "slagdem/io/case_reader.hpp"

using slagdem::io::InputError;
using slagdem::io::Key;
using slagdem::io::Kind;

namespace {

const std::string kCase =
    "name: keys\n"
    "materials:\n"
    "  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}\n"
    "  wall: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}\n"
    "interactions:\n"
    "  - {pair: particle-particle, restitution: 0.9, friction: 0.3}\n"
    "  - {pair: particle-wall, restitution: 0.9, friction: 0.3}\n"
    "particles: {count: 10, radius: 1.0e-4}\n"
    "time: {steps: 10}\n";

// A key path of the table as an override names it in kCase.
std::string concrete(std::string_view path) {
  std::string p(path);
  for (auto [from, to] : {std::pair{"materials.<name>", "materials.particle"}, std::pair{"interactions[]", "interactions.particle-wall"}})
    if (p.starts_with(from)) p = to + p.substr(std::string_view(from).size());
  return p;
}

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    slagdem::io::parse_case(kCase, "keys.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for --set " << fmt::format("{}", fmt::join(overrides, " --set "));
  return {};
}

std::vector<std::string> names_in(std::string_view section) {
  std::vector<std::string> out;
  for (const Key* k : slagdem::io::keys_in(section)) out.emplace_back(k->name());
  return out;
}

bool is_map(const Key& k) { return k.kind == Kind::section || k.kind == Kind::materials || k.kind == Kind::entries; }

}  // namespace

TEST(CaseKeys, PathsAreUniqueAndEveryLeafHasAPlace) {
  std::vector<std::string_view> seen;
  for (const Key& k : slagdem::io::case_keys()) {
    SCOPED_TRACE(std::string(k.path));
    EXPECT_EQ(std::find(seen.begin(), seen.end(), k.path), seen.end());
    seen.push_back(k.path);
    EXPECT_FALSE(k.doc.empty());
    if (!is_map(k) && k.kind != Kind::pair) EXPECT_FALSE(std::holds_alternative<std::monostate>(k.place));
  }
}

TEST(CaseKeys, UnknownKeysListTheSectionsKeysOfTheTable) {
  std::vector<std::string> sections{"", "materials.<name>", "interactions[]"};
  for (const Key& k : slagdem::io::case_keys())
    if (k.kind == Kind::section) sections.emplace_back(k.path);
  for (const std::string& s : sections) {
    SCOPED_TRACE(s);
    const std::string path = s.empty() ? "bogus" : concrete(s) + ".bogus";
    const std::string msg = error_of({path + "=1"});
    EXPECT_NE(msg.find("unknown key 'bogus'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fmt::format("valid keys: {}", fmt::join(names_in(s), ", "))), std::string::npos) << msg;
  }
}

TEST(CaseKeys, EachKeysOwnRuleIsItsRow) {
  int checked = 0;
  for (const Key& k : slagdem::io::case_keys()) {
    SCOPED_TRACE(std::string(k.path));
    const std::string path = concrete(k.path);
    const std::string at = fmt::format("at key '{}'", path);
    if (k.kind == Kind::number && k.range.lo != -std::numeric_limits<double>::infinity()) {
      const double outside = k.range.lo_open ? k.range.lo : k.range.lo - 1.0;
      const std::string msg = error_of({fmt::format("{}={}", path, outside)});
      EXPECT_NE(msg.find(fmt::format("is out of range {}; must be a number{}", at, k.range.text())), std::string::npos) << msg;
      ++checked;
    } else if (k.kind == Kind::integer) {
      const std::string msg = error_of({fmt::format("{}={}", path, k.min - 1)});
      EXPECT_NE(msg.find(fmt::format("{}; must be an integer >= {}", at, k.min)), std::string::npos) << msg;
      ++checked;
    } else if (k.kind == Kind::choice) {
      const std::string msg = error_of({path + "=bogus"});
      EXPECT_NE(msg.find(fmt::format("unknown value 'bogus' {}", at)), std::string::npos) << msg;
      EXPECT_NE(msg.find(fmt::format("valid: {}", fmt::join(k.choices, ", "))), std::string::npos) << msg;
      ++checked;
    } else if (k.kind == Kind::material) {
      const std::string msg = error_of({path + "=bogus"});
      EXPECT_NE(msg.find(fmt::format("'bogus' is not a defined material {}", at)), std::string::npos) << msg;
      ++checked;
    }
    if (k.required && !is_map(k)) {  // "missing required key", asking for the row's doc (and unit)
      const std::string section = concrete(k.parent());
      std::string entry;
      if (k.parent() == "materials.<name>") {
        for (const Key* x : slagdem::io::keys_in(k.parent()))
          if (x != &k) entry += fmt::format("{}{}: 0.1", entry.empty() ? "" : ", ", x->name());
        const std::string msg = error_of({fmt::format("materials.glass={{{}}}", entry)});
        EXPECT_NE(msg.find(fmt::format("missing required key at key 'materials.glass.{}'", k.name())), std::string::npos) << msg;
        EXPECT_NE(msg.find(k.doc), std::string::npos) << msg;
      } else if (k.path == "particles.radius") {
        const std::string msg = error_of({"particles={count: 10}"});
        EXPECT_NE(msg.find("missing required key at key 'particles.radius'; give the particle radius in m"), std::string::npos) << msg;
      }
    }
  }
  EXPECT_GE(checked, 30);
}

TEST(CaseKeys, ModelChoicesAreTheRegistrys) {
  const auto choices = [](std::string_view path) {
    for (const Key& k : slagdem::io::case_keys())
      if (k.path == path) return std::vector<std::string_view>(k.choices.begin(), k.choices.end());
    return std::vector<std::string_view>{};
  };
  using namespace slagdem::contact;
  EXPECT_EQ(choices("models.normal"), std::vector<std::string_view>(normal_models.begin(), normal_models.end()));
  EXPECT_EQ(choices("models.tangential"), std::vector<std::string_view>(tangential_models.begin(), tangential_models.end()));
  EXPECT_EQ(choices("models.rolling"), std::vector<std::string_view>(rolling_models.begin(), rolling_models.end()));
  EXPECT_EQ(choices("models.cohesion"), std::vector<std::string_view>(cohesion_models.begin(), cohesion_models.end()));
}

// The resolved case writes every key of the table that has a value, in the table's sections.
TEST(CaseKeys, TheResolvedCaseWritesEveryKey) {
  const YAML::Node root = YAML::Load(slagdem::io::write_case_yaml(slagdem::io::parse_case(kCase, "keys.yaml")));
  for (const Key& k : slagdem::io::case_keys()) {
    SCOPED_TRACE(std::string(k.path));
    if (k.path == "particles.insertion.path" || k.path == "time.end_tstar" || k.path == "time.end_time" ||
        k.path == "time.t_star")
      continue;  // none in this case (time.t_star: its swirl defines t*)
    std::vector<YAML::Node> at{root};
    std::string_view rest = k.path;
    while (!rest.empty()) {
      const auto dot = rest.find('.');
      std::string part(rest.substr(0, dot));
      rest = dot == rest.npos ? std::string_view() : rest.substr(dot + 1);
      std::vector<YAML::Node> next;
      for (const YAML::Node& n : at) {
        if (part == "<name>" || part.ends_with("[]")) {
          const YAML::Node coll = part == "<name>" ? n : n[part.substr(0, part.size() - 2)];
          ASSERT_TRUE(coll.IsMap() || coll.IsSequence());
          for (auto it = coll.begin(); it != coll.end(); ++it) next.push_back(coll.IsMap() ? YAML::Node(it->second) : YAML::Node(*it));
        } else {
          ASSERT_TRUE(n[part]) << "no '" << part << "'";
          next.push_back(n[part]);
        }
      }
      at = std::move(next);  // not element-wise: YAML::Node::operator= would overwrite the node it refers to
    }
    EXPECT_FALSE(at.empty());
  }
}

TEST(CaseKeys, TheReferenceListsEveryKeyWithItsDefault) {
  const std::string ref = slagdem::io::case_keys_reference();
  const auto line_of = [&](std::string_view path) {
    const auto b = ref.find(fmt::format("| `{}` ", path));
    return b == std::string::npos ? std::string() : ref.substr(b, ref.find('\n', b) - b);
  };
  for (const Key& k : slagdem::io::case_keys()) EXPECT_NE(ref.find(fmt::format("`{}`", k.path)), std::string::npos) << k.path;
  const slagdem::Case d;  // the defaults are the Case's initialisers
  EXPECT_NE(line_of("body_force.tangential_ratio").find(fmt::format(" {} ", d.body_force.tangential_ratio)), std::string::npos);
  EXPECT_NE(line_of("neighbor.skin").find(fmt::format(" {} ", d.neighbor.skin)), std::string::npos);
  EXPECT_NE(line_of("particles.insertion.max_attempts_per_particle").find(fmt::format(" {} ", d.particles.insertion.max_attempts_per_particle)),
            std::string::npos);
  EXPECT_NE(line_of("materials.<name>.density").find(" required "), std::string::npos);
}
