// Case-file reader: round trip, every class of malformed input, --set overrides, derived numbers.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/io/case_reader.hpp"

using slagdem::Case;
using slagdem::io::InputError;
using slagdem::io::parse_case;
using slagdem::io::write_case_yaml;

namespace {

// The README: Case files, Outputs reference slice (NSP-NSW), one line per entry so that tests can name line numbers.
const std::vector<std::string> kRef = {
    /* 1*/ "name: nsp-nsw-slice",
    /* 2*/ "domain: {cylinder_radius: 0.02, z_min: 0.0, z_max: 0.001, z_boundary: periodic}",
    /* 3*/ "materials:",
    /* 4*/ "  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}",
    /* 5*/ "  wall:     {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}",
    /* 6*/ "interactions:",
    /* 7*/ "  - {pair: particle-particle, restitution: 0.9, friction: 0.3, rolling_friction: 0.0, cohesion_energy_density: 1.0e5}",
    /* 8*/ "  - {pair: particle-wall,     restitution: 0.9, friction: 0.3, rolling_friction: 0.3, cohesion_energy_density: 1.0e5}",
    /* 9*/ "models: {normal: hertz, tangential: history, rolling: cdt, cohesion: sjkr}",
    /*10*/ "particles:",
    /*11*/ "  count: 6050",
    /*12*/ "  radius: 1.0e-4",
    /*13*/ "  material: particle",
    /*14*/ "  insertion: {type: random_cylinder, radius: 0.005, seed: 1}",
    /*15*/ "body_force: {type: swirl, omega: 200, tangential_ratio: 2.29, cutoff_radius: 0.019}",
    /*16*/ "time: {dt: 1.0e-8, end_tstar: 100}",
    /*17*/ "output: {energy_every: 1000, frame_every_tstar: 10, checkpoint_every_tstar: 10}",
    /*18*/ "neighbor: {skin: 5.0e-5, sort_every: 20}",
    /*19*/ "guards: {max_overlap_fraction: 0.5}",
    /*20*/ "wall_material: wall",
};

// The reference text with some lines (1-based) replaced; a replacement may hold several lines, "#" blanks one.
std::string ref_case(const std::map<int, std::string>& edits = {}) {
  std::string s;
  for (std::size_t i = 0; i < kRef.size(); ++i) {
    const auto e = edits.find(static_cast<int>(i + 1));
    s += (e == edits.end() ? kRef[i] : e->second) + "\n";
  }
  return s;
}

// The message of the InputError that parsing raises (a test failure when none is raised).
std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_case(yaml, "ref.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << yaml;
  return {};
}

void expect_contains(const std::string& msg, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' missing in: " << msg;
}

void expect_same(const Case& a, const Case& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.domain.cylinder_radius, b.domain.cylinder_radius);
  EXPECT_EQ(a.domain.z_min, b.domain.z_min);
  EXPECT_EQ(a.domain.z_max, b.domain.z_max);
  EXPECT_EQ(a.domain.z_boundary, b.domain.z_boundary);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].density, b.materials[i].density);
    EXPECT_EQ(a.materials[i].youngs_modulus, b.materials[i].youngs_modulus);
    EXPECT_EQ(a.materials[i].poisson_ratio, b.materials[i].poisson_ratio);
  }
  ASSERT_EQ(a.interactions.size(), b.interactions.size());
  for (std::size_t i = 0; i < a.interactions.size(); ++i) {
    const auto &x = a.interactions[i], &y = b.interactions[i];
    EXPECT_EQ(x.material_a, y.material_a);
    EXPECT_EQ(x.material_b, y.material_b);
    EXPECT_EQ(x.restitution, y.restitution);
    EXPECT_EQ(x.friction, y.friction);
    EXPECT_EQ(x.rolling_friction, y.rolling_friction);
    EXPECT_EQ(x.cohesion_energy_density, y.cohesion_energy_density);
  }
  EXPECT_EQ(a.models.normal, b.models.normal);
  EXPECT_EQ(a.models.tangential, b.models.tangential);
  EXPECT_EQ(a.models.rolling, b.models.rolling);
  EXPECT_EQ(a.models.cohesion, b.models.cohesion);
  EXPECT_EQ(a.particles.count, b.particles.count);
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  EXPECT_EQ(a.particles.material, b.particles.material);
  EXPECT_EQ(a.particles.insertion.type, b.particles.insertion.type);
  EXPECT_EQ(a.particles.insertion.radius, b.particles.insertion.radius);
  EXPECT_EQ(a.particles.insertion.seed, b.particles.insertion.seed);
  EXPECT_EQ(a.particles.insertion.path, b.particles.insertion.path);
  EXPECT_EQ(a.particles.insertion.max_attempts_per_particle, b.particles.insertion.max_attempts_per_particle);
  EXPECT_EQ(a.wall_material, b.wall_material);
  EXPECT_EQ(a.body_force.type, b.body_force.type);
  EXPECT_EQ(a.body_force.omega, b.body_force.omega);
  EXPECT_EQ(a.body_force.tangential_ratio, b.body_force.tangential_ratio);
  EXPECT_EQ(a.body_force.cutoff_radius, b.body_force.cutoff_radius);
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.end_tstar, b.time.end_tstar);
  EXPECT_EQ(a.time.end_time, b.time.end_time);
  EXPECT_EQ(a.time.steps, b.time.steps);
  EXPECT_EQ(a.output.energy_every, b.output.energy_every);
  EXPECT_EQ(a.output.frame_every_tstar, b.output.frame_every_tstar);
  EXPECT_EQ(a.output.checkpoint_every_tstar, b.output.checkpoint_every_tstar);
  EXPECT_EQ(a.neighbor.skin, b.neighbor.skin);
  EXPECT_EQ(a.neighbor.sort_every, b.neighbor.sort_every);
  EXPECT_EQ(a.guards.max_overlap_fraction, b.guards.max_overlap_fraction);
  EXPECT_EQ(a.source_path, b.source_path);
}

