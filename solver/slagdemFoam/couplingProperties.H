// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// constant/couplingProperties: how the gas solver slagdemFoam is coupled to the DEM, and the
// swirl drive. Every entry is read and checked when the solver starts, before its first step;
// a missing, misspelt, repeated or invalid entry stops it with an OpenFOAM FatalIOError that names
// the entry and, for a choice, the valid choices. The choices of the coupling layer (drag law,
// void fraction, momentum form) are read with Foam::Enum lookups made from the coupling layer's
// registries (coupling/include/slagdem/coupling/), so their names are spelt there only. The time
// step is the DEM case's: the gas step is couplingInterval DEM steps of its time.dt. The format is
// described in solver/README.md.
#ifndef slagdem_couplingProperties_H
#define slagdem_couplingProperties_H

#include "IOdictionary.H"
#include "fvMesh.H"
#include "wordList.H"
#include "Enum.H"
#include "Time.H"

#include "slagdem/coupling/drag.hpp"
#include "slagdem/coupling/void_fraction.hpp"

namespace Foam
{
namespace slagdem
{

class couplingProperties
:
    public IOdictionary
{
public:
    enum class couplingMode { none, oneWay, twoWay };

    //- The choices (entry names as Foam::Enum): the coupling modes are the solver's own; the
    //  others are the coupling layer's registries (dragLaws: the position in drag_law_names())
    static const Enum<couplingMode> couplingModes;
    static const Enum<label> dragLaws;
    static const Enum<::slagdem::coupling::VoidFractionModel> voidFractionModels;
    static const Enum<::slagdem::coupling::InteractionModel> momentumForms;
    //- Every top-level entry (anything else is refused as unknown)
    static const wordList entryNames;
    static const wordList swirlEntryNames;

private:
    fileName demCase_;
    fileName demOutput_;
    couplingMode coupling_;
    word dragLaw_;
    ::slagdem::coupling::VoidFractionModel voidFraction_;
    label couplingInterval_;
    label dragInterval_;
    ::slagdem::coupling::InteractionModel form_;
    scalar alphaMin_;
    scalar smoothingLength_;

    //- Refuse entries that are not in the list of known ones
    static void checkKnown(const dictionary& dict, const wordList& known);

public:
    //- Reads constant/couplingProperties and checks it
    explicit couplingProperties(const fvMesh& mesh);

    //- The DEM case file (relative paths are relative to the case folder)
    const fileName& demCase() const { return demCase_; }
    //- The DEM run folder (the outputs of `slagdem run`), relative to the case folder
    const fileName& demOutput() const { return demOutput_; }
    //- demCase and demOutput as absolute paths
    fileName demCasePath(const Time& runTime) const;
    fileName demOutputPath(const Time& runTime) const;
    couplingMode coupling() const { return coupling_; }
    const word& couplingName() const { return couplingModes[coupling_]; }
    //- The drag law's name (one of ::slagdem::coupling::drag_law_names())
    const word& dragLaw() const { return dragLaw_; }
    ::slagdem::coupling::VoidFractionModel voidFraction() const { return voidFraction_; }
    const word& voidFractionName() const { return voidFractionModels[voidFraction_]; }
    //- DEM steps per gas step
    label couplingInterval() const { return couplingInterval_; }
    //- DEM steps per drag evaluation (the drag is held for them; divides couplingInterval)
    label dragInterval() const { return dragInterval_; }
    ::slagdem::coupling::InteractionModel form() const { return form_; }
    const word& formName() const { return momentumForms[form_]; }
    scalar alphaMin() const { return alphaMin_; }
    //- sigma [m] of the Gaussian smoothing of the particles' solid volume (0: none)
    scalar smoothingLength() const { return smoothingLength_; }
    const dictionary& swirlDict() const { return subDict("swirl"); }

    //- The gas step of a coupled run: couplingInterval DEM steps of demDt (time.dt of the DEM
    //  case demPath). deltaT of system/controlDict (which OpenFOAM's Time and utilities read) must
    //  be that value (to round-off, relative 1e-9): otherwise a FatalIOError names the file, the
    //  entry and the value to write. Then the gas runs with exactly this value (Time::setDeltaT).
    scalar setGasTimeStep(Time& runTime, scalar demDt, const fileName& demPath) const;
};

} // namespace slagdem
} // namespace Foam

#endif
