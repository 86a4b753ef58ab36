#include "slagdem/io/particle_file.hpp"
#include "slagdem/io/csv.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>

#include "slagdem/io/case_reader.hpp"
#include "slagdem/neighbor.hpp"

namespace slagdem::io {

namespace {
constexpr const char* kColumns[] = {"id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius", "material"};
constexpr int kNumColumns = 12;


// Pairs that overlap by more than the overlap guard allows (a saved state has contacts, but not
// deeper ones than a run accepts); `lines` are the rows' line numbers. The pairs that overlap at
// all come from the neighbour search of the run itself (skin 0), minimum image in periodic z.
void check_pair_overlaps(const std::string& path, const Case& c, const Particles& p, const std::vector<int>& lines) {
  const Geometry g = Geometry::of(c.domain);
  NeighborList nl;
  nl.build(p, p.x, g, 0.0, 0, NeighborList::Saved{});
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbors[k];
      Vec3 d = p.x[i] - p.x[j];
      d.z() = g.wrap_dz(d.z());
      const double rmin = std::min(p.radius[i], p.radius[j]), delta = p.radius[i] + p.radius[j] - d.norm();
      if (delta > c.guards.max_overlap_fraction * rmin) {
        const std::size_t later = lines[i] > lines[j] ? i : j, earlier = later == i ? j : i;
        throw InputError(fmt::format(
            "{}:{}:1: particle id {} overlaps particle id {} (line {}) by {:.4g} m = {:.3g} R, more than "
            "guards.max_overlap_fraction = {} allows; move them apart (centres at least {:.6g} m apart)",
            path, lines[later], p.id[later], p.id[earlier], lines[earlier], delta, delta / rmin,
            c.guards.max_overlap_fraction, p.radius[i] + p.radius[j] - c.guards.max_overlap_fraction * rmin));
      }
    }
}

Particles parse_particle_stream(std::istream& in, const std::string& path, const Case& c);
}  // namespace

Particles read_particle_file(const std::string& path, const Case& c) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(fmt::format("{}: cannot open the particle file (particles.insertion.path)", path));
  return parse_particle_stream(file, path, c);  // line by line: the file is never held whole
}

Particles parse_particle_file(const std::string& text, const std::string& path, const Case& c) {
  std::istringstream in(text);
  return parse_particle_stream(in, path, c);
}

namespace {
Particles parse_particle_stream(std::istream& in, const std::string& path, const Case& c) {
  // the rows go straight into the particle arrays, sized from a first count of the lines
  std::size_t newlines = 0;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) newlines += *it == '\n' ? 1 : 0;
  in.clear();
  in.seekg(0);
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
  const std::vector<std::string> head = split_csv_line(line);
  std::string expected;
  for (int k = 0; k < kNumColumns; ++k) {
    if (k) expected += ',';
    expected += kColumns[k];
  }
  if (static_cast<int>(head.size()) != kNumColumns)
    throw fail(1, fmt::format("header has {} columns; expected exactly {}", head.size(), expected));
  for (int k = 0; k < kNumColumns; ++k)
    if (head[static_cast<std::size_t>(k)] != kColumns[k])
      throw fail(k + 1, fmt::format("header column {} is '{}', expected '{}' (header: {})", k + 1,
                                    head[static_cast<std::size_t>(k)], kColumns[k], expected));

  const bool periodic = c.domain.z_boundary == ZBoundary::periodic;
  const double lz = c.domain.z_max - c.domain.z_min;
  Particles p;
  p.resize(newlines + 1, periodic ? 1 : 3);
  std::size_t n = 0;
  std::vector<int> lines;
  lines.reserve(newlines + 1);
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split_csv_line(line);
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
    const double r = vals[10];
    if (!(r > 0.0)) throw fail(11, fmt::format("radius {} must be > 0", r));
    if (periodic && 2.0 * r > lz)  // (as the case reader refuses particles.radius)
      throw fail(11, fmt::format("particle {} of radius {} m is wider than the periodic height: its diameter {} m is more "
                                 "than domain.z_max - domain.z_min = {} m", id, r, 2.0 * r, lz));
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
      if (z >= c.domain.z_max || z < c.domain.z_min) z = c.domain.z_min;  // round-off of the wrap
    } else if (z - r < c.domain.z_min - max_overlap || z + r > c.domain.z_max + max_overlap) {
      throw fail(4, fmt::format("particle {} at z = {:.6g} m is not between the z walls [{:g}, {:g}] m", id, z,
                                c.domain.z_min, c.domain.z_max));
    }
    p.id[n] = id;
    p.x[n] = Vec3(vals[1], vals[2], vals[3]);
    p.v[n] = Vec3(vals[4], vals[5], vals[6]);
    p.omega[n] = Vec3(vals[7], vals[8], vals[9]);
    p.radius[n] = vals[10];
    p.material[n] = m;
    lines.push_back(lineno);
    ++n;
  }
  if (n == 0) throw fail(1, "the particle file has no particle rows");
  p.resize(n, periodic ? 1 : 3);
  if (c.particles.count >= 0 && static_cast<std::int64_t>(n) != c.particles.count)
    throw InputError(fmt::format("{}: particles.count = {} at key 'particles.count', but the particle file {} holds {} "
                                 "particles; omit particles.count to take the file's", c.where("particles.count"),
                                 c.particles.count, path, n));
  {  // ids distinct: the later row of a repeated id is named
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
    for (std::size_t k = 1; k < n; ++k)
      if (p.id[order[k]] == p.id[order[k - 1]]) {
        lineno = lines[order[k]];
        throw fail(1, fmt::format("id {} appears twice", p.id[order[k]]));
      }
  }
  check_pair_overlaps(path, c, p, lines);
  return p;
}
}  // namespace

}  // namespace slagdem::io
