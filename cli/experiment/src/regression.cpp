#include "trigrasp/experiment/regression.hpp"

#include "json_text.hpp"
#include "trials_csv.hpp"

#include "trigrasp/experiment/analysis.hpp"
#include "trigrasp/fault/fault.hpp"
#include "trigrasp/planner/arc_certificate.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/sim/directions.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace trigrasp::experiment {
using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

// The baseline's format: a baseline of the old held-count format, or of
// any other, is refused with a message saying to rewrite it.
constexpr const char* kGateFormat = "trigrasp regression gate 4";

// The trial columns a baseline keeps, after the cell's labels, in this order.
constexpr const char* kBaselineTrialColumns =
    "trial,seed,s1,s2,s3,status,held,held_directions,directions,max_displacement,max_rotation_deg,held_by_direction,"
    "breaking_magnitude,breaking_by_direction";

// Contacts are printed with 9 decimals: two runs pair when they agree to
// well within that.
constexpr double kContactTolerance = 1e-6;
// Displacements and rotations are printed with 6 significant digits: a pair
// differing by less than a few units of the last digit is a tie (the
// last-bit differences of another compiler or optimisation level). So are
// breaking magnitudes, and they are exact sums of halvings of the cell's
// magnitude: two that differ moved by a bisection step at least.
constexpr double kMeasureTolerance = 2e-5;

// Random contacts per certified arc triple in the re-check, and their seed.
constexpr int kArcChecks = 200;
constexpr std::uint64_t kArcCheckSeed = 0x9a7e5eedULL;

// Column indices of a CSV header, by name (trials_csv.hpp).
using Columns = CsvColumns;

// The trial fields of one row (kBaselineTrialColumns, found by name); where names
// the file and line.
GateTrial ParseTrial(const std::vector<std::string>& f, const Columns& c, const std::string& where) {
  const auto field = [&](const char* name) -> const std::string& {
    const size_t i = c.Of(name, where);
    if (i >= f.size()) throw InputError(where + ": expected " + std::to_string(c.size()) + " fields");
    return f[i];
  };
  const auto number = [&](const char* name) { return ParseNumber(where + ": " + name, field(name)); };
  const auto integer = [&](const char* name) {
    const double v = number(name);
    if (v != std::floor(v) || v < 0 || v > 1e9) throw InputError(where + ": " + name + " must be a count");
    return static_cast<int>(v);
  };
  GateTrial t;
  t.trial = integer("trial");
  t.seed = field("seed");
  t.status = field("status");
  if (t.status != "ok" && t.status != "rejected" && t.status != "no_grasp")
    throw InputError(where + ": unknown status '" + t.status + "'");
  if (t.status != "no_grasp") t.s = {number("s1"), number("s2"), number("s3")};
  if (t.status == "ok") {
    t.held = integer("held") == 1;
    t.held_directions = integer("held_directions");
    t.directions = integer("directions");
    t.max_displacement = number("max_displacement");
    t.max_rotation_deg = number("max_rotation_deg");
    // A later column (trials_csv.hpp): a folder written before it lacks it.
    if (c.Has("held_by_direction")) t.held_by_direction = field("held_by_direction");
    if (!t.held_by_direction.empty() &&
        (static_cast<int>(t.held_by_direction.size()) != t.directions ||
         t.held_by_direction.find_first_not_of(std::string{kDirectionHeld, kDirectionNotHeld}) != std::string::npos))
      throw InputError(where + ": held_by_direction '" + t.held_by_direction + "' must be one " + kDirectionHeld +
                       " or " + kDirectionNotHeld + " per direction (" + std::to_string(t.directions) + ")");
    // The sweep's columns, on the trials a sweep ran ([sweep]).
    if (c.Has("breaking_by_direction") && !field("breaking_by_direction").empty()) {
      for (const std::string& b : Split(field("breaking_by_direction"), kBreakingSeparator)) {
        t.breaking_by_direction.push_back(ParseNumber(where + ": breaking_by_direction", b));
        if (!(t.breaking_by_direction.back() >= 0.0))
          throw InputError(where + ": breaking_by_direction '" + b + "' is negative");
      }
      if (static_cast<int>(t.breaking_by_direction.size()) != t.directions)
        throw InputError(where + ": breaking_by_direction has " + std::to_string(t.breaking_by_direction.size()) +
                         " values, one per direction (" + std::to_string(t.directions) + ") expected");
      t.breaking = number("breaking_magnitude");
    }
  }
  return t;
}

// The kBaselineTrialColumns fields of a row, as printed: what a baseline keeps.
std::string TrialText(const std::vector<std::string>& f, const Columns& c, const std::string& where) {
  std::string out;
  for (const std::string& name : Split(kBaselineTrialColumns, ',')) {
    const size_t i = c.Of(name, where);
    out += (out.empty() ? "" : ",") + (i < f.size() ? f[i] : std::string());
  }
  return out;
}

std::string RowKey(const CellLabels& l) { return RowName(l); }

// Labels from a JSON row of a baseline.
CellLabels LabelsOf(const json& j) {
  CellLabels l;
  l.object = j.at("object").get<std::string>();
  l.mu = j.at("mu").get<std::string>();
  l.method = j.at("method").get<std::string>();
  l.position_error = j.at("position_error").get<std::string>();
  l.magnitude = j.at("magnitude").get<std::string>();
  l.engine = j.at("engine").get<std::string>();
  l.friction_error = j.value("friction_error", "0");
  return l;
}

// The first place two JSON values differ: "path: A here, B there"; empty
// when equal.
std::string FirstDifference(const json& a, const json& b, const std::string& path) {
  if (a.type() != b.type() && !(a.is_number() && b.is_number())) {
    return path + " is " + a.dump() + " in the baseline, " + b.dump() + " in the spec";
  }
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (!b.contains(k)) return path + "." + k + " is in the baseline, not in the spec";
      const std::string d = FirstDifference(v, b.at(k), path + "." + k);
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) return path + "." + k + " is in the spec, not in the baseline";
    return "";
  }
  if (a.is_array()) {
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      const std::string d = FirstDifference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    if (a.size() != b.size())
      return path + " has " + std::to_string(a.size()) + " entries in the baseline, " + std::to_string(b.size()) +
             " in the spec";
    return "";
  }
  return a == b ? "" : path + " is " + a.dump() + " in the baseline, " + b.dump() + " in the spec";
}

