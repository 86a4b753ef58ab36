// Basic types of the OpenFOAM-free coupling layer: the DEM's particle arrays as seen by the coupling
// and the gas properties. C++17, standard library and Eigen only; no dem/ headers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace slagdem::coupling {

using Vec3 = Eigen::Vector3d;  // the DEM core stores its per-particle vectors as the same type
inline constexpr double kPi = 3.14159265358979323846;

// Index of a gas cell; kNoCell when a point is outside the mesh.
using CellId = std::int64_t;
inline constexpr CellId kNoCell = -1;

// Read-only view of the DEM's particle arrays (structure of arrays, n entries each). The coupling
// never copies or owns them; the views stay valid while the DEM does not reallocate.
struct ParticleArrays {
  std::size_t n = 0;
  const Vec3* x = nullptr;        // position [m]
  const Vec3* v = nullptr;        // velocity [m/s]
  const double* radius = nullptr; // [m]
  const double* mass = nullptr;   // [kg]
  // The particles' ids (needed on several processes, where a particle may change process inside a
  // coupling interval): 0 <= id < the number of particles of all processes.
  const std::int64_t* id = nullptr;
};

// The processes of a coupled run on several processes: each holds a part of the gas mesh and a part
// of the particles (not necessarily the same region). The coupling's per-cell arrays are then over
// the cells of the whole mesh (identical on every process), and these collectives combine what each
// process contributed. Every process must call them in the same order. The default: one process.
class Processes {
 public:
  virtual ~Processes() = default;
  virtual bool parallel() const { return false; }
  // Element-wise sum over the processes, in place; the same result on every process.
  virtual void sum(double* values, std::size_t n) const { (void)values, (void)n; }
  // Element-wise maximum over the processes, in place.
  virtual void max(std::int64_t* values, std::size_t n) const { (void)values, (void)n; }
};

// The one-process instance.
const Processes& one_process();

inline double sphere_volume(double radius) { return 4.0 / 3.0 * kPi * radius * radius * radius; }

// Gas properties (uniform). Defaults: hot syngas at gasifier pressure, an assumption of slagdem's
// reference case (not a measured value): rho_g = 5 kg/m^3, mu_g = 5e-5 Pa s.
struct GasProperties {
  double density = 5.0;     // rho_g [kg/m^3]
  double viscosity = 5e-5;  // mu_g [Pa s] (dynamic)
};

}  // namespace slagdem::coupling
