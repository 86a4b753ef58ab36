// `slagdem analyze` (one run folder -> DIR/analysis/) and `slagdem compare` (several run folders
// -> a report folder with report.md and figures). tools/analysis/README.md documents both.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slagdem/analysis/equilibrium.hpp"
#include "slagdem/analysis/metrics.hpp"
#include "slagdem/analysis/snapshot.hpp"
#include "slagdem/case.hpp"

namespace slagdem::analysis {

struct FrameChoice {
  // wall_reached: the frame nearest the step at which the value-th particle first touched a wall
  // (runs matched by how many particles have reached the wall, whatever drives them)
  enum class Kind { final_state, step, tstar, wall_reached };
  Kind kind = Kind::final_state;
  double value = 0.0;  // step (Kind::step), t/t* (Kind::tstar) or a number of particles (Kind::wall_reached)
};

// One scalar of the comparison table (metrics.csv, analysis.json "metrics").
struct Metric {
  std::string group, key;
  double value = 0.0;
  std::string unit, description;
  bool integer = false;
};

struct EnergySeries {
  std::vector<std::int64_t> step;
  std::vector<double> time, t_over_tstar, k, k_trans, k_rot;
  std::vector<std::int64_t> pair_contacts, wall_contacts;
};
// energy.csv (columns by header name); an absent file is an empty series.
EnergySeries read_energy(const std::string& path);

struct RunAnalysis {
  std::string dir, name;
  Case config;
  double t_star = 0.0, dt = 0.0;
  FrameChoice frame;      // the state analysed
  FrameChoice requested;  // the state asked for (final_state: the last frame of an unfinished run)
  std::int64_t run_steps = -1;  // how far the run had got: the last step of its energy.csv
  std::string note;  // e.g. "no final_state.csv: analysed the last frame"
  Snapshot snap;
  Options opts;
  EquilibriumOptions eq_opts;
  SnapshotAnalysis a;
  std::vector<Impact> impacts;
  ImpactSummary imp;
  EnergySeries energy;
  Equilibrium eq;
  std::vector<Metric> metrics;
};

// Reads the run folder (case.resolved.yaml, the chosen state, wall_impacts.csv, energy.csv) and
// computes every metric. Throws io::InputError for a folder that is not a run or a bad frame choice.
// The default state is final_state.csv; a run without one (stopped by a signal or a physical fault)
// is analysed at its newest VTK frame, with a note saying so.
RunAnalysis analyze_run(const std::string& dir, const FrameChoice& frame, const Options& o,
                        const EquilibriumOptions& e);

// Writes analysis.json and the CSVs into out_dir. analysis.json's "basis" says what the analysis
// is of: the run's case (its digest) and how far the run had got, the state asked for and the
// options; `compare` analyses a run again when its stored basis is not the one it asks for. (replaced as a whole: written beside it first).
void write_analysis(const RunAnalysis& r, const std::string& out_dir);

// The rows of a metrics.csv written by write_analysis.
std::vector<Metric> read_metrics_csv(const std::string& path);

// The metrics stored in dir/analysis/ when they are of the state `frame` of the run as it is now (its
// case, its last energy row) and were made with these options; nothing when there are none or they are
// of something else. A run folder kept without its final state (a finished sweep point's committed
// record) is judged by them.
std::optional<std::vector<Metric>> stored_analysis(const std::string& dir, const FrameChoice& frame, const Options& o,
                                                   const EquilibriumOptions& e);

// `slagdem analyze`: analyse and write; prints a short summary unless quiet. Returns the exit status.
int analyze_command(const std::string& dir, const FrameChoice& frame, const Options& o, const EquilibriumOptions& e,
                    const std::string& out_dir, bool quiet);

struct CompareOptions {
  std::vector<std::string> labels;  // one per run (default: the run's name)
  std::string reference;            // label, run name or run folder (default: the run whose name has nsp-nsw)
  std::string out;                  // report folder
  bool reanalyze = false;           // analyse even runs whose analysis is of the state asked for
  FrameChoice frame;                // the state of every run to compare (default: its final state)
  bool plots = true;                // run the Python figure script
  bool quiet = false;
  Options analysis;
  EquilibriumOptions equilibrium;
};

// `slagdem compare`. Returns the exit status (1 if the figures could not be made).
int compare_command(const std::vector<std::string>& dirs, const CompareOptions& o);

// Runs a program (argv[0] a path) and waits for it: its exit status, 128 + N for signal N, 127 if it
// could not be started. The figure scripts of compare and sweep.
int run_program(const std::vector<std::string>& argv);

// Where tools/ is: $SLAGDEM_TOOLS, else the compile definition SLAGDEM_TOOLS_DIR, else the first
// tools/analysis found walking up from the executable. Empty if none.
std::string tools_dir();

}  // namespace slagdem::analysis
