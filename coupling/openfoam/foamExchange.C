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
    volScalarField& alpha,
    volScalarField& Ksl,
    volVectorField& Us
)
{
    const label n = alpha.mesh().nCells();
    if (label(ex.alpha.size()) != n || label(ex.K.size()) != n || label(ex.Us.size()) != n)
    {
        FatalErrorInFunction
            << "the coupling's exchange fields have " << label(ex.alpha.size())
            << " cells, the mesh " << n << exit(FatalError);
    }
    scalarField& a = alpha.primitiveFieldRef();
    scalarField& k = Ksl.primitiveFieldRef();
    vectorField& u = Us.primitiveFieldRef();
    for (label c = 0; c < n; ++c)
    {
        a[c] = ex.alpha[c];
        k[c] = ex.K[c];
        const auto& v = ex.Us[c];
        u[c] = vector(v.x(), v.y(), v.z());
    }
    alpha.correctBoundaryConditions();
    Ksl.correctBoundaryConditions();
    Us.correctBoundaryConditions();
}

void copyCellValues(const volVectorField& U, std::vector<::slagdem::coupling::Vec3>& out)
{
    const vectorField& u = U.primitiveField();
    out.resize(u.size());
    forAll(u, c)
    {
        out[c] = ::slagdem::coupling::Vec3(u[c].x(), u[c].y(), u[c].z());
    }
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
    return sum;
}

} // namespace slagdem
} // namespace Foam
