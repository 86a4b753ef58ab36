#include "slagdem/sweep/sweep.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "slagdem/case.hpp"
#include "slagdem/io/case_reader.hpp"
#include "slagdem/io/checkpoint.hpp"
#include "slagdem/io/folder_lock.hpp"
#include "slagdem/io/output.hpp"

extern char** environ;

namespace slagdem::sweep {

namespace fs = std::filesystem;
using io::InputError;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kSeedKey = "particles.insertion.seed";

// ------------------------------------------------------------------ reading the sweep file

struct Reader {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what,
                         const std::string& allowed) const {
    const YAML::Mark m = n.Mark();
    const std::string where = m.line >= 0 ? fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1) : file;
    throw InputError(fmt::format("{}: {} at key '{}'; {}", where, what, key, allowed));
  }
  std::string scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a single value", "write a plain value, e.g. key: value");
    return n.Scalar();
  }
};

// A YAML value as override text (flow style, one line).
std::string flow_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

bool label_ok(const std::string& s) {
  return !s.empty() && s != "." && s != ".." &&
         std::all_of(s.begin(), s.end(), [](char ch) {
           return std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+' || ch == '_';
         });
}

std::string last_part(const std::string& key) {
  const auto d = key.rfind('.');
  return d == std::string::npos ? key : key.substr(d + 1);
}

}  // namespace

