/// `trigrasp fcspace`: the discrete force-closure space by brute force (every
/// sample triple, exact test), the ground truth T_pn is measured against
/// (the report is fc_space_report.hpp's).

#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner_report/fc_space_report.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/option_values.hpp"
#include "trigrasp/support/parallel.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct FcSpaceArgs {
  ObjectOption object;  // --object and its silhouette options
  std::string mu_text;
  int threads = 1;
  std::string json_path;
};

void RunFcSpace(const FcSpaceArgs& args) {
  const double mu = ParsePositiveNumber("--mu", args.mu_text);
  CheckThreads(args.threads);
  const int threads = ResolveThreads(args.threads);
  const Object object = ReadObjectOption(args.object);
  const FcSpace space = ComputeFcSpace(object, mu, threads);
  const FcSpaceRequest request{ObjectFileLabel(args.object.path), args.object.path, threads};
  if (args.json_path != "-") std::cout << FormatFcSpaceReport(space, request) << std::flush;
  if (!args.json_path.empty()) WriteFileAtomic(args.json_path, FormatFcSpaceJson(space, request));
}

}  // namespace

void RegisterFcSpace(CLI::App& app) {
  auto args = std::make_shared<FcSpaceArgs>();
  CLI::App* cmd = app.add_subcommand("fcspace", "brute-force discrete force-closure space (all sample triples)");
  AddObjectMuOptions(cmd, args->object, args->mu_text, kPlannerObjectMu);
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores; the counts do not depend on it)");
  cmd->add_option("--json", args->json_path, "write the counts as JSON to PATH ('-' = stdout, table suppressed)");
  cmd->callback([args] { RunFcSpace(*args); });
}

}  // namespace trigrasp::cli
