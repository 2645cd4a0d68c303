#include "cell_file.hpp"
#include "json_text.hpp"

#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::experiment {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

std::string JoinIds(const std::vector<std::string>& ids, size_t limit = 8) {
  std::string out;
  for (size_t i = 0; i < ids.size() && i < limit; ++i) out += (i ? ", " : "") + ids[i];
  if (ids.size() > limit) out += " and " + std::to_string(ids.size() - limit) + " more";
  return out;
}

std::string ShardText(const Shard& s) { return std::to_string(s.k) + "/" + std::to_string(s.n); }

// experiment.json and planning.json, the same in every folder (else
// InputError): the text of the first folder's.
std::pair<std::string, std::string> ReadSameSpec(const std::vector<std::string>& dirs) {
  std::string meta_text, plan_text;
  for (const auto& d : dirs) {
    const fs::path m = fs::path(d) / "experiment.json";
    std::error_code ec;
    if (!fs::is_regular_file(m, ec)) throw InputError(d + ": not an experiment output (no experiment.json)");
    const std::string mt = ReadFileText(m.string());
    const std::string pt = ReadFileText((fs::path(d) / "planning.json").string());
    if (meta_text.empty()) {
      meta_text = mt;
      plan_text = pt;
    } else if (mt != meta_text || pt != plan_text) {
      throw InputError(d + ": experiment.json or planning.json differs from " + dirs.front() +
                       " (a different spec, seed or engine build)");
    }
  }
  return {meta_text, plan_text};
}

// A cell as experiment.json lists it: its id and its fingerprint line.
struct MetaCell {
  std::string id, fingerprint;
};

// The trials per cell and the cells experiment.json lists.
std::pair<int, std::vector<MetaCell>> ReadMetaCells(const std::string& meta_text, const std::string& meta_source) {
  const json meta = ParseJsonText(meta_text, meta_source);
  int trials = 0;
  std::vector<MetaCell> meta_cells;
  ReadJsonFields(meta_source, [&] {
    trials = JsonInt(meta.at("trials_per_cell"), "trials_per_cell");
    if (trials < 1) throw JsonFieldError("trials_per_cell must be at least 1, got " + std::to_string(trials));
    for (const auto& c : meta.at("cells")) {
      meta_cells.push_back({FileNamePart(c.at("id").get<std::string>(), "cell id"),
                            "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n"});
    }
  });
  return {trials, std::move(meta_cells)};
}

// The split the folders were written as, from their markers: its number of
// shards and the folder of each shard given.
struct ShardSplit {
  int n = 1;
  std::map<int, std::string> given;  // shard k -> folder
};

// The split of @p dirs; its inconsistencies (different splits, a shard
// given twice) are added to @p problems.
ShardSplit ReadSplit(const std::vector<std::string>& dirs, std::vector<std::string>& problems) {
  std::vector<Shard> shards;
  shards.reserve(dirs.size());
  for (const auto& d : dirs) shards.push_back(ReadShardMarker(d));
  ShardSplit split;
  split.n = shards.front().n;
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (shards[i].n != split.n) {
      problems.push_back(dirs[i] + " is shard " + ShardText(shards[i]) + " but " + dirs.front() + " is shard " +
                         ShardText(shards.front()) + " (different splits)");
    } else if (split.n > 1 && !split.given.emplace(shards[i].k, dirs[i]).second) {
      problems.push_back("shard " + ShardText(shards[i]) + " given twice (" + split.given[shards[i].k] + ", " +
                         dirs[i] + ")");
    }
  }
  return split;
}

// What the folders hold of each cell: the text of its file and its rows
// (empty when no folder holds it), from the first folder that holds it.
struct FoundCells {
  std::vector<std::string> texts, rows;
  std::vector<std::string> problems;  // make the set inconsistent, whatever --partial says
  std::vector<std::string> gaps;      // make it incomplete: refused unless --partial
};

