#include "trigrasp/sim/directions.hpp"
#include "trigrasp/sim/protocol.hpp"

#include "support/engine_test.hpp"
#include "support/messages.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <regex>

namespace trigrasp::sim {
namespace {

using ProtocolInEveryEngine = EngineTest;

using trigrasp::testing::ThrownMessage;

// An engine whose object never moves and whose fingers always touch it, so
// every run it gives holds; in the worlds of the hold (those made from a
// settled state) finger 2 turns NaN once @p nan_after steps are done.
class StillEngine final : public Engine {
 public:
  explicit StillEngine(long long nan_after) : nan_after_(nan_after) {}
  EngineInfo Info() const override { return {"still", "test", true, 0.0, "none"}; }
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene) const override {
    return std::make_unique<StillWorld>(scene, -1);
  }
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene, const WorldState&) const override {
    return std::make_unique<StillWorld>(scene, nan_after_);
  }

 private:
  class StillWorld final : public World {
   public:
    StillWorld(const PlanarScene& scene, long long nan_after) : scene_(scene), nan_after_(nan_after) {}
    void SetFingerAxialForce(int, double) override {}
    void SetObjectWrench(const Eigen::Vector2d&, double) override {}
    void Step() override { ++steps_; }
    BodyState Object() const override {
      BodyState b;
      b.position = scene_.object_position_world;
      return b;
    }
    BodyState Finger(int f) const override {
      BodyState b;
      b.position = scene_.fingers[static_cast<size_t>(f)].start_world;
      if (f == 1 && nan_after_ >= 0 && steps_ >= nan_after_) b.position.x() = std::nan("");
      return b;
    }
    bool FingerTouches(int) const override { return true; }

   private:
    PlanarScene scene_;
    long long nan_after_;
    long long steps_ = 0;
  };
  long long nan_after_;
};

TEST(Protocol, AFingerThatTurnsNanAtTheLastStepIsNoVerdict) {
  const SimObject disc = PrepareObject(MakeDisc(64, 0.05));
  ProtocolParams params;
  const GraspSetup g = PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, 0.0);
  const Eigen::Vector3d d = Eigen::Vector3d::UnitX();
  // Finite throughout: the still object is held.
  EXPECT_TRUE(RunDisturbance(StillEngine(-1), disc, g, d, params.magnitude, params).held);
  // NaN after the last step of the hold, which no step reads the fingers
  // after, and half-way through.
  const long long hold = std::lround(params.hold_time / params.time_step);
  for (const long long at : {hold, hold / 2}) {
    try {
      RunDisturbance(StillEngine(at), disc, g, d, params.magnitude, params);
      ADD_FAILURE() << "a NaN finger after step " << at << " of the hold gave a verdict";
    } catch (const NonFiniteStateError& e) {
      EXPECT_NE(std::string(e.what()).find("still: the finger 2 state is not finite"), std::string::npos) << e.what();
    }
  }
}

