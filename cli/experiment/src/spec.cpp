#include "trigrasp/experiment/spec.hpp"

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/silhouette/silhouette.hpp"
#include "trigrasp/sim/validation.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <type_traits>

namespace trigrasp::experiment {
namespace {

// Samples of a silhouette PNG imported without `points`: as the tests import them.
constexpr int kSpecSilhouettePoints = 200;

// Every message is "SOURCE:LINE: key 'a.b': problem", so a user can go
// straight to the line.
class SpecReader {
 public:
  explicit SpecReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const toml::source_region& where, const std::string& key, const std::string& problem) const {
    std::ostringstream m;
    m << source_ << ":" << where.begin.line << ": ";
    if (!key.empty()) m << "key '" << key << "': ";
    m << problem;
    throw InputError(m.str());
  }

  // Rejects keys of @p table not in @p allowed.
  void OnlyKeys(const toml::table& table, const std::string& prefix, const std::set<std::string>& allowed) const {
    for (auto&& [k, v] : table) {
      const std::string key(k.str());
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(k.source(), Join(prefix, key), "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string Join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  const toml::node* Required(const toml::table& table, const std::string& prefix, const std::string& key) const {
    const toml::node* n = table.get(key);
    if (!n) Fail(table.source(), Join(prefix, key), "missing (required)");
    return n;
  }

  double Number(const toml::node& n, const std::string& key) const {
    if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    if (auto d = n.value_exact<double>()) {
      if (!std::isfinite(*d)) Fail(n.source(), key, "must be finite");
      return *d;
    }
    Fail(n.source(), key, std::string("expected a number, got ") + TypeName(n));
  }

  std::int64_t Integer(const toml::node& n, const std::string& key) const {
    if (auto i = n.value_exact<std::int64_t>()) return *i;
    Fail(n.source(), key, std::string("expected an integer, got ") + TypeName(n));
  }

  bool Boolean(const toml::node& n, const std::string& key) const {
    if (auto b = n.value_exact<bool>()) return *b;
    Fail(n.source(), key, std::string("expected true or false, got ") + TypeName(n));
  }

  std::string String(const toml::node& n, const std::string& key) const {
    if (auto s = n.value_exact<std::string>()) return *s;
    Fail(n.source(), key, std::string("expected a string, got ") + TypeName(n));
  }

  const toml::table& Table(const toml::node& n, const std::string& key) const {
    if (const toml::table* t = n.as_table()) return *t;
    Fail(n.source(), key, std::string("expected a table, got ") + TypeName(n));
  }

  // A non-empty array; each element passed to @p each with its key "a.b[i]".
  void NonEmptyArray(const toml::node& n, const std::string& key,
                     const std::function<void(const toml::node&, const std::string&)>& each) const {
    const toml::array* a = n.as_array();
    if (!a) Fail(n.source(), key, std::string("expected an array, got ") + TypeName(n));
    if (a->empty()) Fail(n.source(), key, "is empty: the matrix would have no cells");
    for (size_t i = 0; i < a->size(); ++i) each((*a)[i], key + "[" + std::to_string(i) + "]");
  }

  static const char* TypeName(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a floating-point number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::date: return "a date";
      case toml::node_type::time: return "a time";
      case toml::node_type::date_time: return "a date-time";
      default: return "nothing";
    }
  }

  template <typename T>
  void NoDuplicates(const toml::node& n, const std::string& key, const std::vector<T>& values) const {
    for (size_t i = 0; i < values.size(); ++i) {
      for (size_t j = 0; j < i; ++j)
        if (values[i] == values[j]) Fail(n.source(), key, "lists a value twice (entry " + std::to_string(i) + ")");
    }
  }

 private:
  std::string source_;
};

// The planner of an arm name "<planner>_fm<D>_<method>" (a planned
// friction margin D in [0, 1)); nullopt when @p s is not of that form.
std::optional<SpecPlanner> MarginPlanner(const SpecReader& r, const toml::node& n, const std::string& key,
                                         const std::string& s, const std::string& planner, Method m) {
  const std::string head = planner + "_fm";
  std::string tail = "_";  // built by appending: GCC 12 warns (-Wrestrict, falsely) on "_" + a temporary
  tail += MethodName(m);
  if (s.size() <= head.size() + tail.size() || s.compare(0, head.size(), head) != 0 ||
      s.compare(s.size() - tail.size(), tail.size(), tail) != 0) {
    return std::nullopt;
  }
  const std::string text = s.substr(head.size(), s.size() - head.size() - tail.size());
  SpecPlanner p{planner, 0.0};
  try {
    p.friction_margin = ParseNumber("friction margin", text);
    LoweredFriction(1.0, p.friction_margin, "friction margin");
  } catch (const InputError& e) {
    r.Fail(n.source(), key, "method '" + s + "': " + e.what());
  }
  return p;
}

// An arm by name: "regions", "centres", "best_quality", "random_fc", or
// "<planner>_regions", "<planner>_centres" for a planner of
// RegionPlannerNames, "<planner>_fm<D>_regions" and "_centres" for that
// planner with a friction margin D. The planner of "regions" and "centres"
// is filled in once [planner] is read.
Arm ParseArm(const SpecReader& r, const toml::node& n, const std::string& key) {
  Arm arm;
  arm.name = r.String(n, key);
  const std::string& s = arm.name;
  if (s == "regions") return arm;
  if (s == "centres") {
    arm.method = Method::kCentres;
    return arm;
  }
  if (s == "best_quality") {
    arm.method = Method::kBestQuality;
    return arm;
  }
  if (s == "random_fc") {
    arm.method = Method::kRandomFc;
    return arm;
  }
  std::string known = "regions, centres, best_quality, random_fc";
  for (const std::string& p : RegionPlannerNames()) {
    known += ", " + p + "_regions, " + p + "_centres";
    for (const Method m : {Method::kRegions, Method::kCentres}) {
      if (s == p + "_" + MethodName(m)) {
        arm.method = m;
        arm.planner = p;
        return arm;
      }
      if (const std::optional<SpecPlanner> planner = MarginPlanner(r, n, key, s, p, m)) {
        arm.method = m;
        arm.planner = PlannerLabel(*planner);
        return arm;
      }
    }
  }
  known += " (with a friction margin D: PLANNER_fmD_regions, PLANNER_fmD_centres)";
  r.Fail(n.source(), key, "unknown method '" + s + "' (known: " + known + ")");
}

void ParseProtocol(const SpecReader& r, const toml::table& t, sim::ProtocolParams& p) {
  const std::string pre = "protocol";
  // Every field of the protocol table but the magnitude, an axis of the matrix.
  std::set<std::string> keys;
  sim::ForEachProtocolField(p, [&](const std::string& key, auto&) {
    if (key != "magnitude") keys.insert(key);
  });
  r.OnlyKeys(t, pre, keys);
  sim::ForEachProtocolField(p, [&](const std::string& key, auto& out) {
    const toml::node* n = key == "magnitude" ? nullptr : t.get(key);
    if (!n) return;
    using Field = std::remove_reference_t<decltype(out)>;
    if constexpr (std::is_same_v<Field, bool>) {
      out = r.Boolean(*n, SpecReader::Join(pre, key));
    } else if constexpr (std::is_same_v<Field, int>) {
      const std::int64_t v = r.Integer(*n, SpecReader::Join(pre, key));
      if (v < 0 || v > 1000000) r.Fail(n->source(), SpecReader::Join(pre, key), "out of range: " + std::to_string(v));
      out = static_cast<int>(v);
    } else {
      out = r.Number(*n, SpecReader::Join(pre, key));
    }
  });
  try {
    sim::CheckParams(p);
  } catch (const InputError& e) {
    r.Fail(t.source(), pre, e.what());
  }
}

}  // namespace

std::vector<std::string> SpecPlanners(const ExperimentSpec& spec) {
  std::vector<std::string> planners{spec.planner};
  for (const Arm& a : spec.methods) {
    if (!a.planner.empty() && std::find(planners.begin(), planners.end(), a.planner) == planners.end()) {
      planners.push_back(a.planner);
    }
  }
  return planners;
}

std::string PlannerLabel(const SpecPlanner& planner) {
  return planner.friction_margin > 0.0 ? planner.name + "_fm" + Significant(planner.friction_margin, 6) : planner.name;
}

SpecPlanner ParsePlannerLabel(const std::string& label) {
  for (const std::string& p : RegionPlannerNames()) {
    if (label == p) return {p, 0.0};
    const std::string head = p + "_fm";
    if (label.compare(0, head.size(), head) == 0) {
      const SpecPlanner planner{p,
                                ParseNumber("friction margin of planner '" + label + "'", label.substr(head.size()))};
      if (PlannerLabel(planner) == label) return planner;
    }
  }
  throw InputError("'" + label + "' is not a planner (known: optimal, paper, each with _fmD for a friction margin D)");
}

std::string MethodName(Method m) {
  switch (m) {
    case Method::kRegions: return "regions";
    case Method::kCentres: return "centres";
    case Method::kBestQuality: return "best_quality";
    case Method::kRandomFc: return "random_fc";
  }
  return "unknown";
}

namespace {

// One entry of [[objects]]: the object read (a CSV) or imported (a
// silhouette PNG), appended to spec.objects, or to spec.skipped_objects when
// it is optional and its dataset folder absent. @p names: the names so far.
void ParseObject(const SpecReader& r, const toml::node& e, const std::string& key, const std::string& base_dir,
                 std::set<std::string>& names, ExperimentSpec& spec) {
  const toml::table& t = r.Table(e, key);
  r.OnlyKeys(t, key, {"name", "file", "points", "allow_border", "optional", "paper", "paper_same_object", "published"});
  SpecObject o;
  const toml::node* file = r.Required(t, key, "file");
  o.file = r.String(*file, key + ".file");
  o.name = std::filesystem::path(o.file).stem().string();
  if (const toml::node* nm = t.get("name")) o.name = r.String(*nm, key + ".name");
  if (o.name.empty() || o.name.find_first_of(" ,/\\\"'") != std::string::npos)
    r.Fail(t.source(), key + ".name", "'" + o.name + "' must be non-empty without spaces, commas, slashes or quotes");
  if (!names.insert(o.name).second) r.Fail(t.source(), key + ".name", "duplicate object name '" + o.name + "'");
  std::filesystem::path p(o.file);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  o.path = p.lexically_normal().string();
  // A PNG is a silhouette, imported at `points` samples (200, as the tests do).
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  const bool png = ext == ".png";
  if (const toml::node* pts = t.get("points")) {
    if (!png) r.Fail(pts->source(), key + ".points", "applies to a silhouette PNG only, not to '" + o.file + "'");
    const std::int64_t v = r.Integer(*pts, key + ".points");
    if (v < 6 || v > 100000) r.Fail(pts->source(), key + ".points", "must be in [6, 10^5], got " + std::to_string(v));
    o.silhouette_points = static_cast<int>(v);
  } else if (png) {
    o.silhouette_points = kSpecSilhouettePoints;
  }
  bool allow_border = false;
  if (const toml::node* ab = t.get("allow_border")) {
    if (!png) r.Fail(ab->source(), key + ".allow_border", "applies to a silhouette PNG only, not to '" + o.file + "'");
    allow_border = r.Boolean(*ab, key + ".allow_border");
  }
  bool optional = false;
  if (const toml::node* op = t.get("optional")) {
    optional = r.Boolean(*op, key + ".optional");
    if (optional && !png) r.Fail(op->source(), key + ".optional", "applies to a silhouette PNG only");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.path, ec)) {
    const std::filesystem::path folder = std::filesystem::path(o.path).parent_path();
    if (png && optional && !std::filesystem::is_directory(folder, ec)) {
      spec.skipped_objects.push_back(std::move(o));  // its dataset folder is absent: left out, said so
      return;
    }
    if (png && !std::filesystem::is_directory(folder, ec)) {
      r.Fail(file->source(), key + ".file",
             "silhouette '" + o.path + "': its dataset folder '" + folder.string() +
                 "' is absent (this spec needs the MPEG-7 silhouettes there)");
    }
    r.Fail(file->source(), key + ".file", "object file '" + o.path + "' does not exist or is not a file");
  }
  try {
    if (png) {
      SilhouetteOptions options;
      options.points = o.silhouette_points;
      options.allow_border = o.allow_border = allow_border;
      o.object = ImportSilhouette(o.path, options);
    } else {
      o.object = ReadObjectCsv(o.path);
    }
  } catch (const InputError& ex) {
    r.Fail(file->source(), key + ".file", std::string("invalid object: ") + ex.what());
  }
  o.object.name = o.name;
  if (const toml::node* pl = t.get("paper")) o.paper_label = r.String(*pl, key + ".paper");
  if (const toml::node* same = t.get("paper_same_object")) {
    o.paper_same_object = r.Boolean(*same, key + ".paper_same_object");
  }
  if (const toml::node* pub = t.get("published")) {
    r.NonEmptyArray(*pub, key + ".published", [&](const toml::node& pe, const std::string& pkey) {
      const toml::table& pt = r.Table(pe, pkey);
      r.OnlyKeys(pt, pkey, {"cell_i", "cell_j", "I", "J", "K", "shortest"});
      PublishedGrasp g;
      g.cell_i = r.String(*r.Required(pt, pkey, "cell_i"), pkey + ".cell_i");
      g.cell_j = r.String(*r.Required(pt, pkey, "cell_j"), pkey + ".cell_j");
      g.I = r.String(*r.Required(pt, pkey, "I"), pkey + ".I");
      g.J = r.String(*r.Required(pt, pkey, "J"), pkey + ".J");
      g.K = r.String(*r.Required(pt, pkey, "K"), pkey + ".K");
      const toml::node* sh = r.Required(pt, pkey, "shortest");
      g.shortest = static_cast<int>(r.Integer(*sh, pkey + ".shortest"));
      o.published.push_back(g);
    });
  }
  spec.objects.push_back(std::move(o));
}

// [[objects]]: every object of the spec, each read once.
void ParseObjects(const SpecReader& r, const toml::table& root, const std::string& base_dir, ExperimentSpec& spec) {
  const toml::node* n = r.Required(root, "", "objects");
  std::set<std::string> names;
  r.NonEmptyArray(*n, "objects",
                  [&](const toml::node& e, const std::string& key) { ParseObject(r, e, key, base_dir, names, spec); });
  if (spec.objects.empty())
    r.Fail(n->source(), "objects", "every object is optional and its dataset folder absent: nothing to run");
}

// [matrix]: mu, the methods, the position errors, the magnitudes and the
// engines. Returns the node of matrix.methods (its entries' sources name
// an arm given twice).
const toml::node* ParseMatrix(const SpecReader& r, const toml::table& root, ExperimentSpec& spec) {
  const toml::node* methods_node = nullptr;
  const toml::node* n = r.Required(root, "", "matrix");
  const toml::table& m = r.Table(*n, "matrix");
  r.OnlyKeys(m, "matrix", {"mu", "methods", "position_error", "friction_error", "magnitude", "engines"});
  auto numbers = [&](const char* key, std::vector<double>& out, double lo, double hi, bool lo_open) {
    const std::string k = std::string("matrix.") + key;
    const toml::node* a = r.Required(m, "matrix", key);
    r.NonEmptyArray(*a, k, [&](const toml::node& e, const std::string& ek) {
      const double v = r.Number(e, ek);
      if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v < hi)) {
        std::ostringstream msg;
        msg << v << " is out of range " << (lo_open ? "(" : "[") << lo << ", " << hi << ")";
        r.Fail(e.source(), ek, msg.str());
      }
      out.push_back(v);
    });
    r.NoDuplicates(*a, k, out);
  };
  numbers("mu", spec.mu, 0.0, 100.0, true);
  numbers("position_error", spec.position_error, 0.0, 0.5, false);
  if (m.get("friction_error")) {
    spec.friction_error.clear();
    numbers("friction_error", spec.friction_error, 0.0, 1.0, false);
  }
  numbers("magnitude", spec.magnitude, 0.0, 1000.0, false);
  {
    methods_node = r.Required(m, "matrix", "methods");
    r.NonEmptyArray(*methods_node, "matrix.methods",
                    [&](const toml::node& e, const std::string& ek) { spec.methods.push_back(ParseArm(r, e, ek)); });
  }
  {
    const toml::node* a = r.Required(m, "matrix", "engines");
    const std::vector<std::string> known = sim::AvailableEngines();
    r.NonEmptyArray(*a, "matrix.engines", [&](const toml::node& e, const std::string& ek) {
      const std::string s = r.String(e, ek);
      if (std::find(known.begin(), known.end(), s) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        r.Fail(e.source(), ek, "unknown engine '" + s + "' (this build has: " + list + ")");
      }
      spec.engines.push_back(s);
    });
    r.NoDuplicates(*a, "matrix.engines", spec.engines);
  }
  return methods_node;
}

