// Initial particles: random sequential insertion in a cylinder, an ordered lattice in it, or a particle CSV file.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "slagdem/case.hpp"
#include "slagdem/errors.hpp"
#include "slagdem/particles.hpp"

namespace slagdem {

// Exactly c.particles.count non-overlapping spheres at rest, centres uniform in the cylinder of
// radius R_ins - R about the axis (spheres wholly inside R_ins) and in the case's z range
// (wholly inside it when z has walls; across the periodic boundary otherwise), reproducible
// from c.particles.insertion.seed. Ids are 1..n.
Particles insert_random_cylinder(const Case& c);

// An ordered start: exactly c.particles.count spheres at rest on nz layers of a triangular lattice
// (in-plane spacing s, layer spacing h, adjacent layers shifted by a third of the cell as in a close
// packing), filling the same region as insert_random_cylinder evenly: h near 0.9 (2R), between
// sqrt(2/3) (2R) and 2R, so that spheres of adjacent layers can meet once they move (not a stack of
// independent planes); s the largest spacing at which every layer holds its share within R_ins - R,
// and of each layer's sites the nearest to the axis taken. The seed rotates the lattice about the
// axis and shifts it in its plane. No two spheres overlap (an InsertionError when the count does not
// fit at s = 2R). Ids are 1..n, layer by layer.
Particles insert_lattice_cylinder(const Case& c);

}  // namespace slagdem
