// slagdem — CFD–DEM of char and ash particles at the slag wall of an entrained-flow gasifier.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "couplingProperties.H"
#include "swirlDrive.H"
#include "Time.H"
#include "IFstream.H"
#include "HashTable.H"
#include "OSspecific.H"

#include <cmath>
#include <sstream>
#include <string>

namespace Foam
{
namespace slagdem
{

namespace
{

namespace cpl = ::slagdem::coupling;

// A Foam::Enum of a registry of the coupling layer (choices.hpp)
template<class E, std::size_t N>
Enum<E> enumOf(const cpl::NamedChoice<E> (&registry)[N])
{
    Enum<E> e;
    for (const auto& c : registry)
    {
        e.append({{c.value, c.name}});
    }
    return e;
}

// A Foam::Enum of names: the value of each is its position
Enum<label> enumOf(const std::vector<std::string>& names)
{
    Enum<label> e;
    for (std::size_t i = 0; i < names.size(); ++i)
    {
        e.append({{label(i), names[i].c_str()}});
    }
    return e;
}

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

// The value of entry key, which must be one of the names of choices
template<class E>
E readChoice(const dictionary& dict, const word& key, const Enum<E>& choices)
{
    const word value(dict.get<word>(key));
    if (!choices.found(value))
    {
        FatalIOErrorInFunction(dict)
            << "entry '" << key << "': unknown choice '" << value << "'" << nl
            << "    valid choices for " << key << ": " << joined(choices.names()).c_str() << nl
            << exit(FatalIOError);
    }
    return choices.get(value);
}

// The shortest decimal form of x that reads back as x (for "set deltaT ...;")
std::string exactly(const scalar x)
{
    for (int digits = 6; digits < 17; ++digits)
    {
        std::ostringstream s;
        s.precision(digits);
        s << x;
        if (std::stod(s.str()) == x) return s.str();
    }
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}


// ---- keys given twice
// OpenFOAM's reader lets the last of two entries of the same key win. The file is read here as
// OpenFOAM's tokenizer sees it (comments and strings as OpenFOAM reads them) and the keys of each
// (sub-)dictionary are collected with their lines. Directives (#include, #remove, ...) and
// $variables are stepped over: what an included file adds is not checked.

struct keyScanner
{
    Istream& is;
    const dictionary& dict;  // for the error
    const fileName& path;

    bool next(token& t)
    {
        is.read(t);
        return is.good() && t.good();
    }

    static bool isPunct(const token& t, const token::punctuationToken p)
    {
        return t.isPunctuation() && t.pToken() == p;
    }
    static bool opens(const token& t)
    {
        return isPunct(t, token::BEGIN_BLOCK) || isPunct(t, token::BEGIN_LIST)
            || isPunct(t, token::BEGIN_SQR);
    }
    static bool closes(const token& t)
    {
        return isPunct(t, token::END_BLOCK) || isPunct(t, token::END_LIST)
            || isPunct(t, token::END_SQR);
    }

    // the rest of a value that started with t, up to its ';' (the '}' of the enclosing
    // dictionary ends it too, and is put back for it)
    void skipValue(token t)
    {
        label depth = 0;
        do
        {
            if (opens(t)) ++depth;
            else if (closes(t) && depth > 0) --depth;
            else if (depth == 0 && isPunct(t, token::END_BLOCK))
            {
                is.putBack(t);
                return;
            }
            else if (depth == 0 && isPunct(t, token::END_STATEMENT)) return;
        } while (next(t));
    }

    // one argument of a directive: a token, or a bracketed group
    void skipArgument()
    {
        token t;
        if (!next(t)) return;
        if (!opens(t)) return;
        label depth = 1;
        while (depth > 0 && next(t))
        {
            if (opens(t)) ++depth;
            else if (closes(t)) --depth;
        }
    }

