#include "slagdem/neighbor.hpp"

#include <algorithm>
#include <cmath>

namespace slagdem {

std::uint32_t CellGrid::cell_index(const Vec3& p) const {
  int ix = static_cast<int>((p.x() - x0) / hx);
  int iy = static_cast<int>((p.y() - y0) / hy);
  int iz = static_cast<int>((p.z() - z0) / hz);
  ix = std::clamp(ix, 0, nx - 1);
  iy = std::clamp(iy, 0, ny - 1);
  iz = std::clamp(iz, 0, nz - 1);
  return static_cast<std::uint32_t>((iz * ny + iy) * nx + ix);
}

void CellGrid::build(const std::vector<Vec3>& x, const Geometry& g, double cell_min, bool dense) {
  const double w = 2.0 * g.cylinder_radius;
  // cells of at least cell_min, and few enough that a cell index fits in 31 bits
  double h = cell_min;
  while ((std::floor(w / h) * std::floor(w / h) * std::max(1.0, std::floor(g.lz() / h))) > 2.0e9) h *= 1.25;
  nx = ny = std::max(1, static_cast<int>(std::floor(w / h)));
  nz = std::max(1, static_cast<int>(std::floor(g.lz() / h)));
  // a periodic direction needs at least 3 cells so that the 3 neighbouring layers are distinct;
  // with fewer, one layer holds the whole height and the minimum image does the rest
  if (g.periodic_z && nz < 3) nz = 1;
  x0 = y0 = -g.cylinder_radius;
  z0 = g.z_min;
  hx = hy = w / nx;
  hz = g.lz() / nz;
  const std::size_t n = x.size();
  const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;
  cell_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) cell_of[i] = cell_index(x[i]);
  // counting sorts (by cell or by bucket); placing from the last particle down keeps increasing order
  if (dense && ncell <= kDensePerParticle * n + kDenseExtra) {
    cell_start.assign(ncell + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i]];
    for (std::size_t c = 1; c <= ncell; ++c) cell_start[c] += cell_start[c - 1];  // ends
    cell_items.resize(n);
    for (std::size_t i = n; i-- > 0;) cell_items[--cell_start[cell_of[i]]] = static_cast<std::uint32_t>(i);
    bucket_start.clear();
    bucket_items.clear();
    return;
  }
  cell_start.clear();
  cell_items.clear();
  std::size_t nb = 1024;
  while (nb < n && nb < ncell) nb *= 2;
  bucket_mask = static_cast<std::uint32_t>(nb - 1);
  bucket_start.assign(nb + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++bucket_start[bucket(cell_of[i])];
  for (std::size_t b = 1; b <= nb; ++b) bucket_start[b] += bucket_start[b - 1];  // ends
  bucket_items.resize(n);
  for (std::size_t i = n; i-- > 0;) bucket_items[--bucket_start[bucket(cell_of[i])]] = static_cast<std::uint32_t>(i);
}

std::vector<std::uint32_t> CellGrid::by_cell() const {
  if (dense()) return cell_items;
  // stable LSD radix sort of the particle indices by cell index, 16 bits at a time
  const std::size_t n = cell_of.size();
  std::vector<std::uint32_t> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> count(1u << 16);
  for (int shift = 0; shift < 32; shift += 16) {
    std::fill(count.begin(), count.end(), 0u);
    for (const std::uint32_t i : a) ++count[(cell_of[i] >> shift) & 0xffffu];
    std::uint32_t sum = 0;
    for (std::uint32_t& c : count) {
      const std::uint32_t k = c;
      c = sum;
      sum += k;
    }
    for (const std::uint32_t i : a) b[count[(cell_of[i] >> shift) & 0xffffu]++] = i;
    a.swap(b);
  }
  return a;
}

void NeighborList::build(const Particles& p, const std::vector<Vec3>& x, const Geometry& g, double skin,
                         int hist_size, const Saved& saved, std::size_t n_owned) {
  build(p, x, g, skin, hist_size, saved, n_owned, true);
}