// write -> parse gives the same case, and writing that again gives the same text.
void expect_round_trip(const Case& c) {
  const std::string text = write_case_yaml(c);
  const Case back = parse_case(text, c.source_path);
  expect_same(c, back);
  EXPECT_EQ(text, write_case_yaml(back));
}

// A particle CSV in a fresh temporary folder (the reader checks that the file exists).
std::filesystem::path temp_folder_with_csv() {
  const auto dir = std::filesystem::path(testing::TempDir()) / "slagdem_case_reader";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "start.csv") << "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n";
  return dir;
}

}  // namespace

// ---------------------------------------------------------------- valid cases

TEST(CaseReader, ReadsTheReferenceCase) {
  const Case c = parse_case(ref_case(), "ref.yaml");
  EXPECT_EQ(c.name, "nsp-nsw-slice");
  EXPECT_EQ(c.source_path, "ref.yaml");
  EXPECT_EQ(c.domain.z_boundary, slagdem::ZBoundary::periodic);
  ASSERT_EQ(c.materials.size(), 2u);
  EXPECT_EQ(c.material_index("wall"), 1);
  EXPECT_DOUBLE_EQ(c.materials[0].youngs_modulus, 3.0e9);
  ASSERT_EQ(c.interactions.size(), 2u);
  EXPECT_EQ(c.interactions[1].material_a, "particle");
  EXPECT_EQ(c.interactions[1].material_b, "wall");
  EXPECT_DOUBLE_EQ(c.interactions[1].rolling_friction, 0.3);
  EXPECT_DOUBLE_EQ(c.interactions[0].cohesion_energy_density, 1.0e5);
  EXPECT_EQ(c.models.rolling, "cdt");
  EXPECT_EQ(c.particles.count, 6050);
  EXPECT_DOUBLE_EQ(c.particles.radius, 1.0e-4);
  EXPECT_EQ(c.particles.insertion.seed, 1u);
  EXPECT_EQ(c.particles.insertion.max_attempts_per_particle, slagdem::Insertion{}.max_attempts_per_particle);  // default
  EXPECT_DOUBLE_EQ(c.body_force.tangential_ratio, 2.29);
  ASSERT_TRUE(c.time.end_tstar);
  EXPECT_DOUBLE_EQ(*c.time.end_tstar, 100.0);
  EXPECT_FALSE(c.time.end_time);
  EXPECT_FALSE(c.time.steps);
  EXPECT_EQ(c.neighbor.sort_every, 20);
  EXPECT_EQ(c.wall_material, "wall");
}

TEST(CaseReader, MissingKeysTakeTheDefaults) {
  const Case c = parse_case(
      "materials: {particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}}\n"
      "wall_material: particle\n"
      "interactions: [{pair: particle-particle, restitution: 0.5, friction: 0.1}]\n"
      "particles: {radius: 2.0e-4}\n"
      "time: {steps: 10}\n",
      "min.yaml");
  const Case d;
  EXPECT_EQ(c.name, d.name);
  EXPECT_EQ(c.domain.cylinder_radius, d.domain.cylinder_radius);
  EXPECT_EQ(c.domain.z_max, d.domain.z_max);
  EXPECT_EQ(c.particles.count, d.particles.count);
  EXPECT_EQ(c.particles.material, "particle");
  EXPECT_EQ(c.models.cohesion, d.models.cohesion);
  EXPECT_EQ(c.body_force.omega, d.body_force.omega);
  EXPECT_EQ(c.time.dt, d.time.dt);
  EXPECT_EQ(c.output.frame_every_tstar, d.output.frame_every_tstar);
  EXPECT_EQ(c.neighbor.skin, d.neighbor.skin);
  EXPECT_EQ(c.guards.max_overlap_fraction, d.guards.max_overlap_fraction);
  EXPECT_EQ(c.interactions[0].rolling_friction, 0.0);  // off unless given
  EXPECT_EQ(c.interactions[0].cohesion_energy_density, 0.0);
}

