// Checkpoints: the complete dynamic state of a run (particles in storage order, their wall
// histories, the pair contact histories by pair key, the positions of the last neighbour build,
// counters and the output schedule), so that a restart continues bit for bit.
// Layout: magic, version, payload size, payload, FNV-1a 64 checksum of the payload.
// Written to a temporary file, synced and renamed; the previous checkpoint is deleted only
// after the new one is complete. Throws OutputError when it cannot be written, InputError when a
// checkpoint cannot be read.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "slagdem/system.hpp"

namespace slagdem::io {

struct OutputSchedule {
  std::int64_t next_energy = 0;
  std::int64_t next_frame = 0;
  std::int64_t next_checkpoint = 0;
  std::int64_t frames_written = 0;
  double max_kinetic_energy = 0.0;
  double max_kinetic_energy_time = 0.0;
};

// The run's identity: FNV-1a 64 of its resolved case (every key, as case.resolved.yaml holds it).
std::uint64_t case_digest(const Case& c);

// Writes DIR/checkpoints/step-<step>.ckpt and removes older ones except the previous one.
std::filesystem::path write_checkpoint(const std::filesystem::path& dir, const System& s,
                                       const OutputSchedule& sched);
// The same with the pair histories given (a system gathered from several processes, whose
// neighbour list is not built).
std::filesystem::path write_checkpoint(const std::filesystem::path& dir, const System& s,
                                       const OutputSchedule& sched, const NeighborList::Saved& pair_histories);

// Newest checkpoint of DIR that passes its checksum; damaged ones are reported in `warnings`
// and skipped, and with `set_aside` renamed to <name>.damaged (kept for inspection, no longer a
// checkpoint). Returns nullopt if there is none.
std::optional<std::filesystem::path> find_checkpoint(const std::filesystem::path& dir,
                                                     std::vector<std::string>& warnings, bool set_aside = false);

// The step of DIR's newest checkpoint by its name (step-<step>.ckpt; not read, nor checked); -1
// without one.
std::int64_t newest_checkpoint_step(const std::filesystem::path& dir);

// Loads a checkpoint into a System built from the run's resolved case.
OutputSchedule read_checkpoint(const std::filesystem::path& file, System& s);

}  // namespace slagdem::io
