#pragma once
/// @file roc.hpp
/// A metric as a predictor of a binary outcome: the area under the ROC curve
/// (Mann-Whitney, ties counted one half), its bootstrap interval over
/// clusters (objects), the ROC curve and the outcome rate per decile of the
/// metric. The report's metrics.md and its two figures (report_metrics.cpp)
/// are drawn from these.

#include <cstdint>
#include <utility>
#include <vector>

namespace trigrasp::experiment {

/// One trial as the analysis sees it: its metric (higher predicts the
/// outcome), its outcome and its cluster (the object, 0-based).
struct ScoredTrial {
  double score = 0.0;
  bool positive = false;
  int cluster = 0;
};

/// The AUC of the scores of @p positive against those of @p negative:
/// the share of (positive, negative) pairs whose positive scores higher, a
/// tie counting one half (the Mann-Whitney U over |P| |N|). NaN when either
/// is empty. Infinite scores compare as numbers; NaN scores are not allowed.
double RocAuc(const std::vector<double>& positive, const std::vector<double>& negative);

/// The AUC and its bootstrap interval over clusters.
struct AucInterval {
  double auc = 0.0;    ///< RocAuc of every trial (NaN without both outcomes).
  double low = 0.0;    ///< 2.5th percentile of the bootstrap AUCs (NaN when none).
  double high = 0.0;   ///< 97.5th percentile.
  int replicates = 0;  ///< Bootstrap resamples that had both outcomes (the percentiles are of these).
  long long positives = 0, negatives = 0;
  int clusters = 0;  ///< Distinct clusters among the trials.
};

/// RocAuc of @p trials and a percentile interval from @p replicates
/// bootstrap resamples of their clusters (the clusters present, drawn with
/// replacement, each drawn cluster contributing all its trials), drawn from
/// std::mt19937_64 seeded by @p seed (indices by UnitDraw, the same on every
/// standard library). A resample without both outcomes is left out. The
/// resampled AUC is computed exactly from the per-cluster-pair Mann-Whitney
/// counts, as if the drawn clusters' trials were pooled.
AucInterval BootstrapAuc(const std::vector<ScoredTrial>& trials, int replicates, std::uint64_t seed);

/// The ROC curve: (false positive rate, true positive rate) after each
/// distinct score, from the highest down, starting at (0, 0) and ending at
/// (1, 1); thinned to at most about @p max_points vertices of the exact
/// curve (a vertex is kept when FPR + TPR moved by 2 / max_points since the
/// last kept one). Empty without both outcomes.
std::vector<std::pair<double, double>> RocCurve(const std::vector<ScoredTrial>& trials, int max_points = 200);

/// Spearman's rank correlation of @p x and @p y (the same length): the
/// Pearson correlation of their ranks, tied values sharing their mean rank.
/// NaN with fewer than 2 pairs or when either is constant.
double SpearmanRho(const std::vector<double>& x, const std::vector<double>& y);

/// Trials and positives per quantile bin of the score.
struct ScoreBin {
  long long trials = 0, positives = 0;
};

/// The trials in @p bins bins by score: bin b (0-based) holds the trials
/// whose score is at least the score of rank floor(b n / bins) and below
/// that of rank floor((b + 1) n / bins) of the sorted scores (ties share a
/// bin, so bins may be unequal and some empty).
std::vector<ScoreBin> QuantileBins(const std::vector<ScoredTrial>& trials, int bins = 10);

}  // namespace trigrasp::experiment
