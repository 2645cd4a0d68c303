// Every engine adapter passes the same tests through the protocol.
#include "trigrasp/planner/planar.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/sim_engines/engines.hpp"

#include "trigrasp/planner/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <latch>
#include <memory>
#include <numbers>
#include <thread>
#include <vector>

namespace trigrasp::sim {
namespace {

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Engine> engine_ = MakeEngine(GetParam());
};

TEST_P(Conformance, InfoNamesTheEngine) {
  const EngineInfo info = engine_->Info();
  EXPECT_EQ(info.name, GetParam());
  EXPECT_FALSE(info.version.empty());
  EXPECT_GE(info.polygon_skin, 0.0);
  EXPECT_LT(info.polygon_skin, 0.05);
}

TEST_P(Conformance, BalancedSqueezeLeavesTheObjectInPlace) {
  const SimObject disc = PrepareObject(MakeDisc(64, 1.0));
  ProtocolParams params;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, engine_->Info().polygon_skin);
  const RunOutcome o = RunDisturbance(*engine_, disc, g, Eigen::Vector3d::Zero(), 0.0, params);
  EXPECT_TRUE(o.held);
  EXPECT_TRUE(o.contact_kept);
  EXPECT_LT(o.max_displacement, 1e-3);
  EXPECT_LT(o.max_rotation, 1e-3);
}

TEST_P(Conformance, FingersMoveOnlyAlongTheirAxes) {
  const SimObject disc = PrepareObject(MakeDisc(64, 1.0));
  ProtocolParams params;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, engine_->Info().polygon_skin);
  auto world = engine_->CreateWorld(g.scene);
  for (int step = 0; step < 120; ++step) {
    for (int f = 0; f < 3; ++f) world->SetFingerAxialForce(f, g.preload.magnitude[static_cast<size_t>(f)]);
    world->SetObjectWrench(Eigen::Vector2d(0.3 * g.grip_force, 0.0), 0.0);
    world->Step();
  }
  for (int f = 0; f < 3; ++f) {
    const auto& spec = g.scene.fingers[static_cast<size_t>(f)];
    const Eigen::Vector2d d = world->Finger(f).position - spec.start_world;
    const double across = std::abs(Cross(d, spec.axis_world));
    EXPECT_LT(across, 1e-3) << "finger " << f;
  }
}

TEST_P(Conformance, ForceClosureDiscGraspHoldsEveryDirection) {
  const SimObject disc = PrepareObject(MakeDisc(64, 1.0));
  ProtocolParams params;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, engine_->Info().polygon_skin);
  const TrialResult r = RunTrial(*engine_, disc, g, params);
  EXPECT_TRUE(r.held) << r.held_directions << "/" << r.directions;
}

TEST_P(Conformance, NonForceClosureGraspFails) {
  const SimObject disc = PrepareObject(MakeDisc(64, 1.0));
  ProtocolParams params;
  // All three fingers within 112 degrees of arc: the object escapes on the open side.
  const GraspSetup g = PrepareGrasp(disc, {1.5, 11.5, 21.5}, 0.3, params, engine_->Info().polygon_skin);
  ASSERT_FALSE(g.analytic_fc);
  EXPECT_FALSE(RunTrial(*engine_, disc, g, params).held);
}

TEST_P(Conformance, PureTorqueBreaksNearTheCoulombLimit) {
  const SimObject disc = PrepareObject(MakeDisc(64, 1.0));
  ProtocolParams params;
  const double skin = engine_->Info().polygon_skin;
  const GraspSetup g = PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, skin);
  double radius = 0.0;
  for (const auto& k : g.geometry) radius += (-k.p_engine.dot(k.normal_engine) + skin) / 3.0;
  const double predicted = 0.5 * 3.0 * g.grip_force * radius;
  const double m = FindBreakingMagnitude(*engine_, disc, g, Eigen::Vector3d(0, 0, 1), params, 6);
  EXPECT_NEAR(m * g.grip_force * disc.radius_of_gyration / predicted, 1.0, 0.15);
}

