// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "couplingProperties.H"
#include "Time.H"
#include "OSspecific.H"

namespace Foam
{
namespace slagdem
{

const wordList couplingProperties::couplingModeNames({"none", "oneWay", "twoWay"});
const wordList couplingProperties::dragLawNames(
    {"SchillerNaumann", "DiFelice", "Gidaspow", "KochHill", "Beetstra"});
const wordList couplingProperties::voidFractionNames({"centre", "divided"});
const wordList couplingProperties::momentumFormNames({"A", "B"});
const wordList couplingProperties::swirlTypeNames({"none", "fixedForce", "meanVelocity"});
const wordList couplingProperties::entryNames(
    {"demCase", "coupling", "dragLaw", "voidFraction", "couplingInterval", "demTimeStep",
     "momentumForm", "alphaMin", "swirl", "demOutput", "dragInterval"});
const wordList couplingProperties::swirlEntryNames(
    {"type", "Utheta", "Uz", "force", "axialForce", "relaxation"});

namespace
{
// "a b c" for the messages
std::string joined(const wordList& words)
{
    std::string s;
    forAll(words, i)
    {
        if (i) s += ' ';
        s += words[i];
    }
    return s;
}
}

word couplingProperties::readChoice
(
    const dictionary& dict,
    const word& key,
    const wordList& choices
)
{
    const word value(dict.get<word>(key));
    if (!choices.found(value))
    {
        FatalIOErrorInFunction(dict)
            << "entry '" << key << "': unknown choice '" << value << "'" << nl
            << "    valid choices for " << key << ": " << joined(choices).c_str() << nl
            << exit(FatalIOError);
    }
    return value;
}

void couplingProperties::checkKnown(const dictionary& dict, const wordList& known)
{
    for (const entry& e : dict)
    {
        if (!known.found(e.keyword()))
        {
            FatalIOErrorInFunction(dict)
                << "unknown entry '" << e.keyword() << "' in " << dict.name() << nl
                << "    valid entries: " << joined(known).c_str() << nl
                << exit(FatalIOError);
        }
    }
}

couplingProperties::couplingProperties(const fvMesh& mesh)
:
    IOdictionary
    (
        IOobject
        (
            "couplingProperties",
            mesh.time().constant(),
            mesh,
            IOobject::MUST_READ,   // read once: it is checked once, before the first step
            IOobject::NO_WRITE
        )
    )
{
    const dictionary& dict = *this;
    checkKnown(dict, entryNames);

    // a missing entry is reported by OpenFOAM's own lookup ("Entry 'x' not found ...")
    demCase_ = dict.get<fileName>("demCase");
    demOutput_ = dict.get<fileName>("demOutput");
    coupling_ = couplingMode(couplingModeNames.find(readChoice(dict, "coupling", couplingModeNames)));
    dragLaw_ = readChoice(dict, "dragLaw", dragLawNames);
    voidFraction_ = readChoice(dict, "voidFraction", voidFractionNames);
    form_ = momentumForm(momentumFormNames.find(readChoice(dict, "momentumForm", momentumFormNames)));

    couplingInterval_ = dict.get<label>("couplingInterval");
    if (couplingInterval_ < 1)
    {
        FatalIOErrorInFunction(dict)
            << "entry 'couplingInterval' (DEM steps per gas step) must be an integer >= 1, not "
            << couplingInterval_ << nl << exit(FatalIOError);
    }

    dragInterval_ = dict.get<label>("dragInterval");
    if (dragInterval_ < 1 || couplingInterval_ % dragInterval_ != 0)
    {
        FatalIOErrorInFunction(dict)
            << "entry 'dragInterval' (DEM steps per drag evaluation) must be an integer >= 1"
            << " that divides couplingInterval " << couplingInterval_ << ", not "
            << dragInterval_ << nl << exit(FatalIOError);
    }

    demTimeStep_ = dict.get<scalar>("demTimeStep");
    if (!(demTimeStep_ > 0))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'demTimeStep' (the DEM time step, s) must be > 0, not " << demTimeStep_
            << nl << exit(FatalIOError);
    }

    alphaMin_ = dict.get<scalar>("alphaMin");
    if (!(alphaMin_ > 0 && alphaMin_ < 1))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'alphaMin' (the smallest gas volume fraction) must lie in (0, 1), not "
            << alphaMin_ << nl << exit(FatalIOError);
    }

    // the gas step must be exactly couplingInterval DEM steps
    const Time& runTime = mesh.time();
    const scalar gasStep = runTime.deltaTValue();
    const scalar ratio = gasStep/demTimeStep_;
    const scalar n = std::round(ratio);
    if (n < 1 || mag(ratio - n) > 1e-6*n)
    {
        FatalIOErrorInFunction(dict)
            << "entry 'demTimeStep' " << demTimeStep_
            << " s does not divide the gas time step deltaT " << gasStep
            << " s of system/controlDict (deltaT/demTimeStep = " << ratio << ")" << nl
            << "    the gas step must be a whole number (couplingInterval) of DEM steps"
            << nl << exit(FatalIOError);
    }
    if (label(n) != couplingInterval_)
    {
        FatalIOErrorInFunction(dict)
            << "entry 'couplingInterval' " << couplingInterval_
            << " does not match the gas step: deltaT " << gasStep << " s of system/controlDict is "
            << label(n) << " DEM steps of demTimeStep " << demTimeStep_ << " s" << nl
            << "    set couplingInterval " << label(n) << "; or deltaT "
            << couplingInterval_*demTimeStep_ << ";" << nl << exit(FatalIOError);
    }
    if (runTime.controlDict().lookupOrDefault<Switch>("adjustTimeStep", false))
    {
        FatalIOErrorInFunction(runTime.controlDict())
            << "entry 'adjustTimeStep' must be off: the gas step is couplingInterval DEM steps"
            << nl << exit(FatalIOError);
    }

    if (coupling_ != couplingMode::none)
    {
        fileName path(demCasePath(runTime));
        if (!isFile(path))
        {
            FatalIOErrorInFunction(dict)
                << "entry 'demCase': the DEM case file " << path << " does not exist"
                << " (coupling " << couplingName() << " needs it)" << nl << exit(FatalIOError);
        }
    }

    const dictionary& swirl = dict.subDict("swirl");
    checkKnown(swirl, swirlEntryNames);
    readChoice(swirl, "type", swirlTypeNames);
}

fileName couplingProperties::demCasePath(const Time& runTime) const
{
    fileName path(demCase_);
    path.expand();
    if (!path.isAbsolute()) path = runTime.globalPath()/path;  // the case, not processorN
    return path;
}

fileName couplingProperties::demOutputPath(const Time& runTime) const
{
    fileName path(demOutput_);
    path.expand();
    if (!path.isAbsolute()) path = runTime.globalPath()/path;  // the case, not processorN
    return path;
}

} // namespace slagdem
} // namespace Foam
