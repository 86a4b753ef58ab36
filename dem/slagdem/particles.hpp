// Particle storage: one array per field the time loop touches (structure of arrays).
#pragma once

#include <cstdint>
#include <vector>

#include "slagdem/vec.hpp"

namespace slagdem {

// Per-particle history against a wall: tangential displacement xi [m], for the spring-type
// rolling model the rolling torque [N m], and last a flag that is 1 while in contact.
// One such block per wall.
inline constexpr int kWallHistorySize = 7;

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
  // wall contact histories: kWallHistorySize doubles per particle per wall
  std::vector<double> wall_history;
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
    wall_history.assign(n * static_cast<std::size_t>(walls) * kWallHistorySize, 0.0);
  }

  // Mass and inertia from radius and density (solid sphere, I = 0.4 m R^2).
  void set_mass(std::size_t i, double density) {
    const double r = radius[i];
    mass[i] = density * 4.0 / 3.0 * pi * r * r * r;
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / (0.4 * mass[i] * r * r);
  }

  double* wall_hist(std::size_t i, int wall) {
    return &wall_history[(i * static_cast<std::size_t>(n_walls) + static_cast<std::size_t>(wall)) *
                         kWallHistorySize];
  }

  // Reorder every per-particle array: new index k holds old particle perm[k].
  void permute(const std::vector<std::uint32_t>& perm);
};

}  // namespace slagdem
