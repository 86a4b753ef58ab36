// The table of case keys (case_keys.hpp) and the reference printed from it.
#include "slagdem/io/case_keys.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <type_traits>

#include "slagdem/contact/registry.hpp"

namespace slagdem::io {

std::string Range::text() const {
  if (hi == std::numeric_limits<double>::infinity())
    return lo == -std::numeric_limits<double>::infinity() ? "" : fmt::format(" {} {}", lo_open ? ">" : ">=", lo);
  return fmt::format(" in {}{}, {}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
}

namespace {

// ---------------------------------------------------------------- places

// The field reached from the case by the member pointers M..., e.g. at<&Case::domain, &DomainSpec::z_max>.
template <auto... M>
using field_t = std::remove_cvref_t<decltype((std::declval<Case&>() .* ... .* M))>;

template <auto... M>
constexpr Access<field_t<M...>> at{[](Case& c, std::size_t) -> field_t<M...>& { return (c .* ... .* M); },
                                   [](const Case& c, std::size_t) -> const field_t<M...>& { return (c .* ... .* M); }};

// A field M of entry i of the collection V, e.g. of<&Case::materials, &Material::density>.
template <auto V, auto M>
using entry_field_t = std::remove_cvref_t<decltype((std::declval<Case&>().*V)[0].*M)>;

template <auto V, auto M>
constexpr Access<entry_field_t<V, M>> of{[](Case& c, std::size_t i) -> entry_field_t<V, M>& { return (c.*V)[i].*M; },
                                         [](const Case& c, std::size_t i) -> const entry_field_t<V, M>& { return (c.*V)[i].*M; }};

// The names of an enum's values in a case file, in the order messages list them.
template <class E, std::size_t N>
struct EnumNames {
  std::array<std::string_view, N> names;
  std::array<E, N> values;
};

constexpr EnumNames<ZBoundary, 2> z_boundaries{{"periodic", "walls"}, {ZBoundary::periodic, ZBoundary::walls}};
constexpr EnumNames<InsertionType, 3> insertion_types{{"random_cylinder", "lattice", "file"},
                                                      {InsertionType::random_cylinder, InsertionType::lattice,
                                                       InsertionType::file}};
constexpr EnumNames<BodyForceType, 2> body_force_types{{"swirl", "none"}, {BodyForceType::swirl, BodyForceType::none}};

// An enum field by name (T: its EnumNames).
template <const auto& T, auto... M>
constexpr NamedAccess named{[](const Case& c, std::size_t) -> std::string_view {
                              for (std::size_t i = 0; i < T.names.size(); ++i)
                                if (T.values[i] == (c .* ... .* M)) return T.names[i];
                              return {};
                            },
                            [](Case& c, std::size_t, std::string_view name) {
                              for (std::size_t i = 0; i < T.names.size(); ++i)
                                if (T.names[i] == name) (c .* ... .* M) = T.values[i];
                            }};

constexpr Entries material_entries{[](const Case& c) { return c.materials.size(); },
                                   [](const Case& c, std::size_t i) { return c.materials[i].name; }};
constexpr Entries interaction_entries{[](const Case& c) { return c.interactions.size(); },
                                      [](const Case& c, std::size_t i) {
                                        return c.interactions[i].material_a + "-" + c.interactions[i].material_b;
                                      }};

// ---------------------------------------------------------------- rows

// The rows by kind (plain assignments: the members a row leaves out keep their defaults).
constexpr Key row(std::string_view path, Kind kind, std::string_view unit, std::string_view doc, Place place = {},
              std::string_view also = {}) {
  Key k;
  k.path = path;
  k.kind = kind;
  k.unit = unit;
  k.doc = doc;
  k.place = place;
  k.also = also;
  return k;
}
constexpr Key section(std::string_view path, std::string_view doc, std::string_view also = {}) {
  return row(path, Kind::section, "", doc, {}, also);
}
constexpr Key collection(std::string_view path, Kind kind, Entries e, std::string_view doc, std::string_view also) {
  Key k = row(path, kind, "", doc, e, also);
  k.required = true;
  return k;
}
constexpr Key number(std::string_view path, Place p, std::string_view unit, Range r, std::string_view doc,
                     std::string_view also = {}) {
  Key k = row(path, Kind::number, unit, doc, p, also);
  k.range = r;
  return k;
}
constexpr Key integer(std::string_view path, Place p, std::string_view unit, std::int64_t min, std::string_view doc) {
  Key k = row(path, Kind::integer, unit, doc, p);
  k.min = min;
  return k;
}
constexpr Key choice(std::string_view path, Place p, std::span<const std::string_view> names, std::string_view doc) {
  Key k = row(path, Kind::choice, "", doc, p);
  k.choices = names;
  return k;
}
constexpr Key text(std::string_view path, Kind kind, Access<std::string> p, std::string_view doc,
                   std::string_view also = {}) {
  return row(path, kind, "", doc, p, also);
}
constexpr Key required(Key k) {
  k.required = true;
  return k;
}
constexpr Key negative_is_unset(Key k) {  // particles.count: -1 when the particle file decides
  k.negative_is_unset = true;
  return k;
}

constexpr Range poisson{-1.0, 0.5, true, true};
constexpr Range restitution{0.0, 1.0, true, false};
constexpr Range fraction{0.0, 1.0, true, true};

// Every key of a case file, in the order of the resolved case. Reading follows this order; the rules
// in `also` are checked after it (case_reader.cpp). A new key: a field with its default in case.hpp
// and one row here.
constexpr Key table[] = {
    text("name", Kind::text, at<&Case::name>, "the case's name, shown by run folders, reports and messages"),

    section("domain", "the wall cylinder (axis z) and the height of it that is simulated"),
    number("domain.cylinder_radius", at<&Case::domain, &DomainSpec::cylinder_radius>, "m", positive,
           "the radius R_c of the cylinder whose inside is the wall"),
    number("domain.z_min", at<&Case::domain, &DomainSpec::z_min>, "m", any_number, "the bottom of the domain"),
    number("domain.z_max", at<&Case::domain, &DomainSpec::z_max>, "m", any_number, "the top of the domain",
           "> z_min; z_max - z_min >= 2 particles.radius"),
    choice("domain.z_boundary", named<z_boundaries, &Case::domain, &DomainSpec::z_boundary>, z_boundaries.names,
           "the ends in z: periodic, or plane walls at z_min and z_max"),

    collection("materials", Kind::materials, material_entries,
               "the materials by name (letters, digits and '_'; '-' joins the names of a pair); file order = "
               "material id",
               "at least one material"),
    required(number("materials.<name>.density", of<&Case::materials, &Material::density>, "kg/m^3", positive,
                    "the density")),
    required(number("materials.<name>.youngs_modulus", of<&Case::materials, &Material::youngs_modulus>, "Pa", positive,
                    "Young's modulus")),
    required(number("materials.<name>.poisson_ratio", of<&Case::materials, &Material::poisson_ratio>, "-", poisson,
                    "the Poisson ratio")),

    collection("interactions", Kind::entries, interaction_entries,
               "the contact coefficients of pairs of materials, one entry per pair; B-A is the same pair as A-B",
               "the pairs particles.material with itself and with wall_material; each pair once; extra pairs "
               "of defined materials are allowed"),
    required(row("interactions[].pair", Kind::pair, "A-B", "the two materials of the pair", {}, "A and B defined materials")),
    required(number("interactions[].restitution", of<&Case::interactions, &Interaction::restitution>, "-",
                    restitution, "the coefficient of restitution")),
    required(number("interactions[].friction", of<&Case::interactions, &Interaction::friction>, "-", non_negative,
                    "the sliding friction coefficient")),
    number("interactions[].rolling_friction", of<&Case::interactions, &Interaction::rolling_friction>, "-",
           non_negative, "the rolling friction coefficient (0: off)"),
    number("interactions[].cohesion_energy_density", of<&Case::interactions, &Interaction::cohesion_energy_density>,
           "J/m^3", non_negative, "the cohesion energy density (0: off)"),

    section("models", "the contact sub-models (contact/registry.hpp)"),
    choice("models.normal", at<&Case::models, &Models::normal>, contact::normal_models, "the normal contact force"),
    choice("models.tangential", at<&Case::models, &Models::tangential>, contact::tangential_models,
           "the tangential contact force"),
    choice("models.rolling", at<&Case::models, &Models::rolling>, contact::rolling_models, "the rolling resistance"),
    choice("models.cohesion", at<&Case::models, &Models::cohesion>, contact::cohesion_models, "the cohesion force"),

    section("particles", "the particles and where they start"),
    negative_is_unset(integer("particles.count", at<&Case::particles, &ParticlesSpec::count>, "-", 1,
                              "the number of particles; with insertion type file it may be omitted: the file decides")),
    required(number("particles.radius", at<&Case::particles, &ParticlesSpec::radius>, "m", positive,
                    "the particle radius", "< domain.cylinder_radius")),
    text("particles.material", Kind::material, at<&Case::particles, &ParticlesSpec::material>,
         "the particles' material"),
    section("particles.insertion", "the initial places of the particles"),
    choice("particles.insertion.type", named<insertion_types, &Case::particles, &ParticlesSpec::insertion, &Insertion::type>,
           insertion_types.names, "random places in the insertion cylinder, an ordered start (layers of a triangular lattice filling it evenly), or the particle CSV of path"),
    number("particles.insertion.radius", at<&Case::particles, &ParticlesSpec::insertion, &Insertion::radius>, "m",
           positive, "random_cylinder, lattice: the radius R_ins of the insertion cylinder",
           "random_cylinder, lattice: >= particles.radius, <= domain.cylinder_radius - particles.radius"),
    integer("particles.insertion.seed", at<&Case::particles, &ParticlesSpec::insertion, &Insertion::seed>, "-", 0,
            "random_cylinder: the seed of the random places; lattice: of the lattice's rotation and offset"),
    integer("particles.insertion.max_attempts_per_particle",
            at<&Case::particles, &ParticlesSpec::insertion, &Insertion::max_attempts_per_particle>, "-", 1,
            "random_cylinder: the tries before giving up on one sphere"),
    text("particles.insertion.path", Kind::path, at<&Case::particles, &ParticlesSpec::insertion, &Insertion::path>,
         "file: the particle CSV, relative to the case file's folder (stored absolute)",
         "type file: required, an existing file"),

    text("wall_material", Kind::material, at<&Case::wall_material>, "the wall's material"),

    section("body_force", "the swirl body force of the study's Section 3 (eqs. 10-11), F = m w^2 rho (e_rho + a e_theta) "
                          "for rho < r'; its keys are kept, and checked, also with type none"),
    choice("body_force.type", named<body_force_types, &Case::body_force, &BodyForce::type>, body_force_types.names,
           "the swirl, or no body force (then there is no t*)"),
    number("body_force.omega", at<&Case::body_force, &BodyForce::omega>, "rad/s", non_negative,
           "the angular velocity w of the swirl"),
    number("body_force.tangential_ratio", at<&Case::body_force, &BodyForce::tangential_ratio>, "-", non_negative,
           "the tangential ratio a"),
    number("body_force.cutoff_radius", at<&Case::body_force, &BodyForce::cutoff_radius>, "m", positive,
           "the radius r' of the region with the force", "swirl: < domain.cylinder_radius"),

    section("time", "the time step and the end of the run (t* = sqrt(l*/a*), l* = R_p, a* = (1 + a) w^2 r')",
            "exactly one end: end_tstar, end_time or steps (0: the initial state only); an override of one "
            "removes the other two; at most 1e15 steps"),
    number("time.dt", at<&Case::time, &TimeSpec::dt>, "s", positive, "the time step"),
    number("time.end_tstar", at<&Case::time, &TimeSpec::end_tstar>, "t*", non_negative, "the end of the run in t*",
           "needs t* > 0: a swirl with omega > 0"),
    number("time.end_time", at<&Case::time, &TimeSpec::end_time>, "s", non_negative, "the end of the run"),
    integer("time.steps", at<&Case::time, &TimeSpec::steps>, "steps", 0, "the end of the run in steps"),
    number("time.t_star", at<&Case::time, &TimeSpec::t_star>, "s", positive,
           "t* of a case without a turning swirl (a coupled case: the t* of the body-force case it stands "
           "beside), for t/t*, end_tstar, the t*-intervals of the outputs and the analyses",
           "only without the swirl's t*: body_force.type none, or omega 0"),

    section("output", "what the run writes and how often"),
    integer("output.energy_every", at<&Case::output, &Output::energy_every>, "steps", 1,
            "the steps between rows of energy.csv"),
    number("output.frame_every_tstar", at<&Case::output, &Output::frame_every_tstar>, "t*", non_negative,
           "the t* between VTK frames (0: the last only)", "> 0 needs t* > 0; 0 by default without t*"),
    number("output.checkpoint_every_tstar", at<&Case::output, &Output::checkpoint_every_tstar>, "t*", non_negative,
           "the t* between checkpoints (0: at the end only)", "> 0 needs t* > 0; 0 by default without t*"),

    section("neighbor", "the Verlet neighbour list"),
    number("neighbor.skin", at<&Case::neighbor, &Neighbor::skin>, "m", positive,
           "the Verlet skin (LIGGGHTS decks: neighbor 0.00005 bin)"),
    integer("neighbor.sort_every", at<&Case::neighbor, &Neighbor::sort_every>, "rebuilds", 0,
            "re-sort the particles by cell every this many list rebuilds (0: never)"),

    section("guards", "the checks that stop a run that went wrong"),
    number("guards.max_overlap_fraction", at<&Case::guards, &Guards::max_overlap_fraction>, "-", fraction,
           "stop when an overlap exceeds this fraction of R"),
};

// Each row's place holds what its kind reads, and its section (or collection) comes before it.
constexpr bool well_formed(const Key& k) {
  const Place& p = k.place;
  switch (k.kind) {
    case Kind::section:
    case Kind::pair: return std::holds_alternative<std::monostate>(p);
    case Kind::materials:
    case Kind::entries: return std::holds_alternative<Entries>(p);
    case Kind::number: return std::holds_alternative<Access<double>>(p) || std::holds_alternative<Access<std::optional<double>>>(p);
    case Kind::integer:
      return std::holds_alternative<Access<int>>(p) || std::holds_alternative<Access<std::int64_t>>(p) ||
             std::holds_alternative<Access<std::uint64_t>>(p) || std::holds_alternative<Access<std::optional<std::int64_t>>>(p);
    case Kind::choice: return !k.choices.empty() && (std::holds_alternative<Access<std::string>>(p) || std::holds_alternative<NamedAccess>(p));
    case Kind::text:
    case Kind::material:
    case Kind::path: return std::holds_alternative<Access<std::string>>(p);
  }
  return false;
}
constexpr bool has_section(std::size_t row) {
  const std::string_view parent = table[row].parent();
  if (parent.empty()) return true;
  for (std::size_t i = 0; i < row; ++i) {
    const Key& k = table[i];
    if ((k.kind == Kind::section && k.path == parent) ||
        (k.kind == Kind::materials && parent.size() == k.path.size() + 7 && parent.starts_with(k.path) && parent.ends_with(".<name>")) ||
        (k.kind == Kind::entries && parent.size() == k.path.size() + 2 && parent.starts_with(k.path) && parent.ends_with("[]")))
      return true;
  }
  return false;
}
constexpr bool table_well_formed() {
  for (std::size_t i = 0; i < std::size(table); ++i)
    if (!well_formed(table[i]) || !has_section(i)) return false;
  return true;
}
static_assert(table_well_formed(), "a row of the key table has the wrong place for its kind, or comes before its section");

}  // namespace

std::span<const Key> case_keys() { return table; }

std::vector<const Key*> keys_in(std::string_view section) {
  std::vector<const Key*> out;
  for (const Key& k : table)
    if (k.parent() == section) out.push_back(&k);
  return out;
}

std::string entry_path(const Key& collection) {
  return std::string(collection.path) + (collection.kind == Kind::materials ? ".<name>" : "[]");
}

// ---------------------------------------------------------------- the reference

namespace {

template <class T>
constexpr bool is_optional = false;
template <class T>
constexpr bool is_optional<std::optional<T>> = true;

// The default as the reference shows it: the member initialiser in case.hpp (of a default entry for
// the keys of materials and interactions); "required" without one, "none" for no value.
std::string default_text(const Key& k) {
  if (k.required) return "required";
  Case d;
  d.materials.emplace_back();
  d.interactions.emplace_back();
  return std::visit(
      [&](const auto& p) -> std::string {
        using P = std::remove_cvref_t<decltype(p)>;
        if constexpr (std::is_same_v<P, std::monostate> || std::is_same_v<P, Entries>) {
          return "";
        } else if constexpr (std::is_same_v<P, NamedAccess>) {
          return std::string(p.get(d, 0));
        } else {
          const auto& v = p.get(d, 0);
          using T = std::remove_cvref_t<decltype(v)>;
          if constexpr (is_optional<T>) return v ? fmt::format("{}", *v) : "none";
          else if constexpr (std::is_same_v<T, std::string>) return v.empty() ? "none" : v;
          else return fmt::format("{}", v);
        }
      },
      k.place);
}

// The key's own rule, then (after "; ") the rule that involves other keys.
std::string allowed_text(const Key& k) {
  std::string own;
  switch (k.kind) {
    case Kind::section: break;
    case Kind::materials: own = "map of name -> keys"; break;
    case Kind::entries: own = "list of entries"; break;
    case Kind::pair: own = "A-B"; break;
    case Kind::number: own = k.range.text().empty() ? "any number" : k.range.text().substr(1); break;
    case Kind::integer: own = fmt::format("integer >= {}", k.min); break;
    case Kind::text: own = "non-empty"; break;
    case Kind::choice: own = fmt::format("{}", fmt::join(k.choices, ", ")); break;
    case Kind::material: own = "a defined material"; break;
    case Kind::path: own = "a file path"; break;
  }
  if (k.also.empty()) return own;
  return own.empty() ? std::string(k.also) : own + "; " + std::string(k.also);
}

// A markdown table, its columns padded to line up in a terminal too.
std::string table_text(const std::vector<std::array<std::string, 5>>& rows) {
  std::array<std::size_t, 5> width{};
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
  std::string o;
  for (std::size_t n = 0; n < rows.size(); ++n) {
    const auto& r = rows[n];
    o += "|";
    for (std::size_t i = 0; i < r.size(); ++i) o += " " + r[i] + std::string(width[i] - r[i].size(), ' ') + " |";
    o += "\n";
    if (n == 0) {
      o += "|";
      for (std::size_t i = 0; i < r.size(); ++i) o += std::string(width[i] + 2, '-') + "|";
      o += "\n";
    }
  }
  return o;
}

bool is_map(const Key& k) { return k.kind == Kind::section || k.kind == Kind::materials || k.kind == Kind::entries; }

}  // namespace

std::string case_keys_reference() {
  std::string o =
      "# Case keys\n"
      "\n"
      "Every key of a slagdem case file (YAML), printed by `slagdem keys` from the key table\n"
      "(dem/slagdem/io/case_keys.cpp). A test fails when this file differs from it: regenerate it with\n"
      "`cmake --build build --target case-keys-doc`.\n"
      "\n"
      "All values are SI. Numbers must be finite (no .nan/.inf) and plain (a quoted \"1100\" is a string);\n"
      "integers may be written as 6050, 1e6 or 6050.0, but not 6050.5. A missing section is an empty section\n"
      "(every key takes its default); unknown keys are errors at every level. `required` keys have no\n"
      "default. *allowed* gives the key's own rule, then, after a `;`, the rules that involve other keys.\n"
      "\n"
      "`slagdem run|check CASE --set path.to.key=value` overrides a key, e.g. `--set time.end_tstar=3`,\n"
      "`--set materials.wall.youngs_modulus=1e9`; interaction entries are addressed by their pair, in either\n"
      "order: `--set interactions.particle-wall.restitution=0.5`. The value is YAML (`{type: none}` replaces\n"
      "a whole section). `slagdem check` prints the case resolved, with every key written out.\n";
  // one part per top-level key: a section's description, then the table of the keys inside it
  const std::array<std::string, 5> head{"key", "unit", "default", "allowed", "meaning"};
  for (const Key& top : table) {
    if (!top.parent().empty()) continue;
    o += fmt::format("\n## `{}`\n\n", top.path);
    std::vector<std::array<std::string, 5>> rows{head};
    auto add = [&](const Key& k) {
      rows.push_back({is_map(k) ? fmt::format("**`{}`**", k.path) : fmt::format("`{}`", k.path), std::string(k.unit), default_text(k),
                      allowed_text(k), std::string(k.doc)});
    };
    if (is_map(top)) {
      std::string doc(top.doc);
      doc.front() = static_cast<char>(std::toupper(static_cast<unsigned char>(doc.front())));
      o += fmt::format("{}.", doc);
      if (const std::string allowed = allowed_text(top); !allowed.empty()) o += fmt::format(" Allowed: {}.", allowed);
      if (top.required) o += " Required.";
      o += "\n\n";
      const std::string inside = top.kind == Kind::section ? std::string(top.path) : entry_path(top);
      for (const Key& k : table)
        if (k.path.starts_with(inside) && k.path.size() > inside.size() && k.path[inside.size()] == '.') add(k);
    } else {
      add(top);
    }
    o += table_text(rows);
  }
  return o;
}

}  // namespace slagdem::io