// [planner] (node @p n): the method, min_quality and the limits.
void ParsePlanner(const SpecReader& r, const toml::node* n, ExperimentSpec& spec) {
  const toml::table& t = r.Table(*n, "planner");
  r.OnlyKeys(t, "planner", {"method", "min_quality", "max_grasps", "max_cells", "random_fc_draws"});
  if (const toml::node* v = t.get("method")) {
    const std::string m = r.String(*v, "planner.method");
    const std::vector<std::string> known = RegionPlannerNames();
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      r.Fail(v->source(), "planner.method", "unknown planner '" + m + "' (known: optimal, paper)");
    }
    spec.planner = m;
  }
  if (const toml::node* v = t.get("min_quality")) {
    const double q = r.Number(*v, "planner.min_quality");
    if (!std::isfinite(q) || !(q >= 0.0) || q > 1.0) {
      r.Fail(v->source(), "planner.min_quality", "must be in [0, 1], got " + std::to_string(q));
    }
    spec.min_quality = q;
  }
  auto positive = [&](const char* key, int& out) {
    if (const toml::node* v = t.get(key)) {
      const std::int64_t x = r.Integer(*v, std::string("planner.") + key);
      if (x < 1 || x > 100000000)
        r.Fail(v->source(), std::string("planner.") + key, "must be >= 1, got " + std::to_string(x));
      out = static_cast<int>(x);
    }
  };
  positive("max_grasps", spec.max_grasps);
  positive("max_cells", spec.max_cells);
  positive("random_fc_draws", spec.random_fc_draws);
}

