#include "cell_file.hpp"

#include "json_text.hpp"

#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace trigrasp::experiment {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

std::string NoCommas(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ';';
  return s;
}

// The first line of a cell file, or "" when it cannot be read.
std::string FirstLine(const std::string& text) {
  const size_t end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end + 1);
}

constexpr const char* kEndPrefix = "# end rows=";

// Where a trial row holds its 1-based trial and its seed (the schema).
constexpr size_t kTrialColumn = TrialColumn("trial"), kSeedColumn = TrialColumn("seed");
static_assert(kSeedColumn < kTrialColumns.size() && kTrialColumn < kSeedColumn);

// The labels of a cell as experiment.json lists them.
CellLabels MetaCellLabels(const json& c) {
  return {c.at("object").get<std::string>(),    c.at("mu").get<std::string>(),
          c.at("method").get<std::string>(),    c.at("position_error").get<std::string>(),
          c.at("magnitude").get<std::string>(), c.at("engine").get<std::string>(),
          c.value("friction_error", "0")};
}

}  // namespace

// The first columns of a trial row, the cell's labels (kLabelColumnCount),
// with the comma after them.
std::string LabelColumns(const CellLabels& l) {
  return l.object + ',' + l.mu + ',' + l.method + ',' + l.position_error + ',' + l.friction_error + ',' + l.magnitude +
         ',' + l.engine + ',';
}

std::string TrialRow(const CellLabels& l, int trial, std::uint64_t seed, const std::optional<std::array<double, 3>>& s,
                     const TrialOutcome& t, const std::string& metric_fields) {
  std::ostringstream r;
  r << LabelColumns(l) << trial + 1 << ',' << seed << ',';
  if (s) {
    r << Printf("%.9f", (*s)[0]) << ',' << Printf("%.9f", (*s)[1]) << ',' << Printf("%.9f", (*s)[2]) << ',';
  } else {
    r << ",,,";
  }
  // From status to note: the verdict's fields are empty without one.
  constexpr size_t kVerdictFields = TrialColumn("note") - TrialColumn("status") - 1;
  if (!s) {
    r << "no_grasp" << std::string(kVerdictFields + 1, ',');
  } else if (!t.valid) {
    r << "rejected" << std::string(kVerdictFields + 1, ',') << NoCommas(t.problem);
  } else {
    const sim::TrialVerdict& v = t.verdict;
    r << "ok," << (t.analytic_fc ? 1 : 0) << ',' << (v.held ? 1 : 0) << ',' << v.held_directions << ',' << v.directions
      << ',' << Printf("%.6g", v.max_displacement) << ',' << Printf("%.6g", v.max_rotation_deg) << ','
      << FormatHeldByDirection(t.held_by_direction) << ',' << FormatBreakingColumns(t.breaking) << ',';
    static_assert(TrialColumn("note") - TrialColumn("status") == 10, "the fields written above");
  }
  r << metric_fields << '\n';
  return r.str();
}

