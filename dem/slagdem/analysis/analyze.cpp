#include "slagdem/analysis/analyze.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/checkpoint.hpp"
#include "slagdem/io/csv.hpp"
#include "slagdem/io/output.hpp"

extern char** environ;

namespace slagdem::analysis {

namespace fs = std::filesystem;
using io::InputError;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- small text helpers -----------------------------------------------------------------------

std::string csvnum(double x) { return std::isfinite(x) ? fmt::format("{:.10g}", x) : std::string("nan"); }

std::string csvq(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}


using Json = nlohmann::ordered_json;

// a number of analysis.json: 10 significant digits (as the CSVs), null when not finite
Json jnum(double x) { return std::isfinite(x) ? Json(std::strtod(fmt::format("{:.10g}", x).c_str(), nullptr)) : Json(nullptr); }

Json stats_json(const Stats& s) {
  return {{"n", s.n}, {"mean", jnum(s.mean)}, {"std", jnum(s.std)}, {"min", jnum(s.min)}, {"median", jnum(s.median)},
          {"max", jnum(s.max)}};
}

template <class T>
Json list_json(const std::vector<T>& v) {
  Json o = Json::array();
  for (const T& x : v) {
    if constexpr (std::is_floating_point_v<T>) o.push_back(jnum(x));
    else o.push_back(x);
  }
  return o;
}

Json hist_json(const Histogram& h) { return {{"edges", list_json(h.edges)}, {"counts", list_json(h.counts)}}; }

std::string hist_csv(const Histogram& h) {
  std::string o = "bin_lo,bin_hi,count\n";
  for (std::size_t k = 0; k < h.counts.size(); ++k)
    o += fmt::format("{},{},{}\n", csvnum(h.edges[k]), csvnum(h.edges[k + 1]), h.counts[k]);
  return o;
}

// summary.json of a run folder; an empty object when the file is absent or not JSON
nlohmann::json read_summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return nlohmann::json::object();
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() ? j : nlohmann::json::object();
}

