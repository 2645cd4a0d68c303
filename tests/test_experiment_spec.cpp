// Experiment specs: a valid spec is read whole; every bad spec is rejected
// before anything runs, with a message naming the file, the line and the key.

#include "trigrasp/experiment/demo.hpp"
#include "trigrasp/experiment/matrix.hpp"
#include "trigrasp/experiment/spec.hpp"

#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

namespace trigrasp::experiment {
namespace {

namespace fs = std::filesystem;

class SpecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trigrasp_spec_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    WriteFileAtomic((dir_ / "ellipse.csv").string(), FormatObjectCsv(MakeEllipse(40, 1.0, 3.0)));
  }
  void TearDown() override { fs::remove_all(dir_); }

  ExperimentSpec Parse(const std::string& text) { return ParseSpec(text, "spec.toml", dir_.string()); }

  // Expects InputError whose message matches @p pattern.
  void ExpectError(const std::string& text, const std::string& pattern) {
    try {
      Parse(text);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const InputError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what() << "\n  expected /" << pattern << "/";
    }
  }

  fs::path dir_;
};

// kGood with the first @p from replaced by @p to.
std::string With(const std::string& from, const std::string& to);

const char* const kGood = R"(seed = 5
trials = 3
[[objects]]
file = "ellipse.csv"
[matrix]
mu = [0.3, 0.5]
methods = ["regions", "centres", "random_fc"]
position_error = [0.0, 0.01]
magnitude = [0.05]
engines = ["box2d"]
[protocol]
hold_time = 0.5
)";

std::string With(const std::string& from, const std::string& to) {
  std::string t = kGood;
  const size_t at = t.find(from);
  if (at == std::string::npos)
    ADD_FAILURE() << "test bug: '" << from << "' not in the spec";
  else
    t.replace(at, from.size(), to);
  return t;
}

TEST_F(SpecTest, ReadsAValidSpec) {
  const ExperimentSpec s = Parse(kGood);
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.trials, 3);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].name, "ellipse");
  EXPECT_EQ(s.objects[0].object.size(), 40);
  EXPECT_EQ(s.mu, (std::vector<double>{0.3, 0.5}));
  EXPECT_EQ(s.methods.size(), 3u);
  EXPECT_DOUBLE_EQ(s.protocol.hold_time, 0.5);
  EXPECT_DOUBLE_EQ(s.protocol.settle_time, sim::ProtocolParams{}.settle_time);
  // Every method has the error axis (two levels), the regions too; x 2 mu.
  EXPECT_EQ(EnumerateCells(s).size(), 2u * 3 * 2);
  // Without planner-named arms, regions and centres draw from [planner] method.
  EXPECT_EQ(s.methods[0].name, "regions");
  EXPECT_EQ(s.methods[0].planner, "optimal");
  EXPECT_EQ(s.methods[2].planner, "");
  EXPECT_EQ(SpecPlanners(s), std::vector<std::string>{"optimal"});
}

