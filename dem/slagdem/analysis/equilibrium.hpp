// Equilibrium (plateau) detection on a kinetic-energy history K(t) (tools/analysis/README.md).
//
// With k = K / max K and two adjacent windows A = [t0, t0 + W) and B = [t0 + W, t0 + 2W]:
//   drift(t0) = |mean_B - mean_A| / max(mean_A, floor)
//   cv(t0)    = std_{A u B} / max(mean_{A u B}, floor)
// t0 is stationary when drift < drift_tolerance and cv < cv_tolerance. The plateau starts at
// t_eq, the earliest t0 from which every later window start (every sample up to t_end - 2W) is
// stationary; its mean and std are those of K over t >= t_eq. `floor` (a fraction of max K)
// makes a signal that has died out (K < floor max K) count as a plateau "at rest".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace slagdem::analysis {

struct EquilibriumOptions {
  double window = 10.0;           // W, in the units of t (t/t* for slagdem runs)
  double drift_tolerance = 0.05;
  double cv_tolerance = 0.05;
  double floor = 1.0e-3;          // fraction of max K
  int min_samples = 3;            // per window
};

struct Equilibrium {
  bool reached = false;
  std::string reason;             // why not (empty when reached)
  double t_eq = 0.0;              // start of the plateau (units of t)
  double mean = 0.0, std = 0.0;   // of K over t >= t_eq (units of K)
  double k_max = 0.0;             // max K of the series
  double drift = 0.0, cv = 0.0;   // criteria at t_eq (or at the last window pair when not reached)
  std::int64_t samples = 0;       // samples in the plateau
  bool at_rest = false;           // plateau mean < floor * k_max
};

Equilibrium detect_equilibrium(const std::vector<double>& t, const std::vector<double>& k,
                               const EquilibriumOptions& o);

}  // namespace slagdem::analysis
