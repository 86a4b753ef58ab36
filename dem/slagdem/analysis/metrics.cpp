#include "slagdem/analysis/metrics.hpp"
#include "slagdem/io/csv.hpp"
#include "slagdem/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include <fmt/format.h>

#include "slagdem/io/case_reader.hpp"

namespace slagdem::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Gauss-Legendre nodes and weights on [0, 1].
struct Gauss {
  static constexpr int N = 24;
  double x[N], w[N];
  Gauss() {
    for (int i = 0; i < N; ++i) {
      double z = std::cos(pi * (i + 0.75) / (N + 0.5));
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = 0.0;
        for (int k = 1; k <= N; ++k) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
        }
        dp = N * (z * p0 - p1) / (z * z - 1.0);
        const double dz = p0 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = 0.5 * (1.0 - z);
      w[i] = 1.0 / ((1.0 - z * z) * dp * dp);  // 2/((1-z^2)p'^2) on [-1,1], halved for [0,1]
    }
  }
};
const Gauss& gauss() {
  static const Gauss g;
  return g;
}

double rho_of(const Vec3& x) { return std::sqrt(x.x() * x.x() + x.y() * x.y()); }
}  // namespace

Context make_context(const Case& c, const Snapshot& s, const Options& o) {
  Context ctx;
  ctx.rc = c.domain.cylinder_radius;
  ctx.z_min = c.domain.z_min;
  ctx.z_max = c.domain.z_max;
  ctx.periodic = c.domain.z_boundary == ZBoundary::periodic;
  ctx.cutoff_radius = c.body_force.cutoff_radius;
  ctx.swirl = c.body_force.type == BodyForceType::swirl;
  for (const Material& m : c.materials) ctx.density.push_back(m.density);
  double rsum = 0.0;
  for (double r : s.radius) rsum += r;
  ctx.radius = s.size() ? rsum / static_cast<double>(s.size()) : c.particles.radius;
  ctx.diameter = 2.0 * ctx.radius;
  if (o.near_wall_width > 0.0) ctx.near_wall_width = o.near_wall_width;
  else if (ctx.swirl) ctx.near_wall_width = std::max(ctx.rc - ctx.cutoff_radius, 5.0 * ctx.diameter);
  else ctx.near_wall_width = 5.0 * ctx.diameter;
  return ctx;
}

double disc_lens_area(double a, double c, double b) {
  if (a <= 0.0 || b <= 0.0) return 0.0;
  c = std::abs(c);
  if (c >= a + b) return 0.0;
  if (c <= std::abs(b - a)) {
    const double m = std::min(a, b);
    return pi * m * m;
  }
  // Half-angles of the chord seen from each centre; lens = the two circular segments. Written to
  // stay accurate when b and c are large and close (a small sphere near a big wall): no
  // difference of large areas, and x - sin x by its series for small x.
  const double k = (a + (b - c)) * (a + (c - b)) * ((c - a) + b) * (c + a + b);
  const double y = 0.5 * std::sqrt(std::max(0.0, k)) / c;            // half chord
  const double xa = ((c - b) * (c + b) + a * a) / (2.0 * c);         // chord from the a-centre, towards 0
  const double xb = ((c - a) * (c + a) + b * b) / (2.0 * c);         // chord from the origin
  auto segment = [](double r, double half) {                         // r^2 (2h - sin 2h) / 2
    const double x = 2.0 * half;
    const double f = x < 1e-2 ? x * x * x / 6.0 * (1.0 - x * x / 20.0 * (1.0 - x * x / 42.0)) : x - std::sin(x);
    return 0.5 * r * r * f;
  };
  return segment(a, std::atan2(y, xa)) + segment(b, std::atan2(y, xb));
}

double cap_volume(double R, double h) {
  h = std::clamp(h, 0.0, 2.0 * R);
  return pi * h * h * (3.0 * R - h) / 3.0;
}