std::set<std::string> SkippedNames(const ExperimentSpec* spec) {
  std::set<std::string> out;
  if (spec)
    for (const SpecObject& o : spec->skipped_objects) out.insert(o.name);
  return out;
}

std::string Join(const std::vector<std::string>& items, size_t limit) {
  std::string out;
  for (size_t i = 0; i < items.size() && i < limit; ++i) out += (i ? ", " : "") + items[i];
  if (items.size() > limit) out += " and " + std::to_string(items.size() - limit) + " more";
  return out;
}

// Paired counts of one row or pool: for each measure, the pairs that have
// it on both sides, how many moved worse and lenient, and the sums of both
// sides.
enum Measure { kHeld, kHeldDirections, kDisplacement, kRotation, kBreaking, kBreakingByDirection, kMeasures };
constexpr const char* kMeasureNames[kMeasures] = {
    "held", "held_directions", "max_displacement", "max_rotation_deg", "breaking_magnitude", "breaking_by_direction"};

// Whether a + b differ beyond the tie tolerance of printed measures.
bool Differ(double a, double b) { return std::abs(a - b) > kMeasureTolerance * std::max(std::abs(a), std::abs(b)); }

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

struct Tally {
  std::array<long long, kMeasures> pairs{}, worse{}, lenient{};
  std::array<double, kMeasures> base_sum{}, now_sum{};
  // Direction by direction (held_by_direction), on the pairs that have it:
  // how many pairs, and per direction the pairs lost (worse) and gained
  // (lenient) and the held count of each side.
  long long direction_pairs = 0;
  std::vector<long long> direction_worse, direction_lenient, direction_base_held, direction_now_held;

  void Resize(size_t directions) {
    for (auto* v : {&direction_worse, &direction_lenient, &direction_base_held, &direction_now_held})
      if (v->size() < directions) v->resize(directions, 0);
  }

  // One pair of measure @p m: the two values and the gain (> 0: the now
  // side holds more, lenient; < 0: worse; 0: a tie).
  void Score(int m, double base, double now, double gain) {
    ++pairs[m];
    base_sum[m] += base;
    now_sum[m] += now;
    if (gain < 0) ++worse[m];
    if (gain > 0) ++lenient[m];
  }

  void Add(const GateTrial& b, const GateTrial& n) {
    // Held, held directions and breaking magnitudes are better when larger,
    // displacement and rotation when smaller.
    Score(kHeld, b.held, n.held, static_cast<double>(n.held) - b.held);
    Score(kHeldDirections, b.held_directions, n.held_directions, n.held_directions - b.held_directions);
    Score(kDisplacement, b.max_displacement, n.max_displacement,
          Differ(b.max_displacement, n.max_displacement) ? b.max_displacement - n.max_displacement : 0.0);
    Score(kRotation, b.max_rotation_deg, n.max_rotation_deg,
          Differ(b.max_rotation_deg, n.max_rotation_deg) ? b.max_rotation_deg - n.max_rotation_deg : 0.0);
    const auto &bb = b.breaking_by_direction, &nb = n.breaking_by_direction;
    if (!bb.empty() && bb.size() == nb.size()) {
      Score(kBreaking, b.breaking, n.breaking, Differ(b.breaking, n.breaking) ? n.breaking - b.breaking : 0.0);
      // A pair moves the way most of its directions' breaking magnitudes do.
      long long up = 0, down = 0;
      for (size_t d = 0; d < bb.size(); ++d) {
        if (!Differ(bb[d], nb[d])) continue;
        (nb[d] > bb[d] ? up : down) += 1;
      }
      Score(kBreakingByDirection, Mean(bb), Mean(nb), static_cast<double>(up - down));
    }
    const std::string &bd = b.held_by_direction, &nd = n.held_by_direction;
    if (bd.empty() || bd.size() != nd.size()) return;  // not recorded on a side
    ++direction_pairs;
    Resize(bd.size());
    for (size_t d = 0; d < bd.size(); ++d) {
      const bool bh = bd[d] == kDirectionHeld, nh = nd[d] == kDirectionHeld;
      direction_base_held[d] += bh;
      direction_now_held[d] += nh;
      direction_worse[d] += bh && !nh;
      direction_lenient[d] += nh && !bh;
    }
  }
  void Add(const Tally& o) {
    for (int m = 0; m < kMeasures; ++m) {
      pairs[m] += o.pairs[m];
      worse[m] += o.worse[m];
      lenient[m] += o.lenient[m];
      base_sum[m] += o.base_sum[m];
      now_sum[m] += o.now_sum[m];
    }
    direction_pairs += o.direction_pairs;
    Resize(o.direction_worse.size());
    for (size_t d = 0; d < o.direction_worse.size(); ++d) {
      direction_worse[d] += o.direction_worse[d];
      direction_lenient[d] += o.direction_lenient[d];
      direction_base_held[d] += o.direction_base_held[d];
      direction_now_held[d] += o.direction_now_held[d];
    }
  }
  // Directions whose outcome flipped between the two sides of one pair.
  static int DirectionsFlipped(const GateTrial& b, const GateTrial& n) {
    if (b.held_by_direction.size() != n.held_by_direction.size()) return 0;
    int flipped = 0;
    for (size_t d = 0; d < b.held_by_direction.size(); ++d) flipped += b.held_by_direction[d] != n.held_by_direction[d];
    return flipped;
  }
};

std::string MeasureValue(const Tally& t, int m, bool base) {
  const double sum = base ? t.base_sum[m] : t.now_sum[m];
  if (m == kHeld) return Printf("%.0f/%lld held", sum, t.pairs[m]);
  const double mean = t.pairs[m] ? sum / static_cast<double>(t.pairs[m]) : 0.0;
  return "mean " + Significant(mean, 4);
}

