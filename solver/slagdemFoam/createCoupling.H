// The DEM run and the coupling loop (coupling twoWay or oneWay). Every check is done here, before
// the first time step; bad input stops the solver with a FatalIOError naming the entry.

std::unique_ptr<::slagdem::bridge::DemRun> dem;
autoPtr<Foam::slagdem::foamCellMesh> couplingMesh;
Foam::slagdem::foamGas gas;
autoPtr<Foam::slagdem::bridgeStepper> demStepper;
autoPtr<::slagdem::coupling::CouplingLoop> couplingLoop;
scalar particleVolume = 0;

if (coupling.coupling() != Foam::slagdem::couplingProperties::couplingMode::none)
{
    const dictionary& cdict = coupling;
    const fileName demPath(coupling.demCasePath(runTime));
    if (Pstream::parRun())
    {
        // the DEM is decomposed among the same processes (its own azimuthal sectors)
        ::slagdem::bridge::DemRun::join_host_mpi();
        if (::slagdem::bridge::DemRun::process_count() != Pstream::nProcs())
        {
            FatalErrorInFunction
                << "the DEM runs on " << ::slagdem::bridge::DemRun::process_count()
                << " processes, the gas on " << Pstream::nProcs()
                << ": slagdemFoam was built without MPI for the DEM (CMake option SLAGDEM_MPI)"
                << nl << exit(FatalError);
        }
    }
    // a run that starts at a later time continues the DEM run folder from its checkpoint of that
    // time (the gas's write times); a run from time 0 starts the DEM case afresh
    const fileName outDir(coupling.demOutputPath(runTime));
    const bool resuming = runTime.startTime().value() != 0;
    if (resuming)
    {
        try
        {
            dem = ::slagdem::bridge::DemRun::resume(outDir);
        }
        catch (const std::exception& e)
        {
            FatalIOErrorInFunction(cdict)
                << "entry 'demOutput': the gas starts at time " << runTime.timeName()
                << " (a continued run), but the DEM run folder " << outDir
                << " cannot be continued:" << nl << "    " << e.what() << nl
                << "    to start afresh, remove the time folders after 0 and the DEM run folder"
                << " (./Allclean)" << nl << exit(FatalIOError);
        }
    }
    else
    {
        try
        {
            dem = ::slagdem::bridge::DemRun::open(demPath);
        }
        catch (const std::exception& e)
        {
            FatalIOErrorInFunction(cdict)
                << "entry 'demCase': the DEM case " << demPath << " is not valid:" << nl
                << "    " << e.what() << nl << exit(FatalIOError);
        }
    }
    if (dem->has_body_force())
    {
        FatalIOErrorInFunction(cdict)
            << "entry 'demCase': the DEM case " << demPath << " has a swirl body force;"
            << " in a coupled case the gas drives the particles: set body_force: {type: none}"
            << nl << exit(FatalIOError);
    }
    // the time step is the DEM case's: the gas step is couplingInterval DEM steps
    const scalar gasDeltaT = coupling.setGasTimeStep(runTime, dem->dt(), demPath);

    couplingMesh.reset(new Foam::slagdem::foamCellMesh(mesh));
    const scalar Rmesh = couplingMesh->wallRadius();
    if (Rmesh < 0 || mag(Rmesh - dem->cylinder_radius()) > 1e-6*dem->cylinder_radius())
    {
        FatalIOErrorInFunction(cdict)
            << "entry 'demCase': the cylinder radius of the DEM case " << demPath << " ("
            << dem->cylinder_radius() << " m) does not match the mesh (patch 'wall' at radius "
            << Rmesh << " m)" << nl << exit(FatalIOError);
    }
    const scalar H = dem->z_max() - dem->z_min();
    if
    (
        mag(couplingMesh->zMin() - dem->z_min()) > 1e-6*H
     || mag(couplingMesh->zMax() - dem->z_max()) > 1e-6*H
    )
    {
        FatalIOErrorInFunction(cdict)
            << "entry 'demCase': the z range of the DEM case " << demPath << " ["
            << dem->z_min() << ", " << dem->z_max() << "] m (height " << H
            << " m) does not match the mesh [" << couplingMesh->zMin() << ", "
            << couplingMesh->zMax() << "] m" << nl << exit(FatalIOError);
    }
    if (couplingMesh->periodicZ() != dem->periodic_z())
    {
        FatalIOErrorInFunction(cdict)
            << "entry 'demCase': the DEM case " << demPath << " is "
            << (dem->periodic_z() ? "periodic" : "bounded by walls") << " in z, the mesh "
            << (couplingMesh->periodicZ() ? "periodic (cyclic zMin/zMax)" : "not periodic")
            << nl << exit(FatalIOError);
    }
    if (resuming)
    {
        const scalar gasSteps0 = runTime.startTime().value()/gasDeltaT;
        const double expected = std::round(gasSteps0)*coupling.couplingInterval();
        if (mag(gasSteps0 - std::round(gasSteps0)) > 1e-6 || double(dem->step_count()) != expected)
        {
            FatalIOErrorInFunction(cdict)
                << "entry 'demOutput': the gas starts at time " << runTime.timeName()
                << " (gas step " << gasSteps0 << ", DEM step " << expected << "), but the newest"
                << " checkpoint of the DEM run folder " << outDir << " is at DEM step "
                << label(dem->step_count()) << " (t = " << dem->time() << " s): start the gas"
                << " from the time folder of that step (remove the later ones), or start afresh"
                << " (./Allclean)" << nl << exit(FatalIOError);
        }
        Info<< "Continuing the DEM run folder " << outDir << " from its checkpoint at DEM step "
            << label(dem->step_count()) << nl;
    }
    else
    {
        try
        {
            dem->create_run_folder(outDir, false);
        }
        catch (const std::exception& e)
        {
            FatalIOErrorInFunction(cdict)
                << "entry 'demOutput': " << e.what() << nl
                << "    remove it (./Allclean) or choose another demOutput" << nl
                << exit(FatalIOError);
        }
    }

    ::slagdem::coupling::CouplingSettings settings;
    settings.drag_law = coupling.dragLaw();
    settings.model = coupling.form();
    settings.void_fraction = coupling.voidFraction();
    settings.smoothing_length = coupling.smoothingLength();
    settings.interpolation = ::slagdem::coupling::Interpolation::Cell;
    settings.two_way = coupling.coupling() == Foam::slagdem::couplingProperties::couplingMode::twoWay;
    settings.dem_steps_per_gas_step = coupling.couplingInterval();
    settings.dem_steps_per_drag = coupling.dragInterval();
    settings.dem_dt = dem->dt();
    settings.gas.density = rhoGas.value();
    settings.gas.viscosity = rhoGas.value()*gMax(laminarTransport.nu()().primitiveField());

    Foam::slagdem::copyCellValues(U, *couplingMesh, gas.u);
    gas.withGradP = settings.model == ::slagdem::coupling::InteractionModel::A;
    if (gas.withGradP)
    {
        Foam::slagdem::copyCellValues
        (
            volVectorField("gradp", rhoGas*fvc::grad(p)), *couplingMesh, gas.gradP
        );
    }
    demStepper.reset(new Foam::slagdem::bridgeStepper(*dem));
    try
    {
        couplingLoop.reset
        (
            new ::slagdem::coupling::CouplingLoop(*couplingMesh, settings, *demStepper, gas)
        );
    }
    catch (const std::exception& e)
    {
        FatalErrorInFunction << "coupling: " << e.what() << nl << exit(FatalError);
    }
    for (const double r : dem->radius())
    {
        particleVolume += ::slagdem::coupling::sphere_volume(r);
    }
    reduce(particleVolume, sumOp<scalar>());
    const label nParticles(dem->total_size());

    // the gas starts with the void fraction of the particles' initial positions (two-way)
    if (settings.two_way)
    {
        ::slagdem::coupling::ExchangeFields ex0;
        ex0.alpha = couplingLoop->void_fraction().alpha;
        ex0.K.assign(couplingMesh->n_cells(), 0.0);
        ex0.Us.assign(couplingMesh->n_cells(), ::slagdem::coupling::Vec3::Zero());
        Foam::slagdem::setExchangeFields(ex0, *couplingMesh, alpha, Ksl, Us);
        alpha.oldTime().primitiveFieldRef() = alpha.primitiveField();
        alpha.oldTime().correctBoundaryConditions();
        alphaf = fvc::interpolate(alpha);
        alphaPhi = alphaf*phi;
    }

    if (Pstream::parRun())
    {
        Info<< "DEM and gas on " << Pstream::nProcs() << " processes (the DEM in azimuthal sectors,"
            << " the gas as decomposed)" << nl;
    }
    Info<< "DEM: " << dem->name().c_str() << " from " << demPath << ", " << nParticles
        << " particles (volume " << particleVolume << " m^3), dt " << dem->dt()
        << " s (the gas step: " << coupling.couplingInterval() << " DEM steps, " << gasDeltaT
        << " s); run folder " << outDir << nl
        << "Coupling mesh: " << label(couplingMesh->n_cells()) << " cells, wall radius " << Rmesh
        << " m, z [" << couplingMesh->zMin() << ", " << couplingMesh->zMax() << "] m"
        << (couplingMesh->periodicZ() ? " periodic" : "") << nl
        << "Gas: rho " << settings.gas.density << " kg/m^3, mu " << settings.gas.viscosity
        << " Pa s" << nl << endl;
    const scalar gasSteps = (runTime.endTime().value() - runTime.startTime().value())/gasDeltaT;
    if (mag(gasSteps*coupling.couplingInterval() - scalar(dem->case_steps())) > 0.5)
    {
        Info<< "Note: the DEM case asks for " << dem->case_steps() << " steps; the gas run ("
            << "endTime) decides: " << gasSteps*coupling.couplingInterval() << " DEM steps" << nl
            << endl;
    }
}