double sphere_volume_inside_cylinder(double rho_c, double R, double b) {
  if (b <= 0.0) return 0.0;
  if (rho_c + R <= b) return 4.0 / 3.0 * pi * R * R * R;
  if (rho_c - R >= b) return 0.0;
  // V = 2 * int_0^R lens(a(z), rho_c, b) dz, a(z) = sqrt(R^2 - z^2); the slice area has kinks where
  // a(z) = |b - rho_c| and a(z) = b + rho_c: integrate piecewise between them.
  std::vector<double> cuts = {0.0, R};
  for (double ak : {std::abs(b - rho_c), b + rho_c})
    if (ak > 0.0 && ak < R) cuts.push_back(std::sqrt(R * R - ak * ak));
  std::sort(cuts.begin(), cuts.end());
  const Gauss& g = gauss();
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double z0 = cuts[k], z1 = cuts[k + 1];
    if (z1 <= z0) continue;
    // z = z0 + (z1 - z0)(1 - cos(pi u))/2 clusters the nodes at both ends (the kinks)
    for (int i = 0; i < Gauss::N; ++i) {
      const double u = g.x[i];
      const double z = z0 + (z1 - z0) * 0.5 * (1.0 - std::cos(pi * u));
      const double dz = (z1 - z0) * 0.5 * pi * std::sin(pi * u);
      const double a = std::sqrt(std::max(0.0, R * R - z * z));
      sum += g.w[i] * dz * disc_lens_area(a, rho_c, b);
    }
  }
  return 2.0 * sum;
}

namespace {
// sphere volume in the shell s0 <= s < s1 (s = rc - rho)
double sphere_in_shell(double rho_c, double R, double rc, double s0, double s1) {
  const double b_out = rc - s0, b_in = rc - s1;
  if (rho_c - R >= b_out || rho_c + R <= b_in) return 0.0;
  return sphere_volume_inside_cylinder(rho_c, R, b_out) - sphere_volume_inside_cylinder(rho_c, R, b_in);
}
double shell_volume(const Context& ctx, double s0, double s1) {
  const double b_out = std::max(0.0, ctx.rc - s0), b_in = std::max(0.0, ctx.rc - s1);
  return pi * (b_out * b_out - b_in * b_in) * ctx.lz();
}
}  // namespace

double shell_solid_fraction(const Snapshot& s, const Context& ctx, double s0, double s1) {
  double v = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) v += sphere_in_shell(rho_of(s.x[i]), s.radius[i], ctx.rc, s0, s1);
  const double vol = shell_volume(ctx, s0, s1);
  return vol > 0.0 ? v / vol : 0.0;
}

std::vector<ProfileBin> radial_profiles(const Snapshot& s, const Context& ctx, int bins, double width) {
  std::vector<ProfileBin> out(static_cast<std::size_t>(std::max(0, bins)));
  std::vector<double> solid(out.size(), 0.0), speed(out.size(), 0.0), vr(out.size(), 0.0), vt(out.size(), 0.0),
      vz(out.size(), 0.0);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].s_in = static_cast<double>(k) * width;
    out[k].s_out = static_cast<double>(k + 1) * width;
    out[k].volume = shell_volume(ctx, out[k].s_in, out[k].s_out);
  }
  if (out.empty() || !(width > 0.0)) return out;
  const auto nb = static_cast<long>(out.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double rho = rho_of(s.x[i]);
    const double R = s.radius[i];
    const double si = ctx.rc - rho;
    // centre-based quantities
    const long kc = static_cast<long>(std::floor(si / width));
    if (si >= 0.0 && kc >= 0 && kc < nb) {
      ProfileBin& b = out[static_cast<std::size_t>(kc)];
      ++b.count;
      const Vec3& v = s.v[i];
      speed[static_cast<std::size_t>(kc)] += v.norm();
      if (rho > 0.0) {
        vr[static_cast<std::size_t>(kc)] += (s.x[i].x() * v.x() + s.x[i].y() * v.y()) / rho;
        vt[static_cast<std::size_t>(kc)] += (s.x[i].x() * v.y() - s.x[i].y() * v.x()) / rho;
      }
      vz[static_cast<std::size_t>(kc)] += v.z();
    }
    // volume: every bin the sphere reaches
    const long k0 = std::max(0L, static_cast<long>(std::floor((si - R) / width)));
    const long k1 = std::min(nb - 1, static_cast<long>(std::floor((si + R) / width)));
    for (long k = k0; k <= k1; ++k) {
      ProfileBin& b = out[static_cast<std::size_t>(k)];
      solid[static_cast<std::size_t>(k)] += sphere_in_shell(rho, R, ctx.rc, b.s_in, b.s_out);
    }
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    ProfileBin& b = out[k];
    b.solid_fraction = b.volume > 0.0 ? solid[k] / b.volume : 0.0;
    b.number_density = b.volume > 0.0 ? static_cast<double>(b.count) / b.volume : 0.0;
    if (b.count > 0) {
      const double c = static_cast<double>(b.count);
      b.mean_speed = speed[k] / c;
      b.mean_v_rho = vr[k] / c;
      b.mean_v_theta = vt[k] / c;
      b.mean_v_z = vz[k] / c;
    }
  }
  return out;
}