TEST(CaseReader, IntegersMayBeWrittenInExponentNotation) {
  EXPECT_EQ(parse_case(ref_case({{11, "  count: 1e4"}}), "ref.yaml").particles.count, 10000);
  EXPECT_EQ(parse_case(ref_case({{11, "  count: 6050.0"}}), "ref.yaml").particles.count, 6050);
}

TEST(CaseReader, InsertionRadiusMayTouchTheWall) {  // rule: R_ins + R_p <= R_c
  EXPECT_NO_THROW(parse_case(ref_case({{14, "  insertion: {type: random_cylinder, radius: 0.0199}"}}), "ref.yaml"));
}

TEST(CaseReader, RoundTripsTheReferenceCase) { expect_round_trip(parse_case(ref_case(), "ref.yaml")); }

TEST(CaseReader, RoundTripsOtherVariants) {
  expect_round_trip(parse_case(ref_case({{1, "name: \"a name: with 'quotes' and # marks\""},
                                    {2, "domain: {cylinder_radius: 0.03, z_min: -0.001, z_max: 0.002, z_boundary: walls}"},
                                    {5, "  glass: {density: 2500, youngs_modulus: 6.3e10, poisson_ratio: 0.2}\n"
                                        "  steel: {density: 7800, youngs_modulus: 2.1e11, poisson_ratio: 0.3}"},
                                    {8, "  - {pair: steel-particle, restitution: 0.1, friction: 5e3, rolling_friction: 5e3}\n"
                                        "  - {pair: glass-steel, restitution: 1, friction: 0}"},
                                    {9, "models: {rolling: epsd2, cohesion: paper_eq9}"},
                                    {14, "  insertion: {seed: 18446744073709551615, max_attempts_per_particle: 7}"},
                                    {15, "body_force: {type: none, omega: 0.1}"},
                                    {16, "time: {dt: 3.3e-9, steps: 12345}"},
                                    {17, "output: {energy_every: 7}"},
                                    {20, "wall_material: steel"}}),
                               "variant.yaml"));
  expect_round_trip(parse_case(ref_case({{16, "time: {dt: 1.0e-10, end_time: 0.0123}"}}), "end_time.yaml"));
}

TEST(CaseReader, FileInsertionResolvesThePathAndMayOmitTheCount) {
  const auto dir = temp_folder_with_csv();
  const std::string source = (dir / "case.yaml").string();
  const Case c = parse_case(ref_case({{11, "#"}, {14, "  insertion: {type: file, path: ./start.csv}"}}), source);
  EXPECT_EQ(c.particles.insertion.type, slagdem::InsertionType::file);
  EXPECT_EQ(c.particles.count, -1);  // the file decides
  EXPECT_EQ(c.particles.insertion.path, (dir / "start.csv").lexically_normal().string());
  expect_round_trip(c);
  const Case given = parse_case(ref_case({{14, "  insertion: {type: file, path: start.csv}"}}), source);
  EXPECT_EQ(given.particles.count, 6050);
  expect_round_trip(given);
}

// ---------------------------------------------------------------- malformed input

TEST(CaseErrors, YamlSyntaxReportsLineAndColumn) {
  expect_contains(error_of(ref_case({{11, "  count: 6050: 3"}})), {"ref.yaml:11:14: YAML syntax error"});
  expect_contains(error_of(ref_case({{11, "  count: @x"}})), {"ref.yaml:11:", "YAML syntax error"});
  expect_contains(error_of(""), {"ref.yaml: the case file is empty"});
  expect_contains(error_of("- a\n- b\n"), {"ref.yaml:1:1: expected a map of keys at the top level"});
}

TEST(CaseErrors, UnknownKeysSuggestTheNearest) {
  EXPECT_EQ(error_of(ref_case({{8, "  - {pair: particle-wall,     restitutoin: 0.9, friction: 0.3}"}})),
            "ref.yaml:8:31: unknown key 'restitutoin' in interactions[1] (pair particle-wall); did you mean "
            "'restitution'? valid keys: pair, restitution, friction, rolling_friction, cohesion_energy_density");
  expect_contains(error_of(ref_case({{2, "domain: {cylinder_radius: 0.02, z_boundry: periodic}"}})),
                  {"ref.yaml:2:33: unknown key 'z_boundry' in 'domain'; did you mean 'z_boundary'?",
                   "valid keys: cylinder_radius, z_min, z_max, z_boundary"});
  expect_contains(error_of(ref_case({{14, "  insertion: {type: random_cylinder, sed: 1}"}})),
                  {"ref.yaml:14:", "unknown key 'sed' in 'particles.insertion'", "did you mean 'seed'?"});
  expect_contains(error_of(ref_case({{19, "gaurds: {max_overlap_fraction: 0.5}"}})),
                  {"ref.yaml:19:1: unknown key 'gaurds' at the top level; did you mean 'guards'?", "valid keys: name, domain"});
  expect_contains(error_of(ref_case({{4, "  particle: {density: 1100, youngs: 3.0e9, poisson_ratio: 0.37}"}})),
                  {"ref.yaml:4:", "unknown key 'youngs' in 'materials.particle'", "did you mean 'youngs_modulus'?"});
  expect_contains(error_of(ref_case({{11, "  count: 6050\n  count: 10"}})),
                  {"ref.yaml:12:3: key 'count' repeated (first at ref.yaml:11:3) at key 'particles.count'"});
}

