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
//
// In a parallel run (a case decomposed by decomposePar, slagdemFoam -parallel) the coupling's cell
// ids are those of the undecomposed mesh (processorN/constant/polyMesh/cellProcAddressing): n_cells(),
// the volumes and centres are of the whole mesh on every process; find_cell searches this
// processor's cells, find_remote the others' (every processor looks up the points the others did
// not find). foamProcesses are OpenFOAM's processes (Pstream), for the coupling's sums.
#ifndef slagdem_foamCellMesh_H
#define slagdem_foamCellMesh_H

#include "fvMesh.H"
#include "boundBox.H"

#include <vector>

#include "slagdem/coupling/mesh.hpp"

namespace Foam
{
namespace slagdem
{

//- OpenFOAM's processes as the coupling's Processes (sums and maxima with Pstream)
class foamProcesses
:
    public ::slagdem::coupling::Processes
{
public:
    bool parallel() const override { return Pstream::parRun() && Pstream::nProcs() > 1; }
    void sum(double* values, std::size_t n) const override;
    void max(std::int64_t* values, std::size_t n) const override;
};

class foamCellMesh
:
    public ::slagdem::coupling::CellMesh
{
    const fvMesh& mesh_;
    foamProcesses procs_;
    //- global (undecomposed) id of each of this processor's cells; identity in a serial run
    labelList globalCell_;
    //- this processor's cell of each global id, -1 for the others' cells
    labelList localCell_;
    label nGlobal_;
    scalarField globalV_;
    vectorField globalC_;
    boundBox localBounds_;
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

    std::size_t n_cells() const override { return std::size_t(nGlobal_); }
    double cell_volume(CellId c) const override;
    Vec3 cell_centre(CellId c) const override;
    CellId find_cell(const Vec3& x) const override;
    CellId find_cell_near(const Vec3& x, CellId hint) const override;
    void find_remote(const std::vector<Vec3>& x, std::vector<CellId>& cell) const override;
    const ::slagdem::coupling::Processes& processes() const override { return procs_; }
    //- (0, 0, zMax - zMin) when z is periodic
    std::vector<Vec3> periodic_translations() const override;

    //- The global id of each of this processor's cells
    const labelList& globalCell() const { return globalCell_; }
    //- A field of this processor's cells as an array of all cells (the same on every processor)
    void toGlobal(const vectorField& local, std::vector<Vec3>& global) const;

    //- z range of the mesh (its bounding box) and whether z is periodic (cyclic patches
    //  whose normals are along z)
    scalar zMin() const { return zMin_; }
    scalar zMax() const { return zMax_; }
    bool periodicZ() const { return periodicZ_; }
    //- Largest distance of a wall-patch point from the z axis [m] (-1: no such patch)
    scalar wallRadius() const { return wallRadius_; }
    //- How many lookups needed the octree (the rest were found near the last cell)
    label treeSearches() const { return treeSearches_; }

private:
    //- This processor's cell holding p (already wrapped), -1 if none
    label findLocal(const point& p) const;
    point wrap(const Vec3& x) const;
};

} // namespace slagdem
} // namespace Foam

#endif