// Arms of both planners in one spec: their labels name the planner, every
// planner they use is planned ([planner] method first), and one arm twice is
// refused, naming both entries.
TEST_F(SpecTest, ArmsOfBothPlanners) {
  const ExperimentSpec s =
      Parse(With("methods = [\"regions\", \"centres\", \"random_fc\"]",
                 "methods = [\"paper_regions\", \"optimal_centres\", \"centres\", \"best_quality\"]") +
            "[planner]\nmethod = \"paper\"\n");
  ASSERT_EQ(s.methods.size(), 4u);
  EXPECT_EQ(s.methods[0].method, Method::kRegions);
  EXPECT_EQ(s.methods[0].planner, "paper");
  EXPECT_EQ(s.methods[1].method, Method::kCentres);
  EXPECT_EQ(s.methods[1].planner, "optimal");
  EXPECT_EQ(s.methods[2].planner, "paper");  // "centres": [planner] method's
  EXPECT_EQ(SpecPlanners(s), (std::vector<std::string>{"paper", "optimal"}));
  const auto cells = EnumerateCells(s);
  EXPECT_EQ(cells.size(), 2u * 4 * 2);
  EXPECT_EQ(CellId(s, cells[0]), "ellipse_mu0.3_paper_regions_e0_m0.05_box2d");
  // Different arms, different contact streams: never the same trials.
  EXPECT_NE(ContactStream(LabelCell(s, cells[0])), ContactStream(LabelCell(s, cells[2 * 2])));
  ExpectError(
      With("methods = [\"regions\", \"centres\", \"random_fc\"]", "methods = [\"regions\", \"optimal_regions\"]"),
      R"(spec\.toml:7: key 'matrix\.methods\[1\]': 'optimal_regions' is the same arm as 'regions' \(entry 0\): both are the optimal planner's regions)");
  ExpectError(With("\"random_fc\"", "\"fast_regions\""),
              R"(spec\.toml:7: key 'matrix\.methods\[2\]': unknown method 'fast_regions' \(known: .*paper_regions)");
}

// A silhouette PNG is an object, imported at 200 points unless `points`
// says otherwise; a missing dataset folder is named.
TEST_F(SpecTest, SilhouetteObjects) {
  const std::string mpeg7 = std::string(TRIGRASP_SOURCE_DIR) + "/../shared/datasets/mpeg7";
  ExpectError(
      With("file = \"ellipse.csv\"", "file = \"absent-dataset/apple-1.png\""),
      R"(spec\.toml:4: key 'objects\[0\]\.file': silhouette '.*absent-dataset/apple-1\.png': its dataset folder '.*absent-dataset' is absent)");
  ExpectError(With("file = \"ellipse.csv\"", "file = \"ellipse.csv\"\npoints = 50"),
              R"(key 'objects\[0\]\.points': applies to a silhouette PNG only)");
  if (!fs::is_directory(mpeg7)) GTEST_SKIP() << mpeg7 << " absent";
  const ExperimentSpec s = Parse(With("file = \"ellipse.csv\"", "file = \"" + mpeg7 + "/key-1.png\""));
  EXPECT_EQ(s.objects[0].name, "key-1");
  EXPECT_EQ(s.objects[0].object.size(), 200);
  EXPECT_EQ(s.objects[0].silhouette_points, 200);
  const ExperimentSpec fewer = Parse(With("file = \"ellipse.csv\"", "file = \"" + mpeg7 + "/key-1.png\"\npoints = 80"));
  EXPECT_EQ(fewer.objects[0].object.size(), 80);
  ExpectError(With("file = \"ellipse.csv\"", "file = \"" + mpeg7 + "/key-1.png\"\npoints = 3"),
              R"(key 'objects\[0\]\.points': must be in \[6, 10\^5\], got 3)");
  // A tight crop that touches the border is refused unless the spec allows it.
  ExpectError(
      With("file = \"ellipse.csv\"", "file = \"" + mpeg7 + "/glas-1.png\""),
      R"(key 'objects\[0\]\.file': invalid object: .*glas-1\.png: the light object on a dark background \(\d+ pixels\) touches the image border on 367 pixels)");
  const ExperimentSpec glass =
      Parse(With("file = \"ellipse.csv\"", "file = \"" + mpeg7 + "/glas-1.png\"\nallow_border = true"));
  EXPECT_EQ(glass.objects[0].object.size(), 200);
  ExpectError(With("file = \"ellipse.csv\"", "file = \"ellipse.csv\"\nallow_border = true"),
              R"(key 'objects\[0\]\.allow_border': applies to a silhouette PNG only)");
}