// The planner's margin for a magnitude: proportional, 0 for no disturbance,
// and the default magnitude's margin is a real one (not plain force closure).
TEST(Protocol, QualityForMagnitudeFollowsTheMagnitude) {
  EXPECT_EQ(QualityForMagnitude(0.0), 0.0);
  EXPECT_GT(QualityForMagnitude(ProtocolParams{}.magnitude), 0.0);
  EXPECT_DOUBLE_EQ(QualityForMagnitude(0.1), 2.0 * QualityForMagnitude(0.05));
  EXPECT_DOUBLE_EQ(QualityForMagnitude(0.05), kQualityPerMagnitude * 0.05);
  EXPECT_NE(ThrownMessage([] { QualityForMagnitude(-0.1); }).find("magnitude must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(ThrownMessage([] { QualityForMagnitude(std::nan("")); }).find("magnitude"), std::string::npos);
}

TEST_P(ProtocolInEveryEngine, DiscAt120DegreesHoldsAndIsForceClosure) {
  const SimObject disc = PrepareObject(MakeDisc(64, 0.05));
  ProtocolParams params;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, engine_->Info().polygon_skin);
  EXPECT_TRUE(g.analytic_fc);
  EXPECT_TRUE(g.preload.equilibrium);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(g.scene.fingers[static_cast<size_t>(i)].axis_world, g.preload.direction[static_cast<size_t>(i)]);
  const TrialResult r = RunTrial(*engine_, disc, g, params);
  EXPECT_TRUE(r.held) << r.held_directions << "/" << r.directions << " disp " << r.max_displacement;
  EXPECT_EQ(r.directions, 26);
  EXPECT_EQ(r.runs.size(), 27u);
  // Object units: the disc has radius 0.05, so displacements are tiny there too.
  EXPECT_LT(r.max_displacement, 0.05 * 0.01);
}

TEST_P(ProtocolInEveryEngine, ThreeFingersOnOneSideFail) {
  const SimObject disc = PrepareObject(MakeDisc(64, 0.05));
  ProtocolParams params;
  const GraspSetup g = PrepareGrasp(disc, {1.5, 5.5, 9.5}, 0.3, params, engine_->Info().polygon_skin);
  EXPECT_FALSE(g.analytic_fc);
  EXPECT_FALSE(g.preload.equilibrium);
  const TrialResult r = RunTrial(*engine_, disc, g, params);
  EXPECT_FALSE(r.held);
  EXPECT_FALSE(r.undisturbed_held);
}

// A grasp of the 40-point ellipse that holds.
class EllipseGrasp : public EngineTest {
 protected:
  const SimObject e_ = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  const ProtocolParams params_{};  // {}: without it clang 14 deletes the fixture's default constructor
  const GraspSetup g_ = PrepareGrasp(e_, {1.5, 14.2, 27.8}, 0.5, params_, engine_->Info().polygon_skin);
};

TEST_P(EllipseGrasp, SameGraspSameBits) {
  const TrialResult a = RunTrial(*engine_, e_, g_, params_);
  const TrialResult b = RunTrial(*engine_, e_, g_, params_);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (size_t k = 0; k < a.runs.size(); ++k) {
    EXPECT_EQ(a.runs[k].max_displacement, b.runs[k].max_displacement);
    EXPECT_EQ(a.runs[k].max_rotation, b.runs[k].max_rotation);
  }
}

// The settle is simulated once per grasp and every run continues from it:
// the steps of a trial are one settle plus each run's hold, and its
// undisturbed run is the run RunDisturbance gives, to the bit.
TEST_P(EllipseGrasp, TrialSettlesOnce) {
  const TrialResult r = RunTrial(*engine_, e_, g_, params_);
  ASSERT_TRUE(r.held);
  const int settle = static_cast<int>(std::lround(params_.settle_time / params_.time_step));
  const int hold = static_cast<int>(std::lround(params_.hold_time / params_.time_step));
  ASSERT_EQ(r.runs.size(), 27u);
  for (const RunOutcome& o : r.runs) EXPECT_EQ(o.steps, settle + hold);
  EXPECT_EQ(r.steps, settle + 27LL * hold);
  const RunOutcome u = RunDisturbance(*engine_, e_, g_, Eigen::Vector3d::Zero(), 0.0, params_);
  EXPECT_EQ(u.max_displacement, r.runs[0].max_displacement);
  EXPECT_EQ(u.max_rotation, r.runs[0].max_rotation);
  // A grasp lost while settling loses every run there, without a hold.
  const GraspSetup one_side = PrepareGrasp(e_, {1.5, 3.5, 5.5}, 0.3, params_, engine_->Info().polygon_skin);
  const TrialResult lost = RunTrial(*engine_, e_, one_side, params_);
  ASSERT_FALSE(lost.undisturbed_held);
  EXPECT_EQ(lost.held_directions, 0);
  EXPECT_LT(lost.steps, settle);
}

TEST_P(EllipseGrasp, BreakingMagnitudeBracketsTheHeldVerdict) {
  const Eigen::Vector3d d(0.0, 0.0, 1.0);
  const double m = FindBreakingMagnitude(*engine_, e_, g_, d, params_, 6);
  ASSERT_GT(m, params_.magnitude);
  EXPECT_TRUE(RunDisturbance(*engine_, e_, g_, d, m, params_).held);
  EXPECT_FALSE(RunDisturbance(*engine_, e_, g_, d, 2.0 * m, params_).held);
}

// The trial's sweep is FindBreakingMagnitude of every direction (to the bit),
// from the trial's own settle, and leaves the verdict as it is.
TEST_P(EllipseGrasp, ATrialsSweepIsTheBreakingMagnitudeOfEveryDirection) {
  const TrialResult plain = RunTrial(*engine_, e_, g_, params_);
  const TrialResult swept = RunTrial(*engine_, e_, g_, params_, BreakingSweep{4});
  EXPECT_TRUE(plain.breaking.empty());
  EXPECT_EQ(static_cast<const TrialVerdict&>(plain), static_cast<const TrialVerdict&>(swept));
  EXPECT_GT(swept.steps, plain.steps);
  ASSERT_EQ(swept.breaking.size(), static_cast<size_t>(swept.directions));
  const auto dirs = DisturbanceDirections(params_.directions);
  for (size_t d = 0; d < dirs.size(); ++d) {
    // Every fifth direction against its own sweep (each costs a settle and a dozen holds).
    if (d % 5 == 0) {
      EXPECT_EQ(swept.breaking[d], FindBreakingMagnitude(*engine_, e_, g_, dirs[d], params_, 4)) << "direction " << d;
    }
    // Held at the trial's magnitude exactly when it breaks at or above it.
    EXPECT_EQ(swept.runs[d + 1].held, swept.breaking[d] >= params_.magnitude) << "direction " << d;
  }
  // A grasp lost while settling breaks at 0 in every direction.
  const GraspSetup one_side = PrepareGrasp(e_, {1.5, 3.5, 5.5}, 0.3, params_, engine_->Info().polygon_skin);
  const TrialResult lost = RunTrial(*engine_, e_, one_side, params_, BreakingSweep{4});
  ASSERT_EQ(lost.breaking.size(), static_cast<size_t>(lost.directions));
  for (const double b : lost.breaking) EXPECT_EQ(b, 0.0);
}

TEST(Protocol, BadInputIsRejectedWithAMessage) {
  const SimObject e = PrepareObject(MakeEllipse(40, 1.0, 3.0));
  ProtocolParams params;
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] {
                                  PrepareGrasp(e, {1.5, 1.5, 20.0}, 0.5, params, 0.01);
                                }),
                                std::regex("contacts 1 .* and 2 .* closer than a finger diameter")));
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] {
                                  PrepareGrasp(e, {1.5, 10.0, 41.0}, 0.5, params, 0.01);
                                }),
                                std::regex("contact position 41 outside \\[1, 41\\)")));
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] {
                                  PrepareGrasp(e, {1.5, 10.0, 20.0}, 0.0, params, 0.01);
                                }),
                                std::regex("mu")));
  ProtocolParams bad = params;
  bad.magnitude = -1.0;
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] { CheckParams(bad); }), std::regex("magnitude .* -1")));
  bad = params;
  bad.directions = 6;
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] { CheckParams(bad); }), std::regex("at least 26 .* got 6")));
  EXPECT_TRUE(std::regex_search(ThrownMessage([&] { MakeEngine("ode"); }), std::regex("unknown engine 'ode'.*box2d")));
}

TRIGRASP_INSTANTIATE_FOR_ENGINES(ProtocolInEveryEngine);
TRIGRASP_INSTANTIATE_FOR_ENGINES(EllipseGrasp);

}  // namespace
}  // namespace trigrasp::sim
