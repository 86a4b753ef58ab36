#include "slagdem/io/output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <numeric>
#include <unordered_map>
#include <stdexcept>

#include <fmt/format.h>

namespace slagdem::io {

AtomicFile::AtomicFile(const fs::path& path) : path_(path), tmp_(path.string() + ".tmp") {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw fail();
  buf_.reserve(kBuffer);
}

OutputError AtomicFile::fail() const {
  return OutputError(fmt::format("cannot write {}: {}", tmp_.string(), std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
  if (!done_) {  // an error: the target stays as it was
    if (fd_ >= 0) ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::flush_buffer() {
  for (std::size_t done = 0; done < buf_.size();) {
    const ssize_t n = ::write(fd_, buf_.data() + done, buf_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      throw fail();
    }
    done += static_cast<std::size_t>(n);
  }
  buf_.clear();
}

void AtomicFile::write(const char* data, std::size_t n) {
  if (buf_.size() + n > kBuffer) flush_buffer();
  if (n > kBuffer) {
    buf_.assign(data, data + n);  // a large piece goes out directly
    flush_buffer();
    return;
  }
  buf_.insert(buf_.end(), data, data + n);
}

void AtomicFile::flush_to_disk() {
  flush_buffer();
  ::fsync(fd_);
}

// write, fsync, rename, fsync of the folder: `path` is either the old file or the complete new
// one, also after a crash.
void AtomicFile::commit() {
  flush_buffer();
  if (::fsync(fd_) != 0 && errno != EINVAL) throw fail();  // EINVAL: a file that cannot be synced (a device)
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw fail();
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw OutputError(fmt::format("cannot rename {} to {}: {}", tmp_.string(), path_.string(), std::strerror(errno)));
  done_ = true;
  const fs::path parent = path_.has_parent_path() ? path_.parent_path() : fs::path(".");
  if (const int dfd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

namespace {
// Sinks of the writers below: a string (for tests and small files) or a file, streamed in
// pieces so that no file is ever held whole in memory.
struct StringSink {
  std::string s;
  void write(const char* data, std::size_t n) { s.append(data, n); }
};
}  // namespace

std::string frame_file(std::int64_t step) { return fmt::format("particles/frame-{:012d}.vtp", step); }

std::optional<std::int64_t> frame_step(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.rfind("frame-", 0) != 0 || file.extension() != ".vtp") return std::nullopt;
  const std::string digits = name.substr(6, name.size() - 6 - 4);
  if (digits.empty() || digits.size() > 18 ||
      !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
    return std::nullopt;
  return std::stoll(digits);
}

std::vector<std::uint32_t> id_order(const Particles& p) {
  std::vector<std::uint32_t> idx(p.size());
  std::iota(idx.begin(), idx.end(), 0u);
  std::sort(idx.begin(), idx.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  return idx;
}

std::string wall_impacts_csv(const System& s) {
  static constexpr const char* walls[] = {"cylinder", "z_min", "z_max"};
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "id,step,time,x,y,z,normal_speed,tangential_speed,speed,angle_deg,wall\n");
  for (const WallImpact& m : s.impacts()) {
    fmt::format_to(std::back_inserter(b), "{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", m.id,
                   m.step, m.time, m.x[0], m.x[1], m.x[2], m.normal_speed, m.tangential_speed,
                   std::hypot(m.normal_speed, m.tangential_speed),
                   std::atan2(m.normal_speed, m.tangential_speed) * 180.0 / pi, walls[m.wall]);
  }
  return fmt::to_string(b);
}

namespace {
template <class Sink>
void put_particle_csv(const System& s, Sink& out) {
  const Particles& p = s.particles();
  const Case& c = s.config();
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,material\n");
  for (const std::uint32_t i : id_order(p)) {
    fmt::format_to(std::back_inserter(b), "{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n",
                   p.id[i], p.x[i].x(), p.x[i].y(), p.x[i].z(), p.v[i].x(), p.v[i].y(), p.v[i].z(),
                   p.omega[i].x(), p.omega[i].y(), p.omega[i].z(), p.radius[i],
                   c.materials[static_cast<std::size_t>(p.material[i])].name);
    if (b.size() >= (1u << 16)) {
      out.write(b.data(), b.size());
      b.clear();
    }
  }
  out.write(b.data(), b.size());
}

// Per particle (storage order): the pairs it is in contact with, by the force loop's own test
// (centre distance < r_i + r_j, z as the minimum image on a periodic slice), and whether it touches
// a wall (centre closer to the cylinder or a plane wall than its radius). A frame is written after
// the force evaluation of its step, at the same positions: the counts are that evaluation's
// contacts (their sums are energy.csv's pair_contacts, twice, and wall_contacts).
struct ParticleContacts {
  std::vector<std::int32_t> pairs;
  std::vector<std::uint8_t> wall;
};
ParticleContacts particle_contacts(const System& s) {
  const Particles& p = s.particles();
  const Geometry& g = s.geometry();
  const std::size_t n = p.size();
  ParticleContacts out{std::vector<std::int32_t>(n, 0), std::vector<std::uint8_t>(n, 0)};
  if (n == 0) return out;
  double rmax = 0.0;
  for (const double r : p.radius) rmax = std::max(rmax, r);
  const double h = 2.0 * rmax;  // a cell edge no pair in contact spans more than once
  const auto cells = [&](double extent) { return std::max<std::int64_t>(1, static_cast<std::int64_t>(extent / h)); };
  const std::int64_t nx = cells(2.0 * g.cylinder_radius) + 2, nz = cells(g.lz());
  const double hx = 2.0 * g.cylinder_radius / static_cast<double>(nx - 2), hz = g.lz() / static_cast<double>(nz);
  const auto cx = [&](double x) { return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x + g.cylinder_radius) / hx)) + 1, 0, nx - 1); };
  const auto cz = [&](double z) {
    const auto k = static_cast<std::int64_t>(std::floor((z - g.z_min) / hz));
    return g.periodic_z ? ((k % nz) + nz) % nz : std::clamp<std::int64_t>(k, 0, nz - 1);
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  const auto key = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return (k * nx + j) * nx + i; };
  for (std::uint32_t i = 0; i < n; ++i) grid[key(cx(p.x[i].x()), cx(p.x[i].y()), cz(p.x[i].z()))].push_back(i);
  std::vector<std::int64_t> near;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::int64_t a = cx(p.x[i].x()), b = cx(p.x[i].y()), c = cz(p.x[i].z());
    near.clear();
    for (std::int64_t dk = -1; dk <= 1; ++dk) {
      std::int64_t k = c + dk;
      if (g.periodic_z) k = ((k % nz) + nz) % nz;
      else if (k < 0 || k >= nz) continue;
      for (std::int64_t dj = -1; dj <= 1; ++dj)
        for (std::int64_t di = -1; di <= 1; ++di)
          if (a + di >= 0 && a + di < nx && b + dj >= 0 && b + dj < nx) near.push_back(key(a + di, b + dj, k));
    }
    std::sort(near.begin(), near.end());  // (a slice fewer than 3 cells high meets a cell twice)
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (const std::int64_t cell : near) {
      const auto it = grid.find(cell);
      if (it == grid.end()) continue;
      for (const std::uint32_t j : it->second) {
        if (j <= i) continue;
        Vec3 d = p.x[i] - p.x[j];
        d.z() = g.wrap_dz(d.z());
        const double rsum = p.radius[i] + p.radius[j];
        if (d.squaredNorm() < rsum * rsum) ++out.pairs[i], ++out.pairs[j];
      }
    }
    const Vec3& x = p.x[i];
    const double r = p.radius[i];
    bool touching = g.cylinder_radius - std::sqrt(x.x() * x.x() + x.y() * x.y()) < r;
    if (!g.periodic_z) touching = touching || x.z() - g.z_min < r || g.z_max - x.z() < r;
    out.wall[i] = touching ? 1 : 0;
  }
  return out;
}

// VTK XML PolyData with appended raw binary data: every array in id order, streamed in chunks.
template <class Sink>
void put_particle_vtp(const System& s, Sink& out) {
  const Particles& p = s.particles();
  const std::vector<std::uint32_t> order = id_order(p);
  const std::size_t n = order.size();
  // the arrays: XML element, bytes per particle, and how to write particle k's values
  struct Array {
    const char* xml;
    std::size_t bytes;  // per particle
  };
  const Array arrays[] = {
      {R"(<DataArray type="Float64" Name="Points" NumberOfComponents="3")", 24},
      {R"(<DataArray type="Int64" Name="connectivity")", 8},
      {R"(<DataArray type="Int64" Name="offsets")", 8},
      {R"(<DataArray type="Int64" Name="id")", 8},
      {R"(<DataArray type="Float64" Name="radius")", 8},
      {R"(<DataArray type="Int32" Name="material")", 4},
      {R"(<DataArray type="Float64" Name="velocity" NumberOfComponents="3")", 24},
      {R"(<DataArray type="Float64" Name="omega" NumberOfComponents="3")", 24},
      {R"(<DataArray type="Float64" Name="force" NumberOfComponents="3")", 24},
      {R"(<DataArray type="Int32" Name="contacts")", 4},
      {R"(<DataArray type="UInt8" Name="wall_contact")", 1},
  };
  constexpr int kArrays = sizeof arrays / sizeof arrays[0];
  const ParticleContacts touch = particle_contacts(s);
  std::string xml[kArrays];
  std::uint64_t offset = 0;
  for (int a = 0; a < kArrays; ++a) {
    xml[a] = fmt::format("{} format=\"appended\" offset=\"{}\"/>\n", arrays[a].xml, offset);
    offset += sizeof(std::uint64_t) + n * arrays[a].bytes;
  }
  const std::string head = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "<PolyData>\n<Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"0\">\n<PointData Scalars=\"radius\">\n{1}{2}{3}{4}{5}{9}{10}{11}</PointData>\n<Points>\n{6}</Points>\n"
      "<Verts>\n{7}{8}</Verts>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_",
      n, xml[3], xml[4], xml[5], xml[6], xml[7], xml[0], xml[1], xml[2], xml[8], xml[9], xml[10]);
  out.write(head.data(), head.size());
  std::vector<char> chunk;
  chunk.reserve(1u << 16);
  auto put = [&](const auto& v) {
    const char* b = reinterpret_cast<const char*>(&v);
    chunk.insert(chunk.end(), b, b + sizeof v);
    if (chunk.size() >= (1u << 16) - 64) {
      out.write(chunk.data(), chunk.size());
      chunk.clear();
    }
  };
  for (int a = 0; a < kArrays; ++a) {
    put(static_cast<std::uint64_t>(n * arrays[a].bytes));
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t i = order[k];
      switch (a) {
        case 0: for (int d = 0; d < 3; ++d) put(p.x[i][d]); break;
        case 1: put(static_cast<std::int64_t>(k)); break;
        case 2: put(static_cast<std::int64_t>(k + 1)); break;
        case 3: put(static_cast<std::int64_t>(p.id[i])); break;
        case 4: put(p.radius[i]); break;
        case 5: put(static_cast<std::int32_t>(p.material[i])); break;
        case 6: for (int d = 0; d < 3; ++d) put(p.v[i][d]); break;
        case 7: for (int d = 0; d < 3; ++d) put(p.omega[i][d]); break;
        case 8: for (int d = 0; d < 3; ++d) put(p.f[i][d]); break;
        case 9: put(touch.pairs[i]); break;
        default: put(touch.wall[i]); break;
      }
    }
  }
  out.write(chunk.data(), chunk.size());
  static constexpr std::string_view tail = "\n</AppendedData>\n</VTKFile>\n";
  out.write(tail.data(), tail.size());
}
}  // namespace

