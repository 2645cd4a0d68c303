#pragma once
/// @file statistics.hpp
/// Counting statistics and reproducible per-trial seeds.

#include <cstdint>
#include <utility>

namespace trigrasp::sim {

/// Wilson score interval for @p successes out of @p trials at z (1.96 for
/// 95%). Returns {0, 1} for zero trials.
std::pair<double, double> WilsonInterval(long long successes, long long trials, double z = 1.959963984540054);

/// One step of SplitMix64 (Steele, Lea, Flood 2014): a bijective mixer.
std::uint64_t SplitMix64(std::uint64_t x);

/// The seed of trial @p index in stream @p stream of a run seeded by
/// @p run_seed: independent of the order trials run in (and so of threads).
std::uint64_t TrialSeed(std::uint64_t run_seed, std::uint64_t stream, std::uint64_t index);

}  // namespace trigrasp::sim