TEST(CaseErrors, WrongTypes) {
  struct Row {
    int line;
    std::string text, what, key, allowed;
    int blank_through = 0;  // lines line+1 .. blank_through become comments
  };
  const std::vector<Row> rows = {
      {4, "  particle: {density: abc, youngs_modulus: 3.0e9, poisson_ratio: 0.37}", "expected a number, got 'abc'",
       "materials.particle.density", "must be a number > 0"},
      {4, "  particle: {density: \"1100\", youngs_modulus: 3.0e9, poisson_ratio: 0.37}",
       "expected a number, got the quoted string \"1100\"", "materials.particle.density", "without quotes"},
      {4, "  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: .nan}", "value '.nan' is not a finite number",
       "materials.particle.poisson_ratio", "in (-1, 0.5)"},
      {12, "  radius: .inf", "value '.inf' is not a finite number", "particles.radius", "> 0"},
      {12, "  radius: [1.0e-4]", "expected a number, got a list", "particles.radius", "> 0"},
      {11, "  count: 6050.5", "expected an integer, got '6050.5'", "particles.count", "must be an integer >= 1"},
      {11, "  count:", "expected an integer, got nothing", "particles.count", "integer >= 1"},
      {13, "  material: [particle]", "expected a string, got a list", "particles.material", "materials: particle, wall"},
      {2, "domain: 0.02", "expected a map of keys, got '0.02'", "domain", "valid keys: cylinder_radius"},
      {6, "interactions: {pair: particle-wall}", "expected a list of pair entries, got a map", "interactions",
       "- {pair: A-B", 8},
      {3, "materials: [particle, wall]", "expected a map of material name -> {density", "materials",
       "at least one material", 5},
  };
  for (const auto& r : rows) {
    SCOPED_TRACE(r.text);
    std::map<int, std::string> edits{{r.line, r.text}};
    for (int l = r.line + 1; l <= r.blank_through; ++l) edits[l] = "#";
    expect_contains(error_of(ref_case(edits)), {fmt::format("ref.yaml:{}:", r.line), r.what, "at key '" + r.key + "'", r.allowed});
  }
}

TEST(CaseErrors, OutOfRange) {
  struct Row {
    int line;
    std::string text, key, allowed;
  };
  const std::vector<Row> rows = {
      {2, "domain: {cylinder_radius: -0.02}", "domain.cylinder_radius", "must be a number > 0"},
      {2, "domain: {z_min: 0.001, z_max: 0.001}", "domain.z_max", "z_max must be > z_min"},
      {2, "domain: {z_max: 1.0e-4}", "domain.z_max", "z_max - z_min must be >= 2 particles.radius"},
      {4, "  particle: {density: 0, youngs_modulus: 3.0e9, poisson_ratio: 0.37}", "materials.particle.density", "> 0"},
      {4, "  particle: {density: 1100, youngs_modulus: -3.0e9, poisson_ratio: 0.37}", "materials.particle.youngs_modulus", "> 0"},
      {5, "  wall: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.5}", "materials.wall.poisson_ratio", "in (-1, 0.5)"},
      {5, "  wall: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: -1}", "materials.wall.poisson_ratio", "in (-1, 0.5)"},
      {7, "  - {pair: particle-particle, restitution: 0, friction: 0.3}", "interactions.particle-particle.restitution", "in (0, 1]"},
      {8, "  - {pair: particle-wall, restitution: 1.01, friction: 0.3}", "interactions.particle-wall.restitution", "in (0, 1]"},
      {8, "  - {pair: particle-wall, restitution: 0.9, friction: -0.3}", "interactions.particle-wall.friction", ">= 0"},
      {8, "  - {pair: particle-wall, restitution: 0.9, friction: 0.3, rolling_friction: -1}",
       "interactions.particle-wall.rolling_friction", ">= 0"},
      {7, "  - {pair: particle-particle, restitution: 0.9, friction: 0.3, cohesion_energy_density: -1}",
       "interactions.particle-particle.cohesion_energy_density", ">= 0"},
      {11, "  count: 0", "particles.count", "must be an integer >= 1"},
      {12, "  radius: 0", "particles.radius", "> 0"},
      {12, "  radius: 0.02", "particles.radius", "must be < domain.cylinder_radius"},
      {14, "  insertion: {type: random_cylinder, radius: 0.02}", "particles.insertion.radius",
       "need particles.insertion.radius + particles.radius <= domain.cylinder_radius"},
      {14, "  insertion: {radius: -0.005}", "particles.insertion.radius", "> 0"},
      {14, "  insertion: {seed: -1}", "particles.insertion.seed", "integer >= 0"},
      {14, "  insertion: {max_attempts_per_particle: 0}", "particles.insertion.max_attempts_per_particle", "integer >= 1"},
      {15, "body_force: {cutoff_radius: 0.02}", "body_force.cutoff_radius", "must be > 0 and < domain.cylinder_radius"},
      {15, "body_force: {cutoff_radius: 0}", "body_force.cutoff_radius", "> 0"},
      {15, "body_force: {omega: -1}", "body_force.omega", ">= 0"},
      {16, "time: {dt: 0, end_tstar: 100}", "time.dt", "> 0"},
      {16, "time: {dt: 1.0e-8, end_tstar: -1}", "time.end_tstar", ">= 0"},
      {16, "time: {dt: 1.0e-8, end_tstar: 1.0e12}", "time.end_tstar", "at most 1e15 steps"},
      {17, "output: {energy_every: 0}", "output.energy_every", "integer >= 1"},
      {17, "output: {frame_every_tstar: -1}", "output.frame_every_tstar", ">= 0"},
      {17, "output: {checkpoint_every_tstar: -1}", "output.checkpoint_every_tstar", ">= 0"},
      {18, "neighbor: {skin: 0}", "neighbor.skin", "> 0"},
      {18, "neighbor: {sort_every: -1}", "neighbor.sort_every", "integer >= 0"},
      {19, "guards: {max_overlap_fraction: 1}", "guards.max_overlap_fraction", "in (0, 1)"},
      {19, "guards: {max_overlap_fraction: 0}", "guards.max_overlap_fraction", "in (0, 1)"},
  };
  for (const auto& r : rows) {
    SCOPED_TRACE(r.text);
    expect_contains(error_of(ref_case({{r.line, r.text}})),
                    {fmt::format("ref.yaml:{}:", r.line), "at key '" + r.key + "'", r.allowed});
  }
}