Spec read_spec(const std::string& path) {
  Reader r{path};
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot read the sweep file (no such file, or not readable)", path));
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(ss.str());
    if (docs.size() > 1)
      throw InputError(fmt::format("{}:{}: a second YAML document ('---'); a sweep file is one document", path,
                                   docs[1].Mark().line + 1));
    if (!docs.empty()) root = docs[0];
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: YAML syntax error: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap())
    throw InputError(fmt::format("{}: a sweep file is a map with keys base, set, axes, zip, reference, k_star_at, "
                                 "plot_metrics, name (tools/analysis/README.md, Sweeps)",
                                 path));
  const std::set<std::string> known = {"name", "base", "set", "axes", "zip", "reference", "k_star_at", "plot_metrics",
                                      "t_star", "until_plateau"};
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    if (!known.count(k))
      r.fail(it->first, k, fmt::format("unknown key '{}'", k),
             "valid keys: name, base, set, axes, zip, reference, k_star_at, plot_metrics, t_star, until_plateau");
  }
  const fs::path folder = fs::absolute(fs::path(path)).parent_path();
  auto resolve = [&](const YAML::Node& n, const std::string& key) {
    const fs::path p = fs::path(r.scalar(n, key));
    const fs::path a = (p.is_absolute() ? p : folder / p).lexically_normal();
    if (!fs::is_regular_file(a))
      r.fail(n, key, fmt::format("no case file '{}' (resolved to {})", p.string(), a.string()),
             "give a case file, relative to the sweep file's folder");
    return a.string();
  };

  Spec s;
  s.path = path;
  s.name = root["name"] ? r.scalar(root["name"], "name") : fs::path(path).stem().string();
  if (root["base"]) s.base = resolve(root["base"], "base");
  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) r.fail(set, "set", "expected a map of case keys to values", "e.g. set: {time.end_tstar: 150}");
    for (auto it = set.begin(); it != set.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (k == "name") r.fail(it->first, "set.name", "the run name is set by the sweep", "leave 'name' out");
      s.fixed.push_back(k + "=" + flow_text(it->second));
    }
  }
  const YAML::Node axes = root["axes"];
  if (!axes || !axes.IsSequence() || axes.size() == 0)
    r.fail(axes ? axes : root, "axes", "expected a non-empty list of axes",
           "e.g. axes: [{key: particles.insertion.seed, values: [1, 2, 3]}]");
  bool has_case_axis = false;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const YAML::Node a = axes[i];
    const std::string at = fmt::format("axes[{}]", i);
    if (!a.IsMap()) r.fail(a, at, "expected a map", "write {key: <case key>, values: [...]}");
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (k != "key" && k != "values" && k != "name" && k != "labels" && k != "replicate")
        r.fail(it->first, at + "." + k, fmt::format("unknown key '{}'", k), "valid keys: key, values, name, labels, replicate");
    }
    Axis ax;
    ax.line = a.Mark().line + 1;
    if (!a["key"]) r.fail(a, at + ".key", "missing", "name the case key the axis sets, as --set spells it, or 'case'");
    ax.key = r.scalar(a["key"], at + ".key");
    if (ax.key == "name") r.fail(a["key"], at + ".key", "the run name is set by the sweep", "choose another key");
    ax.name = a["name"] ? r.scalar(a["name"], at + ".name") : (ax.key == "case" ? "case" : last_part(ax.key));
    if (!label_ok(ax.name))
      r.fail(a["name"] ? a["name"] : a["key"], at + ".name", fmt::format("'{}' is not usable in folder names", ax.name),
             "letters, digits, '.', '-', '+', '_' only");
    ax.replicate = ax.key == kSeedKey;
    if (a["replicate"]) {
      try {
        ax.replicate = a["replicate"].as<bool>();
      } catch (const YAML::Exception&) {
        r.fail(a["replicate"], at + ".replicate", "expected true or false", "true marks the seeds' axis");
      }
    }
    const YAML::Node vals = a["values"];
    if (!vals || !vals.IsSequence() || vals.size() == 0)
      r.fail(vals ? vals : a, at + ".values", "expected a non-empty list of values", "e.g. values: [1, 2, 3]");
    const YAML::Node labels = a["labels"];
    if (labels && (!labels.IsSequence() || labels.size() != vals.size()))
      r.fail(labels, at + ".labels", fmt::format("expected a list of {} labels, one per value", vals.size()),
             "give one label per value, or leave labels out");
    for (std::size_t j = 0; j < vals.size(); ++j) {
      const std::string vk = fmt::format("{}.values[{}]", at, j);
      std::string label;
      if (ax.key == "case") {
        has_case_axis = true;
        ax.values.push_back(resolve(vals[j], vk));
        try {
          label = io::read_case(ax.values.back()).name;
        } catch (const InputError& e) {
          r.fail(vals[j], vk, fmt::format("the case file is not valid: {}", e.what()), "fix the case file");
        }
      } else {
        ax.values.push_back(flow_text(vals[j]));
        label = vals[j].IsScalar() ? vals[j].Scalar() : "";
      }
      if (labels) label = r.scalar(labels[j], fmt::format("{}.labels[{}]", at, j));
      if (!label_ok(label))
        r.fail(labels ? labels[j] : vals[j], labels ? fmt::format("{}.labels[{}]", at, j) : vk,
               fmt::format("the value's label '{}' is not usable in folder names", label),
               "letters, digits, '.', '-', '+', '_' only; give the axis a labels: list");
      ax.labels.push_back(label);
    }
    for (const Axis& o : s.axes) {
      if (o.name == ax.name)
        r.fail(a, at + ".name", fmt::format("two axes are named '{}'", ax.name), "give one of them a name:");
      if (o.key == ax.key) r.fail(a["key"], at + ".key", fmt::format("two axes set '{}'", ax.key), "one axis per key");
    }
    s.axes.push_back(std::move(ax));
  }
  if (s.base.empty() && !has_case_axis)
    r.fail(root, "base", "no case: neither base nor an axis with key 'case'", "give base: <case file>");
  if (std::count_if(s.axes.begin(), s.axes.end(), [](const Axis& a) { return a.replicate; }) > 1)
    r.fail(axes, "axes", "more than one axis is marked replicate", "mark only the seeds' axis");

  auto axis_index = [&](const YAML::Node& n, const std::string& key) -> std::size_t {
    const std::string nm = r.scalar(n, key);
    for (std::size_t i = 0; i < s.axes.size(); ++i)
      if (s.axes[i].name == nm) return i;
    std::vector<std::string> names;
    for (const Axis& a : s.axes) names.push_back(a.name);
    r.fail(n, key, fmt::format("no axis named '{}'", nm), fmt::format("axes: {}", fmt::join(names, ", ")));
  };
  if (const YAML::Node z = root["zip"]) {
    if (!z.IsSequence()) r.fail(z, "zip", "expected a list of groups of axis names", "e.g. zip: [[restitution, friction]]");
    std::set<std::size_t> used;
    for (std::size_t g = 0; g < z.size(); ++g) {
      const std::string gk = fmt::format("zip[{}]", g);
      if (!z[g].IsSequence() || z[g].size() < 2) r.fail(z[g], gk, "expected a list of two or more axis names", "e.g. [a, b]");
      std::vector<std::size_t> group;
      for (std::size_t j = 0; j < z[g].size(); ++j) {
        const std::size_t i = axis_index(z[g][j], fmt::format("{}[{}]", gk, j));
        if (!used.insert(i).second) r.fail(z[g][j], gk, "an axis appears in two zip groups", "one group per axis");
        if (s.axes[i].values.size() != s.axes[group.empty() ? i : group[0]].values.size())
          r.fail(z[g][j], gk, "zipped axes have different numbers of values", "zipped axes advance together: give each as many values");
        group.push_back(i);
      }
      s.zip_groups.push_back(group);
    }
  }
  for (std::size_t i = 0; i < s.axes.size(); ++i) {  // a zipped axis may repeat a value; the point names stay distinct
    const bool zipped = std::any_of(s.zip_groups.begin(), s.zip_groups.end(),
                                    [&](const auto& g) { return std::find(g.begin(), g.end(), i) != g.end(); });
    const std::vector<std::string>& l = s.axes[i].labels;
    for (std::size_t j = 0; j < l.size() && !zipped; ++j)
      if (std::find(l.begin(), l.begin() + static_cast<std::ptrdiff_t>(j), l[j]) != l.begin() + static_cast<std::ptrdiff_t>(j))
        r.fail(axes[i]["values"][j], fmt::format("axes[{}].values[{}]", i, j),
               fmt::format("the label '{}' is used twice on this axis", l[j]), "give each value its own label");
  }
  if (const YAML::Node ref = root["reference"]) {
    if (!ref.IsMap()) r.fail(ref, "reference", "expected a map of axis names to labels", "e.g. reference: {case: nsp-nsw-slice}");
    for (auto it = ref.begin(); it != ref.end(); ++it) {
      const std::string key = "reference." + it->first.as<std::string>();
      const Axis& a = s.axes[axis_index(it->first, key)];
      const std::string label = r.scalar(it->second, key);
      if (std::find(a.labels.begin(), a.labels.end(), label) == a.labels.end())
        r.fail(it->second, key, fmt::format("'{}' is not a value of axis '{}'", label, a.name),
               fmt::format("values: {}", fmt::join(a.labels, ", ")));
      s.reference[a.name] = label;
    }
  }
  if (const YAML::Node t = root["t_star"]) {
    double v = kNaN;
    try {
      v = t.as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!std::isfinite(v) || v <= 0)
      r.fail(t, "t_star", "expected a time > 0 in s", "e.g. t_star: 2.0e-4 (the study's t*); leave it out for each run's own t*");
    s.t_star = v;
  }
  if (const YAML::Node u = root["until_plateau"]) {
    if (!u.IsMap())
      r.fail(u, "until_plateau", "expected a map", "e.g. until_plateau: {after_tstar: 100, max_tstar: 2000, chunk_tstar: 100}");
    s.until_plateau.on = true;
    for (auto it = u.begin(); it != u.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      double* field = k == "after_tstar" ? &s.until_plateau.after
                      : k == "max_tstar" ? &s.until_plateau.max
                      : k == "chunk_tstar" ? &s.until_plateau.chunk
                                           : nullptr;
      if (!field) r.fail(it->first, "until_plateau." + k, fmt::format("unknown key '{}'", k), "valid keys: after_tstar, max_tstar, chunk_tstar");
      double v = kNaN;
      try {
        v = it->second.as<double>();
      } catch (const YAML::Exception&) {
      }
      if (!std::isfinite(v) || v < 0 || (k != "after_tstar" && v == 0))
        r.fail(it->second, "until_plateau." + k, "expected a number of t*", k == "after_tstar" ? ">= 0" : "> 0");
      *field = v;
    }
  }
  if (const YAML::Node k = root["k_star_at"]) {
    if (!k.IsSequence()) r.fail(k, "k_star_at", "expected a list of t/t*", "e.g. k_star_at: [36, 48, 100]");
    for (std::size_t j = 0; j < k.size(); ++j) {
      double v = kNaN;
      try {
        v = k[j].as<double>();
      } catch (const YAML::Exception&) {
      }
      if (!std::isfinite(v) || v < 0) r.fail(k[j], fmt::format("k_star_at[{}]", j), "expected a number >= 0", "t/t*");
      s.k_star_at.push_back(v);
    }
  }
  if (const YAML::Node p = root["plot_metrics"]) {
    if (!p.IsSequence()) r.fail(p, "plot_metrics", "expected a list of sweep.csv column names", "e.g. [first_max_t_over_tstar]");
    for (std::size_t j = 0; j < p.size(); ++j) s.plot_metrics.push_back(r.scalar(p[j], fmt::format("plot_metrics[{}]", j)));
  } else {
    s.plot_metrics = {"first_max_t_over_tstar", "first_max_k_star", "k_max_t_over_tstar", "k_star_max", "plateau_k_star",
                      "equilibrium.plateau_t_over_tstar", "layer.thickness_h90", "layer.wall_coverage",
                      "clusters.largest_cluster", "regions.share_body_force_region"};
    for (double t : s.k_star_at) s.plot_metrics.push_back(fmt::format("k_star_at_{:g}", t));
  }
  return s;
}

