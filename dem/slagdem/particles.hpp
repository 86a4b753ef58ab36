// Particle storage: one array per field the time loop touches (structure of arrays).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "slagdem/vec.hpp"

namespace slagdem {

// History of a particle against a wall: tangential displacement xi [m], for the spring-type
// rolling model the rolling torque [N m], and last a flag that is 1 while in contact. Only
// particles touching a wall have one: a slot of a pool, taken when the contact starts and given
// back when it ends (a particle carries a 4-byte slot index per wall).
inline constexpr int kWallHistorySize = 7;
inline constexpr std::uint32_t kNoWallSlot = 0xffffffffu;

struct Particles {
  std::vector<std::int64_t> id;   // stable identity (1-based in files), kept through re-sorting
  std::vector<Vec3> x;            // position [m]
  std::vector<Vec3> v;            // velocity [m/s]
  std::vector<Vec3> omega;        // angular velocity [rad/s]
  std::vector<Vec3> f;            // force [N]
  std::vector<Vec3> torque;       // torque [N m]
  std::vector<double> radius;     // [m]
  std::vector<double> mass;       // [kg]
  std::vector<double> inv_mass;   // [1/kg]
  std::vector<double> inv_inertia;  // 1 / (0.4 m R^2) [1/(kg m^2)]
  std::vector<int> material;      // index into the case's materials
  std::vector<Vec3> x_build;      // position at the last neighbour-list build [m]
  std::vector<std::uint8_t> touched_wall;  // 1 once the particle has touched a wall
  // wall contact histories: a slot per particle and wall (kNoWallSlot if not touching it),
  // kWallHistorySize doubles per slot in wall_pool, given-back (zeroed) slots in wall_free
  std::vector<std::uint32_t> wall_slot;
  std::vector<double> wall_pool;
  std::vector<std::uint32_t> wall_free;
  int n_walls = 0;

  std::size_t size() const { return id.size(); }

  void resize(std::size_t n, int walls) {
    n_walls = walls;
    id.resize(n);
    x.resize(n, Vec3::Zero());
    v.resize(n, Vec3::Zero());
    omega.resize(n, Vec3::Zero());
    f.resize(n, Vec3::Zero());
    torque.resize(n, Vec3::Zero());
    radius.resize(n, 0.0);
    mass.resize(n, 0.0);
    inv_mass.resize(n, 0.0);
    inv_inertia.resize(n, 0.0);
    material.resize(n, 0);
    x_build.resize(n, Vec3::Zero());
    touched_wall.resize(n, 0);
    reset_wall_history(walls);
  }

  // No particle touches a wall.
  void reset_wall_history(int walls) {
    n_walls = walls;
    wall_slot.assign(size() * static_cast<std::size_t>(walls), kNoWallSlot);
    wall_pool.clear();
    wall_free.clear();
  }

  // Mass and inertia from radius and density (solid sphere, I = 0.4 m R^2).
  void set_mass(std::size_t i, double density) {
    const double r = radius[i];
    mass[i] = density * 4.0 / 3.0 * pi * r * r * r;
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / (0.4 * mass[i] * r * r);
  }

  std::uint32_t& wall_slot_of(std::size_t i, int wall) {
    return wall_slot[i * static_cast<std::size_t>(n_walls) + static_cast<std::size_t>(wall)];
  }
  std::uint32_t wall_slot_of(std::size_t i, int wall) const {
    return wall_slot[i * static_cast<std::size_t>(n_walls) + static_cast<std::size_t>(wall)];
  }
  // Particle i's history against `wall`, or nullptr if it does not touch it.
  double* wall_hist(std::size_t i, int wall) {
    const std::uint32_t s = wall_slot_of(i, wall);
    return s == kNoWallSlot ? nullptr : &wall_pool[static_cast<std::size_t>(s) * kWallHistorySize];
  }
  const double* wall_hist(std::size_t i, int wall) const {
    const std::uint32_t s = wall_slot_of(i, wall);
    return s == kNoWallSlot ? nullptr : &wall_pool[static_cast<std::size_t>(s) * kWallHistorySize];
  }
  // Gives particle i a zeroed history against `wall` (it must have none) and returns it.
  double* wall_acquire(std::size_t i, int wall) {
    std::uint32_t s;
    if (!wall_free.empty()) {
      s = wall_free.back();
      wall_free.pop_back();
    } else {
      s = static_cast<std::uint32_t>(wall_pool.size() / kWallHistorySize);
      wall_pool.resize(wall_pool.size() + kWallHistorySize, 0.0);
    }
    wall_slot_of(i, wall) = s;
    return &wall_pool[static_cast<std::size_t>(s) * kWallHistorySize];
  }
  // Zeroes particle i's history against `wall` and gives its slot back.
  void wall_release(std::size_t i, int wall) {
    std::uint32_t& s = wall_slot_of(i, wall);
    std::fill_n(&wall_pool[static_cast<std::size_t>(s) * kWallHistorySize], kWallHistorySize, 0.0);
    wall_free.push_back(s);
    s = kNoWallSlot;
  }

  // Reorder every per-particle array: new index k holds old particle perm[k].
  void permute(const std::vector<std::uint32_t>& perm);
};

}  // namespace slagdem