// run name: summary.json "name" ("" without one; the callers fall back on the case name, the folder name)
std::string summary_name(const fs::path& dir) {
  const nlohmann::json j = read_summary(dir);
  const auto it = j.find("name");
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

Case read_run_case(const fs::path& dir) {
  const fs::path cp = dir / "case.resolved.yaml";
  if (!fs::is_directory(dir)) throw InputError(fmt::format("{}: no such run folder", dir.string()));
  if (!fs::is_regular_file(cp))
    throw InputError(fmt::format("{}: not a slagdem run folder (no case.resolved.yaml)", dir.string()));
  try {
    return io::read_case(cp.string());
  } catch (const InputError& first) {
    // the particle file the run started from may be gone; the analysis does not need it
    try {
      return io::read_case(cp.string(), {"particles.insertion={type: random_cylinder}", "particles.count=1"});
    } catch (const InputError&) {
      throw first;
    }
  }
}

std::string frame_kind_name(const FrameChoice& f) {
  switch (f.kind) {
    case FrameChoice::Kind::step: return "frame (--frame)";
    case FrameChoice::Kind::tstar: return "frame (--tstar)";
    case FrameChoice::Kind::wall_reached: return "frame (--wall-reached)";
    default: return "final_state";
  }
}

// The last step of a run's energy.csv (how far the run has got); -1 without rows.
std::int64_t last_energy_step(const fs::path& dir) {
  std::ifstream in(dir / "energy.csv", std::ios::binary);
  if (!in) return -1;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff back = std::min<std::streamoff>(size, 4096);
  in.seekg(size - back);
  std::string tail(static_cast<std::size_t>(back), '\0');
  in.read(tail.data(), back);
  std::istringstream lines(tail);
  std::string line, last;
  while (std::getline(lines, line))
    if (!line.empty() && line[0] >= '0' && line[0] <= '9') last = line;
  if (last.empty()) return -1;
  return std::strtoll(last.c_str(), nullptr, 10);
}

// What an analysis is of (analysis.json "basis"; see write_analysis).
Json analysis_basis(const Case& c, std::int64_t run_steps, const FrameChoice& requested, const Options& o,
                    const EquilibriumOptions& e) {
  Json b;
  b["case_digest"] = fmt::format("{:016x}", io::case_digest(c));
  b["run_steps"] = run_steps;
  b["state"] = frame_kind_name(requested);
  b["requested"] = requested.kind == FrameChoice::Kind::final_state ? Json(nullptr) : jnum(requested.value);
  b["options"] = {{"bins", o.bins},
                  {"bin_width", jnum(o.bin_width)},
                  {"near_wall_width", jnum(o.near_wall_width)},
                  {"contact_tolerance", jnum(o.contact_tolerance)},
                  {"coverage_cells_per_radius", o.coverage_cells_per_radius},
                  {"impact_speed_bins", o.impact_speed_bins},
                  {"impact_angle_bin", jnum(o.impact_angle_bin)}};
  b["equilibrium"] = {{"window", jnum(e.window)},
                      {"drift_tolerance", jnum(e.drift_tolerance)},
                      {"cv_tolerance", jnum(e.cv_tolerance)},
                      {"floor", jnum(e.floor)},
                      {"min_samples", e.min_samples}};
  return b;
}

// Why the analysis stored in `dir` is not the one asked for ("" when it is).
std::string stale_reason(const fs::path& dir, const Json& want) {
  const fs::path aj = dir / "analysis" / "analysis.json";
  if (!fs::is_regular_file(aj) || !fs::is_regular_file(dir / "analysis" / "metrics.csv")) return "no analysis yet";
  std::ifstream in(aj);
  const Json have = Json::parse(in, nullptr, false);
  if (!have.is_object() || !have.contains("basis")) return "its analysis does not record what it is of";
  const Json& b = have.at("basis");
  if (b.value("case_digest", Json()) != want["case_digest"]) return "its analysis is of another run (another case)";
  if (b.value("state", Json()) != want["state"] || b.value("requested", Json()) != want["requested"]) {
    const auto what = [](const Json& x) {
      const Json r = x.value("requested", Json());
      return x.value("state", std::string("?")) + (r.is_number() ? fmt::format(" {}", r.dump()) : std::string());
    };
    return fmt::format("its analysis is of the {}, asked: the {}", what(b), what(want));
  }
  if (b.value("run_steps", Json()) != want["run_steps"])
    return fmt::format("its analysis is of the run at step {}, the run is now at step {}", b.value("run_steps", Json()).dump(),
                       want["run_steps"].dump());
  if (b.value("options", Json()) != want["options"] || b.value("equilibrium", Json()) != want["equilibrium"])
    return "its analysis was made with other analysis options";
  return "";
}

void add(std::vector<Metric>& m, const std::string& group, const std::string& key, double v, const std::string& unit,
         const std::string& what, bool integer = false) {
  m.push_back(Metric{group, key, v, unit, what, integer});
}

std::vector<Metric> build_metrics(const RunAnalysis& r) {
  const SnapshotAnalysis& a = r.a;
  const Layer& L = a.layer;
  const double d = a.ctx.diameter;
  const double n = std::max<double>(1.0, static_cast<double>(a.n));
  std::vector<Metric> m;
  add(m, "state", "particles", static_cast<double>(a.n), "", "particles in the analysed state", true);
  add(m, "state", "frame_step", static_cast<double>(r.snap.step), "", "time step of the analysed state", true);
  add(m, "state", "frame_t_over_tstar", r.t_star > 0 && r.snap.time >= 0 ? r.snap.time / r.t_star : kNaN, "t*",
      "time of the analysed state");
  add(m, "state", "diameter", d, "m", "d = 2 R, R the mean particle radius (length unit below)");
  add(m, "state", "near_wall_width", a.ctx.near_wall_width / d, "d", "W: the near-wall region is s <= W");
  add(m, "regions", "share_body_force_region", static_cast<double>(a.in_body_force_region) / n, "",
      "share of particles still inside the body-force region rho < r'");
  add(m, "regions", "share_near_wall_region", static_cast<double>(a.in_near_wall_region) / n, "",
      "share of particles with s <= W");
  add(m, "regions", "share_touching_wall", static_cast<double>(a.touching_wall) / n, "",
      "share of particles touching the cylinder wall");
  add(m, "layer", "thickness_h90", L.h90 / d, "d", "90 % of the near-wall particles lie within this distance (s_i + R_i)");
  add(m, "layer", "layers_h90", L.layers_h90, "", "1 + (h90 - d) / (sqrt(2/3) d)");
  add(m, "layer", "thickness_half_peak", L.h_half / d, "d", "distance where the solid fraction falls below half its peak");
  add(m, "layer", "layers_half_peak", L.layers_half, "", "1 + (h_half - d) / (sqrt(2/3) d)");
  add(m, "layer", "thickness_connected", L.h_connected / d, "d",
      "2 x mean s of the particles of wall-connected clusters");
  add(m, "layer", "layers_connected", L.layers_connected, "", "1 + (h_conn - d) / (sqrt(2/3) d)");
  add(m, "layer", "extent_connected", L.extent_connected / d, "d", "max s_i + R_i of the wall-connected particles");
  add(m, "layer", "share_wall_connected", static_cast<double>(L.connected_particles) / n, "",
      "share of particles in clusters that touch the wall");
  add(m, "layer", "layers_peaks", L.layers_peaks, "", "peaks of the number-density profile within s <= W", true);
  add(m, "layer", "peak_solid_fraction", L.peak_solid_fraction, "", "largest solid fraction of the profile");
  add(m, "layer", "first_layer_solid_fraction", L.first_layer_solid_fraction, "", "solid fraction of the shell 0 <= s < d");
  add(m, "layer", "first_layer_void_fraction", L.first_layer_void_fraction, "", "1 - first_layer_solid_fraction");
  add(m, "layer", "wall_coverage", L.coverage, "", "fraction of the wall area shadowed by the touching particles");
  add(m, "layer", "azimuthal_cv", L.azimuthal_cv, "",
      "std / mean of the near-wall particle counts in sectors of 10 d of wall (deposit non-uniformity along the wall)");
  add(m, "layer", "azimuthal_cv_over_random", L.azimuthal_cv_over_random, "",
      "azimuthal_cv over its value for random placement, 1/sqrt(mean count): < 1 more even, > 1 clustered");
  add(m, "contacts", "pair_contacts", static_cast<double>(a.contacts.pairs.size()), "", "particle pairs in contact (overlap > 0)", true);
  add(m, "contacts", "wall_contacts", static_cast<double>(a.contacts.cylinder_contacts + a.contacts.plane_contact_total), "",
      "particle-wall contacts (cylinder and z walls)", true);
  add(m, "contacts", "coordination", a.coordination, "", "mean pair contacts per particle (2 pairs / N)");
  add(m, "contacts", "wall_contacts_per_particle", a.wall_contacts_per_particle, "", "wall contacts / N");
  add(m, "contacts", "coordination_touching", a.coordination_touching, "",
      "mean pair contacts of the particles touching the wall");
  add(m, "contacts", "share_rattlers", static_cast<double>(a.rattlers) / n, "", "share of particles without any contact");
  add(m, "clusters", "clusters", static_cast<double>(a.cluster_count), "", "clusters of touching particles (singles count)", true);
  add(m, "clusters", "largest_cluster", static_cast<double>(a.largest_cluster), "", "particles in the largest cluster", true);
  add(m, "clusters", "mean_cluster_size", a.mean_cluster_size, "", "N / clusters");
  add(m, "clusters", "weight_mean_cluster_size", a.weight_mean_cluster_size, "", "sum size^2 / N (size of a random particle's cluster)");
  add(m, "clusters", "share_in_clusters", a.share_in_clusters, "", "share of particles in clusters of 2 or more");
  add(m, "clusters", "wall_connected_clusters", static_cast<double>(a.wall_connected_clusters), "",
      "clusters holding a particle that touches the wall", true);
  const ImpactSummary& im = r.imp;
  add(m, "impacts", "impacts", static_cast<double>(im.n), "", "particles that have touched a wall (wall_impacts.csv)", true);
  add(m, "impacts", "share_impacted", static_cast<double>(im.n) / n, "", "impacts / N");
  add(m, "impacts", "impact_speed_mean", im.speed.mean, "m/s", "mean speed at the first wall contact");
  add(m, "impacts", "impact_speed_std", im.speed.std, "m/s", "its standard deviation");
  add(m, "impacts", "impact_speed_median", im.speed.median, "m/s", "median impact speed");
  add(m, "impacts", "impact_speed_max", im.speed.max, "m/s", "largest impact speed");
  add(m, "impacts", "impact_normal_speed_mean", im.normal_speed.mean, "m/s", "mean normal (towards the wall) speed at impact");
  add(m, "impacts", "impact_tangential_speed_mean", im.tangential_speed.mean, "m/s", "mean tangential speed at impact");
  add(m, "impacts", "impact_angle_mean", im.angle.mean, "deg", "mean impact angle from the wall plane (90 = head-on)");
  add(m, "impacts", "impact_angle_std", im.angle.std, "deg", "its standard deviation");
  add(m, "impacts", "impact_angle_median", im.angle.median, "deg", "median impact angle");
  add(m, "impacts", "first_impact_t_over_tstar", im.time_tstar.min, "t*", "time of the first wall impact");
  add(m, "impacts", "median_impact_t_over_tstar", im.time_tstar.median, "t*", "median time of the first wall contacts");
  double kt = 0.0;
  for (const RegionEnergy& e : a.energy) kt += e.total();
  add(m, "energy", "kinetic_energy", kt, "J", "kinetic energy of the analysed state");
  for (const RegionEnergy& e : a.energy) {
    const std::string where = e.name == "wall" ? "touching the wall" : e.name == "layer" ? "in the near-wall region, not touching" : "elsewhere (s > W)";
    add(m, "energy", "particles_" + e.name, static_cast<double>(e.count), "", "particles " + where, true);
    add(m, "energy", "kinetic_translational_" + e.name, e.translational, "J", "translational kinetic energy, particles " + where);
    add(m, "energy", "kinetic_rotational_" + e.name, e.rotational, "J", "rotational kinetic energy, particles " + where);
  }
  const Equilibrium& q = r.eq;
  add(m, "equilibrium", "kinetic_energy_max", q.k_max, "J", "largest K of energy.csv");
  add(m, "equilibrium", "plateau_reached", q.reached ? 1.0 : 0.0, "", "1 if K reaches a plateau (see the method)", true);
  add(m, "equilibrium", "plateau_t_over_tstar", q.reached ? q.t_eq : kNaN, "t*", "t_eq: start of the plateau");
  add(m, "equilibrium", "plateau_mean", q.reached ? q.mean : kNaN, "J", "mean K over t >= t_eq");
  add(m, "equilibrium", "plateau_std", q.reached ? q.std : kNaN, "J", "standard deviation of K over t >= t_eq");
  add(m, "equilibrium", "plateau_mean_over_max", q.reached ? q.mean / q.k_max : kNaN, "", "plateau mean / max K of the run");
  add(m, "equilibrium", "plateau_cv", q.reached && q.mean > 0 ? q.std / q.mean : kNaN, "", "plateau std / mean");
  add(m, "equilibrium", "plateau_at_rest", q.reached && q.at_rest ? 1.0 : 0.0, "", "1 if the plateau is below floor x max K", true);
  return m;
}

}  // namespace

