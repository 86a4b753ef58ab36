// Gas volume fraction alpha on the cells from the particles.
//
// "centre":  a particle's whole volume goes to the cell that holds its centre.
// "divided": the sphere is cut into 29 parts of equal volume V_p/29, each represented by one point
//   (slagdem's own split, in the spirit of CFDEMcoupling's 29-point "divided" model):
//   - the centre, for the inner ball r < R (1/29)^(1/3);
//   - 14 points at r = R (8/29)^(1/3) (the volume median of the shell R (1/29)^(1/3) < r < R (15/29)^(1/3)),
//   - 14 points at r = R (22/29)^(1/3) (the volume median of the shell R (15/29)^(1/3) < r < R),
//   the 14 directions being the 6 axes and the 8 cube diagonals. Each point's share goes to the cell
//   that holds the point. A point outside the mesh (beyond the cylinder wall, or outside a bounded
//   box) gives its share to the cell of the particle's centre, so nothing is lost: the shares of
//   every particle sum to its volume (the centre carries V_p - 28 V_p/29, exactly the rest).
// Both models: solid volume s_c = sum of the shares in cell c, alpha_c = 1 - s_c / V_c, hence
// sum_c (1 - alpha_c) V_c = sum_p V_p up to round-off. A particle whose centre is outside the mesh is
// an error (std::runtime_error naming it). alpha is not clipped: a cell that is over-full has
// alpha <= 0 and is reported in min_alpha (the coupling loop refuses to go on with it).
// On a mesh divided among processes (CellMesh::processes()): each process passes its particles,
// the points are looked up across the parts, and alpha, solid_volume, min_alpha and
// reassigned_points are those of all particles (the same on every process); particle_cell is of this
// process's particles. Collective.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "slagdem/coupling/choices.hpp"
#include "slagdem/coupling/mesh.hpp"
#include "slagdem/coupling/types.hpp"

namespace slagdem::coupling {

enum class VoidFractionModel { Centre, Divided };

// The registry of the void fraction models' names (choices.hpp).
inline constexpr NamedChoice<VoidFractionModel> kVoidFractionModels[] = {
    {VoidFractionModel::Centre, "centre"},
    {VoidFractionModel::Divided, "divided"},
};

VoidFractionModel parse_void_fraction_model(const std::string& name);  // a name of kVoidFractionModels
const char* to_string(VoidFractionModel m);

// The 29 points of "divided" for a unit sphere at the origin (index 0 is the centre).
const std::vector<Vec3>& divided_unit_points();

struct VoidFraction {
  std::vector<double> alpha;         // per cell
  std::vector<double> solid_volume;  // per cell [m^3]
  std::vector<CellId> particle_cell; // per particle: the cell of its centre
  double min_alpha = 1.0;
  CellId min_alpha_cell = kNoCell;
  std::size_t reassigned_points = 0; // "divided" points outside the mesh given to the centre's cell
};

// hints (may be null): per particle a cell at or near its centre (the last interval's), which makes
// the lookups of a mesh like the fvMesh's several times faster.
void compute_void_fraction(const CellMesh& mesh, VoidFractionModel model, const ParticleArrays& p,
                           VoidFraction& out, const CellId* hints = nullptr);

}  // namespace slagdem::coupling