TEST(CaseErrors, UnknownModelAndEnumNamesListTheValidOnes) {
  struct Row {
    int line;
    std::string text, key, allowed;
  };
  const std::vector<Row> rows = {
      {9, "models: {rolling: cdtt}", "models.rolling", "did you mean 'cdt'? valid: none, cdt, epsd2, cdt_noreverse"},
      {9, "models: {normal: hooke}", "models.normal", "valid: hertz"},
      {9, "models: {tangential: none}", "models.tangential", "valid: history"},
      {9, "models: {cohesion: jkr}", "models.cohesion", "valid: none, sjkr, paper_eq9"},
      {2, "domain: {z_boundary: open}", "domain.z_boundary", "valid: periodic, walls"},
      {14, "  insertion: {type: grid}", "particles.insertion.type", "valid: random_cylinder, lattice, file"},
      {15, "body_force: {type: vortex}", "body_force.type", "valid: swirl, none"},
  };
  for (const auto& r : rows) {
    SCOPED_TRACE(r.text);
    expect_contains(error_of(ref_case({{r.line, r.text}})),
                    {fmt::format("ref.yaml:{}:", r.line), "unknown value", "at key '" + r.key + "'", r.allowed});
  }
}

TEST(CaseErrors, MaterialsAndPairs) {
  expect_contains(error_of(ref_case({{13, "  material: glass"}})),
                  {"ref.yaml:13:13: 'glass' is not a defined material at key 'particles.material'; materials: particle, wall"});
  expect_contains(error_of(ref_case({{20, "wall_material: steel"}})),
                  {"ref.yaml:20:16:", "'steel' is not a defined material at key 'wall_material'"});
  expect_contains(error_of(ref_case({{4, "  part-icle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}"}})),
                  {"ref.yaml:4:3: invalid material name 'part-icle' at key 'materials.part-icle'", "no '-'"});
  expect_contains(error_of(ref_case({{5, "  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}"}})),
                  {"ref.yaml:5:3: material 'particle' repeated at key 'materials.particle'"});
  expect_contains(error_of(ref_case({{3, "#"}, {4, "#"}, {5, "#"}, {6, "#"}, {7, "#"}, {8, "#"}})),
                  {"ref.yaml:1:1: missing required key at key 'materials'"});
  expect_contains(error_of(ref_case({{4, "  particle: {density: 1100, poisson_ratio: 0.37}"}})),
                  {"ref.yaml:4:13: missing required key at key 'materials.particle.youngs_modulus'", "Pa"});
  expect_contains(error_of(ref_case({{12, "#"}})), {"ref.yaml:11:3: missing required key at key 'particles.radius'", "> 0"});
  // the pairs in use must all appear
  expect_contains(error_of(ref_case({{8, "#"}})),
                  {"ref.yaml:7:3: missing pair particle-wall at key 'interactions'",
                   "every pair of materials in use must appear exactly once: particle-particle", "particle-wall"});
  // symmetric table: wall-particle repeats particle-wall
  expect_contains(error_of(ref_case({{8, kRef[7] + "\n  - {pair: wall-particle, restitution: 0.5, friction: 0.3}"}})),
                  {"ref.yaml:9:12: pair 'wall-particle' repeated (first at ref.yaml:8:12)", "at key 'interactions.wall-particle.pair'",
                   "B-A is the same pair as A-B"});
  expect_contains(error_of(ref_case({{8, "  - {pair: particle-steel, restitution: 0.9, friction: 0.3}"}})),
                  {"ref.yaml:8:12: pair 'particle-steel' names the undefined material 'steel'", "materials: particle, wall"});
  expect_contains(error_of(ref_case({{8, "  - {pair: particlewall, restitution: 0.9, friction: 0.3}"}})),
                  {"ref.yaml:8:12: pair 'particlewall' is not of the form A-B", "e.g. particle-wall"});
  expect_contains(error_of(ref_case({{8, "  - {restitution: 0.9, friction: 0.3}"}})),
                  {"ref.yaml:8:5: missing required key at key 'interactions[1].pair'"});
  expect_contains(error_of(ref_case({{8, "  - {pair: particle-wall, friction: 0.3}"}})),
                  {"ref.yaml:8:5: missing required key at key 'interactions.particle-wall.restitution'", "in (0, 1]"});
  // extra pairs of defined materials are allowed
  EXPECT_NO_THROW(parse_case(ref_case({{8, kRef[7] + "\n  - {pair: wall-wall, restitution: 0.5, friction: 0.3}"}}), "ref.yaml"));
}

