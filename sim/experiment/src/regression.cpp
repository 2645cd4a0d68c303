#include "trigrasp/experiment/regression.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/object.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace trigrasp::experiment {
using json = nlohmann::ordered_json;

double OneSidedDropPValue(long long held_old, long long n_old, long long held_new, long long n_new) {
  if (n_old <= 0 || n_new <= 0) return 1.0;
  const double p1 = static_cast<double>(held_old) / static_cast<double>(n_old);
  const double p2 = static_cast<double>(held_new) / static_cast<double>(n_new);
  const double pooled = static_cast<double>(held_old + held_new) / static_cast<double>(n_old + n_new);
  const double var = pooled * (1.0 - pooled) * (1.0 / static_cast<double>(n_old) + 1.0 / static_cast<double>(n_new));
  if (!(var > 0.0)) return 1.0;
  const double z = (p1 - p2) / std::sqrt(var);
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

void WriteBaseline(const std::vector<SummaryRow>& rows, const std::string& path, double alpha) {
  json j;
  j["test"] = "one-sided pooled two-proportion z-test per row; fails when p < alpha";
  j["alpha"] = alpha;
  json jr = json::array();
  for (const auto& r : rows) jr.push_back({{"row", RowName(r)}, {"held", r.held}, {"valid", r.valid}});
  j["rows"] = jr;
  WriteFileAtomic(path, j.dump(2) + "\n");
}

std::vector<std::string> CheckBaseline(const std::vector<SummaryRow>& rows, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the baseline");
  json base;
  try {
    base = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path + ": not a baseline JSON: " + e.what());
  }
  if (!base.contains("alpha") || !base["alpha"].is_number() || !base.contains("rows") || !base["rows"].is_array())
    throw InputError(path + ": a baseline needs \"alpha\" and \"rows\"");
  const double alpha = base["alpha"].get<double>();
  std::map<std::string, const SummaryRow*> now;
  for (const auto& r : rows) now[RowName(r)] = &r;
  std::vector<std::string> failures;
  for (const auto& b : base["rows"]) {
    if (!b.contains("row") || !b.contains("held") || !b.contains("valid"))
      throw InputError(path + ": every row needs \"row\", \"held\" and \"valid\"");
    const std::string name = b["row"].get<std::string>();
    const long long ho = b["held"].get<long long>(), no = b["valid"].get<long long>();
    auto it = now.find(name);
    if (it == now.end()) {
      failures.push_back("row '" + name + "' is in the baseline but was not run");
      continue;
    }
    const SummaryRow& r = *it->second;
    const double p = OneSidedDropPValue(ho, no, r.held, r.valid);
    if (p < alpha) {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "held rate dropped in row '%s': baseline %.3f (%lld/%lld), now %.3f (%lld/%lld), one-sided p = %.2g < "
                    "alpha %.2g",
                    name.c_str(), no ? static_cast<double>(ho) / static_cast<double>(no) : 0.0, ho, no, r.rate, r.held,
                    r.valid, p, alpha);
      failures.push_back(buf);
    }
  }
  return failures;
}

}  // namespace trigrasp::experiment