// Every cell, verified, from the first folder that holds it; the cells no
// folder holds go to result.missing, the damaged ones to result.warnings
// (with @p partial) or to the problems.
FoundCells FindCells(const std::vector<std::string>& dirs, const std::vector<MetaCell>& meta_cells, int trials,
                     const ShardSplit& split, bool partial, std::vector<std::string> problems, MergeResult& result) {
  const int ncells = static_cast<int>(meta_cells.size());
  FoundCells found;
  found.problems = std::move(problems);
  found.texts.resize(static_cast<size_t>(ncells));
  found.rows.resize(static_cast<size_t>(ncells));
  std::map<int, std::vector<std::string>> missing_by_shard;  // only for shards that were given
  std::map<std::string, std::vector<std::string>> stale;     // folder -> cells with another fingerprint
  for (int ci = 0; ci < ncells; ++ci) {
    const std::string& id = meta_cells[static_cast<size_t>(ci)].id;
    std::string found_in;
    for (const auto& d : dirs) {
      const fs::path p = fs::path(d) / "cells" / (id + ".csv");
      CellCheck check = CheckCellFile(p.string(), meta_cells[static_cast<size_t>(ci)].fingerprint, trials);
      std::string text;
      if (check.status == CellCheck::Status::kGood) {
        // Its checksum holds; its rows must also be rows the report can read.
        text = ReadFileText(p.string());
        try {
          SummarizeTrials(text, p.string());
        } catch (const InputError& e) {
          check.status = CellCheck::Status::kDamaged;
          check.problem = std::string("has a malformed row: ") + e.what();
        }
      }
      if (check.status == CellCheck::Status::kDamaged) {
        const std::string w = "cell file " + p.string() + " " + check.problem;
        (partial ? result.warnings : found.problems).push_back(w);
      } else if (check.status == CellCheck::Status::kOtherSpec) {
        stale[d].push_back(id);
      } else if (check.status == CellCheck::Status::kGood) {
        if (found_in.empty()) {
          found_in = d;
          found.texts[static_cast<size_t>(ci)] = text;
          found.rows[static_cast<size_t>(ci)] = check.rows;
        } else if (text != found.texts[static_cast<size_t>(ci)]) {
          found.problems.push_back("cell " + id + " differs between " + found_in + " and " + d);
        }
      }
    }
    if (found_in.empty()) {
      result.missing.push_back(id);
      missing_by_shard[split.n > 1 ? ci % split.n + 1 : 1].push_back(id);
    }
  }
  for (const auto& [k, ids] : missing_by_shard) {
    const std::string shard = "shard " + std::to_string(k) + "/" + std::to_string(split.n);
    const std::string cells_text = std::to_string(ids.size()) + " cells: " + JoinIds(ids);
    if (split.n == 1) {
      found.gaps.push_back("the folders lack " + cells_text);
    } else if (split.given.count(k)) {
      found.gaps.push_back(shard + " (" + split.given.at(k) + ") lacks " + cells_text);
    } else {
      found.gaps.push_back(shard + " not given (its " + cells_text + ")");
    }
  }
  // A cell file of another fingerprint disagrees with its folder's
  // experiment.json (a run of another spec or planner, or killed before it
  // ran that cell again): never merged, and named.
  for (const auto& [d, ids] : stale) {
    const std::string w = d + " holds cell files of another spec or planner than its experiment.json (" +
                          std::to_string(ids.size()) + " cells: " + JoinIds(ids) + ")";
    (partial ? result.warnings : found.gaps).push_back(w);
  }
  return found;
}

// Throws InputError when the folders are inconsistent, or incomplete
// without @p partial.
void RequireMergeable(const FoundCells& found, const MergeResult& result, bool partial) {
  if (!found.problems.empty()) {
    std::string m = "merge: inconsistent shards: " + found.problems.front();
    if (found.problems.size() > 1) m += " (and " + std::to_string(found.problems.size() - 1) + " more problems)";
    throw InputError(m);
  }
  if (!found.gaps.empty() && !partial) {
    std::string m = "merge: incomplete: " + std::to_string(result.missing.size()) + " of " +
                    std::to_string(result.cells) + " cells missing: ";
    for (size_t i = 0; i < found.gaps.size(); ++i) m += (i ? "; " : "") + found.gaps[i];
    throw InputError(m + "; pass --partial to merge what is there");
  }
}

}  // namespace