TEST(CaseErrors, EndOfTheRun) {
  expect_contains(error_of(ref_case({{16, "time: {dt: 1.0e-8}"}})),
                  {"ref.yaml:16:7: no end of the run given at key 'time'", "exactly one of time.end_tstar (t*), time.end_time (s), time.steps"});
  expect_contains(error_of(ref_case({{16, "#"}})), {"ref.yaml:1:1: no end of the run given at key 'time'"});
  expect_contains(error_of(ref_case({{16, "time: {dt: 1.0e-8, end_tstar: 100, steps: 10}"}})),
                  {"ref.yaml:16:43: both end_tstar and steps given at key 'time.steps'", "exactly one of"});
  expect_contains(error_of(ref_case({{16, "time: {steps: 10.5}"}})), {"expected an integer", "time.steps"});
  // t* is defined by the body force
  expect_contains(error_of(ref_case({{15, "body_force: {type: none}"}})),
                  {"ref.yaml:16:31: end_tstar needs t*", "body_force.type is none", "at key 'time.end_tstar'",
                   "use time.end_time (s) or time.steps"});
  expect_contains(error_of(ref_case({{15, "body_force: {omega: 0}"}})), {"ref.yaml:16:31:", "body_force.omega is 0"});
  expect_contains(error_of(ref_case({{15, "body_force: {type: none}"}, {16, "time: {steps: 10}"}})),
                  {"ref.yaml:17:", "frame_every_tstar needs t*", "at key 'output.frame_every_tstar'", "use 0"});
  const Case c = parse_case(ref_case({{15, "body_force: {type: none}"}, {16, "time: {steps: 10}"}, {17, "#"}}), "ref.yaml");
  EXPECT_EQ(c.output.frame_every_tstar, 0.0);  // the default without t*
  EXPECT_EQ(c.output.checkpoint_every_tstar, 0.0);
}

// time.t_star: the t* of a case without a turning swirl (a coupled case), refused beside the swirl's
TEST(CaseErrors, TimeScaleOfACaseWithoutTheSwirl) {
  expect_contains(error_of(ref_case({{16, "time: {dt: 1.0e-8, end_tstar: 100, t_star: 2.0e-4}"}})),
                  {"ref.yaml:16:44:", "the swirl defines t* = sqrt(l*/a*) = 0.000199984 s", "at key 'time.t_star'",
                   "remove time.t_star"});
  expect_contains(error_of(ref_case({{15, "body_force: {type: none}"}, {16, "time: {dt: 1.0e-8, end_tstar: 100, t_star: 0}"}})),
                  {"at key 'time.t_star'", "> 0"});
  // with it, the ends and the outputs in t* are allowed: t* is the one given, the steps follow from it
  const Case c = parse_case(ref_case({{15, "body_force: {type: none}"}, {16, "time: {dt: 1.0e-8, end_tstar: 150, t_star: 2.0e-4}"}}),
                            "ref.yaml");
  ASSERT_TRUE(c.time.t_star.has_value());
  const slagdem::Derived d = slagdem::derive(c);
  EXPECT_EQ(d.t_star, 2.0e-4);
  EXPECT_EQ(d.a_star, 0.0);
  EXPECT_EQ(d.total_steps, 3000000);  // 150 x 2e-4 s / 1e-8 s
  EXPECT_GT(c.output.frame_every_tstar, 0.0);
  expect_round_trip(c);
}

TEST(CaseErrors, FileInsertion) {
  expect_contains(error_of(ref_case({{14, "  insertion: {type: file}"}})),
                  {"ref.yaml:14:14: missing required key at key 'particles.insertion.path'", "particle CSV"});
  expect_contains(error_of(ref_case({{14, "  insertion: {type: file, path: nowhere.csv}"}})),
                  {"ref.yaml:14:33: particle file", "nowhere.csv' not found at key 'particles.insertion.path'",
                   "relative to the case file's folder"});
}