// A world built from another's state starts where that world is, and
// carries on as it does (its solver caches start empty, so not to the bit).
TEST_P(Conformance, WorldFromAStateStartsThereAndCarriesOn) {
  const SimObject disc = PrepareObject(MakeDisc(64, 1.0));
  ProtocolParams params;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, engine_->Info().polygon_skin);
  const auto push = [&](World& world) {
    for (int f = 0; f < 3; ++f) world.SetFingerAxialForce(f, g.preload.magnitude[static_cast<size_t>(f)]);
    world.SetObjectWrench(Eigen::Vector2d(0.3 * g.grip_force, 0.1 * g.grip_force), 0.05 * g.grip_force);
    world.Step();
  };
  auto world = engine_->CreateWorld(g.scene);
  for (int step = 0; step < 60; ++step) push(*world);
  const WorldState state = world->State();
  ASSERT_GT(state.object.velocity.norm() + std::abs(state.object.angular_velocity), 0.0);
  auto branch = engine_->CreateWorld(g.scene, state);
  const WorldState start = branch->State();
  const auto expect_same = [](const BodyState& a, const BodyState& b, double tolerance, const std::string& body) {
    EXPECT_LT((a.position - b.position).norm(), tolerance) << body;
    EXPECT_NEAR(a.angle, b.angle, tolerance) << body;
    EXPECT_LT((a.velocity - b.velocity).norm(), tolerance) << body;
    EXPECT_NEAR(a.angular_velocity, b.angular_velocity, tolerance) << body;
  };
  expect_same(start.object, state.object, 1e-9, "object");
  for (int f = 0; f < 3; ++f)
    expect_same(start.fingers[static_cast<size_t>(f)], state.fingers[static_cast<size_t>(f)], 1e-9, "finger");
  for (int step = 0; step < 60; ++step) {
    push(*world);
    push(*branch);
  }
  expect_same(branch->Object(), world->Object(), 1e-3, "object after 60 more steps");
  for (int f = 0; f < 3; ++f) {
    // Still on the axis through the scene's start, not through the state's position.
    const auto& spec = g.scene.fingers[static_cast<size_t>(f)];
    const Eigen::Vector2d d = branch->Finger(f).position - spec.start_world;
    EXPECT_LT(std::abs(Cross(d, spec.axis_world)), 1e-3) << "finger " << f;
    EXPECT_TRUE(branch->FingerTouches(f)) << "finger " << f;
  }
}

