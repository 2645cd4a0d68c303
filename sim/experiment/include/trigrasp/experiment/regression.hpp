#pragma once
/// @file regression.hpp
/// CI regression on held rates: a committed baseline of counts and a
/// one-sided two-proportion z-test per row.

#include "trigrasp/experiment/report.hpp"

#include <string>
#include <vector>

namespace trigrasp::experiment {

/// One-sided p-value of the pooled two-proportion z-test for the
/// hypothesis that the new rate is lower than the old one:
/// z = (p_old - p_new) / sqrt(p (1 - p) (1/n_old + 1/n_new)), p pooled,
/// p-value = 1 - Phi(z). 1 when either count is zero or the pooled rate is
/// 0 or 1 (no evidence of a drop).
double OneSidedDropPValue(long long held_old, long long n_old, long long held_new, long long n_new);

/// Writes the baseline JSON: every row's name, held and valid counts, and
/// alpha (the significance level CheckBaseline uses).
void WriteBaseline(const std::vector<SummaryRow>& rows, const std::string& path, double alpha = 0.01);

/// Compares @p rows with the baseline at @p path. Returns one message per
/// failure: a row of the baseline missing from rows, or a drop with p-value
/// below the baseline's alpha, naming the row and the old and new rates.
/// Empty when everything passes. Throws InputError for an unreadable or
/// malformed baseline.
std::vector<std::string> CheckBaseline(const std::vector<SummaryRow>& rows, const std::string& path);

}  // namespace trigrasp::experiment
