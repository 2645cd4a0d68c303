#include "trigrasp/sim/protocol.hpp"
#include "trigrasp/fault/fault.hpp"

#include "trigrasp/sim/directions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

namespace trigrasp::sim {

namespace {

// Steps of a phase of @p time at @p step, as RunDisturbance counts them.
// Only called once both are finite and positive with the ratio bounded.
int PhaseSteps(double time, double step) { return std::max(1, static_cast<int>(std::lround(time / step))); }

}  // namespace

double QualityForMagnitude(double magnitude) {
  if (!std::isfinite(magnitude) || magnitude < 0.0) {
    std::ostringstream m;
    m << "disturbance magnitude must be finite and >= 0, got " << magnitude;
    throw InputError(m.str());
  }
  return kQualityPerMagnitude * magnitude;
}

void CheckParams(const ProtocolParams& p) {
  auto fail = [](const char* name, const char* want, double v) {
    std::ostringstream m;
    m << "protocol: " << name << " must be " << want << ", got " << v;
    throw InputError(m.str());
  };
  // In (0, upper]; NaN fails every comparison and so is refused too.
  auto positive = [&](const char* name, double v, double upper, const char* want) {
    if (!(v > 0 && v <= upper)) fail(name, want, v);
  };
  positive("finger radius", p.finger_radius, kMaxFingerRadius, "in (0, 0.5]");
  positive("finger mass ratio", p.finger_mass_ratio, kMaxParameter, "in (0, 1e6]");
  positive("grip per mass", p.grip_per_mass, kMaxParameter, "in (0, 1e6]");
  positive("time step", p.time_step, kMaxPhaseTime, "in (0, 60] s");
  positive("settle time", p.settle_time, kMaxPhaseTime, "in (0, 60] s");
  positive("hold time", p.hold_time, kMaxPhaseTime, "in (0, 60] s");
  positive("stiffness per grip", p.stiffness_per_grip, kMaxParameter, "in (0, 1e6]");
  positive("max displacement", p.max_displacement, kMaxParameter, "in (0, 1e6]");
  positive("max rotation", p.max_rotation_deg, 360.0, "in (0, 360] degrees");
  if (!(p.damping_ratio >= 0 && p.damping_ratio <= kMaxParameter))
    fail("damping ratio", "in [0, 1e6]", p.damping_ratio);
  if (!(p.magnitude >= 0 && p.magnitude <= kMaxMagnitude)) {
    fail("disturbance magnitude", "in [0, 1000] (relative to the grip force F)", p.magnitude);
  }
  if (p.velocity_iterations < 1 || p.velocity_iterations > kMaxSolverIterations) {
    fail("velocity iterations", "in [1, 1000]", p.velocity_iterations);
  }
  if (p.position_iterations < 0 || p.position_iterations > kMaxSolverIterations) {
    fail("position iterations", "in [0, 1000]", p.position_iterations);
  }
  if (p.directions < 26) {
    throw InputError("protocol: need at least 26 disturbance directions, got " + std::to_string(p.directions));
  }
  if (p.directions > kMaxDirections) {
    throw InputError("protocol: at most " + std::to_string(kMaxDirections) + " disturbance directions, got " +
                     std::to_string(p.directions));
  }
  if (p.time_step > std::min(p.settle_time, p.hold_time)) {
    throw InputError("protocol: time step longer than the settle or hold time");
  }
  // Compared as doubles first: the ratio of bounded times to a tiny step can
  // exceed what an int holds.
  for (const auto& [name, time] : {std::pair<const char*, double>{"settle", p.settle_time}, {"hold", p.hold_time}}) {
    const double steps = time / p.time_step;
    if (!(steps <= static_cast<double>(kMaxPhaseSteps)) || PhaseSteps(time, p.time_step) > kMaxPhaseSteps) {
      std::ostringstream m;
      m << "protocol: " << name << " time / time step = " << steps << " steps, at most " << kMaxPhaseSteps
        << " are allowed";
      throw InputError(m.str());
    }
  }
}

GraspSetup PrepareGrasp(const SimObject& object, const std::array<double, 3>& s, double mu,
                        const ProtocolParams& params, double polygon_skin, double friction_error) {
  CheckParams(params);
  FrictionHalfAngle(mu);  // Validates mu.
  const double simulated_mu = LoweredFriction(mu, friction_error, "friction error");
  GraspSetup g;
  g.mu = mu;
  g.friction_error = friction_error;
  for (int i = 0; i < 3; ++i) {
    g.geometry[static_cast<size_t>(i)] =
        LocateContact(object, s[static_cast<size_t>(i)], params.finger_radius, polygon_skin);
    g.contacts[static_cast<size_t>(i)] = ToContact(g.geometry[static_cast<size_t>(i)]);
    g.local_faceting = std::max(g.local_faceting, g.geometry[static_cast<size_t>(i)].local_faceting);
  }
  const double min_gap = 2.0 * (params.finger_radius + polygon_skin);
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double d = (g.geometry[static_cast<size_t>(i)].finger_centre_engine -
                        g.geometry[static_cast<size_t>(j)].finger_centre_engine)
                           .norm();
      if (d < min_gap) {
        std::ostringstream m;
        m << "contacts " << i + 1 << " (s=" << s[static_cast<size_t>(i)] << ") and " << j + 1
          << " (s=" << s[static_cast<size_t>(j)] << ") are closer than a finger diameter: two fingers at one place";
        throw InputError(m.str());
      }
    }
  }
  g.analytic_fc = IsForceClosure(g.contacts, simulated_mu);
  g.critical_mu = CriticalFriction(g.contacts);
  const double mass = object.area;
  g.grip_force = params.grip_per_mass * mass;
  g.preload = ComputePreload(g.contacts, mu, g.grip_force);

  PlanarScene& sc = g.scene;
  sc.pieces_body = object.pieces;
  sc.object_position_world = Eigen::Vector2d::Zero();
  sc.object_angle = 0.0;
  sc.object_mass = mass;
  sc.object_inertia = object.inertia;
  sc.mu = simulated_mu;
  sc.finger_radius = params.finger_radius;
  sc.finger_mass = params.finger_mass_ratio * mass;
  for (int i = 0; i < 3; ++i) {
    sc.fingers[static_cast<size_t>(i)].start_world = g.geometry[static_cast<size_t>(i)].finger_centre_engine;
    sc.fingers[static_cast<size_t>(i)].axis_world = g.preload.direction[static_cast<size_t>(i)];
  }
  sc.time_step = params.time_step;
  sc.velocity_iterations = params.velocity_iterations;
  sc.position_iterations = params.position_iterations;
  return g;
}

