// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The two sides of the coupling loop (coupling/include/slagdem/coupling/coupling_loop.hpp) in
// slagdemFoam: the DEM through the C++17 bridge of the DEM library, the gas as one PIMPLE step of
// this solver (a function given by slagdemFoam.C).
#ifndef slagdem_demCoupling_H
#define slagdem_demCoupling_H

#include <cmath>
#include <functional>
#include <vector>

#include "dem_bridge.hpp"
#include "slagdem/coupling/coupling_loop.hpp"

namespace Foam
{
namespace slagdem
{

namespace cpl = ::slagdem::coupling;

static_assert(sizeof(cpl::Vec3) == 3*sizeof(double), "Vec3 must be three packed doubles");

//- The DEM side: a slagdem run through the bridge (particles in the bridge's fixed order)
class bridgeStepper
:
    public cpl::DemStepper
{
    ::slagdem::bridge::DemRun& dem_;

public:
    explicit bridgeStepper(::slagdem::bridge::DemRun& dem) : dem_(dem) {}

    cpl::ParticleArrays particles() const override
    {
        cpl::ParticleArrays p;
        p.n = dem_.size();
        p.x = reinterpret_cast<const cpl::Vec3*>(dem_.x().data);
        p.v = reinterpret_cast<const cpl::Vec3*>(dem_.v().data);
        p.radius = dem_.radius().data;
        p.mass = dem_.mass().data;
        p.id = dem_.id().data;
        return p;
    }

    //- steps DEM steps (dem_steps_per_drag) of total length dt, the count as the loop gives it
    void run_steps(int steps, double dt, cpl::FluidForce& fluid) override
    {
        dem_.step
        (
            [&](double* force)
            {
                fluid.evaluate(particles(), dt, reinterpret_cast<cpl::Vec3*>(force));
            },
            steps
        );
    }

    void add_velocity(const cpl::Vec3* dv) override
    {
        dem_.add_velocity(reinterpret_cast<const double*>(dv));
    }
};

//- The gas side: advance(exchange, dt) runs the solver's gas step, which puts the exchange
//  fields on the mesh; velocity() is the cell velocity after the last step
class foamGas
:
    public cpl::GasSolver
{
public:
    std::function<void(const cpl::ExchangeFields&)> step;
    std::vector<cpl::Vec3> u;
    std::vector<cpl::Vec3> gradP;
    bool withGradP = false;

    const cpl::Vec3* velocity() const override { return u.data(); }
    const cpl::Vec3* pressure_gradient() const override
    {
        return withGradP ? gradP.data() : nullptr;
    }
    void advance(const cpl::ExchangeFields& exchange, double) override { step(exchange); }
};

} // namespace slagdem
} // namespace Foam

#endif