std::string particle_csv(const System& s) {
  StringSink out;
  put_particle_csv(s, out);
  return std::move(out.s);
}

void write_particle_csv(const System& s, const fs::path& path) {
  AtomicFile f(path);
  put_particle_csv(s, f);
  f.commit();
}

std::string particle_vtp(const System& s) {
  StringSink out;
  put_particle_vtp(s, out);
  return std::move(out.s);
}

void write_particle_vtp(const System& s, const fs::path& path) {
  AtomicFile f(path);
  put_particle_vtp(s, f);
  f.commit();
}

std::string wall_vtp(const Geometry& g) {
  constexpr int kFacets = 128;
  fmt::memory_buffer points, conn, offsets;
  int np = 0, npolys = 0, nconn = 0;
  const auto point = [&](double x, double y, double z) {
    fmt::format_to(std::back_inserter(points), "{:.9g} {:.9g} {:.9g}\n", x, y, z);
    return np++;
  };
  const auto poly = [&](const std::vector<int>& ids) {
    for (const int id : ids) fmt::format_to(std::back_inserter(conn), "{} ", id);
    nconn += static_cast<int>(ids.size());
    fmt::format_to(std::back_inserter(offsets), "{} ", nconn);
    ++npolys;
  };
  std::vector<int> bottom, top;
  for (int k = 0; k < kFacets; ++k) {
    const double a = 2.0 * pi * k / kFacets;
    bottom.push_back(point(g.cylinder_radius * std::cos(a), g.cylinder_radius * std::sin(a), g.z_min));
    top.push_back(point(g.cylinder_radius * std::cos(a), g.cylinder_radius * std::sin(a), g.z_max));
  }
  for (int k = 0; k < kFacets; ++k) {
    const int l = (k + 1) % kFacets;
    poly({bottom[k], bottom[l], top[l], top[k]});
  }
  if (!g.periodic_z) {
    poly(bottom);
    poly(std::vector<int>(top.rbegin(), top.rend()));
  }
  return fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n"
      "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n{}</DataArray>\n</Points>\n"
      "<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n{}\n</DataArray>\n"
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n{}\n</DataArray>\n</Polys>\n"
      "</Piece>\n</PolyData>\n</VTKFile>\n",
      np, npolys, fmt::to_string(points), fmt::to_string(conn), fmt::to_string(offsets));
}

