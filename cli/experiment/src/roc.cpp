#include "trigrasp/experiment/roc.hpp"

#include "trigrasp/planner/planar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

// AUC, its cluster bootstrap, the ROC curve and quantile bins.
namespace trigrasp::experiment {

namespace {

// Twice the Mann-Whitney count of @p positive against the sorted @p sorted_negative:
// 2 per pair whose positive is higher, 1 per tie (integers, exact).
double TwiceWins(const std::vector<double>& positive, const std::vector<double>& sorted_negative) {
  double twice = 0.0;
  for (const double p : positive) {
    const auto lo = std::lower_bound(sorted_negative.begin(), sorted_negative.end(), p);
    const auto hi = std::upper_bound(lo, sorted_negative.end(), p);
    twice += 2.0 * static_cast<double>(lo - sorted_negative.begin()) + static_cast<double>(hi - lo);
  }
  return twice;
}

// The ranks of @p v (1-based), ties sharing their mean rank.
std::vector<double> MeanRanks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j < order.size() && v[order[j]] == v[order[i]]) ++j;
    const double mean = 0.5 * static_cast<double>(i + 1 + j);  // ranks i+1 .. j
    for (size_t k = i; k < j; ++k) rank[order[k]] = mean;
    i = j;
  }
  return rank;
}

}  // namespace

double SpearmanRho(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  if (n < 2 || x.size() != y.size()) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> rx = MeanRanks(x), ry = MeanRanks(y);
  const double mean = 0.5 * static_cast<double>(n + 1);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx == 0.0 || syy == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return sxy / std::sqrt(sxx * syy);
}

double RocAuc(const std::vector<double>& positive, const std::vector<double>& negative) {
  if (positive.empty() || negative.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> sorted = negative;
  std::sort(sorted.begin(), sorted.end());
  return TwiceWins(positive, sorted) /
         (2.0 * static_cast<double>(positive.size()) * static_cast<double>(negative.size()));
}

AucInterval BootstrapAuc(const std::vector<ScoredTrial>& trials, int replicates, std::uint64_t seed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  AucInterval out;
  out.auc = out.low = out.high = nan;
  // The clusters present, in increasing order, and their trials by outcome.
  std::map<int, size_t> index;
  for (const ScoredTrial& t : trials) index.emplace(t.cluster, 0);
  size_t k = 0;
  for (auto& [cluster, i] : index) i = k++;
  out.clusters = static_cast<int>(k);
  std::vector<std::vector<double>> pos(k), neg(k);
  for (const ScoredTrial& t : trials) {
    (t.positive ? pos : neg)[index[t.cluster]].push_back(t.score);
    (t.positive ? out.positives : out.negatives)++;
  }
  if (out.positives == 0 || out.negatives == 0) return out;
  for (auto& n : neg) std::sort(n.begin(), n.end());
  // twice[a][b]: twice the wins of cluster a's positives over cluster b's negatives.
  std::vector<std::vector<double>> twice(k, std::vector<double>(k, 0.0));
  double total = 0.0;
  for (size_t a = 0; a < k; ++a)
    for (size_t b = 0; b < k; ++b) total += twice[a][b] = TwiceWins(pos[a], neg[b]);
  out.auc = total / (2.0 * static_cast<double>(out.positives) * static_cast<double>(out.negatives));
  std::mt19937_64 rng(seed);
  std::vector<double> aucs;
  aucs.reserve(static_cast<size_t>(std::max(0, replicates)));
  std::vector<double> m(k);
  for (int r = 0; r < replicates; ++r) {
    std::fill(m.begin(), m.end(), 0.0);
    for (size_t d = 0; d < k; ++d) {
      const size_t c = std::min(k - 1, static_cast<size_t>(UnitDraw(rng()) * static_cast<double>(k)));
      m[c] += 1.0;
    }
    double p = 0.0, n = 0.0, w = 0.0;
    for (size_t a = 0; a < k; ++a) {
      p += m[a] * static_cast<double>(pos[a].size());
      n += m[a] * static_cast<double>(neg[a].size());
      if (m[a] == 0.0) continue;
      for (size_t b = 0; b < k; ++b) w += m[a] * m[b] * twice[a][b];
    }
    if (p > 0.0 && n > 0.0) aucs.push_back(w / (2.0 * p * n));
  }
  out.replicates = static_cast<int>(aucs.size());
  if (aucs.empty()) return out;
  std::sort(aucs.begin(), aucs.end());
  // Nearest-rank percentiles.
  const auto rank = [&](double q) {
    const size_t r = static_cast<size_t>(std::ceil(q * static_cast<double>(aucs.size())));
    return aucs[std::clamp<size_t>(r, 1, aucs.size()) - 1];
  };
  out.low = rank(0.025);
  out.high = rank(0.975);
  return out;
}

std::vector<std::pair<double, double>> RocCurve(const std::vector<ScoredTrial>& trials, int max_points) {
  std::vector<std::pair<double, double>> curve;
  long long p = 0, n = 0;
  for (const ScoredTrial& t : trials) (t.positive ? p : n)++;
  if (p == 0 || n == 0) return curve;
  std::vector<const ScoredTrial*> order;
  order.reserve(trials.size());
  for (const ScoredTrial& t : trials) order.push_back(&t);
  std::stable_sort(order.begin(), order.end(),
                   [](const ScoredTrial* a, const ScoredTrial* b) { return a->score > b->score; });
  const double step = 2.0 / std::max(1, max_points);
  curve.emplace_back(0.0, 0.0);
  long long tp = 0, fp = 0;
  for (size_t i = 0; i < order.size();) {
    const double s = order[i]->score;
    for (; i < order.size() && order[i]->score == s; ++i) (order[i]->positive ? tp : fp)++;
    const double fpr = static_cast<double>(fp) / static_cast<double>(n),
                 tpr = static_cast<double>(tp) / static_cast<double>(p);
    const auto& last = curve.back();
    if (i == order.size() || (fpr - last.first) + (tpr - last.second) >= step) curve.emplace_back(fpr, tpr);
  }
  return curve;
}

std::vector<ScoreBin> QuantileBins(const std::vector<ScoredTrial>& trials, int bins) {
  std::vector<ScoreBin> out(static_cast<size_t>(std::max(1, bins)));
  if (trials.empty()) return out;
  std::vector<double> sorted;
  sorted.reserve(trials.size());
  for (const ScoredTrial& t : trials) sorted.push_back(t.score);
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size(), nb = out.size();
  // Bin b starts at the score of rank floor(b n / nb).
  std::vector<double> start(nb);
  for (size_t b = 0; b < nb; ++b) start[b] = sorted[b * n / nb];
  for (const ScoredTrial& t : trials) {
    // The last bin whose start is at most the score.
    const size_t b = static_cast<size_t>(std::upper_bound(start.begin(), start.end(), t.score) - start.begin()) - 1;
    ++out[b].trials;
    out[b].positives += t.positive;
  }
  return out;
}

}  // namespace trigrasp::experiment
