// Case-file reader: YAML -> validated slagdem::Case, `--set` overrides, resolved-YAML writer.
//
// Every key of a case file, its unit, default and allowed values: the key table (case_keys.hpp,
// case_keys.cpp), printed by `slagdem keys` (docs/case-keys.md). The reader reads the keys in the
// table's order, each by its row's rule, then checks the rules across keys (z_max > z_min, the
// particle file, the geometry, the pairs in use, the swirl inside the cylinder, exactly one end of
// the run and t*, the output intervals). "required" keys have no default.
// All values are SI. Numbers must be finite (no .nan/.inf) and plain (a quoted "1100" is a string).
// Integers may be written as 6050, 1e6 or 6050.0, but not 6050.5.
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
