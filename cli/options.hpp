#pragma once
/// @file options.hpp
/// What the subcommands register the same way: CLI11 checks of counts and
/// amounts whose messages state the rule and the value, and the groups of
/// options several commands take (the values themselves are checked by the
/// libraries: option_values.hpp, sim::JudgeOptions).

#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/sim/judge_report.hpp"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace trigrasp::cli {

/// CLI11 checks of counts and amounts with a message that states the rule
/// and the value ("must be an integer >= 1, got '0'"); CLI11's own
/// PositiveNumber prints its internal range instead.
inline CLI::Validator IntegerAtLeast(long long least) {
  return CLI::Validator(
      [least](std::string& text) -> std::string {
        long long v = 0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || ptr != text.data() + text.size() || v < least) {
          return "must be an integer >= " + std::to_string(least) + ", got '" + text + "'";
        }
        return {};
      },
      "INT>=" + std::to_string(least));
}
inline CLI::Validator PositiveInteger() { return IntegerAtLeast(1); }
inline CLI::Validator NonNegativeInteger() { return IntegerAtLeast(0); }

/// A finite real >= 0.
inline CLI::Validator NonNegativeReal() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v) || !(v >= 0.0)) {
          return "must be a finite number >= 0, got '" + text + "'";
        }
        return {};
      },
      "REAL>=0");
}

/// The help lines of --object and --mu in the wording of a command family.
struct ObjectMuHelp {
  const char* object;
  const char* mu;
};
/// plan and fcspace.
inline constexpr ObjectMuHelp kPlannerObjectMu{"object CSV (x,y or x,y,theta)", "friction coefficient, > 0"};
/// simulate and validate.
inline constexpr ObjectMuHelp kPhysicsObjectMu{"Object CSV file", "Friction coefficient (> 0)"};

/// Registers the required --object FILE and --mu MU (kept as text, read by
/// ReadObjectCsv and ParsePositiveNumber).
inline void AddObjectMuOptions(CLI::App* cmd, std::string& object_path, std::string& mu_text,
                               const ObjectMuHelp& help) {
  cmd->add_option("--object", object_path, help.object)->required();
  cmd->add_option("--mu", mu_text, help.mu)->required();
}

/// Registers --method, one of RegionPlannerNames().
inline void AddMethodOption(CLI::App* cmd, std::string& method, const std::string& help) {
  cmd->add_option("--method", method, help)->check(CLI::IsMember(RegionPlannerNames()));
}

/// Registers the judge's --seed, --threads, --triples, --threshold-triples
/// and --vertex-triples (judge, cross-engine), each count's help after
/// @p prefix; their defaults are @p judge's.
inline void AddJudgeOptions(CLI::App* cmd, sim::JudgeOptions& judge, const std::string& prefix) {
  cmd->add_option("--seed", judge.seed, "Run seed");
  cmd->add_option("--threads", judge.threads, "Threads (0: all cores)");
  cmd->add_option("--triples", judge.triples, prefix + "(b) random triples per object");
  cmd->add_option("--threshold-triples", judge.threshold_triples, prefix + "(c) triples per object");
  cmd->add_option("--vertex-triples", judge.vertex_triples, prefix + "(d) vertex triples per object");
}

}  // namespace trigrasp::cli
