// The CI regression gate: its exact sign test, the baseline's checks (a bad
// baseline is refused with a message naming the problem), and the paired
// comparison on stand-in folders: nothing moved passes, a systematic change
// fails in the direction it goes, symmetric noise below the tests' reach
// passes, a change of seeds or of a plan is named.

#include "trigrasp/experiment/analysis.hpp"
#include "trigrasp/experiment/regression.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/fault/fault.hpp"

#include "trigrasp/planner/object.hpp"
#include "trigrasp/support/atomic_file.hpp"
#include "trigrasp/support/text.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <regex>

namespace trigrasp::experiment {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::string ThrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The gate's test: the two-sided exact sign test of analysis.hpp, whose
// false-alarm rate under symmetric noise is at most alpha (by simulation).
TEST(Regression, SignTestFalseAlarmRateIsAtMostAlpha) {
  EXPECT_NEAR(SignTestPValue(9, 1), 2.0 * 11.0 / 1024.0, 1e-12);
  std::mt19937_64 rng(7);
  std::bernoulli_distribution coin(0.5);
  const int reps = 20000, n = 60;
  int rejected = 0;
  for (int r = 0; r < reps; ++r) {
    int k = 0;
    for (int i = 0; i < n; ++i) k += coin(rng);
    rejected += SignTestPValue(k, n - k) < 0.01;
  }
  EXPECT_LE(static_cast<double>(rejected) / reps, 0.01 + 3 * std::sqrt(0.01 * 0.99 / reps));
}

// A stand-in experiment folder: trials.csv from rows, and the two JSON files
// the gate reads.
class GateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trigrasp_gate_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.001, 0.02);
    for (int t = 0; t < 40; ++t) {
      Trial tr;
      tr.seed = 1000 + t;
      tr.held = t % 3 != 0;
      tr.held_directions = tr.held ? 26 : 20 + t % 6;
      tr.displacement = u(rng);
      tr.rotation = 100 * u(rng);
      trials_.push_back(tr);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  struct Trial {
    long long seed = 0;
    bool held = true;
    int held_directions = 26;
    double displacement = 0.0, rotation = 0.0;
    double s1 = 10.5;
    std::string by_direction;      // held_by_direction; empty: the last 26 - held_directions not held
    std::vector<double> breaking;  // breaking_by_direction (26 values); empty: not swept
  };

  // Writes the folder NAME with the trials (two rows: box2d and bullet) and
  // the plans; with @p earlier, without the held_by_direction column (a
  // folder written before it).
  std::string Folder(const std::string& name, const std::vector<Trial>& trials, const json& plans,
                     bool earlier = false) const {
    const fs::path d = dir_ / name;
    fs::create_directories(d);
    std::string csv = std::string(
                          "object,mu,method,position_error,magnitude,engine,trial,seed,s1,s2,s3,status,analytic_fc,"
                          "held,held_directions,directions,max_displacement,max_rotation_deg,") +
                      (earlier ? "" : "held_by_direction,breaking_magnitude,breaking_by_direction,") + "note\n";
    for (const char* engine : {"box2d", "bullet"}) {
      for (size_t t = 0; t < trials.size(); ++t) {
        const Trial& tr = trials[t];
        csv += std::string("ellipse40,0.3,regions,0.01,0.1,") + engine + "," + std::to_string(t + 1) + "," +
               std::to_string(tr.seed) + "," + Printf("%.9f", tr.s1) + ",20.250000000,30.000000000,ok,1," +
               (tr.held ? "1" : "0") + "," + std::to_string(tr.held_directions) + ",26," +
               Printf("%.6g", tr.displacement) + "," + Printf("%.6g", tr.rotation) + "," +
               (earlier ? ""
                        : (tr.by_direction.empty() ? std::string(static_cast<size_t>(tr.held_directions), 'H') +
                                                         std::string(static_cast<size_t>(26 - tr.held_directions), 'x')
                                                   : tr.by_direction) +
                              "," + Breaking(tr.breaking) + ",") +
               "\n";
      }
    }
    WriteFileAtomic((d / "trials.csv").string(), csv);
    WriteFileAtomic((d / "planning.json").string(), plans.dump());
    const json meta = {
        {"objects", json::array({{{"name", "ellipse40"}}})},
        {"matrix", {{"arms", json::array({{{"name", "regions"}, {"method", "regions"}, {"planner", "optimal"}}})}}}};
    WriteFileAtomic((d / "experiment.json").string(), meta.dump());
    return d.string();
  }

  // The two breaking fields of a trial (weakest, each direction), as the
  // runner prints them.
  static std::string Breaking(const std::vector<double>& breaking) {
    if (breaking.empty()) return ",";
    std::string by;
    for (const double b : breaking) by += (by.empty() ? "" : ";") + Printf("%.6g", b);
    return Printf("%.6g", *std::min_element(breaking.begin(), breaking.end())) + "," + by;
  }

  static json Plans(double arc_end = 12.5) {
    return json::array({{{"object", "ellipse40"},
                         {"mu", "0.3"},
                         {"grasps", json::array({{{"planner", "optimal"},
                                                  {"rank", 1},
                                                  {"placed", true},
                                                  {"I", "[10, 12]"},
                                                  {"J", "[20, 21]"},
                                                  {"K", "[30, 31]"},
                                                  {"shortest", 2},
                                                  {"verified", true},
                                                  {"arcs", {{10.0, arc_end}, {20.0, 21.0}, {30.0, 31.0}}}}})}}});
  }

  // A baseline of the folder @p folder, written by hand in the gate's format.
  std::string Baseline(const std::string& folder, double alpha = 0.01, const std::string& fault = "") const {
    json j;
    j["format"] = "trigrasp regression gate 4";
    j["alpha"] = alpha;
    j["fault"] = fault;
    j["identity"] = json::object();
    j["plans"] = json::parse(ReadFileText(folder + "/planning.json"));
    j["columns"] =
        "trial,seed,s1,s2,s3,status,held,held_directions,directions,max_displacement,max_rotation_deg,"
        "held_by_direction,breaking_magnitude,breaking_by_direction";
    json rows = json::array();
    for (const GateRow& r : ReadGateRows(folder)) {
      json trials = json::array();
      for (const GateTrial& t : r.trials) {
        trials.push_back(std::to_string(t.trial) + "," + t.seed + "," +
                         Printf("%.9f,%.9f,%.9f", t.s[0], t.s[1], t.s[2]) + ",ok," + (t.held ? "1" : "0") + "," +
                         std::to_string(t.held_directions) + "," + std::to_string(t.directions) + "," +
                         Printf("%.6g", t.max_displacement) + "," + Printf("%.6g", t.max_rotation_deg) + "," +
                         t.held_by_direction + "," + Breaking(t.breaking_by_direction));
      }
      rows.push_back({{"object", r.labels.object},
                      {"mu", r.labels.mu},
                      {"method", r.labels.method},
                      {"position_error", r.labels.position_error},
                      {"magnitude", r.labels.magnitude},
                      {"engine", r.labels.engine},
                      {"trials", trials}});
    }
    j["rows"] = rows;
    const std::string path = (dir_ / ("baseline_" + std::to_string(count_++) + ".json")).string();
    WriteFileAtomic(path, j.dump(1));
    return path;
  }

  static bool Moved(const GateResult& r, const std::string& measure, const std::string& direction,
                    const std::string& row_part = "") {
    for (const GateMove& m : r.moves)
      if (m.measure == measure && m.direction == direction && m.row.find(row_part) != std::string::npos) return true;
    return false;
  }

  fs::path dir_;
  std::vector<Trial> trials_;
  mutable int count_ = 0;
};