void NeighborList::build(const Particles& p, const std::vector<Vec3>& x, const Geometry& g, double skin,
                         int hist_size, const Saved& saved, std::size_t n_owned, bool dense_cells) {
  history_size = hist_size;
  const std::size_t n = p.size();
  if (n == 0) {  // (a process of a decomposed run may hold no particle)
    offsets.assign(1, 0);
    neighbors.clear();
    heads.clear();
    slot.clear();
    pool.clear();
    free_slots.clear();
    ++builds;
    return;
  }
  double rmax = 0.0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  grid.build(x, g, 2.0 * rmax + skin, dense_cells);

  // Calls visit(j) for each listed partner j of particle i (pairs closer than ri + rj + skin,
  // j of higher id), in a fixed order: by cell (z, y, x offsets from -1 to 1), by index within a
  // cell. With the dense grouping, the three cells of a row are one run of cell_items (the same
  // order without looking up three buckets and skipping their other cells' particles).
  const int zr = grid.nz == 1 ? 0 : 1;
  auto for_each_partner = [&](std::size_t i, auto&& visit) {
    const Vec3 xi = x[i];
    const double ri = p.radius[i];
    const std::int64_t idi = p.id[i];
    const bool ghost_i = i >= n_owned;
    const int c = static_cast<int>(grid.cell_of[i]);  // < 2^31
    const int ix = c % grid.nx, iy = (c / grid.nx) % grid.ny, iz = c / (grid.nx * grid.ny);
    auto candidate = [&](std::uint32_t j) {
      if (p.id[j] <= idi || (ghost_i && j >= n_owned)) return;
      const double ddx = xi.x() - x[j].x();
      const double ddy = xi.y() - x[j].y();
      const double ddz = g.wrap_dz(xi.z() - x[j].z());
      const double cut = ri + p.radius[j] + skin;
      if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) visit(j);
    };
    for (int dz = -zr; dz <= zr; ++dz) {
      int jz = iz + dz;
      if (jz < 0 || jz >= grid.nz) {
        if (!g.periodic_z) continue;
        jz = (jz + grid.nz) % grid.nz;
      }
      for (int dy = -1; dy <= 1; ++dy) {
        const int jy = iy + dy;
        if (jy < 0 || jy >= grid.ny) continue;
        if (grid.dense()) {
          const auto row = static_cast<std::uint32_t>((jz * grid.ny + jy) * grid.nx);
          const std::uint32_t end = grid.cell_start[row + static_cast<std::uint32_t>(std::min(ix + 1, grid.nx - 1)) + 1];
          for (std::uint32_t k = grid.cell_start[row + static_cast<std::uint32_t>(std::max(ix - 1, 0))]; k < end; ++k)
            candidate(grid.cell_items[k]);
          continue;
        }
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = ix + dx;
          if (jx < 0 || jx >= grid.nx) continue;
          const auto cc = static_cast<std::uint32_t>((jz * grid.ny + jy) * grid.nx + jx);
          const std::uint32_t b = grid.bucket(cc);
          for (std::uint32_t k = grid.bucket_start[b]; k < grid.bucket_start[b + 1]; ++k) {
            const std::uint32_t j = grid.bucket_items[k];
            if (grid.cell_of[j] == cc) candidate(j);
          }
        }
      }
    }
  };
  // one pass; the arrays keep their capacity from build to build (a list that shrank to less than
  // half of it gives the memory back)
  offsets.assign(n + 1, 0);
  neighbors.clear();
  heads.clear();
  for (std::size_t i = 0; i < n; ++i) {
    for_each_partner(i, [&](std::uint32_t j) {
      heads.push_back(static_cast<std::uint32_t>(i));
      neighbors.push_back(j);
    });
    offsets[i + 1] = static_cast<std::uint32_t>(neighbors.size());
  }
  if (2 * neighbors.size() < neighbors.capacity()) {
    neighbors.shrink_to_fit();
    heads.shrink_to_fit();
  }
  slot.assign(neighbors.size(), kNoSlot);
  pool.clear();
  free_slots.clear();
  restore_history(p, saved);
  ++builds;
}

NeighborList::Saved NeighborList::save_history(const Particles& p) const {
  Saved s;
  if (history_size == 0 || offsets.size() != p.size() + 1) return s;
  std::vector<std::pair<std::uint64_t, std::size_t>> items;
  const auto h = static_cast<std::size_t>(history_size);
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      // the last slot is the contact flag: only touching pairs carry their history over
      const double* hk = history(k);
      if (hk != nullptr && hk[h - 1] != 0.0) items.emplace_back(key(p.id[i], p.id[neighbors[k]]), k);
    }
  std::sort(items.begin(), items.end());
  s.keys.reserve(items.size());
  s.values.reserve(items.size() * h);
  for (const auto& [kk, idx] : items) {
    s.keys.push_back(kk);
    const double* hk = history(static_cast<std::uint32_t>(idx));
    s.values.insert(s.values.end(), hk, hk + h);
  }
  return s;
}

void NeighborList::restore_history(const Particles& p, const Saved& s) {
  if (s.keys.empty() || history_size == 0) return;
  const auto h = static_cast<std::size_t>(history_size);
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint64_t kk = key(p.id[i], p.id[neighbors[k]]);
      const auto it = std::lower_bound(s.keys.begin(), s.keys.end(), kk);
      if (it != s.keys.end() && *it == kk) {
        const auto src = static_cast<std::size_t>(it - s.keys.begin()) * h;
        double* hk = slot[k] == kNoSlot ? acquire(k) : history(k);
        std::copy_n(&s.values[src], h, hk);
      }
    }
}

}  // namespace slagdem
