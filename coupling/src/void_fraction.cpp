// Void fraction models "centre" and "divided", and the kernel smoothing of the solid volume (see void_fraction.hpp).
#include "slagdem/coupling/void_fraction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace slagdem::coupling {

VoidFractionModel parse_void_fraction_model(const std::string& name) {
  return parse_choice(kVoidFractionModels, name, "void fraction model");
}

const char* to_string(VoidFractionModel m) { return choice_name(kVoidFractionModels, m); }

const std::vector<Vec3>& divided_unit_points() {
  static const std::vector<Vec3> points = [] {
    std::vector<Vec3> dirs;
    for (int d = 0; d < 3; ++d)
      for (int s : {-1, 1}) {
        Vec3 e = Vec3::Zero();
        e[d] = s;
        dirs.push_back(e);
      }
    for (int sx : {-1, 1})
      for (int sy : {-1, 1})
        for (int sz : {-1, 1}) dirs.push_back(Vec3(sx, sy, sz).normalized());
    std::vector<Vec3> pts;
    pts.push_back(Vec3::Zero());
    for (const double r : {std::cbrt(8.0 / 29.0), std::cbrt(22.0 / 29.0)})
      for (const Vec3& e : dirs) pts.push_back(r * e);
    return pts;
  }();
  return points;
}

