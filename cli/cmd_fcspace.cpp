/// `trigrasp fcspace`: the discrete force-closure space by brute force (every
/// sample triple, exact test), the ground truth T_pn is measured against
/// (the report is fc_space_report.hpp's).

#include "commands.hpp"
#include "input.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/fc_space_report.hpp"
#include "trigrasp/planner/object_io.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace trigrasp::cli {
namespace {

struct FcSpaceArgs {
  std::string object_path;
  std::string mu_text;
  int threads = 1;
  std::string json_path;
};

void RunFcSpace(const FcSpaceArgs& args) {
  const double mu = ParseMu(args.mu_text);
  const Object object = LoadObject(args.object_path);
  const FcSpace space = ComputeFcSpace(object, mu, args.threads);
  const FcSpaceRequest request{ObjectFileLabel(args.object_path), args.object_path, args.threads};
  if (args.json_path != "-") std::cout << FormatFcSpaceReport(space, request) << std::flush;
  if (!args.json_path.empty()) WriteFileAtomic(args.json_path, FormatFcSpaceJson(space, request));
}

}  // namespace

void RegisterFcSpace(CLI::App& app) {
  auto args = std::make_shared<FcSpaceArgs>();
  CLI::App* cmd = app.add_subcommand("fcspace", "brute-force discrete force-closure space (all sample triples)");
  cmd->add_option("--object", args->object_path, "object CSV (x,y or x,y,theta)")->required();
  cmd->add_option("--mu", args->mu_text, "friction coefficient, > 0")->required();
  cmd->add_option("--threads", args->threads, "worker threads (the counts do not depend on it)")
      ->check(PositiveInteger());
  cmd->add_option("--json", args->json_path, "write the counts as JSON to PATH ('-' = stdout, table suppressed)");
  cmd->callback([args] { RunFcSpace(*args); });
}

}  // namespace trigrasp::cli