// "regions" and "centres" draw from [planner] method; no arm twice.
void ResolveArms(const SpecReader& r, const toml::node& methods_node, ExperimentSpec& spec) {
  for (size_t i = 0; i < spec.methods.size(); ++i) {
    Arm& a = spec.methods[i];
    if (a.planner.empty() && (a.method == Method::kRegions || a.method == Method::kCentres)) a.planner = spec.planner;
    for (size_t j = 0; j < i; ++j) {
      const Arm& b = spec.methods[j];
      if (a.method == b.method && a.planner == b.planner) {
        r.Fail((*methods_node.as_array())[i].source(), "matrix.methods[" + std::to_string(i) + "]",
               "'" + a.name + "' is the same arm as '" + b.name + "' (entry " + std::to_string(j) + ")" +
                   (a.planner.empty() ? "" : ": both are the " + a.planner + " planner's " + MethodName(a.method)));
      }
    }
  }
}

// [report]: the plots' magnitude and error (the first of the matrix's
// unless given) and whether planning is timed.
void ParseReport(const SpecReader& r, const toml::table& root, ExperimentSpec& spec) {
  spec.plot_magnitude = spec.magnitude.front();
  spec.plot_error = spec.position_error.front();
  const toml::node* n = root.get("report");
  if (!n) return;
  const toml::table& t = r.Table(*n, "report");
  r.OnlyKeys(t, "report", {"plot_magnitude", "plot_error", "planning_time"});
  if (const toml::node* v = t.get("planning_time")) spec.planning_time = r.Boolean(*v, "report.planning_time");
  if (const toml::node* v = t.get("plot_magnitude")) {
    spec.plot_magnitude = r.Number(*v, "report.plot_magnitude");
    if (std::find(spec.magnitude.begin(), spec.magnitude.end(), spec.plot_magnitude) == spec.magnitude.end())
      r.Fail(v->source(), "report.plot_magnitude", "is not one of matrix.magnitude");
  }
  if (const toml::node* v = t.get("plot_error")) {
    spec.plot_error = r.Number(*v, "report.plot_error");
    if (std::find(spec.position_error.begin(), spec.position_error.end(), spec.plot_error) == spec.position_error.end())
      r.Fail(v->source(), "report.plot_error", "is not one of matrix.position_error");
  }
}

