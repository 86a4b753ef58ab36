// The DEM as the coupled gas solver sees it: a C++17-clean interface (standard library only, no
// dem/ headers, no Eigen) to a slagdem run, so that OpenFOAM-facing code, which cannot be compiled
// as C++20, can drive the C++20 DEM core. Implemented in dem_bridge.cpp inside the DEM library.
//
//   auto dem = slagdem::bridge::DemRun::open("dem.yaml");  // the case reader validates it
//   dem->create_run_folder("dem", false);                  // the folder `slagdem run` writes
//   dem->step([&](double* force) { ... });                 // one step, force[3 i + k] on particle i
//   dem->add_velocity(dv);                                  // a kick between steps
//   dem->finish();                                          // final_state.csv, summary.json, ...
//
// Particles are seen in a fixed order (by id; the DEM's re-sorting is hidden): x(), v() are 3
// doubles per particle and are current after every step.
//
// Several processes: a host that started MPI (slagdemFoam -parallel) calls join_host_mpi() before
// open(); the DEM is then decomposed among the host's processes (azimuthal sectors, as `mpirun
// slagdem run`). Each process sees its own particles, in id order; the set changes only at the
// DEM's neighbour builds, i.e. inside step()/advance(), never between a step and add_velocity().
// Every call below is then collective (all processes, same order) except the particle views.
// The external force acts as a velocity kick v += F h / m applied just before the DEM's own steps
// (contacts and velocity Verlet) of total length h, i.e. it acts for them (an operator split, first
// order in h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace slagdem::bridge {

// Bad input: the case file, its particle file or the insertion (the message is the case reader's).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A physical fault of the DEM (excessive overlap, a non-finite value, a particle through the wall).
struct PhysicalFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A read-only view of n values.
template <class T>
struct Span {
  const T* data = nullptr;
  std::size_t size = 0;
  const T& operator[](std::size_t i) const { return data[i]; }
  const T* begin() const { return data; }
  const T* end() const { return data + size; }
};

class DemRun {
 public:
  // Reads and validates the case (overrides as `slagdem run --set`), creates the particles and
  // sets the DEM up. Nothing is written. Throws InputError with the case reader's message.
  // Runs the DEM on the processes of the host's running MPI; false without MPI or with one process.
  static bool join_host_mpi();
  static int process_count();  // of the DEM (1 unless join_host_mpi found several)

  static std::unique_ptr<DemRun> open(const std::string& case_path,
                                      const std::vector<std::string>& overrides = {});
  // Continues the run folder `dir` (written by create_run_folder and checkpoint(), on any number of
  // processes) from its newest valid checkpoint: the case is the folder's case.resolved.yaml, the
  // outputs are continued as by `slagdem restart` (rows and frames after the checkpoint dropped).
  // Throws InputError (not a run folder, no usable checkpoint).
  static std::unique_ptr<DemRun> resume(const std::string& dir);
  ~DemRun();
  DemRun(const DemRun&) = delete;
  DemRun& operator=(const DemRun&) = delete;

  // --- the case
  const std::string& name() const;
  double cylinder_radius() const;  // m
  double z_min() const;            // m
  double z_max() const;            // m
  bool periodic_z() const;
  double dt() const;               // s
  std::int64_t case_steps() const; // steps of the case's time section
  bool has_body_force() const;     // body_force.type is swirl

  // --- the run folder: case.resolved.yaml, energy.csv, particles.pvd + particles/*.vtp,
  // wall_impacts.csv, checkpoints/, and at finish() final_state.csv and summary.json. An existing,
  // non-empty folder is refused (InputError) unless force. Writes the outputs of step 0.
  void create_run_folder(const std::string& dir, bool force);
  bool has_run_folder() const;

  // --- particles (this process's), fixed order
  std::size_t size() const;
  std::int64_t total_size() const;  // of all processes
  Span<double> x() const;       // 3 n [m]
  Span<double> v() const;       // 3 n [m/s]
  Span<double> radius() const;  // n [m]
  Span<double> mass() const;    // n [kg]
  Span<std::int64_t> id() const;

  // SLAGDEM_MAX_STEPS (slagdem::run_step_limit): the most DEM steps a run may take from its start,
  // for trying commands out; 0 when unset. Throws InputError for a bad value.
  static std::int64_t step_limit();
  // The host ended the run early by that limit: summary.json says so (shortened_by_max_steps).
  void mark_shortened(std::int64_t limit);

  // --- stepping
  // `steps` DEM steps with one external force. force (may be empty) is called once with the state
  // at the start (x(), v() current) and fills 3 n doubles [N]; it kicks the velocities by
  // F steps dt / m (it acts for the `steps` steps), then the DEM does its steps. The outputs the
  // DEM's schedule asks for are written at their steps.
  using ForceFunction = std::function<void(double* force)>;
  void step(const ForceFunction& force, std::int64_t steps = 1);
  // Steps without an external force.
  void advance(std::int64_t steps);
  // Adds dv (3 n doubles) to the velocities (a kick between steps).
  void add_velocity(const double* dv);
  // The momentum the particles received from step()'s forces and add_velocity() since the last
  // reset [kg m/s] (sum of m dv of the kicks as applied; of all processes).
  std::array<double, 3> external_impulse() const;
  void reset_external_impulse();

  std::int64_t step_count() const;
  double time() const;                     // s
  double kinetic_energy() const;           // J (translational + rotational)
  std::array<double, 3> momentum() const;  // kg m/s
  std::int64_t wall_impacts() const;       // particles that have touched a wall so far (all processes)

  // --- outputs (no-ops without a run folder)
  void checkpoint();  // a checkpoint now, with the outputs that must agree with it
  void write_frame();  // a particles/*.vtp frame now (added to particles.pvd)
  // The last energy row, frame and checkpoint, final_state.csv and summary.json.
  void finish();

 private:
  DemRun();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slagdem::bridge
