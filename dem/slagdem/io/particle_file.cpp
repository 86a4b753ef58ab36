#include "slagdem/io/particle_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>

#include "slagdem/io/case_reader.hpp"

namespace slagdem::io {

namespace {
constexpr const char* kColumns[] = {"id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius", "material"};
constexpr int kNumColumns = 12;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  for (auto& s : out) {
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
    while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  }
  return out;
}
}  // namespace

Particles read_particle_file(const std::string& path, const Case& c) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the particle file (particles.insertion.path)", path));
  std::string line;
  int lineno = 0;
  auto fail = [&](int col, const std::string& what) -> InputError {
    return InputError(fmt::format("{}:{}:{}: {}", path, lineno, col, what));
  };
  if (!std::getline(in, line)) {
    lineno = 1;
    throw fail(1, "empty particle file; expected the header id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material");
  }
  ++lineno;
  const std::vector<std::string> head = split(line);
  std::string expected;
  for (int k = 0; k < kNumColumns; ++k) expected += (k ? "," : "") + std::string(kColumns[k]);
  if (static_cast<int>(head.size()) != kNumColumns)
    throw fail(1, fmt::format("header has {} columns; expected exactly {}", head.size(), expected));
  for (int k = 0; k < kNumColumns; ++k)
    if (head[static_cast<std::size_t>(k)] != kColumns[k])
      throw fail(k + 1, fmt::format("header column {} is '{}', expected '{}' (header: {})", k + 1,
                                    head[static_cast<std::size_t>(k)], kColumns[k], expected));

  const bool periodic = c.domain.z_boundary == ZBoundary::periodic;
  const double lz = c.domain.z_max - c.domain.z_min;
  std::vector<std::int64_t> ids;
  std::vector<std::array<double, 11>> rows;
  std::vector<int> mats;
  std::unordered_set<std::int64_t> seen;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
    if (static_cast<int>(cells.size()) != kNumColumns)
      throw fail(1, fmt::format("row has {} values; expected {} ({})", cells.size(), kNumColumns, expected));
    std::array<double, 11> vals{};
    std::int64_t id = 0;
    for (int k = 0; k < 11; ++k) {
      const std::string& s = cells[static_cast<std::size_t>(k)];
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(s, &used);
      } catch (...) {
        used = 0;
      }
      if (used != s.size() || s.empty())
        throw fail(k + 1, fmt::format("column '{}' is '{}', not a number", kColumns[k], s));
      if (!std::isfinite(v)) throw fail(k + 1, fmt::format("column '{}' is {}, must be finite", kColumns[k], s));
      if (k == 0) {
        if (v != std::floor(v) || v < 1 || v > 4.0e9)
          throw fail(1, fmt::format("id '{}' must be an integer in [1, 4e9]", s));
        id = static_cast<std::int64_t>(v);
      }
      vals[static_cast<std::size_t>(k)] = v;
    }
    if (!seen.insert(id).second) throw fail(1, fmt::format("id {} appears twice", id));
    const double r = vals[10];
    if (!(r > 0.0)) throw fail(11, fmt::format("radius {} must be > 0", r));
    const int m = c.material_index(cells[11]);
    if (m < 0) {
      std::string names;
      for (const auto& mm : c.materials) names += (names.empty() ? "" : ", ") + mm.name;
      throw fail(12, fmt::format("material '{}' is not a material of the case ({})", cells[11], names));
    }
    // a particle may touch the wall (a saved state has wall contacts), but not overlap it by more
    // than the overlap guard allows
    const double rho = std::hypot(vals[1], vals[2]);
    const double max_overlap = c.guards.max_overlap_fraction * r;
    if (rho + r - c.domain.cylinder_radius > max_overlap)
      throw fail(2, fmt::format("particle {} at radius {:.6g} m with R = {:.3g} m is not inside the cylinder "
                                "(domain.cylinder_radius = {:g} m; a wall overlap of at most {} R is allowed)",
                                id, rho, r, c.domain.cylinder_radius, c.guards.max_overlap_fraction));
    double& z = vals[3];
    if (periodic) {
      z = c.domain.z_min + (z - c.domain.z_min) - lz * std::floor((z - c.domain.z_min) / lz);
      if (z >= c.domain.z_max) z = c.domain.z_min;
    } else if (z - r < c.domain.z_min - max_overlap || z + r > c.domain.z_max + max_overlap) {
      throw fail(4, fmt::format("particle {} at z = {:.6g} m is not between the z walls [{:g}, {:g}] m", id, z,
                                c.domain.z_min, c.domain.z_max));
    }
    ids.push_back(id);
    rows.push_back(vals);
    mats.push_back(m);
  }
  if (rows.empty()) throw fail(1, "the particle file has no particle rows");
  if (c.particles.count >= 0 && static_cast<std::int64_t>(rows.size()) != c.particles.count)
    throw InputError(fmt::format("{}: holds {} particles but the case says particles.count = {} (omit count to "
                                 "take the file's)", path, rows.size(), c.particles.count));
  Particles p;
  p.resize(rows.size(), periodic ? 1 : 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& v = rows[i];
    p.id[i] = ids[i];
    p.x[i] = Vec3(v[1], v[2], v[3]);
    p.v[i] = Vec3(v[4], v[5], v[6]);
    p.omega[i] = Vec3(v[7], v[8], v[9]);
    p.radius[i] = v[10];
    p.material[i] = mats[i];
  }
  return p;
}

}  // namespace slagdem::io
