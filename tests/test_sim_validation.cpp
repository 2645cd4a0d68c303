#include "trigrasp/sim/validation.hpp"

#include "support/engine_test.hpp"
#include "support/test_objects.hpp"
#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/planar.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <regex>

namespace trigrasp::sim {
namespace {

using ValidationInEveryEngine = EngineTest;

TEST(Validation, RegionArcsAreTheCertifiedPositionArcsInEngineArcLength) {
  const SimObject e = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  const RegionArc a = MakeRegionArc(e, PositionArc{25.25, 4.5});  // 25.25 .. 29.75
  EXPECT_NEAR(a.s_begin, 25.25, 1e-9);
  EXPECT_NEAR(a.s_end, 29.75, 1e-9);
  EXPECT_NEAR(a.arc_length, ArcAtPosition(e, 29.75) - ArcAtPosition(e, 25.25), 1e-12);
  EXPECT_NEAR(a.PositionAt(e, 0.0), 25.25, 1e-9);
  EXPECT_NEAR(a.PositionAt(e, 1.0), 29.75, 1e-9);
  // A wrapping arc: 37.5 .. 40, 1 .. 5.5.
  const RegionArc w = MakeRegionArc(e, PositionArc{37.5, 8.0});
  EXPECT_NEAR(w.s_begin, 37.5, 1e-9);
  EXPECT_NEAR(w.s_end, 5.5, 1e-9);
  EXPECT_NEAR(w.arc_length, e.arc_engine.back() - ArcAtPosition(e, 37.5) + ArcAtPosition(e, 5.5), 1e-12);
  // A single sample is a point.
  EXPECT_EQ(MakeRegionArc(e, PositionArc{7.0, 0.0}).arc_length, 0.0);
}

// A finger aimed inside a concave corner is moved out and touches elsewhere,
// at a normal the certificate need not cover: DrawAim redraws it, so that
// every aim rests where it was aimed in the skin of every engine, and the
// aims it gives are the arc's uniform draws that rest, in order.
TEST(Validation, RegionAimsRestWhereTheyAreAimedInEveryEngine) {
  // An L-shaped hexagon with a reflex corner at sample 4.
  const SimObject o = PrepareObject(testing::MakeLShape());
  const FingerRest rest{0.02, EngineSkins()};
  ASSERT_FALSE(rest.skins.empty());
  EXPECT_FALSE(rest.At(o, 3.99));                                    // next to the corner: moved out
  EXPECT_TRUE(rest.At(o, 3.5));                                      // mid-edge
  const RegionArc across = MakeRegionArc(o, PositionArc{3.5, 1.0});  // 3.5 .. 4.5, the corner inside
  std::mt19937_64 rng(7);
  std::mt19937_64 replay(7);
  int near_corner = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::optional<double> aim = across.DrawAim(o, rng, rest);
    ASSERT_TRUE(aim);
    double expected = across.PositionAt(o, Uniform01(replay));
    while (!rest.At(o, expected)) expected = across.PositionAt(o, Uniform01(replay));
    EXPECT_EQ(*aim, expected);
    EXPECT_GE(*aim, 3.5 - 1e-12);
    EXPECT_LE(*aim, 4.5 + 1e-12);
    for (double skin : rest.skins) {
      EXPECT_FALSE(LocateContact(o, *aim, rest.finger_radius, skin).moved_out) << *aim << " skin " << skin;
    }
    if (std::abs(*aim - 4.0) < 0.2) ++near_corner;
  }
  EXPECT_GT(near_corner, 0);  // close to the corner on both sides, only not within its reach
  // An arc within the corner's reach has no place where a finger rests.
  std::mt19937_64 none(1);
  EXPECT_FALSE(MakeRegionArc(o, PositionArc{3.995, 0.01}).DrawAim(o, none, rest));
}

// The analytic verdict of the engines' contacts (LocateContact, in the skin
// of every engine, as trials make them) at region aims (DrawAim, as trials
// draw them) on the certified arcs: force closure every time, because an
// aim rests where it is aimed and the certificate covers the polygon the
// engines simulate, with its normals.
TEST(Validation, ContactsOnCertifiedArcsAreForceClosureByConstruction) {
  std::mt19937_64 rng(2026);
  const ProtocolParams params;
  const FingerRest rest{params.finger_radius, EngineSkins()};
  long long draws = 0;
  for (const auto& s : MakeScenarioObjects()) {
    const SimObject o = PrepareObject(s.object);
    for (double mu : {0.3, 0.5}) {
      PlannerOptions options;
      options.max_grasps = 1;
      const Plan plan = MakeRegionPlanner("optimal")->Run(o.object, mu, options);
      const IndependentRegions* g = BestPlaceableGrasp(plan.grasps);
      if (!g) continue;
      const auto arcs = GraspArcs(o, *g);
      for (int k = 0; k < 9000; ++k, ++draws) {
        std::array<double, 3> aim{};
        for (size_t f = 0; f < 3; ++f) {
          const std::optional<double> a = arcs[f].DrawAim(o, rng, rest);
          ASSERT_TRUE(a) << s.file << " mu " << mu << " arc " << f + 1;
          aim[f] = *a;
        }
        for (double skin : rest.skins) {
          Triple t;
          for (size_t f = 0; f < 3; ++f) t[f] = ToContact(LocateContact(o, aim[f], params.finger_radius, skin));
          ASSERT_TRUE(IsForceClosure(t, mu)) << s.file << " mu " << mu << " draw " << k << " skin " << skin;
        }
      }
    }
  }
  EXPECT_GE(draws, 100000);
}

// The default planner's plan at the run's mu.
Plan PlanFor(const SimObject& object, const ValidationConfig& c) {
  PlannerOptions options;
  options.max_grasps = 1;
  return MakeRegionPlanner("optimal")->Run(object.object, c.mu, options);
}

TEST_P(ValidationInEveryEngine, ResultsDoNotDependOnTheThreadCount) {
  const SimObject e = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  ValidationConfig c;
  c.mu = 0.5;
  c.trials = 6;
  c.seed = 99;
  c.threads = 1;
  const ValidationResult one = RunValidation(*engine_, e, PlanFor(e, c), c);
  c.threads = 3;
  const ValidationResult three = RunValidation(*engine_, e, PlanFor(e, c), c);
  ASSERT_TRUE(one.found);
  ASSERT_EQ(one.regions.size(), 6u);
  ASSERT_EQ(one.baseline.size(), 6u);
  ASSERT_EQ(three.regions.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    for (const bool baseline : {false, true}) {
      const auto& a = baseline ? one.baseline[k] : one.regions[k];
      const auto& b = baseline ? three.baseline[k] : three.regions[k];
      EXPECT_EQ(a.seed, b.seed);
      EXPECT_EQ(a.s, b.s);
      EXPECT_EQ(a.verdict.held, b.verdict.held);
      EXPECT_EQ(a.verdict.held_directions, b.verdict.held_directions);
      EXPECT_EQ(a.verdict.max_displacement, b.verdict.max_displacement);
    }
  }
  // Region contacts lie on their arcs.
  for (const auto& t : one.regions) {
    for (int k = 0; k < 3; ++k) {
      const RegionArc& arc = one.arcs[static_cast<size_t>(k)];
      double d = ArcAtPosition(e, t.s[static_cast<size_t>(k)]) - arc.arc_begin;
      if (d < 0) d += e.arc_engine.back();
      EXPECT_LE(d, arc.arc_length + 1e-9);
    }
  }
  // The planner's regions are force closure on the ellipse: the trials agree.
  EXPECT_GE(one.regions_summary.held, 5);
}

TEST_P(ValidationInEveryEngine, StopFlagEndsTheRunWithTheFinishedTrials) {
  const SimObject e = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  ValidationConfig c;
  c.trials = 50;
  c.threads = 1;
  std::atomic<bool> stop{false};
  RunControl control;
  control.stop = &stop;
  control.progress = [&stop](long long done, long long) {
    if (done == 3) stop = true;
  };
  const ValidationResult r = RunValidation(*engine_, e, PlanFor(e, c), c, control);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.regions.size() + r.baseline.size(), 3u);
}

