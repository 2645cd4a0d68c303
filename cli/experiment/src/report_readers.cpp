#include "json_text.hpp"
#include "report_parts.hpp"
#include "trials_csv.hpp"

#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

// The readers of an experiment folder's files for its report: trials.csv
// (through the one trials.csv schema), experiment.json and timing.json.
namespace trigrasp::experiment {

namespace {

// Adds one ok / no_grasp / rejected trial to its cell's row.
void CountTrial(const CsvColumns& columns, const std::vector<std::string>& f, SummaryRow& r, const std::string& where) {
  ++r.trials;
  const std::string& status = columns.At(f, "status", where);
  if (status == "ok") {
    const std::string& fc_text = columns.At(f, "analytic_fc", where);
    const std::string& held_text = columns.At(f, "held", where);
    if ((fc_text != "0" && fc_text != "1") || (held_text != "0" && held_text != "1"))
      throw InputError(where + ": analytic_fc and held must be 0 or 1");
    ++r.valid;
    const bool fc = fc_text == "1", held = held_text == "1";
    r.held += held;
    r.analytic_fc += fc;
    r.agree += (fc == held);
  } else if (status == "no_grasp") {
    ++r.no_grasp;
  } else if (status == "rejected") {
    ++r.rejected;
  } else {
    throw InputError(where + ": unknown status '" + status + "'");
  }
}

}  // namespace

std::vector<SummaryRow> SummarizeTrials(const std::string& text, const std::string& source) {
  std::vector<SummaryRow> rows;
  std::map<std::string, size_t> index;
  report_parts::ForEachTrialRow(
      text, source, [](const CsvColumns&) { return true; },
      [&](const CsvColumns& columns, const std::vector<std::string>& f, const std::string& where) {
        SummaryRow key;
        key.object = columns.At(f, "object", where);
        key.mu = columns.At(f, "mu", where);
        key.method = columns.At(f, "method", where);
        key.position_error = columns.At(f, "position_error", where);
        key.magnitude = columns.At(f, "magnitude", where);
        key.engine = columns.At(f, "engine", where);
        key.friction_error = columns.At(f, "friction_error", where);
        auto it = index.find(report_parts::CellKey(key));
        if (it == index.end()) {
          it = index.emplace(report_parts::CellKey(key), rows.size()).first;
          rows.push_back(key);
        }
        CountTrial(columns, f, rows[it->second], where);
      });
  for (SummaryRow& r : rows) {
    r.rate = r.valid ? static_cast<double>(r.held) / static_cast<double>(r.valid) : 0.0;
    const auto ci = sim::WilsonInterval(r.held, r.valid);
    r.ci_low = ci.first;
    r.ci_high = ci.second;
  }
  return rows;
}

namespace report_parts {

bool ForEachTrialRow(
    const std::string& text, const std::string& source, const std::function<bool(const CsvColumns&)>& header,
    const std::function<void(const CsvColumns&, const std::vector<std::string>&, const std::string&)>& row) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::optional<CsvColumns> columns;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_no);
    if (!columns) {
      columns.emplace(line);
      columns->RequireTrialColumns(where);
      if (!header(*columns)) return false;
      continue;
    }
    const auto f = Split(line, ',');
    if (f.size() != columns->size()) {
      throw InputError(where + ": expected " + std::to_string(columns->size()) + " fields, got " +
                       std::to_string(f.size()));
    }
    row(*columns, f, where);
  }
  if (!columns) throw InputError(source + ": no trials header");
  return true;
}

std::string CellKey(const CellLabels& r) {
  return r.object + "|" + r.mu + "|" + r.method + "|" + r.position_error + "|" + r.friction_error + "|" + r.magnitude +
         "|" + r.engine;
}

double Num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

namespace {

// A cell label that becomes part of a plot's file name
// (plots/rate_vs_error_OBJECT_muMU_ENGINE.svg).
std::string FileLabel(const json& cell, const char* key) {
  return FileNamePart(cell.at(key).get<std::string>(), std::string("cell ") + key);
}

}  // namespace

