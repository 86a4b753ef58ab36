// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "foamCellMesh.H"
#include "cyclicPolyPatch.H"
#include "volFields.H"

#include <algorithm>
#include <cmath>

namespace Foam
{
namespace slagdem
{

void foamProcesses::sum(double* values, std::size_t n) const
{
    if (!parallel() || n == 0) return;
    scalarList l(static_cast<label>(n));
    std::copy(values, values + n, l.begin());
    Pstream::listCombineGather(l, plusEqOp<scalar>());
    Pstream::listCombineScatter(l);
    std::copy(l.begin(), l.end(), values);
}

void foamProcesses::max(std::int64_t* values, std::size_t n) const
{
    if (!parallel() || n == 0) return;
    // the values are cell and particle ids, exact in a double
    scalarList l(static_cast<label>(n));
    for (std::size_t i = 0; i < n; ++i) l[label(i)] = scalar(values[i]);
    Pstream::listCombineGather(l, maxEqOp<scalar>());
    Pstream::listCombineScatter(l);
    for (std::size_t i = 0; i < n; ++i) values[i] = std::int64_t(l[label(i)]);
}

foamCellMesh::foamCellMesh(const fvMesh& mesh, const word& wallPatch)
:
    mesh_(mesh),
    globalCell_(identity(mesh.nCells())),
    nGlobal_(mesh.nCells()),
    localBounds_(mesh.points(), false),
    zMin_(boundBox(mesh.points(), true).min().z()),
    zMax_(boundBox(mesh.points(), true).max().z()),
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
    reduce(periodicZ_, orOp<bool>());
    const label wall = mesh.boundaryMesh().findPatchID(wallPatch);
    if (wall >= 0)
    {
        for (const point& p : mesh.boundaryMesh()[wall].localPoints())
        {
            wallRadius_ = Foam::max(wallRadius_, Foam::sqrt(sqr(p.x()) + sqr(p.y())));
        }
    }
    reduce(wallRadius_, maxOp<scalar>());

