#pragma once
/// @file demo.hpp
/// `trigrasp demo`'s experiment: the paper's spec (paper.toml, compiled into
/// the program) on the two objects of it built into the program - the
/// paper's Example 1 (ellipse40) and blob223, an Example-2-like irregular
/// object from the committed generator - with the planners' arms at no
/// positioning error and at the plots' error, at the plots' magnitude.

#include "trigrasp/experiment/report.hpp"
#include "trigrasp/experiment/spec.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace trigrasp::experiment {

/// @p toml without its [[objects]] blocks that name a silhouette PNG (the
/// MPEG-7 set is not built in); every other line as written. A block runs
/// from its [[objects]] line to the next table header that is not one of
/// its own sub-tables ([[objects.NAME]]).
std::string WithoutSilhouetteObjects(const std::string& toml);

/// Writes every scenario object (MakeScenarioObjects) into @p scratch
/// /objects and returns the spec @p paper_toml (named "paper.toml (built
/// in)", its object files resolved from @p scratch/experiments) as the demo
/// runs it: WithoutSilhouetteObjects, named "demo", @p trials per cell, run
/// seed @p seed, in @p engines, only the arms that use a planner, at
/// positioning errors 0 and plot_error and at plot_magnitude. Throws what
/// ParseSpec throws.
ExperimentSpec MakeDemoSpec(const std::string& paper_toml, const std::filesystem::path& scratch, int trials,
                            std::uint64_t seed, const std::vector<std::string>& engines);

/// What demo prints of the report @p report a run wrote (RunStats::report):
/// table1.md, a blank line, then table2.md, as written. Throws
/// std::invalid_argument when the report lacks one of them.
std::string DemoTables(const Report& report);

/// A folder removed with all it holds when this goes out of scope (the
/// demo's scratch folder).
struct TemporaryFolder {
  std::filesystem::path path;
  TemporaryFolder() = default;
  explicit TemporaryFolder(std::filesystem::path p) : path(std::move(p)) {}
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  ~TemporaryFolder();
};

}  // namespace trigrasp::experiment
