#pragma once
// The analytic stand-in back end of the experiment tests: no physics, fast,
// deterministic. They check the runner, the matrix, the labels, the
// fingerprints and the report's arithmetic, not what a grasp does.

#include "trigrasp/experiment/runner.hpp"
#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/sim/geometry.hpp"

#include <atomic>
#include <cstddef>

namespace trigrasp::testing {

/// Held when the contacts the engine would see (LocateContact with a finger
/// of radius 0.02 and a skin of 0.01) are force closure at the friction the
/// engine would simulate, mu (1 - friction_error), and the magnitude is
/// below 0.2; 26 directions, every one held or none. Counts its calls in
/// @p calls when given.
inline experiment::TrialBackend AnalyticStandIn(const experiment::ExperimentSpec& spec,
                                                std::atomic<long long>* calls = nullptr) {
  experiment::TrialBackend b;
  b.name = "analytic-stand-in-for-tests";
  for (const auto& e : spec.engines) b.engines.push_back({e, "stand-in"});
  b.run = [calls](const experiment::TrialRequest& r) {
    if (calls) ++*calls;
    Triple t;
    for (size_t k = 0; k < 3; ++k) t[k] = sim::ToContact(sim::LocateContact(*r.object, r.s[k], 0.02, 0.01));
    experiment::TrialOutcome o;
    o.analytic_fc = IsForceClosure(t, LoweredFriction(r.mu, r.friction_error, "friction error"));
    o.verdict.held = o.analytic_fc && r.magnitude < 0.2;
    o.verdict.directions = 26;
    o.verdict.held_directions = o.verdict.held ? 26 : 0;
    o.held_by_direction.assign(26, o.verdict.held);
    return o;
  };
  return b;
}

}  // namespace trigrasp::testing
