// Run-folder outputs (the contract: docs/outputs.md): energy.csv, final_state.csv, the ParaView
// series particles.pvd + particles/*.vtp, summary.json. Files are written to a temporary name
// and renamed into place, so a reader never sees half a file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/errors.hpp"
#include "slagdem/system.hpp"

namespace slagdem::io {

namespace fs = std::filesystem;

// An output that could not be written (slagdem/errors.hpp): the command exits with status 4.
using slagdem::OutputError;

// A file written through `path.tmp` (in 64 KiB pieces) and made durable by commit(): fsync,
// rename, fsync of the folder, so that `path` is either the old file or the complete new one,
// also after a crash. If commit() is never reached, the temporary file is removed and `path` is
// untouched. Throws OutputError.
class AtomicFile {
 public:
  explicit AtomicFile(const fs::path& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(const char* data, std::size_t n);
  void write(std::string_view s) { write(s.data(), s.size()); }
  void commit();
  // Writes out what is buffered and fsyncs the temporary file (no rename).
  void flush_to_disk();

 private:
  static constexpr std::size_t kBuffer = 1u << 16;
  void flush_buffer();
  OutputError fail() const;
  fs::path path_, tmp_;
  int fd_ = -1;
  std::vector<char> buf_;
  bool done_ = false;
};

// Writes `text` to `path` as an AtomicFile.
void write_file_atomic(const fs::path& path, const std::string& text);

// Particle table in id order, columns id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material (%.17g).
std::string particle_csv(const System& s);
void write_particle_csv(const System& s, const fs::path& path);  // the same, streamed to a file

// One VTK XML PolyData file (appended raw binary) of the particles: point data id, radius,
// material, velocity, omega.
std::string particle_vtp(const System& s);
void write_particle_vtp(const System& s, const fs::path& path);  // the same, streamed to a file

// The walls as a VTK XML PolyData surface (ASCII, m): the cylinder from z_min to z_max in 128
// facets, and with z_boundary walls the two plane walls as discs. Written once into a run folder
// (wall.vtp), to be shown with the particles.
std::string wall_vtp(const Geometry& g);

// The ParaView collection file for the frames written so far.
std::string particle_pvd(const std::vector<std::pair<double, std::string>>& frames);

// energy.csv: step,time[,t_over_tstar],kinetic_energy,kinetic_energy_translational,
// kinetic_energy_rotational,pair_contacts,wall_contacts. The t_over_tstar column is there when the
// case has a t* (a swirl body force); a run without one (a coupled run) has none.
std::string energy_header(bool tstar_column);
// (collective with a domain decomposition: the energies and contacts of every process)
std::string energy_row(const System& s, double t_star, bool tstar_column);

// First wall contact of each particle that touched a wall, in time order:
// id,step,time,x,y,z,normal_speed,tangential_speed,speed,angle_deg,wall
// (angle from the wall plane: 90 = head-on; wall: cylinder, z_min or z_max).
std::string wall_impacts_csv(const System& s);

// Frame files of a run folder: particles/frame-<step, 12 digits>.vtp
std::string frame_file(std::int64_t step);  // path relative to the run folder
// The step of a frame file's name, or nothing if the name is not a frame's.
std::optional<std::int64_t> frame_step(const fs::path& file);

// Indices of particles in id order.
std::vector<std::uint32_t> id_order(const Particles& p);

}  // namespace slagdem::io
