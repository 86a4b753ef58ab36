// The gas mesh as the coupling sees it: cells with volumes, a point -> cell lookup and an
// interpolation stencil for cell-centred fields. coupling/openfoam/ adapts an fvMesh to this;
// CartesianMesh and CylinderSliceMesh are simple structured meshes for tests and 0-D studies.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "slagdem/coupling/types.hpp"

namespace slagdem::coupling {

// Up to 8 (cell, weight) pairs; the weights sum to 1.
struct Stencil {
  std::array<CellId, 8> cell{};
  std::array<double, 8> weight{};
  int size = 0;
};

class CellMesh {
 public:
  virtual ~CellMesh() = default;
  virtual std::size_t n_cells() const = 0;
  virtual double cell_volume(CellId c) const = 0;   // [m^3]
  virtual Vec3 cell_centre(CellId c) const = 0;
  // The cell that contains x (periodic directions wrapped), kNoCell outside the mesh.
  virtual CellId find_cell(const Vec3& x) const = 0;
  // The same with a guess: `hint` is a cell at or near x (e.g. the point's cell of the last coupling
  // interval), kNoCell for none; a mesh with an expensive lookup tries it and its neighbours first.
  virtual CellId find_cell_near(const Vec3& x, CellId hint) const {
    (void)hint;
    return find_cell(x);
  }
  // Stencil of a smooth interpolation of cell-centred values at x (x inside `cell`). Default: the
  // cell itself with weight 1 (cell-value interpolation).
  virtual Stencil interpolation_stencil(const Vec3& x, CellId cell) const;

  // A mesh divided among several processes: cell ids, n_cells(), volumes and centres are those of
  // the whole mesh, but find_cell finds only the cells of this process's part (kNoCell elsewhere);
  // find_remote then looks the points this process did not find up in the other processes' parts:
  // cell[k] for x[k], kNoCell if no process holds it. Collective (every process calls it, also with
  // no points). One process (the default): no other part, every cell[k] is kNoCell.
  virtual void find_remote(const std::vector<Vec3>& x, std::vector<CellId>& cell) const {
    cell.assign(x.size(), kNoCell);
  }
  // The processes among which the mesh is divided (default: one).
  virtual const Processes& processes() const { return one_process(); }
  // The translations under which the mesh is periodic, one per periodic direction (default: none).
  virtual std::vector<Vec3> periodic_translations() const { return {}; }
};

// Axis-aligned box [lo, hi] divided into n[0] x n[1] x n[2] equal cells, each direction periodic or
// bounded. Cell index (i, j, k) -> i + n0 (j + n1 k). Stencil: trilinear between the 8 nearest cell
// centres; beyond the outermost centres of a bounded direction the value is held constant.
class CartesianMesh final : public CellMesh {
 public:
  CartesianMesh(const Vec3& lo, const Vec3& hi, std::array<int, 3> n, std::array<bool, 3> periodic);
  std::size_t n_cells() const override;
  double cell_volume(CellId c) const override;
  Vec3 cell_centre(CellId c) const override;
  CellId find_cell(const Vec3& x) const override;
  Stencil interpolation_stencil(const Vec3& x, CellId cell) const override;
  std::vector<Vec3> periodic_translations() const override;
  CellId index(int i, int j, int k) const { return i + n_[0] * (static_cast<CellId>(j) + n_[1] * static_cast<CellId>(k)); }

 private:
  Vec3 lo_, hi_, h_;
  std::array<int, 3> n_;
  std::array<bool, 3> periodic_;
};

// The periodic slice of the cylinder rho < R, z_min <= z < z_max (periodic in z, full circle in theta),
// divided into nr equal radial rings x ntheta equal sectors x nz equal layers. Cell index
// (i_r, j_theta, k_z) -> i_r + nr (j_theta + ntheta k_z); theta in [0, 2 pi) from the x axis.
// Volume of a cell: (r_o^2 - r_i^2)/2 dtheta dz (exact, so the volumes sum to pi R^2 h).
// Stencil: trilinear in (r, theta, z) between the 8 nearest cell centres (r at the ring's mid-radius),
// periodic in theta and z, the value held constant inside the first and beyond the last ring centre.
class CylinderSliceMesh final : public CellMesh {
 public:
  CylinderSliceMesh(double radius, double z_min, double z_max, int nr, int ntheta, int nz);
  std::size_t n_cells() const override;
  double cell_volume(CellId c) const override;
  Vec3 cell_centre(CellId c) const override;
  CellId find_cell(const Vec3& x) const override;
  Stencil interpolation_stencil(const Vec3& x, CellId cell) const override;
  std::vector<Vec3> periodic_translations() const override { return {Vec3(0.0, 0.0, z_max_ - z_min_)}; }
  CellId index(int ir, int jt, int kz) const { return ir + nr_ * (static_cast<CellId>(jt) + nt_ * static_cast<CellId>(kz)); }
  double radius() const { return radius_; }

 private:
  double radius_, z_min_, z_max_, dr_, dt_, dz_;
  int nr_, nt_, nz_;
};

}  // namespace slagdem::coupling
