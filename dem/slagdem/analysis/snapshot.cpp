#include "slagdem/analysis/snapshot.hpp"
#include "slagdem/io/output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/particle_file.hpp"

namespace slagdem::analysis {

namespace fs = std::filesystem;
using io::InputError;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Attributes of the XML element that starts at `pos` (at '<'), up to its '>'.
std::map<std::string, std::string> attributes(const std::string& text, std::size_t pos, std::size_t* end_out) {
  std::map<std::string, std::string> out;
  const std::size_t end = text.find('>', pos);
  if (end_out) *end_out = end;
  if (end == std::string::npos) return out;
  std::size_t k = text.find_first_of(" \t\r\n", pos);
  while (k != std::string::npos && k < end) {
    k = text.find_first_not_of(" \t\r\n/", k);
    if (k == std::string::npos || k >= end) break;
    const std::size_t eq = text.find('=', k);
    if (eq == std::string::npos || eq >= end) break;
    std::string key = text.substr(k, eq - k);
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    std::size_t q = text.find_first_of("\"'", eq);
    if (q == std::string::npos || q >= end) break;
    const char quote = text[q];
    const std::size_t q2 = text.find(quote, q + 1);
    if (q2 == std::string::npos) break;
    out[key] = text.substr(q + 1, q2 - q - 1);
    k = q2 + 1;
  }
  return out;
}

struct ArrayInfo {
  std::string name, type, section;
  int components = 1;
  std::uint64_t offset = 0;
};

std::size_t type_size(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64") return 8;
  if (t == "Float32" || t == "Int32" || t == "UInt32") return 4;
  if (t == "Int8" || t == "UInt8") return 1;
  return 0;
}

double value_at(const char* p, const std::string& t) {
  if (t == "Float64") { double v; std::memcpy(&v, p, 8); return v; }
  if (t == "Float32") { float v; std::memcpy(&v, p, 4); return v; }
  if (t == "Int64") { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
  if (t == "UInt64") { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
  if (t == "Int32") { std::int32_t v; std::memcpy(&v, p, 4); return v; }
  if (t == "UInt32") { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
  if (t == "Int8") { std::int8_t v; std::memcpy(&v, p, 1); return v; }
  std::uint8_t v;
  std::memcpy(&v, p, 1);
  return v;
}

std::int64_t int_at(const char* p, const std::string& t) {
  if (t == "Int64") { std::int64_t v; std::memcpy(&v, p, 8); return v; }
  if (t == "UInt64") { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<std::int64_t>(v); }
  return static_cast<std::int64_t>(value_at(p, t));
}

}  // namespace

Snapshot read_vtp(const std::string& path) {
  const std::string text = slurp(path);
  auto fail = [&](const std::string& what) { return InputError(fmt::format("{}: {}", path, what)); };
  const std::size_t vtk = text.find("<VTKFile");
  if (vtk == std::string::npos) throw fail("not a VTK XML file (no <VTKFile>)");
  const auto top = attributes(text, vtk, nullptr);
  if (top.count("type") && top.at("type") != "PolyData") throw fail(fmt::format("VTKFile type is '{}', expected PolyData", top.at("type")));
  if (top.count("byte_order") && top.at("byte_order") != "LittleEndian")
    throw fail("byte_order " + top.at("byte_order") + " is not supported (LittleEndian only)");
  std::size_t header_bytes = 4;
  if (top.count("header_type")) {
    if (top.at("header_type") == "UInt64") header_bytes = 8;
    else if (top.at("header_type") != "UInt32") throw fail("header_type " + top.at("header_type") + " is not supported");
  }
  if (top.count("compressor")) throw fail("compressed VTK files are not supported");
  const std::size_t app = text.find("<AppendedData");
  if (app == std::string::npos) throw fail("no <AppendedData> section (only appended raw binary frames are supported)");
  const auto app_attr = attributes(text, app, nullptr);
  if (app_attr.count("encoding") && app_attr.at("encoding") != "raw")
    throw fail("AppendedData encoding '" + app_attr.at("encoding") + "' is not supported (raw only)");
  const std::size_t underscore = text.find('_', text.find('>', app));
  if (underscore == std::string::npos) throw fail("AppendedData without the '_' marker");
  const std::size_t base = underscore + 1;
  const std::string header = text.substr(0, app);

  const std::size_t piece = header.find("<Piece");
  if (piece == std::string::npos) throw fail("no <Piece>");
  const auto pa = attributes(header, piece, nullptr);
  if (!pa.count("NumberOfPoints")) throw fail("<Piece> without NumberOfPoints");
  const long long npts = std::atoll(pa.at("NumberOfPoints").c_str());
  if (npts < 0) throw fail("negative NumberOfPoints");
  const std::size_t n = static_cast<std::size_t>(npts);

  auto section_of = [&](std::size_t pos) -> std::string {
    for (const char* s : {"Points", "PointData", "CellData", "Verts", "Lines", "Strips", "Polys"}) {
      const std::string open = std::string("<") + s;
      const std::string close = std::string("</") + s + ">";
      std::size_t o = header.rfind(open + ">", pos);
      const std::size_t o2 = header.rfind(open + " ", pos);
      if (o == std::string::npos || (o2 != std::string::npos && o2 > o)) o = o2;
      if (o == std::string::npos) continue;
      const std::size_t c = header.find(close, o);
      if (c != std::string::npos && c > pos) return s;
    }
    return "";
  };

  std::vector<ArrayInfo> arrays;
  for (std::size_t pos = header.find("<DataArray"); pos != std::string::npos; pos = header.find("<DataArray", pos + 1)) {
    const auto a = attributes(header, pos, nullptr);
    ArrayInfo info;
    info.name = a.count("Name") ? a.at("Name") : "";
    info.type = a.count("type") ? a.at("type") : "";
    info.section = section_of(pos);
    info.components = a.count("NumberOfComponents") ? std::atoi(a.at("NumberOfComponents").c_str()) : 1;
    if (!a.count("format") || a.at("format") != "appended")
      throw fail(fmt::format("DataArray '{}' is not in appended format", info.name));
    info.offset = std::strtoull(a.count("offset") ? a.at("offset").c_str() : "0", nullptr, 10);
    if (type_size(info.type) == 0) throw fail(fmt::format("DataArray '{}' has unsupported type '{}'", info.name, info.type));
    arrays.push_back(info);
  }

  // The raw block of an array, checked against the expected element count.
  auto block = [&](const ArrayInfo& a, std::size_t expect_components) -> const char* {
    if (static_cast<std::size_t>(a.components) != expect_components)
      throw fail(fmt::format("DataArray '{}' has {} components, expected {}", a.name, a.components, expect_components));
    const std::size_t at = base + a.offset;
    if (at + header_bytes > text.size()) throw fail(fmt::format("DataArray '{}': offset {} beyond the end of the file", a.name, a.offset));
    std::uint64_t bytes = 0;
    if (header_bytes == 8) std::memcpy(&bytes, text.data() + at, 8);
    else { std::uint32_t b32; std::memcpy(&b32, text.data() + at, 4); bytes = b32; }
    const std::uint64_t want = static_cast<std::uint64_t>(n) * expect_components * type_size(a.type);
    if (bytes != want) throw fail(fmt::format("DataArray '{}' holds {} bytes, expected {} for {} points", a.name, bytes, want, n));
    if (at + header_bytes + bytes > text.size()) throw fail(fmt::format("DataArray '{}' is truncated", a.name));
    return text.data() + at + header_bytes;
  };
  auto find = [&](const std::string& section, const std::string& name) -> const ArrayInfo* {
    for (const ArrayInfo& a : arrays)
      if (a.section == section && (name.empty() || a.name == name)) return &a;
    return nullptr;
  };

  // every declared array is whole (also those not read here: a file cut short anywhere is refused)
  for (const ArrayInfo& a : arrays) {
    const std::size_t at = base + a.offset;
    if (at + header_bytes > text.size()) throw fail(fmt::format("DataArray '{}': offset {} beyond the end of the file", a.name, a.offset));
    std::uint64_t bytes = 0;
    if (header_bytes == 8) std::memcpy(&bytes, text.data() + at, 8);
    else { std::uint32_t b32; std::memcpy(&b32, text.data() + at, 4); bytes = b32; }
    if (at + header_bytes + bytes > text.size()) throw fail(fmt::format("DataArray '{}' is truncated", a.name));
  }
  const ArrayInfo* pts = find("Points", "");
  if (!pts) throw fail("no Points array");
  const ArrayInfo* ids = find("PointData", "id");
  const ArrayInfo* rad = find("PointData", "radius");
  const ArrayInfo* mat = find("PointData", "material");
  const ArrayInfo* vel = find("PointData", "velocity");
  const ArrayInfo* om = find("PointData", "omega");
  for (auto [p, nm] : {std::pair{ids, "id"}, std::pair{rad, "radius"}, std::pair{vel, "velocity"}})
    if (!p) throw fail(fmt::format("no point array '{}'", nm));

  const char* bp = block(*pts, 3);
  const char* bi = block(*ids, 1);
  const char* br = block(*rad, 1);
  const char* bv = block(*vel, 3);
  const char* bm = mat ? block(*mat, 1) : nullptr;
  const char* bo = om ? block(*om, 3) : nullptr;
  const std::size_t sp = type_size(pts->type), si = type_size(ids->type), sr = type_size(rad->type),
                    sv = type_size(vel->type), sm = mat ? type_size(mat->type) : 0, so = om ? type_size(om->type) : 0;
  Snapshot s;
  s.source = path;
  s.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 x, v, w = Vec3::Zero();
    for (int d = 0; d < 3; ++d) {
      x[d] = value_at(bp + (3 * k + d) * sp, pts->type);
      v[d] = value_at(bv + (3 * k + d) * sv, vel->type);
      if (bo) w[d] = value_at(bo + (3 * k + d) * so, om->type);
    }
    const double r = value_at(br + k * sr, rad->type);
    const int m = bm ? static_cast<int>(int_at(bm + k * sm, mat->type)) : 0;
    if (!x.allFinite() || !v.allFinite() || !w.allFinite() || !std::isfinite(r) || !(r > 0.0))
      throw fail(fmt::format("point {} has a non-finite value or a radius <= 0", k));
    s.add(int_at(bi + k * si, ids->type), x, v, w, r, m);
  }
  return s;
}

std::vector<FrameRef> list_frames(const std::string& run_dir, double dt) {
  std::vector<FrameRef> out;
  const fs::path dir = fs::path(run_dir) / "particles";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::optional<std::int64_t> step = io::frame_step(e.path());
    if (!step) continue;
    FrameRef f;
    f.step = *step;
    f.time = static_cast<double>(f.step) * dt;
    f.path = fs::absolute(e.path()).string();
    out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FrameRef& a, const FrameRef& b) { return a.step < b.step; });
  return out;
}

