// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The swirl drive: a body force per unit gas mass f e_theta + f_z e_z, uniform in magnitude,
// about the z axis through the origin, e_theta = (-y, x, 0)/r. It enters the volume-averaged
// momentum equation as alpha (f e_theta + f_z e_z).
//   type fixedForce:   f (and f_z) are constants of the case (entries force, axialForce);
//   type meanVelocity: f is adjusted at every pressure correction so that the mean azimuthal
//                      gas velocity  <u_theta> = sum(alpha V e_theta.U)/sum(alpha V)  equals
//                      the target Utheta (with an optional axial target Uz for f_z) — the
//                      azimuthal analogue of OpenFOAM's meanVelocityForce: after the pressure
//                      correction U += rA alpha df e_theta with df = relaxation (Utheta -
//                      <u_theta>)/<rA alpha>, rA = 1/A of the momentum matrix; the df of the
//                      last correction of a time step is added to f when the next momentum
//                      matrix is assembled (each correction recomputes df from the velocity
//                      that the unchanged matrix gives, so corrections do not pile up).
//   type none:         no drive.
// The current force is written to <time>/uniform/swirlDrive at write times and read back on a
// restart.
#ifndef slagdem_swirlDrive_H
#define slagdem_swirlDrive_H

#include "volFields.H"
#include "fvMatrices.H"
#include "Enum.H"

namespace Foam
{
namespace slagdem
{

class swirlDrive
{
public:
    enum class driveType { none, fixedForce, meanVelocity };
    //- The names of the types (entry type)
    static const Enum<driveType> driveTypes;

private:
    const fvMesh& mesh_;
    driveType type_;
    bool holdTheta_ = false;
    bool holdAxial_ = false;
    scalar Utheta_ = 0;
    scalar Uz_ = 0;
    scalar relaxation_ = 1;
    scalar force_ = 0;       // f [m/s^2] in the momentum matrix
    scalar axialForce_ = 0;  // f_z [m/s^2]
    scalar dForce_ = 0;      // the correction of the last velocity correction (meanVelocity)
    scalar dAxialForce_ = 0;
    vectorField eTheta_;     // at cell centres (zero on the axis)
    autoPtr<volScalarField::Internal> rA_;

    scalar mean(const scalarField& q, const volScalarField& alpha) const;

public:
    swirlDrive(const fvMesh& mesh, const dictionary& dict);

    bool active() const { return type_ != driveType::none; }
    //- The source per unit gas mass, f e_theta + f_z e_z [m/s^2], at the cells
    tmp<volVectorField::Internal> acceleration() const;
    //- Remember 1/A of the assembled momentum matrix (call before solving it)
    void constrain(const fvVectorMatrix& UEqn);
    //- Adjust the force to the targets and correct U (call after the velocity correction)
    void correct(volVectorField& U, const volScalarField& alpha);
    //- The alpha-weighted means of the azimuthal and axial gas velocity
    scalar meanUtheta(const volVectorField& U, const volScalarField& alpha) const;
    scalar meanUz(const volVectorField& U, const volScalarField& alpha) const;
    scalar force() const { return force_ + dForce_; }
    scalar axialForce() const { return axialForce_ + dAxialForce_; }
    void report(const volVectorField& U, const volScalarField& alpha) const;
    void write() const;
};

} // namespace slagdem
} // namespace Foam

#endif
