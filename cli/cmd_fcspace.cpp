/// `trigrasp fcspace`: the discrete force-closure space by brute force (every
/// sample triple, exact test), the ground truth T_pn is measured against.

#include "commands.hpp"
#include "input.hpp"

#include "trigrasp/planner/atomic_file.hpp"
#include "trigrasp/planner/fc_space.hpp"
#include "trigrasp/planner/text.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace trigrasp::cli {
namespace {

struct FcSpaceArgs {
  std::string object_path;
  std::string mu_text;
  int threads = 1;
  std::string json_path;
};

double Share(std::int64_t part, std::int64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

void RunFcSpace(const FcSpaceArgs& args) {
  const double mu = ParseMu(args.mu_text);
  const Object object = LoadObject(args.object_path);
  std::string label = std::filesystem::path(args.object_path).stem().string();
  if (label.empty()) label = args.object_path;
  const FcSpace space = ComputeFcSpace(object, mu, args.threads);
  const double fc_share = Share(space.fc_triples, space.triples);
  const double pair_share = Share(space.pairs_admitting, space.pairs);

  if (args.json_path != "-") {
    std::ostringstream out;
    out << "trigrasp fcspace: " << label << " (" << args.object_path << "), N = " << space.n
        << " points, mu = " << mu << ", threads = " << args.threads << "\n";
    const std::string time_buf = Fixed(space.seconds * 1e3, 3) + " ms";
    out << "  triples                      " << space.triples << "\n"
        << "  force-closure triples        " << space.fc_triples << " (" << Percent(fc_share, 2) << ")\n"
        << "  pairs                        " << space.pairs << "\n"
        << "  pairs admitting a third      " << space.pairs_admitting << " (" << Percent(pair_share, 2) << ")\n"
        << "  time                         " << time_buf << "\n";
    std::cout << out.str() << std::flush;
  }
  if (!args.json_path.empty()) {
    nlohmann::ordered_json j;
    j["object"] = label;
    j["source"] = args.object_path;
    j["points"] = space.n;
    j["mu"] = mu;
    j["threads"] = args.threads;
    j["triples"] = space.triples;
    j["fc_triples"] = space.fc_triples;
    j["fc_triple_share"] = fc_share;
    j["pairs"] = space.pairs;
    j["pairs_admitting"] = space.pairs_admitting;
    j["pairs_admitting_share"] = pair_share;
    j["seconds"] = std::round(space.seconds * 1e9) / 1e9;
    WriteFileAtomic(args.json_path, j.dump(2) + "\n");
  }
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
