// The conformance scenes issue 4 lists beyond tests/test_conformance.cpp, for
// every compiled engine (written with the Bullet adapter, which must pass
// them like any other): a concave object held by a clearly force-closure
// grasp, and a friction threshold pair (held at 2 mu*, not held at mu*/2).

#include "trigrasp/sim/engines.hpp"
#include "trigrasp/sim/judge.hpp"
#include "trigrasp/sim/protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace trigrasp::sim {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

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
      const GraspSetup g = PrepareGrasp(star_, s, mu, params_, engine_->Info().polygon_skin);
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
  const GraspSetup probe = FindGrasp(1.0, [](const GraspSetup& x) {
    return x.critical_mu > 0.25 && x.critical_mu < 0.6;
  });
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
