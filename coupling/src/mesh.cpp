// Structured test meshes of the coupling layer.
#include "slagdem/coupling/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slagdem::coupling {

const Processes& one_process() {
  static const Processes one;
  return one;
}

Stencil CellMesh::interpolation_stencil(const Vec3& /*x*/, CellId cell) const {
  Stencil s;
  s.cell[0] = cell;
  s.weight[0] = 1.0;
  s.size = 1;
  return s;
}

namespace {

// wrap q into [0, n) for a periodic index
int wrap(int q, int n) {
  q %= n;
  return q < 0 ? q + n : q;
}

// Position s in units of cell size measured from the first cell centre; returns the lower index and
// the weight of the upper one (held constant outside a bounded direction).
void linear_1d(double s, int n, bool periodic, int& lo, int& hi, double& t) {
  if (n == 1) {
    lo = hi = 0;
    t = 0.0;
    return;
  }
  const double f = std::floor(s);
  t = s - f;
  lo = static_cast<int>(f);
  hi = lo + 1;
  if (periodic) {
    lo = wrap(lo, n);
    hi = wrap(hi, n);
    return;
  }
  if (lo < 0) {
    lo = hi = 0;
    t = 0.0;
  } else if (hi > n - 1) {
    lo = hi = n - 1;
    t = 0.0;
  }
}

Stencil tensor_stencil(const int lo[3], const int hi[3], const double t[3],
                       const std::array<int, 3>& n) {
  Stencil s;
  for (int c = 0; c < 8; ++c) {
    const int ii = (c & 1) ? hi[0] : lo[0];
    const int jj = (c & 2) ? hi[1] : lo[1];
    const int kk = (c & 4) ? hi[2] : lo[2];
    const double w = ((c & 1) ? t[0] : 1.0 - t[0]) * ((c & 2) ? t[1] : 1.0 - t[1]) *
                     ((c & 4) ? t[2] : 1.0 - t[2]);
    s.cell[c] = ii + n[0] * (static_cast<CellId>(jj) + n[1] * static_cast<CellId>(kk));
    s.weight[c] = w;
  }
  s.size = 8;
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
CartesianMesh::CartesianMesh(const Vec3& lo, const Vec3& hi, std::array<int, 3> n,
                             std::array<bool, 3> periodic)
    : lo_(lo), hi_(hi), n_(n), periodic_(periodic) {
  for (int d = 0; d < 3; ++d) {
    if (n[d] < 1 || !(hi[d] > lo[d])) throw std::invalid_argument("CartesianMesh: need hi > lo and n >= 1");
    h_[d] = (hi[d] - lo[d]) / n[d];
  }
}

std::size_t CartesianMesh::n_cells() const {
  return static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(n_[2]);
}

double CartesianMesh::cell_volume(CellId) const { return h_[0] * h_[1] * h_[2]; }

Vec3 CartesianMesh::cell_centre(CellId c) const {
  const int i = static_cast<int>(c % n_[0]);
  const int j = static_cast<int>((c / n_[0]) % n_[1]);
  const int k = static_cast<int>(c / (static_cast<CellId>(n_[0]) * n_[1]));
  return Vec3(lo_[0] + (i + 0.5) * h_[0], lo_[1] + (j + 0.5) * h_[1], lo_[2] + (k + 0.5) * h_[2]);
}

std::vector<Vec3> CartesianMesh::periodic_translations() const {
  std::vector<Vec3> t;
  for (int d = 0; d < 3; ++d)
    if (periodic_[static_cast<std::size_t>(d)]) {
      Vec3 e = Vec3::Zero();
      e[d] = hi_[d] - lo_[d];
      t.push_back(e);
    }
  return t;
}

CellId CartesianMesh::find_cell(const Vec3& x) const {
  int q[3];
  for (int d = 0; d < 3; ++d) {
    if (!std::isfinite(x[d])) return kNoCell;
    const double s = (x[d] - lo_[d]) / h_[d];
    if (periodic_[d]) {
      q[d] = wrap(static_cast<int>(std::floor(s)), n_[d]);
    } else {
      if (x[d] < lo_[d] || x[d] > hi_[d]) return kNoCell;
      q[d] = std::min(static_cast<int>(std::floor(s)), n_[d] - 1);
    }
  }
  return index(q[0], q[1], q[2]);
}

Stencil CartesianMesh::interpolation_stencil(const Vec3& x, CellId) const {
  int lo[3], hi[3];
  double t[3];
  for (int d = 0; d < 3; ++d) linear_1d((x[d] - lo_[d]) / h_[d] - 0.5, n_[d], periodic_[d], lo[d], hi[d], t[d]);
  return tensor_stencil(lo, hi, t, n_);
}

// ---------------------------------------------------------------------------------------------
CylinderSliceMesh::CylinderSliceMesh(double radius, double z_min, double z_max, int nr, int ntheta, int nz)
    : radius_(radius), z_min_(z_min), z_max_(z_max), nr_(nr), nt_(ntheta), nz_(nz) {
  if (!(radius > 0.0) || !(z_max > z_min) || nr < 1 || ntheta < 1 || nz < 1)
    throw std::invalid_argument("CylinderSliceMesh: need radius > 0, z_max > z_min, nr, ntheta, nz >= 1");
  dr_ = radius / nr;
  dt_ = 2.0 * kPi / ntheta;
  dz_ = (z_max - z_min) / nz;
}

std::size_t CylinderSliceMesh::n_cells() const {
  return static_cast<std::size_t>(nr_) * static_cast<std::size_t>(nt_) * static_cast<std::size_t>(nz_);
}

double CylinderSliceMesh::cell_volume(CellId c) const {
  const int i = static_cast<int>(c % nr_);
  const double ri = i * dr_, ro = (i + 1 == nr_) ? radius_ : (i + 1) * dr_;
  return 0.5 * (ro * ro - ri * ri) * dt_ * dz_;
}

Vec3 CylinderSliceMesh::cell_centre(CellId c) const {
  const int i = static_cast<int>(c % nr_);
  const int j = static_cast<int>((c / nr_) % nt_);
  const int k = static_cast<int>(c / (static_cast<CellId>(nr_) * nt_));
  const double r = (i + 0.5) * dr_, th = (j + 0.5) * dt_;
  return Vec3(r * std::cos(th), r * std::sin(th), z_min_ + (k + 0.5) * dz_);
}

CellId CylinderSliceMesh::find_cell(const Vec3& x) const {
  if (!x.allFinite()) return kNoCell;
  const double r = std::hypot(x[0], x[1]);
  if (r > radius_) return kNoCell;
  const int i = std::min(static_cast<int>(r / dr_), nr_ - 1);
  double th = std::atan2(x[1], x[0]);
  if (th < 0.0) th += 2.0 * kPi;
  const int j = wrap(static_cast<int>(std::floor(th / dt_)), nt_);
  const int k = wrap(static_cast<int>(std::floor((x[2] - z_min_) / dz_)), nz_);
  return index(i, j, k);
}

Stencil CylinderSliceMesh::interpolation_stencil(const Vec3& x, CellId) const {
  const double r = std::hypot(x[0], x[1]);
  double th = std::atan2(x[1], x[0]);
  if (th < 0.0) th += 2.0 * kPi;
  int lo[3], hi[3];
  double t[3];
  linear_1d(r / dr_ - 0.5, nr_, false, lo[0], hi[0], t[0]);
  linear_1d(th / dt_ - 0.5, nt_, true, lo[1], hi[1], t[1]);
  linear_1d((x[2] - z_min_) / dz_ - 0.5, nz_, true, lo[2], hi[2], t[2]);
  return tensor_stencil(lo, hi, t, {nr_, nt_, nz_});
}

}  // namespace slagdem::coupling
