// Small vector type of the DEM core: Eigen's fixed 3-vector (stored unaligned, 24 bytes).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace slagdem {
using Vec3 = Eigen::Vector3d;
inline constexpr double pi = 3.14159265358979323846;
}  // namespace slagdem
