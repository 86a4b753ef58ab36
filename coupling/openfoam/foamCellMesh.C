// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "foamCellMesh.H"
#include "cyclicPolyPatch.H"
#include "volFields.H"

#include <cmath>

namespace Foam
{
namespace slagdem
{

foamCellMesh::foamCellMesh(const fvMesh& mesh, const word& wallPatch)
:
    mesh_(mesh),
    zMin_(mesh.bounds().min().z()),
    zMax_(mesh.bounds().max().z()),
    periodicZ_(false),
    wallRadius_(-1),
    hint_(-1),
    treeSearches_(0)
{
    for (const polyPatch& pp : mesh.boundaryMesh())
    {
        if (isA<cyclicPolyPatch>(pp) && pp.size())
        {
            const vector n = pp.faceAreas()[0]/mag(pp.faceAreas()[0]);
            if (mag(n.z()) > 1 - 1e-6)
            {
                periodicZ_ = true;
            }
        }
    }
    const label wall = mesh.boundaryMesh().findPatchID(wallPatch);
    if (wall >= 0)
    {
        for (const point& p : mesh.boundaryMesh()[wall].localPoints())
        {
            wallRadius_ = max(wallRadius_, Foam::sqrt(sqr(p.x()) + sqr(p.y())));
        }
    }
    (void)mesh.cellTree();  // build the octree now, not inside the first coupling interval
}

double foamCellMesh::cell_volume(CellId c) const
{
    return mesh_.V()[label(c)];
}

foamCellMesh::Vec3 foamCellMesh::cell_centre(CellId c) const
{
    const point& p = mesh_.cellCentres()[label(c)];
    return Vec3(p.x(), p.y(), p.z());
}

foamCellMesh::CellId foamCellMesh::find_cell(const Vec3& x) const
{
    point p(x.x(), x.y(), x.z());
    if (periodicZ_)
    {
        const scalar h = zMax_ - zMin_;
        p.z() -= h*std::floor((p.z() - zMin_)/h);
        if (p.z() >= zMax_) p.z() -= h;
    }
    if (hint_ >= 0)
    {
        if (mesh_.pointInCell(p, hint_, polyMesh::CELL_TETS))
        {
            return hint_;
        }
        for (const label nb : mesh_.cellCells()[hint_])
        {
            if (mesh_.pointInCell(p, nb, polyMesh::CELL_TETS))
            {
                hint_ = nb;
                return nb;
            }
        }
    }
    ++treeSearches_;
    const label c = mesh_.findCell(p, polyMesh::CELL_TETS);
    if (c < 0)
    {
        return ::slagdem::coupling::kNoCell;
    }
    hint_ = c;
    return c;
}

} // namespace slagdem
} // namespace Foam
