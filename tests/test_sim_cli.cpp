// End to end: the physics commands through the trigrasp binary.
#include <gtest/gtest.h>
#include "support/files.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/protocol.hpp"

namespace {

namespace fs = std::filesystem;
using trigrasp::testing::Slurp;

struct CommandResult {
  int status = -1;
  std::string err;
};

class SimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trigrasp_sim_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "ellipse40.csv") << trigrasp::FormatObjectCsv(trigrasp::MakeEllipse(40, 1.0, 3.0));
  }
  void TearDown() override { fs::remove_all(dir_); }
  CommandResult Trigrasp(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = std::string(TRIGRASP_BINARY) + " " + args + " > /dev/null 2> " + err.string();
    CommandResult r;
    const int raw = std::system(cmd.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.err = Slurp(err);
    return r;
  }
  fs::path dir_;
};

// --engine has one spelling, a comma list; the retired spellings are refused
// with a message naming the list, and a bad list names its problem.
TEST_F(SimCli, EngineIsACommaListEverywhere) {
  const std::string obj = (dir_ / "ellipse40.csv").string();
  const std::string sim = "simulate --object " + obj + " --mu 0.5 --contacts 1.5,14.2,27.8 --engine ";
  for (const std::string retired : {"both", "all"}) {
    const CommandResult r = Trigrasp(sim + retired);
    EXPECT_EQ(r.status, 2) << retired;
    EXPECT_TRUE(
        std::regex_search(r.err, std::regex("--engine " + retired + " is now spelled as a list: --engine box2d")))
        << r.err;
  }
  const CommandResult twice = Trigrasp(sim + "box2d,box2d");
  EXPECT_EQ(twice.status, 2);
  EXPECT_TRUE(std::regex_search(twice.err, std::regex("box2d named twice"))) << twice.err;
  const CommandResult unknown = Trigrasp(sim + "box2d,ode");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_TRUE(std::regex_search(unknown.err, std::regex("unknown engine 'ode'"))) << unknown.err;
  const CommandResult empty = Trigrasp(sim + "box2d,");
  EXPECT_EQ(empty.status, 2);
  EXPECT_TRUE(std::regex_search(empty.err, std::regex("empty engine name"))) << empty.err;
  const CommandResult old = Trigrasp("cross-engine --out " + (dir_ / "x").string() + " --engines box2d bullet");
  EXPECT_EQ(old.status, 2);
  EXPECT_TRUE(std::regex_search(old.err, std::regex("now spelled --engine A,B \\(--engine box2d,bullet\\)")))
      << old.err;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  const CommandResult judge = Trigrasp("judge --out " + (dir_ / "j").string() + " --engine box2d,bullet");
  EXPECT_EQ(judge.status, 2);
  EXPECT_TRUE(std::regex_search(judge.err, std::regex("judge checks one engine"))) << judge.err;
  // The control: one engine, and (when Bullet is compiled in) two, compared.
  EXPECT_EQ(Trigrasp(sim + "box2d").status, 0);
#if defined(TRIGRASP_WITH_BULLET)
  const CommandResult pair = Trigrasp(sim + "box2d,bullet --json " + (dir_ / "pair.json").string());
  ASSERT_EQ(pair.status, 0) << pair.err;
  EXPECT_NE(Slurp(dir_ / "pair.json").find("\"engine\": \"box2d,bullet\""), std::string::npos);
#endif
}

