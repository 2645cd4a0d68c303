#pragma once
/// @file options.hpp
/// What the subcommands register the same way: CLI11 checks of counts and
/// amounts whose messages state the rule and the value, and the groups of
/// options several commands take (the values themselves are checked by the
/// libraries: option_values.hpp, sim::JudgeOptions).

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/silhouette/silhouette.hpp"
#include "trigrasp/sim_report/judge_report.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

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
inline constexpr ObjectMuHelp kPlannerObjectMu{"object CSV (x,y or x,y,theta) or silhouette PNG",
                                               "friction coefficient, > 0"};
/// simulate and validate.
inline constexpr ObjectMuHelp kPhysicsObjectMu{"Object CSV file or silhouette PNG", "Friction coefficient (> 0)"};

/// The --object of a command and, for a silhouette PNG, how it is imported
/// (--points, --invert, --allow-border, as import-silhouette and specs do).
struct ObjectOption {
  std::string path;
  SilhouetteOptions silhouette;
  std::vector<CLI::Option*> png_only;  ///< The options that apply to a PNG only.
};

/// Registers the required --object FILE and --mu MU (kept as text, read by
/// ReadObjectOption and ParsePositiveNumber), and the silhouette options.
inline void AddObjectMuOptions(CLI::App* cmd, ObjectOption& object, std::string& mu_text, const ObjectMuHelp& help) {
  cmd->add_option("--object", object.path, help.object)->required();
  cmd->add_option("--mu", mu_text, help.mu)->required();
  object.png_only = {cmd->add_option("--points", object.silhouette.points, "PNG object: samples of its outline")
                         ->capture_default_str(),
                     cmd->add_flag("--invert", object.silhouette.invert,
                                   "PNG object: the object is the side that holds most of the image border"),
                     cmd->add_flag("--allow-border", object.silhouette.allow_border,
                                   "PNG object: trace an object that touches the image border (cut by the edge)")};
}

/// The object of --object: a .png is imported as a silhouette (and what was
/// taken is said on stderr), anything else read as an object CSV. Throws
/// InputError for a silhouette option given with a CSV and for everything
/// ReadObjectCsv and ImportSilhouetteTrace reject.
inline Object ReadObjectOption(const ObjectOption& object) {
  std::string ext = std::filesystem::path(object.path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") {
    const ImportedSilhouette imported = ImportSilhouetteTrace(object.path, object.silhouette);
    std::cerr << "trigrasp: " << object.path << ": " << SilhouetteSummary(imported) << "\n";
    Object o = imported.object;
    o.name = ObjectFileLabel(object.path);
    return o;
  }
  for (const CLI::Option* o : object.png_only) {
    if (o->count() > 0) throw InputError(o->get_name() + " applies to a silhouette PNG only, not to " + object.path);
  }
  return ReadObjectCsv(object.path);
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

/// Levenshtein distance between @p a and @p b (insertions, deletions and
/// substitutions of one character each cost 1).
inline size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// Throws CLI::ParseError "unknown option --objects; did you mean
/// --object?" for the first `--name` (or `--name=value`) of @p args that
/// @p cmd does not take, suggesting its own long option nearest by
/// EditDistance when within a third of the name's length (at least 2). An
/// argument after `--` is a value and is not checked.
inline void CheckOptionNames(const CLI::App& cmd, const std::vector<std::string>& args) {
  for (const std::string& arg : args) {
    if (arg == "--") return;
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
    const std::string name = arg.substr(2, arg.find('=') == std::string::npos ? std::string::npos : arg.find('=') - 2);
    if (name == "help" || cmd.get_option_no_throw("--" + name) != nullptr) continue;
    std::string best;
    size_t best_distance = std::max<size_t>(2, name.size() / 3) + 1;
    for (const CLI::Option* o : cmd.get_options()) {
      for (const std::string& known : o->get_lnames()) {
        const size_t d = EditDistance(name, known);
        if (d < best_distance) {
          best_distance = d;
          best = known;
        }
      }
    }
    std::string message = "unknown option --" + name + " for " + cmd.get_name();
    message += best.empty() ? "; see " + cmd.get_name() + " --help" : "; did you mean --" + best + "?";
    throw CLI::ParseError(message, CLI::ExitCodes::ExtrasError);
  }
}

}  // namespace trigrasp::cli