std::optional<std::vector<Metric>> stored_analysis(const std::string& dir, const FrameChoice& frame, const Options& o,
                                                   const EquilibriumOptions& e) {
  const fs::path d(dir);
  if (!fs::is_regular_file(d / "case.resolved.yaml")) return std::nullopt;
  Case c;
  try {
    c = read_run_case(d);
  } catch (const InputError&) {
    return std::nullopt;
  }
  if (!stale_reason(d, analysis_basis(c, last_energy_step(d), frame, o, e)).empty()) return std::nullopt;
  return read_metrics_csv((d / "analysis" / "metrics.csv").string());
}

EnergySeries read_energy(const std::string& path) {
  EnergySeries e;
  std::ifstream in(path);
  if (!in) return e;
  std::string line;
  if (!std::getline(in, line)) return e;
  const std::vector<std::string> head = io::split_csv_line(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < head.size(); ++k) col[head[k]] = k;
  for (const char* need : {"step", "time", "kinetic_energy"})
    if (!col.count(need)) throw InputError(fmt::format("{}:1: missing column '{}'", path, need));
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> c = io::split_csv_line(line);
    if (c.size() != head.size())
      throw InputError(fmt::format("{}:{}: {} fields, the header has {}", path, lineno, c.size(), head.size()));
    auto val = [&](const char* name) {
      if (!col.count(name)) return kNaN;
      try {
        return std::stod(c[col[name]]);
      } catch (...) {
        throw InputError(fmt::format("{}:{}: column '{}' is not a number", path, lineno, name));
      }
    };
    e.step.push_back(static_cast<std::int64_t>(val("step")));
    e.time.push_back(val("time"));
    e.t_over_tstar.push_back(col.count("t_over_tstar") ? val("t_over_tstar") : kNaN);
    e.k.push_back(val("kinetic_energy"));
    e.k_trans.push_back(val("kinetic_energy_translational"));
    e.k_rot.push_back(val("kinetic_energy_rotational"));
    e.pair_contacts.push_back(col.count("pair_contacts") ? static_cast<std::int64_t>(val("pair_contacts")) : -1);
    e.wall_contacts.push_back(col.count("wall_contacts") ? static_cast<std::int64_t>(val("wall_contacts")) : -1);
  }
  return e;
}