std::vector<Point> expand(const Spec& s) {
  // the product runs over "units": a zip group or a single axis, in the order of their first axis
  std::vector<std::vector<std::size_t>> units;
  std::vector<bool> in_unit(s.axes.size(), false);
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    if (in_unit[i]) continue;
    std::vector<std::size_t> u = {i};
    for (const auto& g : s.zip_groups)
      if (std::find(g.begin(), g.end(), i) != g.end()) u = g;
    for (std::size_t a : u) in_unit[a] = true;
    units.push_back(u);
  }
  std::vector<Point> pts;
  std::vector<std::size_t> pos(units.size(), 0);
  for (;;) {
    Point p;
    p.index.assign(s.axes.size(), 0);
    for (std::size_t u = 0; u < units.size(); ++u)
      for (std::size_t a : units[u]) p.index[a] = pos[u];
    p.case_path = s.base;
    p.overrides = s.fixed;
    std::vector<std::string> parts;
    for (std::size_t a = 0; a < s.axes.size(); ++a) {
      const Axis& ax = s.axes[a];
      const std::string& label = ax.labels[p.index[a]];
      p.label[ax.name] = label;
      if (ax.key == "case") {
        p.case_path = ax.values[p.index[a]];
        parts.push_back(label);
      } else {
        p.overrides.push_back(ax.key + "=" + ax.values[p.index[a]]);
        parts.push_back(ax.name + "=" + label);
      }
    }
    p.name = fmt::format("{}", fmt::join(parts, "_"));
    p.overrides.push_back("name=" + p.name);
    pts.push_back(std::move(p));
    bool done = true;  // the odometer: the last unit advances fastest
    for (std::size_t u = units.size(); u-- > 0;) {
      if (++pos[u] < s.axes[units[u][0]].values.size()) {
        done = false;
        break;
      }
      pos[u] = 0;
    }
    if (done) break;
  }
  std::set<std::string> names;
  for (const Point& p : pts)
    if (!names.insert(p.name).second)
      throw InputError(fmt::format("{}: two points are named '{}'; give the axes distinct labels", s.path, p.name));
  return pts;
}

double plateau_end(const std::vector<double>& t, const std::vector<double>& k, const UntilPlateau& u,
                   const analysis::EquilibriumOptions& e) {
  if (t.empty()) return 0.0;
  const double t_end = t.back();
  // a run ends on the whole step nearest its end, and its rows are spaced: an end within one row
  // spacing of the one asked for is that end (else the point would be continued by nothing, forever)
  const double tol = t.size() > 1 ? 1.5 * (t.back() - t[t.size() - 2]) : 0.0;
  if (t_end >= u.max - tol) return t_end;
  const analysis::Equilibrium q = analysis::detect_equilibrium(t, k, e);
  if (q.reached && t_end >= q.t_eq + u.after - tol) return t_end;
  const double want = q.reached ? std::max(q.t_eq + u.after, t_end + 1e-9) : t_end + u.chunk;
  return std::min(u.max, q.reached ? std::min(want, t_end + u.chunk) : want);
}

