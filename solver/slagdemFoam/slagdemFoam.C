// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// slagdemFoam: transient incompressible volume-averaged PIMPLE solver for the gas of a coupled
// CFD–DEM run (solver/README.md). Gas volume fraction alpha (field alpha.gas), implicit
// particle–gas exchange -K_sl/rho (U - U_s) (fields Ksl, Us), OpenFOAM's turbulence models on
// the alpha-weighted equations, the momentum form A or B of Zhou et al. (2010), and an
// azimuthal swirl drive about the z axis. Kinematic pressure p [m^2/s^2].
#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "PhaseIncompressibleTurbulenceModel.H"
#include "pimpleControl.H"
#include "couplingProperties.H"
#include "swirlDrive.H"
#include "foamCellMesh.H"
#include "foamExchange.H"
#include "demCoupling.H"
#include "couplingLog.H"

#include <chrono>
#include <memory>

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Incompressible volume-averaged PIMPLE solver for the gas of slagdem's coupled"
        " swirl-flow runs (gas volume fraction, particle exchange, swirl drive)."
    );

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createControl.H"
    #include "createFields.H"
    #include "createCoupling.H"

    double gasSeconds = 0;

    // one gas step: the time advances, the exchange fields (when coupled) are put on the cells,
    // then PIMPLE
    auto gasStep = [&](const ::slagdem::coupling::ExchangeFields* exchange)
    {
        const auto t0 = std::chrono::steady_clock::now();
        ++runTime;
        Info<< "Time = " << runTime.timeName() << nl << endl;

        #include "CourantNo.H"

        if (exchange)
        {
            Foam::slagdem::setExchangeFields(*exchange, *couplingMesh, alpha, Ksl, Us);
            if (gMin(alpha.primitiveField()) < coupling.alphaMin())
            {
                FatalErrorInFunction
                    << "the gas volume fraction from the particles fell to "
                    << gMin(alpha.primitiveField()) << ", below alphaMin "
                    << coupling.alphaMin() << " of constant/couplingProperties, at time "
                    << runTime.timeName() << ": use a coarser gas mesh or the 'divided' void"
                    << " fraction" << nl << exit(FatalError);
            }
        }
        alphaf = fvc::interpolate(alpha);
        alphaPhi = alphaf*phi;

        while (pimple.loop())
        {
            #include "UEqn.H"

            while (pimple.correct())
            {
                #include "pEqn.H"
            }

            if (pimple.turbCorr())
            {
                laminarTransport.correct();
                turbulence->correct();
            }
        }
        gasSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };

    gas.step = [&](const ::slagdem::coupling::ExchangeFields& ex)
    {
        gasStep(&ex);
        Foam::slagdem::copyCellValues(U, *couplingMesh, gas.u);
        if (gas.withGradP)
        {
            Foam::slagdem::copyCellValues
            (
                volVectorField("gradp", rhoGas*fvc::grad(p)), *couplingMesh, gas.gradP
            );
        }
    };

    // SLAGDEM_MAX_STEPS, for trying commands out: the run ends after at most that many DEM steps
    // (whole gas steps of couplingInterval DEM steps; without coupling, gas steps), written there
    bool shortened = false;
    {
        std::int64_t limit = 0;
        try
        {
            limit = ::slagdem::bridge::DemRun::step_limit();
        }
        catch (const std::exception& e)
        {
            FatalErrorInFunction << e.what() << exit(FatalError);
        }
        if (limit > 0)
        {
            const std::int64_t per = couplingLoop.valid() ? coupling.couplingInterval() : 1;
            const std::int64_t gasSteps = std::max<std::int64_t>(1, (limit + per - 1)/per);
            const scalar end = runTime.value() + scalar(gasSteps)*runTime.deltaTValue();
            if (end < runTime.endTime().value() - 0.5*runTime.deltaTValue())
            {
                Info<< "SLAGDEM_MAX_STEPS=" << label(limit) << ": this run ends at time " << Foam::name(end)
                    << " s (" << label(gasSteps) << " gas steps) instead of "
                    << Foam::name(runTime.endTime().value()) << " s" << nl;
                runTime.setEndTime(end);
                shortened = true;
                if (dem) dem->mark_shortened(limit);
            }
        }
    }

    Info<< "\nStarting time loop\n" << endl;
    const auto wall0 = std::chrono::steady_clock::now();
    // coupling.csv in the case folder and the progress line (DEM step of the run's last one)
    std::unique_ptr<Foam::slagdem::CouplingLog> couplingLog;
    if (couplingLoop.valid())
    {
        const label interval = coupling.couplingInterval();
        const double gasDt = runTime.deltaTValue();
        const std::int64_t endStep =
            std::int64_t(std::llround(runTime.endTime().value()/gasDt))*std::int64_t(interval);
        couplingLog.reset(new Foam::slagdem::CouplingLog(runTime.globalPath()/"coupling.csv",
                                                         dem->step_count(), endStep, Pstream::master()));
    }

    while (runTime.run())
    {
        if (couplingLoop.valid())
        {
            dem->reset_external_impulse();
            ::slagdem::coupling::IntervalReport rep;
            try
            {
                rep = couplingLoop->advance();
            }
            catch (const ::slagdem::bridge::PhysicalFault& e)
            {
                dem->checkpoint();
                FatalErrorInFunction << "DEM: physical fault: " << e.what() << nl
                    << exit(FatalError);
            }
            catch (const std::exception& e)
            {
                FatalErrorInFunction << "coupling: " << e.what() << nl << exit(FatalError);
            }
            // what the particles received (the DEM's kicks as applied) and what the gas received
            // (from its fields, with the velocity it solved for)
            // (written to coupling.csv at full precision; the log gets a short line every few seconds)
            const std::array<double, 3> Pa = dem->external_impulse();
            Foam::slagdem::CouplingLog::Row row;
            row.step = dem->step_count();
            row.time = runTime.value();
            for (int d = 0; d < 3; ++d) row.P[d] = Pa[d];
            row.twoWay = couplingLoop->settings().two_way;
            if (row.twoWay)
            {
                const vector G =
                    Foam::slagdem::exchangeMomentum(Ksl, Us, U, runTime.deltaTValue());
                for (int d = 0; d < 3; ++d) row.G[d] = G[d];
                row.solidVolume = Foam::slagdem::solidVolume(alpha);
                row.minAlpha = gMin(alpha.primitiveField());
            }
            row.particleVolume = particleVolume;
            row.kineticEnergy = dem->kinetic_energy();
            row.wallImpacts = dem->wall_impacts();
            const std::string progress = couplingLog->interval(row);
            if (!progress.empty()) Info<< progress.c_str() << nl;
        }
        else
        {
            gasStep(nullptr);
        }

        swirl.report(U, alpha);
        swirl.write();
        runTime.write();
        if (dem && runTime.writeTime())
        {
            // the DEM's state at the gas's write times: a frame and a checkpoint
            dem->write_frame();
            dem->checkpoint();
        }
        runTime.printExecutionTime(Info);
    }

    if (shortened && !runTime.writeTime())
    {
        // the shortened end is a write time, with the DEM's frame and checkpoint
        runTime.writeNow();
        if (dem)
        {
            dem->write_frame();
            dem->checkpoint();
        }
    }

    if (dem)
    {
        dem->finish();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        Info<< "Coupled run: " << wall << " s (gas steps " << gasSeconds << " s, DEM and coupling "
            << wall - gasSeconds << " s), " << label(dem->step_count()) << " DEM steps, "
            << label(dem->wall_impacts()) << " particles touched the wall" << nl;
        if (couplingLoop.valid())
        {
            const auto& t = couplingLoop->times();
            Info<< "Coupling loop: DEM steps " << t.dem << " s, drag " << t.drag
                << " s, void fraction " << t.void_fraction << " s, exchange and kick " << t.exchange
                << " s, gas " << t.gas << " s; outside the loop (the balance log, the gas's and the"
                << " DEM's outputs) " << wall - (t.dem + t.drag + t.void_fraction + t.exchange + t.gas)
                << " s" << nl;
        }
        Info<< endl;
    }

    Info<< "End\n" << endl;
    return 0;
}