TEST_F(GateTest, NothingMovedPasses) {
  const std::string base = Folder("base", trials_, Plans());
  const GateBaseline b = ReadGateBaseline(Baseline(base));
  const GateResult r = RunGate(b, base);
  EXPECT_TRUE(r.moves.empty()) << GateMarkdown(r, "b");
  EXPECT_EQ(r.rows, 2u);
  EXPECT_EQ(r.trials, 80u);
  // 2 rows; pools: 2 engines, 2 engine-magnitudes, 1 arm, 1 object-mu, all; 4 measures;
  // and each of 26 directions in 3 pools (the engine-magnitudes and all)
  EXPECT_EQ(r.tests, (2u + 7u) * 4u + 3u * 26u);
  EXPECT_TRUE(r.replay.empty());
  // Last-digit differences of displacement and rotation are ties.
  std::vector<Trial> noisy = trials_;
  for (Trial& t : noisy) t.displacement *= 1.000005;
  EXPECT_TRUE(RunGate(b, Folder("noisy", noisy, Plans())).moves.empty());
}

TEST_F(GateTest, SymmetricNoiseBelowTheTestsReachPasses) {
  const std::string base = Folder("base", trials_, Plans());
  const GateBaseline b = ReadGateBaseline(Baseline(base));
  // A few trials in each row move each way, as chaotic trials of another
  // build might: no direction is significant.
  std::vector<Trial> noisy = trials_;
  for (size_t t = 0; t < noisy.size(); t += 4) noisy[t].displacement *= (t / 4) % 2 ? 1.3 : 0.7;
  std::swap(noisy[1].held, noisy[0].held);
  const GateResult r = RunGate(b, Folder("noisy", noisy, Plans()));
  EXPECT_TRUE(r.moves.empty()) << GateMarkdown(r, "b");
}