ContactGraph find_contacts(const Snapshot& s, const Context& ctx, double tol) {
  const std::size_t n = s.size();
  ContactGraph g;
  g.pair_count.assign(n, 0);
  g.touches_cylinder.assign(n, 0);
  g.plane_contacts.assign(n, 0);
  if (n == 0) return g;
  // the DEM's own neighbour search (ids 1..n in snapshot order, so each pair comes as i < j),
  // with a skin that reaches the tolerance; the exact contact test follows
  Particles p;
  p.resize(n, 0);
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = static_cast<std::int64_t>(i + 1);
    p.x[i] = s.x[i];
    p.radius[i] = s.radius[i];
    rmax = std::max(rmax, s.radius[i]);
  }
  Geometry geo;
  geo.cylinder_radius = ctx.rc;
  geo.z_min = ctx.z_min;
  geo.z_max = ctx.z_max;
  geo.periodic_z = ctx.periodic;
  NeighborList nl;
  nl.build(p, p.x, geo, std::max(0.0, tol) * rmax, 0, NeighborList::Saved{});
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = s.radius[i];
    for (std::uint32_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbors[k];
      Vec3 d = s.x[i] - s.x[j];
      d.z() = ctx.wrap_dz(d.z());
      const double reach = ri + s.radius[j] + tol * std::min(ri, s.radius[j]);
      if (d.squaredNorm() < reach * reach) {
        g.pairs.emplace_back(static_cast<std::uint32_t>(i), j);
        ++g.pair_count[i];
        ++g.pair_count[j];
      }
    }
    // walls: the same test as the DEM (dist < R)
    const double reach_w = ri * (1.0 + tol);
    if (ctx.rc - rho_of(s.x[i]) < reach_w) {
      g.touches_cylinder[i] = 1;
      ++g.cylinder_contacts;
    }
    if (!ctx.periodic) {
      if (s.x[i].z() - ctx.z_min < reach_w) ++g.plane_contacts[i];
      if (ctx.z_max - s.x[i].z() < reach_w) ++g.plane_contacts[i];
      g.plane_contact_total += g.plane_contacts[i];
    }
  }
  std::sort(g.pairs.begin(), g.pairs.end());
  return g;
}

Clusters find_clusters(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                       const std::vector<std::uint8_t>& touches_cylinder) {
  std::vector<std::uint32_t> parent(n), rank_size(n, 1);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  };
  for (const auto& [a, b] : pairs) {
    std::uint32_t ra = find(a), rb = find(b);
    if (ra == rb) continue;
    if (rank_size[ra] < rank_size[rb]) std::swap(ra, rb);
    parent[rb] = ra;
    rank_size[ra] += rank_size[rb];
  }
  Clusters c;
  c.label.assign(n, 0);
  std::vector<std::int64_t> root_label(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = find(static_cast<std::uint32_t>(i));
    if (root_label[r] < 0) {
      root_label[r] = static_cast<std::int64_t>(c.size.size());
      c.size.push_back(0);
      c.touches_wall.push_back(0);
    }
    const auto l = static_cast<std::size_t>(root_label[r]);
    c.label[i] = static_cast<std::uint32_t>(l);
    ++c.size[l];
    if (i < touches_cylinder.size() && touches_cylinder[i]) c.touches_wall[l] = 1;
  }
  return c;
}