RunAnalysis analyze_run(const std::string& dir_s, const FrameChoice& frame, const Options& o,
                        const EquilibriumOptions& eo) {
  if (o.bins < 1) throw InputError(fmt::format("--bins {} must be >= 1", o.bins));
  if (!(o.bin_width > 0.0)) throw InputError(fmt::format("--bin-width {} must be > 0", o.bin_width));
  const fs::path dir(dir_s);
  RunAnalysis r;
  r.dir = fs::absolute(dir).lexically_normal().string();
  r.config = read_run_case(dir);
  r.opts = o;
  r.eq_opts = eo;
  r.frame = frame;
  r.requested = frame;
  r.run_steps = last_energy_step(dir);
  const Derived dv = derive(r.config);
  r.t_star = dv.t_star;
  r.dt = r.config.time.dt;
  r.name = summary_name(dir);
  if (r.name.empty()) r.name = r.config.name;

  const fs::path fsp = dir / "final_state.csv";
  FrameChoice use = frame;
  std::optional<std::vector<Impact>> impacts;  // wall_impacts.csv, when the frame choice needs it first
  if (frame.kind == FrameChoice::Kind::wall_reached) {
    // the step of the value-th first wall touch (wall_impacts.csv holds each particle's first, in step order)
    impacts = read_impacts((dir / "wall_impacts.csv").string());
    const std::vector<Impact>& first = *impacts;
    const double n = frame.value;
    if (!(n >= 1.0) || n != std::floor(n))
      throw InputError(fmt::format("--wall-reached {}: expected a whole number of particles >= 1", n));
    if (static_cast<double>(first.size()) < n)
      throw InputError(fmt::format("{}: only {} particles have reached the wall in this run, not {} (--wall-reached)",
                                   dir_s, first.size(), n));
    std::vector<std::int64_t> steps;
    steps.reserve(first.size());
    for (const Impact& m : first) steps.push_back(m.step);
    std::sort(steps.begin(), steps.end());
    use = FrameChoice{FrameChoice::Kind::step, static_cast<double>(steps[static_cast<std::size_t>(n) - 1])};
    r.note = fmt::format("particle {:.0f} reached the wall at step {}: analysed the frame nearest it", n,
                         static_cast<std::int64_t>(use.value));
  }
  if (frame.kind == FrameChoice::Kind::final_state && !fs::is_regular_file(fsp)) {
    // a stopped run (signal, physical fault): its newest frame is the latest state there is
    const std::vector<FrameRef> frames = list_frames(dir_s, r.dt);
    if (frames.empty())
      throw InputError(fmt::format("{}: no final_state.csv and no VTK frames: nothing to analyse", dir_s));
    use = FrameChoice{FrameChoice::Kind::step, static_cast<double>(frames.back().step)};
    r.note = fmt::format("the run has no final_state.csv (not finished): analysed its last frame, step {}",
                         frames.back().step);
    r.frame = use;
  }
  if (use.kind == FrameChoice::Kind::final_state) {
    r.snap = read_final_state(fsp.string(), r.config);
    const nlohmann::json sj = read_summary(dir);
    if (const auto st = sj.find("steps"); st != sj.end() && st->is_number_integer()) r.snap.step = st->get<std::int64_t>();
    if (const auto t = sj.find("time"); t != sj.end() && t->is_number()) r.snap.time = t->get<double>();
  } else {
    const std::vector<FrameRef> frames = list_frames(dir_s, r.dt);
    const FrameRef f = nearest_frame(frames, use.value, use.kind == FrameChoice::Kind::step, r.t_star, dir_s);
    r.snap = read_vtp(f.path);
    r.snap.step = f.step;
    r.snap.time = f.time;
    for (int m : r.snap.material)
      if (m < 0 || m >= static_cast<int>(r.config.materials.size()))
        throw InputError(fmt::format("{}: material index {} is not a material of the case", f.path, m));
  }
  const Context ctx = make_context(r.config, r.snap, o);
  r.a = analyze_snapshot(r.snap, ctx, o);

  r.impacts = impacts ? std::move(*impacts) : read_impacts((dir / "wall_impacts.csv").string());
  if (use.kind != FrameChoice::Kind::final_state) {  // impacts up to the analysed state
    std::erase_if(r.impacts, [&](const Impact& m) { return m.step > r.snap.step; });
  }
  r.imp = summarize_impacts(r.impacts, o, r.t_star);

  r.energy = read_energy((dir / "energy.csv").string());
  if (r.t_star > 0.0 && !r.energy.k.empty()) {
    std::vector<double> t(r.energy.time.size());  // the run's own t/t* column, as the K* plot uses
    for (std::size_t i = 0; i < t.size(); ++i)
      t[i] = std::isfinite(r.energy.t_over_tstar[i]) ? r.energy.t_over_tstar[i] : r.energy.time[i] / r.t_star;
    r.eq = detect_equilibrium(t, r.energy.k, eo);
  } else {
    r.eq.reason = r.energy.k.empty() ? "no energy.csv" : "no t* (the case has no swirl body force and no time.t_star)";
    if (!r.energy.k.empty()) r.eq.k_max = *std::max_element(r.energy.k.begin(), r.energy.k.end());
  }
  r.metrics = build_metrics(r);
  return r;
}

