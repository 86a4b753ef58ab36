// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// constant/couplingProperties: how the gas solver slagdemFoam is coupled to the DEM, and the
// swirl drive. Every entry is read and checked when the solver starts, before its first step;
// a missing, misspelt or invalid entry stops it with an OpenFOAM FatalIOError that names the
// entry and, for a choice, the valid choices. The format is described in solver/README.md.
#ifndef slagdem_couplingProperties_H
#define slagdem_couplingProperties_H

#include "IOdictionary.H"
#include "fvMesh.H"
#include "wordList.H"
#include "Time.H"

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
    enum class momentumForm { A, B };

    //- Names of the choices, in the order of the enumerations / as offered to the coupling
    static const wordList couplingModeNames;
    static const wordList dragLawNames;
    static const wordList voidFractionNames;
    static const wordList momentumFormNames;
    static const wordList swirlTypeNames;
    //- Every top-level entry (anything else is refused as unknown)
    static const wordList entryNames;
    static const wordList swirlEntryNames;

private:
    fileName demCase_;
    fileName demOutput_;
    couplingMode coupling_;
    word dragLaw_;
    word voidFraction_;
    label couplingInterval_;
    label dragInterval_;
    scalar demTimeStep_;
    momentumForm form_;
    scalar alphaMin_;

    //- The word of entry key, which must be one of choices
    static word readChoice(const dictionary& dict, const word& key, const wordList& choices);
    //- Refuse entries that are not in the list of known ones
    static void checkKnown(const dictionary& dict, const wordList& known);

public:
    //- Reads constant/couplingProperties and checks it against the gas time step
    explicit couplingProperties(const fvMesh& mesh);

    //- The DEM case file (relative paths are relative to the case folder)
    const fileName& demCase() const { return demCase_; }
    //- The DEM run folder (the outputs of `slagdem run`), relative to the case folder
    const fileName& demOutput() const { return demOutput_; }
    //- demCase and demOutput as absolute paths
    fileName demCasePath(const Time& runTime) const;
    fileName demOutputPath(const Time& runTime) const;
    couplingMode coupling() const { return coupling_; }
    const word& couplingName() const { return couplingModeNames[label(coupling_)]; }
    const word& dragLaw() const { return dragLaw_; }
    const word& voidFraction() const { return voidFraction_; }
    //- DEM steps per gas step
    label couplingInterval() const { return couplingInterval_; }
    //- DEM steps per drag evaluation (the drag is held for them; divides couplingInterval)
    label dragInterval() const { return dragInterval_; }
    scalar demTimeStep() const { return demTimeStep_; }
    momentumForm form() const { return form_; }
    const word& formName() const { return momentumFormNames[label(form_)]; }
    scalar alphaMin() const { return alphaMin_; }
    const dictionary& swirlDict() const { return subDict("swirl"); }
};

} // namespace slagdem
} // namespace Foam

#endif
