#include "slagdem/analysis/equilibrium.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace slagdem::analysis {

Equilibrium detect_equilibrium(const std::vector<double>& t, const std::vector<double>& k,
                               const EquilibriumOptions& o) {
  Equilibrium e;
  const std::size_t n = std::min(t.size(), k.size());
  if (n == 0) {
    e.reason = "no samples";
    return e;
  }
  e.k_max = *std::max_element(k.begin(), k.begin() + static_cast<long>(n));
  if (!(e.k_max > 0.0)) {
    e.reason = "the kinetic energy is never positive";
    return e;
  }
  if (!(o.window > 0.0)) {
    e.reason = "window must be > 0";
    return e;
  }
  // prefix sums of k/kmax and its square
  std::vector<double> s1(n + 1, 0.0), s2(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = k[i] / e.k_max;
    s1[i + 1] = s1[i] + x;
    s2[i + 1] = s2[i] + x * x;
  }
  const double eps = 1e-9 * std::max(1.0, std::abs(t[n - 1]));
  const double w = o.window;
  // index of the first sample with t >= v
  auto lower = [&](double v) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.begin() + static_cast<long>(n), v - eps) - t.begin());
  };
  auto upper = [&](double v) {  // first sample with t > v
    return static_cast<std::size_t>(std::upper_bound(t.begin(), t.begin() + static_cast<long>(n), v + eps) - t.begin());
  };
  struct Cand {
    std::size_t i;
    bool ok;
    double drift, cv;
  };
  std::vector<Cand> cands;
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i] + 2.0 * w > t[n - 1] + eps) break;
    const std::size_t a0 = i, a1 = lower(t[i] + w), b1 = upper(t[i] + 2.0 * w);
    const std::size_t na = a1 - a0, nb = b1 - a1;
    if (static_cast<int>(na) < o.min_samples || static_cast<int>(nb) < o.min_samples) {
      e.reason = fmt::format("windows of {} hold fewer than {} samples", w, o.min_samples);
      return e;
    }
    const double ma = (s1[a1] - s1[a0]) / static_cast<double>(na);
    const double mb = (s1[b1] - s1[a1]) / static_cast<double>(nb);
    const double nab = static_cast<double>(na + nb);
    const double mab = (s1[b1] - s1[a0]) / nab;
    const double var = std::max(0.0, (s2[b1] - s2[a0]) / nab - mab * mab);
    Cand c{i, false, std::abs(mb - ma) / std::max(ma, o.floor), std::sqrt(var) / std::max(mab, o.floor)};
    c.ok = c.drift < o.drift_tolerance && c.cv < o.cv_tolerance;
    cands.push_back(c);
  }
  if (cands.empty()) {
    e.reason = fmt::format("the history ({:.6g} .. {:.6g}) is shorter than two windows of {:.6g}", t[0], t[n - 1], w);
    return e;
  }
  if (!cands.back().ok) {
    e.drift = cands.back().drift;
    e.cv = cands.back().cv;
    e.reason = fmt::format("not stationary at the end: drift {:.3g} (limit {:g}), cv {:.3g} (limit {:g}) for the last "
                           "window pair from t = {:.4g}",
                           e.drift, o.drift_tolerance, e.cv, o.cv_tolerance, t[cands.back().i]);
    return e;
  }
  std::size_t first = cands.size() - 1;
  while (first > 0 && cands[first - 1].ok) --first;
  const std::size_t i0 = cands[first].i;
  e.reached = true;
  e.t_eq = t[i0];
  e.drift = cands[first].drift;
  e.cv = cands[first].cv;
  e.samples = static_cast<std::int64_t>(n - i0);
  const double m = (s1[n] - s1[i0]) / static_cast<double>(n - i0);
  double ss = 0.0;
  for (std::size_t i = i0; i < n; ++i) ss += (k[i] / e.k_max - m) * (k[i] / e.k_max - m);
  e.mean = m * e.k_max;
  e.std = std::sqrt(ss / static_cast<double>(n - i0)) * e.k_max;
  e.at_rest = m < o.floor;
  return e;
}

}  // namespace slagdem::analysis
