// Neighbour search: cell binning by counting sort and a Verlet list with a skin.
// Each pair is listed once, under the particle of lower id (so a pair's orientation, and the sign
// of its tangential history, never depends on the particles' storage order). Most listed pairs
// do not touch: a pair carries only a 4-byte slot index, and the contact history of the pairs
// that touch lives in a pool of history_size-double slots (taken when a contact starts, given
// back when it ends; compacted in list order at every build). Histories are carried across
// rebuilds by the pair's (lower id, higher id) key.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/particles.hpp"

namespace slagdem {

struct Geometry {
  double cylinder_radius = 0.02;  // m
  double z_min = 0.0, z_max = 0.001;
  bool periodic_z = true;
  // The geometry of the case's domain.
  static Geometry of(const DomainSpec& d) {
    return {d.cylinder_radius, d.z_min, d.z_max, d.z_boundary == ZBoundary::periodic};
  }
  double lz() const { return z_max - z_min; }
  // minimum-image z difference
  double wrap_dz(double dz) const {
    if (!periodic_z) return dz;
    const double l = lz();
    if (dz > 0.5 * l) dz -= l;
    else if (dz < -0.5 * l) dz += l;
    return dz;
  }
};

// Cells of edge >= cell_min over the cylinder's bounding box. Where the cells are few (at most
// kDensePerParticle per particle, plus kDenseExtra) the particles are grouped by cell, with each
// cell's start (cell_start): the cells ix-1..ix+1 of a row of cells are one run of cell_items.
// Otherwise only the particles' cells are stored: particles are grouped by bucket (cell index
// modulo a power of two near the particle count), so the memory is a few bytes per particle
// whatever the number of cells. Either way a cell's particles come in increasing index order.
class CellGrid {
 public:
  static constexpr std::size_t kDensePerParticle = 24, kDenseExtra = 1u << 16;
  // dense = false: buckets only (the dense grouping is then not built)
  void build(const std::vector<Vec3>& x, const Geometry& g, double cell_min, bool dense = true);
  bool dense() const { return !cell_start.empty(); }
  std::vector<std::uint32_t> cell_start;  // ncell + 1 offsets into cell_items (empty: buckets instead)
  std::vector<std::uint32_t> cell_items;  // particle indices by cell, increasing within a cell
  int nx = 0, ny = 0, nz = 0;
  double x0 = 0.0, y0 = 0.0, z0 = 0.0, hx = 0.0, hy = 0.0, hz = 0.0;
  std::uint32_t bucket_mask = 0;
  std::vector<std::uint32_t> bucket_start;  // bucket_mask + 2 offsets into bucket_items
  std::vector<std::uint32_t> bucket_items;  // particle indices, grouped by bucket
  std::vector<std::uint32_t> cell_of;       // cell index of each particle
  std::uint32_t bucket(std::uint32_t cell) const { return cell & bucket_mask; }
  std::uint32_t cell_index(const Vec3& p) const;
  // Particle indices sorted by cell, and by index within a cell.
  std::vector<std::uint32_t> by_cell() const;
};

class NeighborList {
 public:
  struct Saved;
  // Rebuilds the list for positions x (one per particle of p; radius and id from p): pairs
  // closer than ri + rj + skin. Pairs found in `saved` (taken with save_history before any
  // reordering of the particles) get their history back; all others start with zero history.
  // With n_owned < p.size(), particles from n_owned on are ghosts (copies of particles of other
  // processes): pairs of two ghosts are not listed.
  void build(const Particles& p, const std::vector<Vec3>& x, const Geometry& g, double skin, int history_size,
             const Saved& saved, std::size_t n_owned = static_cast<std::size_t>(-1));
  // The same with the cells' dense grouping allowed or not (CellGrid): the same list either way.
  void build(const Particles& p, const std::vector<Vec3>& x, const Geometry& g, double skin, int history_size,
             const Saved& saved, std::size_t n_owned, bool dense_cells);
  std::size_t pair_count() const { return neighbors.size(); }

  static constexpr std::uint32_t kNoSlot = 0xffffffffu;

  std::vector<std::uint32_t> offsets;    // size n+1: pairs of particle i are [offsets[i], offsets[i+1])
  std::vector<std::uint32_t> neighbors;  // j of each pair
  std::vector<std::uint32_t> heads;      // i of each pair (the force loop runs over the pairs, not the rows)
  std::vector<std::uint32_t> slot;       // history slot of each pair, kNoSlot if it has none
  std::vector<double> pool;              // history_size doubles per slot
  std::vector<std::uint32_t> free_slots; // slots given back (all zero), reused first
  int history_size = 0;

  // History of pair k, or nullptr if it has none.
  double* history(std::uint32_t k) {
    return slot[k] == kNoSlot ? nullptr : pool.data() + static_cast<std::size_t>(slot[k]) * history_size;
  }
  const double* history(std::uint32_t k) const {
    return slot[k] == kNoSlot ? nullptr : pool.data() + static_cast<std::size_t>(slot[k]) * history_size;
  }
  // Gives pair k a zeroed slot (it must have none) and returns it.
  double* acquire(std::uint32_t k) {
    std::uint32_t s;
    if (!free_slots.empty()) {
      s = free_slots.back();
      free_slots.pop_back();
    } else {
      s = static_cast<std::uint32_t>(pool.size() / static_cast<std::size_t>(history_size));
      pool.resize(pool.size() + static_cast<std::size_t>(history_size), 0.0);
    }
    slot[k] = s;
    return pool.data() + static_cast<std::size_t>(s) * history_size;
  }
  // Zeroes pair k's history and gives its slot back.
  void release(std::uint32_t k) {
    double* h = pool.data() + static_cast<std::size_t>(slot[k]) * history_size;
    std::fill(h, h + history_size, 0.0);
    free_slots.push_back(slot[k]);
    slot[k] = kNoSlot;
  }
  // Drops every pair's history (as if no pair had touched before).
  void forget_history() {
    std::fill(slot.begin(), slot.end(), kNoSlot);
    pool.clear();
    free_slots.clear();
  }
  std::size_t slots_in_use() const {
    return pool.size() / static_cast<std::size_t>(history_size > 0 ? history_size : 1) - free_slots.size();
  }
  std::int64_t builds = 0;
  CellGrid grid;

  // (key, history) of the pairs of the current list that touch (last history slot, the contact
  // flag, non-zero), sorted by key.
  struct Saved {
    std::vector<std::uint64_t> keys;
    std::vector<double> values;
  };
  Saved save_history(const Particles& p) const;
  void restore_history(const Particles& p, const Saved& s);

  static std::uint64_t key(std::int64_t id_a, std::int64_t id_b) {
    return (static_cast<std::uint64_t>(id_a) << 32) | static_cast<std::uint64_t>(id_b);
  }
};

}  // namespace slagdem