// The gated grasps of planning.json: the placed grasp of each planner, per
// object and mu, with its certified arcs (1-based begin, end).
struct GatedGrasp {
  std::string object, mu, planner;
  int rank = 0;
  std::array<std::array<double, 2>, 3> arcs{};
};

std::vector<GatedGrasp> GatedGrasps(const json& plans) {
  std::vector<GatedGrasp> out;
  for (const auto& p : plans) {
    for (const auto& g : p.at("grasps")) {
      if (!g.value("placed", false) || g.at("arcs").is_null()) continue;
      GatedGrasp gg{p.at("object").get<std::string>(),
                    p.at("mu").get<std::string>(),
                    g.at("planner").get<std::string>(),
                    g.at("rank").get<int>(),
                    {}};
      for (size_t f = 0; f < 3; ++f) gg.arcs[f] = {g.at("arcs")[f][0].get<double>(), g.at("arcs")[f][1].get<double>()};
      out.push_back(gg);
    }
  }
  return out;
}

// How many of kArcChecks triples drawn uniformly on the arcs of @p g are not
// force closure by the reference test (not the planner's).
int ArcCounterexamples(const Object& object, double mu, const GatedGrasp& g) {
  const int n = object.size();
  const GraspPredicate predicate(object, mu);
  const ArcCertifier certifier(object, predicate);
  std::array<PositionArc, 3> arcs{};
  for (size_t f = 0; f < 3; ++f) {
    double length = g.arcs[f][1] - g.arcs[f][0];
    if (length < 0) length += n;
    arcs[f] = PositionArc{g.arcs[f][0], length};
  }
  std::mt19937_64 rng(kArcCheckSeed);
  std::uniform_real_distribution<double> unit(1e-6, 1.0 - 1e-6);  // inside the printed ends
  int bad = 0;
  for (int k = 0; k < kArcChecks; ++k) {
    Triple t{};
    for (size_t f = 0; f < 3; ++f) t[f] = certifier.ContactAt(arcs[f].at(unit(rng), n));
    bad += IsForceClosureReference(t, mu) ? 0 : 1;
  }
  return bad;
}

// The rows of the folder that a plan entry feeds: every arm of @p planner
// (regions, centres), or the best_quality arm, of its object and mu.
std::vector<std::string> RowsFed(const json& meta, const std::vector<GateRow>& rows, const std::string& object,
                                 const std::string& mu, const std::string& planner) {
  std::set<std::string> arms;
  if (meta.contains("matrix") && meta.at("matrix").contains("arms")) {
    for (const auto& a : meta.at("matrix").at("arms")) {
      const std::string method = a.at("method").get<std::string>();
      if (planner.empty() ? method == "best_quality" : a.value("planner", "") == planner)
        arms.insert(a.at("name").get<std::string>());
    }
  }
  std::vector<std::string> out;
  for (const GateRow& r : rows)
    if (r.labels.object == object && r.labels.mu == mu && arms.count(r.labels.method)) out.push_back(RowName(r.labels));
  return out;
}

// The plan entries that moved: each grasp (planner, rank) of each object
// and mu, field by field, and the best triple.
void ComparePlans(const json& base, const json& now, const json& meta, const std::vector<GateRow>& rows,
                  const std::set<std::string>& skipped, GateResult& r) {
  std::map<std::string, const json*> now_by;
  for (const auto& p : now) now_by[p.at("object").get<std::string>() + " mu=" + p.at("mu").get<std::string>()] = &p;
  const auto move = [&](const std::string& where, const std::string& field, const json& b, const json& n,
                        const std::vector<std::string>& fed) {
    r.moves.push_back({"plan " + where, field, b.dump(), n.dump(),
                       fed.empty() ? "feeds no gated row" : "feeds " + Join(fed, 4), 0.0, "changed"});
  };
  for (const auto& bp : base) {
    const std::string object = bp.at("object").get<std::string>(), mu = bp.at("mu").get<std::string>();
    if (skipped.count(object)) continue;
    const std::string key = object + " mu=" + mu;
    const auto it = now_by.find(key);
    if (it == now_by.end()) {
      move(key, "plan", "planned", "not planned", {});
      continue;
    }
    const json& np = *it->second;
    std::map<std::string, const json*> now_grasps;
    for (const auto& g : np.at("grasps"))
      now_grasps[g.at("planner").get<std::string>() + " rank " + std::to_string(g.at("rank").get<int>())] = &g;
    std::set<std::string> seen;
    for (const auto& bg : bp.at("grasps")) {
      const std::string planner = bg.at("planner").get<std::string>();
      const std::string id = planner + " rank " + std::to_string(bg.at("rank").get<int>());
      seen.insert(id);
      const std::vector<std::string> fed = RowsFed(meta, rows, object, mu, planner);
      const auto g = now_grasps.find(id);
      if (g == now_grasps.end()) {
        move(key + " " + id, "grasp", bg.at("I"), json("none"), fed);
        continue;
      }
      for (const char* field : {"I", "J", "K", "shortest", "placed", "verified", "arcs"}) {
        const json b = bg.value(field, json(nullptr)), n = g->second->value(field, json(nullptr));
        bool same = b == n;
        if (!same && std::string(field) == "arcs" && b.is_array() && n.is_array() && b.size() == n.size()) {
          same = true;
          for (size_t f = 0; f < b.size(); ++f)
            for (size_t e = 0; e < 2; ++e)
              same = same && std::abs(b[f][e].get<double>() - n[f][e].get<double>()) < 1e-7;
        }
        if (!same) move(key + " " + id, field, b, n, fed);
      }
    }
    for (const auto& [id, g] : now_grasps) {
      if (!seen.count(id)) {
        move(key + " " + id, "grasp", json("none"), g->at("I"),
             RowsFed(meta, rows, object, mu, g->at("planner").get<std::string>()));
      }
    }
    const json bb = bp.value("best_quality", json(nullptr)), nb = np.value("best_quality", json(nullptr));
    const bool same_best = bb.is_object() && nb.is_object()
                               ? bb.at("samples") == nb.at("samples") &&
                                     std::abs(bb.at("quality").get<double>() - nb.at("quality").get<double>()) <=
                                         1e-7 * std::abs(bb.at("quality").get<double>())
                               : bb == nb;
    if (!same_best) move(key + " best triple", "best_quality", bb, nb, RowsFed(meta, rows, object, mu, ""));
  }
}