// Every spec committed under scenarios/experiments reads (those naming
// ../shared silhouettes only where that folder is present), with the
// planner's margin its comments promise: the in-region target spec plans
// with QualityForMagnitude of its magnitude, one trial count of 1000.
TEST(CommittedSpecs, EveryCommittedSpecReads) {
  const fs::path specs = fs::path(TRIGRASP_SOURCE_DIR) / "scenarios" / "experiments";
  const bool shared = fs::is_directory(fs::path(TRIGRASP_SOURCE_DIR) / ".." / "shared" / "datasets" / "mpeg7");
  int read = 0;
  for (const auto& entry : fs::directory_iterator(specs)) {
    if (entry.path().extension() != ".toml") continue;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Without the dataset, a spec whose silhouettes are optional still reads (ci.toml).
    if (!shared && text.find("shared/datasets") != std::string::npos &&
        text.find("optional = true") == std::string::npos)
      continue;
    const ExperimentSpec s = ReadSpec(entry.path().string());
    EXPECT_FALSE(s.objects.empty()) << entry.path();
    ++read;
    if (entry.path().stem() == "in_region") {
      EXPECT_EQ(s.trials, 1000);
      EXPECT_DOUBLE_EQ(s.min_quality, sim::QualityForMagnitude(0.05));
      EXPECT_EQ(s.objects.size(), 18u);
    }
  }
  EXPECT_GE(read, shared ? 4 : 1);  // ci.toml needs no dataset (its silhouettes are optional)
}

// Without [planner] min_quality the planner's margin follows the largest
// magnitude of the matrix; the key overrides it, and 0 is plain force closure.
TEST_F(SpecTest, MinQualityDefaultFollowsTheMagnitude) {
  EXPECT_DOUBLE_EQ(Parse(kGood).min_quality, sim::QualityForMagnitude(0.05));
  EXPECT_GT(Parse(kGood).min_quality, 0.0);
  const ExperimentSpec two = Parse(With("magnitude = [0.05]", "magnitude = [0.1, 0.02]"));
  EXPECT_DOUBLE_EQ(two.min_quality, sim::QualityForMagnitude(0.1));
  EXPECT_GT(two.min_quality, Parse(kGood).min_quality);
  EXPECT_DOUBLE_EQ(Parse(std::string(kGood) + "[planner]\nmethod = \"paper\"\n").min_quality,
                   sim::QualityForMagnitude(0.05));
  EXPECT_EQ(Parse(std::string(kGood) + "[planner]\nmin_quality = 0.0\n").min_quality, 0.0);
  EXPECT_DOUBLE_EQ(Parse(std::string(kGood) + "[planner]\nmin_quality = 0.003\n").min_quality, 0.003);
}

// The report keys of Table I: off and true by default, settable, typed.
TEST_F(SpecTest, PaperObjectAndPlanningTimeKeys) {
  const ExperimentSpec plain = Parse(kGood);
  EXPECT_TRUE(plain.objects[0].paper_same_object);
  EXPECT_FALSE(plain.planning_time);
  const ExperimentSpec set = Parse(
      With("file = \"ellipse.csv\"\n", "file = \"ellipse.csv\"\npaper = \"Example 2\"\npaper_same_object = false\n") +
      "[report]\nplanning_time = true\n");
  EXPECT_FALSE(set.objects[0].paper_same_object);
  EXPECT_EQ(set.objects[0].paper_label, "Example 2");
  EXPECT_TRUE(set.planning_time);
  ExpectError(std::string(kGood) + "[report]\nplanning_time = 1\n",
              R"(spec\.toml:14: key 'report\.planning_time': expected true or false, got an integer)");
  ExpectError(With("file = \"ellipse.csv\"\n", "file = \"ellipse.csv\"\npaper_same_object = \"no\"\n"),
              R"(spec\.toml:5: key 'objects\[0\]\.paper_same_object': expected true or false, got a string)");
}