long long CountLines(const std::string& text) {
  long long n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

std::string FormatCellFile(const std::string& fingerprint_line, const std::string& rows) {
  const std::string body = fingerprint_line + kTrialHeader + rows;
  return body + kEndPrefix + std::to_string(CountLines(rows)) + " fnv1a=" + Hex64(Fnv1a64(body)) + "\n";
}

CellCheck CheckCellFile(const std::string& path, const std::string& fingerprint_line, int trials) {
  CellCheck c;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return c;
  const std::string text = ReadFileText(path);
  if (FirstLine(text) != fingerprint_line) {
    c.status = CellCheck::Status::kOtherSpec;
    return c;
  }
  c.status = CellCheck::Status::kDamaged;
  const size_t rows_at = fingerprint_line.size() + kTrialHeader.size();
  if (text.compare(fingerprint_line.size(), rows_at - fingerprint_line.size(), kTrialHeader) != 0) {
    c.problem = "altered: the trials header differs";
    return c;
  }
  // The end line is the last line; without it the file was cut short.
  const size_t end_at = text.size() >= 2 ? text.rfind('\n', text.size() - 2) : std::string::npos;
  const size_t last = end_at == std::string::npos ? 0 : end_at + 1;
  if (last < rows_at || text.back() != '\n' ||
      text.compare(last, std::char_traits<char>::length(kEndPrefix), kEndPrefix) != 0) {
    const long long rows = CountLines(text.substr(std::min(rows_at, text.size())));
    c.problem = "truncated: " + std::to_string(rows) + " of " + std::to_string(trials) + " rows, no end line";
    return c;
  }
  const std::string body = text.substr(0, last);
  const std::string rows = body.substr(rows_at);
  const std::string expected_end =
      std::string(kEndPrefix) + std::to_string(CountLines(rows)) + " fnv1a=" + Hex64(Fnv1a64(body)) + "\n";
  if (CountLines(rows) != trials) {
    c.problem = "has " + std::to_string(CountLines(rows)) + " rows, the cell has " + std::to_string(trials) + " trials";
    return c;
  }
  if (text.substr(last) != expected_end) {
    c.problem = "altered: its rows do not match the row count and checksum of its end line";
    return c;
  }
  c.status = CellCheck::Status::kGood;
  c.rows = rows;
  return c;
}

Shard ReadShardMarker(const std::string& dir) {
  const fs::path p = fs::path(dir) / "shard.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return {};
  try {
    const json j = json::parse(ReadFileText(p.string()));
    Shard s{JsonInt(j.at("k"), "k"), JsonInt(j.at("n"), "n")};
    if (s.n < 1 || s.k < 1 || s.k > s.n) throw InputError("");
    return s;
  } catch (const std::exception&) {
    throw InputError(p.string() + ": not a shard marker (expected {\"k\": K, \"n\": N} with 1 <= K <= N)");
  }
}

std::vector<std::string> AssembleTrials(const std::string& dir) {
  const json meta = json::parse(ReadFileText((fs::path(dir) / "experiment.json").string()));
  const int trials = meta.at("trials_per_cell").get<int>();
  std::string out = kTrialHeader;
  std::vector<std::string> missing;
  for (const auto& c : meta.at("cells")) {
    const std::string id = c.at("id").get<std::string>();
    const fs::path p = fs::path(dir) / "cells" / (id + ".csv");
    const CellCheck check =
        CheckCellFile(p.string(), "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n", trials);
    if (check.status == CellCheck::Status::kGood) {
      out += check.rows;
    } else {
      missing.push_back(id);  // absent, left by a run of another spec, or damaged
    }
  }
  WriteFileAtomic((fs::path(dir) / "trials.csv").string(), out);
  return missing;
}

// Why the rows of one cell (labels @p l) are not the @p trials trials of a
// run of seed @p seed: "" when trial t + 1 is row t and carries its seed
// CellTrialSeed(seed, l, t); else e.g. "the seeds of another run".
std::string RowsProblem(const std::string& rows, std::uint64_t seed, const CellLabels& l, int trials) {
  if (CountLines(rows) != trials) {
    return std::to_string(CountLines(rows)) + " rows, the cell has " + std::to_string(trials) + " trials";
  }
  std::istringstream in(rows);
  std::string line;
  for (int t = 0; std::getline(in, line); ++t) {
    const auto f = Split(line, ',');
    if (f.size() <= kSeedColumn || f[kTrialColumn] != std::to_string(t + 1)) {
      return "row " + std::to_string(t + 1) + " is not trial " + std::to_string(t + 1);
    }
    if (f[kSeedColumn] != std::to_string(CellTrialSeed(seed, l, t))) {
      return "trial " + std::to_string(t + 1) + " has the seed of another run (not of seed " + std::to_string(seed) +
             ")";
    }
  }
  return "";
}

std::map<std::string, std::string> RowsByCell(const std::string& csv_text, bool earlier_too) {
  std::map<std::string, std::string> out;
  // The rows in the current columns: a file written before later columns
  // only with earlier_too (RowsInTrialColumns fills them in).
  const std::string header = FirstLine(csv_text);
  const std::optional<std::string> rows = header == kTrialHeader || header == kTrialHeaderWithoutSweep || earlier_too
                                              ? RowsInTrialColumns(header, csv_text.substr(header.size()))
                                              : std::nullopt;
  if (!rows) return out;
  const std::string csv = kTrialHeader + *rows;
  for (size_t at = kTrialHeader.size(); at < csv.size();) {
    const size_t end = csv.find('\n', at);
    if (end == std::string::npos) break;
    size_t p = at;
    for (size_t commas = 0; p < end && commas < kLabelColumnCount; ++p) commas += csv[p] == ',';
    out[csv.substr(at, p - at)] += csv.substr(at, end + 1 - at);
    at = end + 1;
  }
  return out;
}

void CheckFolderAgreement(const std::string& dir_text) {
  const fs::path dir(dir_text);
  const std::string meta_source = (dir / "experiment.json").string();
  const json meta = ParseJsonText(ReadFileText(meta_source, "read (not an experiment output folder?)"), meta_source);
  const std::string csv = ReadFileText((dir / "trials.csv").string(), "read (not an experiment output folder?)");
  std::map<std::string, std::string> rows = RowsByCell(csv, /*earlier_too=*/true);
  std::vector<std::string> problems;
  ReadJsonFields(meta_source, [&] {
    const std::uint64_t seed = meta.at("seed").get<std::uint64_t>();
    const int trials = JsonInt(meta.at("trials_per_cell"), "trials_per_cell");
    for (const auto& c : meta.at("cells")) {
      const std::string id = c.at("id").get<std::string>();
      const CellLabels l = MetaCellLabels(c);
      const auto it = rows.find(LabelColumns(l));
      if (it == rows.end()) continue;  // a cell without rows: the report says it is partial
      std::string problem = RowsProblem(it->second, seed, l, trials);
      const fs::path cell = dir / "cells" / (FileNamePart(id, "cell id") + ".csv");
      if (problem.empty()) {
        const CellCheck check =
            CheckCellFile(cell.string(), "# fingerprint=" + c.at("fingerprint").get<std::string>() + "\n", trials);
        if (check.status == CellCheck::Status::kOtherSpec) {
          problem = "cells/" + id + ".csv has another fingerprint than experiment.json lists";
        } else if (check.status == CellCheck::Status::kGood && check.rows != it->second) {
          problem = "its rows differ from those of cells/" + id + ".csv";
        }
      }
      if (!problem.empty()) problems.push_back(id + " (" + problem + ")");
      rows.erase(it);
    }
  });
  for (const auto& [key, text] : rows) {
    problems.push_back("rows of " + key.substr(0, key.size() - 1) + ", a cell experiment.json does not list");
  }
  if (problems.empty()) return;
  std::string m =
      dir_text + ": trials.csv disagrees with experiment.json in " + std::to_string(problems.size()) + " cells: ";
  for (size_t i = 0; i < problems.size() && i < 8; ++i) m += (i ? "; " : "") + problems[i];
  if (problems.size() > 8) m += "; and " + std::to_string(problems.size() - 8) + " more";
  throw InputError(m + "; rerun the experiment into the folder (--restart runs every cell again)");
}

}  // namespace trigrasp::experiment