// The replay line of one trial of @p row.
std::string ReplayLine(const CellLabels& l, const GateTrial& t, const ExperimentSpec* spec) {
  std::string object = l.object;
  if (spec) {
    for (const SpecObject& o : spec->objects) {
      if (o.name != l.object) continue;
      object = o.path;
      // simulate reads a silhouette as the spec does.
      if (o.silhouette_points > 0)
        object += " --points " + std::to_string(o.silhouette_points) + (o.allow_border ? " --allow-border" : "");
    }
  }
  std::string line = "trigrasp simulate --object " + object + " --mu " + l.mu + " --contacts " +
                     Printf("%.9f,%.9f,%.9f", t.s[0], t.s[1], t.s[2]) + " --magnitude " + l.magnitude + " --engine " +
                     l.engine;
  if (spec && spec->protocol.directions != sim::ProtocolParams{}.directions)
    line += " --directions " + std::to_string(spec->protocol.directions);
  if (spec && spec->sweep && !t.breaking_by_direction.empty())
    line += " --sweep --bisections " + std::to_string(spec->sweep->bisections);
  return line;
}

std::string TrialSummary(const GateTrial& t) {
  if (t.status != "ok") return t.status + " seed " + t.seed;
  return Printf("held %d, %d/%d directions%s, displacement %s, rotation %s deg", t.held ? 1 : 0, t.held_directions,
                t.directions, t.held_by_direction.empty() ? "" : (" " + t.held_by_direction).c_str(),
                Significant(t.max_displacement, 6).c_str(), Significant(t.max_rotation_deg, 6).c_str()) +
         (t.breaking_by_direction.empty() ? std::string()
                                          : ", breaking " + Significant(t.breaking, 6) + " F (weakest direction)");
}

}  // namespace

std::vector<GateRow> ReadGateRows(const std::string& dir) {
  const std::string path = (fs::path(dir) / "trials.csv").string();
  const std::string text = ReadFileText(path, "read (not an experiment output folder?)");
  std::vector<GateRow> rows;
  std::map<std::string, size_t> index;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  Columns c;
  bool header = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (header) {
      c = Columns(line);
      for (const char* name : {"object", "mu", "method", "position_error", "magnitude", "engine"}) c.Of(name, where);
      header = false;
      continue;
    }
    const auto f = Split(line, ',');
    if (f.size() != c.size())
      throw InputError(where + ": expected " + std::to_string(c.size()) + " fields, got " + std::to_string(f.size()));
    CellLabels l{f[c.Of("object", where)],         f[c.Of("mu", where)],        f[c.Of("method", where)],
                 f[c.Of("position_error", where)], f[c.Of("magnitude", where)], f[c.Of("engine", where)],
                 c.At(f, "friction_error", where)};
    auto it = index.find(RowKey(l));
    if (it == index.end()) {
      it = index.emplace(RowKey(l), rows.size()).first;
      rows.push_back(GateRow{l, {}});
    }
    rows[it->second].trials.push_back(ParseTrial(f, c, where));
  }
  if (header) throw InputError(path + ": no trials header");
  return rows;
}

std::string GateIdentity(const ExperimentSpec& spec) {
  json j;
  j["experiment"] = spec.name;
  j["seed"] = spec.seed;
  j["trials"] = spec.trials;
  json objects = json::array();
  for (const SpecObject& o : spec.objects) {
    objects.push_back({{"name", o.name},
                       {"file", o.file},
                       {"samples", o.object.size()},
                       {"points_fnv1a", Hex64(Fnv1a64(FormatObjectCsv(o.object)))}});
  }
  j["objects"] = objects;
  json mu = json::array(), errors = json::array(), magnitudes = json::array(), arms = json::array(),
       engines = json::array();
  for (double m : spec.mu) mu.push_back(Significant(m, 6));
  for (double e : spec.position_error) errors.push_back(Significant(e, 6));
  json frictions = json::array();
  for (double e : spec.friction_error) frictions.push_back(Significant(e, 6));
  for (double g : spec.magnitude) magnitudes.push_back(Significant(g, 6));
  for (const Arm& a : spec.methods)
    arms.push_back({{"name", a.name}, {"method", MethodName(a.method)}, {"planner", a.planner}});
  for (const std::string& e : spec.engines) {
    const sim::EngineInfo info = sim::MakeEngine(e)->Info();
    engines.push_back({{"name", info.name}, {"version", info.version}});
  }
  j["matrix"] = {
      {"mu", mu}, {"arms", arms}, {"position_error", errors}, {"magnitude", magnitudes}, {"engines", engines}};
  if (spec.friction_error != std::vector<double>{0.0}) j["matrix"]["friction_error"] = frictions;
  json protocol;
  ForEachProtocolField(spec.protocol, [&](const char* name, const auto& v) { protocol[name] = v; });
  j["protocol"] = protocol;
  j["planner"] = {{"method", spec.planner},
                  {"min_quality", spec.min_quality},
                  {"max_grasps", spec.max_grasps},
                  {"max_cells", spec.max_cells},
                  {"random_fc_draws", spec.random_fc_draws}};
  return j.dump();
}

