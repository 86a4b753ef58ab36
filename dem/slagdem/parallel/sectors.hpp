// Azimuthal sectors about the cylinder axis: the decomposition of the particles among processes.
// The swirl throws the particles outward onto the wall, so they fill an annulus (or, at the start,
// a disc) that is close to symmetric about the axis: cutting it into angular sectors balances it far
// better than slabs or a grid and keeps the boundaries short (tools/parallel/README.md has the
// measurements). Sector k holds the azimuths [lower[k], lower[k+1]) (the last one up to
// lower[0] + 2 pi); each sector spans the whole height, so the periodic z boundary needs no ghosts
// (the minimum image works inside every process as in one).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "slagdem/vec.hpp"

namespace slagdem::parallel {

struct Sectors {
  std::vector<double> lower;  // K lower azimuths [rad], ascending, lower[0] = -pi

  int count() const { return static_cast<int>(lower.size()); }
  // azimuth of x in [-pi, pi]
  static double azimuth(const Vec3& x) { return std::atan2(x.y(), x.x()); }
  // The sector that holds x.
  int owner(const Vec3& x) const;
  // Distance in the x-y plane from x to sector k (0 inside it).
  double distance(const Vec3& x, int k) const;

  // K sectors of equal angle, the first starting at -pi.
  static Sectors equal(int k);
  // K sectors with about equal numbers of particles: histogram[b] counts the particles with
  // azimuth in bin b of histogram_bins() equal bins over [-pi, pi); the boundaries are bin edges
  // at the count quantiles (each sector at least one bin wide).
  static Sectors balanced(const std::vector<std::int64_t>& histogram, int k);
  static int bin(double azimuth, int bins);
};

}  // namespace slagdem::parallel
