// Hostile input for every command that reads files or numbers from a user:
// each case runs the built program (TRIGRASP_CLI_PATH) and expects exit 2,
// exactly one line on stderr made of printable ASCII (raw bytes from the
// input escaped as \xNN by InputError, a NUL included) that matches the case's pattern, nothing on stdout
// and no file left behind in the case's directory. Out-of-range values are
// refused with their bound, before any work: never exit 3, a hang or a
// huge allocation. Each case is well under a second.

#include "support/engine_test.hpp"
#include "support/files.hpp"
#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/protocol.hpp"

#include "support/png_writer.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <ostream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifndef TRIGRASP_CLI_PATH
#error "TRIGRASP_CLI_PATH must name the trigrasp executable"
#endif

namespace trigrasp {
namespace {

namespace fs = std::filesystem;
using trigrasp::testing::Quote;
using trigrasp::testing::Slurp;
using trigrasp::testing::Spit;

// A file of @p size bytes that takes no disk space (a hole).
void Sparse(const fs::path& p, std::uintmax_t size) {
  Spit(p, "");
  fs::resize_file(p, size);
}

std::string EllipseCsv() { return FormatObjectCsv(MakeEllipse(40, 1, 3)); }

// A comb of @p teeth teeth (every edge overlaps every other in x), closed on
// the right; with @p cross, one tip is pushed past its neighbour's edge.
std::string SawtoothCsv(int teeth, bool cross) {
  std::ostringstream s;
  s << "x,y\n";
  for (int i = 0; i < teeth; ++i) {
    const double tip = 2.0 * i + 1.0 + (cross && i == teeth / 2 ? 3.0 : 0.0);
    s << "0," << 2 * i << "\n1," << tip << "\n";
  }
  s << "3," << 2 * teeth - 1 << "\n3,-1\n";
  return s.str();
}

std::string Spec(const std::string& body) {
  return "name = \"h\"\nseed = 1\ntrials = 1\n[[objects]]\nfile = \"ellipse.csv\"\n"
         "[matrix]\nmu = [0.5]\nmethods = [\"regions\"]\nposition_error = [0.0]\nmagnitude = [0.05]\n"
         "engines = [\"box2d\"]\n" +
         body;
}

/// One hostile case: the files it needs, the arguments ("@" stands for the
/// case's directory) and the pattern its one stderr line must match.
struct Case {
  std::string name;                                ///< Test name.
  std::function<void(const fs::path& dir)> files;  ///< Writes the inputs.
  std::vector<std::string> args;                   ///< Arguments after the program.
  std::string pattern;                             ///< Regex on the stderr line.
};

// Names a case in test listings (not its bytes).
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

void NoFiles(const fs::path&) {}
void Ellipse(const fs::path& d) { Spit(d / "ellipse.csv", EllipseCsv()); }
auto Text(const std::string& name, const std::string& text) {
  return [name, text](const fs::path& d) { Spit(d / name, text); };
}
auto Png(const std::string& name, const std::function<std::string()>& bytes) {
  return [name, bytes](const fs::path& d) { Spit(d / name, bytes()); };
}
auto SpecFile(const std::string& body) {
  return [body](const fs::path& d) {
    Ellipse(d);
    Spit(d / "spec.toml", Spec(body));
  };
}
std::string SmallPng() { return testing::WriteGreyPng(4, 4, std::vector<std::uint8_t>(16, 255)); }

std::vector<std::string> Simulate(std::vector<std::string> extra) {
  std::vector<std::string> a = {"simulate",   "--object",  "@/ellipse.csv", "--mu",      "0.5",
                                "--contacts", "1.5,14,27", "--json",        "@/out.json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
std::vector<std::string> Validate(std::vector<std::string> extra, const std::string& trials = "1") {
  std::vector<std::string> a = {"validate", "--object", "@/ellipse.csv", "--mu",  "0.5",      "--trials",
                                trials,     "--json",   "@/out.json",    "--csv", "@/out.csv"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
std::vector<std::string> Plan(const std::string& object) {
  return {"plan", "--object", "@/" + object, "--mu", "0.3", "--json", "@/out.json", "--svg", "@/figs"};
}
std::vector<std::string> Experiment() { return {"experiment", "@/spec.toml", "--out", "@/run", "--quiet"}; }
std::vector<std::string> Import(const std::string& png, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"import-silhouette", "--png", "@/" + png, "--out", "@/out.csv"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> Judge(std::vector<std::string> extra) {
  std::vector<std::string> a = {"judge", "--out", "@/judge", "--objects-dir", "@/none"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
std::vector<std::string> CrossEngine(std::vector<std::string> extra, const std::string& objects_dir = "@/none") {
  std::vector<std::string> a = {"cross-engine", "--out", "@/cross", "--objects-dir", objects_dir};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// A one-cell experiment folder, written by hand so that each merge case
// differs from a folder that merges (MergeOfTheHandWrittenFolderSucceeds)
// by one fault: experiment.json, planning.json and the cell file c1.csv.
const char* const kFingerprint = "0123456789abcdef";
std::string MetaJson(const std::string& id = "c1", const std::string& object = "e") {
  return R"({"format": "trigrasp-experiment-1", "seed": 1, "trials_per_cell": 2, "cells": [{"id": ")" + id +
         R"(", "object": ")" + object +
         R"(", "mu": "0.5", "method": "regions", "position_error": "region", "magnitude": "0.05", "engine": "box2d", )"
         R"("fingerprint": ")" +
         kFingerprint +
         R"("}], "objects": [], "matrix": {"mu": [0.5], "methods": ["regions"], )"
         R"("position_error": [0.0], "magnitude": [0.05], "engines": ["box2d"]}, "engines": [{"name": "box2d", "version": "2.4.1"}], )"
         R"("report": {"plot_magnitude": 0.05, "plot_error": 0.0}})";
}
const char* const kPlanningJson = R"([{"object": "e", "mu": "0.5", "samples": 40, "grasps": []}])";
std::string TrialRow(int trial) {
  // After max_rotation_deg, 15 empty fields: held_by_direction, the two
  // breaking columns (no sweep), the note and the 11 metric columns (a back
  // end without contacts).
  return "e,0.5,regions,region,0,0.05,box2d," + std::to_string(trial) + ",7,1.0,14.0,27.0,ok,1,1,26,26,0.001,0.1" +
         std::string(15, ',') + "\n";
}
std::string CellFile(const std::string& rows = TrialRow(1) + TrialRow(2)) {
  return experiment::FormatCellFile(std::string("# fingerprint=") + kFingerprint + "\n", rows);
}
auto MergeFolder(const std::string& meta, const std::string& planning = kPlanningJson,
                 const std::string& cell = CellFile()) {
  return [=](const fs::path& d) {
    fs::create_directories(d / "a" / "cells");
    Spit(d / "a" / "experiment.json", meta);
    Spit(d / "a" / "planning.json", planning);
    Spit(d / "a" / "cells" / "c1.csv", cell);
  };
}
std::vector<std::string> Merge() { return {"merge", "@/a", "--out", "@/merged"}; }

const std::vector<Case>& Cases() {
  static const std::vector<Case> cases = {
      // plan: the object reader.
      {"PlanBinaryHeader", Text("bin.csv", std::string("\x01\xfe\x1b[2Jx,y\n0,0\n", 14)), Plan("bin.csv"),
       R"(bin\.csv:1: expected a header .*'\\x01\\xfe\\x1b\[2Jx,y')"},
      {"PlanCarriageReturnsOnly", Text("cr.csv", "x,y\r0,0\r1,0\r"), Plan("cr.csv"),
       R"(cr\.csv:1: expected a header .*x,y\\x0d0,0)"},
      {"PlanNulInValue",
       Text("nul.csv", std::string("x,y\n0,0\n1,\0"
                                   "0\n",
                                   12)),
       Plan("nul.csv"), R"(nul\.csv:3: cannot parse y value '\\x000')"},
      {"PlanNewlineInFileName", NoFiles, Plan("no\nsuch\xff.csv"), R"(no\\x0asuch\\xff\.csv: cannot open object file)"},
      {"PlanDirectory", [](const fs::path& d) { fs::create_directory(d / "dir.csv"); }, Plan("dir.csv"),
       R"(dir\.csv: is a directory)"},
      {"PlanFileOverTheSizeBound", [](const fs::path& d) { Sparse(d / "huge.csv", (256ULL << 20) + 1); },
       Plan("huge.csv"), R"(huge\.csv: file of 268435457 bytes is over the bound of 268435456)"},
      {"PlanTooManyPoints",
       [](const fs::path& d) {
         std::string s = "x,y\n";
         s.reserve(8 * 1000002);
         for (int i = 0; i <= 1000000; ++i) s += std::to_string(i % 997) + "," + std::to_string(i / 997) + "\n";
         Spit(d / "many.csv", s);
       },
       Plan("many.csv"), R"(many\.csv:1000002: more than 1000000 points \(the bound on object size\))"},
      {"PlanSawtoothThatCrossesItself", Text("saw.csv", SawtoothCsv(5000, true)), Plan("saw.csv"),
       R"(saw\.csv: the boundary crosses itself: edge [0-9]+-[0-9]+ meets edge [0-9]+-[0-9]+)"},
      {"PlanMuOutOfRange",
       Ellipse,
       {"plan", "--object", "@/ellipse.csv", "--mu", "1e400", "--json", "@/out.json"},
       R"(--mu '1e400' is not)"},
      // simulate: magnitudes, directions and contacts.
      {"SimulateMagnitudeOverflowsFloat", Ellipse, Simulate({"--magnitude", "1e38"}),
       R"(disturbance magnitude must be in \[0, 1000\] .*got 1e\+38)"},
      {"SimulateMagnitude1e308InBullet", Ellipse, Simulate({"--magnitude", "1e308", "--engine", "bullet"}),
       R"(disturbance magnitude must be in \[0, 1000\])"},
      {"SimulateMagnitude1e200", Ellipse, Simulate({"--magnitude", "1e200"}), R"(must be in \[0, 1000\])"},
      {"SimulateMagnitudeJustOverTheBound", Ellipse, Simulate({"--magnitude", "1000.5"}),
       R"(must be in \[0, 1000\] .*got 1000\.5)"},
      {"SimulateMagnitudeNan", Ellipse, Simulate({"--magnitude", "nan"}), R"(--magnitude 'nan' is not finite)"},
      {"SimulateMagnitudeNegativeZero", Ellipse, Simulate({"--magnitude", "-0"}),
       R"(--magnitude '-0' must be greater than 0)"},
      {"SimulateTwoBillionDirections", Ellipse, Simulate({"--directions", "2000000000"}),
       R"(at most 1000 disturbance directions, got 2000000000)"},
      {"SimulateDirectionsOverInt", Ellipse, Simulate({"--directions", "99999999999"}), R"(--directions)"},
      {"SimulateTrailingComma",
       Ellipse,
       {"simulate", "--object", "@/ellipse.csv", "--mu", "0.5", "--contacts", "12.5,27,34,", "--json", "@/out.json"},
       R"(--contacts '12\.5,27,34,': need exactly three positions)"},
      {"SimulateLeadingComma",
       Ellipse,
       {"simulate", "--object", "@/ellipse.csv", "--mu", "0.5", "--contacts", ",12.5,27", "--json", "@/out.json"},
       R"(--contacts position 1 '' is not a number)"},
      {"SimulateBinaryContact",
       Ellipse,
       {"simulate", "--object", "@/ellipse.csv", "--mu", "0.5", "--contacts", "1\x7f,14,27", "--json", "@/out.json"},
       R"(--contacts position 1 '1\\x7f' is not a number)"},
      {"SimulateBinaryObjectHeader", Text("ellipse.csv", "\xef\xbb\xbfx,y\n0,0\n"), Simulate({}),
       R"(ellipse\.csv:1: expected a header .*'\\xef\\xbb\\xbfx,y')"},
      // validate: trials and magnitudes, before any planning.
      {"ValidateZeroTrials", Ellipse, Validate({}, "0"), R"(--trials 0 must be at least 1)"},
      {"ValidateTrialsOverTheBound", Ellipse, Validate({}, "10000001"),
       R"(--trials 10000001 must be at most 10000000)"},
      {"ValidateTrialsOverLongLong", Ellipse, Validate({}, "99999999999999999999999"), R"(--trials)"},
      {"ValidateMagnitudeOverflowsFloat", Ellipse, Validate({"--magnitude", "1e38"}),
       R"(disturbance magnitude must be in \[0, 1000\])"},
      {"ValidateMagnitudeInfinite", Ellipse, Validate({"--magnitude", "inf"}), R"(--magnitude 'inf' is not finite)"},
      {"ValidateNegativeThreads", Ellipse, Validate({"--threads", "-1"}), R"(--threads -1 must be >= 0)"},
      {"ValidateUnknownEngine", Ellipse, Validate({"--engine", "\x1b]0;pwned\x07"}),
       R"(unknown engine '\\x1b\]0;pwned\\x07')"},
      // experiment: the protocol bounds through a spec.
      {"ExperimentTinyTimeStep", SpecFile("[protocol]\ntime_step = 1e-300\n"), Experiment(),
       R"(settle time / time step = 5e\+299 steps, at most 100000)"},
      {"ExperimentStepsJustOverTheBound", SpecFile("[protocol]\ntime_step = 1e-5\nsettle_time = 1.5\n"), Experiment(),
       R"(settle time / time step = 150000 steps, at most 100000)"},
      {"ExperimentHugeSettleTime", SpecFile("[protocol]\nsettle_time = 1e300\n"), Experiment(),
       R"(settle time must be in \(0, 60\] s, got 1e\+300)"},
      {"ExperimentHugeHoldTime", SpecFile("[protocol]\nhold_time = 1e300\n"), Experiment(),
       R"(hold time must be in \(0, 60\] s, got 1e\+300)"},
      {"ExperimentTooManyDirections", SpecFile("[protocol]\ndirections = 5000\n"), Experiment(),
       R"(at most 1000 disturbance directions, got 5000)"},
      {"ExperimentTwoBillionDirections", SpecFile("[protocol]\ndirections = 2000000000\n"), Experiment(),
       R"(directions)"},
      {"ExperimentSolverIterations", SpecFile("[protocol]\nvelocity_iterations = 100000\n"), Experiment(),
       R"(velocity iterations must be in \[1, 1000\], got 100000)"},
      {"ExperimentStiffnessOverflows", SpecFile("[protocol]\nstiffness_per_grip = 1e300\n"), Experiment(),
       R"(stiffness per grip must be in \(0, 1e6\])"},
      {"ExperimentBinarySpec", Text("spec.toml", std::string("name = \"\x01\x02\"\n\xff\xfe", 13)), Experiment(),
       R"(spec\.toml:[0-9]+: )"},
      {"ExperimentBinaryObject",
       [](const fs::path& d) {
         Spit(d / "ellipse.csv", "\x80\x81,\x82\n");
         Spit(d / "spec.toml", Spec(""));
       },
       Experiment(), R"(\\x80\\x81,\\x82)"},
      // merge: folders that are not experiment outputs.
      {"MergeMissingFolders",
       NoFiles,
       {"merge", "@/a", "@/b", "--out", "@/merged"},
       R"(a: not an experiment output \(no experiment\.json\))"},
      {"MergeControlCharactersInName",
       [](const fs::path& d) { fs::create_directory(d / "s\x1b[1m"); },
       {"merge", "@/s\x1b[1m", "--out", "@/merged"},
       R"(s\\x1b\[1m: not an experiment output)"},
      {"MergeDifferentShards",
       [](const fs::path& d) {
         for (const char* s : {"a", "b"}) {
           fs::create_directory(d / s);
           Spit(d / s / "experiment.json", std::string("{\"shard\": \"") + s + "\"}");
           Spit(d / s / "planning.json", "{}");
         }
       },
       {"merge", "@/a", "@/b", "--out", "@/merged"},
       R"(b: experiment\.json or planning\.json differs from)"},
      // merge: corrupt or truncated files of a folder, refused before any output.
      {"MergeTruncatedExperimentJson", MergeFolder(MetaJson().substr(0, 80)), Merge(),
       R"(a/experiment\.json: not valid JSON \(parse error at line 1, column 81: .*unexpected end of input)"},
      {"MergeBinaryExperimentJson", MergeFolder(std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16)), Merge(),
       R"(a/experiment\.json: not valid JSON \(parse error)"},
      {"MergeExperimentJsonWithoutCells", MergeFolder(R"({"trials_per_cell": 2})"), Merge(),
       R"(a/experiment\.json: key 'cells' not found)"},
      {"MergeTrialsPerCellNotAnInteger", MergeFolder(R"({"trials_per_cell": 1e300, "cells": []})"), Merge(),
       R"(a/experiment\.json: trials_per_cell must be an integer, got number)"},
      {"MergeSeedNotAnInteger",
       MergeFolder(std::regex_replace(MetaJson(), std::regex(R"("seed": 1)"), R"("seed": -1e300)")), Merge(),
       R"(a/experiment\.json: seed must be an integer >= 0, got -1e\+300)"},
      {"MergeCellIdLeavesTheFolder", MergeFolder(MetaJson("../../../escape")), Merge(),
       R"(a/experiment\.json: cell id '\.\./\.\./\.\./escape' cannot be a file name)"},
      {"MergeCellLabelWithASlash", MergeFolder(MetaJson("c1", "../../plot")), Merge(),
       R"(a/experiment\.json: cell object '\.\./\.\./plot' cannot be a file name)"},
      {"MergeTruncatedPlanningJson", MergeFolder(MetaJson(), R"([{"object": "e", "mu": )"), Merge(),
       R"(a/planning\.json: not valid JSON \(parse error)"},
      {"MergePlanningJsonFieldOfTheWrongType",
       MergeFolder(MetaJson(), R"([{"object": "e", "mu": "0.5", "samples": "forty", "grasps": []}])"), Merge(),
       R"(a/planning\.json: samples must be an integer, got string)"},
      {"MergeShardMarkerOutOfRange",
       [](const fs::path& d) {
         MergeFolder(MetaJson())(d);
         Spit(d / "a" / "shard.json", R"({"k": 1e300, "n": 2})");  // get<int>() of it is undefined behaviour
       },
       Merge(), R"(a/shard\.json: not a shard marker)"},
      {"MergeTruncatedCellFile",
       MergeFolder(MetaJson(), kPlanningJson, CellFile().substr(0, CellFile().find(TrialRow(2)))), Merge(),
       R"(cell file .*a/cells/c1\.csv truncated: 1 of 2 rows, no end line)"},
      {"MergeCellFileWithAGoodChecksumAndAMalformedRow",
       MergeFolder(MetaJson(), kPlanningJson,
                   CellFile("e,0.5,\x01"
                            "bad\n" +
                            TrialRow(2))),
       Merge(), R"(cell file .*a/cells/c1\.csv has a malformed row: .*c1\.csv:3: expected 34 fields, got 3)"},
      // judge and cross-engine: counts over their bounds, bad objects, before any work.
      {"JudgeTriplesOverTheBound", NoFiles, Judge({"--triples", "100001"}),
       R"(--triples 100001 must be at most 100000)"},
      {"JudgeThresholdTriplesOverInt", NoFiles, Judge({"--threshold-triples", "3000000000"}),
       R"(--threshold-triples 3000000000 must be at most 100000)"},
      {"JudgeNegativeVertexTriples", NoFiles, Judge({"--vertex-triples", "-1"}),
       R"(--vertex-triples -1 must be at least 0)"},
      {"JudgeBinaryObject", Text("bad.csv", "\x1b[31mx,y\n"), Judge({"--objects", "@/bad.csv"}),
       R"(bad\.csv:1: expected a header .*\\x1b\[31mx,y)"},
      {"CrossEngineTriplesOverTheBound", NoFiles, CrossEngine({"--triples", "2000000000"}),
       R"(--triples 2000000000 must be at most 100000)"},
      {"CrossEngineValidateTrialsOverTheBound", NoFiles, CrossEngine({"--validate-trials", "10000001"}),
       R"(--validate-trials 10000001 must be at most 10000000)"},
      {"CrossEngineNegativeThresholdTriples", NoFiles, CrossEngine({"--threshold-triples", "-5"}),
       R"(--threshold-triples -5 must be at least 0)"},
      {"CrossEngineBadScenarioObject",
       [](const fs::path& d) {
         fs::create_directory(d / "objects");
         Spit(d / "objects" / "bad.csv", "x,y\n0,0\n1,0\n");
       },
       CrossEngine({}, "@/objects"), R"(bad\.csv: .*(points|at least))"},
      // import-silhouette: libpng, the size bound, the options.
      {"ImportHeaderClaims8192Squared", Png("big.png", [] { return testing::WithClaimedSize(SmallPng(), 8192, 8192); }),
       Import("big.png"), R"(big\.png: image size 8192 x 8192 is over the bound of 16384 pixels a side and 16777216)"},
      {"ImportHeaderClaimsHugeSides",
       Png("huge.png", [] { return testing::WithClaimedSize(SmallPng(), 0x7fffffff, 0x7fffffff); }), Import("huge.png"),
       R"(huge\.png: (image size|not a readable PNG))"},
      {"ImportOneRowTooWide", Png("wide.png", [] { return testing::WithClaimedSize(SmallPng(), 20000, 1); }),
       Import("wide.png"), R"(wide\.png: image size 20000 x 1 is over the bound)"},
      {"ImportNotAPng", Text("text.png", "x,y\n0,0\n"), Import("text.png"), R"(text\.png: not a readable PNG)"},
      {"ImportBinaryChunk",
       Png("chunk.png",
           [] {
             std::string p = SmallPng();
             p.replace(12, 4, std::string("\x01\xc8\x7f\x00", 4));  // IHDR's type
             return p;
           }),
       Import("chunk.png"), R"(chunk\.png: not a readable PNG \(libpng: )"},
      {"ImportBadCrc",
       Png("crc.png",
           [] {
             std::string p = SmallPng();
             p[30] = static_cast<char>(p[30] ^ 0x55);
             return p;
           }),
       Import("crc.png"), R"(crc\.png: not a readable PNG \(libpng: .*CRC)"},
      {"ImportTruncated",
       Png("cut.png",
           [] {
             const std::string p = SmallPng();
             return p.substr(0, p.size() - 20);
           }),
       Import("cut.png"), R"(cut\.png: (corrupt or truncated|not a readable) PNG)"},
      {"ImportFileOverTheSizeBound", [](const fs::path& d) { Sparse(d / "fat.png", (256ULL << 20) + 1); },
       Import("fat.png"), R"(fat\.png: file of 268435457 bytes is over the bound)"},
      {"ImportAllBlack", Png("black.png", [] { return testing::WriteGreyPng(8, 8, std::vector<std::uint8_t>(64, 0)); }),
       Import("black.png"),
       R"(black\.png: no light pixel \(threshold 128\) inside a dark border: the image holds no object)"},
      {"ImportTooFewPoints", Png("ok.png", SmallPng), Import("ok.png", {"--points", "5"}),
       R"(ok\.png: --points must be in \[6, 1000000\], got 5)"},
      {"ImportTooManyPoints", Png("ok.png", SmallPng), Import("ok.png", {"--points", "2000000"}),
       R"(ok\.png: --points must be in \[6, 1000000\], got 2000000)"},
      {"ImportThresholdZero", Png("ok.png", SmallPng), Import("ok.png", {"--threshold", "0"}),
       R"(threshold must be in 1\.\.255, got 0)"},
      {"ImportSigmaHuge", Png("ok.png", SmallPng), Import("ok.png", {"--sigma", "1e300"}),
       R"(blur sigma must be in \[0, 20\] pixels, got 1e\+300)"},
      {"ImportDirectory", [](const fs::path& d) { fs::create_directory(d / "dir.png"); }, Import("dir.png"),
       R"(dir\.png: is a directory)"},
  };
  return cases;
}

class HostileInput : public ::testing::TestWithParam<Case> {};

TEST_P(HostileInput, IsRefusedInOnePrintableLineWithExitTwoAndNoOutput) {
  const Case& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("trigrasp_hostile_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  c.files(dir);
  std::set<fs::path> before;
  for (const auto& e : fs::recursive_directory_iterator(dir)) before.insert(e.path());

  std::string cmd = "timeout 60 " + Quote(TRIGRASP_CLI_PATH);
  for (std::string a : c.args) {
    if (!a.empty() && a[0] == '@') a = dir.string() + a.substr(1);
    cmd += " " + Quote(a);
  }
  const fs::path out = dir.parent_path() / (dir.filename().string() + ".stdout");
  const fs::path err = dir.parent_path() / (dir.filename().string() + ".stderr");
  cmd += " >" + Quote(out.string()) + " 2>" + Quote(err.string()) + " </dev/null";
  const int raw = std::system(cmd.c_str());
  const std::string stdout_text = Slurp(out), stderr_text = Slurp(err);
  fs::remove(out);
  fs::remove(err);

  ASSERT_TRUE(WIFEXITED(raw)) << "killed";
  EXPECT_EQ(WEXITSTATUS(raw), 2) << stderr_text;
  EXPECT_EQ(stdout_text, "");
  ASSERT_FALSE(stderr_text.empty());
  EXPECT_EQ(stderr_text.find('\n'), stderr_text.size() - 1) << "not one line: " << stderr_text;
  for (size_t i = 0; i + 1 < stderr_text.size(); ++i) {
    const auto b = static_cast<unsigned char>(stderr_text[i]);
    ASSERT_TRUE(b >= 0x20 && b < 0x7f) << "unprintable byte " << int{b} << " at " << i << " in " << stderr_text;
  }
  EXPECT_TRUE(std::regex_search(stderr_text, std::regex(c.pattern)))
      << "stderr: " << stderr_text << "pattern: " << c.pattern;
  // Nothing was written: the case's folder holds exactly its inputs.
  std::set<fs::path> after;
  for (const auto& e : fs::recursive_directory_iterator(dir)) after.insert(e.path());
  EXPECT_EQ(after, before);
  fs::remove_all(dir);
}

// The control of the merge cases: the hand-written folder, unharmed, merges.
TEST(HostileInputControl, MergeOfTheHandWrittenFolderSucceeds) {
  const fs::path dir = fs::temp_directory_path() / ("trigrasp_hostile_" + std::to_string(::getpid()) + "_control");
  fs::remove_all(dir);
  fs::create_directories(dir);
  MergeFolder(MetaJson())(dir);
  const std::string cmd = "timeout 60 " + Quote(TRIGRASP_CLI_PATH) + " merge " + Quote((dir / "a").string()) +
                          " --out " + Quote((dir / "merged").string()) + " >/dev/null 2>&1 </dev/null";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  EXPECT_EQ(Slurp(dir / "merged" / "cells" / "c1.csv"), CellFile());
  EXPECT_NE(Slurp(dir / "merged" / "trials.csv").find(TrialRow(2)), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "merged" / "table2.md"));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(EveryCommand, HostileInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// Hostile scenes reach an engine only through the engine API (the protocol
// validates geometry first), so they are checked there, in every engine: a
// SceneError is an InputError (exit 2 in every command) whose message starts
// with the engine's name; never an abort, never another exception.
using HostileScene = sim::EngineTest;

sim::GraspSetup DiscGrasp(const sim::Engine& engine) {
  const sim::SimObject disc = sim::PrepareObject(MakeDisc(32, 1.0));
  return sim::PrepareGrasp(disc, {1.5, 1.5 + 32.0 / 3, 1.5 + 64.0 / 3}, 0.5, sim::ProtocolParams{},
                           engine.Info().polygon_skin);
}

TEST_P(HostileScene, IsASceneErrorNamingTheEngine) {
  const sim::PlanarScene good = DiscGrasp(*engine_).scene;
  const auto expect = [&](const sim::PlanarScene& bad, const std::string& pattern) {
    try {
      engine_->CreateWorld(bad);
      ADD_FAILURE() << pattern << ": built a world";
    } catch (const sim::SceneError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(GetParam() + ": ", 0), 0u) << what;
      EXPECT_TRUE(std::regex_search(what, std::regex(pattern))) << what << " does not match " << pattern;
    }
  };
  sim::PlanarScene s = good;
  s.pieces_body[0][1] = s.pieces_body[0][0];  // a repeated vertex: a degenerate piece
  expect(s, "piece 0 is degenerate");
  s = good;
  s.pieces_body[0] = {{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}};  // collinear: no area
  expect(s, "piece 0 is degenerate");
  s = good;
  s.fingers[1].start_world = s.object_position_world;  // the disc at the object's centre
  expect(s, "finger 2 is inside the object");
  s = good;
  // A radius and a skin off the face, moved 1.5 radii towards the centre.
  s.fingers[2].start_world -= 0.03 * s.fingers[2].start_world.normalized();
  expect(s, "finger 3 is inside the object");
  s = good;
  s.pieces_body[0][0].x() = std::nan("");
  expect(s, "piece 0 has a non-finite vertex");
  s = good;
  s.object_inertia = std::nan("");
  expect(s, "positive finite mass");
  s = good;
  s.fingers[0].start_world.y() = std::numeric_limits<double>::infinity();
  expect(s, "finger 1 needs a finite start");
  ASSERT_NE(engine_->CreateWorld(good), nullptr);  // the control
}

// A diverging state is no verdict: a NaN force makes every engine's state
// non-finite (MuJoCo resets its state and only counts a warning, which the
// adapter turns into non-finite states), and the protocol stops the run with
// a NonFiniteStateError (an InputError: exit 2) naming the engine.
TEST_P(HostileScene, ADivergingStateIsANonFiniteStateErrorNamingTheEngine) {
  const sim::SimObject disc = sim::PrepareObject(MakeDisc(32, 1.0));
  sim::GraspSetup g = DiscGrasp(*engine_);
  g.preload.magnitude[1] = std::nan("");
  try {
    sim::RunDisturbance(*engine_, disc, g, Eigen::Vector3d::UnitX(), 0.05, sim::ProtocolParams{});
    ADD_FAILURE() << "a NaN finger force gave a verdict";
  } catch (const sim::NonFiniteStateError& e) {
    EXPECT_TRUE(
        std::regex_search(e.what(), std::regex("^" + GetParam() + ": the (object|finger [123]) state is not finite")))
        << e.what();
  }
}

TRIGRASP_INSTANTIATE_FOR_ENGINES(HostileScene);

}  // namespace
}  // namespace trigrasp