void write_analysis(const RunAnalysis& r, const std::string& out_dir) {
  const fs::path out(out_dir);
  fs::path stage = out;
  stage += ".tmp";
  std::error_code ec;
  fs::remove_all(stage, ec);
  fs::create_directories(stage);
  const SnapshotAnalysis& a = r.a;
  const Context& ctx = a.ctx;
  const double d = ctx.diameter;
  auto put = [&](const std::string& name, const std::string& text) { io::write_file_atomic(stage / name, text); };

  // profiles
  {
    std::string s =
        "bin,s_inner,s_outer,s_mid_over_d,volume,solid_fraction,number_density,count,mean_speed,mean_v_rho,"
        "mean_v_theta,mean_v_z\n";
    for (std::size_t k = 0; k < a.profile.size(); ++k) {
      const ProfileBin& b = a.profile[k];
      s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", k, csvnum(b.s_in), csvnum(b.s_out),
                       csvnum(0.5 * (b.s_in + b.s_out) / d), csvnum(b.volume), csvnum(b.solid_fraction),
                       csvnum(b.number_density), b.count, csvnum(b.mean_speed), csvnum(b.mean_v_rho),
                       csvnum(b.mean_v_theta), csvnum(b.mean_v_z));
    }
    put("profiles.csv", s);
  }
  // clusters
  {
    std::string s = "size,clusters,particles\n";
    for (const auto& [sz, cnt] : a.cluster_size_hist) s += fmt::format("{},{},{}\n", sz, cnt, sz * cnt);
    put("clusters.csv", s);
  }
  // coordination
  {
    std::vector<std::int64_t> touching(a.coordination_hist.size(), 0);
    for (std::size_t i = 0; i < a.contacts.pair_count.size(); ++i)
      if (a.contacts.touches_cylinder[i]) ++touching[static_cast<std::size_t>(a.contacts.pair_count[i])];
    std::string s = "pair_contacts,particles,particles_touching_wall\n";
    for (std::size_t k = 0; k < a.coordination_hist.size(); ++k)
      s += fmt::format("{},{},{}\n", k, a.coordination_hist[k], touching[k]);
    put("coordination.csv", s);
  }
  put("impacts_speed.csv", hist_csv(r.imp.speed_hist));
  put("impacts_angle.csv", hist_csv(r.imp.angle_hist));
  // energy by region
  {
    std::string s = "region,particles,kinetic_energy,translational,rotational\n";
    for (const RegionEnergy& e : a.energy)
      s += fmt::format("{},{},{},{},{}\n", e.name, e.count, csvnum(e.total()), csvnum(e.translational), csvnum(e.rotational));
    put("energy_regions.csv", s);
  }
  // the analysed state, per particle
  {
    static constexpr const char* region_name[] = {"wall", "layer", "rest"};
    std::string s =
        "id,x,y,z,vx,vy,vz,wx,wy,wz,radius,rho,theta,s,speed,touching_wall,pair_contacts,cluster,cluster_size,"
        "wall_connected,region\n";
    const Snapshot& p = r.snap;
    std::vector<std::size_t> order(p.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p.id[x] < p.id[y]; });
    fmt::memory_buffer b;
    for (std::size_t i : order) {
      const double rho = std::sqrt(p.x[i].x() * p.x[i].x() + p.x[i].y() * p.x[i].y());
      const std::uint32_t cl = a.clusters.label[i];
      fmt::format_to(std::back_inserter(b), "{},{:.12g},{:.12g},{:.12g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.12g},{:.12g},{:.9g},{:.9g},{:.9g},{},{},{},{},{},{}\n",
                     p.id[i], p.x[i].x(), p.x[i].y(), p.x[i].z(), p.v[i].x(), p.v[i].y(), p.v[i].z(), p.omega[i].x(),
                     p.omega[i].y(), p.omega[i].z(), p.radius[i], rho, std::atan2(p.x[i].y(), p.x[i].x()), ctx.rc - rho,
                     p.v[i].norm(), int(a.contacts.touches_cylinder[i]), a.contacts.pair_count[i], cl,
                     a.clusters.size[cl], int(a.clusters.touches_wall[cl]), region_name[a.region[i]]);
    }
    put("state.csv", s + fmt::to_string(b));
  }
  // metrics
  {
    std::string s = "group,metric,value,unit,type,description\n";
    for (const Metric& m : r.metrics)
      s += fmt::format("{},{},{},{},{},{}\n", m.group, m.key, csvnum(m.value), m.unit, m.integer ? "int" : "real",
                       csvq(m.description));
    put("metrics.csv", s);
  }
  // analysis.json
  {
    const Layer& L = a.layer;
    const Equilibrium& q = r.eq;
    const ImpactSummary& im = r.imp;
    Json j;
    j["run"] = {{"dir", r.dir}, {"name", r.name}, {"t_star", jnum(r.t_star)}, {"dt", jnum(r.dt)}};
    j["basis"] = analysis_basis(r.config, r.run_steps, r.requested, r.opts, r.eq_opts);
    j["frame"] = {{"kind", frame_kind_name(r.frame)},
                  {"note", r.note},
                  {"requested", r.frame.kind == FrameChoice::Kind::final_state ? Json(nullptr) : jnum(r.frame.value)},
                  {"source", r.snap.source},
                  {"step", r.snap.step},
                  {"time", jnum(r.snap.time)},
                  {"t_over_tstar", jnum(r.t_star > 0 && r.snap.time >= 0 ? r.snap.time / r.t_star : kNaN)}};
    j["options"] = {{"bins", r.opts.bins},
                    {"bin_width_diameters", jnum(r.opts.bin_width)},
                    {"near_wall_width", jnum(ctx.near_wall_width)},
                    {"contact_tolerance", jnum(r.opts.contact_tolerance)},
                    {"coverage_cells_per_radius", r.opts.coverage_cells_per_radius},
                    {"impact_speed_bins", r.opts.impact_speed_bins},
                    {"impact_angle_bin_deg", jnum(r.opts.impact_angle_bin)}};
    j["geometry"] = {{"cylinder_radius", jnum(ctx.rc)},   {"z_min", jnum(ctx.z_min)},
                     {"z_max", jnum(ctx.z_max)},          {"periodic_z", ctx.periodic},
                     {"cutoff_radius", jnum(ctx.cutoff_radius)}, {"swirl", ctx.swirl},
                     {"particle_radius", jnum(ctx.radius)}, {"diameter", jnum(d)},
                     {"near_wall_width", jnum(ctx.near_wall_width)}};
    j["regions"] = {{"particles", a.n},
                    {"in_body_force_region", a.in_body_force_region},
                    {"in_near_wall_region", a.in_near_wall_region},
                    {"touching_wall", a.touching_wall}};
    j["layer"] = {{"near_wall_particles", L.near_wall_particles},
                  {"h90", jnum(L.h90)},
                  {"h_half", jnum(L.h_half)},
                  {"h_half_found", L.h_half_found},
                  {"h_connected", jnum(L.h_connected)},
                  {"extent_connected", jnum(L.extent_connected)},
                  {"connected_particles", L.connected_particles},
                  {"layers_h90", jnum(L.layers_h90)},
                  {"layers_half", jnum(L.layers_half)},
                  {"layers_connected", jnum(L.layers_connected)},
                  {"layers_peaks", L.layers_peaks},
                  {"peak_solid_fraction", jnum(L.peak_solid_fraction)},
                  {"peak_solid_fraction_s", jnum(L.peak_solid_fraction_s)},
                  {"first_layer_solid_fraction", jnum(L.first_layer_solid_fraction)},
                  {"first_layer_void_fraction", jnum(L.first_layer_void_fraction)},
                  {"wall_coverage", jnum(L.coverage)}};
    j["coordination"] = {{"pair_contacts", a.contacts.pairs.size()},
                         {"cylinder_contacts", a.contacts.cylinder_contacts},
                         {"plane_contacts", a.contacts.plane_contact_total},
                         {"mean", jnum(a.coordination)},
                         {"wall_contacts_per_particle", jnum(a.wall_contacts_per_particle)},
                         {"mean_touching", jnum(a.coordination_touching)},
                         {"rattlers", a.rattlers},
                         {"histogram", list_json(a.coordination_hist)}};
    Json sizes = Json::array();
    for (const auto& [size, count] : a.cluster_size_hist) sizes.push_back({size, count});
    j["clusters"] = {{"count", a.cluster_count},
                     {"largest", a.largest_cluster},
                     {"mean_size", jnum(a.mean_cluster_size)},
                     {"weight_mean_size", jnum(a.weight_mean_cluster_size)},
                     {"share_in_clusters", jnum(a.share_in_clusters)},
                     {"wall_connected", a.wall_connected_clusters},
                     {"size_distribution", sizes}};
    j["impacts"] = {{"count", im.n},
                    {"cylinder", im.n_cylinder},
                    {"planes", im.n_planes},
                    {"speed", stats_json(im.speed)},
                    {"normal_speed", stats_json(im.normal_speed)},
                    {"tangential_speed", stats_json(im.tangential_speed)},
                    {"angle_deg", stats_json(im.angle)},
                    {"t_over_tstar", stats_json(im.time_tstar)},
                    {"speed_histogram", hist_json(im.speed_hist)},
                    {"angle_histogram", hist_json(im.angle_hist)}};
    Json regions = Json::array();
    for (const auto& e : a.energy)
      regions.push_back({{"region", e.name},
                         {"particles", e.count},
                         {"translational", jnum(e.translational)},
                         {"rotational", jnum(e.rotational)}});
    j["energy_regions"] = regions;
    j["equilibrium"] = {{"reached", q.reached},
                        {"reason", q.reason},
                        {"t_eq_over_tstar", q.reached ? jnum(q.t_eq) : Json(nullptr)},
                        {"mean", q.reached ? jnum(q.mean) : Json(nullptr)},
                        {"std", q.reached ? jnum(q.std) : Json(nullptr)},
                        {"k_max", jnum(q.k_max)},
                        {"mean_over_max", q.reached && q.k_max > 0 ? jnum(q.mean / q.k_max) : Json(nullptr)},
                        {"std_over_max", q.reached && q.k_max > 0 ? jnum(q.std / q.k_max) : Json(nullptr)},
                        {"drift", jnum(q.drift)},
                        {"cv", jnum(q.cv)},
                        {"samples", q.samples},
                        {"at_rest", q.at_rest},
                        {"method",
                         {{"window_tstar", jnum(r.eq_opts.window)},
                          {"drift_tolerance", jnum(r.eq_opts.drift_tolerance)},
                          {"cv_tolerance", jnum(r.eq_opts.cv_tolerance)},
                          {"floor", jnum(r.eq_opts.floor)},
                          {"min_samples", r.eq_opts.min_samples}}}};
    Json metrics = Json::object();
    for (const Metric& m : r.metrics) metrics[m.key] = jnum(m.value);
    j["metrics"] = metrics;
    put("analysis.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  }
  fs::remove_all(out, ec);
  fs::rename(stage, out, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot move {} to {}: {}", stage.string(), out.string(), ec.message()));
}

std::vector<Metric> read_metrics_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = io::split_csv_line(line);
  if (head.size() < 6 || head[1] != "metric" || head[2] != "value")
    throw InputError(fmt::format("{}:1: not a metrics.csv of slagdem analyze", path));
  std::vector<Metric> out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> c = io::split_csv_line(line);
    if (c.size() < 6) continue;
    Metric m;
    m.group = c[0];
    m.key = c[1];
    try {
      m.value = c[2] == "nan" ? kNaN : std::stod(c[2]);
    } catch (...) {
      m.value = kNaN;
    }
    m.unit = c[3];
    m.integer = c[4] == "int";
    m.description = c[5];
    out.push_back(m);
  }
  return out;
}

