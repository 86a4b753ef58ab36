// Fields, transport, turbulence and the coupling properties of slagdemFoam. Everything that is
// read is checked here, before the first time step.

Info<< "Reading field p (kinematic, m^2/s^2)\n" << endl;
volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

#include "createPhi.H"

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

Foam::slagdem::couplingProperties coupling(mesh);

Info<< "Coupling: " << coupling.couplingName() << ", DEM case " << coupling.demCase()
    << ", drag law " << coupling.dragLaw() << ", void fraction " << coupling.voidFractionName()
    << ", " << coupling.couplingInterval() << " DEM steps per gas step, momentum form "
    << coupling.formName()
    << ", alphaMin " << coupling.alphaMin() << ", smoothing length " << coupling.smoothingLength()
    << " m" << nl << endl;

singlePhaseTransportModel laminarTransport(U, phi);
const dimensionedScalar rhoGas("rho", dimDensity, laminarTransport);
if (!(rhoGas.value() > 0))
{
    FatalIOErrorInFunction(laminarTransport)
        << "entry 'rho' (gas density, kg/m^3) must be > 0, not " << rhoGas.value() << nl
        << exit(FatalIOError);
}

// gas volume fraction: alpha.gas if the case has it, 1 (no particles yet) otherwise
volScalarField alpha
(
    IOobject("alpha.gas", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    mesh,
    dimensionedScalar("one", dimless, 1.0),
    zeroGradientFvPatchScalarField::typeName
);
Info<< "Gas volume fraction alpha.gas: "
    << (alpha.headerOk() ? "read" : "1 everywhere (no file)") << ", range ["
    << gMin(alpha.primitiveField()) << ", " << gMax(alpha.primitiveField()) << "]" << nl << endl;
if (gMin(alpha.primitiveField()) < coupling.alphaMin() || gMax(alpha.primitiveField()) > 1.0 + SMALL)
{
    FatalErrorInFunction
        << "field alpha.gas lies outside [alphaMin, 1] = [" << coupling.alphaMin() << ", 1]: ["
        << gMin(alpha.primitiveField()) << ", " << gMax(alpha.primitiveField()) << "]" << nl
        << exit(FatalError);
}
alpha.oldTime();

// particle–gas exchange: implicit coefficient K_sl [kg/(m^3 s)] and the mean particle velocity
volScalarField Ksl
(
    IOobject("Ksl", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    mesh,
    dimensionedScalar(dimDensity/dimTime, Zero),
    zeroGradientFvPatchScalarField::typeName
);
volVectorField Us
(
    IOobject("Us", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    mesh,
    dimensionedVector(dimVelocity, Zero),
    zeroGradientFvPatchVectorField::typeName
);
if (gMin(Ksl.primitiveField()) < 0)
{
    FatalErrorInFunction << "field Ksl must not be negative (min " << gMin(Ksl.primitiveField())
        << ")" << nl << exit(FatalError);
}

surfaceScalarField alphaf("alphaf", fvc::interpolate(alpha));
// no group suffix: the turbulence model reads constant/turbulenceProperties and writes k, nut, ...
surfaceScalarField alphaPhi("alphaPhi", alphaf*phi);

Info<< "Creating turbulence model\n" << endl;
autoPtr<PhaseIncompressibleTurbulenceModel<singlePhaseTransportModel>> turbulence
(
    PhaseIncompressibleTurbulenceModel<singlePhaseTransportModel>::New
    (
        alpha, U, alphaPhi, phi, laminarTransport
    )
);
turbulence->validate();

Foam::slagdem::swirlDrive swirl(mesh, coupling.swirlDict());