TEST_F(GateTest, ASystematicChangeFailsInItsDirection) {
  const std::string base = Folder("base", trials_, Plans());
  const GateBaseline b = ReadGateBaseline(Baseline(base));
  std::vector<Trial> weaker = trials_, stronger = trials_;
  for (Trial& t : weaker) t.displacement *= 1.05;
  for (Trial& t : stronger) t.rotation *= 0.95;
  const GateResult w = RunGate(b, Folder("weaker", weaker, Plans()));
  EXPECT_TRUE(Moved(w, "max_displacement", "worse", "box2d")) << GateMarkdown(w, "b");
  EXPECT_TRUE(Moved(w, "max_displacement", "worse", "pooled all rows"));
  EXPECT_FALSE(Moved(w, "max_displacement", "lenient"));
  EXPECT_FALSE(w.replay.empty());
  EXPECT_NE(w.replay.find("trigrasp simulate --object ellipse40 --mu 0.3 --contacts 10.500000000,20.250000000,30"),
            std::string::npos)
      << w.replay;
  const GateResult s = RunGate(b, Folder("stronger", stronger, Plans()));
  EXPECT_TRUE(Moved(s, "max_rotation_deg", "lenient")) << GateMarkdown(s, "b");
  EXPECT_FALSE(Moved(s, "max_rotation_deg", "worse"));
  // Held grasps lost: the exact McNemar test names it worse, with its p-value.
  std::vector<Trial> lost = trials_;
  for (Trial& t : lost) t.held = false;
  const GateResult l = RunGate(b, Folder("lost", lost, Plans()));
  ASSERT_TRUE(Moved(l, "held", "worse", "pooled all rows")) << GateMarkdown(l, "b");
  for (const GateMove& m : l.moves) {
    if (m.measure == "held" && m.row == "pooled all rows") {
      EXPECT_NEAR(m.p, 2 * std::pow(0.5, 52), 1e-20);  // 2 rows x 26 held trials, all lost
      EXPECT_EQ(m.baseline, "52/80 held");
      EXPECT_EQ(m.now, "0/80 held");
    }
  }
  const std::string md = GateMarkdown(l, "b.json");
  EXPECT_TRUE(std::regex_search(
      md, std::regex(R"(\| pooled all rows \| held \| 52/80 held \| 0/80 held \| 52 of 80 pairs worse)")))
      << md;
}

