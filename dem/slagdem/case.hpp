// A slagdem case: everything a run needs, with every default filled in.
// The YAML keys map onto these fields by the key table (io/case_keys.cpp); the initialisers are the defaults.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace slagdem {

enum class ZBoundary { periodic, walls };

// The domain as the case file gives it (section `domain:`); the kernels see it as a Geometry
// (neighbor.hpp), made from it by Geometry::of.
struct DomainSpec {
  double cylinder_radius = 0.02;  // m, the wall is the inside of this cylinder (axis z)
  double z_min = 0.0;             // m
  double z_max = 0.001;           // m
  ZBoundary z_boundary = ZBoundary::periodic;
};

struct Material {
  std::string name;
  double density = 1100.0;         // kg/m^3
  double youngs_modulus = 3.0e9;   // Pa
  double poisson_ratio = 0.37;     // -
};

// Coefficients of one (symmetric) pair of materials.
struct Interaction {
  std::string material_a, material_b;   // "particle-wall" -> a = particle, b = wall
  double restitution = 0.9;             // epsilon, in (0, 1]
  double friction = 0.3;                // mu >= 0
  double rolling_friction = 0.0;        // mu_r >= 0
  double cohesion_energy_density = 0.0; // c [J/m^3 = N/m^2] >= 0
};

// Model names as they appear in the case file; validated against the registry
// (slagdem/contact/registry.hpp).
struct Models {
  std::string normal = "hertz";
  std::string tangential = "history";
  std::string rolling = "cdt";
  std::string cohesion = "sjkr";
};

enum class InsertionType { random_cylinder, lattice, file };

struct Insertion {
  InsertionType type = InsertionType::random_cylinder;
  double radius = 0.005;       // m, random_cylinder and lattice: insertion cylinder radius R_ins
  std::uint64_t seed = 1;      // random_cylinder; lattice: its rotation and offset
  std::string path;            // file: particle CSV, resolved relative to the case file
  int max_attempts_per_particle = 1000000;  // random_cylinder: tries before giving up on one sphere
};

struct ParticlesSpec {
  std::int64_t count = 6050;
  double radius = 1.0e-4;      // m
  std::string material = "particle";
  Insertion insertion;
};

enum class BodyForceType { none, swirl };

struct BodyForce {
  BodyForceType type = BodyForceType::swirl;
  double omega = 200.0;              // rad/s
  double tangential_ratio = 2.29;    // a
  double cutoff_radius = 0.019;      // m, r'
};

struct TimeSpec {
  double dt = 1.0e-8;                 // s
  // exactly one of these ends the run (the reader enforces it)
  std::optional<double> end_tstar;    // in units of t*
  std::optional<double> end_time;     // s
  std::optional<std::int64_t> steps;  // steps
  // t* of a case without a turning swirl (a coupled case: the t* of the body-force case beside it)
  std::optional<double> t_star;       // s
};

struct Output {
  std::int64_t energy_every = 1000;       // steps between energy.csv rows
  double frame_every_tstar = 10.0;        // t* between VTK frames (0 = none but the last)
  double checkpoint_every_tstar = 10.0;   // t* between checkpoints (0 = only at the end)
};

struct Neighbor {
  double skin = 5.0e-5;  // m, Verlet skin (LIGGGHTS decks use `neighbor 0.00005 bin`)
  int sort_every = 20;   // re-sort particles by cell every this many list rebuilds (0 = never)
};

struct Guards {
  double max_overlap_fraction = 0.5;  // stop when an overlap exceeds this fraction of R
};

struct Case {
  std::string name = "case";
  DomainSpec domain;
  std::vector<Material> materials;        // in file order; index = material id
  std::vector<Interaction> interactions;  // in file order
  Models models;
  ParticlesSpec particles;
  std::string wall_material = "wall";
  BodyForce body_force;
  TimeSpec time;
  Output output;
  Neighbor neighbor;
  Guards guards;

  // where the case came from (for messages and relative paths); not a key
  std::string source_path;
  // where each key given in the case was written: "<file>:<line>:<column>" or "--set <text>" (for
  // messages about a key found wrong after reading, e.g. by the insertion); not a key
  std::map<std::string, std::string, std::less<>> positions;

  // The position of `key` (dotted path), else of its section, else the case file.
  std::string where(std::string key) const {
    for (;;) {
      if (const auto it = positions.find(key); it != positions.end()) return it->second;
      const auto dot = key.rfind('.');
      if (dot == std::string::npos) return source_path;
      key.resize(dot);
    }
  }

  int material_index(const std::string& name) const {
    for (std::size_t i = 0; i < materials.size(); ++i)
      if (materials[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

// Derived numbers of a case (printed by `slagdem check`, used by the run).
struct Derived {
  double l_star = 0.0;            // m, R_p
  double a_star = 0.0;            // m/s^2, (1 + a) omega^2 r'
  double t_star = 0.0;            // s, sqrt(l*/a*)
  double rayleigh_time = 0.0;     // s, pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
  double dt_over_rayleigh = 0.0;  // -
  double hertz_contact_time_wall_1ms = 0.0;  // s, particle-wall at 1 m/s, elastic
  double particles_per_m3 = 0.0;  // in the domain volume
  std::int64_t total_steps = 0;   // steps the run takes to its end
};

Derived derive(const Case& c);

}  // namespace slagdem