TEST_F(SpecTest, UnknownKeyNamesKeyAndLine) {
  ExpectError(std::string(kGood) + "holdtime = 3\n", R"(spec\.toml:13: key 'protocol\.holdtime': unknown key)");
  ExpectError("sed = 1\n" + std::string(kGood), R"(spec\.toml:1: key 'sed': unknown key)");
}

TEST_F(SpecTest, WrongTypeNamesKeyAndLine) {
  std::string t;
  t = With("trials = 3", "trials = \"3\"");
  ExpectError(t, R"(spec\.toml:2: key 'trials': expected an integer, got a string)");
  t = With("mu = [0.3, 0.5]", "mu = [0.3, \"x\"]");
  ExpectError(t, R"(spec\.toml:6: key 'matrix\.mu\[1\]': expected a number)");
  t = With("hold_time = 0.5", "hold_time = true");
  ExpectError(t, R"(spec\.toml:12: key 'protocol\.hold_time': expected a number, got a boolean)");
}

TEST_F(SpecTest, MissingObjectFileNamesKeyAndLine) {
  std::string t;
  t = With("ellipse.csv", "nowhere.csv");
  ExpectError(t, R"(spec\.toml:4: key 'objects\[0\]\.file': object file '.*nowhere\.csv' does not exist)");
}

TEST_F(SpecTest, EmptyMatrixListIsRejected) {
  std::string t;
  t = With("magnitude = [0.05]", "magnitude = []");
  ExpectError(t, R"(spec\.toml:9: key 'matrix\.magnitude': is empty)");
  t = With("methods = [\"regions\", \"centres\", \"random_fc\"]", "methods = []");
  ExpectError(t, R"(spec\.toml:7: key 'matrix\.methods': is empty)");
}

TEST_F(SpecTest, BadValuesAreRejected) {
  std::string t;
  t = With("\"random_fc\"", "\"random\"");
  ExpectError(t, R"(spec\.toml:7: key 'matrix\.methods\[2\]': unknown method 'random')");
  t = With("\"box2d\"", "\"ode\"");
  ExpectError(t, R"(spec\.toml:10: key 'matrix\.engines\[0\]': unknown engine 'ode')");
  t = With("mu = [0.3, 0.5]", "mu = [0.3, -1]");
  ExpectError(t, R"(spec\.toml:6: key 'matrix\.mu\[1\]': -1 is out of range)");
  t = With("mu = [0.3, 0.5]", "mu = [0.3, 0.3]");
  ExpectError(t, R"(spec\.toml:6: key 'matrix\.mu': lists a value twice)");
  t = With("trials = 3", "trials = 0");
  ExpectError(t, R"(spec\.toml:2: key 'trials': must be in)");
  ExpectError(std::string(kGood) + "directions = 3\n",
              R"(spec\.toml:\d+: key 'protocol': .*26 disturbance directions)");
}

// [sweep]: every trial at 10 bisections unless given; bounds named with
// the line.
TEST_F(SpecTest, SweepTable) {
  EXPECT_FALSE(Parse(kGood).sweep.has_value());
  const ExperimentSpec all = Parse(std::string(kGood) + "[sweep]\n");
  ASSERT_TRUE(all.sweep.has_value());
  EXPECT_EQ(all.sweep->bisections, 10);
  EXPECT_EQ(all.sweep->trials, 3);
  const ExperimentSpec some = Parse(std::string(kGood) + "[sweep]\nbisections = 4\ntrials = 2\n");
  EXPECT_EQ(some.sweep->bisections, 4);
  EXPECT_EQ(some.sweep->trials, 2);
  ExpectError(std::string(kGood) + "[sweep]\ntrials = 4\n",
              R"(spec\.toml:14: key 'sweep\.trials': must be in \[1, trials = 3\], got 4)");
  ExpectError(std::string(kGood) + "[sweep]\nbisections = -1\n",
              R"(spec\.toml:14: key 'sweep\.bisections': must be in \[0, 30\], got -1)");
  ExpectError(std::string(kGood) + "[sweep]\nmagnitude = 1\n", R"(spec\.toml:\d+: .*'sweep\.magnitude')");
  ExpectError("sweep = 3\n" + std::string(kGood), R"(spec\.toml:1: key 'sweep': .*table)");
}