double wall_coverage(const Snapshot& s, const Context& ctx, const std::vector<std::uint8_t>& touching,
                     int cells_per_radius) {
  const double circ = 2.0 * pi * ctx.rc;
  const double lz = ctx.lz();
  if (!(lz > 0.0) || s.size() == 0) return 0.0;
  const double h = ctx.radius / std::max(1, cells_per_radius);
  const long nu = std::max(1L, static_cast<long>(std::ceil(circ / h)));
  const long nz = std::max(1L, static_cast<long>(std::ceil(lz / h)));
  const double du = circ / static_cast<double>(nu), dz = lz / static_cast<double>(nz);
  std::vector<std::uint8_t> grid(static_cast<std::size_t>(nu * nz), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i >= touching.size() || !touching[i]) continue;
    const double R = s.radius[i];
    double theta = std::atan2(s.x[i].y(), s.x[i].x());
    if (theta < 0.0) theta += 2.0 * pi;
    const double uc = theta * ctx.rc;
    double zc = s.x[i].z() - ctx.z_min;
    if (ctx.periodic) {
      zc = std::fmod(zc, lz);
      if (zc < 0.0) zc += lz;
    }
    const long j0 = static_cast<long>(std::ceil((zc - R) / dz - 0.5));
    const long j1 = static_cast<long>(std::floor((zc + R) / dz - 0.5));
    for (long j = j0; j <= j1; ++j) {
      long jj = j;
      if (ctx.periodic) jj = ((j % nz) + nz) % nz;
      else if (j < 0 || j >= nz) continue;
      const double zj = (static_cast<double>(j) + 0.5) * dz;
      const double w2 = R * R - (zj - zc) * (zj - zc);
      if (w2 < 0.0) continue;
      const double w = std::sqrt(w2);
      const long i0 = static_cast<long>(std::ceil((uc - w) / du - 0.5));
      const long i1 = static_cast<long>(std::floor((uc + w) / du - 0.5));
      for (long k = i0; k <= i1; ++k) {
        const long kk = ((k % nu) + nu) % nu;
        grid[static_cast<std::size_t>(jj * nu + kk)] = 1;
      }
    }
  }
  const auto covered = std::count(grid.begin(), grid.end(), std::uint8_t{1});
  return static_cast<double>(covered) / static_cast<double>(grid.size());
}

// ---- impacts ----------------------------------------------------------------------------------

std::vector<Impact> read_impacts(const std::string& path) {
  std::vector<Impact> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line)) return out;

  const std::vector<std::string> head = io::split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < head.size(); ++k) col[head[k]] = k;
  for (const char* need : {"id", "time", "normal_speed", "tangential_speed"})
    if (!col.count(need)) throw io::InputError(fmt::format("{}:1: missing column '{}'", path, need));
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> c = io::split_csv_line(line);
    if (c.size() != head.size())
      throw io::InputError(fmt::format("{}:{}: {} fields, the header has {}", path, lineno, c.size(), head.size()));
    auto num = [&](const char* name, double dflt) {
      if (!col.count(name)) return dflt;
      const std::string& t = c[col[name]];
      try {
        std::size_t used = 0;
        const double v = std::stod(t, &used);
        if (used != t.size()) throw std::invalid_argument(t);
        return v;
      } catch (...) {
        throw io::InputError(fmt::format("{}:{}: column '{}' is '{}', not a number", path, lineno, name, t));
      }
    };
    Impact m;
    m.id = static_cast<std::int64_t>(num("id", 0));
    m.step = static_cast<std::int64_t>(num("step", 0));
    m.time = num("time", 0);
    m.x = num("x", 0);
    m.y = num("y", 0);
    m.z = num("z", 0);
    m.normal_speed = num("normal_speed", 0);
    m.tangential_speed = num("tangential_speed", 0);
    m.speed = num("speed", std::hypot(m.normal_speed, m.tangential_speed));
    m.angle_deg = num("angle_deg", std::atan2(m.normal_speed, m.tangential_speed) * 180.0 / pi);
    m.wall = col.count("wall") ? c[col["wall"]] : "cylinder";
    out.push_back(m);
  }
  return out;
}

Stats stats_of(std::vector<double> v) {
  Stats s;
  s.n = static_cast<std::int64_t>(v.size());
  if (v.empty()) {
    s.mean = s.std = s.min = s.median = s.max = kNaN;
    return s;
  }
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(v.size()));
  s.min = v.front();
  s.max = v.back();
  const std::size_t m = v.size() / 2;
  s.median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return s;
}

