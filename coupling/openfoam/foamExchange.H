// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Field transfer between the coupling (plain per-cell arrays in the fvMesh's cell order) and
// slagdemFoam's fields: alpha.gas, Ksl [kg/(m^3 s)] and Us [m/s] from the coupling, the gas
// velocity U to it; and the sums the solver reports per coupling interval.
#ifndef slagdem_foamExchange_H
#define slagdem_foamExchange_H

#include <vector>

#include "volFields.H"

#include "slagdem/coupling/coupling_loop.hpp"

namespace Foam
{
namespace slagdem
{

//- alpha, Ksl and Us of the cells from the coupling's exchange fields (boundary values updated)
void setExchangeFields
(
    const ::slagdem::coupling::ExchangeFields& ex,
    volScalarField& alpha,
    volScalarField& Ksl,
    volVectorField& Us
);

//- The cell values of a field as the coupling's vectors
void copyCellValues(const volVectorField& U, std::vector<::slagdem::coupling::Vec3>& out);

//- The momentum the gas received from the particles over a gas step dt [kg m/s]:
//  sum_c V_c Ksl_c (Us_c - U_c) dt, with the U of the step
vector exchangeMomentum
(
    const volScalarField& Ksl,
    const volVectorField& Us,
    const volVectorField& U,
    const scalar dt
);

//- The solid volume on the mesh, sum_c (1 - alpha_c) V_c [m^3]
scalar solidVolume(const volScalarField& alpha);

} // namespace slagdem
} // namespace Foam

#endif
