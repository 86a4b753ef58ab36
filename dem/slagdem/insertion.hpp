// Initial particles: random sequential insertion in a cylinder, or a particle CSV file.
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

}  // namespace slagdem