    // the entries of a dictionary up to its '}' (or the end of the file); scope: "" or "swirl/"
    void scan(const string& scope)
    {
        HashTable<label, string> lines;
        token t;
        while (next(t))
        {
            if (isPunct(t, token::END_BLOCK)) return;
            if (isPunct(t, token::END_STATEMENT)) continue;
            if (t.isWord() && t.wordToken().size() > 1 && t.wordToken()[0] == '#')
            {
                skipArgument();
                continue;
            }
            if (!t.isWord() && !(t.isString() && !t.isVariable() && !t.isVerbatim()))
            {
                skipValue(t);  // not a keyword ($variable, ...): the statement
                continue;
            }
            const string key(t.isWord() ? string(t.wordToken()) : t.stringToken());
            const label line = t.lineNumber();
            const auto seen = lines.cfind(key);
            if (seen.found())
            {
                FatalIOErrorInFunction(dict)
                    << "entry '" << (scope + key).c_str() << "' is given twice in "
                    << path << ": at line " << *seen << " and at line " << line << nl
                    << "    give each entry once (OpenFOAM would take the last one silently)"
                    << nl << exit(FatalIOError);
            }
            lines.insert(key, line);
            token value;
            if (!next(value)) return;
            if (isPunct(value, token::BEGIN_BLOCK))
            {
                scan(scope + key + "/");
            }
            else
            {
                skipValue(value);
            }
        }
    }
};

void checkRepeatedKeys(const dictionary& dict, const fileName& path)
{
    IFstream is(path);
    if (!is.good()) return;  // not a file of its own: nothing to scan
    keyScanner{is, dict, path}.scan("");
}

} // namespace

const Enum<couplingProperties::couplingMode> couplingProperties::couplingModes
({
    {couplingMode::none, "none"},
    {couplingMode::oneWay, "oneWay"},
    {couplingMode::twoWay, "twoWay"},
});
const Enum<label> couplingProperties::dragLaws(enumOf(cpl::drag_law_names()));
const Enum<cpl::VoidFractionModel> couplingProperties::voidFractionModels
(
    enumOf(cpl::kVoidFractionModels)
);
const Enum<cpl::InteractionModel> couplingProperties::momentumForms
(
    enumOf(cpl::kInteractionModels)
);
const wordList couplingProperties::entryNames(
    {"demCase", "coupling", "dragLaw", "voidFraction", "couplingInterval", "momentumForm",
     "alphaMin", "smoothingLength", "swirl", "demOutput", "dragInterval"});
const wordList couplingProperties::swirlEntryNames(
    {"type", "Utheta", "Uz", "force", "axialForce", "relaxation"});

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
    checkRepeatedKeys(dict, filePath());
    if (dict.found("demTimeStep", keyType::LITERAL))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'demTimeStep' is not read any more: the time step is the DEM case's"
            << " (time.dt of demCase), and the gas step is couplingInterval DEM steps of it" << nl
            << "    remove demTimeStep from " << filePath() << " (and keep deltaT of"
            << " system/controlDict = couplingInterval x time.dt)" << nl << exit(FatalIOError);
    }
    checkKnown(dict, entryNames);

    // a missing entry is reported by OpenFOAM's own lookup ("Entry 'x' not found ...")
    demCase_ = dict.get<fileName>("demCase");
    demOutput_ = dict.get<fileName>("demOutput");
    coupling_ = readChoice(dict, "coupling", couplingModes);
    dragLaw_ = dragLaws[readChoice(dict, "dragLaw", dragLaws)];
    voidFraction_ = readChoice(dict, "voidFraction", voidFractionModels);
    form_ = readChoice(dict, "momentumForm", momentumForms);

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

    alphaMin_ = dict.get<scalar>("alphaMin");
    if (!(alphaMin_ > 0 && alphaMin_ < 1))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'alphaMin' (the smallest gas volume fraction) must lie in (0, 1), not "
            << alphaMin_ << nl << exit(FatalIOError);
    }

    smoothingLength_ = dict.get<scalar>("smoothingLength");
    if (!(smoothingLength_ >= 0) || !std::isfinite(smoothingLength_))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'smoothingLength' (sigma of the particle-cell Gaussian kernel, in m)"
            << " must be a length >= 0 (0: no smoothing), not " << smoothingLength_ << nl
            << exit(FatalIOError);
    }

    const Time& runTime = mesh.time();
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
    readChoice(swirl, "type", swirlDrive::driveTypes);
}

scalar couplingProperties::setGasTimeStep
(
    Time& runTime,
    const scalar demDt,
    const fileName& demPath
) const
{
    const scalar gasDt = couplingInterval_*demDt;
    const dictionary& control = runTime.controlDict();
    const scalar deltaT = control.get<scalar>("deltaT");
    if (!(mag(deltaT - gasDt) <= 1e-9*gasDt))
    {
        FatalIOErrorInFunction(control)
            << "entry 'deltaT' " << exactly(deltaT).c_str() << " s of " << control.name()
            << " is not the gas step of the coupled case: couplingInterval "
            << couplingInterval_ << " (" << filePath() << ") DEM steps of time.dt "
            << exactly(demDt).c_str() << " s (the DEM case " << demPath << ") = "
            << exactly(gasDt).c_str() << " s" << nl
            << "    set deltaT " << exactly(gasDt).c_str() << "; in " << control.name()
            << " (the time step is the DEM case's: change time.dt there, or couplingInterval)"
            << nl << exit(FatalIOError);
    }
    runTime.setDeltaT(gasDt, false);
    return gasDt;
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
