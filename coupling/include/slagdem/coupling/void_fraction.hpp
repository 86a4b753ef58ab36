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
// Both models: solid volume s_c = sum of the shares in cell c (then smoothed, see KernelSmoothing,
// when the coupling asks for it), alpha_c = 1 - s_c / V_c, hence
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

// Kernel smoothing of the solid volume: the void fraction without the mesh's imprint on lengths up
// to sigma (cells coarser than the particles put a clump's edge on the cells' faces). Cell j's solid
// volume S_j is spread over the cells i whose centres lie within 3 sigma of its centre or of one of
// its periodic images (CellMesh::periodic_translations):
//   S~_i = sum_j w_ij S_j,   w_ij = V_i G_ij / sum_k V_k G_kj,
//   G_ij = sum over the images T of exp(-|x_i - x_j - T|^2 / (2 sigma^2)),
// so each cell's solid goes to its neighbours in proportion to their volume times the Gaussian
// weight: none is lost (sum_i w_ij = 1, the total solid volume is kept up to round-off), none becomes
// negative, and away from the boundaries a uniform solid fraction on a uniform mesh stays uniform.
// A point solid volume S in cell j becomes the solid fraction S~_i / V_i = S G_ij / sum_k V_k G_kj:
// a Gaussian of the distance between the centres, as a Gaussian filter of width sigma gives it.
// The weights are built once (every cell's neighbours within 3 sigma, found through buckets of the
// cell centres) and kept: about (number of cells) x (cells within 3 sigma of one) entries of 12 bytes.
// On several processes every process builds and applies the same weights to the whole mesh's solid
// volume (the arrays of VoidFraction are those of the whole mesh), so no further communication.
class KernelSmoothing {
 public:
  // sigma [m] > 0; std::invalid_argument otherwise.
  KernelSmoothing(const CellMesh& mesh, double sigma);
  // solid_volume (n_cells entries) -> its smoothed values.
  void apply(std::vector<double>& solid_volume) const;
  // Column j of w: the cells i that cell j's solid is spread to, with their weights w_ij (summing to
  // 1). The coupling loop spreads a particle's drag sums from its cell j by the same weights and gives
  // the particle the gas velocity sum_i w_ij u_i (the transpose), so that the exchange stays exact.
  struct Column {
    const CellId* cell;
    const double* weight;
    std::size_t size;
  };
  Column column(CellId j) const {
    const std::size_t b = start_[static_cast<std::size_t>(j)], e = start_[static_cast<std::size_t>(j) + 1];
    return {row_.data() + b, weight_.data() + b, e - b};
  }
  double sigma() const { return sigma_; }
  std::size_t entries() const { return row_.size(); }

 private:
  double sigma_;
  std::size_t n_ = 0;
  std::vector<std::size_t> start_;  // column j's entries: [start_[j], start_[j + 1])
  std::vector<CellId> row_;
  std::vector<double> weight_;
  mutable std::vector<double> scratch_;
};

// hints (may be null): per particle a cell at or near its centre (the last interval's), which makes
// the lookups of a mesh like the fvMesh's several times faster. smoothing (may be null): applied to
// the solid volume of all particles before alpha is computed from it.
void compute_void_fraction(const CellMesh& mesh, VoidFractionModel model, const ParticleArrays& p,
                           VoidFraction& out, const CellId* hints = nullptr,
                           const KernelSmoothing* smoothing = nullptr);

}  // namespace slagdem::coupling