// [sweep]: the bisections and how many trials of each cell are swept
// (every trial unless given).
void ParseSweep(const SpecReader& r, const toml::table& root, ExperimentSpec& spec) {
  const toml::node* n = root.get("sweep");
  if (!n) return;
  const toml::table& t = r.Table(*n, "sweep");
  r.OnlyKeys(t, "sweep", {"bisections", "trials"});
  SweepSpec sweep;
  sweep.trials = spec.trials;
  if (const toml::node* v = t.get("bisections")) {
    const std::int64_t b = r.Integer(*v, "sweep.bisections");
    if (b < 0 || b > 30) r.Fail(v->source(), "sweep.bisections", "must be in [0, 30], got " + std::to_string(b));
    sweep.bisections = static_cast<int>(b);
  }
  if (const toml::node* v = t.get("trials")) {
    const std::int64_t k = r.Integer(*v, "sweep.trials");
    if (k < 1 || k > spec.trials)
      r.Fail(v->source(), "sweep.trials",
             "must be in [1, trials = " + std::to_string(spec.trials) + "], got " + std::to_string(k));
    sweep.trials = static_cast<int>(k);
  }
  spec.sweep = sweep;
}

}  // namespace

ExperimentSpec ParseSpec(const std::string& text, const std::string& source, const std::string& base_dir) {
  const SpecReader r(source);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << source << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
    throw InputError(m.str());
  }
  ExperimentSpec spec;
  spec.source = source;
  spec.name = std::filesystem::path(source).stem().string();
  r.OnlyKeys(root, "", {"name", "seed", "trials", "objects", "matrix", "protocol", "planner", "report", "sweep"});

  if (const toml::node* n = root.get("name")) spec.name = r.String(*n, "name");
  {
    const toml::node* n = r.Required(root, "", "seed");
    const std::int64_t s = r.Integer(*n, "seed");
    if (s < 0) r.Fail(n->source(), "seed", "must be >= 0, got " + std::to_string(s));
    spec.seed = static_cast<std::uint64_t>(s);
  }
  {
    const toml::node* n = r.Required(root, "", "trials");
    const std::int64_t t = r.Integer(*n, "trials");
    if (t < 1 || t > sim::kMaxTrials) r.Fail(n->source(), "trials", "must be in [1, 10^7], got " + std::to_string(t));
    spec.trials = static_cast<int>(t);
  }

  ParseObjects(r, root, base_dir, spec);

  const toml::node* methods_node = ParseMatrix(r, root, spec);

  if (const toml::node* n = root.get("protocol")) ParseProtocol(r, r.Table(*n, "protocol"), spec.protocol);

  if (const toml::node* n = root.get("planner")) ParsePlanner(r, n, spec);

  ResolveArms(r, *methods_node, spec);

  // Without [planner] min_quality: the margin the largest disturbance of the
  // matrix calls for (it covers the smaller ones too; docs/protocol.md).
  if (!root.get("planner") || !root.get("planner")->as_table()->get("min_quality")) {
    spec.min_quality = sim::QualityForMagnitude(*std::max_element(spec.magnitude.begin(), spec.magnitude.end()));
  }

  ParseReport(r, root, spec);
  ParseSweep(r, root, spec);
  return spec;
}

ExperimentSpec ReadSpec(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": spec file does not exist or is not a file");
  const std::string text = ReadFileText(path, "open spec file");
  const std::string base = std::filesystem::path(path).parent_path().string();
  return ParseSpec(text, path, base.empty() ? "." : base);
}

}  // namespace trigrasp::experiment