TEST_F(SimCli, ValidateBytesDoNotDependOnThreads) {
  const std::string obj = (dir_ / "ellipse40.csv").string();
  for (int threads : {1, 2}) {
    const std::string t = std::to_string(threads);
    const CommandResult r =
        Trigrasp("validate --object " + obj + " --mu 0.5 --trials 3 --seed 7 --threads " + t + " --json " +
                 (dir_ / ("v" + t + ".json")).string() + " --csv " + (dir_ / ("v" + t + ".csv")).string());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string j1 = Slurp(dir_ / "v1.json");
  EXPECT_EQ(j1, Slurp(dir_ / "v2.json"));
  EXPECT_EQ(Slurp(dir_ / "v1.csv"), Slurp(dir_ / "v2.csv"));
  for (const char* key : {"\"trials\": 3", "\"held_rate\"", "\"ci95\"", "\"agreement\"", "\"seed\": 7"}) {
    EXPECT_NE(j1.find(key), std::string::npos) << key;
  }
  const std::string csv = Slurp(dir_ / "v1.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
}

// validate plans with the margin its magnitude calls for unless
// --min-quality is given; --min-quality 0 stays plain force closure.
TEST_F(SimCli, ValidateMinQualityDefaultFollowsTheMagnitude) {
  const std::string obj = (dir_ / "ellipse40.csv").string();
  auto quality = [&](const std::string& extra) {
    const fs::path out = dir_ / "q.json";
    const CommandResult r =
        Trigrasp("validate --object " + obj + " --mu 0.5 --trials 1 --seed 3 " + extra + " --json " + out.string());
    EXPECT_EQ(r.status, 0) << extra << ": " << r.err;
    const std::string j = Slurp(out);
    const size_t at = j.find("\"min_quality\": ");
    if (at == std::string::npos) return -1.0;
    return std::stod(j.substr(at + 15));
  };
  EXPECT_DOUBLE_EQ(quality(""), trigrasp::sim::QualityForMagnitude(0.05));
  EXPECT_DOUBLE_EQ(quality("--magnitude 0.1"), trigrasp::sim::QualityForMagnitude(0.1));
  EXPECT_EQ(quality("--min-quality 0"), 0.0);
  EXPECT_EQ(quality("--magnitude 0.1 --min-quality 0"), 0.0);
  EXPECT_DOUBLE_EQ(quality("--min-quality 0.001"), 0.001);
}

// --friction-margin D plans at mu (1 - D): validate records it, and a D
// outside [0, 1) is refused (exit 2) by plan and validate, naming it.
TEST_F(SimCli, FrictionMarginIsRecordedAndChecked) {
  const std::string obj = (dir_ / "ellipse40.csv").string();
  const fs::path out = dir_ / "fm.json";
  const CommandResult ok =
      Trigrasp("validate --object " + obj + " --mu 0.5 --trials 1 --friction-margin 0.2 --json " + out.string());
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(Slurp(out).find("\"friction_margin\": 0.2"), std::string::npos) << Slurp(out);
  for (const std::string command : {"plan", "validate --trials 1"}) {
    for (const std::string margin : {"1", "-0.1"}) {
      const CommandResult r = Trigrasp(command + " --object " + obj + " --mu 0.5 --friction-margin " + margin);
      EXPECT_EQ(r.status, 2) << command << " " << margin;
      EXPECT_NE(r.err.find("friction margin must be in [0, 1)"), std::string::npos) << r.err;
    }
  }
}

TEST_F(SimCli, SimulateWritesTheIssueFields) {
  const CommandResult r = Trigrasp("simulate --object " + (dir_ / "ellipse40.csv").string() +
                                   " --mu 0.5 --contacts 1.5,14.2,27.8 --json " + (dir_ / "s.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string j = Slurp(dir_ / "s.json");
  for (const char* key :
       {"\"held\": true", "\"directions\": 26", "\"held_directions\": 26", "\"analytic_fc\": true",
        "\"max_displacement\"", "\"max_rotation_deg\"", "\"grip_per_mass\"", "\"stiffness_per_grip\""}) {
    EXPECT_NE(j.find(key), std::string::npos) << key;
  }
}

TEST_F(SimCli, BadInputExitsWithStatusTwoAndAMessage) {
  const std::string obj = (dir_ / "ellipse40.csv").string();
  struct Case {
    std::string args;
    std::string pattern;
  };
  const Case cases[] = {
      {"simulate --object " + obj + " --mu 0.5 --contacts 1.5,14.2,41", "contact position 41 outside \\[1, 41\\)"},
      {"simulate --object " + obj + " --mu 0.5 --contacts 1.5,1.5,20", "two fingers at one place"},
      {"simulate --object " + obj + " --mu 0.5 --contacts 1.5,x,20", "--contacts position 2 'x' is not a number"},
      {"simulate --object " + obj + " --mu 0.5 --contacts 1.5,20", "exactly three positions"},
      {"simulate --object " + obj + " --mu 0.5 --contacts 1.5,14,27 --magnitude -1",
       "--magnitude '-1' must be greater than 0"},
      {"simulate --object " + obj + " --mu 0 --contacts 1.5,14,27", "--mu '0' must be greater than 0"},
      {"validate --object " + obj + " --mu 0.5 --trials 0", "--trials 0 must be at least 1"},
      {"validate --object " + obj + " --mu 0.5 --threads -1", "--threads -1 must be >= 0"},
      {"simulate --object " + obj + " --mu 0.5 --contacts 1.5,14,27 --engine ode", "unknown engine 'ode'"},
  };
  for (const auto& c : cases) {
    const CommandResult r = Trigrasp(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(c.pattern))) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