GateBaseline ReadGateBaseline(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError("--check " + path + ": baseline file does not exist");
  const json j = ParseJsonText(ReadFileText(path, "read the baseline"), path);
  GateBaseline b;
  b.source = path;
  ReadJsonFields(path, [&] {
    if (!j.is_object() || j.value("format", "") != kGateFormat) {
      throw JsonFieldError(std::string("not a baseline of this gate (format \"") + kGateFormat +
                           "\" expected; rewrite it with trigrasp experiment SPEC --write-baseline " + path + ")");
    }
    const std::string fault = j.at("fault").get<std::string>();
    if (!fault.empty()) throw JsonFieldError("written with the fault '" + fault + "' active: not a baseline");
    const json& alpha = j.at("alpha");
    if (!alpha.is_number() || !(alpha.get<double>() > 0.0 && alpha.get<double>() <= 0.5))
      throw JsonFieldError("alpha must be a number in (0, 0.5], got " + alpha.dump());
    b.alpha = alpha.get<double>();
    if (!j.at("identity").is_object()) throw JsonFieldError("identity must be an object");
    if (!j.at("plans").is_array()) throw JsonFieldError("plans must be an array");
    b.identity_text = j.at("identity").dump();
    b.plans_text = j.at("plans").dump();
    GatedGrasps(j.at("plans"));  // every gated grasp readable
    if (j.at("columns").get<std::string>() != kBaselineTrialColumns)
      throw JsonFieldError(std::string("columns must be \"") + kBaselineTrialColumns + "\"");
    const Columns c(kBaselineTrialColumns);
    if (!j.at("rows").is_array() || j.at("rows").empty()) throw JsonFieldError("rows must be a non-empty array");
    for (const auto& jr : j.at("rows")) {
      GateRow row{LabelsOf(jr), {}};
      const std::string name = RowName(row.labels);
      if (!jr.at("trials").is_array() || jr.at("trials").empty())
        throw JsonFieldError("row '" + name + "' has no trials");
      for (const auto& t : jr.at("trials")) {
        const std::string where = path + ": row '" + name + "'";
        row.trials.push_back(ParseTrial(Split(t.get<std::string>(), ','), c, where));
      }
      b.rows.push_back(std::move(row));
    }
  });
  return b;
}

void RequireBaselineFits(const GateBaseline& baseline, const ExperimentSpec& spec) {
  json base = json::parse(baseline.identity_text);
  const std::set<std::string> skipped = SkippedNames(&spec);
  json& objects = base["objects"];
  if (objects.is_array()) {
    json kept = json::array();
    for (const auto& o : objects)
      if (!o.is_object() || !skipped.count(o.value("name", ""))) kept.push_back(o);
    objects = kept;
  }
  const std::string d = FirstDifference(base, json::parse(GateIdentity(spec)), "identity");
  if (!d.empty()) {
    throw InputError("--check " + baseline.source + ": a baseline of another spec or protocol than " + spec.source +
                     ": " + d + " (after an intended change, rewrite it with --write-baseline)");
  }
}

void RequireBaselineWritable(const ExperimentSpec& spec) {
  const Fault fault = ActiveFault();
  if (fault != Fault::kNone)
    throw InputError("--write-baseline: TRIGRASP_FAULT='" + FaultName(fault) +
                     "' is active; a baseline is never written with a fault");
  if (!spec.skipped_objects.empty()) {
    std::vector<std::string> names;
    for (const SpecObject& o : spec.skipped_objects) names.push_back(o.name + " (" + o.path + ")");
    throw InputError("--write-baseline needs every object of " + spec.source + "; skipped: " + Join(names, 8));
  }
}

void WriteGateBaseline(const ExperimentSpec& spec, const std::string& dir, const std::string& path, double alpha) {
  RequireBaselineWritable(spec);
  const std::vector<GateRow> rows = ReadGateRows(dir);
  const size_t cells = EnumerateCells(spec).size();
  if (rows.size() != cells)
    throw InputError("--write-baseline: " + dir + " holds " + std::to_string(rows.size()) + " of the " +
                     std::to_string(cells) + " cells of the matrix; no baseline written");
  // The rows as printed, from the file itself (ReadGateRows checked it).
  const std::string trials_path = (fs::path(dir) / "trials.csv").string();
  std::istringstream in(ReadFileText(trials_path));
  std::string line;
  Columns c;
  bool header = true;
  std::map<std::string, std::vector<std::string>> texts;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      c = Columns(line);
      header = false;
      continue;
    }
    const auto f = Split(line, ',');
    const CellLabels l{f[c.Of("object", trials_path)],        f[c.Of("mu", trials_path)],
                       f[c.Of("method", trials_path)],        f[c.Of("position_error", trials_path)],
                       f[c.Of("magnitude", trials_path)],     f[c.Of("engine", trials_path)],
                       c.At(f, "friction_error", trials_path)};
    texts[RowKey(l)].push_back(TrialText(f, c, trials_path));
  }
  json j;
  j["format"] = kGateFormat;
  j["gate"] =
      "trials paired by seed with every run of the spec; per row and pooled per engine and over all rows, exact "
      "McNemar (held) and sign tests (held_directions, max_displacement, max_rotation_deg) in both directions, "
      "breaking magnitudes where a sweep ran (the weakest direction's, and each pair's directions by majority; "
      "exact sign tests), and per direction (held_by_direction, exact McNemar, pooled per engine and magnitude and "
      "over all rows), "
      "Bonferroni at alpha; the plans must not move; every gated grasp's certified arcs re-checked "
      "(docs/experiments.md)";
  j["alpha"] = alpha;
  j["fault"] = "";
  j["identity"] = json::parse(GateIdentity(spec));
  j["plans"] = ParseJsonText(ReadFileText((fs::path(dir) / "planning.json").string()), dir + "/planning.json");
  j["columns"] = kBaselineTrialColumns;
  json jr = json::array();
  for (const GateRow& r : rows) {
    const CellLabels& l = r.labels;
    if (static_cast<int>(r.trials.size()) != spec.trials)
      throw InputError("--write-baseline: row '" + RowName(l) + "' has " + std::to_string(r.trials.size()) + " of " +
                       std::to_string(spec.trials) + " trials; no baseline written");
    jr.push_back({{"object", l.object},
                  {"mu", l.mu},
                  {"method", l.method},
                  {"position_error", l.position_error},
                  {"magnitude", l.magnitude},
                  {"engine", l.engine},
                  {"trials", texts[RowKey(l)]}});
    if (l.friction_error != "0") jr.back()["friction_error"] = l.friction_error;
  }
  j["rows"] = jr;
  WriteFileAtomic(path, j.dump(1) + "\n");
}

