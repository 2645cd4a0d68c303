// Runs the built `trigrasp` program (TRIGRASP_CLI_PATH) on files in a fresh
// temporary directory: Example 1 through `plan` and `fcspace`, and every kind
// of bad input (one stderr line naming the problem, exit
// status 2, no output file left behind, never a crash).

#include "support/files.hpp"
#include "support/png_writer.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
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

struct RunResult {
  bool exited = false;  ///< Ended by exit, not by a signal.
  int status = -1;      ///< Exit status when exited.
  std::string out;      ///< Standard output.
  std::string err;      ///< Standard error.
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("trigrasp_test_cli_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ellipse_ = (dir_ / "ellipse40.csv").string();
    Spit(ellipse_, FormatObjectCsv(MakeEllipse(40, 1, 3), "Example 1: x = cos t, y = 3 sin t, t = 2 pi k / 40"));
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  RunResult Run(const std::vector<std::string>& args) const {
    std::string cmd = Quote(TRIGRASP_CLI_PATH);
    for (const auto& a : args) cmd += " " + Quote(a);
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    cmd.append(" >").append(Quote(out.string())).append(" 2>").append(Quote(err.string())).append(" </dev/null");
    const int raw = std::system(cmd.c_str());
    RunResult r;
    // std::system runs /bin/sh, which reports a child killed by a signal as 128 + signal.
    r.exited = raw != -1 && WIFEXITED(raw) && WEXITSTATUS(raw) < 128;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // A file of the given CSV text in the temporary directory.
  std::string Csv(const std::string& name, const std::string& text) const {
    Spit(dir_ / name, text);
    return Path(name);
  }

  // Runs plan (with --json and --svg) and fcspace (with --json) and expects
  // the failure contract for both: exit 2, one stderr line matching
  // @p pattern, nothing on stdout, no output file or figure directory.
  void ExpectRejected(const std::vector<std::string>& args_after_command, const std::string& pattern) const {
    for (const std::string command : {"plan", "fcspace"}) {
      std::vector<std::string> args{command};
      args.insert(args.end(), args_after_command.begin(), args_after_command.end());
      args.insert(args.end(), {"--json", Path("out.json")});
      if (command == "plan") args.insert(args.end(), {"--svg", Path("figs")});
      const RunResult r = Run(args);
      SCOPED_TRACE(command + " " + ::testing::PrintToString(args_after_command));
      ASSERT_TRUE(r.exited) << "crashed: " << r.err;
      EXPECT_EQ(r.status, 2) << r.err;
      ASSERT_FALSE(r.err.empty());
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
      EXPECT_TRUE(std::regex_search(r.err, std::regex(pattern))) << "stderr: " << r.err << "pattern: " << pattern;
      EXPECT_EQ(r.out, "");
      EXPECT_FALSE(fs::exists(Path("out.json")));
      EXPECT_FALSE(fs::exists(Path("figs")));
    }
  }

  fs::path dir_;
  std::string ellipse_;
};

std::string Points(const std::vector<std::pair<double, double>>& pts, const std::string& header = "x,y") {
  std::ostringstream s;
  s << header << "\n";
  for (const auto& [x, y] : pts) s << x << "," << y << "\n";
  return s.str();
}

// A regular hexagon: the smallest valid object.
std::vector<std::pair<double, double>> Hexagon() {
  std::vector<std::pair<double, double>> p;
  p.reserve(6);
  for (int k = 0; k < 6; ++k) p.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3));
  return p;
}

std::vector<int> Interval(const nlohmann::json& j) { return j.get<std::vector<int>>(); }

