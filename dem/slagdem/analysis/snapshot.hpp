// A particle state to analyse (a run's final_state.csv or one of its VTK frames), and the small
// reader of slagdem's own .vtp frames (VTK XML PolyData, appended raw binary, UInt64 headers).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/vec.hpp"

namespace slagdem::analysis {

// One particle state. material is the case's material index.
struct Snapshot {
  std::string source;        // file it came from
  std::int64_t step = -1;    // time step of the state (-1 unknown)
  double time = -1.0;        // s (-1 unknown)
  std::vector<std::int64_t> id;
  std::vector<Vec3> x, v, omega;
  std::vector<double> radius;
  std::vector<int> material;
  std::size_t size() const { return id.size(); }
  void reserve(std::size_t n) {
    id.reserve(n); x.reserve(n); v.reserve(n); omega.reserve(n); radius.reserve(n); material.reserve(n);
  }
  void add(std::int64_t i, const Vec3& xi, const Vec3& vi, const Vec3& wi, double r, int m) {
    id.push_back(i); x.push_back(xi); v.push_back(vi); omega.push_back(wi); radius.push_back(r); material.push_back(m);
  }
};

// A frame of a run's VTK series.
struct FrameRef {
  std::int64_t step = 0;
  double time = 0.0;   // s (step * dt)
  std::string path;    // absolute path of the .vtp
};

// Reads one .vtp written by slagdem (io::particle_vtp): points and the point arrays id, radius,
// material, velocity, omega. Accepts Float32/Float64/Int32/Int64/UInt8 arrays and UInt32/UInt64
// block headers, little endian, raw appended data. Errors are io::InputError naming the file.
Snapshot read_vtp(const std::string& path);

// The frames of a run folder (particles/frame-<step>.vtp), sorted by step; time = step * dt.
std::vector<FrameRef> list_frames(const std::string& run_dir, double dt);

// The frame whose step (by_step) or time/t* is nearest to `target`. Throws io::InputError when
// the run has no frames.
FrameRef nearest_frame(const std::vector<FrameRef>& frames, double target, bool by_step, double t_star,
                       const std::string& run_dir);

// final_state.csv of a run, read with io::read_particle_file (count from the file). Particles that
// overlap the wall (touching it) are accepted: the cylinder check of the particle-file reader is
// relaxed for this read.
Snapshot read_final_state(const std::string& path, const Case& c);

}  // namespace slagdem::analysis