EnergyMetrics energy_metrics(const analysis::EnergySeries& e, const std::vector<double>& at, double half_window) {
  EnergyMetrics m;
  const auto& t = e.t_over_tstar;
  const auto& k = e.k;
  m.k_at.assign(at.size(), kNaN);
  m.k_trans_at.assign(at.size(), kNaN);
  if (k.empty()) {
    m.t_end = m.k_max = m.t_k_max = m.k_first_max = m.t_first_max = kNaN;
    return m;
  }
  m.t_end = t.back();
  const auto imax = static_cast<std::size_t>(std::max_element(k.begin(), k.end()) - k.begin());
  m.k_max = k[imax];
  m.t_k_max = t[imax];
  m.k_first_max = kNaN;
  m.t_first_max = kNaN;
  // the first sample that is the largest of every sample within ±half_window (a window that
  // reaches past the end of the series does not count: the series may still be rising there)
  for (std::size_t i = 0, lo = 0, hi = 0; i < k.size(); ++i) {
    while (t[lo] < t[i] - half_window) ++lo;
    if (hi < i) hi = i;
    while (hi + 1 < k.size() && t[hi + 1] <= t[i] + half_window) ++hi;
    if (t.back() < t[i] + half_window) break;
    if (k[i] <= 0.0) continue;
    const double best = *std::max_element(k.begin() + static_cast<std::ptrdiff_t>(lo), k.begin() + static_cast<std::ptrdiff_t>(hi) + 1);
    if (k[i] >= best) {
      m.k_first_max = k[i];
      m.t_first_max = t[i];
      break;
    }
  }
  auto interp = [&](const std::vector<double>& y, double x) {
    // a run ends on the whole step nearest its end: a time within 1e-4 t* past the last row is the last row
    if (y.size() != t.size() || t.empty() || x < t.front() || x > t.back() + 1e-4) return kNaN;
    if (x >= t.back()) return y.back();
    const auto it = std::lower_bound(t.begin(), t.end(), x);
    const auto j = static_cast<std::size_t>(it - t.begin());
    if (t[j] == x || j == 0) return y[j];
    const double w = (x - t[j - 1]) / (t[j] - t[j - 1]);
    return y[j - 1] + w * (y[j] - y[j - 1]);
  };
  for (std::size_t i = 0; i < at.size(); ++i) {
    m.k_at[i] = interp(k, at[i]);
    m.k_trans_at[i] = interp(e.k_trans, at[i]);
  }
  return m;
}

// ------------------------------------------------------------------ running

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int sig) { g_stop = sig; }

enum class Action { keep, run, resume };

struct Plan {
  Point point;
  fs::path dir;
  Action action = Action::run;
  std::vector<std::string> extra;  // restart: the new end (--end-tstar X)
  std::int64_t target_steps = 0;
  double t_star = 0.0, dt = 0.0;
  double target_end_tstar = 0.0;   // until_plateau: the end of the current segment (0: the case's end)
  std::string status;              // after the run: finished | failed (exit N) | stopped | not run
  fs::path copy_from;              // --reuse: the finished run of another sweep copied in first
};

// The case without what a sweep may change in a point's folder: the end of the run (continued to a
// later end) and the run's name (a label: a run folder copied in from elsewhere is adopted).
Case without_end(Case c) {
  c.name.clear();
  c.time.end_tstar.reset();
  c.time.end_time.reset();
  c.time.steps.reset();
  return c;
}

std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la)), gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga || !gb || la != lb)
      return fmt::format("line {}: the sweep gives '{}', the folder holds '{}'", line, ga ? la : "(end)", gb ? lb : "(end)");
  }
}

// What a run folder's summary.json says of its end: the step reached (-1 without a summary), and
// whether SLAGDEM_MAX_STEPS ended it early (shortened_by_max_steps: finished as far as a sweep goes,
// and not continued towards a plateau).
struct SummaryEnd {
  std::int64_t steps = -1;
  bool shortened = false;
};

SummaryEnd summary_end(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return {};
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return {j.at("steps").get<std::int64_t>(), j.contains("shortened_by_max_steps")};
  } catch (const std::exception&) {
    return {};
  }
}

bool has_checkpoint(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir / "checkpoints", ec)) return false;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints", ec))
    if (e.path().extension() == ".ckpt") return true;
  return false;
}

// Last t/t* in a run folder's energy.csv (its last complete row); NaN if none.
double last_tstar(const fs::path& dir) {
  std::ifstream in(dir / "energy.csv", std::ios::binary);
  if (!in) return kNaN;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const auto end = tail.rfind('\n');
  if (end == std::string::npos || end == 0) return kNaN;
  const auto beg = tail.rfind('\n', end - 1);
  const std::string row = tail.substr(beg == std::string::npos ? 0 : beg + 1, end - (beg == std::string::npos ? 0 : beg + 1));
  std::istringstream rs(row);
  std::string cell;
  for (int c = 0; c < 3 && std::getline(rs, cell, ','); ++c)
    if (c == 2) {
      try {
        return std::stod(cell);
      } catch (const std::exception&) {
        return kNaN;
      }
    }
  return kNaN;
}

// This process's executable as a path that stays valid while it runs, also when build/ is
// rebuilt meanwhile: every point of one invocation runs the same build as the sweep itself.
std::string self_exe() { return fmt::format("/proc/{}/exe", static_cast<long>(getpid())); }

std::string self_exe_target() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("(unknown)") : p.string();
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