// Which directions hold moved, their number not: only the per-direction
// tests see it, and name each direction and its side.
TEST_F(GateTest, EachDirectionsOutcomeIsComparedPairByPair) {
  for (Trial& t : trials_) {
    t.held_directions = 25;
    t.held = false;
    t.by_direction = "x" + std::string(25, 'H');
  }
  const std::string base = Folder("base", trials_, Plans());
  const GateBaseline b = ReadGateBaseline(Baseline(base));
  EXPECT_TRUE(RunGate(b, base).moves.empty());
  std::vector<Trial> moved = trials_;
  for (Trial& t : moved) t.by_direction = "Hx" + std::string(24, 'H');
  const GateResult r = RunGate(b, Folder("moved", moved, Plans()));
  EXPECT_FALSE(Moved(r, "held_directions", "worse"));
  EXPECT_FALSE(Moved(r, "held_directions", "lenient"));
  ASSERT_TRUE(Moved(r, "held_by_direction", "worse", "pooled all rows, direction 2 (")) << GateMarkdown(r, "b");
  ASSERT_TRUE(Moved(r, "held_by_direction", "lenient", "pooled all rows, direction 1 ("));
  EXPECT_TRUE(Moved(r, "held_by_direction", "worse", "pooled box2d magnitude=0.1, direction 2"));
  for (const GateMove& m : r.moves) {
    if (m.measure == "held_by_direction" && m.row.rfind("pooled all rows, direction 2", 0) == 0) {
      EXPECT_EQ(m.baseline, "80/80 held");
      EXPECT_EQ(m.now, "0/80 held");
      EXPECT_NEAR(m.p, 2 * std::pow(0.5, 80), 1e-30);
    }
  }
  EXPECT_NE(r.replay.find("25/26 directions Hx"), std::string::npos) << r.replay;
  // A folder written before the column is compared on the other measures,
  // and a note says so.
  const GateResult earlier = RunGate(b, Folder("earlier", moved, Plans(), true));
  EXPECT_TRUE(earlier.moves.empty()) << GateMarkdown(earlier, "b");
  EXPECT_EQ(std::count_if(earlier.notes.begin(), earlier.notes.end(),
                          [](const std::string& n) {
                            return n.find("80 pairs without each direction's outcome") != std::string::npos;
                          }),
            1)
      << GateMarkdown(earlier, "b");
  // A malformed field is named.
  std::vector<Trial> bad = trials_;
  bad[0].by_direction = "HHx";
  EXPECT_NE(ThrownMessage([&] {
              ReadGateRows(Folder("bad", bad, Plans()));
            }).find("held_by_direction 'HHx' must be one H or x per direction (26)"),
            std::string::npos);
}

// Breaking magnitudes, where a sweep ran: a change that moves them (even
// one no held outcome sees) fails in its direction, on the weakest
// direction's and on each pair's directions by majority; a tie within the
// printed digits does not.
TEST_F(GateTest, BreakingMagnitudesAreComparedPairByPair) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.2, 3.0);
  for (Trial& t : trials_) {
    t.held = true;
    t.held_directions = 26;
    for (int d = 0; d < 26; ++d) t.breaking.push_back(u(rng));
  }
  const std::string base = Folder("base", trials_, Plans());
  const GateBaseline b = ReadGateBaseline(Baseline(base));
  const GateResult same = RunGate(b, base);
  EXPECT_TRUE(same.moves.empty()) << GateMarkdown(same, "b");
  // 2 rows and 7 pools, now with the two breaking measures.
  EXPECT_EQ(same.tests, (2u + 7u) * 6u + 3u * 26u);
  std::vector<Trial> tie = trials_, weaker = trials_, stronger = trials_;
  for (Trial& t : tie) t.breaking[3] *= 1.000001;
  EXPECT_TRUE(RunGate(b, Folder("tie", tie, Plans())).moves.empty());
  // One direction (not the weakest) of every trial breaks 3% earlier.
  for (Trial& t : weaker) {
    const size_t strongest =
        static_cast<size_t>(std::max_element(t.breaking.begin(), t.breaking.end()) - t.breaking.begin());
    t.breaking[strongest] *= 0.97;
  }
  const GateResult w = RunGate(b, Folder("weaker", weaker, Plans()));
  EXPECT_TRUE(Moved(w, "breaking_by_direction", "worse", "pooled all rows")) << GateMarkdown(w, "b");
  EXPECT_FALSE(Moved(w, "breaking_magnitude", "worse"));
  EXPECT_FALSE(Moved(w, "held", "worse"));
  EXPECT_NE(w.replay.find("breaking "), std::string::npos) << w.replay;
  // Every direction holds 3% more: lenient, on both measures, and said so.
  for (Trial& t : stronger)
    for (double& x : t.breaking) x *= 1.03;
  const GateResult s = RunGate(b, Folder("stronger", stronger, Plans()));
  EXPECT_TRUE(Moved(s, "breaking_magnitude", "lenient", "pooled all rows")) << GateMarkdown(s, "b");
  EXPECT_TRUE(Moved(s, "breaking_by_direction", "lenient", "pooled all rows"));
  EXPECT_NE(GateMarkdown(s, "b").find("Lenient: grasps hold more"), std::string::npos);
  // A malformed field is named.
  std::vector<Trial> bad = trials_;
  bad[0].breaking.pop_back();
  EXPECT_NE(ThrownMessage([&] {
              ReadGateRows(Folder("bad", bad, Plans()));
            }).find("breaking_by_direction has 25 values, one per direction (26) expected"),
            std::string::npos);
}

