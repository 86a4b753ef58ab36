#include "slagdem/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <fmt/format.h>

#include "slagdem/neighbor.hpp"

namespace slagdem {

namespace {
// uniform in [0, 1) from 53 random bits (identical on every platform, unlike std distributions)
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// particles at rest at pos, ids 1..n, of the case's radius and material
Particles particles_at(const Case& c, const std::vector<Vec3>& pos) {
  Particles p;
  p.resize(pos.size(), c.domain.z_boundary == ZBoundary::periodic ? 1 : 3);
  const int mat = c.material_index(c.particles.material);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    p.id[i] = static_cast<std::int64_t>(i + 1);
    p.x[i] = pos[i];
    p.radius[i] = c.particles.radius;
    p.material[i] = mat;
  }
  return p;
}
}  // namespace

Particles insert_random_cylinder(const Case& c) {
  const auto n = static_cast<std::size_t>(c.particles.count);
  const double r = c.particles.radius;
  const double rins = c.particles.insertion.radius - r;  // centre radius
  const bool periodic = c.domain.z_boundary == ZBoundary::periodic;
  const double zlo = periodic ? c.domain.z_min : c.domain.z_min + r;
  const double zhi = periodic ? c.domain.z_max : c.domain.z_max - r;
  const double lz = c.domain.z_max - c.domain.z_min;
  if (rins < 0.0 || zhi < zlo)
    throw InsertionError(fmt::format("insertion region too small for particles of radius {:g} m", r));

  // bins of edge >= 2R over the insertion cylinder's bounding box
  const double d = 2.0 * r;
  const int nxy = std::max(1, static_cast<int>(std::floor(2.0 * rins / d)));
  int nz = std::max(1, static_cast<int>(std::floor(lz / d)));
  if (periodic && nz < 3) nz = 1;
  const double hxy = 2.0 * rins / nxy, hz = lz / nz;
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(nxy) * nxy * nz);
  auto bin_of = [&](const Vec3& p, int& ix, int& iy, int& iz) {
    ix = std::clamp(static_cast<int>((p.x() + rins) / hxy), 0, nxy - 1);
    iy = std::clamp(static_cast<int>((p.y() + rins) / hxy), 0, nxy - 1);
    iz = std::clamp(static_cast<int>((p.z() - c.domain.z_min) / hz), 0, nz - 1);
  };

  std::mt19937_64 rng(c.particles.insertion.seed);
  std::vector<Vec3> pos;
  pos.reserve(n);
  const double d2 = d * d;
  const int zr = nz == 1 ? 0 : 1;
  const auto max_attempts = static_cast<std::int64_t>(c.particles.insertion.max_attempts_per_particle);
  for (std::size_t k = 0; k < n; ++k) {
    bool placed = false;
    for (std::int64_t attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      // uniform in the disc by rejection from the square (keeps the sequence simple and exact)
      const double x = (2.0 * uniform01(rng) - 1.0) * rins;
      const double y = (2.0 * uniform01(rng) - 1.0) * rins;
      const double z = zlo + uniform01(rng) * (zhi - zlo);
      if (x * x + y * y > rins * rins) continue;
      const Vec3 p(x, y, z);
      int ix, iy, iz;
      bin_of(p, ix, iy, iz);
      bool ok = true;
      for (int dz = -zr; dz <= zr && ok; ++dz) {
        int jz = iz + dz;
        if (jz < 0 || jz >= nz) {
          if (!periodic) continue;
          jz = (jz + nz) % nz;
        }
        for (int dy = -1; dy <= 1 && ok; ++dy) {
          const int jy = iy + dy;
          if (jy < 0 || jy >= nxy) continue;
          for (int dx = -1; dx <= 1 && ok; ++dx) {
            const int jx = ix + dx;
            if (jx < 0 || jx >= nxy) continue;
            for (const std::uint32_t q : bins[static_cast<std::size_t>((jz * nxy + jy) * nxy + jx)]) {
              Vec3 e = p - pos[q];
              if (periodic) {
                if (e.z() > 0.5 * lz) e.z() -= lz;
                else if (e.z() < -0.5 * lz) e.z() += lz;
              }
              if (e.squaredNorm() < d2) { ok = false; break; }
            }
          }
        }
      }
      if (!ok) continue;
      bins[static_cast<std::size_t>((iz * nxy + iy) * nxy + ix)].push_back(static_cast<std::uint32_t>(pos.size()));
      pos.push_back(p);
      placed = true;
    }
    if (!placed) {
      const double vol_frac = static_cast<double>(k) * 4.0 / 3.0 * pi * r * r * r /
                              (pi * c.particles.insertion.radius * c.particles.insertion.radius * lz);
      InsertionError e(fmt::format(
          "only {} of the {} particles fit: no free place found for particle {} in {} random tries "
          "(solid fraction reached {:.3f} of the insertion cylinder of radius {:g} m). Use fewer particles, a "
          "larger particles.insertion.radius, or a larger particles.insertion.max_attempts_per_particle",
          k, n, k + 1, max_attempts, vol_frac, c.particles.insertion.radius));
      e.placed = static_cast<std::int64_t>(k);
      throw e;
    }
  }

  return particles_at(c, pos);
}