// The threading contract of engine.hpp: worlds of one engine, created,
// stepped and destroyed on several threads at once, give the same states as
// the same worlds run one after another. (Run under ThreadSanitizer in CI: a
// world that touched shared adapter or library state would be reported.)
TEST_P(Conformance, ConcurrentWorldsMatchSequentialRuns) {
  const SimObject disc = PrepareObject(MakeDisc(32, 1.0));
  ProtocolParams params;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + 32.0 / 3, 1.5 + 64.0 / 3}, 0.5, params, engine_->Info().polygon_skin);
  // Sized for ThreadSanitizer: with the Bullet adapter that anchored its
  // sliders to Bullet's one process-wide fixed body, it reported races and a
  // heap-use-after-free in btRigidBody::addConstraintRef (then a crash) when
  // that body's constraint list was regrown by several threads at once.
  // Keeping kAlive worlds per thread alive together makes the list grow
  // often; short pushes keep the 2 x 200 worlds cheap.
  constexpr int kThreads = 8;
  constexpr int kWorldsPerThread = 25;
  constexpr int kAlive = 5;
  constexpr int kSteps = 20;
  // Each world gets its own push direction, so a mix-up between worlds shows.
  const auto push = [&](World& world, int id) {
    const double angle = 0.7 * id;
    for (int step = 0; step < kSteps; ++step) {
      for (int f = 0; f < 3; ++f) world.SetFingerAxialForce(f, g.preload.magnitude[static_cast<size_t>(f)]);
      world.SetObjectWrench(0.2 * g.grip_force * Direction(angle), 0.0);
      world.Step();
    }
    const BodyState s = world.Object();
    return std::array<double, 3>{s.position.x(), s.position.y(), s.angle};
  };
  std::vector<std::array<double, 3>> sequential(kThreads * kWorldsPerThread);
  for (int id = 0; id < kThreads * kWorldsPerThread; ++id) {
    sequential[static_cast<size_t>(id)] = push(*engine_->CreateWorld(g.scene), id);
  }
  std::vector<std::array<double, 3>> concurrent(sequential.size());
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  // All threads start together, so world creation and destruction overlap
  // from the first world on.
  std::latch start(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      start.arrive_and_wait();
      for (int w0 = 0; w0 < kWorldsPerThread; w0 += kAlive) {
        std::vector<std::unique_ptr<World>> alive;
        for (int w = w0; w < w0 + kAlive; ++w) alive.push_back(engine_->CreateWorld(g.scene));
        for (int w = w0; w < w0 + kAlive; ++w) {
          const int id = w * kThreads + t;
          concurrent[static_cast<size_t>(id)] = push(*alive[static_cast<size_t>(w - w0)], id);
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  for (size_t id = 0; id < sequential.size(); ++id) {
    EXPECT_EQ(sequential[id], concurrent[id]) << "world " << id;
  }
}

// The error contract: a scene that breaks the PlanarScene invariants is a
// SceneError (bad input, exit 2) naming the engine, in every engine.
TEST_P(Conformance, BadSceneIsASceneErrorNamingTheEngine) {
  const SimObject disc = PrepareObject(MakeDisc(64, 1.0));
  ProtocolParams params;
  const GraspSetup g =
      PrepareGrasp(disc, {1.5, 1.5 + 64.0 / 3, 1.5 + 128.0 / 3}, 0.5, params, engine_->Info().polygon_skin);
  auto expect_scene_error = [&](const PlanarScene& bad, const char* what) {
    try {
      engine_->CreateWorld(bad);
      ADD_FAILURE() << what << ": no exception";
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(GetParam() + ":", 0), 0u) << what << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": not a SceneError: " << e.what();
    }
  };
  PlanarScene s = g.scene;
  s.mu = 0.0;
  expect_scene_error(s, "mu 0");
  s = g.scene;
  s.object_mass = -1.0;
  expect_scene_error(s, "negative mass");
  s = g.scene;
  s.pieces_body.clear();
  expect_scene_error(s, "no pieces");
  s = g.scene;
  s.time_step = 0.0;
  expect_scene_error(s, "time step 0");
  ASSERT_NE(engine_->CreateWorld(g.scene), nullptr);  // the control: the scene itself is fine
}

INSTANTIATE_TEST_SUITE_P(Engines, Conformance, ::testing::ValuesIn(AvailableEngines()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

constexpr double kDeg = 180.0 / std::numbers::pi;

// A concave object held by a clearly force-closure grasp, and a friction
// threshold pair (held at 2 mu*, not held at mu*/2).
class ConformanceConcave : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Engine> engine_ = MakeEngine(GetParam());
  // The five-armed star of the judge: concave, 33 convex pieces.
  SimObject star_ = PrepareObject(BuiltinJudgeObjects()[1]);
  ProtocolParams params_;

  // The first sampled triple (fixed seed) whose exact verdict passes @p keep,
  // with no contact near a vertex (faceting 0), so the engines see the edge normal.
  template <typename Keep>
  GraspSetup FindGrasp(double mu, Keep keep) const {
    const double skin = 0.01;  // the larger skin: the same triples for every engine
    for (const auto& s : SampleTriples(star_, 200, 11, params_, skin)) {
      GraspSetup g = PrepareGrasp(star_, s, mu, params_, engine_->Info().polygon_skin);
      if (g.local_faceting == 0.0 && keep(g)) return g;
    }
    ADD_FAILURE() << "no triple found";
    return {};
  }
};

TEST_P(ConformanceConcave, ClearForceClosureOnAConcaveObjectHolds) {
  const double mu = 0.6;
  const GraspSetup g = FindGrasp(mu, [&](const GraspSetup& x) {
    return x.analytic_fc && (std::atan(mu) - std::atan(x.critical_mu)) * kDeg > 10.0;
  });
  ASSERT_TRUE(g.analytic_fc);
  const TrialResult r = RunTrial(*engine_, star_, g, params_);
  EXPECT_TRUE(r.held) << r.held_directions << "/" << r.directions;
}

TEST_P(ConformanceConcave, FrictionThresholdPairOnAConcaveObject) {
  const GraspSetup probe =
      FindGrasp(1.0, [](const GraspSetup& x) { return x.critical_mu > 0.25 && x.critical_mu < 0.6; });
  const double mu_star = probe.critical_mu;
  ASSERT_GT(mu_star, 0.25);
  std::array<double, 3> s{};
  for (int i = 0; i < 3; ++i) s[static_cast<size_t>(i)] = probe.geometry[static_cast<size_t>(i)].s;
  const double skin = engine_->Info().polygon_skin;
  const GraspSetup twice = PrepareGrasp(star_, s, 2.0 * mu_star, params_, skin);
  const GraspSetup half = PrepareGrasp(star_, s, 0.5 * mu_star, params_, skin);
  ASSERT_TRUE(twice.analytic_fc);
  ASSERT_FALSE(half.analytic_fc);
  EXPECT_TRUE(RunTrial(*engine_, star_, twice, params_).held) << "at 2 mu* = " << 2.0 * mu_star;
  EXPECT_FALSE(RunTrial(*engine_, star_, half, params_).held) << "at mu*/2 = " << 0.5 * mu_star;
}

INSTANTIATE_TEST_SUITE_P(Engines, ConformanceConcave, ::testing::ValuesIn(AvailableEngines()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace trigrasp::sim