TEST(CaseErrors, ReadCaseNamesTheFile) {
  const std::string dir = SLAGDEM_TEST_DATA "/bad_cases/";
  struct Row {
    std::string file, where, what;
  };
  const std::vector<Row> rows = {
      {"syntax_error.yaml", ":5:", "YAML syntax error"},
      {"unknown_key.yaml", ":7:31:", "unknown key 'restitutoin' in interactions[1] (pair particle-wall); did you mean 'restitution'?"},
      {"missing_pair.yaml", ":6:3:", "missing pair particle-wall at key 'interactions'"},
      {"bad_type.yaml", ":8:20:", "expected an integer, got 'many' at key 'particles.count'"},
      {"end_tstar_without_body_force.yaml", ":10:31:", "end_tstar needs t*"},
  };
  for (const auto& r : rows) {
    SCOPED_TRACE(r.file);
    try {
      slagdem::io::read_case(dir + r.file);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      expect_contains(e.what(), {dir + r.file + r.where, r.what});
    }
  }
  EXPECT_THROW(slagdem::io::read_case(dir + "no_such_case.yaml"), InputError);
  EXPECT_THROW(slagdem::io::read_case(dir), InputError);  // a folder
}

// ---------------------------------------------------------------- --set overrides

TEST(CaseOverrides, NestedKeysAndPairEntries) {
  const Case c = parse_case(ref_case(), "ref.yaml",
                            {"time.end_tstar=3", "particles.insertion.seed=4", "interactions.particle-wall.restitution=0.5",
                             "interactions.wall-particle.rolling_friction=5e3",  // either order names the pair
                             "materials.wall.youngs_modulus=1e9", "domain.z_boundary=walls", "models.rolling=epsd2",
                             "name=renamed", "time.dt=2e-8", "time.dt=3e-8"});  // the last one wins
  EXPECT_EQ(*c.time.end_tstar, 3.0);
  EXPECT_EQ(c.particles.insertion.seed, 4u);
  EXPECT_EQ(c.interactions[1].restitution, 0.5);
  EXPECT_EQ(c.interactions[1].rolling_friction, 5e3);
  EXPECT_EQ(c.interactions[0].restitution, 0.9);
  EXPECT_EQ(c.materials[1].youngs_modulus, 1e9);
  EXPECT_EQ(c.domain.z_boundary, slagdem::ZBoundary::walls);
  EXPECT_EQ(c.models.rolling, "epsd2");
  EXPECT_EQ(c.name, "renamed");
  EXPECT_EQ(c.time.dt, 3e-8);
}

TEST(CaseOverrides, EndsReplaceEachOtherAndSectionsMayBeCreatedOrReplaced) {
  const Case steps = parse_case(ref_case(), "ref.yaml", {"time.steps=100"});
  EXPECT_EQ(steps.time.steps, 100);
  EXPECT_FALSE(steps.time.end_tstar);
  const Case none = parse_case(ref_case({{18, "#"}}), "ref.yaml",
                               {"body_force={type: none}", "time.end_time=1e-3", "output.frame_every_tstar=0",
                                "output.checkpoint_every_tstar=0", "neighbor.sort_every=0"});
  EXPECT_EQ(none.body_force.type, slagdem::BodyForceType::none);
  EXPECT_EQ(none.time.end_time, 1e-3);
  EXPECT_EQ(none.neighbor.sort_every, 0);
  EXPECT_EQ(none.neighbor.skin, 5.0e-5);
}

TEST(CaseOverrides, BadOverridesSayWhatIsAllowed) {
  expect_contains(error_of(ref_case(), {"time.end_tstar"}), {"--set time.end_tstar: no '='", "path.to.key=value"});
  expect_contains(error_of(ref_case(), {"name="}), {"--set name=: no value after '='"});
  expect_contains(error_of(ref_case(), {"time..dt=1"}), {"--set time..dt=1: the key path is empty or has an empty part"});
  expect_contains(error_of(ref_case(), {"time.end_tsar=3"}),
                  {"--set time.end_tsar=3: unknown key 'end_tsar' in 'time'; did you mean 'end_tstar'?",
                   "valid keys: dt, end_tstar, end_time, steps"});
  expect_contains(error_of(ref_case(), {"domian.z_max=2"}),
                  {"--set domian.z_max=2: unknown key 'domian' at the top level; did you mean 'domain'?"});
  expect_contains(error_of(ref_case(), {"interactions.wall-particle.restitutoin=0.5"}),
                  {"--set interactions.wall-particle.restitutoin=0.5: unknown key 'restitutoin' in interactions[1] "
                   "(pair particle-wall); did you mean 'restitution'?"});
  expect_contains(error_of(ref_case(), {"particles.count=many"}),
                  {"--set particles.count=many: expected an integer, got 'many' at key 'particles.count'; must be an integer >= 1"});
  expect_contains(error_of(ref_case(), {"interactions.particle-wall.restitution=2"}),
                  {"--set interactions.particle-wall.restitution=2: value 2 is out of range at key "
                   "'interactions.particle-wall.restitution'; must be a number in (0, 1]"});
  expect_contains(error_of(ref_case(), {"interactions.particle-glass.friction=1"}),
                  {"--set interactions.particle-glass.friction=1: no interaction entry with pair 'particle-glass'; "
                   "pairs in the case: particle-particle, particle-wall"});
  expect_contains(error_of(ref_case(), {"interactions.particle-wall=1"}), {"--set interactions.particle-wall=1: set one key of an entry"});
  expect_contains(error_of(ref_case(), {"name.x=1"}), {"--set name.x=1: 'name' is a value, not a section of keys"});
  expect_contains(error_of(ref_case(), {"models.rolling=[cdt"}), {"--set models.rolling=[cdt: the value '[cdt' is not valid YAML"});
  expect_contains(error_of(ref_case(), {"interactions.particle-wall.pair=particle-particle"}),
                  {"--set interactions.particle-wall.pair=particle-particle: pair 'particle-particle' repeated"});
  expect_contains(error_of(ref_case(), {"body_force.type=none"}), {"ref.yaml:16:31: end_tstar needs t*"});
}