namespace {

// The settle (phase 3), simulated once per grasp: every run of the grasp
// continues from its end state in a world of its own.
struct Settled {
  BodyState start;                // The object at creation: thresholds are measured from it.
  WorldState state;               // Every body at the end of the settle.
  std::array<double, 3> axial{};  // Each finger's position along its axis then (the springs' rest points).
  double max_displacement = 0.0;  // Over the settle (engine units).
  double max_rotation = 0.0;      // Over the settle (rad).
  int steps = 0;                  // Steps of the settle.
  bool within = true;             // Under both thresholds throughout.
  bool contact_kept = false;      // Every finger touches the object at its end.
};

// Steps one world under the protocol: reads and checks the states, keeps
// the object's largest excursion from its initial pose.
class Driver {
 public:
  Driver(const Engine& engine, World& world, const GraspSetup& grasp, const ProtocolParams& params,
         const BodyState& start, std::string phase)
      : engine_(engine), world_(world), grasp_(grasp), params_(params), start_(start), phase_(std::move(phase)),
        max_rotation_(params.max_rotation_deg * std::numbers::pi / 180.0) {}

  // Position and velocity of finger f along its axis, from its start.
  std::pair<double, double> Axial(int f) const {
    const auto& spec = grasp_.scene.fingers[static_cast<size_t>(f)];
    const BodyState s = world_.Finger(f);
    RequireFinite(s, f);
    return {(s.position - spec.start_world).dot(spec.axis_world), s.velocity.dot(spec.axis_world)};
  }

  // Steps the world once and updates @p max_displacement and @p max_rotation;
  // true while both stay under the thresholds.
  bool Step(double& max_displacement, double& max_rotation) {
    world_.Step();
    ++steps_;
    const BodyState s = world_.Object();
    RequireFinite(s, -1);
    max_displacement = std::max(max_displacement, (s.position - start_.position).norm());
    max_rotation = std::max(max_rotation, std::abs(s.angle - start_.angle));
    return max_displacement < params_.max_displacement && max_rotation < max_rotation_;
  }