KernelSmoothing::KernelSmoothing(const CellMesh& mesh, double sigma) : sigma_(sigma), n_(mesh.n_cells()) {
  if (!(sigma > 0.0) || !std::isfinite(sigma))
    throw std::invalid_argument("void fraction smoothing: the kernel width sigma must be a length > 0 [m]");
  const double cut = 3.0 * sigma, cut2 = cut * cut, inv2s2 = 1.0 / (2.0 * sigma * sigma);
  std::vector<Vec3> x(n_);
  std::vector<double> vol(n_);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t c = 0; c < n_; ++c) {
    x[c] = mesh.cell_centre(static_cast<CellId>(c));
    vol[c] = mesh.cell_volume(static_cast<CellId>(c));
    lo = lo.cwiseMin(x[c]);
    hi = hi.cwiseMax(x[c]);
  }
  // buckets of the centres, at least 3 sigma wide (wider when that would make more buckets than
  // about four per cell)
  double width = cut;
  std::array<long, 3> nb{1, 1, 1};
  for (;;) {
    long total = 1;
    for (int d = 0; d < 3; ++d) {
      nb[static_cast<std::size_t>(d)] = n_ == 0 ? 1 : std::max(1L, static_cast<long>((hi[d] - lo[d]) / width));
      total *= nb[static_cast<std::size_t>(d)];
    }
    if (total <= 4 * static_cast<long>(n_) + 64) break;
    width *= 1.26;
  }
  const Vec3 bw((hi - lo).cwiseMax(Vec3::Constant(1e-300)).cwiseQuotient(Vec3(nb[0], nb[1], nb[2])));
  auto coord = [&](double v, int d) {
    const double k = std::floor((v - lo[d]) / bw[d]);  // clamped before it is made a whole number
    return static_cast<long>(std::clamp(k, 0.0, static_cast<double>(nb[static_cast<std::size_t>(d)] - 1)));
  };
  const std::size_t n_buckets = static_cast<std::size_t>(nb[0] * nb[1] * nb[2]);
  std::vector<std::size_t> bstart(n_buckets + 1, 0), items(n_);
  std::vector<std::size_t> bucket_of(n_);
  for (std::size_t c = 0; c < n_; ++c) {
    bucket_of[c] = static_cast<std::size_t>(coord(x[c][0], 0) + nb[0] * (coord(x[c][1], 1) + nb[1] * coord(x[c][2], 2)));
    ++bstart[bucket_of[c] + 1];
  }
  for (std::size_t b = 0; b < n_buckets; ++b) bstart[b + 1] += bstart[b];
  {
    std::vector<std::size_t> fill(bstart.begin(), bstart.end() - 1);
    for (std::size_t c = 0; c < n_; ++c) items[fill[bucket_of[c]]++] = c;
  }
  // the images x_j + T: every combination of the periodic translations that can come within 3 sigma
  // (a centre is less than one period from any other along a periodic direction)
  std::vector<Vec3> images{Vec3::Zero()};
  for (const Vec3& t : mesh.periodic_translations()) {
    const double len = t.norm();
    if (!(len > 0.0)) continue;
    const int m = static_cast<int>(std::ceil(cut / len)) + 1;
    std::vector<Vec3> more;
    for (const Vec3& b : images)
      for (int k = -m; k <= m; ++k) more.push_back(b + static_cast<double>(k) * t);
    images.swap(more);
  }
  start_.assign(n_ + 1, 0);
  std::vector<double> g(n_, 0.0);
  std::vector<CellId> touched;
  for (std::size_t j = 0; j < n_; ++j) {
    touched.clear();
    for (const Vec3& t : images) {
      const Vec3 y = x[j] + t;
      if ((y - lo).minCoeff() < -cut || (y - hi).maxCoeff() > cut) continue;
      std::array<long, 3> b0{}, b1{};
      for (int d = 0; d < 3; ++d) {
        b0[static_cast<std::size_t>(d)] = coord(y[d] - cut, d);
        b1[static_cast<std::size_t>(d)] = coord(y[d] + cut, d);
      }
      for (long bz = b0[2]; bz <= b1[2]; ++bz)
        for (long by = b0[1]; by <= b1[1]; ++by)
          for (long bx = b0[0]; bx <= b1[0]; ++bx) {
            const auto b = static_cast<std::size_t>(bx + nb[0] * (by + nb[1] * bz));
            for (std::size_t q = bstart[b]; q < bstart[b + 1]; ++q) {
              const std::size_t i = items[q];
              const double d2 = (x[i] - y).squaredNorm();
              if (d2 >= cut2) continue;
              if (g[i] == 0.0) touched.push_back(static_cast<CellId>(i));
              g[i] += std::exp(-d2 * inv2s2);
            }
          }
    }
    std::sort(touched.begin(), touched.end());
    double norm = 0.0;
    for (const CellId i : touched) norm += vol[static_cast<std::size_t>(i)] * g[static_cast<std::size_t>(i)];
    for (const CellId i : touched) {
      const auto ii = static_cast<std::size_t>(i);
      row_.push_back(i);
      weight_.push_back(vol[ii] * g[ii] / norm);
      g[ii] = 0.0;
    }
    start_[j + 1] = row_.size();
  }
}

void KernelSmoothing::apply(std::vector<double>& solid_volume) const {
  if (solid_volume.size() != n_)
    throw std::invalid_argument("void fraction smoothing: a solid volume of " + std::to_string(solid_volume.size()) +
                                " cells for weights of " + std::to_string(n_));
  scratch_.assign(n_, 0.0);
  for (std::size_t j = 0; j < n_; ++j) {
    const double s = solid_volume[j];
    if (s == 0.0) continue;
    for (std::size_t k = start_[j]; k < start_[j + 1]; ++k) scratch_[static_cast<std::size_t>(row_[k])] += weight_[k] * s;
  }
  solid_volume.swap(scratch_);
}

