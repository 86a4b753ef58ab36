// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "foamExchange.H"

namespace Foam
{
namespace slagdem
{

void setExchangeFields
(
    const ::slagdem::coupling::ExchangeFields& ex,
    const foamCellMesh& cells,
    volScalarField& alpha,
    volScalarField& Ksl,
    volVectorField& Us
)
{
    const label n = label(cells.n_cells());
    if (label(ex.alpha.size()) != n || label(ex.K.size()) != n || label(ex.Us.size()) != n)
    {
        FatalErrorInFunction
            << "the coupling's exchange fields have " << label(ex.alpha.size())
            << " cells, the mesh " << n << exit(FatalError);
    }
    const labelList& global = cells.globalCell();
    scalarField& a = alpha.primitiveFieldRef();
    scalarField& k = Ksl.primitiveFieldRef();
    vectorField& u = Us.primitiveFieldRef();
    forAll(a, c)
    {
        const label g = global[c];
        a[c] = ex.alpha[g];
        k[c] = ex.K[g];
        const auto& v = ex.Us[g];
        u[c] = vector(v.x(), v.y(), v.z());
    }
    alpha.correctBoundaryConditions();
    Ksl.correctBoundaryConditions();
    Us.correctBoundaryConditions();
}

void copyCellValues
(
    const volVectorField& U,
    const foamCellMesh& cells,
    std::vector<::slagdem::coupling::Vec3>& out
)
{
    cells.toGlobal(U.primitiveField(), out);
}

vector exchangeMomentum
(
    const volScalarField& Ksl,
    const volVectorField& Us,
    const volVectorField& U,
    const scalar dt
)
{
    const scalarField& V = U.mesh().V();
    vector sum(Zero);
    forAll(V, c)
    {
        if (Ksl[c] > 0)
        {
            sum += V[c]*Ksl[c]*(Us[c] - U[c])*dt;
        }
    }
    reduce(sum, sumOp<vector>());
    return sum;
}

scalar solidVolume(const volScalarField& alpha)
{
    const scalarField& V = alpha.mesh().V();
    scalar sum = 0;
    forAll(V, c)
    {
        sum += (1 - alpha[c])*V[c];
    }
    reduce(sum, sumOp<scalar>());
    return sum;
}

} // namespace slagdem
} // namespace Foam
