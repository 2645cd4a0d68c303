#pragma once
/// @file regression.hpp
/// CI regression on held rates: a committed baseline of counts and a
/// one-sided Fisher exact test per row (docs/experiments.md: its power).

#include "trigrasp/experiment/report.hpp"

#include <string>
#include <vector>

namespace trigrasp::experiment {

/// One-sided p-value of Fisher's exact test for the hypothesis that the new
/// rate is lower than the baseline's: conditional on the total held
/// t = held_old + held_new, the new held count is hypergeometric (n_new
/// draws from n_old + n_new with t held) under "no change", and the
/// p-value is P(X <= held_new). Exact, valid for any counts (a baseline of
/// 30/30 included); 1 when either n is zero. Throws InputError for counts
/// outside 0 <= held <= n.
double FisherDropPValue(long long held_old, long long n_old, long long held_new, long long n_new);

/// Exact power of the gate for one row: the probability that
/// FisherDropPValue < @p alpha when the baseline's held count is
/// Binomial(n_old, p_old) and the new one Binomial(n_new, p_new), summed
/// over every pair of counts. With p_new == p_old it is the false-alarm
/// rate of a row whose true rate did not change.
double FisherDropPower(long long n_old, double p_old, long long n_new, double p_new, double alpha);

/// Writes the baseline JSON: every row's name, held and valid counts, and
/// alpha (the significance level CheckBaseline uses).
void WriteBaseline(const std::vector<SummaryRow>& rows, const std::string& path, double alpha = 0.01);

/// Compares @p rows with the baseline at @p path. Returns one message per
/// failure: a row of the baseline missing from rows, or a drop with p-value
/// below the baseline's alpha, naming the row and the old and new rates.
/// Empty when everything passes. Throws InputError for an unreadable or
/// malformed baseline.
std::vector<std::string> CheckBaseline(const std::vector<SummaryRow>& rows, const std::string& path);

/// Throws InputError "--check PATH: baseline file does not exist" unless
/// @p path is a regular file: checked before an experiment runs, and before
/// a folder is compared (CheckFolder).
void RequireBaselineFile(const std::string& path);

/// The regression check of an experiment folder.
struct FolderCheck {
  size_t rows = 0;                    ///< Summary rows of the folder.
  std::vector<std::string> failures;  ///< CheckBaseline's messages; empty when the check passes.
};

/// Checks the held rates of the experiment folder @p dir (SummarizeFolder,
/// from its trials.csv) against the baseline JSON @p baseline
/// (RequireBaselineFile, then CheckBaseline), the same for an unsharded
/// run and a merged folder.
FolderCheck CheckFolder(const std::string& dir, const std::string& baseline);

}  // namespace trigrasp::experiment