TEST_P(ValidationInEveryEngine, BadCountsAreRejected) {
  const SimObject e = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  ValidationConfig c;
  c.trials = 0;
  try {
    RunValidation(*engine_, e, PlanFor(e, c), c);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_TRUE(std::regex_search(err.what(), std::regex("trials must be >= 1, got 0")));
  }
}

TEST_P(ValidationInEveryEngine, APlanForAnotherFrictionIsRejected) {
  const SimObject e = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  ValidationConfig c;
  c.mu = 0.5;
  c.trials = 1;
  ValidationConfig other = c;
  other.mu = 0.3;
  try {
    RunValidation(*engine_, e, PlanFor(e, other), c);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_TRUE(std::regex_search(err.what(), std::regex("plan was made at mu 0.3")));
  }
}

// A grasp whose first arc is the reflex corner of an L alone: no finger rests
// there in any draw, and the run says so instead of simulating a contact the
// certificate does not cover.
TEST_P(ValidationInEveryEngine, AnArcWhereNoFingerRestsIsNamed) {
  const SimObject l = PrepareObject(testing::MakeLShape());
  IndependentRegions g;
  g.I = {3, 1};
  g.J = {0, 1};
  g.K = {4, 1};
  g.verified = true;
  g.arcs_certified = true;
  g.arcs = {PositionArc{4.0, 0.0}, PositionArc{1.5, 0.5}, PositionArc{5.25, 0.5}};
  Plan plan;
  plan.method = "optimal";
  plan.mu = 0.5;
  plan.grasps = {g};
  ValidationConfig c;
  c.mu = 0.5;
  c.trials = 2;
  c.threads = 1;
  c.rest_skins = EngineSkins();
  try {
    RunValidation(*engine_, l, plan, c);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_TRUE(std::regex_search(err.what(), std::regex("no finger rests on arc 1 of the grasp in 1000 draws")))
        << err.what();
  }
}

TRIGRASP_INSTANTIATE_FOR_ENGINES(ValidationInEveryEngine);

}  // namespace
}  // namespace trigrasp::sim
