/// `trigrasp plan`: T_pn and certified independent regions for one object,
/// printed as a table like the paper's Section IV, optionally as JSON and as
/// figures like Fig. 5, 6/9 and 7/10 (the report is plan_report.hpp's).

#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/optimal_regions.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/planner_report/plan_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::cli {
namespace {

struct PlanArgs {
  ObjectOption object;  // --object and its silhouette options
  std::string mu_text;
  std::string method = "optimal";
  // --grasps, --cells, --min-quality, --budget, --threads; the T_pn table
  // and figures need the partition whatever the method.
  PlannerOptions planner{.with_partition = true, .threads = 0};
  std::string json_path;
  std::string svg_dir;
};

void RunPlan(const PlanArgs& args) {
  const double mu = ParsePositiveNumber("--mu", args.mu_text);
  const Object object = ReadObjectOption(args.object);
  const PlannerOptions& options = args.planner;
  const Plan plan = MakeRegionPlanner(args.method)->Run(object, mu, options);

  const PlanRequest request{ObjectFileLabel(args.object.path), args.object.path, options.max_grasps, options.max_cells,
                            options.node_budget};
  std::vector<std::pair<std::string, std::string>> files;
  if (!args.svg_dir.empty()) files = RenderPlanFigures(object, plan, request, args.svg_dir);
  if (!args.json_path.empty()) files.emplace_back(args.json_path, FormatPlanJson(object, plan, request));
  WriteFilesAtomic(std::move(files));
  if (args.json_path != "-") std::cout << FormatPlanReport(object, plan, request) << std::flush;
}

}  // namespace

void RegisterPlan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan",
                                     "T_pn partition and certified independent regions: the optimal planner (default) "
                                     "or the paper's Algorithm 2, with certified arcs");
  AddObjectMuOptions(cmd, args->object, args->mu_text, kPlannerObjectMu);
  AddMethodOption(cmd, args->method, "planner: optimal (default; largest certified regions) or paper (Algorithm 2)");
  cmd->add_option("--grasps", args->planner.max_grasps, "grasps to return, best first (default 3; 0: T_pn only)")
      ->check(NonNegativeInteger());
  cmd->add_option("--cells", args->planner.max_cells,
                  "paper: cells of maximum C that Algorithm 2 is applied to (default 8)")
      ->check(PositiveInteger());
  cmd->add_option("--min-quality", args->planner.min_quality,
                  "every triple of a grasp has a Ferrari-Canny quality >= Q (default 0: plain force closure)")
      ->check(NonNegativeReal());
  cmd->add_option("--budget", args->planner.node_budget,
                  "optimal, above " + std::to_string(OptimalRegionOptions{}.exact_max_points) +
                      " points: block triples each start box's search may decide before it returns its best with a "
                      "gap (default " +
                      std::to_string(PlannerOptions{}.node_budget) +
                      "; 0: no limit; up to that size the search is exact and takes none)")
      ->check(NonNegativeInteger());
  cmd->add_option("--threads", args->planner.threads,
                  "workers: each grasp's arc certificate runs beside the search for the next, and above " +
                      std::to_string(OptimalRegionOptions{}.exact_max_points) +
                      " points the start boxes grow side by side (default 0: every core; the plan is the same for "
                      "every value)")
      ->check(NonNegativeInteger());
  cmd->add_option("--json", args->json_path, "write the result as JSON to PATH ('-' = stdout, table suppressed)");
  cmd->add_option("--svg", args->svg_dir, "write the figures ppn.svg, tpn.svg and regions-R.svg to DIR");
  cmd->callback([args] { RunPlan(*args); });
}

}  // namespace trigrasp::cli