TEST_F(CliTest, PlanPrintsTheRegionsOfExample1) {
  std::vector<std::string> objects{ellipse_};
  const std::string committed = TRIGRASP_SOURCE_DIR "/scenarios/objects/ellipse40.csv";
  if (fs::exists(committed)) objects.push_back(committed);
  for (const auto& object : objects) {
    SCOPED_TRACE(object);
    const RunResult r = Run({"plan", "--object", object, "--mu", "0.3", "--method", "paper"});
    ASSERT_TRUE(r.exited);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("I = [24, 29], J = [13, 18], K = [39, 3]"), std::string::npos) << r.out;
    // The paper's maximum-C cells, in the paper's notation.
    EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\[12\.\.18\]\s+\[4\.\.10\]\s+4)"))) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\[24\.\.30\]\s+\[12\.\.18\]\s+4)"))) << r.out;
    // The grasp row: intervals, shortest region 5, verified.
    EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\[24, 29\]\s+\[13, 18\]\s+\[39, 3\]\s+5\s+yes)"))) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(partition \(Algorithm 1, T_pn\)\s+[0-9]+\.[0-9])")));
  }
}

TEST_F(CliTest, PlanJsonHasThePaperIntervalsBestFirst) {
  const RunResult r =
      Run({"plan", "--object", ellipse_, "--mu", "0.3", "--method", "paper", "--json", Path("out/plan.json")});
  ASSERT_TRUE(r.exited);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(Path("out/plan.json")));
  EXPECT_EQ(j["points"], 40);
  EXPECT_DOUBLE_EQ(j["mu"].get<double>(), 0.3);
  EXPECT_EQ(j["object"], "ellipse40");
  EXPECT_GT(j["runs"].get<int>(), 0);
  ASSERT_TRUE(j["grasps"].is_array());
  ASSERT_FALSE(j["grasps"].empty());
  const auto& best = j["grasps"][0];
  EXPECT_EQ(Interval(best["I"]), (std::vector<int>{24, 29}));
  EXPECT_EQ(Interval(best["J"]), (std::vector<int>{13, 18}));
  EXPECT_EQ(Interval(best["K"]), (std::vector<int>{39, 3}));
  EXPECT_EQ(best["min_region"], 5);
  EXPECT_EQ(best["verified"], true);
  int previous = 1 << 30;
  bool has_k31 = false;
  for (const auto& g : j["grasps"]) {
    EXPECT_LE(g["min_region"].get<int>(), previous);  // best first
    previous = g["min_region"].get<int>();
    EXPECT_EQ(g["verified"], true);
    if (Interval(g["K"]) == std::vector<int>{31, 31}) has_k31 = true;  // a single sample is [a, a]
  }
  EXPECT_TRUE(has_k31);  // the paper's cell 1 gives K = [31]
  bool cell1 = false, cell2 = false;
  for (const auto& c : j["cells"]) {
    ASSERT_EQ(c["i"].size(), 2u);
    const int cc = c["c"];
    EXPECT_TRUE(cc >= 0 && cc <= 4);
    if (Interval(c["i"]) == std::vector<int>{12, 18} && Interval(c["j"]) == std::vector<int>{4, 10} && cc == 4)
      cell1 = true;
    if (Interval(c["i"]) == std::vector<int>{24, 30} && Interval(c["j"]) == std::vector<int>{12, 18} && cc == 4)
      cell2 = true;
  }
  EXPECT_TRUE(cell1);
  EXPECT_TRUE(cell2);
  EXPECT_EQ(j["method"], "paper");
  for (const char* stage : {"partition", "regions", "total"}) {
    EXPECT_TRUE(j["timings_us"][stage].is_number()) << stage;
  }
}

TEST_F(CliTest, PlanJsonToStdoutIsJsonOnlyAndReproducible) {
  const RunResult a = Run({"plan", "--object", ellipse_, "--mu", "0.3", "--grasps", "2", "--json", "-"});
  const RunResult b = Run({"plan", "--object", ellipse_, "--mu", "0.3", "--grasps", "2", "--json", "-"});
  ASSERT_EQ(a.status, 0) << a.err;
  auto ja = nlohmann::json::parse(a.out);
  auto jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["grasps"].size(), 2u);
  ja.erase("timings_us");
  jb.erase("timings_us");
  EXPECT_EQ(ja.dump(), jb.dump());  // everything but the timing is the same bytes
}