Histogram histogram(const std::vector<double>& v, double lo, double hi, int bins) {
  Histogram h;
  bins = std::max(1, bins);
  if (!(hi > lo)) hi = lo + 1.0;
  for (int k = 0; k <= bins; ++k) h.edges.push_back(lo + (hi - lo) * k / bins);
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (double x : v) {
    if (!(x >= lo) || x > hi) continue;
    long k = static_cast<long>(std::floor((x - lo) / (hi - lo) * bins));
    k = std::clamp(k, 0L, static_cast<long>(bins) - 1);
    // exact edge values go to the bin they open (floating rounding of the division aside)
    while (k > 0 && x < h.edges[static_cast<std::size_t>(k)]) --k;
    while (k + 1 < bins && x >= h.edges[static_cast<std::size_t>(k + 1)]) ++k;
    ++h.counts[static_cast<std::size_t>(k)];
  }
  return h;
}

ImpactSummary summarize_impacts(const std::vector<Impact>& m, const Options& o, double t_star) {
  ImpactSummary s;
  std::vector<double> sp, vn, vt, an, tt;
  for (const Impact& x : m) {
    ++s.n;
    if (x.wall == "cylinder") ++s.n_cylinder;
    else ++s.n_planes;
    sp.push_back(x.speed);
    vn.push_back(x.normal_speed);
    vt.push_back(x.tangential_speed);
    an.push_back(x.angle_deg);
    if (t_star > 0.0) tt.push_back(x.time / t_star);
  }
  s.speed = stats_of(sp);
  s.normal_speed = stats_of(vn);
  s.tangential_speed = stats_of(vt);
  s.angle = stats_of(an);
  s.time_tstar = stats_of(tt);
  const double vmax = sp.empty() ? 1.0 : std::max(s.speed.max, 1e-300);
  s.speed_hist = histogram(sp, 0.0, vmax, o.impact_speed_bins);
  const int abins = std::max(1, static_cast<int>(std::lround(90.0 / std::max(o.impact_angle_bin, 1e-6))));
  s.angle_hist = histogram(an, 0.0, 90.0, abins);
  return s;
}

// ---- regions and energy -----------------------------------------------------------------------

std::vector<int> regions(const Snapshot& s, const Context& ctx, const std::vector<std::uint8_t>& touching) {
  std::vector<int> r(s.size(), kRest);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i < touching.size() && touching[i]) r[i] = kWall;
    else if (ctx.rc - rho_of(s.x[i]) <= ctx.near_wall_width) r[i] = kLayer;
  }
  return r;
}

std::array<RegionEnergy, 3> energy_by_region(const Snapshot& s, const Context& ctx, const std::vector<int>& region) {
  std::array<RegionEnergy, 3> e;
  e[kWall].name = "wall";
  e[kLayer].name = "layer";
  e[kRest].name = "rest";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double R = s.radius[i];
    const auto mi = static_cast<std::size_t>(s.material[i]);
    const double rho_m = mi < ctx.density.size() ? ctx.density[mi] : 0.0;
    const double m = rho_m * 4.0 / 3.0 * pi * R * R * R;
    RegionEnergy& r = e[static_cast<std::size_t>(region[i])];
    ++r.count;
    r.translational += 0.5 * m * s.v[i].squaredNorm();
    r.rotational += 0.5 * 0.4 * m * R * R * s.omega[i].squaredNorm();
  }
  return e;
}

// ---- layer ------------------------------------------------------------------------------------

double layers_from_thickness(double h, double d) { return 1.0 + (h - d) / (std::sqrt(2.0 / 3.0) * d); }

int count_peaks(const std::vector<double>& v, double min_fraction, double valley_fraction) {
  if (v.empty()) return 0;
  const double vmax = *std::max_element(v.begin(), v.end());
  if (!(vmax > 0.0)) return 0;
  std::vector<std::size_t> peaks;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double left = k > 0 ? v[k - 1] : 0.0;
    const double right = k + 1 < v.size() ? v[k + 1] : 0.0;
    if (v[k] >= left && v[k] > right && v[k] >= min_fraction * vmax) peaks.push_back(k);
  }
  // merge neighbours not separated by a valley below valley_fraction of the smaller peak
  std::vector<std::size_t> kept;
  for (std::size_t p : peaks) {
    if (kept.empty()) {
      kept.push_back(p);
      continue;
    }
    const std::size_t q = kept.back();
    const double valley = *std::min_element(v.begin() + static_cast<long>(q), v.begin() + static_cast<long>(p) + 1);
    if (valley < valley_fraction * std::min(v[p], v[q])) kept.push_back(p);
    else if (v[p] > v[q]) kept.back() = p;
  }
  return static_cast<int>(kept.size());
}

