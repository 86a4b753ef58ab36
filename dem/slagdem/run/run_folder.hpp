// The files of a run folder (README: Outputs): case.resolved.yaml, energy.csv, particles.pvd with
// particles/frame-<step>.vtp, wall_impacts.csv, checkpoints/, final_state.csv and summary.json.
// A RunFolder lives on every process of a run (each knows the frame list); only the root writes,
// from the system or the particles gathered there (Run does the collective part).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "slagdem/case.hpp"
#include "slagdem/io/checkpoint.hpp"
#include "slagdem/neighbor.hpp"
#include "slagdem/parallel/comm.hpp"

namespace slagdem {

class System;

class RunFolder {
 public:
  // Refuses an existing, non-empty out_dir unless force, and then only a run folder (InputError).
  static void check_new(const std::string& out_dir, bool force);
  // Creates the run folder with case.resolved.yaml and particles/: a fresh folder prepared beside
  // the target and moved into place (replacing an existing one) once it is complete. InputError.
  static void create(const Case& c, const std::string& out_dir);

  explicit RunFolder(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& path() const { return dir_; }

  // energy.csv: a new file with its header (with the t_over_tstar column or without), or the
  // existing one continued (with the columns its header has, see rewind). OutputError.
  void open_energy(bool fresh, bool tstar_column = true);
  // Whether the rows carry t_over_tstar (the run has a t*; a folder written before runs without a
  // t* left this column out has it, with zeros). Known at the root.
  bool tstar_column() const { return tstar_column_; }
  void append_energy(const std::string& row);
  void flush_energy();
  void close_energy();

  // Frames: the list (time, particles/<name>) is kept on every process; the last one added is
  // written (its .vtp of the particles of `w`, and particles.pvd) at the root.
  bool has_frame(const std::string& name) const { return !frames_.empty() && frames_.back().second == name; }
  void add_frame(double time, const std::string& name) { frames_.emplace_back(time, name); }
  void write_last_frame(const System& w);

  void write_impacts(const System& w);
  void write_checkpoint(const System& w, const io::OutputSchedule& sch, const NeighborList::Saved* pairs);
  void write_final_state(const System& w);
  void write_summary(const std::string& json);

  // Brings the folder back to step k of the checkpoint it continues from (at the root): drops the
  // energy rows and frames written after it (a run stopped between checkpoints; an unfinished last
  // line of a killed run), and the row (energy_at_k false) and frame (frame_at_k false) of step k
  // when they only marked the end of the earlier segment, so that the continued folder is the one
  // of a run that never stopped. Rewrites the frame list and the impacts of the checkpoint
  // (the system `s` as loaded). InputError when energy.csv is missing or not an energy table.
  void rewind(std::int64_t k, bool energy_at_k, bool frame_at_k, const System& s);  // (reads the header's columns)
  // The frame list from the root (after rewind) on every process of `comm`.
  void share_frames(const parallel::Comm& comm);

 private:
  void check_energy() const;
  std::filesystem::path dir_;
  bool tstar_column_ = true;
  std::ofstream energy_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace slagdem
