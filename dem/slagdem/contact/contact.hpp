// What every contact sub-model sees: the geometry and kinematics of one contact,
// computed once per contact by the pair or wall loop. V is Vec3 for one contact, or
// lanes2::V3 for two at once (lane_math.hpp); N the matching number type.
#pragma once

#include "slagdem/contact/lane_math.hpp"
#include "slagdem/vec.hpp"

namespace slagdem::contact {

template <class V, class N = num_t<V>>
struct ContactT {
  V n;          // unit normal pointing from j (or the wall) towards i
  N dist{};     // centre distance (pair) or centre-to-wall distance (wall) [m]
  N delta{};    // overlap [m], > 0 in contact
  N ri{};       // radius of i [m]
  N rj{};       // radius of j [m] (0 for a wall)
  N reff{};     // R* [m]: ri rj/(ri+rj), or ri against a wall (curvature ignored)
  N meff{};     // m* [kg]: mi mj/(mi+mj), or mi against a wall
  N cri{};      // lever arm of i to the contact point, ri - delta/2 [m]
  N crj{};      // lever arm of j, rj - delta/2 [m] (0 for a wall)
  N inv_inertia_i{};  // [1/(kg m^2)]
  N inv_inertia_j{};  // 0 for a wall
  V vr;         // v_i - v_j [m/s]
  V wi;         // omega_i [rad/s]
  V wj;         // omega_j (zero for a wall)
  bool wall = false;  // (the same for both lanes)
};
using Contact = ContactT<Vec3>;

// Output of the normal model, read by the later sub-models.
template <class V, class N = num_t<V>>
struct NormalStateT {
  N kn{}, kt{};          // stiffnesses [N/m]
  N gamman{}, gammat{};  // damping coefficients [kg/s]
  N vn{};                // (v_i - v_j).n [m/s], < 0 approaching
  N fn{};                // normal force, elastic + damping (scalar along n) [N]
};
using NormalState = NormalStateT<Vec3>;

// Force and torques of one contact: +f on i, -f on j.
template <class V>
struct ContactResultT {
  V f_i = V::Zero();
  V torque_i = V::Zero();
  V torque_j = V::Zero();
};
using ContactResult = ContactResultT<Vec3>;

}  // namespace slagdem::contact
