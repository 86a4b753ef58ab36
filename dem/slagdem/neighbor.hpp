// Neighbour search: cell binning by counting sort and a Verlet list with a skin.
// Each pair is listed once, under the particle of lower id (so a pair's orientation, and the sign
// of its tangential history, never depends on the particles' storage order). The contact history
// lives in a flat array parallel to the list and is carried across rebuilds by the pair's
// (lower id, higher id) key.
#pragma once

#include <cstdint>
#include <vector>

#include "slagdem/particles.hpp"

namespace slagdem {

struct Geometry {
  double cylinder_radius = 0.02;  // m
  double z_min = 0.0, z_max = 0.001;
  bool periodic_z = true;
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

class CellGrid {
 public:
  // Bins positions into cells of edge >= cell_min over the cylinder's bounding box.
  void build(const std::vector<Vec3>& x, const Geometry& g, double cell_min);
  int nx = 0, ny = 0, nz = 0;
  double x0 = 0.0, y0 = 0.0, z0 = 0.0, hx = 0.0, hy = 0.0, hz = 0.0;
  std::vector<std::uint32_t> cell_start;  // nx*ny*nz + 1 offsets into cell_items
  std::vector<std::uint32_t> cell_items;  // particle indices, grouped by cell
  std::vector<std::uint32_t> cell_of;     // cell index of each particle
  int cell_index(const Vec3& p) const;
};

class NeighborList {
 public:
  struct Saved;
  // Rebuilds the list for positions x (one per particle of p; radius and id from p): pairs
  // closer than ri + rj + skin. Pairs found in `saved` (taken with save_history before any
  // reordering of the particles) get their history back; all others start with zero history.
  void build(const Particles& p, const std::vector<Vec3>& x, const Geometry& g, double skin, int history_size,
             const Saved& saved);
  std::size_t pair_count() const { return neighbors.size(); }

  std::vector<std::uint32_t> offsets;    // size n+1: pairs of particle i are [offsets[i], offsets[i+1])
  std::vector<std::uint32_t> neighbors;  // j of each pair
  std::vector<double> history;           // history_size doubles per pair
  int history_size = 0;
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