MergeResult MergeExperiments(const std::vector<std::string>& dirs, const std::string& out_dir, bool partial) {
  if (dirs.empty()) throw InputError("merge: no input folders");
  const auto [meta_text, plan_text] = ReadSameSpec(dirs);
  // Every folder holds the same two files: messages name the first's. Their
  // every field is read (here and by RenderReport) before anything is
  // written, so a corrupt or truncated one leaves no output.
  const std::string meta_source = (fs::path(dirs.front()) / "experiment.json").string();
  const std::string plan_source = (fs::path(dirs.front()) / "planning.json").string();
  const auto [trials, meta_cells] = ReadMetaCells(meta_text, meta_source);
  const int ncells = static_cast<int>(meta_cells.size());

  std::vector<std::string> problems;
  const ShardSplit split = ReadSplit(dirs, problems);
  MergeResult result;
  result.cells = ncells;
  const FoundCells found = FindCells(dirs, meta_cells, trials, split, partial, std::move(problems), result);
  RequireMergeable(found, result, partial);

  // Everything the merged folder will hold, read and rendered first.
  const fs::path out(out_dir);
  std::vector<std::pair<fs::path, std::string>> files;
  files.emplace_back(out / "experiment.json", meta_text);
  files.emplace_back(out / "planning.json", plan_text);
  std::string trials_text = kTrialHeader;
  for (int ci = 0; ci < ncells; ++ci) {
    if (found.texts[static_cast<size_t>(ci)].empty()) continue;
    files.emplace_back(out / "cells" / (meta_cells[static_cast<size_t>(ci)].id + ".csv"),
                       found.texts[static_cast<size_t>(ci)]);
    trials_text += found.rows[static_cast<size_t>(ci)];
  }
  // Figures come from planning, identical in every shard: copy the first's.
  std::error_code ec;
  const fs::path figures = fs::path(dirs.front()) / "figures";
  if (fs::is_directory(figures, ec)) {
    for (const auto& e : fs::directory_iterator(figures)) {
      if (IsTempFileName(e.path().filename().string())) continue;  // a killed run's orphan
      const fs::path target = out / "figures" / e.path().filename();
      if (fs::weakly_canonical(e.path(), ec) != fs::weakly_canonical(target, ec))
        files.emplace_back(target, ReadFileText(e.path().string()));
    }
  }
  // Wall times differ between shards: keep the first's.
  const fs::path timing = fs::path(dirs.front()) / kTimingFile;
  const std::string timing_text = fs::is_regular_file(timing, ec) ? ReadFileText(timing.string()) : "";
  if (!timing_text.empty()) files.emplace_back(out / kTimingFile, timing_text);
  const Report report = RenderReport({meta_text, meta_source, plan_text, plan_source, trials_text,
                                      (out / "trials.csv").string(), timing_text, timing.string()});
  files.emplace_back(out / "trials.csv", trials_text);
  for (const auto& [file, text] : report.files) files.emplace_back(out / file, text);

  // All or nothing: when one file cannot be written, the folder keeps what
  // it held.
  RemoveOrphanTempFiles(out_dir);
  std::vector<std::pair<std::string, std::string>> writes;
  writes.reserve(files.size());
  for (auto& [file, text] : files) writes.emplace_back(file.string(), std::move(text));
  WriteFilesAtomic(std::move(writes));
  // A merged folder is not a shard, whatever was there before, and has no
  // timing but the first folder's.
  fs::remove(out / "shard.json", ec);
  if (timing_text.empty()) fs::remove(out / kTimingFile, ec);
  return result;
}

std::string PartialFolderWarning(const std::string& dir, const ReportInfo& info) {
  if (info.missing.empty()) return "";
  const Shard shard = ReadShardMarker(dir);
  return Printf("%s is partial: %zu of %d cells of the matrix missing%s; the tables say so", dir.c_str(),
                info.missing.size(), info.cells_in_matrix,
                shard.n > 1
                    ? Printf(" (it is shard %d/%d: merge the shards with trigrasp merge)", shard.k, shard.n).c_str()
                    : "");
}

}  // namespace trigrasp::experiment
