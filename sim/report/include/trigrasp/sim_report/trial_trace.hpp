#pragma once
/// @file trial_trace.hpp
/// A trial watched step by step (`simulate --trace DIR`): an engine that
/// hands out the worlds of the engine it wraps and records every body's
/// pose after each step, and the rendering of each run of the trial (the
/// settle, then the hold against one disturbance) as a CSV of poses and an
/// animated SVG that a browser plays.

#include "trigrasp/engine_api/engine.hpp"
#include "trigrasp/sim/geometry.hpp"
#include "trigrasp/sim/protocol.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::sim {

/// One step of a traced world: the state after it and the wrench on the
/// object during it.
struct TraceStep {
  WorldState state;                                       ///< Every body after the step, world frame.
  Eigen::Vector2d force_world = Eigen::Vector2d::Zero();  ///< Disturbance force during the step.
  double torque = 0.0;                                    ///< Disturbance torque during the step.
  std::array<bool, 3> touching{};                         ///< Each finger touches the object after the step.
};

/// The steps of one world, from its creation.
struct WorldTrace {
  WorldState start;              ///< Every body when the world was created.
  std::vector<TraceStep> steps;  ///< One per Step().
};

/// An engine that builds the worlds of @p inner and records each one's
/// steps, in the order the worlds were created (for RunTrial: the settle,
/// then one hold per run: undisturbed first when run, then the directions).
/// The worlds step exactly as the inner engine's: a traced trial gives the
/// same verdicts to the bit. Not thread-safe; the inner engine must outlive it.
class TracingEngine : public Engine {
 public:
  explicit TracingEngine(const Engine& inner) : inner_(inner) {}
  EngineInfo Info() const override { return inner_.Info(); }
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene) const override;
  std::unique_ptr<World> CreateWorld(const PlanarScene& scene, const WorldState& state) const override;
  /// Every world created so far, in creation order.
  const std::vector<WorldTrace>& worlds() const { return *worlds_; }

 private:
  std::unique_ptr<World> Wrap(std::unique_ptr<World> world) const;

  const Engine& inner_;
  std::shared_ptr<std::vector<WorldTrace>> worlds_ = std::make_shared<std::vector<WorldTrace>>();
};

/// The files of a traced RunTrial (its settle and hold worlds, @p worlds in
/// TracingEngine's order) of @p grasp on @p object with @p params: for each
/// run, "undisturbed" and "direction-NN" (1-based, the order of
/// DisturbanceDirections), NAME.csv with the object's and fingers' poses at
/// every step in object units (the settle's steps, then the run's hold) and
/// NAME.svg, an animation (SMIL) of the outline, the fingers and the
/// disturbance arrow over the same steps, in real time; each file under
/// @p prefix, @p engine named in each. Throws std::logic_error when
/// @p worlds is not one settle and one hold per run of @p trial (or the
/// settle alone, lost before any hold).
std::vector<std::pair<std::string, std::string>> RenderTrialTrace(const SimObject& object, const GraspSetup& grasp,
                                                                  const ProtocolParams& params,
                                                                  const TrialResult& trial,
                                                                  const std::vector<WorldTrace>& worlds,
                                                                  const std::string& engine, const std::string& prefix);

}  // namespace trigrasp::sim