void compute_void_fraction(const CellMesh& mesh, VoidFractionModel model, const ParticleArrays& p,
                           VoidFraction& out, const CellId* hints, const KernelSmoothing* smoothing) {
  const Processes& procs = mesh.processes();
  const std::size_t nc = mesh.n_cells();
  out.alpha.assign(nc, 1.0);
  out.solid_volume.assign(nc, 0.0);
  out.particle_cell.assign(p.n, kNoCell);
  out.reassigned_points = 0;

  // 1. the cells of the centres (on several processes: first in this process's part of the mesh,
  // then, for the rest, in the other parts)
  std::vector<Vec3> miss;
  std::vector<std::size_t> miss_of;
  for (std::size_t i = 0; i < p.n; ++i) {
    const CellId c = hints ? mesh.find_cell_near(p.x[i], hints[i]) : mesh.find_cell(p.x[i]);
    out.particle_cell[i] = c;
    if (c == kNoCell) {
      miss.push_back(p.x[i]);
      miss_of.push_back(i);
    }
  }
  std::vector<CellId> found;
  mesh.find_remote(miss, found);
  std::int64_t outside = -1;
  for (std::size_t k = 0; k < miss.size(); ++k) {
    out.particle_cell[miss_of[k]] = found[k];
    if (found[k] == kNoCell && outside < 0) outside = static_cast<std::int64_t>(miss_of[k]);
  }
  std::int64_t any_outside = outside >= 0 ? 1 : 0;
  procs.max(&any_outside, 1);  // every process stops
  if (any_outside != 0) {
    std::ostringstream s;
    if (outside >= 0) {
      const auto i = static_cast<std::size_t>(outside);
      s << "void fraction: particle " << (p.id ? p.id[i] : outside) << " at (" << p.x[i][0] << ", " << p.x[i][1]
        << ", " << p.x[i][2] << ") is outside the gas mesh";
    } else {
      s << "void fraction: a particle of another process is outside the gas mesh";
    }
    throw std::runtime_error(s.str());
  }

  // 2. the shares
  const std::vector<Vec3>& unit = divided_unit_points();
  const double n_parts = static_cast<double>(unit.size());
  miss.clear();
  miss_of.clear();
  for (std::size_t i = 0; i < p.n; ++i) {
    const CellId c = out.particle_cell[i];
    const double vp = sphere_volume(p.radius[i]);
    if (model == VoidFractionModel::Centre) {
      out.solid_volume[static_cast<std::size_t>(c)] += vp;
      continue;
    }
    const double share = vp / n_parts;
    double given = 0.0;
    for (std::size_t k = 1; k < unit.size(); ++k) {
      const Vec3 xk = p.x[i] + p.radius[i] * unit[k];
      const CellId ck = mesh.find_cell_near(xk, c);
      if (ck == kNoCell) {
        miss.push_back(xk);
        miss_of.push_back(i);
      } else {
        out.solid_volume[static_cast<std::size_t>(ck)] += share;
      }
      given += share;
    }
    out.solid_volume[static_cast<std::size_t>(c)] += vp - given;  // the centre's part: exactly the rest
  }
  if (model == VoidFractionModel::Divided) {
    mesh.find_remote(miss, found);
    for (std::size_t k = 0; k < miss.size(); ++k) {
      const std::size_t i = miss_of[k];
      CellId ck = found[k];
      if (ck == kNoCell) {  // beyond the wall: to the centre's cell
        ck = out.particle_cell[i];
        ++out.reassigned_points;
      }
      out.solid_volume[static_cast<std::size_t>(ck)] += sphere_volume(p.radius[i]) / n_parts;
    }
  }
  if (procs.parallel()) {
    procs.sum(out.solid_volume.data(), nc);
    double reassigned = static_cast<double>(out.reassigned_points);
    procs.sum(&reassigned, 1);
    out.reassigned_points = static_cast<std::size_t>(reassigned);
  }
  if (smoothing) smoothing->apply(out.solid_volume);

  out.min_alpha = 1.0;
  out.min_alpha_cell = kNoCell;
  for (std::size_t c = 0; c < nc; ++c) {
    const double a = 1.0 - out.solid_volume[c] / mesh.cell_volume(static_cast<CellId>(c));
    out.alpha[c] = a;
    if (a < out.min_alpha) {
      out.min_alpha = a;
      out.min_alpha_cell = static_cast<CellId>(c);
    }
  }
}

}  // namespace slagdem::coupling
