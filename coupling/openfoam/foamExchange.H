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
#include "foamCellMesh.H"

namespace Foam
{
namespace slagdem
{

//- alpha, Ksl and Us of this processor's cells from the coupling's exchange fields (arrays of
//  all cells, see foamCellMesh; boundary values updated)
void setExchangeFields
(
    const ::slagdem::coupling::ExchangeFields& ex,
    const foamCellMesh& cells,
    volScalarField& alpha,
    volScalarField& Ksl,
    volVectorField& Us
);

//- The cell values of a field as the coupling's vectors (of all cells, on every processor)
void copyCellValues
(
    const volVectorField& U,
    const foamCellMesh& cells,
    std::vector<::slagdem::coupling::Vec3>& out
);

//- The momentum the gas received from the particles over a gas step dt [kg m/s]:
//  sum_c V_c Ksl_c (Us_c - U_c) dt, with the U of the step (all processors)
vector exchangeMomentum
(
    const volScalarField& Ksl,
    const volVectorField& Us,
    const volVectorField& U,
    const scalar dt
);

//- The solid volume on the mesh, sum_c (1 - alpha_c) V_c [m^3] (all processors)
scalar solidVolume(const volScalarField& alpha);

} // namespace slagdem
} // namespace Foam

#endif
