// Case-file reader: YAML -> validated slagdem::Case, `--set` overrides, resolved-YAML writer.
//
// Every key of a case file (README: Case files, Outputs), its unit and its default. "required" keys have no default.
// All values are SI. Numbers must be finite (no .nan/.inf) and plain (a quoted "1100" is a string).
// Integers may be written as 6050, 1e6 or 6050.0, but not 6050.5.
//
//   name                              string            "case"             non-empty
//   domain.cylinder_radius            m                 0.02               > 0
//   domain.z_min                      m                 0.0
//   domain.z_max                      m                 0.001              > z_min, z_max - z_min >= 2 R_p
//   domain.z_boundary                 periodic | walls  periodic
//   materials.<name>.density          kg/m^3            required           > 0
//   materials.<name>.youngs_modulus   Pa                required           > 0
//   materials.<name>.poisson_ratio    -                 required           in (-1, 0.5)
//       <name>: letters, digits, '_' only ('-' separates the names of a pair); file order = material id;
//       at least one material.
//   interactions[]                    list              required           one entry per pair
//   interactions[].pair               "A-B"             required           A, B defined materials; symmetric
//   interactions[].restitution        -                 required           in (0, 1]
//   interactions[].friction           -                 required           >= 0
//   interactions[].rolling_friction   -                 0 (off)            >= 0
//   interactions[].cohesion_energy_density  J/m^3       0 (off)            >= 0
//       "B-A" is the same pair as "A-B" (a repeat is an error). Required pairs: particle material with
//       itself and with wall_material. Extra pairs of defined materials are allowed.
//   models.normal                     name              hertz              contact/registry.hpp
//   models.tangential                 name              history            contact/registry.hpp
//   models.rolling                    name              cdt                contact/registry.hpp
//   models.cohesion                   name              sjkr               contact/registry.hpp
//   particles.count                   -                 6050               integer >= 1; for insertion
//       type file it may be omitted: then Case::particles.count = -1 and the file decides
//   particles.radius                  m                 required           > 0, < cylinder_radius
//   particles.material                material name     particle           a defined material
//   particles.insertion.type          random_cylinder | file   random_cylinder
//   particles.insertion.radius        m                 0.005              > 0; random_cylinder:
//                                                                          radius + R_p <= cylinder_radius
//   particles.insertion.seed          -                 1                  integer >= 0
//   particles.insertion.max_attempts_per_particle  -    1000000            integer >= 1
//   particles.insertion.path          path              "" (required for type file; the file must exist)
//       relative to the case file's folder; stored as an absolute, normalised path
//   wall_material                     material name     wall               a defined material
//   body_force.type                   swirl | none      swirl
//   body_force.omega                  rad/s             200                >= 0
//   body_force.tangential_ratio       -                 2.29               >= 0 (a of the study's Section 3)
//   body_force.cutoff_radius          m                 0.019              > 0; swirl: < cylinder_radius
//       (the swirl parameters are kept, and type-checked, also with type none)
//   time.dt                           s                 1e-8               > 0
//   time.end_tstar | time.end_time | time.steps   t* | s | -   required: exactly one, >= 0
//       (0 = write the initial state only). end_tstar needs t* > 0, i.e. a swirl body force with
//       omega > 0. An override of one of the three removes the other two.
//   output.energy_every               steps             1000               integer >= 1
//   output.frame_every_tstar          t*                10 (0 without t*)  >= 0; > 0 needs t* > 0
//   output.checkpoint_every_tstar     t*                10 (0 without t*)  >= 0; > 0 needs t* > 0
//   neighbor.skin                     m                 5e-5               > 0
//   neighbor.sort_every               rebuilds          20                 integer >= 0 (0 = never)
//   guards.max_overlap_fraction       -                 0.5                in (0, 1)
//
// A missing section is an empty section (all defaults). Unknown keys are errors at every level.
//
// Overrides: "path.to.key=value", e.g. "time.end_tstar=3", "particles.insertion.seed=4",
// "materials.wall.youngs_modulus=1e9"; interaction entries are addressed by their pair name, in
// either order: "interactions.particle-wall.restitution=0.5". The value is YAML ("{type: none}"
// replaces a whole section). Overrides may add keys; the result is validated like the file.
//
// Messages: "<file>:<line>:<column>: <what is wrong> at key '<dotted.path>'; <what is allowed>",
// with "--set <text>" instead of the file position for a value that came from an override.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/errors.hpp"

namespace slagdem::io {

// Thrown for any invalid input (slagdem/errors.hpp). what() is the full message.
using slagdem::InputError;

// Read the case file at `path`, apply `overrides`, validate every key, fill defaults.
// case.source_path = path. Reads only (the particle file's existence is checked); writes nothing.
Case read_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from YAML text; `source_name` is used in messages, as source_path, and its folder
// resolves relative particle-file paths.
Case parse_case(const std::string& yaml_text, const std::string& source_name,
                const std::vector<std::string>& overrides = {});

// Random insertion: refuses more particles than the densest packing holds in the insertion
// cylinder (InputError at particles.count). Run by `slagdem run` and `check`, not by the reader (a
// case may be read for its keys alone).
void check_insertion_capacity(const Case& c);

// The resolved case with every default written out; parse_case of it gives back an identical
// Case (source_path aside, which is not a key).
std::string write_case_yaml(const Case& c);

}  // namespace slagdem::io