FrameRef nearest_frame(const std::vector<FrameRef>& frames, double target, bool by_step, double t_star,
                       const std::string& run_dir) {
  if (frames.empty()) throw InputError(fmt::format("{}: the run has no VTK frames (particles/frame-*.vtp)", run_dir));
  if (!by_step && !(t_star > 0.0))
    throw InputError(fmt::format("{}: --tstar needs t* > 0 (a swirl body force); use --frame STEP", run_dir));
  const FrameRef* best = &frames.front();
  double best_d = HUGE_VAL;
  auto key_of = [&](const FrameRef& f) { return by_step ? static_cast<double>(f.step) : f.time / t_star; };
  for (const FrameRef& f : frames) {
    const double d = std::abs(key_of(f) - target);
    if (d < best_d) { best_d = d; best = &f; }
  }
  // a request outside the frames (beyond the run's end, before its start) is refused, not answered
  // with the nearest end: half the largest gap between frames is the reach of a frame at either end
  const double first = key_of(frames.front()), last = key_of(frames.back());
  double gap = 0.0;
  for (std::size_t i = 1; i < frames.size(); ++i) gap = std::max(gap, key_of(frames[i]) - key_of(frames[i - 1]));
  const double reach = 0.5 * gap + 1e-9 * std::max(1.0, std::abs(target));
  const bool outside = !std::isfinite(target) || target > last + reach || target < first - reach;
  // runs shortened for trying commands (SLAGDEM_MAX_STEPS, see run_step_limit) stand in with their
  // nearest end, said on stderr
  const char* limit = std::getenv("SLAGDEM_MAX_STEPS");
  if (outside && std::isfinite(target) && limit != nullptr && *limit != '\0') {
    std::cerr << fmt::format("slagdem: warning: {}: no frame near {} {} (the frames span {:.6g} to {:.6g}); "
                             "SLAGDEM_MAX_STEPS={} is set, so the nearest one, {:.6g}, is used\n",
                             run_dir, by_step ? "step" : "t/t* =", target, first, last, limit, key_of(*best));
    return *best;
  }
  if (outside)
    throw InputError(fmt::format("{}: no frame near {} {} — the frames span {} {:.6g} to {:.6g}; choose a time within "
                                 "them, or continue the run (slagdem restart {} --end-tstar ...)",
                                 run_dir, by_step ? "step" : "t/t* =", target, by_step ? "steps" : "t/t*", first, last,
                                 run_dir));
  return *best;
}

Snapshot read_final_state(const std::string& path, const Case& c) {
  // the particle-file reader accepts wall contacts (overlaps up to the run's overlap guard)
  Case any_count = c;
  any_count.particles.count = -1;
  const Particles p = io::read_particle_file(path, any_count);
  Snapshot s;
  s.source = path;
  s.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) s.add(p.id[i], p.x[i], p.v[i], p.omega[i], p.radius[i], p.material[i]);
  return s;
}

}  // namespace slagdem::analysis
