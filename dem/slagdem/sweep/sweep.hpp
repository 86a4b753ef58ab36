// `slagdem sweep`: one case run at every point of a parameter sweep, the points' metrics in one table.
//
// A sweep file (YAML) names a base case, fixed overrides and axes; each axis is a case key as
// `--set` spells it (or `case`, the case file itself) with a list of values. The points are the
// product of the axes, except axes grouped by `zip`, which advance together. Each point is a run
// folder DIR/points/<name> made by `slagdem run` in a process of its own (N at a time); the name
// is built from the axis values (`nsp-nsw-slice_seed=2`). Running the sweep again continues it:
// finished points are kept, stopped ones resume from their newest checkpoint, and a point whose
// folder holds another case (an edited base case or axis) is refused before anything runs.
// When the runs are done every point is analysed (`slagdem analyze`) and DIR/sweep.csv,
// DIR/sweep.json and the figures (tools/analysis/sweep_plots.py) are written.
// tools/analysis/README.md (Sweeps) documents the file and the outputs.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "slagdem/analysis/analyze.hpp"

namespace slagdem::sweep {

struct Axis {
  std::string key;                  // case key (`--set` path) or "case"
  std::string name;                 // in point names and sweep.csv columns
  std::vector<std::string> values;  // override values (YAML text); for "case": absolute case paths
  std::vector<std::string> labels;  // one per value, in point names
  bool replicate = false;           // seeds: the figures average over this axis
  int line = 0;                     // in the sweep file, for messages
};

struct Point {
  std::string name;                          // folder name under points/
  std::vector<std::size_t> index;            // value index per axis
  std::string case_path;                     // the base case or the `case` axis' value
  std::vector<std::string> overrides;        // `--set` texts: fixed ones, then the axes'
  std::map<std::string, std::string> label;  // axis name -> label
};

// Runs continued until K reaches a plateau: after its end a point is continued by chunk t* at a
// time until the equilibrium detector finds a plateau that started at least `after` t* before the
// run's end, or the run reaches `max` t*.
struct UntilPlateau {
  bool on = false;
  double after = 100.0, max = 2000.0, chunk = 100.0;  // t*
};

struct Spec {
  std::string path;                         // the sweep file
  std::string name;                         // the sweep's name (default: the file's stem)
  std::string base;                         // absolute path of the base case ("" with a `case` axis only)
  std::vector<std::string> fixed;           // `set:` overrides, as `--set` texts
  std::vector<Axis> axes;
  std::vector<std::vector<std::size_t>> zip_groups;  // axis indices that advance together
  std::map<std::string, std::string> reference;      // axis name -> label: K_ref is that point's max K
  double t_star = 0.0;                      // the time unit of sweep.csv and the figures (0: each run's t*)
  std::vector<double> k_star_at;            // t/t* at which sweep.csv gives K*
  std::vector<std::string> plot_metrics;    // sweep.csv columns drawn against each axis
  UntilPlateau until_plateau;
};

// Reads and checks a sweep file. Throws io::InputError ("<file>:<line>:<col>: ... at key '...'; ...").
Spec read_spec(const std::string& path);

// The points of a spec, in order (the first axis varies slowest). Throws io::InputError when two
// points would get the same name.
std::vector<Point> expand(const Spec& s);

struct Options {
  std::string out;        // sweep folder
  int jobs = 0;           // points at a time (0: the number of cores / mpi)
  int mpi = 1;            // processes per point (mpirun -np K)
  bool quiet = false;
  bool plots = true;
  bool dry_run = false;   // list the points and what would be done, run nothing
  bool table_only = false;  // sweep.csv, sweep.json and the figures of the points as they are; run nothing
  std::vector<std::string> reuse;  // sweep folders whose finished points of the same case are copied in
  std::vector<std::string> defer;  // points run or resumed after the others
  bool reanalyze = false;  // analyse every finished point again (default: only those whose stored analysis is stale)
  analysis::Options analysis;
  analysis::EquilibriumOptions equilibrium;
};

// `slagdem sweep`. Returns the exit status: 0 all points finished, 1 some point failed or the
// figures could not be made, 2 bad input (nothing run or written), 130/143 interrupted.
int sweep_command(const std::string& spec_path, const Options& o);

// Energy metrics of one run (sweep.csv): the first maximum of K (the first sample that is the
// largest within ±half_window of t/t*), the overall maximum, K and its translational part at
// chosen t/t* (linear interpolation; NaN beyond the run), all normalised by k_ref / k_ref_trans.
struct EnergyMetrics {
  double t_end = 0.0;
  double k_max = 0.0, t_k_max = 0.0;
  double k_first_max = 0.0, t_first_max = 0.0;
  std::vector<double> k_at, k_trans_at;
};
// The t/t* a run of K(t) (its own t*) must reach under an until_plateau rule; <= t.back() when done.
double plateau_end(const std::vector<double>& t, const std::vector<double>& k, const UntilPlateau& u,
                   const analysis::EquilibriumOptions& e);

EnergyMetrics energy_metrics(const analysis::EnergySeries& e, const std::vector<double>& at, double half_window = 1.0);

}  // namespace slagdem::sweep