SnapshotAnalysis analyze_snapshot(const Snapshot& s, const Context& ctx, const Options& o) {
  SnapshotAnalysis a;
  a.ctx = ctx;
  a.n = static_cast<std::int64_t>(s.size());
  const double d = ctx.diameter;
  a.profile = radial_profiles(s, ctx, o.bins, o.bin_width * d);
  a.contacts = find_contacts(s, ctx, o.contact_tolerance);
  a.clusters = find_clusters(s.size(), a.contacts.pairs, a.contacts.touches_cylinder);
  a.region = regions(s, ctx, a.contacts.touches_cylinder);
  a.energy = energy_by_region(s, ctx, a.region);

  // shares
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double rho = rho_of(s.x[i]);
    if (rho < ctx.cutoff_radius) ++a.in_body_force_region;
    if (ctx.rc - rho <= ctx.near_wall_width) ++a.in_near_wall_region;
    if (a.contacts.touches_cylinder[i]) ++a.touching_wall;
  }
  // coordination
  const double n = std::max<double>(1.0, static_cast<double>(a.n));
  a.coordination = 2.0 * static_cast<double>(a.contacts.pairs.size()) / n;
  a.wall_contacts_per_particle =
      static_cast<double>(a.contacts.cylinder_contacts + a.contacts.plane_contact_total) / n;
  double zt = 0.0;
  int zmax = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    zmax = std::max(zmax, a.contacts.pair_count[i]);
    if (a.contacts.touches_cylinder[i]) zt += a.contacts.pair_count[i];
    if (a.contacts.pair_count[i] == 0 && !a.contacts.touches_cylinder[i] && a.contacts.plane_contacts[i] == 0) ++a.rattlers;
  }
  a.coordination_touching = a.touching_wall ? zt / static_cast<double>(a.touching_wall) : 0.0;
  a.coordination_hist.assign(static_cast<std::size_t>(zmax) + 1, 0);
  for (int c : a.contacts.pair_count) ++a.coordination_hist[static_cast<std::size_t>(c)];
  if (s.size() == 0) a.coordination_hist.clear();

  // clusters
  std::map<std::int64_t, std::int64_t> hist;
  double s2 = 0.0;
  std::int64_t in_multi = 0;
  for (std::size_t c = 0; c < a.clusters.size.size(); ++c) {
    const std::int64_t sz = a.clusters.size[c];
    ++hist[sz];
    a.largest_cluster = std::max(a.largest_cluster, sz);
    s2 += static_cast<double>(sz) * static_cast<double>(sz);
    if (sz >= 2) in_multi += sz;
    if (a.clusters.touches_wall[c]) ++a.wall_connected_clusters;
  }
  a.cluster_count = static_cast<std::int64_t>(a.clusters.size.size());
  a.cluster_size_hist.assign(hist.begin(), hist.end());
  a.mean_cluster_size = a.cluster_count ? static_cast<double>(a.n) / static_cast<double>(a.cluster_count) : 0.0;
  a.weight_mean_cluster_size = a.n ? s2 / static_cast<double>(a.n) : 0.0;
  a.share_in_clusters = a.n ? static_cast<double>(in_multi) / static_cast<double>(a.n) : 0.0;

  // layer
  Layer& L = a.layer;
  std::vector<double> extent;
  double sum_conn = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double si = ctx.rc - rho_of(s.x[i]);
    if (si <= ctx.near_wall_width) extent.push_back(si + s.radius[i]);
    if (a.clusters.touches_wall[a.clusters.label[i]]) {
      ++L.connected_particles;
      sum_conn += si;
      L.extent_connected = std::max(L.extent_connected, si + s.radius[i]);
    }
  }
  L.near_wall_particles = static_cast<std::int64_t>(extent.size());
  if (!extent.empty()) {
    std::sort(extent.begin(), extent.end());
    const auto rank = static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(extent.size())));
    L.h90 = extent[std::max<std::size_t>(rank, 1) - 1];
  } else {
    L.h90 = kNaN;
  }
  L.h_connected = L.connected_particles ? 2.0 * sum_conn / static_cast<double>(L.connected_particles) : kNaN;
  if (!L.connected_particles) L.extent_connected = kNaN;
  // half-peak of the solid fraction
  L.h_half = kNaN;
  if (!a.profile.empty()) {
    std::size_t kp = 0;
    for (std::size_t k = 0; k < a.profile.size(); ++k)
      if (a.profile[k].solid_fraction > a.profile[kp].solid_fraction) kp = k;
    const double peak = a.profile[kp].solid_fraction;
    L.peak_solid_fraction = peak;
    L.peak_solid_fraction_s = 0.5 * (a.profile[kp].s_in + a.profile[kp].s_out);
    if (peak > 0.0) {
      L.h_half = a.profile.back().s_out;
      for (std::size_t k = kp + 1; k < a.profile.size(); ++k) {
        if (a.profile[k].solid_fraction < 0.5 * peak) {
          const double f0 = a.profile[k - 1].solid_fraction, f1 = a.profile[k].solid_fraction;
          const double c0 = 0.5 * (a.profile[k - 1].s_in + a.profile[k - 1].s_out);
          const double c1 = 0.5 * (a.profile[k].s_in + a.profile[k].s_out);
          L.h_half = c0 + (f0 - 0.5 * peak) / (f0 - f1) * (c1 - c0);
          L.h_half_found = true;
          break;
        }
      }
    }
  }
  L.layers_h90 = std::isfinite(L.h90) ? layers_from_thickness(L.h90, d) : kNaN;
  L.layers_half = std::isfinite(L.h_half) ? layers_from_thickness(L.h_half, d) : kNaN;
  L.layers_connected = std::isfinite(L.h_connected) ? layers_from_thickness(L.h_connected, d) : kNaN;
  std::vector<double> nd;
  for (const ProfileBin& b : a.profile)
    if (0.5 * (b.s_in + b.s_out) <= ctx.near_wall_width) nd.push_back(b.number_density);
  L.layers_peaks = count_peaks(nd);
  L.first_layer_solid_fraction = shell_solid_fraction(s, ctx, 0.0, d);
  L.first_layer_void_fraction = 1.0 - L.first_layer_solid_fraction;
  L.coverage = wall_coverage(s, ctx, a.contacts.touches_cylinder, o.coverage_cells_per_radius);
  L.azimuthal_sectors = std::max(1, static_cast<int>(std::floor(2.0 * M_PI * ctx.rc / (10.0 * d))));
  const std::vector<std::int64_t> counts = azimuthal_counts(s, ctx, L.azimuthal_sectors);
  double mean = 0.0, var = 0.0;
  for (std::int64_t c : counts) mean += static_cast<double>(c);
  mean /= static_cast<double>(counts.size());
  for (std::int64_t c : counts) var += (static_cast<double>(c) - mean) * (static_cast<double>(c) - mean);
  var /= static_cast<double>(counts.size());
  L.azimuthal_cv = mean > 0 ? std::sqrt(var) / mean : kNaN;
  L.azimuthal_cv_over_random = mean > 0 ? L.azimuthal_cv * std::sqrt(mean) : kNaN;
  return a;
}

std::vector<std::int64_t> azimuthal_counts(const Snapshot& s, const Context& ctx, int sectors) {
  std::vector<std::int64_t> counts(static_cast<std::size_t>(std::max(1, sectors)), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (ctx.rc - rho_of(s.x[i]) > ctx.near_wall_width) continue;
    double th = std::atan2(s.x[i].y(), s.x[i].x());  // (-pi, pi]
    if (th < 0) th += 2.0 * M_PI;
    auto k = static_cast<std::size_t>(th / (2.0 * M_PI) * static_cast<double>(counts.size()));
    ++counts[std::min(k, counts.size() - 1)];
  }
  return counts;
}

}  // namespace slagdem::analysis