// ---------------------------------------------------------------- derived numbers

TEST(CaseDerive, ReferenceSetup) {
  const Case c = parse_case(ref_case(), "ref.yaml");
  const slagdem::Derived d = slagdem::derive(c);
  EXPECT_DOUBLE_EQ(d.l_star, 1.0e-4);
  EXPECT_NEAR(d.a_star, 3.29 * 200.0 * 200.0 * 0.019, 1e-9);
  EXPECT_NEAR(d.t_star, 2.0e-4, 0.005 * 2.0e-4);  // the study's Section 3: t* = 2e-4 s with a = 2.29
  const double G = 3.0e9 / (2.0 * 1.37);
  const double rayleigh = std::numbers::pi * 1.0e-4 * std::sqrt(1100.0 / G) / (0.1631 * 0.37 + 0.8766);
  EXPECT_NEAR(d.rayleigh_time, rayleigh, 1e-12 * rayleigh);
  EXPECT_NEAR(d.rayleigh_time, 3.361e-7, 0.001 * 3.361e-7);
  EXPECT_NEAR(d.dt_over_rayleigh, 1.0e-8 / rayleigh, 1e-12);
  EXPECT_NEAR(d.particles_per_m3, 6050.0 / (std::numbers::pi * 0.02 * 0.02 * 0.001), 1.0);
  EXPECT_EQ(d.total_steps, std::llround(100.0 * d.t_star / 1.0e-8));
}

// The Hertz contact time of Hertz theory, t_c = 2.87 (m*^2/(R* Y*^2 v))^(1/5), for the reference material
// against the wall at 1 m/s is 1.688 us; the "about 1.85 us" quoted beside it does not follow from that
// formula. The check below integrates the elastic Hertz impact m d'' = -4/3 Y* sqrt(R) d^1.5 directly.
TEST(CaseDerive, HertzContactTimeMatchesTheElasticImpact) {
  const Case c = parse_case(ref_case(), "ref.yaml");
  const double tc = slagdem::derive(c).hertz_contact_time_wall_1ms;
  const double R = 1.0e-4, m = 1100.0 * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double y_star = 3.0e9 / (2.0 * (1.0 - 0.37 * 0.37));
  double x = 0.0, v = 1.0, t = 0.0;
  const double h = 1.0e-12;
  do {  // velocity Verlet until the sphere leaves the wall
    v -= 0.5 * h * 4.0 / 3.0 * y_star * std::sqrt(R) * std::pow(std::max(x, 0.0), 1.5) / m;
    x += h * v;
    v -= 0.5 * h * 4.0 / 3.0 * y_star * std::sqrt(R) * std::pow(std::max(x, 0.0), 1.5) / m;
    t += h;
  } while (x > 0.0);
  EXPECT_NEAR(tc, t, 0.005 * t);
  EXPECT_NEAR(tc, 1.688e-6, 0.002e-6);
}

TEST(CaseDerive, OtherEnds) {
  const auto steps_of = [](const std::map<int, std::string>& edits) {
    return slagdem::derive(parse_case(ref_case(edits), "ref.yaml")).total_steps;
  };
  EXPECT_EQ(steps_of({{16, "time: {dt: 1.0e-8, end_time: 1.0e-3}"}}), 100000);
  EXPECT_EQ(steps_of({{16, "time: {dt: 3.0e-8, end_time: 1.0e-7}"}}), 3);  // rounded to nearest
  EXPECT_EQ(steps_of({{16, "time: {steps: 777}"}}), 777);
  const slagdem::Derived none = slagdem::derive(parse_case(
      ref_case({{15, "body_force: {type: none}"}, {16, "time: {steps: 10}"}, {17, "#"}}), "ref.yaml"));
  EXPECT_EQ(none.a_star, 0.0);
  EXPECT_EQ(none.t_star, 0.0);
  EXPECT_EQ(none.total_steps, 10);
}
