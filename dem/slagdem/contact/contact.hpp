// What every contact sub-model sees: the geometry and kinematics of one contact,
// computed once per contact by the pair or wall loop.
#pragma once

#include "slagdem/vec.hpp"

namespace slagdem::contact {

struct Contact {
  Vec3 n;              // unit normal pointing from j (or the wall) towards i
  double dist = 0.0;   // centre distance (pair) or centre-to-wall distance (wall) [m]
  double delta = 0.0;  // overlap [m], > 0 in contact
  double ri = 0.0;     // radius of i [m]
  double rj = 0.0;     // radius of j [m] (0 for a wall)
  double reff = 0.0;   // R* [m]: ri rj/(ri+rj), or ri against a wall (curvature ignored)
  double meff = 0.0;   // m* [kg]: mi mj/(mi+mj), or mi against a wall
  double cri = 0.0;    // lever arm of i to the contact point, ri - delta/2 [m]
  double crj = 0.0;    // lever arm of j, rj - delta/2 [m] (0 for a wall)
  double inv_inertia_i = 0.0;  // [1/(kg m^2)]
  double inv_inertia_j = 0.0;  // 0 for a wall
  Vec3 vr;             // v_i - v_j [m/s]
  Vec3 wi;             // omega_i [rad/s]
  Vec3 wj;             // omega_j (zero for a wall)
  bool wall = false;
};

// Output of the normal model, read by the later sub-models.
struct NormalState {
  double kn = 0.0, kt = 0.0;          // stiffnesses [N/m]
  double gamman = 0.0, gammat = 0.0;  // damping coefficients [kg/s]
  double vn = 0.0;                    // (v_i - v_j).n [m/s], < 0 approaching
  double fn = 0.0;                    // normal force, elastic + damping (scalar along n) [N]
};

// Force and torques of one contact: +f on i, -f on j.
struct ContactResult {
  Vec3 f_i = Vec3::Zero();
  Vec3 torque_i = Vec3::Zero();
  Vec3 torque_j = Vec3::Zero();
};

}  // namespace slagdem::contact
