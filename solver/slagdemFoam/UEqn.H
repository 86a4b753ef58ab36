// Volume-averaged momentum equation per unit gas density:
//   d(alpha U)/dt + div(alpha phi U) - U (d alpha/dt + div(alpha phi)) + div(alpha R_eff)
//     = -alpha_p grad p + alpha (f e_theta + f_z e_z) - K_sl/rho (U - U_s)
// with alpha_p = alpha (form A) or 1 (form B); the pressure gradient and the explicit part of the
// exchange enter in pEqn.H.
const volScalarField KslByRho("KslByRho", Ksl/rhoGas);

tmp<fvVectorMatrix> tUEqn
(
    fvm::ddt(alpha, U) + fvm::div(alphaPhi, U)
  - fvm::Sp(fvc::ddt(alpha) + fvc::div(alphaPhi), U)
  + turbulence->divDevRhoReff(U)
 ==
    alpha()*swirl.acceleration()
  - fvm::Sp(KslByRho, U)
);
fvVectorMatrix& UEqn = tUEqn.ref();

UEqn.relax();
swirl.constrain(UEqn);

volScalarField rAU("rAU", 1.0/UEqn.A());
surfaceScalarField rAUf("Dp", fvc::interpolate(rAU));

// the face factor of the pressure gradient: alpha (form A) or 1 (form B)
const surfaceScalarField alphaPf
(
    "alphaPf",
    coupling.form() == ::slagdem::coupling::InteractionModel::A
  ? alphaf
  : surfaceScalarField("one", alphaf*0 + 1)
);

// the factor of the pressure gradient at the cells
const volScalarField alphaP
(
    "alphaP",
    coupling.form() == ::slagdem::coupling::InteractionModel::A
  ? alpha
  : volScalarField("one", alpha*0 + 1)
);

// the explicit part of the exchange, K_sl/rho U_s, and its face flux rA F (in the pressure flux)
const volVectorField exchange("exchange", KslByRho*Us);
const surfaceScalarField phiForces("phiForces", fvc::flux(rAU*exchange));

if (pimple.momentumPredictor())
{
    solve(UEqn == exchange - alphaP*fvc::grad(p));
}
