// Fast subsets of the judge checks; `trigrasp judge` runs the full ones.
#include "trigrasp/sim/judge.hpp"

#include "support/engine_test.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include <gtest/gtest.h>

namespace trigrasp::sim {
namespace {

using JudgeInEveryEngine = EngineTest;

std::vector<SimObject> Objects() {
  std::vector<SimObject> out;
  for (const auto& o : BuiltinJudgeObjects()) out.push_back(PrepareObject(o));
  return out;
}

TEST_P(JudgeInEveryEngine, DiscBreakingTorqueIsThreeMuFR) {
  const DiscTorqueCheck c = CheckDiscTorque(*engine_, 128, 0.5, ProtocolParams{}, 7);
  EXPECT_TRUE(c.pass) << c.ratio[0] << " " << c.ratio[1];
  EXPECT_NEAR(c.contact_radius, 1.0 + engine_->Info().polygon_skin, 2e-3);
}

TEST_P(JudgeInEveryEngine, RandomTriplesSubsetAgreesWithTheExactTest) {
  JudgeConfig config;
  config.seed = 5;
  config.triples_per_object = 16;
  config.threads = 2;
  const RandomTriplesCheck c = CheckRandomTriples(*engine_, Objects(), config);
  EXPECT_EQ(c.trials.size(), 48u);
  const auto& h = c.confusion.held;
  const auto& f = c.confusion.failed;
  EXPECT_GT(h[0] + f[0], 5);  // Some clear force closure...
  EXPECT_GT(h[2] + f[2], 5);  // ...and some not.
  EXPECT_TRUE(c.pass) << "clear FC held " << c.held_rate_clear_fc << ", non-FC failed " << c.failed_rate_not_fc;
}

TEST_P(JudgeInEveryEngine, FrictionThresholdSubset) {
  JudgeConfig config;
  config.seed = 6;
  config.threshold_triples_per_object = 4;
  config.threads = 2;
  const ThresholdCheck c = CheckFrictionThreshold(*engine_, Objects(), config);
  EXPECT_EQ(c.at_double.size(), 12u);
  for (size_t k = 0; k < c.at_double.size(); ++k) {
    EXPECT_NEAR(c.at_double[k].mu, 4.0 * c.at_half[k].mu, 1e-12);
    EXPECT_TRUE(c.at_double[k].analytic_fc);
    EXPECT_FALSE(c.at_half[k].analytic_fc);
  }
  EXPECT_TRUE(c.pass) << c.held_double << "/" << c.decided_double << " " << c.failed_half << "/" << c.decided_half;
}

TEST_P(JudgeInEveryEngine, VertexContactsNearTheirCriticalFrictionAreUndecidable) {
  const SimObject disc = PrepareObject(BuiltinJudgeObjects()[0]);
  // Integer positions are vertices: faceting is half the exterior angle there.
  JudgeConfig config;
  const LabelledTrial t =
      RunLabelledTrial(*engine_, disc, {1.0, 14.0, 27.0}, 0.5, config.params, config.clear_margin_deg);
  EXPECT_GT(t.faceting_deg, 0.0);
  EXPECT_EQ(t.label == Label::kUndecidable, std::abs(t.margin_deg) < t.faceting_deg);
}

TEST_P(JudgeInEveryEngine, LabelledTrialHoldsRunTrialsVerdictWhole) {
  const SimObject ellipse = PrepareObject(BuiltinJudgeObjects()[0]);
  const ProtocolParams params;
  const std::array<double, 3> s = {3.5, 17.2, 30.1};
  const LabelledTrial t = RunLabelledTrial(*engine_, ellipse, s, 0.5, params, 5.0);
  const GraspSetup g = PrepareGrasp(ellipse, s, 0.5, params, engine_->Info().polygon_skin);
  const TrialResult r = RunTrial(*engine_, ellipse, g, params);
  const TrialVerdict& expected = r;
  EXPECT_EQ(t.verdict, expected);
  EXPECT_EQ(t.verdict.directions, params.directions);
  EXPECT_GT(t.verdict.max_rotation_deg, 0.0);  // every field is kept, not only those the judge prints
}

TRIGRASP_INSTANTIATE_FOR_ENGINES(JudgeInEveryEngine);

}  // namespace
}  // namespace trigrasp::sim
