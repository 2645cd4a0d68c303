#include "trigrasp/experiment/analysis.hpp"

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace trigrasp::experiment {

ErrorThreshold EstimateErrorThreshold(std::vector<ErrorLevel> levels, double target) {
  if (!(target > 0.0 && target < 1.0))
    throw InputError("threshold target must be in (0, 1), got " + std::to_string(target));
  for (const ErrorLevel& l : levels) {
    if (l.held < 0 || l.valid < 0 || l.held > l.valid) {
      throw InputError("error level " + std::to_string(l.error) + ": held " + std::to_string(l.held) + " of " +
                       std::to_string(l.valid) + " is not a count");
    }
  }
  levels.erase(std::remove_if(levels.begin(), levels.end(), [](const ErrorLevel& l) { return l.valid == 0; }),
               levels.end());
  std::stable_sort(levels.begin(), levels.end(),
                   [](const ErrorLevel& a, const ErrorLevel& b) { return a.error < b.error; });
  ErrorThreshold t;
  t.levels = static_cast<int>(levels.size());
  if (levels.empty()) {
    t.low = t.high = std::numeric_limits<double>::quiet_NaN();
    return t;
  }
  const auto rate = [](const ErrorLevel& l) { return static_cast<double>(l.held) / static_cast<double>(l.valid); };
  const double inf = std::numeric_limits<double>::infinity();
  t.estimate = inf;
  for (size_t k = 0; k < levels.size(); ++k) {
    if (rate(levels[k]) >= target) continue;
    if (k == 0) {
      t.estimate = -inf;
    } else {
      const double r0 = rate(levels[k - 1]), r1 = rate(levels[k]);
      t.estimate = levels[k - 1].error + (r0 - target) / (r0 - r1) * (levels[k].error - levels[k - 1].error);
    }
    break;
  }
  size_t high = levels.size();
  for (size_t k = 0; k < levels.size(); ++k) {
    if (sim::WilsonInterval(levels[k].held, levels[k].valid).second < target) {
      high = k;
      break;
    }
  }
  t.high = high < levels.size() ? levels[high].error : inf;
  t.low = -inf;
  for (size_t k = 0; k < high; ++k) {
    if (sim::WilsonInterval(levels[k].held, levels[k].valid).first >= target) t.low = levels[k].error;
  }
  return t;
}

double SignTestPValue(long long wins_a, long long wins_b) {
  if (wins_a < 0 || wins_b < 0) throw InputError("sign test: negative count");
  const long long n = wins_a + wins_b;
  if (n == 0) return 1.0;
  const long long k = std::min(wins_a, wins_b);
  // P(X <= k), X ~ Binomial(n, 1/2), summed in logs (n may be large).
  const double log_half_n = static_cast<double>(n) * std::log(0.5);
  const double log_n1 = std::lgamma(static_cast<double>(n) + 1.0);
  double tail = 0.0;
  for (long long x = 0; x <= k; ++x) {
    tail += std::exp(log_n1 - std::lgamma(static_cast<double>(x) + 1.0) -
                     std::lgamma(static_cast<double>(n - x) + 1.0) + log_half_n);
  }
  return std::min(1.0, 2.0 * tail);
}

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  for (double v : p) {
    if (!(v >= 0.0 && v <= 1.0))
      throw InputError("Holm adjustment: p-value " + std::to_string(v) + " is not in [0, 1]");
  }
  const size_t m = p.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0.0;
  for (size_t j = 0; j < m; ++j) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - j) * p[order[j]]));
    out[order[j]] = running;
  }
  return out;
}

std::vector<PairwiseTest> ComparePairwise(const std::vector<std::string>& methods,
                                          const std::vector<StratumCounts>& counts) {
  // stratum -> method -> (held, valid)
  std::map<std::string, std::map<std::string, std::pair<long long, long long>>> by;
  for (const StratumCounts& c : counts) {
    auto& hv = by[c.stratum][c.method];
    hv.first += c.held;
    hv.second += c.valid;
  }
  std::vector<PairwiseTest> tests;
  for (size_t i = 0; i < methods.size(); ++i) {
    for (size_t j = i + 1; j < methods.size(); ++j) {
      PairwiseTest t;
      t.a = methods[i];
      t.b = methods[j];
      for (const auto& [stratum, m] : by) {
        const auto a = m.find(t.a), b = m.find(t.b);
        if (a == m.end() || b == m.end() || a->second.second == 0 || b->second.second == 0) continue;
        ++t.strata;
        t.held_a += a->second.first;
        t.valid_a += a->second.second;
        t.held_b += b->second.first;
        t.valid_b += b->second.second;
        // Compare held_a / valid_a with held_b / valid_b exactly.
        const long long lhs = a->second.first * b->second.second, rhs = b->second.first * a->second.second;
        if (lhs > rhs) {
          ++t.wins_a;
        } else if (lhs < rhs) {
          ++t.wins_b;
        } else {
          ++t.ties;
        }
      }
      t.p = SignTestPValue(t.wins_a, t.wins_b);
      tests.push_back(t);
    }
  }
  std::vector<double> p;
  p.reserve(tests.size());
  for (const PairwiseTest& t : tests) p.push_back(t.p);
  const std::vector<double> adjusted = HolmAdjust(p);
  for (size_t k = 0; k < tests.size(); ++k) tests[k].p_holm = adjusted[k];
  return tests;
}

}  // namespace trigrasp::experiment