int analyze_command(const std::string& dir, const FrameChoice& frame, const Options& o, const EquilibriumOptions& e,
                    const std::string& out_dir, bool quiet) {
  const RunAnalysis r = analyze_run(dir, frame, o, e);
  const std::string out = out_dir.empty() ? (fs::path(dir) / "analysis").string() : out_dir;
  write_analysis(r, out);
  if (!r.note.empty()) std::cerr << "slagdem analyze: note: " << r.note << "\n";
  if (!quiet) {
    const Layer& L = r.a.layer;
    const double d = r.a.ctx.diameter;
    const double n = std::max<double>(1, static_cast<double>(r.a.n));
    // a value that does not exist (no layer, no impacts) is said so, not printed as nan
    const auto num = [](double x, std::string_view unit) {
      return std::isfinite(x) ? fmt::format("{:.3g}{}", x, unit) : std::string("none");
    };
    std::string layer;
    if (!std::isfinite(L.h90))
      layer = fmt::format("no wall layer (no particle within W = {:.3g} d of the wall)", r.a.ctx.near_wall_width / d);
    else
      layer = fmt::format("layer thickness h90 {}, half-peak {}, wall-connected {}; layers {:.2f} / {:.2f} / {:.2f}, peaks {}",
                          num(L.h90 / d, " d"), num(L.h_half / d, " d"), num(L.h_connected / d, " d"), L.layers_h90,
                          L.layers_half, L.layers_connected, L.layers_peaks);
    std::cout << fmt::format(
        "slagdem analyze: {} ({}), {} particles, state of step {} ({})\n"
        "  touching the wall {:.1f} %{}\n"
        "  {}\n"
        "  wall coverage {:.3f}, first-layer void fraction {}, coordination {:.3f}, clusters {} (largest {})\n"
        "  {}\n"
        "  equilibrium: {}\n"
        "  wrote {}/analysis.json and CSVs\n",
        r.name, r.dir, r.a.n, r.snap.step, fs::path(r.snap.source).filename().string(),
        100.0 * static_cast<double>(r.a.touching_wall) / n,
        r.a.ctx.swirl ? fmt::format(", in the body-force region {:.1f} %", 100.0 * static_cast<double>(r.a.in_body_force_region) / n)
                      : std::string(),
        layer, L.coverage, num(L.first_layer_void_fraction, ""), r.a.coordination, r.a.cluster_count, r.a.largest_cluster,
        r.imp.n > 0 ? fmt::format("impacts {}, mean speed {:.4g} m/s, mean angle {:.3g} deg", r.imp.n, r.imp.speed.mean,
                                  r.imp.angle.mean)
                    : std::string("no wall impacts yet"),
        r.eq.reached ? fmt::format("plateau from t/t* = {:.4g}, K = {:.4g} +- {:.3g} J ({:.3g} of max K){}", r.eq.t_eq, r.eq.mean,
                                   r.eq.std, r.eq.mean / r.eq.k_max, r.eq.at_rest ? ", at rest" : "")
                     : "no plateau: " + r.eq.reason,
        out);
  }
  return 0;
}

// ---- compare ------------------------------------------------------------------------------------

std::string tools_dir() {
  if (const char* e = std::getenv("SLAGDEM_TOOLS"); e && *e) return e;
  {  // an installed slagdem: PREFIX/bin/slagdem and PREFIX/share/slagdem/tools
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    const fs::path installed = exe.parent_path().parent_path() / "share" / "slagdem" / "tools";
    if (!ec && fs::is_regular_file(installed / "analysis" / "compare_plots.py", ec)) return installed.string();
  }
#ifdef SLAGDEM_TOOLS_DIR
  return SLAGDEM_TOOLS_DIR;
#else
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  for (p = p.parent_path(); !p.empty(); p = p.parent_path()) {
    if (fs::is_regular_file(p / "tools" / "analysis" / "compare_plots.py", ec)) return (p / "tools").string();
    if (p == p.root_path()) break;
  }
  return "";
#endif
}

int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

namespace {

double max_k(const fs::path& dir) {
  const EnergySeries e = read_energy((dir / "energy.csv").string());
  if (e.k.empty()) throw InputError(fmt::format("{}: no energy.csv rows (needed for the reference K)", dir.string()));
  return *std::max_element(e.k.begin(), e.k.end());
}

std::string fmt_value(const Metric& m) {
  if (!std::isfinite(m.value)) return "—";
  if (m.integer) return fmt::format("{}", static_cast<long long>(m.value));
  return fmt::format("{:.4g}", m.value);
}

struct FigureInfo {
  std::string png, caption;
  std::vector<std::string> csvs;
};

const std::vector<FigureInfo>& figures() {
  static const std::vector<FigureInfo> f = {
      {"k_star.png", "K* = K / K_ref against t/t*, every run, K_ref the largest K of the reference run; the detected "
                     "plateaus: a dot at t_eq, dashed: their mean, band: ± std", {"k_star.csv", "k_star_plateaus.csv"}},
      {"topview.png", "top views of the analysed states (along the axis), particles to scale, coloured by |v| on one scale",
       {"topview.csv"}},
      {"wall_patch.png", "perspective close-up of a patch of the wall layer (a 2 mm wide strip of the wall, the whole periodic "
                         "height; the wall is the grey plane; colour: distance from the wall)", {"wall_patch.csv"}},
      {"profiles.png", "radial profiles against the distance from the wall (solid fraction, number density, mean speed)",
       {"profiles.csv"}},
      {"impacts.png", "impact speed and angle at the first wall contact (share of each run's impacts per bin)", {"impacts.csv"}},
  };
  return f;
}

}  // namespace