TEST_F(GateTest, SeedsContactsAndPlansMustNotMove) {
  const std::string base = Folder("base", trials_, Plans());
  const GateBaseline b = ReadGateBaseline(Baseline(base));
  std::vector<Trial> shifted = trials_;
  shifted[3].seed += 1;
  shifted[5].s1 += 0.01;
  const GateResult r = RunGate(b, Folder("shifted", shifted, Plans()));
  ASSERT_TRUE(Moved(r, "pairing", "changed", "box2d")) << GateMarkdown(r, "b");
  for (const GateMove& m : r.moves) {
    if (m.measure == "pairing") {
      EXPECT_NE(m.effect.find("2 trials do not pair"), std::string::npos) << m.effect;
    }
  }
  const GateResult p = RunGate(b, Folder("replanned", trials_, Plans(12.75)));
  ASSERT_TRUE(Moved(p, "arcs", "changed", "plan ellipse40 mu=0.3 optimal rank 1")) << GateMarkdown(p, "b");
  for (const GateMove& m : p.moves) {
    if (m.measure == "arcs") {
      EXPECT_NE(m.effect.find("feeds ellipse40 mu=0.3 regions error=0.01 magnitude=0.1 box2d"), std::string::npos)
          << m.effect;
    }
  }
  // A row of the baseline that was not run.
  fs::remove(fs::path(base) / "trials.csv");
  EXPECT_NE(ThrownMessage([&] { RunGate(b, base); }).find("trials.csv"), std::string::npos);
}

TEST_F(GateTest, BadBaselinesAreRefusedWithTheirProblem) {
  const std::string base = Folder("base", trials_, Plans());
  const std::string good = Baseline(base);
  EXPECT_NO_THROW(ReadGateBaseline(good));
  EXPECT_EQ(ThrownMessage([&] { ReadGateBaseline((dir_ / "none.json").string()); }),
            "--check " + (dir_ / "none.json").string() + ": baseline file does not exist");
  const auto refused = [&](const std::string& text, const std::string& pattern) {
    const std::string path = (dir_ / "bad.json").string();
    WriteFileAtomic(path, text);
    const std::string m = ThrownMessage([&] { ReadGateBaseline(path); });
    EXPECT_TRUE(std::regex_search(m, std::regex(pattern))) << m;
  };
  const std::string text = ReadFileText(good);
  refused(text.substr(0, text.size() / 2), "bad\\.json: not valid JSON");
  json j = json::parse(text);
  const auto with = [&](const char* key, const json& v) {
    json k = j;
    k[key] = v;
    return k.dump();
  };
  refused(with("rows", json::array()), "rows must be a non-empty array");
  refused(with("alpha", 0.0), "alpha must be a number in \\(0, 0\\.5\\], got 0");
  refused(with("alpha", -0.01), "alpha must be a number in \\(0, 0\\.5\\]");
  refused(with("alpha", 0.6), "alpha must be a number in \\(0, 0\\.5\\], got 0\\.6");
  refused(with("alpha", "0.01"), "alpha must be a number");
  refused(with("fault", "preload_low"), "written with the fault 'preload_low' active");
  refused(with("format", "x"), "not a baseline of this gate");
  refused(json{{"test", "one-sided Fisher"}, {"alpha", 0.01}, {"rows", json::array()}}.dump(),
          "not a baseline of this gate");
  json empty_row = j;
  empty_row["rows"][0]["trials"] = json::array();
  refused(empty_row.dump(), "row 'ellipse40 mu=0\\.3 regions error=0\\.01 magnitude=0\\.1 box2d' has no trials");
  json bad_trial = j;
  bad_trial["rows"][0]["trials"][0] = "1,5,x,2,3,ok,1,26,26,0.1,0.1," + std::string(26, 'H');
  refused(bad_trial.dump(), "s1 'x' is not a number");
}

