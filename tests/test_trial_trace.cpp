// Tests of trial_trace.hpp: a traced trial is the untraced one to the bit,
// each run's CSV holds every step the protocol simulated (the settle's, then
// the run's hold) with the poses the world reported, and its SVG animates
// the object, the fingers and, for a disturbed run, the disturbance arrow.

#include "trigrasp/sim_report/trial_trace.hpp"

#include "trigrasp/sim/directions.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/sim_report/simulate_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace trigrasp::sim {
namespace {

size_t DataRows(const std::string& csv) {
  size_t rows = 0;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) rows += !line.empty() && line[0] != '#' && line.rfind("phase,", 0) != 0;
  return rows;
}

TEST(TrialTrace, ATracedTrialIsTheTrialAndEachRunHasEveryStep) {
  const auto engine = MakeEngine("box2d");
  const SimObject object = PrepareObject(BuiltinJudgeObjects()[0]);
  ProtocolParams params;
  params.magnitude = 0.6;  // strong enough that some directions fail
  const GraspSetup grasp = PrepareGrasp(object, {3.5, 17.2, 30.1}, 0.5, params, engine->Info().polygon_skin);
  const TrialResult plain = RunTrial(*engine, object, grasp, params);
  const TracingEngine traced(*engine);
  const TrialResult t = RunTrial(traced, object, grasp, params);
  EXPECT_EQ(static_cast<const TrialVerdict&>(t), static_cast<const TrialVerdict&>(plain));
  ASSERT_EQ(traced.worlds().size(), 1 + t.runs.size());
  const auto files = RenderTrialTrace(object, grasp, params, t, traced.worlds(), "box2d", "trace/");
  std::map<std::string, std::string> by_name(files.begin(), files.end());
  ASSERT_EQ(by_name.size(), 2 * t.runs.size());
  const size_t settle = traced.worlds()[0].steps.size();
  for (size_t r = 0; r < t.runs.size(); ++r) {
    const std::string name =
        r == 0 ? "trace/undisturbed" : "trace/direction-" + std::string(r < 10 ? "0" : "") + std::to_string(r);
    SCOPED_TRACE(name);
    ASSERT_EQ(by_name.count(name + ".csv"), 1u);
    const std::string& csv = by_name.at(name + ".csv");
    EXPECT_EQ(DataRows(csv), settle + traced.worlds()[r + 1].steps.size());
    // The steps the protocol counted: the settle's and the hold's.
    EXPECT_EQ(static_cast<int>(DataRows(csv)), t.runs[r].steps);
    EXPECT_NE(csv.find(t.runs[r].held ? "; held." : "; not held."), std::string::npos);
    // The last row's object position is the world's last state, in object units.
    const Eigen::Vector2d last =
        traced.worlds()[r + 1].steps.back().state.object.position / object.length_scale + object.origin_object;
    const std::string tail = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    std::istringstream fields(tail);
    std::string phase, step, time, x, y;
    std::getline(fields, phase, ',');
    std::getline(fields, step, ',');
    std::getline(fields, time, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    EXPECT_EQ(phase, "hold");
    EXPECT_NEAR(std::stod(x), last.x(), 1e-8);
    EXPECT_NEAR(std::stod(y), last.y(), 1e-8);
    const std::string& svg = by_name.at(name + ".svg");
    EXPECT_NE(svg.find("<animateTransform attributeName=\"transform\" type=\"translate\""), std::string::npos);
    EXPECT_NE(svg.find("<animateTransform attributeName=\"transform\" type=\"rotate\""), std::string::npos);
    for (const char* f : {"finger-1", "finger-2", "finger-3"}) EXPECT_NE(svg.find(f), std::string::npos) << f;
    EXPECT_EQ(svg.find("id=\"disturbance\"") != std::string::npos, r > 0);
  }
}

TEST(TrialTrace, SimulateWithATraceGivesTheSameReportAndTheFiles) {
  const auto engine = MakeEngine("box2d");
  const Object ellipse = BuiltinJudgeObjects()[0];
  const SimulateReport plain =
      RunSimulateReport({engine.get()}, ellipse, "e.csv", {3.5, 17.2, 30.1}, 0.5, {}, std::nullopt);
  const SimulateReport traced =
      RunSimulateReport({engine.get()}, ellipse, "e.csv", {3.5, 17.2, 30.1}, 0.5, {}, std::nullopt, true);
  EXPECT_EQ(traced.json, plain.json);
  EXPECT_EQ(traced.summary, plain.summary);
  EXPECT_TRUE(plain.trace_files.empty());
  EXPECT_EQ(traced.trace_files.size(), 2u * 27);  // the undisturbed run and 26 directions
}

}  // namespace
}  // namespace trigrasp::sim