 private:
  // A NaN would slip through the std::max above and every threshold test,
  // and an infinity would read as "not held": neither is a verdict.
  void RequireFinite(const BodyState& s, int finger) const {
    if (s.position.allFinite() && std::isfinite(s.angle) && s.velocity.allFinite() &&
        std::isfinite(s.angular_velocity)) {
      return;
    }
    std::ostringstream m;
    m << engine_.Info().name << ": the " << (finger < 0 ? "object" : "finger " + std::to_string(finger + 1))
      << " state is not finite (position " << s.position.x() << ", " << s.position.y() << ", angle " << s.angle
      << ") after step " << steps_ << " of " << phase_ << ": the simulation diverged and the trial has no verdict";
    throw NonFiniteStateError(m.str());
  }

  const Engine& engine_;
  World& world_;
  const GraspSetup& grasp_;
  const ProtocolParams& params_;
  BodyState start_;
  std::string phase_;
  double max_rotation_;
  int steps_ = 0;
};

// Phase 3: the constant-force settle, from a fresh world.
Settled Settle(const Engine& engine, const GraspSetup& grasp, const ProtocolParams& params) {
  CheckParams(params);
  Settled out;
  const auto world = engine.CreateWorld(grasp.scene);
  out.start = world->Object();
  Driver driver(engine, *world, grasp, params, out.start, "the settle");
  const int settle_steps = PhaseSteps(params.settle_time, params.time_step);
  for (int step = 0; step < settle_steps && (out.within || !params.stop_early); ++step) {
    for (int f = 0; f < 3; ++f) world->SetFingerAxialForce(f, grasp.preload.magnitude[static_cast<size_t>(f)]);
    out.within = driver.Step(out.max_displacement, out.max_rotation) && out.within;
    ++out.steps;
  }
  for (int f = 0; f < 3; ++f) out.axial[static_cast<size_t>(f)] = driver.Axial(f).first;
  out.state = world->State();
  out.contact_kept = world->FingerTouches(0) && world->FingerTouches(1) && world->FingerTouches(2);
  return out;
}

// Phase 4: the hold against the wrench magnitude * F * (d.x, d.y, d.z * rho),
// in a world that starts where the settle ended.
RunOutcome Hold(const Engine& engine, const SimObject& object, const GraspSetup& grasp, const Settled& settled,
                const Eigen::Vector3d& direction, double magnitude, const ProtocolParams& params) {
  RunOutcome out;
  out.direction = direction;
  out.magnitude = magnitude;
  out.max_displacement = settled.max_displacement;
  out.max_rotation = settled.max_rotation;
  out.steps = settled.steps;
  if (!settled.within && params.stop_early) {  // Lost while settling: no hold to run.
    out.contact_kept = settled.contact_kept;
    return out;
  }
  bool within = settled.within;
  const auto world = engine.CreateWorld(grasp.scene, settled.state);
  std::ostringstream phase;
  phase << "the hold against a disturbance of " << magnitude << " F along (" << direction.x() << ", " << direction.y()
        << ", " << direction.z() << ")";
  Driver driver(engine, *world, grasp, params, settled.start, phase.str());
  const int hold_steps = PhaseSteps(params.hold_time, params.time_step);
  const double k = params.stiffness_per_grip * grasp.grip_force;
  const double c = 2.0 * params.damping_ratio * std::sqrt(k * grasp.scene.finger_mass) *
                   experiment::FaultScale(experiment::Fault::kDampingLow, 0.5);  // (fault.hpp)
  const double wrench_scale =
      magnitude * grasp.grip_force * experiment::FaultScale(experiment::Fault::kMagnitudeHigh, 1.2);  // (fault.hpp)
  const Eigen::Vector2d force_world = wrench_scale * direction.head<2>();
  const double torque = wrench_scale * direction.z() * object.radius_of_gyration *
                        (experiment::FaultActive(experiment::Fault::kTorqueDropped) ? 0.0 : 1.0);  // (fault.hpp)
  for (int step = 0; step < hold_steps && (within || !params.stop_early); ++step) {
    for (int f = 0; f < 3; ++f) {
      const auto [x, v] = driver.Axial(f);
      world->SetFingerAxialForce(
          f, grasp.preload.magnitude[static_cast<size_t>(f)] + k * (settled.axial[static_cast<size_t>(f)] - x) - c * v);
    }
    world->SetObjectWrench(force_world, torque);
    within = driver.Step(out.max_displacement, out.max_rotation) && within;
    ++out.steps;
  }
  // No step above reads the fingers after the last one: a finger that
  // diverged there must not pass for one that touches.
  for (int f = 0; f < 3; ++f) driver.Axial(f);
  out.contact_kept = world->FingerTouches(0) && world->FingerTouches(1) && world->FingerTouches(2);
  out.held = within && out.contact_kept;
  return out;
}

// The largest magnitude held along @p direction from one settle (the
// undisturbed run held): doubling from params.magnitude, then @p bisections
// halvings of the bracket. @p held_at_start, when known, is the outcome of
// the run at params.magnitude (it is not run again). @p steps counts the
// steps of the runs made.
double BreakingMagnitude(const Engine& engine, const SimObject& object, const GraspSetup& grasp, const Settled& settled,
                         const Eigen::Vector3d& direction, const ProtocolParams& params, int bisections,
                         std::optional<bool> held_at_start, long long& steps) {
  auto held = [&](double magnitude) {
    const RunOutcome o = Hold(engine, object, grasp, settled, direction, magnitude, params);
    steps += o.steps - settled.steps;
    return o.held;
  };
  double lo = 0.0;
  double hi = std::max(params.magnitude, 1e-6);
  if (hi != params.magnitude) held_at_start.reset();  // the first run is at another magnitude
  for (int k = 0; k <= 10; ++k) {
    if (!(k == 0 && held_at_start ? *held_at_start : held(hi))) break;
    lo = hi;
    if (k == 10) return hi;
    hi *= 2.0;
  }
  for (int k = 0; k < bisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (held(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

RunOutcome RunDisturbance(const Engine& engine, const SimObject& object, const GraspSetup& grasp,
                          const Eigen::Vector3d& direction, double magnitude, const ProtocolParams& params) {
  return Hold(engine, object, grasp, Settle(engine, grasp, params), direction, magnitude, params);
}

TrialResult RunTrial(const Engine& engine, const SimObject& object, const GraspSetup& grasp,
                     const ProtocolParams& params, std::optional<BreakingSweep> sweep) {
  TrialResult r;
  const Settled settled = Settle(engine, grasp, params);
  r.steps = settled.steps;
  auto add = [&](const RunOutcome& o) {
    r.max_displacement = std::max(r.max_displacement, o.max_displacement / object.length_scale);
    r.max_rotation_deg = std::max(r.max_rotation_deg, o.max_rotation * 180.0 / std::numbers::pi);
    r.steps += o.steps - settled.steps;
    r.runs.push_back(o);
  };
  if (params.undisturbed_run) {
    const RunOutcome o = Hold(engine, object, grasp, settled, Eigen::Vector3d::Zero(), 0.0, params);
    r.undisturbed_held = o.held;
    add(o);
  }
  for (const auto& d : DisturbanceDirections(params.directions)) {
    const RunOutcome o = Hold(engine, object, grasp, settled, d, params.magnitude, params);
    ++r.directions;
    r.held_directions += o.held ? 1 : 0;
    add(o);
  }
  r.held = r.undisturbed_held && r.held_directions == r.directions;
  if (sweep) {
    // Nothing is held when the undisturbed grasp is not (FindBreakingMagnitude).
    const bool undisturbed = params.undisturbed_run
                                 ? r.undisturbed_held
                                 : Hold(engine, object, grasp, settled, Eigen::Vector3d::Zero(), 0.0, params).held;
    const size_t first = params.undisturbed_run ? 1 : 0;
    for (int d = 0; d < r.directions; ++d) {
      const RunOutcome& run = r.runs[first + static_cast<size_t>(d)];
      r.breaking.push_back(undisturbed ? BreakingMagnitude(engine, object, grasp, settled, run.direction, params,
                                                           sweep->bisections, run.held, r.steps)
                                       : 0.0);
    }
  }
  return r;
}

double FindBreakingMagnitude(const Engine& engine, const SimObject& object, const GraspSetup& grasp,
                             const Eigen::Vector3d& direction, const ProtocolParams& params, int bisections) {
  const Settled settled = Settle(engine, grasp, params);
  if (!Hold(engine, object, grasp, settled, Eigen::Vector3d::Zero(), 0.0, params).held) return 0.0;
  long long steps = 0;
  return BreakingMagnitude(engine, object, grasp, settled, direction, params, bisections, std::nullopt, steps);
}

}  // namespace trigrasp::sim
