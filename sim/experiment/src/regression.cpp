#include "trigrasp/experiment/regression.hpp"

#include "json_text.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/text.hpp"
#include "trigrasp/sim/validation.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace trigrasp::experiment {
using json = nlohmann::ordered_json;

namespace {

// log C(n, k).
double LogChoose(long long n, long long k) {
  return std::lgamma(static_cast<double>(n) + 1.0) - std::lgamma(static_cast<double>(k) + 1.0) -
         std::lgamma(static_cast<double>(n - k) + 1.0);
}

std::vector<double> BinomialPmf(long long n, double p) {
  std::vector<double> pmf(static_cast<size_t>(n + 1), 0.0);
  for (long long k = 0; k <= n; ++k) {
    if (p <= 0.0) {
      pmf[static_cast<size_t>(k)] = k == 0 ? 1.0 : 0.0;
    } else if (p >= 1.0) {
      pmf[static_cast<size_t>(k)] = k == n ? 1.0 : 0.0;
    } else {
      pmf[static_cast<size_t>(k)] = std::exp(LogChoose(n, k) + static_cast<double>(k) * std::log(p) +
                                             static_cast<double>(n - k) * std::log1p(-p));
    }
  }
  return pmf;
}

}  // namespace

double FisherDropPValue(long long held_old, long long n_old, long long held_new, long long n_new) {
  if (held_old < 0 || held_old > n_old || held_new < 0 || held_new > n_new) {
    throw InputError("held counts must lie in [0, n]: " + std::to_string(held_old) + "/" + std::to_string(n_old) +
                     ", " + std::to_string(held_new) + "/" + std::to_string(n_new));
  }
  if (n_old == 0 || n_new == 0) return 1.0;
  const long long t = held_old + held_new, total = n_old + n_new;
  const double denominator = LogChoose(total, t);
  double p = 0.0;
  for (long long x = std::max(0LL, t - n_old); x <= held_new; ++x)
    p += std::exp(LogChoose(n_new, x) + LogChoose(n_old, t - x) - denominator);
  return std::min(1.0, p);
}

double FisherDropPower(long long n_old, double p_old, long long n_new, double p_new, double alpha) {
  const std::vector<double> a = BinomialPmf(n_old, p_old), b = BinomialPmf(n_new, p_new);
  double power = 0.0;
  for (long long ho = 0; ho <= n_old; ++ho) {
    // The p-value grows with the new count, so the rejected counts are 0..c.
    for (long long hn = 0; hn <= n_new && FisherDropPValue(ho, n_old, hn, n_new) < alpha; ++hn)
      power += a[static_cast<size_t>(ho)] * b[static_cast<size_t>(hn)];
  }
  return power;
}

void WriteBaseline(const std::vector<SummaryRow>& rows, const std::string& path, double alpha) {
  json j;
  j["test"] = "one-sided Fisher exact test per row (held/valid now against held/valid here); fails when p < alpha";
  j["alpha"] = alpha;
  json jr = json::array();
  for (const auto& r : rows) jr.push_back({{"row", RowName(r)}, {"held", r.held}, {"valid", r.valid}});
  j["rows"] = jr;
  WriteFileAtomic(path, j.dump(2) + "\n");
}

std::vector<std::string> CheckBaseline(const std::vector<SummaryRow>& rows, const std::string& path) {
  const json base = ParseJsonText(ReadFileText(path, "read the baseline"), path);
  struct BaseRow {
    std::string name;
    long long held = 0, valid = 0;
  };
  double alpha = 0.0;
  std::vector<BaseRow> base_rows;
  ReadJsonFields(path, [&] {
    alpha = base.at("alpha").get<double>();
    for (const auto& b : base.at("rows")) {
      BaseRow row{b.at("row").get<std::string>(), JsonInt(b.at("held"), "held"), JsonInt(b.at("valid"), "valid")};
      // The test's work grows with valid: at most a cell's trials.
      if (row.held < 0 || row.held > row.valid || row.valid > sim::kMaxTrials) {
        throw JsonFieldError("row '" + row.name + "' needs 0 <= held <= valid <= " + std::to_string(sim::kMaxTrials));
      }
      base_rows.push_back(std::move(row));
    }
  });
  std::map<std::string, const SummaryRow*> now;
  for (const auto& r : rows) now[RowName(r)] = &r;
  std::vector<std::string> failures;
  for (const auto& b : base_rows) {
    const std::string& name = b.name;
    const long long ho = b.held, no = b.valid;
    auto it = now.find(name);
    if (it == now.end()) {
      failures.push_back("row '" + name + "' is in the baseline but was not run");
      continue;
    }
    const SummaryRow& r = *it->second;
    const double p = FisherDropPValue(ho, no, r.held, r.valid);
    if (p < alpha) {
      failures.push_back(
          Printf("held rate dropped in row '%s': baseline %.3f (%lld/%lld), now %.3f (%lld/%lld), one-sided p = %.2g < "
                 "alpha %.2g (one-sided Fisher exact test)",
                 name.c_str(), no ? static_cast<double>(ho) / static_cast<double>(no) : 0.0, ho, no, r.rate, r.held,
                 r.valid, p, alpha));
    }
  }
  return failures;
}

void RequireBaselineFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("--check " + path + ": baseline file does not exist");
}

FolderCheck CheckFolder(const std::string& dir, const std::string& baseline) {
  RequireBaselineFile(baseline);
  FolderCheck check;
  const std::vector<SummaryRow> rows = SummarizeFolder(dir);
  check.rows = rows.size();
  check.failures = CheckBaseline(rows, baseline);
  return check;
}

}  // namespace trigrasp::experiment