MetaView ReadMeta(const json& meta, const std::string& source) {
  return ReadJsonFields(source, [&] {
    MetaView v;
    for (const auto& c : meta.at("cells")) {
      MetaView::CellEntry e;
      e.key.object = FileLabel(c, "object");
      e.key.mu = FileLabel(c, "mu");
      e.key.method = c.at("method").get<std::string>();
      e.key.position_error = c.at("position_error").get<std::string>();
      e.key.magnitude = c.at("magnitude").get<std::string>();
      e.key.engine = FileLabel(c, "engine");
      if (c.contains("friction_error")) e.key.friction_error = FileLabel(c, "friction_error");
      e.id = c.at("id").get<std::string>();
      v.cells.push_back(std::move(e));
    }
    for (const char* k : {"format", "experiment", "spec_file", "seed", "trials_per_cell", "seeds", "position_error",
                          "backend", "objects", "matrix", "engines", "protocol", "planner"}) {
      if (meta.contains(k)) v.summary[k] = meta[k];
    }
    for (const auto& o : meta.at("objects")) {
      MetaView::PaperObject po;
      po.name = o.at("name").get<std::string>();
      po.label = o.contains("paper") ? o.at("paper").get<std::string>() : "paper";
      // Folders written before paper_same_object said so in the label only.
      po.same = o.contains("paper_same_object") ? o.at("paper_same_object").get<bool>()
                                                : po.label.find("different object") == std::string::npos;
      for (const auto& g : o.at("published")) {
        po.published.push_back({g.at("cell_i").get<std::string>(), g.at("cell_j").get<std::string>(),
                                g.at("I").get<std::string>(), g.at("J").get<std::string>(),
                                g.at("K").get<std::string>(), std::to_string(JsonInt(g.at("shortest"), "shortest"))});
      }
      v.objects.push_back(std::move(po));
    }
    v.planner = meta.contains("planner") ? meta.at("planner").value("method", "") : "";
    if (meta.contains("planner") && meta.at("planner").contains("planners")) {
      for (const auto& p : meta.at("planner").at("planners")) v.planners.push_back(p.get<std::string>());
    }
    // Each arm's planner ("" for best_quality and random_fc); folders
    // written before arms named planners: regions and centres use [planner] method.
    if (meta.at("matrix").contains("arms")) {
      for (const auto& a : meta.at("matrix").at("arms")) {
        v.arm_planner[a.at("name").get<std::string>()] =
            a.contains("planner") ? a.at("planner").get<std::string>() : "";
      }
    } else {
      for (const auto& m : meta.at("matrix").at("methods")) {
        const std::string name = m.get<std::string>();
        v.arm_planner[name] = name == "regions" || name == "centres" ? v.planner : "";
      }
    }
    // get<std::uint64_t>() of a float or a negative number would be undefined behaviour.
    const json& seed = meta.at("seed");
    if (!seed.is_number_unsigned()) throw JsonFieldError("seed must be an integer >= 0, got " + seed.dump());
    v.seed = seed.get<std::uint64_t>();
    v.trials_per_cell = JsonInt(meta.at("trials_per_cell"), "trials_per_cell");
    for (const auto& e : meta.at("engines")) {
      v.versions +=
          (v.versions.empty() ? "" : ", ") + e.at("name").get<std::string>() + " " + e.at("version").get<std::string>();
    }
    v.plot_magnitude = meta.at("report").at("plot_magnitude").get<double>();
    v.plot_error = meta.at("report").at("plot_error").get<double>();
    for (const auto& e : meta.at("matrix").at("position_error")) v.errors.push_back(Printf("%.6g", e.get<double>()));
    // Folders written before the friction axis, and specs without it, simulated the planned mu.
    v.friction_axis = meta.at("matrix").contains("friction_error");
    v.frictions = {"0"};
    if (v.friction_axis) {
      v.frictions.clear();
      for (const auto& e : meta.at("matrix").at("friction_error"))
        v.frictions.push_back(Printf("%.6g", e.get<double>()));
    }
    for (const auto& m : meta.at("matrix").at("mu")) v.mus.push_back(Printf("%.6g", m.get<double>()));
    for (const auto& e : meta.at("matrix").at("engines")) v.engine_names.push_back(e.get<std::string>());
    const json protocol = meta.contains("protocol") ? meta.at("protocol") : json::object();
    for (const auto& [k, x] : protocol.items()) {
      if (k == "units") continue;
      v.protocol_text += (v.protocol_text.empty() ? "" : ", ") + k + " " +
                         (x.is_number_float() ? Printf("%.6g", x.get<double>()) : x.dump());
    }
    for (const auto& m : meta.at("matrix").at("magnitude")) v.magnitudes.push_back(Printf("%.6g", m.get<double>()));
    for (const auto& m : meta.at("matrix").at("methods")) v.methods.push_back(m.get<std::string>());
    return v;
  });
}

std::map<std::string, double> ReadPlanningTimes(const std::string& text, const std::string& source,
                                                const std::string& planner) {
  std::map<std::string, double> seconds;
  if (text.empty()) return seconds;
  const json timing = ParseJsonText(text, source);
  ReadJsonFields(source, [&] {
    for (const auto& t : timing.at("planning")) {
      const std::string p = t.contains("planner") ? t.at("planner").get<std::string>() : planner;
      seconds[t.at("object").get<std::string>() + "|" + t.at("mu").get<std::string>() + "|" + p] =
          t.at("seconds").get<double>();
    }
  });
  return seconds;
}

}  // namespace report_parts
}  // namespace trigrasp::experiment