// A baseline must be of the spec it checks: the message names the field.
TEST(Regression, ABaselineOfAnotherSpecOrProtocolIsNamed) {
  const std::string dir = std::string(TRIGRASP_SOURCE_DIR) + "/scenarios/experiments";
  const std::string text =
      "name = \"t\"\nseed = 1\ntrials = 2\n[[objects]]\nfile = \"../objects/ellipse40.csv\"\n"
      "[[objects]]\nfile = \"../../no_such_dataset_folder/x.png\"\noptional = true\n"
      "[matrix]\nmu = [0.3]\nmethods = [\"centres\"]\nposition_error = [0.0]\nmagnitude = [0.05]\n"
      "engines = [\"box2d\"]\n";
  const ExperimentSpec spec = ParseSpec(text, "t.toml", dir);
  ASSERT_EQ(spec.objects.size(), 1u);
  ASSERT_EQ(spec.skipped_objects.size(), 1u);  // optional, its folder absent: left out
  EXPECT_EQ(spec.skipped_objects[0].name, "x");
  GateBaseline b;
  b.source = "b.json";
  json identity = json::parse(GateIdentity(spec));
  identity["objects"].push_back({{"name", "x"}, {"file", "x.png"}});  // a skipped object's rows are left out
  b.identity_text = identity.dump();
  EXPECT_NO_THROW(RequireBaselineFits(b, spec));
  identity["protocol"]["hold_time"] = 0.5;
  b.identity_text = identity.dump();
  EXPECT_EQ(ThrownMessage([&] { RequireBaselineFits(b, spec); }),
            "--check b.json: a baseline of another spec or protocol than t.toml: identity.protocol.hold_time is 0.5 "
            "in the baseline, 1.0 in the spec (after an intended change, rewrite it with --write-baseline)");
  // Never written with an object skipped, or with a fault active.
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] { RequireBaselineWritable(spec); }),
                                std::regex("--write-baseline needs every object of t\\.toml; skipped: x")));
  ExperimentSpec whole = spec;
  whole.skipped_objects.clear();
  EXPECT_NO_THROW(RequireBaselineWritable(whole));
  ::setenv("TRIGRASP_FAULT", "damping_low", 1);
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] { RequireBaselineWritable(whole); }),
                                std::regex("TRIGRASP_FAULT='damping_low' is active")));
  ::unsetenv("TRIGRASP_FAULT");
  // A spec without the optional key keeps refusing a missing dataset folder.
  const std::string required =
      text.substr(0, text.find("optional = true\n")) + text.substr(text.find("optional = true\n") + 16);
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] { ParseSpec(required, "t.toml", dir); }),
                                std::regex("dataset folder .* is absent")));
}

// Every fault has a name that TRIGRASP_FAULT selects, and there are at least
// 16 of them.
TEST(Regression, FaultsHaveNames) {
  EXPECT_GE(AllFaults().size(), 16u);
  for (Fault f : AllFaults()) {
    ::setenv("TRIGRASP_FAULT", FaultName(f).c_str(), 1);
    EXPECT_EQ(ActiveFault(), f) << FaultName(f);
  }
  ::setenv("TRIGRASP_FAULT", "no_such_fault", 1);
  EXPECT_TRUE(
      std::regex_search(ThrownMessage([] { ActiveFault(); }),
                        std::regex("TRIGRASP_FAULT='no_such_fault' is not a fault; known: box2d_friction_low")));
  ::unsetenv("TRIGRASP_FAULT");
  EXPECT_EQ(ActiveFault(), Fault::kNone);
}

}  // namespace
}  // namespace trigrasp::experiment
