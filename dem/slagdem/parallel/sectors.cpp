#include "slagdem/parallel/sectors.hpp"

#include <algorithm>
#include <cmath>

namespace slagdem::parallel {

int Sectors::owner(const Vec3& x) const {
  const double a = azimuth(x);
  // the last sector whose lower azimuth is <= a (lower[0] = -pi <= every azimuth)
  const auto it = std::upper_bound(lower.begin() + 1, lower.end(), a);
  return static_cast<int>(it - lower.begin()) - 1;
}

namespace {
// distance in x-y from p to the ray from the axis at azimuth t
double ray_distance(double px, double py, double t) {
  const double ux = std::cos(t), uy = std::sin(t);
  const double along = px * ux + py * uy;
  if (along <= 0.0) return std::hypot(px, py);
  return std::fabs(px * uy - py * ux);
}
}  // namespace

double Sectors::distance(const Vec3& x, int k) const {
  if (owner(x) == k) return 0.0;
  const int n = count();
  const double a = lower[static_cast<std::size_t>(k)];
  const double b = k + 1 < n ? lower[static_cast<std::size_t>(k) + 1] : lower[0] + 2.0 * pi;
  // outside the sector the nearest point of it is on one of its two boundary rays
  return std::min(ray_distance(x.x(), x.y(), a), ray_distance(x.x(), x.y(), b));
}

Sectors Sectors::equal(int k) {
  Sectors s;
  for (int i = 0; i < k; ++i) s.lower.push_back(-pi + 2.0 * pi * i / k);
  return s;
}

int Sectors::bin(double a, int bins) {
  const int b = static_cast<int>(std::floor((a + pi) / (2.0 * pi) * bins));
  return std::clamp(b, 0, bins - 1);
}

Sectors Sectors::balanced(const std::vector<std::int64_t>& histogram, int k) {
  const int bins = static_cast<int>(histogram.size());
  std::int64_t total = 0;
  for (const std::int64_t c : histogram) total += c;
  if (total == 0 || k <= 1 || bins < k) return equal(k);
  auto h = [&](int b) { return static_cast<double>(histogram[static_cast<std::size_t>(b)]); };
  Sectors s;
  s.lower.push_back(-pi);
  double below = 0.0;  // particles in bins [0, b)
  int b = 0, prev = 0;
  for (int i = 1; i < k; ++i) {
    const double target = static_cast<double>(total) * i / k;
    while (b < bins && below + h(b) <= target) below += h(b++);
    // below <= target < below + h(b): the nearer of the edges b and b + 1
    if (b < bins && below + h(b) - target < target - below) below += h(b++);
    // each sector at least one bin wide
    const int edge = std::clamp(b, prev + 1, bins - (k - i));
    while (b < edge) below += h(b++);
    while (b > edge) below -= h(--b);
    s.lower.push_back(-pi + 2.0 * pi * edge / bins);
    prev = edge;
  }
  return s;
}

}  // namespace slagdem::parallel
