#include "slagdem/io/checkpoint.hpp"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/output.hpp"

namespace slagdem::io {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'S', 'L', 'G', 'D', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kVersion = 4;        // 4: the payload starts with the digest of the run's case
constexpr std::uint32_t kOldestVersion = 3;  // 3: no digest (read, not checked)

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 1099511628211ull;
  }
  return h;
}
std::uint64_t fnv1a(const std::string& s) { return fnv1a(s.data(), s.size()); }

constexpr std::size_t kHeaderSize = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);

// FNV-1a 64 of everything written, and its length: the first of the two passes of a checkpoint.
struct HashSink {
  std::uint64_t hash = 1469598103934665603ull;
  std::uint64_t bytes = 0;
  void write(const char* data, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      hash ^= static_cast<unsigned char>(data[k]);
      hash *= 1099511628211ull;
    }
    bytes += n;
  }
};

// The file itself: the second pass, streamed (with the test hook below).
struct FileSink {
  AtomicFile& file;
  std::uint64_t written = 0, abort_after = 0;  // abort_after > 0: SIGKILL once that many bytes are out
  void write(const char* data, std::size_t n);
};

template <class Sink>
struct Writer {
  Sink& out;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    out.write(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  // Eigen vectors are three contiguous doubles each
  void put_vec(const std::vector<Vec3>& v) {
    put<std::uint64_t>(v.size());
    out.write(reinterpret_cast<const char*>(v.data()->data()), v.size() * sizeof(Vec3));
  }
};

struct Reader {
  const std::string& buf;
  std::size_t pos = 0;
  std::string file;
  template <class T>
  T get() {
    if (pos + sizeof(T) > buf.size()) throw InputError(fmt::format("{}: checkpoint truncated", file));
    T v;
    std::memcpy(&v, buf.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T>
  void get_vec(std::vector<T>& v, std::size_t expect = static_cast<std::size_t>(-1)) {
    const auto n = get<std::uint64_t>();
    if ((expect != static_cast<std::size_t>(-1) && n != expect) || pos + n * sizeof(T) > buf.size())
      throw InputError(fmt::format("{}: checkpoint does not match the run (array size {})", file, n));
    v.resize(n);
    if constexpr (std::is_same_v<T, Vec3>) {
      static_assert(sizeof(Vec3) == 3 * sizeof(double));
      std::memcpy(v.data()->data(), buf.data() + pos, n * sizeof(T));
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      std::memcpy(v.data(), buf.data() + pos, n * sizeof(T));
    }
    pos += n * sizeof(T);
  }
};

std::string read_all(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", f.string()));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Returns the payload if the file is complete and its checksum matches.
std::optional<std::string> payload_of(const fs::path& f, std::string& why, std::uint32_t* version_out = nullptr) {
  std::string all;
  try {
    all = read_all(f);
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
  const std::size_t head = kHeaderSize;
  if (all.size() < head + sizeof(std::uint64_t) || std::memcmp(all.data(), kMagic, sizeof kMagic) != 0) {
    why = "not a slagdem checkpoint or truncated header";
    return std::nullopt;
  }
  std::uint32_t version;
  std::uint64_t size;
  std::memcpy(&version, all.data() + sizeof kMagic, sizeof version);
  std::memcpy(&size, all.data() + sizeof kMagic + sizeof version, sizeof size);
  if (version < kOldestVersion || version > kVersion) {
    why = fmt::format("checkpoint version {} (this slagdem reads {} to {})", version, kOldestVersion, kVersion);
    return std::nullopt;
  }
  if (version_out) *version_out = version;
  if (all.size() != head + size + sizeof(std::uint64_t)) {
    why = fmt::format("truncated: {} bytes, expected {}", all.size(), head + size + sizeof(std::uint64_t));
    return std::nullopt;
  }
  std::string payload = all.substr(head, size);
  std::uint64_t sum;
  std::memcpy(&sum, all.data() + head + size, sizeof sum);
  if (sum != fnv1a(payload)) {
    why = "checksum mismatch (damaged file)";
    return std::nullopt;
  }
  return payload;
}

std::int64_t step_of(const fs::path& f) {
  const std::string s = f.stem().string();  // step-000000123
  try {
    return std::stoll(s.substr(5));
  } catch (...) {
    return -1;
  }
}

std::vector<fs::path> list_checkpoints(const fs::path& dir) {
  std::vector<fs::path> v;
  const fs::path cdir = dir / "checkpoints";
  if (!fs::is_directory(cdir)) return v;
  for (const auto& e : fs::directory_iterator(cdir))
    if (e.path().extension() == ".ckpt" && e.path().stem().string().rfind("step-", 0) == 0) v.push_back(e.path());
  std::sort(v.begin(), v.end(), [](const fs::path& a, const fs::path& b) { return step_of(a) < step_of(b); });
  return v;
}

// Test hook: with SLAGDEM_TEST_ABORT_IN_CHECKPOINT=<n> in the environment, the process writes the first
// half of its n-th checkpoint's temporary file and kills itself with SIGKILL, as `kill -9` in the middle
// of a checkpoint would (tests/cli: a run killed so resumes from the checkpoint before). Unset: nothing.
bool test_abort_in_this_checkpoint() {
  static const long abort_at = [] {
    const char* v = std::getenv("SLAGDEM_TEST_ABORT_IN_CHECKPOINT");
    return v ? std::strtol(v, nullptr, 10) : 0L;
  }();
  static long written = 0;
  return abort_at > 0 && ++written == abort_at;
}

void FileSink::write(const char* data, std::size_t n) {
  if (abort_after > 0 && written + n >= abort_after) {
    const std::size_t part = static_cast<std::size_t>(abort_after - written);
    file.write(data, part);
    file.flush_to_disk();
    std::raise(SIGKILL);
  }
  file.write(data, n);
  written += n;
}


// The payload: everything after the header, in a fixed order.
template <class Sink>
void put_payload(Writer<Sink>& w, const System& s, const OutputSchedule& sched, const NeighborList::Saved& h) {
  const Particles& p = s.particles();
  w.put(case_digest(s.config()));
  w.put(s.step_count());
  w.put(s.time());
  w.put(s.dt());
  w.put(s.sorts());
  w.put(static_cast<std::int64_t>(s.neighbor_list().builds));
  w.put(static_cast<std::int32_t>(s.history_size()));
  w.put(s.counts());
  w.put(sched);
  // the checkpointed arrays, in the order of Particles::fields (v4: id to touched_wall);
  // a restart must find every field again: it is stored or derived
  p.for_each_field([&](auto use, const auto& a) {
    static_assert(use.checkpointed || use.derived, "a per-particle field neither checkpointed nor derived");
    if constexpr (use.checkpointed) w.put_vec(a);
  });
  w.put_vec(s.impacts());
  // wall histories of the particles touching a wall: keys (storage index * n_walls + wall), then
  // kWallHistorySize doubles per key
  w.put(static_cast<std::int32_t>(p.n_walls));
  std::uint64_t touching = 0;
  for (const std::uint32_t slot : p.wall_slot) touching += slot != kNoWallSlot ? 1 : 0;
  w.put(touching);
  for (std::size_t k = 0; k < p.wall_slot.size(); ++k)
    if (p.wall_slot[k] != kNoWallSlot) w.put(static_cast<std::uint64_t>(k));
  w.put(static_cast<std::uint64_t>(touching * kWallHistorySize));
  for (std::size_t k = 0; k < p.wall_slot.size(); ++k)
    if (p.wall_slot[k] != kNoWallSlot)
      w.out.write(reinterpret_cast<const char*>(&p.wall_pool[static_cast<std::size_t>(p.wall_slot[k]) * kWallHistorySize]),
                  kWallHistorySize * sizeof(double));
  w.put_vec(h.keys);
  w.put_vec(h.values);
}

}  // namespace

fs::path write_checkpoint(const fs::path& dir, const System& s, const OutputSchedule& sched) {
  return write_checkpoint(dir, s, sched, s.neighbor_list().save_history(s.particles()));
}

fs::path write_checkpoint(const fs::path& dir, const System& s, const OutputSchedule& sched,
                          const NeighborList::Saved& h) {
  // two passes over the state, so that no copy of it is ever held in memory: the first gives the
  // payload's size and checksum, the second streams header, payload and checksum to the file
  HashSink hs;
  Writer<HashSink> wh{hs};
  put_payload(wh, s, sched, h);

  const fs::path cdir = dir / "checkpoints";
  std::error_code ec;
  fs::create_directories(cdir, ec);
  if (ec) throw OutputError(fmt::format("cannot create {}: {}", cdir.string(), ec.message()));
  const fs::path target = cdir / fmt::format("step-{:012d}.ckpt", s.step_count());
  AtomicFile file(target);
  FileSink fsink{file};
  if (test_abort_in_this_checkpoint()) fsink.abort_after = (kHeaderSize + hs.bytes + sizeof(std::uint64_t)) / 2;
  Writer<FileSink> w{fsink};
  fsink.write(kMagic, sizeof kMagic);
  w.put<std::uint32_t>(kVersion);
  w.put<std::uint64_t>(hs.bytes);
  put_payload(w, s, sched, h);
  w.put<std::uint64_t>(hs.hash);
  file.commit();
  // keep the new one and the one before it
  std::vector<fs::path> all = list_checkpoints(dir);
  for (std::size_t k = 0; k + 2 < all.size(); ++k) fs::remove(all[k], ec);
  return target;
}

std::optional<fs::path> find_checkpoint(const fs::path& dir, std::vector<std::string>& warnings, bool set_aside) {
  std::vector<fs::path> all = list_checkpoints(dir);
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    std::string why;
    if (payload_of(*it, why)) return *it;
    std::string moved;
    if (set_aside) {
      const fs::path aside = it->string() + ".damaged";
      std::error_code ec;
      fs::rename(*it, aside, ec);
      if (!ec) moved = fmt::format(" (kept as {})", aside.filename().string());
    }
    warnings.push_back(fmt::format("checkpoint {} is unusable: {}{}; trying the previous one", it->string(), why, moved));
  }
  return std::nullopt;
}

OutputSchedule read_checkpoint(const fs::path& file, System& s) {
  std::string why;
  std::uint32_t version = 0;
  const std::optional<std::string> payload = payload_of(file, why, &version);
  if (!payload) throw InputError(fmt::format("{}: {}", file.string(), why));
  Reader r{*payload, 0, file.string()};
  if (version >= 4 && r.get<std::uint64_t>() != case_digest(s.config()))
    throw InputError(fmt::format(
        "{}: this checkpoint was written by a run of another case: the run folder's case.resolved.yaml was edited "
        "after the run started, or the checkpoint was copied from another run. A restart continues a run exactly "
        "as it was started; to change a run on purpose, start a new one from its state: slagdem run CASE --out NEW "
        "--set \"particles.insertion={{type: file, path: {}}}\" (a final_state.csv, or a frame's particles)",
        file.string(), (file.parent_path().parent_path() / "final_state.csv").string()));
  const auto step = r.get<std::int64_t>();
  if (const std::int64_t named = step_of(file); named >= 0 && named != step)
    throw InputError(fmt::format("{}: the file's name says step {}, its content step {}: a renamed checkpoint; "
                                 "give it back its name step-{:012d}.ckpt",
                                 file.string(), named, step, step));
  const auto time = r.get<double>();
  const auto dt = r.get<double>();
  const auto sorts = r.get<std::int64_t>();
  const auto builds = r.get<std::int64_t>();
  const auto hist = r.get<std::int32_t>();
  const auto counts = r.get<ContactCounts>();
  const auto sched = r.get<OutputSchedule>();
  if (dt != s.config().time.dt)  // (a v3 checkpoint has no case digest to tell)
    throw InputError(fmt::format("{}: written with time.dt = {} s, the run's case has time.dt = {} s", file.string(), dt,
                                 s.config().time.dt));
  if (hist != s.history_size())
    throw InputError(fmt::format("{}: written with another contact model (history size {}, this case {})",
                                         file.string(), hist, s.history_size()));
  // the checkpointed arrays (as written above); the first (id) gives the number of particles
  Particles p;
  constexpr std::size_t unknown = static_cast<std::size_t>(-1);
  std::size_t n = unknown;
  p.for_each_field([&](auto use, auto& a) {
    if constexpr (use.checkpointed) {
      r.get_vec(a, n);
      if (n != unknown) return;
      n = a.size();
      if (s.config().particles.count >= 0 && static_cast<std::int64_t>(n) != s.config().particles.count)
        throw InputError(fmt::format("{}: this checkpoint holds {} particles, the run's case {}: it belongs to another run",
                                     file.string(), n, s.config().particles.count));
    }
  });
  std::vector<WallImpact> impacts;
  r.get_vec(impacts);
  const auto n_walls = r.get<std::int32_t>();
  if (n_walls < 1 || n_walls > 3) throw std::runtime_error(fmt::format("{}: checkpoint has {} walls", file.string(), n_walls));
  std::vector<std::uint64_t> wall_keys;
  std::vector<double> wall_values;
  r.get_vec(wall_keys);
  r.get_vec(wall_values, wall_keys.size() * kWallHistorySize);
  p.reset_wall_history(n_walls);
  for (std::size_t e = 0; e < wall_keys.size(); ++e) {
    const std::uint64_t k = wall_keys[e];
    if (k >= p.wall_slot.size() || p.wall_slot[k] != kNoWallSlot)
      throw std::runtime_error(fmt::format("{}: checkpoint does not match the run (wall history {})", file.string(), k));
    double* h = p.wall_acquire(k / static_cast<std::uint64_t>(n_walls), static_cast<int>(k % static_cast<std::uint64_t>(n_walls)));
    std::copy_n(&wall_values[e * kWallHistorySize], kWallHistorySize, h);
  }
  NeighborList::Saved h;
  r.get_vec(h.keys);
  r.get_vec(h.values, h.keys.size() * static_cast<std::size_t>(hist));
  s.set_particles(std::move(p));  // (which sizes and sets the derived fields)
  s.rebuild_from_build_positions(h);
  RunRecord rec;  // (after the rebuild, which counts itself; the peak kinetic energy is in the schedule)
  rec.step = step;
  rec.time = time;
  rec.sorts = sorts;
  rec.builds = builds;
  rec.counts = counts;
  rec.impacts = std::move(impacts);
  s.restore(std::move(rec));
  return sched;
}

std::uint64_t case_digest(const Case& c) { return fnv1a(write_case_yaml(c)); }

std::int64_t newest_checkpoint_step(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir / "checkpoints", ec)) return -1;
  const std::vector<fs::path> v = list_checkpoints(dir);
  return v.empty() ? -1 : step_of(v.back());
}

}  // namespace slagdem::io