TEST_F(SpecTest, MissingKeysAndSyntaxErrors) {
  std::string t;
  t = With("seed = 5\n", "");
  ExpectError(t, R"(spec\.toml:1: key 'seed': missing)");
  ExpectError("seed = [1\n", R"(spec\.toml:\d+: TOML syntax error)");
  EXPECT_THROW(ReadSpec((dir_ / "absent.toml").string()), InputError);
}

// The demo's spec: paper.toml on the objects built into the program.
TEST(DemoSpec, SilhouetteObjectsAreLeftOutWithTheirSubTables) {
  const std::string toml =
      "name = \"x\"\n[[objects]]\nfile = \"a.csv\"\n[[objects.published]]\nI = \"[1, 2]\"\n"
      "[[objects]]\nfile = \"b.png\"\n[[objects.published]]\nI = \"[3, 4]\"\n"
      "[matrix]\nmu = [0.5]  # \"c.png\" outside an object stays\n";
  EXPECT_EQ(WithoutSilhouetteObjects(toml),
            "name = \"x\"\n[[objects]]\nfile = \"a.csv\"\n[[objects.published]]\nI = \"[1, 2]\"\n"
            "[matrix]\nmu = [0.5]  # \"c.png\" outside an object stays\n");
}

TEST(DemoSpec, ThePapersSpecOnTheBuiltInObjects) {
  const std::string toml = ReadFileText(std::string(TRIGRASP_SOURCE_DIR) + "/scenarios/experiments/paper.toml");
  const fs::path scratch = fs::temp_directory_path() / ("trigrasp_demo_spec_" + std::to_string(::getpid()));
  {
    const TemporaryFolder folder(scratch);
    const ExperimentSpec spec = MakeDemoSpec(toml, scratch, 3, 7, {"box2d"});
    EXPECT_EQ(spec.name, "demo");
    EXPECT_EQ(spec.trials, 3);
    EXPECT_EQ(spec.seed, 7u);
    EXPECT_EQ(spec.engines, std::vector<std::string>{"box2d"});
    std::vector<std::string> objects;
    for (const auto& o : spec.objects) objects.push_back(o.name);
    EXPECT_EQ(objects, (std::vector<std::string>{"ellipse40", "blob223"}));
    ASSERT_EQ(spec.methods.size(), 4u);  // the planners' regions and centres arms
    for (const Arm& arm : spec.methods) EXPECT_FALSE(arm.planner.empty()) << arm.name;
    EXPECT_EQ(spec.position_error, (std::vector<double>{0.0, spec.plot_error}));
    EXPECT_GT(spec.plot_error, 0.0);
    EXPECT_EQ(spec.magnitude, std::vector<double>{spec.plot_magnitude});
    EXPECT_TRUE(fs::is_regular_file(scratch / "objects" / "blob223.csv"));
  }
  EXPECT_FALSE(fs::exists(scratch));  // the temporary folder is gone with everything in it
}

TEST(Shard, ParsesAndPartitions) {
  EXPECT_EQ(ParseShard("2/5").k, 2);
  EXPECT_EQ(ParseShard("2/5").n, 5);
  for (const char* bad : {"0/3", "4/3", "1", "a/b", "1/0", "1/3x", "/3"}) {
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  }
  int count[3] = {0, 0, 0};
  for (int c = 0; c < 30; ++c)
    for (int k = 1; k <= 3; ++k) count[k - 1] += InShard(c, Shard{k, 3});
  EXPECT_EQ(count[0] + count[1] + count[2], 30);
  EXPECT_EQ(count[0], 10);
}

}  // namespace
}  // namespace trigrasp::experiment