struct Child {
  pid_t pid = -1;
  std::size_t plan = 0;
  std::chrono::steady_clock::time_point start;
  double t_start = kNaN;
};

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  posix_spawnattr_setpgroup(&at, 0);  // its own process group: the sweep forwards a stop once
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&at, &def);
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &fa, &at, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  return rc == 0 ? pid : -1;
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 5400) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

std::string csv_cell(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

}  // namespace

int sweep_command(const std::string& spec_path, const Options& o) {
  const Spec spec = read_spec(spec_path);
  const std::vector<Point> points = expand(spec);
  const fs::path out(o.out);
  if (fs::exists(out) && !fs::is_directory(out))
    throw InputError(fmt::format("{}: --out: exists and is not a folder; give a sweep folder", o.out));
  if (o.mpi < 1) throw InputError("--mpi: expected a number of processes >= 1");
  const std::set<std::string> deferred(o.defer.begin(), o.defer.end());
  for (const std::string& n : deferred)
    if (std::none_of(points.begin(), points.end(), [&](const Point& p) { return p.name == n; }))
      throw InputError(fmt::format("--defer {}: no point of that name in {} (its points are named as in DIR/points/)",
                                   n, spec.path));

  // finished runs of other sweeps, by their case without name and end (--reuse)
  std::map<std::string, fs::path> reusable;
  for (const std::string& r : o.reuse) {
    std::error_code ec;
    if (!fs::is_directory(fs::path(r) / "points", ec))
      throw InputError(fmt::format("--reuse {}: not a sweep folder (no points/ in it)", r));
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(fs::path(r) / "points", ec)) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    for (const fs::path& d : dirs) {
      // (a finished run kept as its record, without a checkpoint, serves points that end where it ended)
      if (summary_end(d).steps < 0) continue;
      try {
        reusable.emplace(io::write_case_yaml(without_end(io::read_case((d / "case.resolved.yaml").string()))), d);
      } catch (const InputError&) {
      }
    }
  }

  // plan every point before anything runs: a bad case or a changed point stops the sweep here
  std::vector<Plan> plans;
  std::vector<std::string> changed;
  for (const Point& p : points) {
    Plan pl;
    pl.point = p;
    pl.dir = out / "points" / p.name;
    Case c;
    try {
      c = io::read_case(p.case_path, p.overrides);
      io::check_insertion_capacity(c);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: point '{}' ({}): {}", spec.path, p.name,
                                   fmt::join(std::vector<std::string>(p.overrides.begin(), p.overrides.end() - 1), " "),
                                   e.what()));
    }
    const Derived d = derive(c);
    pl.target_steps = d.total_steps;
    pl.t_star = d.t_star;
    pl.dt = c.time.dt;
    std::error_code ec;
    fs::path have_dir = pl.dir;
    if (!fs::exists(pl.dir, ec)) {
      const auto it = reusable.find(io::write_case_yaml(without_end(c)));
      if (it != reusable.end() && (has_checkpoint(it->second) || summary_end(it->second).steps >= pl.target_steps))
        have_dir = pl.copy_from = it->second;
    }
    if (!fs::exists(have_dir, ec)) {
      pl.action = Action::run;
    } else if (!fs::is_regular_file(have_dir / "case.resolved.yaml", ec)) {
      changed.push_back(fmt::format("{}: not a run folder (no case.resolved.yaml): remove it", have_dir.string()));
      continue;
    } else {
      Case have;
      try {
        have = io::read_case((have_dir / "case.resolved.yaml").string());
      } catch (const InputError& e) {
        changed.push_back(fmt::format("{}: its case.resolved.yaml is not valid: {}", have_dir.string(), e.what()));
        continue;
      }
      const std::string diff = first_difference(io::write_case_yaml(without_end(c)), io::write_case_yaml(without_end(have)));
      if (!diff.empty()) {
        changed.push_back(fmt::format("{}: holds another case ({})", have_dir.string(), diff));
        continue;
      }
      const std::int64_t done = summary_end(have_dir).steps;
      const bool same_end = c.time.end_tstar == have.time.end_tstar && c.time.end_time == have.time.end_time &&
                            c.time.steps == have.time.steps;
      if (done >= pl.target_steps) {
        pl.action = Action::keep;
        if (spec.until_plateau.on && d.t_star > 0) {
          const analysis::EnergySeries es = analysis::read_energy((have_dir / "energy.csv").string());
          const double want = plateau_end(es.t_over_tstar, es.k, spec.until_plateau, o.equilibrium);
          if (!es.t_over_tstar.empty() && want > es.t_over_tstar.back() && has_checkpoint(have_dir)) {
            pl.action = Action::resume;
            pl.extra = {"--end-tstar", fmt::format("{:.17g}", want)};
            pl.target_end_tstar = want;
          }
        }
      } else if (has_checkpoint(have_dir)) {
        pl.action = Action::resume;
        // a point continued past its case's end (until_plateau) and stopped there without its
        // summary: finished where its checkpoint is, then judged as a finished point
        if (same_end && io::newest_checkpoint_step(have_dir) >= pl.target_steps) pl.extra = {"--steps", "0"};
        else if (!same_end) {
          if (d.t_star <= 0)
            throw InputError(fmt::format("{}: point '{}': the end of its run changed, and its case has no t* (no swirl "
                                         "body force) to continue it by; use another --out folder",
                                         spec.path, p.name));
          pl.extra = {"--end-tstar", fmt::format("{:.17g}", static_cast<double>(d.total_steps) * c.time.dt / d.t_star)};
        }
      } else {
        pl.action = Action::run;  // this point's case and no checkpoint: nothing to keep
      }
    }
    plans.push_back(std::move(pl));
  }
  if (!changed.empty())
    throw InputError(fmt::format("{}: {} point(s) of {} cannot be continued, nothing was run:\n  {}\nuse another --out "
                                 "folder, or remove these point folders to run them anew",
                                 spec.path, changed.size(), o.out, fmt::join(changed, "\n  ")));

  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, cores / o.mpi);
  auto action_name = [](Action a) { return a == Action::keep ? "finished, kept" : a == Action::run ? "run" : "resume"; };
  std::size_t to_do = 0;
  for (const Plan& p : plans) to_do += p.action != Action::keep;
  if (!o.quiet || o.dry_run) {
    std::cout << fmt::format("sweep {}: {} points, {} to run or resume, {} at a time{} -> {}\n", spec.name, plans.size(),
                             to_do, jobs, o.mpi > 1 ? fmt::format(" on {} processes each", o.mpi) : "", o.out);
    if (o.dry_run)
      for (const Plan& p : plans)
        std::cout << fmt::format("  {:<40} {}{}\n", p.point.name, action_name(p.action),
                                 p.copy_from.empty() ? "" : " (a copy of " + p.copy_from.string() + ")");
  }
  if (o.dry_run) return 0;

  fs::create_directories(out / "points");
  const io::FolderLock lock(out, "sweep folder");  // one sweep per folder
  for (const Plan& p : plans) {
    if (p.copy_from.empty() || o.table_only) continue;
    const fs::path tmp = out / "points" / ("." + p.point.name + ".copy");
    fs::remove_all(tmp);
    fs::copy(p.copy_from, tmp, fs::copy_options::recursive);
    fs::rename(tmp, p.dir);
    if (!o.quiet) std::cout << fmt::format("sweep: {} starts as {}\n", p.point.name, p.copy_from.string());
  }
  fs::create_directories(out / "logs");
  {
    std::ifstream in(spec.path);
    std::stringstream ss;
    ss << in.rdbuf();
    io::write_file_atomic(out / "sweep.yaml", ss.str());
  }

  const std::string exe = self_exe();
  std::vector<std::string> launcher;
  if (o.mpi > 1) {
    // $MPIRUN, else Open MPI's mpirun as tools/mpirun runs it: more processes than cores allowed,
    // and as root
    const char* m = std::getenv("MPIRUN");
    launcher = split_words(m && *m ? m : geteuid() == 0 ? "mpirun --oversubscribe --allow-run-as-root"
                                                        : "mpirun --oversubscribe");
    launcher.insert(launcher.end(), {"-np", std::to_string(o.mpi)});
  }
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  std::vector<Child> running;
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (!deferred.count(plans[i].point.name)) queue.push_back(i);
  for (std::size_t i = 0; i < plans.size(); ++i)  // --defer: after the others
    if (deferred.count(plans[i].point.name)) queue.push_back(i);
  std::size_t failed = 0;
  for (Plan& p : plans)
    if (p.action == Action::keep) p.status = "finished";
  if (o.table_only) {  // the table of the points as they are
    for (Plan& p : plans)
      if (p.action != Action::keep) p.status = p.action == Action::resume ? "stopped" : "not run";
    queue.clear();
  }
  auto last_report = std::chrono::steady_clock::now();
  bool forwarded = false;
  while (true) {
    while (!g_stop && static_cast<int>(running.size()) < jobs && !queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      Plan& p = plans[i];
      if (p.action == Action::keep) continue;
      std::vector<std::string> argv = launcher;
      argv.push_back(exe);
      if (p.action == Action::run) {
        argv.insert(argv.end(), {"run", p.point.case_path, "--out", p.dir.string(), "--quiet", "--force"});
        for (const std::string& s : p.point.overrides) argv.insert(argv.end(), {"--set", s});
      } else {
        argv.insert(argv.end(), {"restart", p.dir.string(), "--quiet"});
        argv.insert(argv.end(), p.extra.begin(), p.extra.end());
      }
      const fs::path log = out / "logs" / (p.point.name + ".log");
      {
        std::ofstream l(log, std::ios::app);
        l << "== " << fmt::format("{}", fmt::join(argv, " ")) << "\n== (" << exe << " is " << self_exe_target() << ")\n";
      }
      Child c;
      c.pid = spawn(argv, log);
      c.plan = i;
      c.start = std::chrono::steady_clock::now();
      c.t_start = last_tstar(p.dir);
      if (c.pid < 0) {
        p.status = fmt::format("failed (could not start {})", argv[0]);
        ++failed;
        continue;
      }
      if (!o.quiet) std::cout << fmt::format("sweep: {} {}\n", p.action == Action::run ? "run" : "resume", p.point.name) << std::flush;
      running.push_back(c);
    }
    if (running.empty()) break;
    if (g_stop && !forwarded) {
      for (const Child& c : running) kill(-c.pid, g_stop);
      forwarded = true;
      if (!o.quiet) std::cout << "sweep: stopping; the running points write a checkpoint\n" << std::flush;
    }
    int st = 0;
    const pid_t pid = waitpid(-1, &st, WNOHANG);
    if (pid > 0) {
      const auto it = std::find_if(running.begin(), running.end(), [&](const Child& c) { return c.pid == pid; });
      if (it == running.end()) continue;
      Plan& p = plans[it->plan];
      const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
      const SummaryEnd end = code == 0 ? summary_end(p.dir) : SummaryEnd{};
      const bool shortened = end.shortened;
      if (code == 0 && (end.steps >= p.target_steps || shortened)) {
        p.status = "finished";
        if (spec.until_plateau.on && p.t_star > 0 && !g_stop && !shortened) {
          const analysis::EnergySeries es = analysis::read_energy((p.dir / "energy.csv").string());
          const double want = plateau_end(es.t_over_tstar, es.k, spec.until_plateau, o.equilibrium);
          const double advanced = es.t_over_tstar.empty() ? 0.0 : es.t_over_tstar.back() - it->t_start;
          if (!es.t_over_tstar.empty() && want > es.t_over_tstar.back() && !(std::isfinite(it->t_start) && advanced <= 0)) {
            p.action = Action::resume;
            p.extra = {"--end-tstar", fmt::format("{:.17g}", want)};
            p.target_end_tstar = want;
            p.status = fmt::format("continued to t/t* = {:.0f} (no plateau yet)", want);
            queue.push_front(it->plan);
          }
        }
      } else if (code == 130 || code == 143 || (code == 0 && g_stop)) {
        p.status = "stopped";
      } else {
        p.status = fmt::format("failed (exit {})", code);
        ++failed;
      }
      if (!o.quiet)
        std::cout << fmt::format("sweep: {} {}{} after {} (log: {})\n", p.point.name, p.status,
                                 shortened ? " (shortened by SLAGDEM_MAX_STEPS)" : "", duration(secs),
                                 (out / "logs" / (p.point.name + ".log")).string())
                  << std::flush;
      running.erase(it);
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && now - last_report > std::chrono::seconds(60)) {
      last_report = now;
      std::size_t fin = 0;
      for (const Plan& p : plans) fin += p.status == "finished";
      std::vector<std::string> parts;
      for (const Child& c : running) {
        const Plan& p = plans[c.plan];
        const double t = last_tstar(p.dir);
        const double secs = std::chrono::duration<double>(now - c.start).count();
        const double t0 = std::isfinite(c.t_start) ? c.t_start : 0.0;
        double left = kNaN;
        double goal = kNaN;
        if (p.t_star > 0) {
          goal = p.target_end_tstar > 0 ? p.target_end_tstar : static_cast<double>(p.target_steps) * p.dt / p.t_star;
          if (std::isfinite(t) && t > t0) left = (goal - t) * secs / (t - t0);
        }
        // (a point that has just started has no energy row yet)
        parts.push_back(std::isfinite(t) ? fmt::format("{} t/t* {:.1f}/{:.0f} (left {})", p.point.name, t, goal, duration(left))
                                         : fmt::format("{} starting", p.point.name));
      }
      std::cout << fmt::format("sweep: {}/{} finished, running: {}\n", fin, plans.size(), fmt::join(parts, "; "))
                << std::flush;
    }
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  // stopped by a signal: sweep.csv and sweep.json still say where every point is (without figures);
  // a second signal ends the program at once (the files are replaced whole or not at all)
  const int stopped = g_stop;
  if (stopped != 0)
    std::cerr << fmt::format("sweep: stopped by signal {}; writing sweep.csv of the points so far (no figures)\n",
                             stopped);

  // ---------------------------------------------------------------- analysis and sweep.csv
  std::vector<analysis::EnergySeries> energy(plans.size());
  std::vector<std::vector<analysis::Metric>> metrics(plans.size());
  std::vector<std::string> metric_keys;
  std::set<std::string> seen_keys;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    Plan& p = plans[i];
    if (p.status.empty()) p.status = "not run";
    energy[i] = analysis::read_energy((p.dir / "energy.csv").string());
    if (spec.t_star > 0)  // one time unit for every point (their own t* may differ)
      for (std::size_t k = 0; k < energy[i].time.size(); ++k) energy[i].t_over_tstar[k] = energy[i].time[k] / spec.t_star;
    if (p.status != "finished") continue;
    try {
      // a point's analysis of its final state is kept while the run is as it was analysed (a finished
      // point restored from its record has no final state, only this analysis)
      std::optional<std::vector<analysis::Metric>> kept;
      if (!o.reanalyze) kept = analysis::stored_analysis(p.dir.string(), {}, o.analysis, o.equilibrium);
      if (kept) {
        metrics[i] = std::move(*kept);
      } else {
        const analysis::RunAnalysis a = analysis::analyze_run(p.dir.string(), {}, o.analysis, o.equilibrium);
        analysis::write_analysis(a, (p.dir / "analysis").string());
        metrics[i] = a.metrics;
      }
      for (const analysis::Metric& m : metrics[i]) {
        const std::string k = m.group + "." + m.key;
        if (seen_keys.insert(k).second) metric_keys.push_back(k);
      }
    } catch (const std::exception& e) {
      p.status = fmt::format("failed (analysis: {})", e.what());
      ++failed;
    }
  }
  // K_ref of each point: max K (and of its translational part) of its reference point
  auto find_point = [&](const std::map<std::string, std::string>& want) -> std::ptrdiff_t {
    for (std::size_t j = 0; j < plans.size(); ++j)
      if (plans[j].point.label == want) return static_cast<std::ptrdiff_t>(j);
    return -1;
  };
  auto kmax = [](const std::vector<double>& v) { return v.empty() ? kNaN : *std::max_element(v.begin(), v.end()); };
  std::vector<double> kref(plans.size(), kNaN), kref_trans(plans.size(), kNaN);
  std::vector<std::string> ref_name(plans.size());
  for (std::size_t i = 0; i < plans.size(); ++i) {
    std::map<std::string, std::string> want = plans[i].point.label;
    for (const auto& [a, l] : spec.reference) want[a] = l;
    const std::ptrdiff_t j = find_point(want);
    if (j < 0 || plans[static_cast<std::size_t>(j)].status != "finished") continue;
    kref[i] = kmax(energy[static_cast<std::size_t>(j)].k);
    kref_trans[i] = kmax(energy[static_cast<std::size_t>(j)].k_trans);
    ref_name[i] = plans[static_cast<std::size_t>(j)].point.name;
  }

  std::string csv = "point";
  for (const Axis& a : spec.axes) csv += "," + a.name;
  csv += ",status,reference,k_ref,t_over_tstar_end,k_max,k_max_t_over_tstar,k_star_max,first_max_t_over_tstar,"
         "first_max_k,first_max_k_star,plateau_k_star";
  for (double t : spec.k_star_at) csv += fmt::format(",k_star_at_{:g}", t);
  for (double t : spec.k_star_at) csv += fmt::format(",k_trans_star_at_{:g}", t);
  for (const std::string& k : metric_keys) csv += "," + k;
  csv += "\n";
  nlohmann::json jpoints = nlohmann::json::array();
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const Plan& p = plans[i];
    const EnergyMetrics em = energy_metrics(energy[i], spec.k_star_at);
    std::map<std::string, double> mv;
    for (const analysis::Metric& m : metrics[i]) mv[m.group + "." + m.key] = m.value;
    const bool fin = p.status == "finished";
    auto get = [&](const std::string& k) {
      const auto it = mv.find(k);
      return it == mv.end() ? kNaN : it->second;
    };
    std::string row = p.point.name;
    for (const Axis& a : spec.axes) row += "," + p.point.label.at(a.name);
    std::string status = p.status;
    std::replace(status.begin(), status.end(), ',', ';');
    std::replace(status.begin(), status.end(), '\n', ' ');
    row += "," + status + "," + ref_name[i] + "," + csv_cell(kref[i]);
    const double r = kref[i];
    row += "," + csv_cell(em.t_end) + "," + csv_cell(em.k_max) + "," + csv_cell(em.t_k_max) + "," + csv_cell(em.k_max / r) +
           "," + csv_cell(em.t_first_max) + "," + csv_cell(em.k_first_max) + "," + csv_cell(em.k_first_max / r) + "," +
           csv_cell(fin ? get("equilibrium.plateau_mean") / r : kNaN);
    for (double v : em.k_at) row += "," + csv_cell(v / r);
    for (double v : em.k_trans_at) row += "," + csv_cell(v / kref_trans[i]);
    for (const std::string& k : metric_keys) row += "," + csv_cell(fin ? get(k) : kNaN);
    csv += row + "\n";
    nlohmann::json jp = {{"name", p.point.name},
                         {"dir", (fs::path("points") / p.point.name).string()},
                         {"values", p.point.label},
                         {"status", p.status},
                         {"reference", ref_name[i]},
                         {"case", p.point.case_path},
                         {"overrides", p.point.overrides}};
    jp["k_ref"] = std::isfinite(kref[i]) ? nlohmann::json(kref[i]) : nlohmann::json(nullptr);
    jpoints.push_back(jp);
  }
  io::write_file_atomic(out / "sweep.csv", csv);
  nlohmann::json jaxes = nlohmann::json::array();
  for (const Axis& a : spec.axes)
    jaxes.push_back({{"name", a.name}, {"key", a.key}, {"values", a.labels}, {"replicate", a.replicate}});
  nlohmann::json j = {{"name", spec.name},
                      {"t_star", spec.t_star > 0 ? nlohmann::json(spec.t_star) : nlohmann::json(nullptr)},     {"sweep_file", fs::absolute(spec.path).string()},
                      {"axes", jaxes},         {"k_star_at", spec.k_star_at},
                      {"reference", spec.reference}, {"plot_metrics", spec.plot_metrics},
                      {"points", jpoints}};
  io::write_file_atomic(out / "sweep.json", j.dump(1) + "\n");

  if (stopped != 0) {
    std::cerr << fmt::format("sweep: {} and sweep.json written; run the same command again to continue\n",
                             (out / "sweep.csv").string());
    return 128 + stopped;
  }
  int status = failed > 0 ? 1 : 0;
  if (o.plots) {
    const std::string tools = analysis::tools_dir();
    const fs::path script = fs::path(tools) / "analysis" / "sweep_plots.py";
    if (tools.empty() || !fs::is_regular_file(script)) {
      std::cerr << fmt::format("sweep: figures not made: {} not found (set SLAGDEM_TOOLS)\n", script.string());
      status = 1;
    } else {
      const char* py_env = std::getenv("SLAGDEM_PYTHON");
      std::vector<std::string> argv = {py_env && *py_env ? py_env : "/usr/bin/python3", script.string(), "--sweep",
                                       out.string()};
      if (o.quiet) argv.push_back("--quiet");
      if (analysis::run_program(argv) != 0) {
        std::cerr << fmt::format("sweep: the figure script failed: {}\n", script.string());
        status = 1;
      }
    }
  }
  std::size_t fin = 0;
  for (const Plan& p : plans) fin += p.status == "finished";
  if (!o.quiet || fin != plans.size())
    std::cout << fmt::format("sweep {}: {}/{} points finished; {} and sweep.json written\n", spec.name, fin, plans.size(),
                             (out / "sweep.csv").string());
  for (const Plan& p : plans)
    if (p.status != "finished") std::cerr << fmt::format("sweep: {}: {}\n", p.point.name, p.status);
  return status;
}

}  // namespace slagdem::sweep
