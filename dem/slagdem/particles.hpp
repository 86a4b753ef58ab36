// Particle storage: one array per field the time loop touches (structure of arrays).
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "slagdem/vec.hpp"

namespace slagdem {

// History of a particle against a wall: tangential displacement xi [m], for the spring-type
// rolling model the rolling torque [N m], and last a flag that is 1 while in contact. Only
// particles touching a wall have one: a slot of a pool, taken when the contact starts and given
// back when it ends (a particle carries a 4-byte slot index per wall).
inline constexpr int kWallHistorySize = 7;
inline constexpr std::uint32_t kNoWallSlot = 0xffffffffu;

// What a per-particle array is for: the flags of its entry in Particles::fields.
namespace field {
inline constexpr unsigned migrated = 1u;      // moves with its particle to another process, and is gathered at the root
inline constexpr unsigned ghost = 2u;         // copied to the ghosts of its particle (in the others a ghost holds zero)
inline constexpr unsigned checkpointed = 4u;  // in checkpoints
inline constexpr unsigned derived = 8u;       // recomputed from radius and material (set_mass), never sent or stored
}  // namespace field

// The entry of one array in Particles::fields: its name and its flags (as constants, for
// `if constexpr`: a visit costs what the code written out field by field costs).
template <unsigned Flags>
struct FieldUse {
  static_assert(!(Flags & field::derived) || !(Flags & (field::migrated | field::ghost | field::checkpointed)),
                "a derived field is recomputed where it is needed, never sent or stored");
  static constexpr bool migrated = (Flags & field::migrated) != 0;
  static constexpr bool ghost = (Flags & field::ghost) != 0;
  static constexpr bool checkpointed = (Flags & field::checkpointed) != 0;
  static constexpr bool derived = (Flags & field::derived) != 0;
  const char* name;
};

// The value of a new entry of an array of T (a particle appended, a ghost without the field):
// zero (Eigen leaves a default-constructed vector uninitialised).
template <class T>
T zero_value() {
  if constexpr (std::is_same_v<T, Vec3>) return Vec3::Zero();
  else return T{};
}
// The element type of a per-particle array (of a visit's `auto& a`).
template <class A>
using element_of = typename std::remove_cvref_t<A>::value_type;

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

  // The declaration of the per-particle arrays: every one but the wall histories, once, in the
  // order of the members, with what it is for (flags in namespace field), as
  // f(FieldUse<flags>{name}, &Particles::member). Resizing, re-sorting, migration, ghosts, the
  // gathering at the root and checkpoints go through this list (for_each_field), so a new
  // per-particle field is a member above and a line here. The migrated, the ghost and the
  // checkpointed ones are sent and stored in this order (the checkpoint format v4: id to
  // touched_wall). The wall histories (a slot per particle and wall into a pool) are not plain
  // arrays: each of those operations handles them after the arrays.
  template <class F>
  static void fields(F&& f) {
    using namespace field;
    f(FieldUse<migrated | ghost | checkpointed>{"id"}, &Particles::id);
    f(FieldUse<migrated | ghost | checkpointed>{"x"}, &Particles::x);
    f(FieldUse<migrated | ghost | checkpointed>{"v"}, &Particles::v);
    f(FieldUse<migrated | ghost | checkpointed>{"omega"}, &Particles::omega);
    f(FieldUse<migrated | checkpointed>{"f"}, &Particles::f);
    f(FieldUse<migrated | checkpointed>{"torque"}, &Particles::torque);
    f(FieldUse<migrated | ghost | checkpointed>{"radius"}, &Particles::radius);
    f(FieldUse<derived>{"mass"}, &Particles::mass);
    f(FieldUse<derived>{"inv_mass"}, &Particles::inv_mass);
    f(FieldUse<derived>{"inv_inertia"}, &Particles::inv_inertia);
    f(FieldUse<migrated | ghost | checkpointed>{"material"}, &Particles::material);
    f(FieldUse<migrated | ghost | checkpointed>{"x_build"}, &Particles::x_build);
    f(FieldUse<migrated | checkpointed>{"touched_wall"}, &Particles::touched_wall);
  }
  // f(use, array) for every declared array of this set, in that order (compile-time visits).
  template <class F>
  void for_each_field(F&& f) {
    fields([&](auto use, auto member) { f(use, this->*member); });
  }
  template <class F>
  void for_each_field(F&& f) const {
    fields([&](auto use, auto member) { f(use, this->*member); });
  }

  void resize(std::size_t n, int walls) {
    resize_fields(n);
    reset_wall_history(walls);
  }
  // Every array to n particles (the new ones zero), the wall histories as they are.
  void resize_fields(std::size_t n) {
    for_each_field([n](auto, auto& a) { a.resize(n, zero_value<element_of<decltype(a)>>()); });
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
