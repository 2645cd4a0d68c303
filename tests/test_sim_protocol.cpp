#include "trigrasp/sim/protocol.hpp"

#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/engines.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace trigrasp::sim {
namespace {

TEST(Protocol, DiscAt120DegreesHoldsAndIsForceClosure) {
  const SimObject disc = PrepareObject(MakeDisc(64, 0.05));
  const auto engine = MakeEngine("box2d");
  ProtocolParams params;
  const GraspSetup g = PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, engine->Info().polygon_skin);
  EXPECT_TRUE(g.analytic_fc);
  EXPECT_TRUE(g.preload.equilibrium);
  const TrialResult r = RunTrial(*engine, disc, g, params);
  EXPECT_TRUE(r.held) << r.held_directions << "/" << r.directions << " disp " << r.max_displacement;
  EXPECT_EQ(r.directions, 26);
}

TEST(Protocol, TwoFingersOnOneSideFail) {
  const SimObject disc = PrepareObject(MakeDisc(64, 0.05));
  const auto engine = MakeEngine("box2d");
  ProtocolParams params;
  const GraspSetup g = PrepareGrasp(disc, {1.5, 5.5, 9.5}, 0.3, params, engine->Info().polygon_skin);
  EXPECT_FALSE(g.analytic_fc);
  const TrialResult r = RunTrial(*engine, disc, g, params);
  EXPECT_FALSE(r.held);
}

}  // namespace
}  // namespace trigrasp::sim
