#include "trigrasp/planner_report/partition_quality_report.hpp"

#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/silhouette/silhouette.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/parallel.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace trigrasp {
namespace {

std::string Percent(std::int64_t part, std::int64_t whole) {
  return whole > 0 ? Fixed(100.0 * static_cast<double>(part) / static_cast<double>(whole), 2) + " %" : "n/a";
}

double Rounded(double v, double scale) { return std::round(v * scale) / scale; }

}  // namespace

void RunQualityStudy(QualityStudy& study, const StudyControl& control) {
  CheckThreads(study.threads);
  study.threads = ResolveThreads(study.threads);
  study.rows.clear();
  study.total = static_cast<long long>(study.inputs.size() * study.mus.size());
  double work_total = 0.0;
  for (const QualityInput& in : study.inputs) {
    work_total += static_cast<double>(study.mus.size()) * std::pow(in.object.size(), 3.0);
  }
  double work_done = 0.0;
  auto stopped = [&] { return control.stop != nullptr && control.stop->load(); };
  for (size_t x = 0; x < study.inputs.size() && !stopped(); ++x) {
    const Object& object = study.inputs[x].object;
    const int reflex = CountReflexVertices(object.points);
    for (double mu : study.mus) {
      if (stopped()) break;
      if (control.progress)
        control.progress(static_cast<long long>(study.rows.size()), study.total, work_done, work_total);
      QualityMeasurement row{x, mu, reflex, MeasurePartitionQuality(object, mu, study.threads), {}};
      work_done += std::pow(object.size(), 3.0);
      row.wrong = row.quality.wrong;
      for (const auto& v : row.quality.wrong_cell) {
        if (v.c == 0) row.wrong.push_back(v);
      }
      std::sort(row.wrong.begin(), row.wrong.end(),
                [](const PairVerdict& a, const PairVerdict& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
      study.rows.push_back(std::move(row));
      if (control.log) control.log(QualityRowLine(study, study.rows.back()));
    }
  }
}

std::string QualityRowLine(const QualityStudy& study, const QualityMeasurement& row) {
  const PartitionQuality& q = row.quality;
  std::ostringstream line;
  line << study.inputs[row.input].label << " mu=" << row.mu << ": soundness " << Percent(q.marked_sound, q.marked)
       << ", completeness " << Percent(q.marked_sound, q.admitting) << ", " << row.wrong.size() << " wrong pairs";
  return line.str();
}

std::vector<QualityInput> QualityObjectInputs(const std::string& dir) {
  std::vector<QualityInput> inputs;
  for (const std::filesystem::path p : FilesWithExtension(dir, ".csv")) {
    inputs.push_back({p.stem().string(), "scenarios/objects/" + p.filename().string(), ReadObjectCsv(p.string())});
  }
  return inputs;
}

void ReadQualityInputs(QualityStudy& study) {
  CheckThreads(study.threads);  // before any file is read
  study.mus.clear();
  for (const auto& t : study.mu_texts) study.mus.push_back(ParsePositiveNumber("--mu", t));
  study.inputs = QualityObjectInputs(study.objects_dir);
  if (study.silhouettes_dir.empty()) return;
  SilhouetteOptions options;
  options.points = study.silhouette_points;
  options.allow_border = true;  // the MPEG-7 silhouettes are tight crops, some touching the border
  for (const std::filesystem::path p : FilesWithExtension(study.silhouettes_dir, ".png")) {
    ImportedSilhouette imported = ImportSilhouetteTrace(p.string(), options);
    study.inputs.push_back({p.stem().string(),
                            "mpeg7/" + p.filename().string() + " (import-silhouette --points " +
                                std::to_string(options.points) +
                                (imported.trace.border_contact > 0 ? " --allow-border" : "") + ")",
                            std::move(imported.object)});
  }
}

std::vector<std::pair<std::string, std::string>> QualityFiles::InFolder(const std::string& dir) const {
  const std::filesystem::path out(dir);
  return {{(out / "quality.md").string(), md},
          {(out / "quality.json").string(), json},
          {(out / "wrong_pairs.csv").string(), csv}};
}

std::string InterruptedQualityNote(const QualityStudy& study, const std::string& out_dir) {
  return std::to_string(study.rows.size()) + " of " + std::to_string(study.total) +
         " object and mu pairs measured, written to " + (std::filesystem::path(out_dir) / "quality.md").string() +
         " (marked partial), quality.json and wrong_pairs.csv";
}

QualityFiles RenderQualityStudy(const QualityStudy& study) {
  nlohmann::ordered_json json;
  json["command"] = "trigrasp quality";
  json["threads"] = study.threads;
  json["randomness"] = "none: every number is a deterministic function of the objects and mu";
  json["definitions"] = {
      {"soundness", "share of pairs with C >= 1 (ComputeDenseC) for which some third sample gives force closure"},
      {"completeness", "share of pairs admitting a force-closure third sample that have C >= 1"},
      {"cell_soundness", "as soundness, with each pair given the C of its T_pn cell (Partition::cells)"},
      {"cell_mismatch", "pairs whose own C differs from the C of their cell"}};
  json["rows"] = nlohmann::ordered_json::array();

  std::string command = "trigrasp quality --mu";
  for (const auto& t : study.mu_texts) command += " " + t;
  if (!study.silhouettes_dir.empty()) {
    command += " --silhouettes " + study.silhouettes_dir + " --points " + std::to_string(study.silhouette_points);
  }
  json["command_line"] = command;
  std::ostringstream md, csv, wrong_md;
  md << "# Partial force-closure representation T_pn against brute force\n\n"
     << "Generated by `" << command << "` (cli/cmd_quality.cpp), run from the top of the\n"
     << "checkout. For each object and friction coefficient:\n"
     << "brute force (ComputeFcSpace, every sample triple with the exact test) against the index C of\n"
     << "every pair (ComputeDenseC) and against the C of the pair's T_pn cell (Partition::cells, the C of\n"
     << "the cell's middle pair). Pairs are unordered pairs of distinct samples.\n\n"
     << "- **soundness**: of the pairs with C >= 1, the share for which some third sample gives force closure.\n"
     << "- **completeness**: of the pairs for which some third sample gives force closure, the share with C >= 1.\n"
     << "- **cell sound.**: soundness when each pair takes its cell's C; **C != cell C**: pairs whose own C\n"
     << "  differs from their cell's.\n"
     << "- Every pair marked C >= 1 (own or cell) that admits no third contact is listed in `wrong_pairs.csv`\n"
     << "  (1-based i < j) and below.\n\n";
  TextTable table;
  table.header = {"object",      "N",         "reflex vertices", "mu",          "pairs",       "admitting",
                  "C >= 1",      "soundness", "completeness",    "cell C >= 1", "cell sound.", "cell compl.",
                  "C != cell C", "cells",     "brute force ms",  "T_pn ms",     "dense C ms"};
  table.align = "-rrrrrrrrrrrrrrrr";
  table.rule = TextTable::Rule::kCompact;
  csv << "object,mu,i,j,c,cell_c\n";
  for (const QualityMeasurement& r : study.rows) {
    const QualityInput& in = study.inputs[r.input];
    const PartitionQuality& q = r.quality;
    const double mu = r.mu;
    std::ostringstream mu_text;  // as an ostream writes a double, the quality files' spelling of mu
    mu_text << mu;
    table.rows.push_back({in.label, std::to_string(q.n), std::to_string(r.reflex_vertices), mu_text.str(),
                          std::to_string(q.pairs), std::to_string(q.admitting), std::to_string(q.marked),
                          Percent(q.marked_sound, q.marked), Percent(q.marked_sound, q.admitting),
                          std::to_string(q.cell_marked), Percent(q.cell_marked_sound, q.cell_marked),
                          Percent(q.cell_marked_sound, q.admitting), std::to_string(q.cell_mismatch),
                          std::to_string(q.cells), Fixed(q.brute_seconds * 1e3, 1), Fixed(q.partition_seconds * 1e3, 3),
                          Fixed(q.dense_seconds * 1e3, 1)});

    nlohmann::ordered_json wrong_json = nlohmann::ordered_json::array();
    for (const auto& v : r.wrong) {
      csv << in.label << "," << mu << "," << v.i + 1 << "," << v.j + 1 << "," << v.c << "," << v.cell_c << "\n";
      wrong_json.push_back({v.i + 1, v.j + 1, v.c, v.cell_c});
    }
    if (!r.wrong.empty()) {
      wrong_md << "- **" << in.label << ", mu = " << mu << "**: " << q.wrong.size() << " pairs with C >= 1 and "
               << q.wrong_cell.size() << " pairs in a C >= 1 cell admit no third contact. (i, j, C, cell C): ";
      constexpr size_t kShown = 60;
      for (size_t k = 0; k < r.wrong.size() && k < kShown; ++k) {
        wrong_md << (k ? ", " : "") << "(" << r.wrong[k].i + 1 << ", " << r.wrong[k].j + 1 << ", " << r.wrong[k].c
                 << ", " << r.wrong[k].cell_c << ")";
      }
      if (r.wrong.size() > kShown) wrong_md << ", ... " << r.wrong.size() - kShown << " more in wrong_pairs.csv";
      wrong_md << "\n";
    }

    nlohmann::ordered_json row;
    row["object"] = in.label;
    row["source"] = in.source;
    row["points"] = q.n;
    row["reflex_vertices"] = r.reflex_vertices;
    row["mu"] = mu;
    row["pairs"] = q.pairs;
    row["admitting"] = q.admitting;
    row["marked"] = q.marked;
    row["marked_sound"] = q.marked_sound;
    row["soundness"] = q.soundness;
    row["completeness"] = q.completeness;
    row["cell_marked"] = q.cell_marked;
    row["cell_marked_sound"] = q.cell_marked_sound;
    row["cell_mismatch"] = q.cell_mismatch;
    row["cells"] = q.cells;
    row["runs"] = q.runs;
    row["wrong_pairs"] = wrong_json;
    row["brute_force_seconds"] = Rounded(q.brute_seconds, 1e6);
    row["partition_seconds"] = Rounded(q.partition_seconds, 1e9);
    row["dense_c_seconds"] = Rounded(q.dense_seconds, 1e6);
    json["rows"].push_back(row);
  }
  json["interrupted"] = study.interrupted();
  md << MarkdownTable(table);
  if (study.interrupted()) {
    md << "**Interrupted: partial.** " << study.rows.size() << " of " << study.total
       << " object and mu pairs measured.\n\n";
  }
  md << "## Wrongly marked pairs\n\n" << (wrong_md.str().empty() ? "None.\n" : wrong_md.str());
  md << "\n## Objects\n\n";
  for (const QualityInput& in : study.inputs) md << "- " << in.label << ": " << in.source << "\n";
  return QualityFiles{md.str(), json.dump(2) + "\n", csv.str()};
}

}  // namespace trigrasp
