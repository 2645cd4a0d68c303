#pragma once
/// @file analysis.hpp
/// What an experiment's held rates say across cells: the positioning error
/// at which a method's held rate falls below a target (0.95), with an
/// interval, and exact pairwise tests between methods, corrected for
/// multiple comparisons (Holm). docs/experiments.md describes both.

#include <limits>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// Held counts at one positioning error.
struct ErrorLevel {
  double error = 0.0;   ///< The error (any unit; thresholds come back in it).
  long long held = 0;   ///< Held trials.
  long long valid = 0;  ///< Trials that ran.
};

/// The error at which a held rate falls below a target, from held counts on
/// a grid of errors. Invariant: low <= estimate <= high where all are finite.
///
/// - estimate: the first crossing of the observed rates, linearly
///   interpolated between the last level at or above the target and the
///   first level below it; -infinity when the first level is already below
///   (the threshold is below the grid), +infinity when no level is below.
/// - high: the smallest level whose Wilson 95% upper bound is below the
///   target (confidently broken); +infinity when there is none.
/// - low: the largest level below high whose Wilson 95% lower bound is at
///   least the target (confidently holding); -infinity when there is none.
///
/// [low, high] brackets the threshold of a held rate that falls with the
/// error at pointwise 95% confidence per end: each end is one level's
/// Wilson bound, chosen after seeing the data, so it is not a simultaneous
/// statement over the grid, and its width is at least the grid spacing.
struct ErrorThreshold {
  double estimate = std::numeric_limits<double>::quiet_NaN();  ///< Interpolated first crossing.
  double low = -std::numeric_limits<double>::infinity();       ///< Last level confidently at or above.
  double high = std::numeric_limits<double>::infinity();       ///< First level confidently below.
  int levels = 0;                                              ///< Levels with valid trials.
};

/// Estimates the threshold of @p levels (any order; levels without valid
/// trials are ignored) at @p target. With no usable level every field but
/// levels is NaN. Throws InputError for held > valid, a negative count, or
/// a target outside (0, 1).
ErrorThreshold EstimateErrorThreshold(std::vector<ErrorLevel> levels, double target = 0.95);

/// Two-sided exact sign test: the probability, under a fair coin, of a
/// split of @p wins_a + @p wins_b at least as uneven as the one seen
/// (min(1, 2 P(X <= min)), X ~ Binomial(wins_a + wins_b, 1/2)); 1 for no
/// trials. Throws InputError for a negative count.
double SignTestPValue(long long wins_a, long long wins_b);

/// Holm's step-down adjustment of @p p_values (family-wise error control):
/// the k-th smallest p (1-based) becomes max over j <= k of
/// min(1, (m - j + 1) p_(j)). Returned in the input order. Throws InputError
/// for a value outside [0, 1].
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

/// The held counts of one method in one stratum of paired cells.
struct StratumCounts {
  std::string stratum;  ///< Identifies the stratum (e.g. "object|mu|error").
  std::string method;   ///< The method.
  long long held = 0;   ///< Held trials, summed over the stratum's cells.
  long long valid = 0;  ///< Valid trials, summed likewise.
};

/// One pairwise comparison of two methods over the strata both have trials
/// in: a stratum is a win for a when a's held rate there is higher.
struct PairwiseTest {
  std::string a, b;                   ///< The methods, in the order given.
  long long strata = 0;               ///< Strata with valid trials of both.
  long long wins_a = 0;               ///< Of those, a's held rate is higher.
  long long wins_b = 0;               ///< b's is higher.
  long long ties = 0;                 ///< Equal rates.
  long long held_a = 0, valid_a = 0;  ///< a's trials over those strata.
  long long held_b = 0, valid_b = 0;  ///< b's.
  double p = 1.0;                     ///< SignTestPValue(wins_a, wins_b).
  double p_holm = 1.0;                ///< p after HolmAdjust over every pair.
};

/// Every pair of @p methods (in that order: a before b), each tested with
/// the sign test over the strata of @p counts, Holm-adjusted together.
/// Strata must be independent of each other for the test to hold (in an
/// experiment: different contact streams, see docs/experiments.md).
std::vector<PairwiseTest> ComparePairwise(const std::vector<std::string>& methods,
                                          const std::vector<StratumCounts>& counts);

}  // namespace trigrasp::experiment
