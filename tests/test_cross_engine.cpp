// Pairing, agreement and explanations of the cross-engine comparison, and a
// tiny run of both engines on identical trials.

#include "trigrasp/sim_cross/cross_engine.hpp"

#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>

namespace trigrasp::sim {
namespace {

LabelledTrial Trial(const std::string& object, std::array<double, 3> s, bool held, Label label = Label::kClearFc) {
  LabelledTrial t;
  t.object = object;
  t.s = s;
  t.mu = 0.5;
  t.verdict.held = held;
  t.verdict.undisturbed_held = true;
  t.label = label;
  t.analytic_fc = label != Label::kNotFc;
  t.verdict.directions = 26;
  t.verdict.held_directions = held ? 26 : 24;
  return t;
}

TEST(CrossEngine, PairsByObjectAndContactsAndCountsTheRest) {
  const std::vector<LabelledTrial> a = {Trial("disc", {1, 2, 3}, true), Trial("disc", {4, 5, 6}, false),
                                        Trial("star", {1, 2, 3}, true)};
  const std::vector<LabelledTrial> b = {Trial("star", {1, 2, 3}, false), Trial("disc", {1, 2, 3}, true),
                                        Trial("disc", {7, 8, 9}, true)};
  long long unpaired = 0;
  const auto p = PairLabelled("random", a, b, unpaired);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(unpaired, 2);  // (disc, 4 5 6) only in a, (disc, 7 8 9) only in b
  EXPECT_TRUE(p[0].agree);
  EXPECT_FALSE(p[1].agree);
  EXPECT_EQ(p[1].object, "star");
  const Agreement g = ComputeAgreement(p);
  EXPECT_EQ(g.trials, 2);
  EXPECT_EQ(g.agree, 1);
  EXPECT_DOUBLE_EQ(g.rate, 0.5);
}

TEST(CrossEngine, UndecidableTrialsAreLeftOutOfTheDecidableRate) {
  long long unpaired = 0;
  const auto p =
      PairLabelled("random", {Trial("o", {1, 2, 3}, true, Label::kUndecidable), Trial("o", {2, 3, 4}, true)},
                   {Trial("o", {1, 2, 3}, false, Label::kUndecidable), Trial("o", {2, 3, 4}, true)}, unpaired);
  const Agreement g = ComputeAgreement(p);
  EXPECT_EQ(g.trials, 2);
  EXPECT_EQ(g.agree, 1);
  EXPECT_EQ(g.decidable, 1);
  EXPECT_EQ(g.decidable_agree, 1);
}

TEST(CrossEngine, ExplanationNamesTheEnginesAndTheCause) {
  long long unpaired = 0;
  auto p = PairLabelled("random", {Trial("o", {1, 2, 3}, true, Label::kMarginalFc)},
                        {Trial("o", {1, 2, 3}, false, Label::kMarginalFc)}, unpaired);
  ASSERT_EQ(p.size(), 1u);
  p[0].margin_deg = 2.5;
  const std::string e = ExplainDisagreement(p[0], {"box2d", "bullet"}, 0.01);
  EXPECT_TRUE(std::regex_search(e, std::regex("^box2d held, bullet failed \\(24/26 directions\\)"))) << e;
  EXPECT_TRUE(std::regex_search(e, std::regex("marginal force closure \\(friction margin 2\\.50 deg\\)"))) << e;
  EXPECT_TRUE(std::regex_search(e, std::regex("failed only 2 of 26 directions"))) << e;
  p[0].verdict[1].held = true;
  p[0].agree = true;
  EXPECT_EQ(ExplainDisagreement(p[0], {"box2d", "bullet"}, 0.01), "");
}

// The tally's cause comes from the trial's facts, in the explanation's order.
TEST(CrossEngine, DisagreementCauseFollowsTheFacts) {
  long long unpaired = 0;
  auto p = PairLabelled("random", {Trial("o", {1, 2, 3}, true)}, {Trial("o", {1, 2, 3}, false)}, unpaired);
  ASSERT_EQ(p.size(), 1u);
  PairedTrial t = p[0];
  EXPECT_EQ(DisagreementCause(t), "borderline disturbance (few directions)");  // 24 of 26 held
  t.verdict[1].held_directions = 10;
  EXPECT_EQ(DisagreementCause(t), "other");
  t.verdict[1].held_directions = 0;
  t.verdict[1].undisturbed_held = false;
  EXPECT_EQ(DisagreementCause(t), "lost while settling");
  EXPECT_NE(ExplainDisagreement(t, {"box2d", "bullet"}, 0.01).find("while settling"), std::string::npos);
  t.moved_out = true;
  EXPECT_EQ(DisagreementCause(t), "finger in a concave corner");
  t.label = LabelName(Label::kMarginalFc);
  EXPECT_EQ(DisagreementCause(t), "marginal force closure");
  t.label = LabelName(Label::kUndecidable);
  EXPECT_EQ(DisagreementCause(t), "undecidable: friction margin below the vertex faceting");
  t.verdict[1].held = true;
  t.agree = true;
  EXPECT_EQ(DisagreementCause(t), "");
}

TEST(CrossEngine, DrawsTheJudgeTriplesOfTheSameSeeds) {
  const std::vector<SimObject> objects = {PrepareObject(BuiltinJudgeObjects()[1])};
  JudgeConfig config;
  config.triples_per_object = 7;
  config.vertex_triples_per_object = 3;
  config.threshold_triples_per_object = 2;
  const double skin = 0.01;
  const auto work = DrawLabelledWork(objects, config, skin);
  const auto random = SampleTriples(objects[0], 7, TrialSeed(config.seed, 0x62, 0), config.params, skin);
  const auto vertex = SampleTriples(objects[0], 3, TrialSeed(config.seed, 0x64, 0), config.params, skin, true);
  std::vector<std::array<double, 3>> got_random, got_vertex;
  int doubles = 0, halves = 0;
  for (const auto& w : work) {
    if (w.set == "random") got_random.push_back(w.s);
    if (w.set == "vertex") got_vertex.push_back(w.s);
    doubles += w.set == "threshold_double";
    halves += w.set == "threshold_half";
  }
  EXPECT_EQ(got_random, random);
  EXPECT_EQ(got_vertex, vertex);
  EXPECT_EQ(doubles, 2);
  EXPECT_EQ(halves, 2);
}

TEST(CrossEngine, BothEnginesRunTheSameTrials) {
  const auto names = AvailableEngines();
  if (std::find(names.begin(), names.end(), "bullet") == names.end()) GTEST_SKIP() << "built without Bullet";
  const auto box2d = MakeEngine("box2d");
  const auto bullet = MakeEngine("bullet");
  const std::vector<SimObject> objects = {PrepareObject(BuiltinJudgeObjects()[0])};
  JudgeConfig config;
  config.threads = 2;
  config.triples_per_object = 3;
  config.vertex_triples_per_object = 0;
  config.threshold_triples_per_object = 1;
  config.disc_sides = 32;
  const auto work = DrawLabelledWork(objects, config, 0.01);
  const CrossJudge c = RunCrossJudge({box2d.get(), bullet.get()}, objects, config, work);
  ASSERT_EQ(c.labelled.size(), work.size());
  for (size_t k = 0; k < work.size(); ++k) {
    EXPECT_EQ(c.labelled[k].s, work[k].s);
    EXPECT_EQ(c.labelled[k].mu[0], work[k].mu);
    EXPECT_EQ(c.labelled[k].mu[1], work[k].mu);
  }
  EXPECT_EQ(c.judge[0].engine, "box2d");
  EXPECT_EQ(c.judge[1].engine, "bullet");
  EXPECT_EQ(c.judge[0].random.trials.size(), 3u);
  EXPECT_EQ(c.judge[1].threshold.at_double.size(), 1u);
  EXPECT_EQ(c.judge[1].threshold.at_half.size(), 1u);
}

}  // namespace
}  // namespace trigrasp::sim
