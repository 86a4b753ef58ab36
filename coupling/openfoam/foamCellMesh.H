// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The coupling's view of an OpenFOAM fvMesh (slagdem::coupling::CellMesh): cell volumes and
// centres of the mesh, and the point -> cell lookup. The lookup uses OpenFOAM's own
// tet-decomposition test (polyMesh::pointInCell / findCell with CELL_TETS, the octree of cells),
// so that every point inside the mesh belongs to exactly one cell; it first tries the cell found
// last and its neighbours (the 29 points of a particle and the particles of one cell come one
// after the other), then the octree. A periodic (cyclic) pair of z patches makes z periodic:
// points are wrapped into [zMin, zMax) first. Points outside the mesh give kNoCell.
#ifndef slagdem_foamCellMesh_H
#define slagdem_foamCellMesh_H

#include "fvMesh.H"

#include "slagdem/coupling/mesh.hpp"

namespace Foam
{
namespace slagdem
{

class foamCellMesh
:
    public ::slagdem::coupling::CellMesh
{
    const fvMesh& mesh_;
    scalar zMin_;
    scalar zMax_;
    bool periodicZ_;
    scalar wallRadius_;
    mutable label hint_;
    mutable label treeSearches_;

public:
    using CellId = ::slagdem::coupling::CellId;
    using Vec3 = ::slagdem::coupling::Vec3;

    //- The mesh; wallPatch names the patch whose largest distance from the z axis is the
    //  cylinder radius (wallRadius())
    foamCellMesh(const fvMesh& mesh, const word& wallPatch = "wall");

    std::size_t n_cells() const override { return std::size_t(mesh_.nCells()); }
    double cell_volume(CellId c) const override;
    Vec3 cell_centre(CellId c) const override;
    CellId find_cell(const Vec3& x) const override;

    //- z range of the mesh (its bounding box) and whether z is periodic (cyclic patches
    //  whose normals are along z)
    scalar zMin() const { return zMin_; }
    scalar zMax() const { return zMax_; }
    bool periodicZ() const { return periodicZ_; }
    //- Largest distance of a wall-patch point from the z axis [m] (-1: no such patch)
    scalar wallRadius() const { return wallRadius_; }
    //- How many lookups needed the octree (the rest were found near the last cell)
    label treeSearches() const { return treeSearches_; }
};

} // namespace slagdem
} // namespace Foam

#endif
