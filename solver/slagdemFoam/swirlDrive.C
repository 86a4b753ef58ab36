// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "swirlDrive.H"
#include "IFstream.H"
#include "IOdictionary.H"
#include "Time.H"

namespace Foam
{
namespace slagdem
{

const Enum<swirlDrive::driveType> swirlDrive::driveTypes
({
    {driveType::none, "none"},
    {driveType::fixedForce, "fixedForce"},
    {driveType::meanVelocity, "meanVelocity"},
});

swirlDrive::swirlDrive(const fvMesh& mesh, const dictionary& dict)
:
    mesh_(mesh),
    type_(driveTypes.get("type", dict)),  // checked with the other entries (couplingProperties)
    eTheta_(mesh.nCells(), Zero)
{
    if (type_ == driveType::meanVelocity)
    {
        holdTheta_ = true;
        Utheta_ = dict.get<scalar>("Utheta");
        holdAxial_ = dict.found("Uz");
        if (holdAxial_) Uz_ = dict.get<scalar>("Uz");
        relaxation_ = dict.lookupOrDefault<scalar>("relaxation", 1.0);
        if (!(relaxation_ > 0 && relaxation_ <= 1))
        {
            FatalIOErrorInFunction(dict)
                << "entry 'relaxation' of the swirl drive must lie in (0, 1], not " << relaxation_
                << nl << exit(FatalIOError);
        }
        // the starting force (optional)
        force_ = dict.lookupOrDefault<scalar>("force", 0.0);
        axialForce_ = dict.lookupOrDefault<scalar>("axialForce", 0.0);
    }
    else if (type_ == driveType::fixedForce)
    {
        force_ = dict.get<scalar>("force");
        axialForce_ = dict.lookupOrDefault<scalar>("axialForce", 0.0);
        for (const char* k : {"Utheta", "Uz", "relaxation"})
        {
            if (dict.found(k))
            {
                FatalIOErrorInFunction(dict)
                    << "entry '" << k << "' is for a swirl drive of type meanVelocity, not fixedForce"
                    << nl << exit(FatalIOError);
            }
        }
    }

    const vectorField& C = mesh.C().primitiveField();
    const scalar rTiny = 1e-9*Foam::cbrt(gSum(mesh.V().field()));
    forAll(C, i)
    {
        const scalar r = Foam::sqrt(sqr(C[i].x()) + sqr(C[i].y()));
        if (r > rTiny) eTheta_[i] = vector(-C[i].y()/r, C[i].x()/r, 0);
    }

    // a restart continues with the force it had
    IFstream props(mesh.time().timePath()/"uniform"/"swirlDrive");
    if (holdTheta_ && props.good())
    {
        dictionary d(dictionary::null, props);
        force_ = d.get<scalar>("force");
        axialForce_ = d.get<scalar>("axialForce");
        Info<< "Swirl drive: force read from " << props.name() << endl;
    }
    Info<< "Swirl drive: type " << driveTypes[type_];
    if (holdTheta_)
    {
        Info<< ", target mean u_theta " << Utheta_ << " m/s";
        if (holdAxial_) Info<< ", target mean u_z " << Uz_ << " m/s";
    }
    Info<< ", force " << force_ << " m/s^2, axial force " << axialForce_ << " m/s^2" << nl << endl;
}

scalar swirlDrive::mean(const scalarField& q, const volScalarField& alpha) const
{
    const scalarField w(alpha.primitiveField()*mesh_.V().field());
    return gSum(w*q)/gSum(w);
}

scalar swirlDrive::meanUtheta(const volVectorField& U, const volScalarField& alpha) const
{
    return mean(eTheta_ & U.primitiveField(), alpha);
}

scalar swirlDrive::meanUz(const volVectorField& U, const volScalarField& alpha) const
{
    return mean(U.primitiveField().component(vector::Z), alpha);
}

tmp<volVectorField::Internal> swirlDrive::acceleration() const
{
    tmp<volVectorField::Internal> ta
    (
        new volVectorField::Internal
        (
            IOobject("swirlAcceleration", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedVector(dimAcceleration, Zero)
        )
    );
    ta.ref().field() = force()*eTheta_ + vector(0, 0, axialForce());
    return ta;
}

void swirlDrive::constrain(const fvVectorMatrix& UEqn)
{
    if (!holdTheta_) return;
    if (rA_.empty())
    {
        rA_.reset(new volScalarField::Internal
        (
            IOobject("swirlDrive:rA", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedScalar(dimTime, Zero)
        ));
    }
    rA_.ref().field() = 1.0/UEqn.A()().primitiveField();
    // the matrix now holds the corrected force
    force_ += dForce_;
    axialForce_ += dAxialForce_;
    dForce_ = 0;
    dAxialForce_ = 0;
}

void swirlDrive::correct(volVectorField& U, const volScalarField& alpha)
{
    if (!holdTheta_) return;
    const scalarField& rA = rA_().field();
    const scalarField& a = alpha.primitiveField();
    vectorField& Ui = U.primitiveFieldRef();

    // U_theta responds to a change df of the force by rA alpha df e_theta
    dForce_ = relaxation_*(Utheta_ - meanUtheta(U, alpha))/mean(rA*a*magSqr(eTheta_), alpha);
    Ui += (rA*a*dForce_)*eTheta_;
    if (holdAxial_)
    {
        dAxialForce_ = relaxation_*(Uz_ - meanUz(U, alpha))/mean(rA*a, alpha);
        Ui += (rA*a*dAxialForce_)*vector(0, 0, 1);
    }
    U.correctBoundaryConditions();
}

void swirlDrive::report(const volVectorField& U, const volScalarField& alpha) const
{
    if (!active()) return;
    Info<< "Swirl drive: mean u_theta = " << meanUtheta(U, alpha)
        << " m/s, mean u_z = " << meanUz(U, alpha)
        << " m/s, force = " << force() << " m/s^2, axial force = " << axialForce() << " m/s^2"
        << endl;
}

void swirlDrive::write() const
{
    if (!holdTheta_ || !mesh_.time().writeTime()) return;
    IOdictionary props
    (
        IOobject("swirlDrive", mesh_.time().timeName(), "uniform", mesh_,
                 IOobject::NO_READ, IOobject::NO_WRITE, false)
    );
    props.add("force", force());
    props.add("axialForce", axialForce());
    props.regIOobject::write();
}

} // namespace slagdem
} // namespace Foam