namespace {

// One baseline row, the run's row it pairs with, and their tally.
struct Scored {
  const GateRow* base = nullptr;
  const GateRow* now = nullptr;
  Tally tally;
  size_t unpaired = 0;
  std::string unpaired_example;
};

// Every row paired, and the pools where a change of the physics or the
// planner adds up (each engine, engine and magnitude, arm, object and mu,
// everything), with the pools also compared direction by direction (each
// direction's held outcome) and their rows.
struct Pairing {
  std::vector<Scored> scored;
  std::map<std::string, Tally> pools;
  std::map<std::string, std::vector<size_t>> direction_pools;
};

// The baseline's objects the run left out: the spec's skipped objects, or
// (a folder checked without its spec) the silhouettes the folder does not
// list. Each gets a note.
std::set<std::string> SkippedObjects(const GateBaseline& baseline, const json& meta, const std::string& meta_path,
                                     const ExperimentSpec* spec, GateResult& r) {
  std::set<std::string> skipped = SkippedNames(spec);
  if (!spec) {
    std::set<std::string> ran;
    ReadJsonFields(meta_path, [&] {
      for (const auto& o : meta.at("objects")) ran.insert(o.at("name").get<std::string>());
    });
    for (const auto& o : json::parse(baseline.identity_text).value("objects", json::array())) {
      const std::string file = o.value("file", "");
      if (!ran.count(o.value("name", "")) && file.size() > 4 && file.substr(file.size() - 4) == ".png")
        skipped.insert(o.value("name", ""));
    }
  }
  for (const std::string& s : skipped)
    r.notes.push_back("object " + s +
                      " skipped: its dataset folder is absent (the spec marks it optional); its rows "
                      "and plans are not checked");
  return skipped;
}

std::string TrialKey(const GateTrial& t) {
  return Printf("seed %s, contacts %.6f,%.6f,%.6f, %s", t.seed.c_str(), t.s[0], t.s[1], t.s[2], t.status.c_str());
}

// Pairs trial t of row @p b with the run's (same seed, contacts, status
// and directions) and tallies it; an unpaired trial is counted, the first
// one described.
void PairTrial(const GateTrial* bt, const GateTrial* nt, size_t t, Scored& s, GateResult& r) {
  const bool paired =
      bt && nt && bt->seed == nt->seed && bt->status == nt->status &&
      std::abs(bt->s[0] - nt->s[0]) <= kContactTolerance && std::abs(bt->s[1] - nt->s[1]) <= kContactTolerance &&
      std::abs(bt->s[2] - nt->s[2]) <= kContactTolerance && (bt->status != "ok" || bt->directions == nt->directions);
  if (paired) {
    ++r.trials;
    if (bt->status == "ok") s.tally.Add(*bt, *nt);
    return;
  }
  if (s.unpaired++ > 0) return;
  s.unpaired_example = "trial " + std::to_string(t + 1) + ": " + (bt ? TrialKey(*bt) : std::string("absent")) + " -> " +
                       (nt ? TrialKey(*nt) : std::string("absent"));
  if (bt && nt && bt->status == "ok" && nt->status == "ok" && bt->directions != nt->directions)
    s.unpaired_example += Printf(" (%d -> %d directions)", bt->directions, nt->directions);
}

Pairing PairRows(const GateBaseline& baseline, const std::vector<GateRow>& now, const std::set<std::string>& skipped,
                 GateResult& r) {
  std::map<std::string, const GateRow*> now_by;
  for (const GateRow& row : now) now_by[RowKey(row.labels)] = &row;
  Pairing out;
  for (const GateRow& b : baseline.rows) {
    if (skipped.count(b.labels.object)) continue;
    const auto it = now_by.find(RowKey(b.labels));
    if (it == now_by.end()) {
      r.moves.push_back({RowName(b.labels), "row", "present", "missing", "the row was not run", 0.0, "changed"});
      continue;
    }
    Scored s{&b, it->second, {}, 0, ""};
    const size_t n = std::max(b.trials.size(), it->second->trials.size());
    for (size_t t = 0; t < n; ++t) {
      PairTrial(t < b.trials.size() ? &b.trials[t] : nullptr,
                t < it->second->trials.size() ? &it->second->trials[t] : nullptr, t, s, r);
    }
    const CellLabels& l = b.labels;
    for (const std::string& pool :
         {"pooled " + l.engine, "pooled " + l.engine + " magnitude=" + l.magnitude, "pooled " + l.method,
          "pooled " + l.object + " mu=" + l.mu, std::string("pooled all rows")})
      out.pools[pool].Add(s.tally);
    for (const std::string& pool : {"pooled " + l.engine + " magnitude=" + l.magnitude, std::string("pooled all rows")})
      out.direction_pools[pool].push_back(out.scored.size());
    out.scored.push_back(s);
  }
  r.rows = out.scored.size();
  return out;
}

// Every paired test, two-sided (a change either way fails, named by the
// side it went), Bonferroni over all of them: each row and pool with each
// measure it has pairs of, and each direction's held outcome in the
// direction pools. Returns the rows that moved.
std::set<const GateRow*> TestPairs(const Pairing& pairing, double alpha, GateResult& r) {
  size_t directions = 0;
  for (const auto& [name, members] : pairing.direction_pools)
    directions = std::max(directions, pairing.pools.at(name).direction_worse.size());
  r.tests = pairing.direction_pools.size() * directions;
  const auto count_tests = [&](const Tally& t) {
    for (int m = 0; m < kMeasures; ++m) r.tests += t.pairs[m] > 0 ? 1 : 0;
  };
  for (const Scored& s : pairing.scored) count_tests(s.tally);
  for (const auto& [name, t] : pairing.pools) count_tests(t);
  const double alpha_test = r.tests ? alpha / static_cast<double>(r.tests) : alpha;
  std::set<const GateRow*> moved_rows;
  // A row alone rarely reaches alpha_test; the rows that moved at alpha
  // itself are listed as well, to show where a pooled move comes from.
  const auto test = [&](const std::string& name, const Tally& t, const GateRow* row) {
    for (int m = 0; m < kMeasures; ++m) {
      if (t.pairs[m] == 0) continue;
      const double p = SignTestPValue(t.worse[m], t.lenient[m]);
      if (p >= (row ? alpha : alpha_test)) continue;
      GateMove move{name,
                    kMeasureNames[m],
                    MeasureValue(t, m, true),
                    MeasureValue(t, m, false),
                    Printf("%lld of %lld pairs worse, %lld better (%s)", t.worse[m], t.pairs[m], t.lenient[m],
                           m == kHeld ? "exact McNemar" : "exact sign test"),
                    p,
                    t.worse[m] > t.lenient[m] ? "worse" : "lenient"};
      (p < alpha_test ? r.moves : r.row_moves).push_back(move);
      if (row) moved_rows.insert(row);
    }
  };
  for (const Scored& s : pairing.scored) {
    if (s.unpaired > 0) {
      r.moves.push_back({RowName(s.base->labels), "pairing", std::to_string(s.base->trials.size()) + " trials",
                         std::to_string(s.now->trials.size()) + " trials",
                         std::to_string(s.unpaired) +
                             " trials do not pair (seed, contacts, status or directions "
                             "changed), e.g. " +
                             s.unpaired_example,
                         0.0, "changed"});
      moved_rows.insert(s.now);
    }
    test(RowName(s.base->labels), s.tally, s.now);
  }
  for (const auto& [name, t] : pairing.pools) test(name, t, nullptr);
  // Each direction's held outcome, pair by pair (exact McNemar, two-sided):
  // a change that moves which directions hold, even one that keeps their
  // number, names the direction.
  const std::vector<Eigen::Vector3d> directions_run =
      directions > 0 ? sim::DisturbanceDirections(static_cast<int>(directions)) : std::vector<Eigen::Vector3d>{};
  for (const auto& [name, members] : pairing.direction_pools) {
    const Tally& t = pairing.pools.at(name);
    for (size_t d = 0; d < t.direction_worse.size(); ++d) {
      const double p = SignTestPValue(t.direction_worse[d], t.direction_lenient[d]);
      if (p >= alpha_test) continue;
      const Eigen::Vector3d& v = directions_run[d];
      r.moves.push_back(
          {name + ", direction " + std::to_string(d + 1) + Printf(" (%.3g, %.3g, %.3g)", v.x(), v.y(), v.z()),
           "held_by_direction", Printf("%lld/%lld held", t.direction_base_held[d], t.direction_pairs),
           Printf("%lld/%lld held", t.direction_now_held[d], t.direction_pairs),
           Printf("%lld of %lld pairs worse, %lld better (exact McNemar)", t.direction_worse[d], t.direction_pairs,
                  t.direction_lenient[d]),
           p, t.direction_worse[d] > t.direction_lenient[d] ? "worse" : "lenient"});
      for (const size_t i : members) {
        const Tally& row = pairing.scored[i].tally;
        if (d < row.direction_worse.size() && row.direction_worse[d] + row.direction_lenient[d] > 0)
          moved_rows.insert(pairing.scored[i].now);
      }
    }
  }
  long long without_directions = 0;
  for (const Scored& s : pairing.scored) without_directions += s.tally.pairs[kHeld] - s.tally.direction_pairs;
  if (without_directions > 0)
    r.notes.push_back(std::to_string(without_directions) +
                      " pairs without each direction's outcome on a side (held_by_direction, a folder or "
                      "baseline written before it): compared on the other measures only");
  return moved_rows;
}

// The plans against the baseline's, and (with the spec) the soundness of
// every gated grasp's certified arcs by the reference force-closure test.
void CheckPlans(const GateBaseline& baseline, const json& plans, const json& meta, const std::vector<GateRow>& now,
                const std::set<std::string>& skipped, const ExperimentSpec* spec, const std::string& plan_path,
                GateResult& r) {
  ReadJsonFields(plan_path, [&] {
    ComparePlans(json::parse(baseline.plans_text), plans, meta, now, skipped, r);
    if (!spec) {
      r.notes.push_back("certified arcs not re-checked: the spec is needed (trigrasp experiment SPEC --check)");
      return;
    }
    for (const GatedGrasp& g : GatedGrasps(plans)) {
      const auto o = std::find_if(spec->objects.begin(), spec->objects.end(),
                                  [&](const SpecObject& so) { return so.name == g.object; });
      if (o == spec->objects.end()) continue;
      const int bad = ArcCounterexamples(o->object, ParseNumber("mu", g.mu), g);
      ++r.grasps_rechecked;
      if (bad > 0) {
        r.moves.push_back({"plan " + g.object + " mu=" + g.mu + " " + g.planner + " rank " + std::to_string(g.rank),
                           "arcs", "force closure on the certified arcs",
                           std::to_string(bad) + " of " + std::to_string(kArcChecks) + " random triples are not",
                           "unsound plan (reference force-closure test)", 0.0, "worse"});
      }
    }
  });
}

// How much one trial changed: its pairing or status first, then a flipped
// verdict, the directions that flipped or whose breaking magnitude moved,
// then the relative change of displacement and rotation.
double ChangeScore(const GateTrial& b, const GateTrial& n) {
  double score = b.status != n.status || b.seed != n.seed ? 1e12 : 0.0;
  if (b.status != "ok" || n.status != "ok") return score;
  int breaking_moved = 0;
  if (b.breaking_by_direction.size() == n.breaking_by_direction.size()) {
    for (size_t d = 0; d < b.breaking_by_direction.size(); ++d)
      breaking_moved += Differ(b.breaking_by_direction[d], n.breaking_by_direction[d]) ? 1 : 0;
  }
  return score + (b.held != n.held ? 1e9 : 0.0) +
         std::max(std::abs(b.held_directions - n.held_directions), Tally::DirectionsFlipped(b, n)) * 1e6 +
         breaking_moved * 1e3 +
         std::abs(n.max_displacement - b.max_displacement) / (std::abs(b.max_displacement) + 1e-9) +
         std::abs(n.max_rotation_deg - b.max_rotation_deg) / (std::abs(b.max_rotation_deg) + 1e-9);
}

// The replay line of the most changed trial of a row that moved, with what
// the spec sets that simulate does not.
std::string MostChangedReplay(const Pairing& pairing, const std::set<const GateRow*>& moved_rows,
                              const ExperimentSpec* spec) {
  std::string replay;
  double best = -1.0;
  for (const Scored& s : pairing.scored) {
    if (!moved_rows.count(s.now)) continue;
    for (size_t t = 0; t < std::min(s.base->trials.size(), s.now->trials.size()); ++t) {
      const GateTrial &b = s.base->trials[t], &n = s.now->trials[t];
      if (n.status != "ok" && n.status != "rejected") continue;
      const double score = ChangeScore(b, n);
      if (score <= best) continue;
      best = score;
      replay = ReplayLine(s.now->labels, n, spec) + "\n  (" + RowName(s.now->labels) + ", trial " +
               std::to_string(t + 1) + ": baseline " + TrialSummary(b) + "; now " + TrialSummary(n) + ")";
    }
  }
  if (replay.empty() || !spec) return replay;
  std::vector<std::string> differ;
  const sim::ProtocolParams defaults;
  ForEachProtocolField(spec->protocol, [&](const char* name, const auto& v) {
    ForEachProtocolField(defaults, [&](const char* dname, const auto& dv) {
      if (std::string(name) == dname && std::string(name) != "magnitude" && std::string(name) != "directions" &&
          static_cast<double>(v) != static_cast<double>(dv))
        differ.push_back(name);
    });
  });
  if (!differ.empty())
    replay += "\n  (simulate runs the default protocol; the spec differs in " + Join(differ, 16) + ")";
  return replay;
}

}  // namespace

