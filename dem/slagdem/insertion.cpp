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
}  // namespace

Particles insert_random_cylinder(const Case& c) {
  const auto n = static_cast<std::size_t>(c.particles.count);
  const double r = c.particles.radius;
  const double rins = c.particles.insertion.radius - r;  // centre radius
  const bool periodic = c.domain.z_boundary == ZBoundary::periodic;
  const double zlo = periodic ? c.domain.z_min : c.domain.z_min + r;
  const double zhi = periodic ? c.domain.z_max : c.domain.z_max - r;
  const double lz = c.domain.z_max - c.domain.z_min;
  const int mat = c.material_index(c.particles.material);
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

  Particles p;
  p.resize(n, c.domain.z_boundary == ZBoundary::periodic ? 1 : 3);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = static_cast<std::int64_t>(i + 1);
    p.x[i] = pos[i];
    p.radius[i] = r;
    p.material[i] = mat;
  }
  return p;
}

}  // namespace slagdem