std::string particle_pvd(const std::vector<std::pair<double, std::string>>& frames) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, file] : frames)
    s += fmt::format("<DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, file);
  s += "</Collection>\n</VTKFile>\n";
  return s;
}

std::string energy_row(const System& s, double t_star, bool tstar_column_wanted) {
  const Energies e = s.energies();
  if (!std::isfinite(e.total())) {  // never a NaN row: name a particle whose state is not finite
    const Particles& p = s.particles();
    std::string who = "a particle of another process";
    for (std::size_t i = 0; i < s.owned_count(); ++i)
      if (!p.v[i].allFinite() || !p.omega[i].allFinite() || !p.x[i].allFinite() || !std::isfinite(p.mass[i])) {
        who = fmt::format("particle {} (mass {:.3g} kg, radius {:.3g} m)", p.id[i], p.mass[i], p.radius[i]);
        break;
      }
    throw SimulationError(fmt::format(
        "the kinetic energy is not finite at step {} (t = {:.9g} s): {} has a non-finite mass, position, velocity or spin. "
        "Its mass or its forces overflow: check the materials (density, youngs_modulus) and the particle radii "
        "for values far from the physical ones",
        s.step_count(), s.time(), who));
  }
  const ContactCounts cc = s.total_counts();
  const std::string tstar_column =
      tstar_column_wanted ? fmt::format("{:.17g},", t_star > 0.0 ? s.time() / t_star : 0.0) : std::string();
  return fmt::format("{},{:.17g},{}{:.17g},{:.17g},{:.17g},{},{}\n", s.step_count(), s.time(), tstar_column, e.total(),
                     e.translational, e.rotational, cc.pair_contacts, cc.wall_contacts);
}

std::string energy_header(bool tstar_column) {
  return fmt::format("step,time,{}kinetic_energy,kinetic_energy_translational,kinetic_energy_rotational,"
                     "pair_contacts,wall_contacts",
                     tstar_column ? "t_over_tstar," : "");
}

}  // namespace slagdem::io