int compare_command(const std::vector<std::string>& dirs_in, const CompareOptions& o) {
  if (dirs_in.empty()) throw InputError("compare: no run folders given");
  if (o.out.empty()) throw InputError("compare: --out REPORT is required");
  if (!o.labels.empty() && o.labels.size() != dirs_in.size())
    throw InputError(fmt::format("compare: {} label(s) for {} run folder(s)", o.labels.size(), dirs_in.size()));
  std::vector<fs::path> dirs;
  for (const std::string& d : dirs_in) {
    const fs::path p(d);
    if (!fs::is_directory(p)) throw InputError(fmt::format("{}: no such run folder", d));
    if (!fs::is_regular_file(p / "case.resolved.yaml"))
      throw InputError(fmt::format("{}: not a slagdem run folder (no case.resolved.yaml)", d));
    if (!fs::is_regular_file(p / "energy.csv")) throw InputError(fmt::format("{}: no energy.csv", d));
    dirs.push_back(fs::absolute(p).lexically_normal());
  }
  // analyse what has no analysis yet
  std::vector<std::vector<Metric>> metrics;
  std::vector<std::string> names, frames;
  for (const fs::path& d : dirs) {
    // the stored analysis is used only when it is of the state asked for, of this run as it is now
    const std::string why =
        o.reanalyze ? std::string("--reanalyze")
                    : stale_reason(d, analysis_basis(read_run_case(d), last_energy_step(d), o.frame, o.analysis, o.equilibrium));
    if (!why.empty()) {
      if (!o.quiet) std::cerr << "slagdem compare: analysing " << d.string() << " (" << why << ")\n";
      const RunAnalysis r = analyze_run(d.string(), o.frame, o.analysis, o.equilibrium);
      if (!r.note.empty()) std::cerr << "slagdem compare: note: " << d.string() << ": " << r.note << "\n";
      write_analysis(r, (d / "analysis").string());
    }
    metrics.push_back(read_metrics_csv((d / "analysis" / "metrics.csv").string()));
    std::string nm = summary_name(d);
    names.push_back(nm.empty() ? d.filename().string() : nm);
  }
  std::vector<std::string> labels = o.labels.empty() ? names : o.labels;
  if (o.labels.empty()) {  // runs of one case under --set share its name: label them by their folders
    std::set<std::string> seen, twice;
    for (const std::string& l : labels)
      if (!seen.insert(l).second) twice.insert(l);
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (twice.count(labels[i]))
        labels[i] = (dirs[i].has_filename() ? dirs[i].filename() : dirs[i].parent_path().filename()).string();
  }
  {
    std::set<std::string> seen;
    for (const std::string& l : labels)
      if (!seen.insert(l).second)
        throw InputError(fmt::format("compare: the label '{}' is used twice (give distinct --labels)", l));
  }
  // reference run
  fs::path ref_dir;
  std::string ref_label;
  if (o.reference.empty()) {
    for (std::size_t i = 0; i < dirs.size() && ref_dir.empty(); ++i)
      if (labels[i].find("nsp-nsw") != std::string::npos || names[i].find("nsp-nsw") != std::string::npos ||
          dirs[i].filename().string().find("nsp-nsw") != std::string::npos)
        ref_dir = dirs[i], ref_label = labels[i];
    if (ref_dir.empty()) ref_dir = dirs[0], ref_label = labels[0];
  } else {
    for (std::size_t i = 0; i < dirs.size() && ref_dir.empty(); ++i)
      if (o.reference == labels[i] || o.reference == names[i]) ref_dir = dirs[i], ref_label = labels[i];
    if (ref_dir.empty() && fs::is_directory(o.reference)) {
      const fs::path p = fs::absolute(o.reference).lexically_normal();
      for (std::size_t i = 0; i < dirs.size() && ref_dir.empty(); ++i) {
        std::error_code ec;
        if (fs::equivalent(p, dirs[i], ec)) ref_dir = dirs[i], ref_label = labels[i];
      }
      if (ref_dir.empty()) {
        ref_dir = p;
        const std::string nm = summary_name(p);
        ref_label = nm.empty() ? p.filename().string() : nm;
      }
    }
    if (ref_dir.empty())
      throw InputError(fmt::format("compare: --reference '{}' is neither a label, a run name nor a run folder", o.reference));
  }
  const double k_ref = max_k(ref_dir);
  if (!(k_ref > 0.0)) throw InputError(fmt::format("{}: the reference run has no positive kinetic energy", ref_dir.string()));

  const fs::path out = fs::absolute(o.out).lexically_normal();
  fs::create_directories(out);

  // side-by-side table (also as CSV)
  std::vector<std::string> keys;
  std::map<std::string, Metric> info;
  for (const auto& ms : metrics)
    for (const Metric& m : ms)
      if (!info.count(m.key)) keys.push_back(m.key), info[m.key] = m;
  auto value_of = [&](std::size_t run, const std::string& key) -> const Metric* {
    for (const Metric& m : metrics[run])
      if (m.key == key) return &m;
    return nullptr;
  };
  // K* rows (normalised by K_ref)
  std::vector<Metric> extra_rows;
  std::vector<std::vector<double>> extra_vals;
  for (const char* key : {"kinetic_energy_max", "plateau_mean", "plateau_std"}) {
    Metric m;
    m.group = "equilibrium";
    m.key = std::string(key) + "_k_star";
    m.unit = "K_ref";
    m.description = std::string(key) + " / K_ref";
    std::vector<double> v;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const Metric* x = value_of(i, key);
      v.push_back(x ? x->value / k_ref : kNaN);
    }
    extra_rows.push_back(m);
    extra_vals.push_back(v);
  }
  std::string csv = "group,metric,unit";
  for (const std::string& l : labels) csv.append(",").append(csvq(l));
  csv += ",description\n";
  std::string table = "| metric | unit |";
  std::string rule = "|---|---|";
  for (const std::string& l : labels) table.append(" ").append(l).append(" |"), rule += "---:|";
  table += "\n" + rule + "\n";
  std::string group;
  auto row = [&](const Metric& m, const std::vector<std::string>& cells, const std::vector<double>& raw) {
    if (m.group != group) {
      group = m.group;
      table += fmt::format("| **{}** | |{}\n", group, std::string(labels.size(), '|'));
    }
    table += fmt::format("| {} | {} |", m.key, m.unit);
    for (const std::string& c : cells) table.append(" ").append(c).append(" |");
    table += "\n";
    csv += fmt::format("{},{},{}", m.group, m.key, m.unit);
    for (double v : raw) csv.append(",").append(csvnum(v));
    csv.append(",").append(csvq(m.description)).append("\n");
  };
  for (const std::string& k : keys) {
    std::vector<std::string> cells;
    std::vector<double> raw;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const Metric* m = value_of(i, k);
      cells.push_back(m ? fmt_value(*m) : "—");
      raw.push_back(m ? m->value : kNaN);
    }
    row(info[k], cells, raw);
    if (k == "plateau_at_rest")
      for (std::size_t e = 0; e < extra_rows.size(); ++e) {
        std::vector<std::string> c2;
        for (double v : extra_vals[e]) c2.push_back(std::isfinite(v) ? fmt::format("{:.4g}", v) : "—");
        row(extra_rows[e], c2, extra_vals[e]);
      }
  }
  io::write_file_atomic(out / "metrics.csv", csv);

  // figures
  std::string fig_status;
  int status = 0;
  if (o.plots) {
    const std::string tools = tools_dir();
    const fs::path script = fs::path(tools) / "analysis" / "compare_plots.py";
    if (tools.empty() || !fs::is_regular_file(script)) {
      fig_status = fmt::format("not made: the figure script was not found (tools folder '{}'; set SLAGDEM_TOOLS)", tools);
      status = 1;
    } else {
      const char* py_env = std::getenv("SLAGDEM_PYTHON");
      const std::string py = py_env && *py_env ? py_env : "/usr/bin/python3";
      std::vector<std::string> argv = {py, script.string(), "--out", out.string(), "--reference-dir", ref_dir.string(),
                                       "--reference-label", ref_label, "--runs"};
      for (const fs::path& d : dirs) argv.push_back(d.string());
      argv.push_back("--labels");
      for (const std::string& l : labels) argv.push_back(l);
      if (o.quiet) argv.push_back("--quiet");
      const int rc = run_program(argv);
      if (rc != 0) {
        fig_status = fmt::format("the figure script failed (exit status {}): {}", rc, script.string());
        status = 1;
      }
      for (const FigureInfo& f : figures())
        if (!fs::is_regular_file(out / f.png)) {
          fig_status = fig_status.empty() ? fmt::format("missing {}", f.png) : fig_status;
          status = 1;
        }
    }
  } else {
    fig_status = "not made (--no-plots)";
  }

  // report.md; run folders relative to the report's folder, so a report and its runs can be moved together
  auto shown = [&out](const fs::path& dir) {
    std::error_code ec;
    const fs::path rel = fs::weakly_canonical(dir, ec).lexically_relative(fs::weakly_canonical(out, ec));
    return ec || rel.empty() ? dir.string() : rel.string();
  };
  std::string md = "# slagdem comparison report\n\n";
  md += "Made by `slagdem compare`. Every metric is defined in `tools/analysis/README.md` of the slagdem sources; lengths "
        "are in particle diameters d = 2R, s is the distance of a particle's centre from the cylinder wall.\n\n";
  md += "## Runs\n\nRun folders relative to this report's folder.\n\n| label | run folder | name | particles | analysed state (step, t/t*) |\n|---|---|---|---:|---|\n";
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const Metric* np = value_of(i, "particles");
    const Metric* st = value_of(i, "frame_step");
    const Metric* tt = value_of(i, "frame_t_over_tstar");
    md += fmt::format("| {} | `{}` | {} | {} | {}, {} |\n", labels[i], shown(dirs[i]), names[i], np ? fmt_value(*np) : "—",
                      st ? fmt_value(*st) : "—", tt ? fmt_value(*tt) : "—");
  }
  md += fmt::format("\nReference run (K_ref): **{}** (`{}`), K_ref = max K = {:.6g} J.\n\n", ref_label, shown(ref_dir), k_ref);
  md += "## Metrics\n\nThe same numbers are in [metrics.csv](metrics.csv) (full precision, with each metric's description).\n\n";
  md += table;
  md += "\n## Figures\n\n";
  if (!fig_status.empty()) md += "**Figures " + fig_status + "**\n\n";
  for (const FigureInfo& f : figures()) {
    if (!fs::is_regular_file(out / f.png)) continue;
    const std::string pdf = fs::path(f.png).replace_extension(".pdf").string();
    md += fmt::format("### {}\n\n![{}]({})\n\n{}. {}Numbers: ", f.png, f.caption, f.png, f.caption,
                      fs::is_regular_file(out / pdf) ? fmt::format("Vector: [{}]({}). ", pdf, pdf) : std::string());
    for (std::size_t k = 0; k < f.csvs.size(); ++k) md += fmt::format("{}[{}]({})", k ? ", " : "", f.csvs[k], f.csvs[k]);
    md += ".\n\n";
  }
  md += "## Equilibrium method\n\n";
  md += fmt::format(
      "K(t) from energy.csv, k = K / max K of the run. Two adjacent windows A = [t0, t0 + W), B = [t0 + W, t0 + 2W]; "
      "drift = |mean_B - mean_A| / max(mean_A, f), cv = std(A u B) / max(mean(A u B), f). The plateau starts at t_eq, the "
      "earliest t0 from which every later window start has drift < {:g} and cv < {:g}; its mean and std are those of K over "
      "t >= t_eq. W = {:g} t*, f = {:g} (a plateau below f max K is reported as at rest). Parameters as used when the runs "
      "were analysed by this command; a run analysed before keeps its own (see its analysis/analysis.json).\n",
      o.equilibrium.drift_tolerance, o.equilibrium.cv_tolerance, o.equilibrium.window, o.equilibrium.floor);
  io::write_file_atomic(out / "report.md", md);
  if (!o.quiet) {
    std::cout << fmt::format("slagdem compare: {} runs, reference {} (K_ref = {:.6g} J); wrote {}/report.md{}\n", dirs.size(),
                             ref_label, k_ref, out.string(), status ? " (figures: " + fig_status + ")" : " and figures");
  }
  if (status) std::cerr << "slagdem compare: figures " << fig_status << "\n";
  return status;
}

}  // namespace slagdem::analysis
