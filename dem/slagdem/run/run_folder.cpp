#include "slagdem/run/run_folder.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string_view>

#include <fmt/format.h>

#include "slagdem/errors.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/output.hpp"
#include "slagdem/system.hpp"

namespace slagdem {

namespace fs = std::filesystem;

void RunFolder::check_new(const std::string& out_dir, bool force) {
  const fs::path dir(out_dir);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(fmt::format("--out {}: exists and is not a folder; give the path of a new run folder", out_dir));
  const bool empty = fs::exists(st) && fs::is_empty(dir, ec) && !ec;
  if (fs::exists(st) && !empty) {
    if (!force)
      throw InputError(fmt::format("--out {}: the output folder exists; choose another --out, or pass --force to replace "
                                   "it (a finished or stopped run is continued with `slagdem restart {}`)", out_dir, out_dir));
    if (!fs::is_regular_file(dir / "case.resolved.yaml", ec))
      throw InputError(fmt::format("--out {}: the folder exists and is not a slagdem run folder (no case.resolved.yaml); "
                                   "--force replaces only a run folder: choose another --out", out_dir));
  }
}

void RunFolder::create(const Case& c, const std::string& out_dir) {
  const fs::path dir(out_dir);
  std::error_code ec;
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  if (fs::exists(parent, ec) && !fs::is_directory(parent, ec))
    throw InputError(fmt::format("--out {}: cannot create the output folder: {} is a file, not a folder", out_dir,
                                 parent.string()));
  fs::create_directories(parent, ec);
  if (ec) throw InputError(fmt::format("--out {}: cannot create the output folder: {}", out_dir, ec.message()));
  const fs::path staging = parent / fmt::format(".{}.new-{}", dir.filename().string(), ::getpid());
  fs::remove_all(staging, ec);
  if (!fs::create_directories(staging / "particles", ec) || ec) {
    fs::remove_all(staging, ec);
    throw InputError(fmt::format("--out {}: cannot create the output folder: {}", out_dir,
                                 ec ? ec.message() : "unknown error"));
  }
  try {
    io::write_file_atomic(staging / "case.resolved.yaml", io::write_case_yaml(c));
    io::write_file_atomic(staging / "wall.vtp", io::wall_vtp(Geometry::of(c.domain)));
  } catch (const std::exception& e) {
    fs::remove_all(staging, ec);
    throw InputError(fmt::format("--out {}: cannot write the output folder: {}", out_dir, e.what()));
  }
  if (fs::exists(dir)) fs::remove_all(dir, ec);
  fs::rename(staging, dir, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove_all(staging, ec);
    throw InputError(fmt::format("--out {}: cannot create the output folder: {}", out_dir, why));
  }
}

void RunFolder::open_energy(bool fresh, bool tstar_column) {
  energy_.open(dir_ / "energy.csv", fresh ? std::ios::trunc : std::ios::app);
  check_energy();
  if (fresh) {
    tstar_column_ = tstar_column;
    energy_ << io::energy_header(tstar_column) << "\n";
  }
}

void RunFolder::append_energy(const std::string& row) {
  energy_ << row;
  check_energy();
}

void RunFolder::flush_energy() {
  energy_.flush();
  check_energy();
}

void RunFolder::close_energy() {
  energy_.close();
  check_energy();
}

void RunFolder::check_energy() const {
  if (!energy_)
    throw OutputError(fmt::format("cannot write {}: {}", (dir_ / "energy.csv").string(),
                                  errno != 0 ? std::strerror(errno) : "write failed"));
}

void RunFolder::write_last_frame(const System& w) {
  io::write_particle_vtp(w, dir_ / frames_.back().second);
  io::write_file_atomic(dir_ / "particles.pvd", io::particle_pvd(frames_));
}

void RunFolder::write_impacts(const System& w) {
  io::write_file_atomic(dir_ / "wall_impacts.csv", io::wall_impacts_csv(w));
}

void RunFolder::write_checkpoint(const System& w, const io::OutputSchedule& sch, const NeighborList::Saved* pairs) {
  if (pairs == nullptr) io::write_checkpoint(dir_, w, sch);
  else io::write_checkpoint(dir_, w, sch, *pairs);
}

void RunFolder::write_final_state(const System& w) { io::write_particle_csv(w, dir_ / "final_state.csv"); }

void RunFolder::write_summary(const std::string& json) { io::write_file_atomic(dir_ / "summary.json", json); }

void RunFolder::rewind(std::int64_t k, bool energy_at_k, bool frame_at_k, const System& s) {
  const fs::path ef = dir_ / "energy.csv";
  std::ifstream in(ef, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: missing or unreadable; the run folder cannot be continued", ef.string()));
  const std::string text(std::istreambuf_iterator<char>(in), {});
  std::string kept;
  std::size_t pos = 0;
  for (int lineno = 1; pos < text.size(); ++lineno) {
    const std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) break;  // an unfinished last line (the run was killed while writing it)
    const std::string_view line(text.data() + pos, eol - pos);
    if (lineno == 1) {
      if (line != io::energy_header(true) && line != io::energy_header(false))
        throw InputError(fmt::format("{}:1: not the header of energy.csv (expected {}, with or without t_over_tstar)",
                                     ef.string(), io::energy_header(true)));
      tstar_column_ = line == io::energy_header(true);
    } else {
      std::int64_t st = -1;
      const auto [p, ec] = std::from_chars(line.data(), line.data() + line.size(), st);
      if (ec != std::errc() || p == line.data() + line.size() || *p != ',')
        throw InputError(fmt::format("{}:{}: not a row of energy.csv (it starts with the step number)", ef.string(), lineno));
      if (st > k || (st == k && !energy_at_k)) break;  // rows are in step order
    }
    kept.append(text, pos, eol + 1 - pos);
    pos = eol + 1;
  }
  if (kept.empty()) throw InputError(fmt::format("{}: empty; the run folder cannot be continued", ef.string()));
  io::write_file_atomic(ef, kept);

  const fs::path pdir = dir_ / "particles";
  fs::create_directories(pdir);
  for (const auto& e : fs::directory_iterator(pdir)) {
    const std::optional<std::int64_t> st = io::frame_step(e.path());
    if (!st) continue;
    if (*st > k || (*st == k && !frame_at_k)) fs::remove(e.path());
    else frames_.emplace_back(static_cast<double>(*st) * s.dt(), io::frame_file(*st));
  }
  std::sort(frames_.begin(), frames_.end());
  io::write_file_atomic(dir_ / "particles.pvd", io::particle_pvd(frames_));
  write_impacts(s);
}

void RunFolder::share_frames(const parallel::Comm& comm) {
  if (!comm.parallel()) return;
  std::string b;
  for (const auto& [t, name] : frames_) b += fmt::format("{:a}\t{}\n", t, name);
  comm.broadcast(b);
  frames_.clear();
  std::size_t pos = 0;
  while (pos < b.size()) {
    const std::size_t tab = b.find('\t', pos), eol = b.find('\n', pos);
    frames_.emplace_back(std::strtod(b.substr(pos, tab - pos).c_str(), nullptr), b.substr(tab + 1, eol - tab - 1));
    pos = eol + 1;
  }
}

}  // namespace slagdem
