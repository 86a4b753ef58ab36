// Void fraction models "centre" and "divided" (see void_fraction.hpp).
#include "slagdem/coupling/void_fraction.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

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

void compute_void_fraction(const CellMesh& mesh, VoidFractionModel model, const ParticleArrays& p,
                           VoidFraction& out, const CellId* hints) {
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