Particles insert_lattice_cylinder(const Case& c) {
  const auto n = static_cast<std::size_t>(c.particles.count);
  const double r = c.particles.radius;
  const double rho_max = c.particles.insertion.radius - r;  // centre radius
  const bool periodic = c.domain.z_boundary == ZBoundary::periodic;
  const double lz = c.domain.z_max - c.domain.z_min;
  const double d = 2.0 * r * (1.0 + 1e-12);  // (contact spacing, kept clear of round-off)
  const double height = periodic ? lz : lz - 2.0 * r;  // of the centres' range
  if (rho_max < 0.0 || height < 0.0 || n == 0)
    throw InsertionError(fmt::format("insertion region too small for particles of radius {:g} m", r));

  // the layers, spaced h between sqrt(2/3) (2R) and 2R: adjacent layers interlock (spheres of
  // neighbouring layers can meet once they move, so the start is not a stack of independent planes)
  // and, shifted by a third of the cell, do not overlap at any in-plane spacing s >= 2R (their nearest
  // sites are sqrt(h^2 + s^2 / 3) apart). Walls: h = 0.9 (2R), the stack centred in the centres' range.
  // Periodic: h = Lz / nz, nz even (shifted and unshifted layers alternate across the boundary too) and
  // h as near 0.9 (2R) as that allows.
  const double h_min = std::sqrt(2.0 / 3.0) * d * (1.0 + 1e-9);
  int nz = 1;
  double h = lz;
  if (periodic) {
    nz = std::max(2, static_cast<int>(std::ceil(lz / (0.9 * d))));
    if (nz % 2 != 0) ++nz;
    while (nz > 2 && lz / nz < h_min) nz -= 2;
    if (lz / nz < h_min) nz = 1;  // (too low a domain for two layers: one)
    h = lz / nz;
  } else {
    h = 0.9 * d;
    nz = static_cast<int>(std::floor(height / h)) + 1;
  }
  const double z_mid = 0.5 * (c.domain.z_min + c.domain.z_max);
  auto layer_z = [&](int k) {
    if (periodic) return c.domain.z_min + (k + 0.5) * h;
    return z_mid + (k - 0.5 * (nz - 1)) * h;
  };

  // the seed's rotation (within the lattice's 60-degree symmetry) and in-plane offset (in cell units)
  std::mt19937_64 rng(c.particles.insertion.seed);
  const double theta = uniform01(rng) * pi / 3.0;
  const double f1 = uniform01(rng), f2 = uniform01(rng);
  const double ct = std::cos(theta), st = std::sin(theta);
  const Vec3 e1(ct, st, 0.0), e2(0.5 * ct - 0.5 * std::sqrt(3.0) * st, 0.5 * st + 0.5 * std::sqrt(3.0) * ct, 0.0);

  // the sites of layer k within rho_max at spacing s, nearest the axis first
  auto sites = [&](double s, int k) {
    const double shift = (k % 2) / 3.0;  // adjacent layers shifted by (a1 + a2) / 3
    const double g1 = f1 + shift, g2 = f2 + shift;
    const int m = static_cast<int>(std::ceil(rho_max / (s * 0.5 * std::sqrt(3.0)))) + 2;
    std::vector<Vec3> out;
    for (int i = -m; i <= m; ++i)
      for (int j = -m; j <= m; ++j) {
        const Vec3 q = s * ((i + g1) * e1 + (j + g2) * e2);
        if (q.x() * q.x() + q.y() * q.y() <= rho_max * rho_max) out.push_back(q);
      }
    std::sort(out.begin(), out.end(), [](const Vec3& a, const Vec3& b) {
      const double ra = a.x() * a.x() + a.y() * a.y(), rb = b.x() * b.x() + b.y() * b.y();
      return ra != rb ? ra < rb : (a.x() != b.x() ? a.x() < b.x() : a.y() < b.y());
    });
    return out;
  };
  // layer k holds its share n / nz (the first n % nz layers one more)
  auto share = [&](int k) { return n / static_cast<std::size_t>(nz) + (static_cast<std::size_t>(k) < n % static_cast<std::size_t>(nz) ? 1 : 0); };
  auto fits = [&](double s) {
    for (int k = 0; k < std::min(nz, 2); ++k)  // (the layers alternate between two site patterns)
      if (sites(s, k).size() < share(k)) return false;
    return true;
  };
  if (!fits(d)) {
    const std::size_t most = sites(d, 0).size();
    throw InsertionError(fmt::format(
        "a lattice start of {} particles does not fit: {} layers of at most about {} sites each within the insertion "
        "cylinder of radius {:g} m at the contact spacing {:g} m. Use fewer particles, a larger "
        "particles.insertion.radius, or insertion type random_cylinder", n, nz, most, c.particles.insertion.radius, 2.0 * r));
  }
  // the largest spacing that fits (bisection: more spacing, fewer sites)
  double lo = d, hi = 2.0 * rho_max + 2.0 * d;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  std::vector<Vec3> pos;
  pos.reserve(n);
  for (int k = 0; k < nz; ++k) {
    const std::vector<Vec3> q = sites(lo, k);
    for (std::size_t i = 0; i < share(k); ++i) pos.push_back(Vec3(q[i].x(), q[i].y(), layer_z(k)));
  }
  return particles_at(c, pos);
}

}  // namespace slagdem