GateResult RunGate(const GateBaseline& baseline, const std::string& dir, const ExperimentSpec* spec) {
  GateResult r;
  r.alpha = baseline.alpha;
  const fs::path meta_path = fs::path(dir) / "experiment.json", plan_path = fs::path(dir) / "planning.json";
  const json meta = ParseJsonText(ReadFileText(meta_path.string(), "read"), meta_path.string());
  const json plans = ParseJsonText(ReadFileText(plan_path.string(), "read"), plan_path.string());
  const std::set<std::string> skipped = SkippedObjects(baseline, meta, meta_path.string(), spec, r);
  const std::vector<GateRow> now = ReadGateRows(dir);
  const Pairing pairing = PairRows(baseline, now, skipped, r);
  std::set<const GateRow*> moved_rows = TestPairs(pairing, baseline.alpha, r);
  CheckPlans(baseline, plans, meta, now, skipped, spec, plan_path.string(), r);
  if (r.moves.empty()) {
    moved_rows.clear();  // a row's move at alpha alone is within the family's noise
    r.row_moves.clear();
  }
  r.replay = MostChangedReplay(pairing, moved_rows, spec);
  return r;
}

std::string GateMarkdown(const GateResult& r, const std::string& baseline_source) {
  std::ostringstream md;
  md << "# Regression gate\n\n"
     << (r.moves.empty() ? "PASSED" : "FAILED") << " against " << baseline_source << ": " << r.rows << " rows, "
     << r.trials << " trials paired, " << r.tests << " two-sided paired tests (rows and pools) at "
     << Significant(r.alpha, 3) << " / " << r.tests << " each (Bonferroni: family-wise alpha "
     << Significant(r.alpha, 3) << "), " << r.grasps_rechecked << " gated grasps' certified arcs re-checked; "
     << r.moves.size() << " rows or measures moved.\n";
  // The moves, then the rows behind them (p-values of exact checks: none).
  const auto table = [&](const std::vector<GateMove>& moves) {
    TextTable t;
    t.header = {"row", "measure", "baseline", "now", "effect", "p", "direction"};
    t.align = "lllllrl";
    for (const GateMove& m : moves) {
      t.rows.push_back({m.row, m.measure, m.baseline, m.now, m.effect,
                        m.p > 0 ? Printf("%.2g", m.p) : std::string("exact check"), m.direction});
    }
    return MarkdownTable(t);
  };
  if (!r.moves.empty()) md << "\n" << table(r.moves);
  if (!r.row_moves.empty()) {
    md << "Rows that moved at alpha itself (not adjusted; where the moves above come from):\n\n" << table(r.row_moves);
  }
  const auto lenient = [](const GateMove& m) { return m.direction == "lenient"; };
  if (std::any_of(r.moves.begin(), r.moves.end(), lenient)) {
    md << "\nLenient: grasps hold more, or move less, than in the baseline - what fewer or weaker disturbances, a "
          "shorter hold or a softer held threshold would do. A gate fails on it as on a regression.\n";
  }
  for (const std::string& n : r.notes) md << "\nNote: " << n << "\n";
  if (!r.replay.empty()) md << "\nReplay of the most changed trial:\n\n    " << r.replay << "\n";
  return md.str();
}

FolderCheck CheckFolder(const std::string& dir, const std::string& baseline, const ExperimentSpec* spec) {
  const GateBaseline base = ReadGateBaseline(baseline);
  if (spec) RequireBaselineFits(base, *spec);
  FolderCheck check;
  check.result = RunGate(base, dir, spec);
  check.rows = check.result.rows;
  for (const GateMove& m : check.result.moves) {
    check.failures.push_back(m.row + ": " + m.measure + " moved (" + m.direction + "): baseline " + m.baseline +
                             ", now " + m.now + "; " + m.effect +
                             (m.p > 0 ? Printf(", p = %.2g", m.p) : std::string()));
  }
  check.summary = GateMarkdown(check.result, baseline);
  const fs::path gate = fs::path(dir) / "gate.md";
  if (check.failures.empty()) {
    std::error_code ec;
    fs::remove(gate, ec);
  } else {
    WriteFileAtomic(gate.string(), check.summary);
  }
  return check;
}

}  // namespace trigrasp::experiment
