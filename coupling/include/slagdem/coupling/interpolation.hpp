// Gas velocity at a particle from the cell-centred field.
//   "cell" (default): the value of the particle's cell.
//   "trilinear": the mesh's interpolation stencil (CellMesh::interpolation_stencil), trilinear between
//     the 8 nearest cell centres on the structured test meshes; a mesh without a stencil falls back
//     to the cell value.
#pragma once

#include <string>

#include "slagdem/coupling/choices.hpp"
#include "slagdem/coupling/mesh.hpp"
#include "slagdem/coupling/types.hpp"

namespace slagdem::coupling {

enum class Interpolation { Cell, Trilinear };

// The registry of the interpolations' names (choices.hpp).
inline constexpr NamedChoice<Interpolation> kInterpolations[] = {
    {Interpolation::Cell, "cell"},
    {Interpolation::Trilinear, "trilinear"},
};

Interpolation parse_interpolation(const std::string& name);  // a name of kInterpolations
const char* to_string(Interpolation m);

// Value of the cell-centred field at x, x inside `cell`.
template <class T>
T interpolate(const CellMesh& mesh, Interpolation how, const T* field, const Vec3& x, CellId cell) {
  if (how == Interpolation::Cell) return field[cell];
  const Stencil s = mesh.interpolation_stencil(x, cell);
  T value = s.weight[0] * field[s.cell[0]];
  for (int k = 1; k < s.size; ++k) value += s.weight[k] * field[s.cell[k]];
  return value;
}

}  // namespace slagdem::coupling