    if (procs_.parallel())
    {
        labelIOList addressing
        (
            IOobject
            (
                "cellProcAddressing",
                mesh.facesInstance(),
                polyMesh::meshSubDir,
                mesh,
                IOobject::READ_IF_PRESENT,
                IOobject::NO_WRITE,
                false
            )
        );
        if (addressing.size() != mesh.nCells())
        {
            FatalErrorInFunction
                << "the coupling on several processors needs the cells' global numbers: "
                << addressing.objectPath() << " has " << addressing.size() << " entries for "
                << mesh.nCells() << " cells; decompose the case with decomposePar"
                << exit(FatalError);
        }
        globalCell_ = addressing;
        label top = globalCell_.empty() ? -1 : Foam::max(globalCell_);
        reduce(top, maxOp<label>());
        nGlobal_ = top + 1;
        if (returnReduce(mesh.nCells(), sumOp<label>()) != nGlobal_)
        {
            FatalErrorInFunction
                << "cellProcAddressing of the processors does not number the "
                << returnReduce(mesh.nCells(), sumOp<label>()) << " cells 0 .. n-1"
                << exit(FatalError);
        }
    }
    localCell_.setSize(nGlobal_, -1);
    forAll(globalCell_, c)
    {
        localCell_[globalCell_[c]] = c;
    }
    globalV_.setSize(nGlobal_, 0);
    globalC_.setSize(nGlobal_, Zero);
    forAll(globalCell_, c)
    {
        globalV_[globalCell_[c]] = mesh.V()[c];
        globalC_[globalCell_[c]] = mesh.cellCentres()[c];
    }
    if (procs_.parallel())
    {
        Pstream::listCombineGather(globalV_, plusEqOp<scalar>());
        Pstream::listCombineScatter(globalV_);
        Pstream::listCombineGather(globalC_, plusEqOp<vector>());
        Pstream::listCombineScatter(globalC_);
    }
    // built now, on every processor: the tet base points are synchronised across processors (a
    // collective that a lookup on one processor alone would wait in forever); the octree not to
    // cost inside the first coupling interval
    (void)mesh.tetBasePtIs();
    (void)mesh.cellTree();
}

std::vector<foamCellMesh::Vec3> foamCellMesh::periodic_translations() const
{
    if (!periodicZ_) return {};
    return {Vec3(0.0, 0.0, zMax_ - zMin_)};
}

double foamCellMesh::cell_volume(CellId c) const
{
    return globalV_[label(c)];
}

foamCellMesh::Vec3 foamCellMesh::cell_centre(CellId c) const
{
    const point& p = globalC_[label(c)];
    return Vec3(p.x(), p.y(), p.z());
}

point foamCellMesh::wrap(const Vec3& x) const
{
    point p(x.x(), x.y(), x.z());
    if (periodicZ_)
    {
        const scalar h = zMax_ - zMin_;
        p.z() -= h*std::floor((p.z() - zMin_)/h);
        if (p.z() >= zMax_) p.z() -= h;
    }
    return p;
}

label foamCellMesh::findLocal(const point& p) const
{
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
    if (!localBounds_.contains(p))
    {
        return -1;
    }
    ++treeSearches_;
    const label c = mesh_.findCell(p, polyMesh::CELL_TETS);
    if (c >= 0)
    {
        hint_ = c;
    }
    return c;
}

foamCellMesh::CellId foamCellMesh::find_cell(const Vec3& x) const
{
    const label c = findLocal(wrap(x));
    return c < 0 ? ::slagdem::coupling::kNoCell : CellId(globalCell_[c]);
}

foamCellMesh::CellId foamCellMesh::find_cell_near(const Vec3& x, CellId hint) const
{
    if (hint >= 0 && hint < nGlobal_ && localCell_[label(hint)] >= 0)
    {
        hint_ = localCell_[label(hint)];
    }
    return find_cell(x);
}

void foamCellMesh::find_remote(const std::vector<Vec3>& x, std::vector<CellId>& cell) const
{
    cell.assign(x.size(), ::slagdem::coupling::kNoCell);
    if (!procs_.parallel())
    {
        return;
    }
    // every processor's unfound points to every processor
    List<pointField> all(Pstream::nProcs());
    pointField& mine = all[Pstream::myProcNo()];
    mine.setSize(label(x.size()));
    forAll(mine, k)
    {
        mine[k] = wrap(x[k]);
    }
    Pstream::gatherList(all);
    Pstream::scatterList(all);
    labelList offset(Pstream::nProcs() + 1, 0);
    forAll(all, q)
    {
        offset[q + 1] = offset[q] + all[q].size();
    }
    // each looks up the others' points in its cells; the largest global id found wins (a point on
    // a face between two processors' cells, found by both, goes to one)
    labelList found(offset.last(), -1);
    forAll(all, q)
    {
        if (q == Pstream::myProcNo()) continue;
        forAll(all[q], k)
        {
            const label c = findLocal(all[q][k]);
            if (c >= 0) found[offset[q] + k] = globalCell_[c];
        }
    }
    Pstream::listCombineGather(found, maxEqOp<label>());
    Pstream::listCombineScatter(found);
    for (std::size_t k = 0; k < x.size(); ++k)
    {
        const label c = found[offset[Pstream::myProcNo()] + label(k)];
        if (c >= 0) cell[k] = c;
    }
}

void foamCellMesh::toGlobal(const vectorField& local, std::vector<Vec3>& global) const
{
    global.assign(std::size_t(nGlobal_), Vec3::Zero());
    forAll(local, c)
    {
        const vector& u = local[c];
        global[std::size_t(globalCell_[c])] = Vec3(u.x(), u.y(), u.z());
    }
    procs_.sum(global.data()->data(), 3*global.size());
}

} // namespace slagdem
} // namespace Foam