TEST_F(CliTest, PlanSvgWritesTheFigures) {
  const RunResult r = Run({"plan", "--object", ellipse_, "--mu", "0.3", "--method", "paper", "--svg", Path("figs")});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"ppn.svg", "tpn.svg", "regions-1.svg", "regions-2.svg", "regions-3.svg"}) {
    const std::string svg = Slurp(dir_ / "figs" / f);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << f;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << f;
  }
  EXPECT_NE(Slurp(dir_ / "figs" / "regions-1.svg").find("K = [39, 3]"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir_ / "figs")) {
    EXPECT_EQ(e.path().extension(), ".svg") << "left a temporary file: " << e.path();
  }
}

// demo is the paper's experiment (paper.toml, compiled in) on its two
// built-in objects: the published regions beside ours in Table I, the
// planners' arms at two errors in Table II, the folder kept with --out.
TEST_F(CliTest, DemoIsThePaperExperimentOnItsBuiltInObjects) {
  const RunResult r = Run({"demo", "--trials", "1", "--engine", "box2d", "--threads", "2", "--out", Path("demo")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("# Table I"), std::string::npos);
  EXPECT_NE(r.out.find("# Table II"), std::string::npos);
  EXPECT_NE(r.out.find("| paper, Example 1, cell 1 | [12..18] | [4..10] | 4 | [12, 18] | [4, 10] | [31] | 1 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("| ours (paper), rank 1 | [24..30] | [12..18] | 4 | [24, 29] | [13, 18] | [39, 3] | 5 |"),
            std::string::npos);
  EXPECT_NE(r.out.find("Note: blob223: the paper's Example 2 is not this object"), std::string::npos);
  EXPECT_NE(r.out.find("| optimal_centres | "), std::string::npos);
  EXPECT_EQ(r.out.find("bullet"), std::string::npos);     // --engine box2d only
  EXPECT_EQ(r.out.find("horseshoe"), std::string::npos);  // no silhouette is built in
  const auto meta = nlohmann::json::parse(Slurp(dir_ / "demo" / "experiment.json"));
  EXPECT_EQ(meta["experiment"], "demo");
  EXPECT_EQ(meta["spec_file"], "paper.toml (built in)");
  EXPECT_EQ(meta["trials_per_cell"], 1);
  ASSERT_EQ(meta["objects"].size(), 2u);
  EXPECT_EQ(meta["objects"][0]["name"], "ellipse40");
  EXPECT_EQ(meta["objects"][1]["name"], "blob223");
  // 2 objects x 4 arms x 2 errors x 1 magnitude x 1 engine, one trial each, after the header.
  const std::string trials = Slurp(dir_ / "demo" / "trials.csv");
  EXPECT_EQ(std::count(trials.begin(), trials.end(), '\n'), 17) << trials;

  const RunResult bad = Run({"demo", "--trials", "0"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--trials 0 must be at least 1"), std::string::npos) << bad.err;
}

TEST_F(CliTest, FcSpaceCountsDoNotDependOnThreads) {
  const RunResult one = Run({"fcspace", "--object", ellipse_, "--mu", "0.3", "--json", Path("one.json")});
  const RunResult two =
      Run({"fcspace", "--object", ellipse_, "--mu", "0.3", "--threads", "2", "--json", Path("two.json")});
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  auto a = nlohmann::json::parse(Slurp(Path("one.json")));
  auto b = nlohmann::json::parse(Slurp(Path("two.json")));
  EXPECT_EQ(a["points"], 40);
  EXPECT_EQ(a["triples"], 40 * 39 * 38 / 6);
  EXPECT_EQ(a["pairs"], 40 * 39 / 2);
  EXPECT_GT(a["fc_triples"].get<long>(), 0);
  EXPECT_LE(a["pairs_admitting"].get<long>(), a["pairs"].get<long>());
  EXPECT_DOUBLE_EQ(a["pairs_admitting_share"].get<double>(),
                   a["pairs_admitting"].get<double>() / a["pairs"].get<double>());
  EXPECT_EQ(b["threads"], 2);
  for (const char* key : {"triples", "fc_triples", "pairs", "pairs_admitting"}) EXPECT_EQ(a[key], b[key]) << key;
  // The printed table carries the same counts.
  EXPECT_TRUE(std::regex_search(one.out, std::regex("force-closure triples\\s+" + a["fc_triples"].dump())));
  EXPECT_TRUE(std::regex_search(one.out, std::regex("pairs admitting a third\\s+" + a["pairs_admitting"].dump())));
}

TEST_F(CliTest, MissingFile) {
  ExpectRejected({"--object", Path("nope.csv"), "--mu", "0.3"}, R"(nope\.csv: cannot open object file)");
}

TEST_F(CliTest, DirectoryInsteadOfFile) {
  fs::create_directories(dir_ / "adir");
  ExpectRejected({"--object", Path("adir"), "--mu", "0.3"}, R"(adir: is a directory)");
}

TEST_F(CliTest, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  const std::string p = Csv("locked.csv", Points(Hexagon()));
  ::chmod(p.c_str(), 0);
  ExpectRejected({"--object", p, "--mu", "0.3"}, R"(locked\.csv: cannot open object file \(Permission denied\))");
}

TEST_F(CliTest, UnparsableLineIsNamed) {
  std::string text = "# comment\n" + Points(Hexagon());
  text += "1.5,abc\n";  // line 9
  ExpectRejected({"--object", Csv("bad.csv", text), "--mu", "0.3"}, R"(bad\.csv:9: cannot parse y value 'abc')");
  ExpectRejected({"--object", Csv("fields.csv", Points(Hexagon()) + "1,2,3\n"), "--mu", "0.3"},
                 R"(fields\.csv:8: expected 2 fields, found 3)");
  ExpectRejected({"--object", Csv("header.csv", "a,b\n0,0\n"), "--mu", "0.3"}, R"(header\.csv:1: expected a header)");
  ExpectRejected({"--object", Csv("empty.csv", ""), "--mu", "0.3"}, R"(empty\.csv: no header)");
}

TEST_F(CliTest, NonFiniteNumbers) {
  for (const std::string bad : {"nan", "inf", "-inf"}) {
    ExpectRejected({"--object", Csv("nf.csv", Points(Hexagon()) + "0.5," + bad + "\n"), "--mu", "0.3"},
                   "nf\\.csv:8: y value '" + std::regex_replace(bad, std::regex("-"), "\\-") + "' is not finite");
  }
  ExpectRejected({"--object", Csv("big.csv", Points(Hexagon()) + "1e999,0.5\n"), "--mu", "0.3"},
                 R"(big\.csv:8: x value '1e999' is out of range)");
  ExpectRejected({"--object", Csv("theta.csv", "x,y,theta\n0,0,0\n1,0,nan\n"), "--mu", "0.3"},
                 R"(theta\.csv:3: theta value 'nan' is not finite)");
}

TEST_F(CliTest, FewerThanSixPoints) {
  auto five = Hexagon();
  five.pop_back();
  ExpectRejected({"--object", Csv("five.csv", Points(five)), "--mu", "0.3"}, R"(five\.csv: 5 points, at least 6)");
}

TEST_F(CliTest, RepeatedConsecutivePoints) {
  auto p = Hexagon();
  p.insert(p.begin() + 3, p[2]);
  ExpectRejected({"--object", Csv("rep.csv", Points(p)), "--mu", "0.3"}, R"(rep\.csv:5: point 4 repeats point 3)");
}

TEST_F(CliTest, SelfIntersectingBoundary) {
  auto p = Hexagon();
  std::swap(p[1], p[2]);
  ExpectRejected({"--object", Csv("cross.csv", Points(p)), "--mu", "0.3"},
                 R"(cross\.csv: the boundary crosses itself: edge [0-9]+-[0-9]+ meets edge [0-9]+-[0-9]+)");
}

TEST_F(CliTest, BadFriction) {
  ExpectRejected({"--object", ellipse_, "--mu", "0"}, R"(--mu '0' must be greater than 0)");
  ExpectRejected({"--object", ellipse_, "--mu=-0.3"}, R"(--mu '-0\.3' must be greater than 0)");
  ExpectRejected({"--object", ellipse_, "--mu", "nan"}, R"(--mu 'nan' is not finite)");
  ExpectRejected({"--object", ellipse_, "--mu", "inf"}, R"(--mu 'inf' is not finite)");
  ExpectRejected({"--object", ellipse_, "--mu", "abc"}, R"(--mu 'abc' is not a number)");
  ExpectRejected({"--object", ellipse_, "--mu", "0.3x"}, R"(--mu '0\.3x' is not a number)");
  ExpectRejected({"--object", ellipse_}, R"(--mu is required)");
}

TEST_F(CliTest, AMisspeltFlagIsNamedWithTheCommandsNearestOptionAndHelpShowsEveryDefault) {
  ExpectRejected({"--objects", ellipse_, "--mu", "0.3"},
                 R"(^trigrasp: unknown option --objects for (plan|fcspace); did you mean --object\?\n$)");
  ExpectRejected({"--object", ellipse_, "--mu", "0.3", "--frobnicate=3"},
                 R"(unknown option --frobnicate for (plan|fcspace); see (plan|fcspace) --help)");
  const RunResult trial = Run({"validate", "--object", ellipse_, "--mu", "0.3", "--trial", "50"});
  EXPECT_EQ(trial.status, 2);
  EXPECT_EQ(trial.err, "trigrasp: unknown option --trial for validate; did you mean --trials?\n");
  const RunResult seeds = Run({"simulate", "--object", ellipse_, "--mu", "0.3", "--contact", "1,2,3"});
  EXPECT_EQ(seeds.err, "trigrasp: unknown option --contact for simulate; did you mean --contacts?\n");
  const RunResult help = Run({"validate", "--help"});
  ASSERT_EQ(help.status, 0) << help.err;
  for (const char* option : {"--trials", "--seed", "--threads", "--engine", "--points"}) {
    const size_t at = help.out.find(std::string("  ") + option);
    ASSERT_NE(at, std::string::npos) << option << " in " << help.out;
    const std::string line = help.out.substr(at, help.out.find('\n', at) - at);
    EXPECT_TRUE(std::regex_search(line, std::regex(R"([A-Z]=[^ ]+ )"))) << option << " shows no default: " << line;
  }
}

TEST_F(CliTest, APngObjectIsImportedAndAPngReadAsCsvSaysHowToReadIt) {
  // A dark disc on a light image: the object is the disc, not the frame.
  const int w = 120;
  std::vector<std::uint8_t> px(static_cast<size_t>(w) * w, 255);
  for (int y = 0; y < w; ++y) {
    for (int x = 0; x < w; ++x) {
      if ((x + 0.5 - 60) * (x + 0.5 - 60) + (y + 0.5 - 60) * (y + 0.5 - 60) <= 40 * 40)
        px[static_cast<size_t>(y) * w + x] = 0;
    }
  }
  const std::string png = testing::WriteGreyPng(w, w, px);
  Spit(dir_ / "disc.png", png);
  const RunResult plan = Run({"plan", "--object", Path("disc.png"), "--mu", "0.5", "--points", "60", "--grasps", "1"});
  ASSERT_EQ(plan.status, 0) << plan.err;
  EXPECT_TRUE(std::regex_search(
      plan.err,
      std::regex(
          R"(^trigrasp: .*disc\.png: 60 points from \d+ pixels of the dark object on a light background, area )")))
      << plan.err;
  EXPECT_NE(plan.out.find("trigrasp plan: disc ("), std::string::npos) << plan.out;
  EXPECT_NE(plan.out.find("N = 60 points"), std::string::npos) << plan.out;
  // The default is 200 points, as specs and import-silhouette take.
  const RunResult fc = Run({"fcspace", "--object", Path("disc.png"), "--mu", "0.5"});
  ASSERT_EQ(fc.status, 0) << fc.err;
  EXPECT_NE(fc.err.find(": 200 points from"), std::string::npos) << fc.err;
  // A PNG under a CSV's name says how to read it; --points with a CSV is refused.
  Spit(dir_ / "disc.csv", png);
  ExpectRejected(
      {"--object", Path("disc.csv"), "--mu", "0.5"},
      R"(disc\.csv: is a PNG image, not an object CSV; .*take a \.png --object directly.*import-silhouette --png .*disc\.csv --out OBJECT\.csv)");
  ExpectRejected({"--object", ellipse_, "--mu", "0.5", "--points", "80"},
                 R"(--points applies to a silhouette PNG only)");
  // A shape cut by the border is refused, saying what was seen and what to pass.
  for (int y = 0; y < w; ++y) px[static_cast<size_t>(y) * w] = 0;        // a dark column on the left edge
  for (int x = 0; x < 30; ++x) px[static_cast<size_t>(60) * w + x] = 0;  // joined to the disc
  Spit(dir_ / "cut.png", testing::WriteGreyPng(w, w, px));
  ExpectRejected(
      {"--object", Path("cut.png"), "--mu", "0.5"},
      R"(cut\.png: the dark object on a light background \(\d+ pixels\) touches the image border on 120 pixels .*--allow-border)");
}

TEST_F(CliTest, UnknownFlagsAndBadCounts) {
  ExpectRejected({"--object", ellipse_, "--mu", "0.3", "--bogus"}, R"(--bogus)");
  ExpectRejected({"--mu", "0.3"}, R"(--object is required)");
  const RunResult g = Run({"plan", "--object", ellipse_, "--mu", "0.3", "--grasps", "-1", "--json", Path("o.json")});
  EXPECT_EQ(g.status, 2);
  EXPECT_TRUE(std::regex_search(g.err, std::regex("--grasps: must be an integer >= 0, got '-1'"))) << g.err;
  EXPECT_FALSE(fs::exists(Path("o.json")));
  // --grasps 0 stops after T_pn: the cells, no grasp.
  const RunResult t0 = Run({"plan", "--object", ellipse_, "--mu", "0.3", "--grasps", "0", "--json", Path("t.json")});
  ASSERT_EQ(t0.status, 0) << t0.err;
  const auto tj = nlohmann::json::parse(Slurp(Path("t.json")));
  EXPECT_TRUE(tj["grasps"].empty());
  EXPECT_FALSE(tj["cells"].empty());
  // One --threads rule in every command: 0 is every core, a negative count is refused.
  const RunResult t = Run({"fcspace", "--object", ellipse_, "--mu", "0.3", "--threads", "-1"});
  EXPECT_EQ(t.status, 2);
  EXPECT_NE(t.err.find("--threads -1 must be >= 0"), std::string::npos) << t.err;
  const RunResult all = Run({"fcspace", "--object", ellipse_, "--mu", "0.3", "--threads", "0"});
  EXPECT_EQ(all.status, 0) << all.err;
  const RunResult qt = Run({"quality", "--threads", "-1", "--out", Path("q")});
  EXPECT_EQ(qt.status, 2);
  EXPECT_NE(qt.err.find("--threads -1 must be >= 0"), std::string::npos) << qt.err;
  // quality's folder of objects is --objects-dir (judge's --objects takes files).
  const RunResult qo = Run({"quality", "--objects", "scenarios/objects", "--out", Path("q")});
  EXPECT_EQ(qo.status, 2);
  EXPECT_NE(qo.err.find("--objects-dir"), std::string::npos) << qo.err;
  EXPECT_FALSE(fs::exists(Path("q")));
  const RunResult none = Run({"frobnicate"});
  EXPECT_EQ(none.status, 2);
  EXPECT_EQ(none.err.find('\n'), none.err.size() - 1);
}

TEST_F(CliTest, UnwritableOutputLeavesNothingBehind) {
  // The parent of the JSON path is a file, so the JSON cannot be written
  // after the figures were: they must be removed again.
  const RunResult r =
      Run({"plan", "--object", ellipse_, "--mu", "0.3", "--svg", Path("figs"), "--json", ellipse_ + "/out.json"});
  EXPECT_EQ(r.status, 4);  // an I/O error, not bad input
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(ellipse40\.csv.*: Not a directory)"))) << r.err;
  EXPECT_EQ(r.out, "");
  if (fs::exists(Path("figs"))) {
    EXPECT_TRUE(fs::is_empty(Path("figs")));
  }
}

// All or nothing: when one file of a command cannot be written, the files
// an earlier run wrote stay as they were (not removed, not replaced).
TEST_F(CliTest, AFailedWriteKeepsTheEarlierOutputs) {
  const RunResult first = Run({"plan", "--object", ellipse_, "--mu", "0.3", "--svg", Path("keep")});
  ASSERT_EQ(first.status, 0) << first.err;
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(Path("keep"))) before[e.path().string()] = Slurp(e.path().string());
  ASSERT_GE(before.size(), 3U);
  const RunResult r =
      Run({"plan", "--object", ellipse_, "--mu", "0.5", "--svg", Path("keep"), "--json", ellipse_ + "/out.json"});
  EXPECT_EQ(r.status, 4) << r.err;
  std::map<std::string, std::string> after;
  for (const auto& e : fs::directory_iterator(Path("keep"))) after[e.path().string()] = Slurp(e.path().string());
  EXPECT_EQ(after, before);  // same files, same bytes, no temporary
}

// Seeded mutations of a valid file: whatever the bytes, the program either
// succeeds or fails with exit 2 and one line, and never crashes.
TEST_F(CliTest, MutatedFilesNeverCrash) {
  const std::string base = Slurp(ellipse_);
  std::mt19937_64 rng(0x7269677261737000ULL);
  const std::string alphabet = "0123456789.,-+eE\n #xytheta\t";
  for (int trial = 0; trial < 24; ++trial) {
    std::string text = base;
    std::uniform_int_distribution<int> edits(1, 6);
    for (int e = edits(rng); e > 0; --e) {
      std::uniform_int_distribution<size_t> at(0, text.size() - 1);
      std::uniform_int_distribution<size_t> ch(0, alphabet.size() - 1);
      const size_t pos = at(rng);
      switch (rng() % 3) {
        case 0: text[pos] = alphabet[ch(rng)]; break;
        case 1: text.erase(pos, 1 + rng() % 40); break;
        default: text.insert(pos, 1, alphabet[ch(rng)]); break;
      }
    }
    const RunResult r = Run({"plan", "--object", Csv("m.csv", text), "--mu", "0.3", "--json", Path("m.json")});
    SCOPED_TRACE("trial " + std::to_string(trial) + ":\n" + text);
    ASSERT_TRUE(r.exited);
    ASSERT_TRUE(r.status == 0 || r.status == 2) << r.status << " " << r.err;
    if (r.status == 2) {
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
      EXPECT_FALSE(fs::exists(Path("m.json")));
    } else {
      EXPECT_NO_THROW(nlohmann::json::parse(Slurp(Path("m.json"))));
    }
    fs::remove(Path("m.json"));
  }
}

}  // namespace
}  // namespace trigrasp
