#include "trigrasp/sim_report/trial_trace.hpp"

#include "trigrasp/sim/directions.hpp"
#include "trigrasp/support/svg_writer.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace trigrasp::sim {
namespace {

// Forwards to the inner world and appends each step to its trace.
class TracingWorld : public World {
 public:
  TracingWorld(std::unique_ptr<World> inner, std::shared_ptr<std::vector<WorldTrace>> worlds)
      : inner_(std::move(inner)), worlds_(std::move(worlds)), index_(worlds_->size()) {
    worlds_->push_back(WorldTrace{inner_->State(), {}});
  }
  void SetFingerAxialForce(int finger, double force) override { inner_->SetFingerAxialForce(finger, force); }
  void SetObjectWrench(const Eigen::Vector2d& force_world, double torque) override {
    force_ = force_world;
    torque_ = torque;
    inner_->SetObjectWrench(force_world, torque);
  }
  void Step() override {
    inner_->Step();
    TraceStep s{inner_->State(), force_, torque_, {}};
    for (int f = 0; f < 3; ++f) s.touching[static_cast<size_t>(f)] = inner_->FingerTouches(f);
    (*worlds_)[index_].steps.push_back(s);
    force_ = Eigen::Vector2d::Zero();
    torque_ = 0.0;
  }
  BodyState Object() const override { return inner_->Object(); }
  BodyState Finger(int finger) const override { return inner_->Finger(finger); }
  bool FingerTouches(int finger) const override { return inner_->FingerTouches(finger); }

 private:
  std::unique_ptr<World> inner_;
  std::shared_ptr<std::vector<WorldTrace>> worlds_;
  size_t index_;
  Eigen::Vector2d force_ = Eigen::Vector2d::Zero();
  double torque_ = 0.0;
};

// A run's steps: the settle's, then its hold's.
struct RunSteps {
  std::string name;   // "undisturbed", "direction-07"
  std::string title;  // what the run is
  const RunOutcome* outcome = nullptr;
  std::vector<const TraceStep*> steps;
  int settle_steps = 0;
  WorldState start;  // every body before the settle
};

Eigen::Vector2d ObjectUnits(const SimObject& object, const Eigen::Vector2d& p_world) {
  return p_world / object.length_scale + object.origin_object;
}

std::string TraceCsv(const SimObject& object, const GraspSetup& grasp, const ProtocolParams& params,
                     const RunSteps& run, const std::string& engine) {
  const double deg = 180.0 / std::numbers::pi;
  const double rho = object.radius_of_gyration;
  std::string csv = "# trigrasp simulate --trace: " + run.title + ", engine " + engine + "; " +
                    (run.outcome->held ? "held" : "not held") + ".\n" +
                    "# Positions in object units (the object file's): object_x, object_y its centre of mass, at " +
                    Printf("(%.6g, %.6g)", object.origin_object.x(), object.origin_object.y()) +
                    " at the start, finger centres likewise; angle in degrees; touching1..3 1 when the finger "
                    "touches the object; force in F (the grip force), torque in F rho (rho the radius of gyration); " +
                    Printf("time in s (one step %.6g s)", params.time_step) +
                    "; the settle's steps, then the hold's, up to where the protocol ended the run.\n";
  csv +=
      "phase,step,time,object_x,object_y,object_angle_deg,finger1_x,finger1_y,finger2_x,finger2_y,finger3_x,"
      "finger3_y,touching1,touching2,touching3,force_x,force_y,torque\n";
  for (size_t k = 0; k < run.steps.size(); ++k) {
    const TraceStep& s = *run.steps[k];
    const bool settle = static_cast<int>(k) < run.settle_steps;
    const Eigen::Vector2d o = ObjectUnits(object, s.state.object.position);
    csv += Printf("%s,%zu,%.6g,%.9g,%.9g,%.6g", settle ? "settle" : "hold", k + 1, (k + 1) * params.time_step, o.x(),
                  o.y(), s.state.object.angle * deg);
    for (const BodyState& f : s.state.fingers) {
      const Eigen::Vector2d p = ObjectUnits(object, f.position);
      csv += Printf(",%.9g,%.9g", p.x(), p.y());
    }
    for (const bool t : s.touching) csv += t ? ",1" : ",0";
    for (const double v : {s.force_world.x() / grasp.grip_force, s.force_world.y() / grasp.grip_force,
                           s.torque / (grasp.grip_force * rho)}) {
      csv += ',';
      csv += Shortest(v);
    }
    csv += '\n';
  }
  return csv;
}

// Appends @p value to a ';'-separated SMIL list.
void Append(std::string& list, const std::string& value) {
  if (!list.empty()) list += ';';
  list += value;
}

// Four significant digits: the animation's coordinates.
std::string Short(double v) { return Printf("%.4g", v); }

// The animation's screen and timeline: engine units scaled so the object's
// diameter spans 320 px, y up, around the start position; the frames (every
// step, at most 400, evenly spaced), their key times, and the magnification
// of the motion about the start.
struct TraceView {
  double scale = 1.0, half = 1.0, size = 1.0, header = 72.0, magnify = 1.0, duration = 0.0;
  std::vector<size_t> frames;
  std::string key_times, dur;
  double X(double x) const { return (x + half) * scale; }
  double Y(double y) const { return header + (half - y) * scale; }
  Eigen::Vector2d Moved(const Eigen::Vector2d& p, const Eigen::Vector2d& p0) const { return p0 + magnify * (p - p0); }
  // An <animate> of @p attribute through @p values on the frames' timeline.
  void Animate(SvgWriter& out, const char* attribute, const std::string& values,
               const char* calc_mode = nullptr) const {
    if (calc_mode) {
      out.Element("animate", {{"attributeName", attribute},
                              {"values", values},
                              {"keyTimes", key_times},
                              {"calcMode", calc_mode},
                              {"dur", dur},
                              {"fill", "freeze"},
                              {"repeatCount", "indefinite"}});
      return;
    }
    out.Element("animate", {{"attributeName", attribute},
                            {"values", values},
                            {"keyTimes", key_times},
                            {"dur", dur},
                            {"fill", "freeze"},
                            {"repeatCount", "indefinite"}});
  }
};

TraceView MakeTraceView(const SimObject& object, const ProtocolParams& params, const RunSteps& run) {
  TraceView v;
  const double diameter = std::max(object.diameter, 1e-9);
  v.scale = 320.0 / diameter;
  v.half = 0.9 * diameter;
  v.size = 2 * v.half * v.scale;
  v.duration = std::max(run.steps.size(), size_t{1}) * params.time_step;
  v.dur = Short(v.duration) + "s";
  const size_t count = run.steps.size();
  const size_t stride = std::max<size_t>(1, (count + 399) / 400);
  for (size_t k = 0; k < count; k += stride) v.frames.push_back(k);
  if (!v.frames.empty() && v.frames.back() != count - 1) v.frames.push_back(count - 1);
  for (size_t i = 0; i < v.frames.size(); ++i) {
    Append(v.key_times, Printf("%.5f", v.frames.size() > 1 ? static_cast<double>(v.frames[i]) / (count - 1) : 0.0));
  }
  // The protocol's thresholds are small (a held grasp moves a pixel or
  // less): the motion about the start is magnified so that the largest
  // excursion spans about 40 px, and the figure says by how much.
  double largest = 0.0;
  for (size_t k : v.frames) {
    const TraceStep& s = *run.steps[k];
    largest = std::max(largest, (s.state.object.position - run.start.object.position).norm() * v.scale);
    for (size_t f = 0; f < 3; ++f) {
      largest = std::max(largest, (s.state.fingers[f].position - run.start.fingers[f].position).norm() * v.scale);
    }
  }
  v.magnify = largest > 0 ? std::clamp(std::pow(10.0, std::floor(std::log10(40.0 / largest))), 1.0, 1e4) : 1.0;
  return v;
}

// An <animateTransform> of @p type through @p values on the frames' timeline.
void AnimateTransform(SvgWriter& out, const TraceView& v, const char* type, const std::string& values) {
  out.Element("animateTransform", {{"attributeName", "transform"},
                                   {"type", type},
                                   {"values", values},
                                   {"keyTimes", v.key_times},
                                   {"dur", v.dur},
                                   {"fill", "freeze"},
                                   {"repeatCount", "indefinite"}});
}

// The disturbance, shown during the hold: an arrow from the centre of mass
// along the force, and an arc around it for the torque (counter-clockwise
// when positive).
void DrawDisturbance(SvgWriter& out, const TraceView& v, const RunSteps& run) {
  const RunOutcome& outcome = *run.outcome;
  if (!(outcome.magnitude > 0.0 && outcome.direction.norm() > 0)) return;
  std::string shown;
  for (size_t i = 0; i < v.frames.size(); ++i) {
    Append(shown, std::string(static_cast<int>(v.frames[i]) < run.settle_steps ? "0" : "1"));
  }
  out.Open("g", {{"id", "disturbance"}, {"opacity", "0"}});
  v.Animate(out, "opacity", shown, "discrete");
  const Eigen::Vector2d centre(v.X(0), v.Y(0));
  // A filled head at @p tip pointing along the screen direction @p d.
  const auto head = [&](const Eigen::Vector2d& tip, const Eigen::Vector2d& d) {
    const Eigen::Vector2d side(-d.y(), d.x());
    out.Element("polygon", {{"points", out.Points({tip, tip - 12 * d + 6 * side, tip - 12 * d - 6 * side})}},
                "fill=\"#d62728\"");
  };
  if (outcome.direction.head<2>().norm() > 0) {
    const Eigen::Vector2d d = Eigen::Vector2d(outcome.direction.x(), -outcome.direction.y()).normalized();
    const Eigen::Vector2d tip = centre + 90.0 * d;
    out.Line(centre.x(), centre.y(), tip.x(), tip.y(), "stroke=\"#d62728\" stroke-width=\"3\"");
    head(tip, d);
  }
  if (outcome.direction.z() != 0.0) {
    const double sign = outcome.direction.z() > 0 ? 1.0 : -1.0, r = 40.0;
    std::vector<Eigen::Vector2d> arc;
    for (int k = 0; k <= 24; ++k) {
      const double a = sign * 1.5 * std::numbers::pi * k / 24;  // screen y is down: -sin is up
      arc.emplace_back(centre.x() + r * std::cos(a), centre.y() - r * std::sin(a));
    }
    out.Element("polyline", {{"points", out.Points(arc)}}, "fill=\"none\" stroke=\"#d62728\" stroke-width=\"2.5\"");
    head(arc.back(), (arc.back() - arc[arc.size() - 2]).normalized());
  }
  out.Close("g");
}

// The start outline, faint, then the moving object (translated by its
// centre's motion and rotated about it; screen y is flipped), carrying the
// disturbance with it.
void DrawObject(SvgWriter& out, const TraceView& v, const SimObject& object, const RunSteps& run) {
  std::vector<Eigen::Vector2d> outline;
  for (const auto& p : object.points_engine) outline.emplace_back(v.X(p.x()), v.Y(p.y()));
  out.Element("polygon", {{"points", out.Points(outline)}},
              "fill=\"none\" stroke=\"#bbbbbb\" stroke-dasharray=\"4 3\"");
  std::string translate, rotate;
  for (size_t i = 0; i < v.frames.size(); ++i) {
    const BodyState& o = run.steps[v.frames[i]]->state.object;
    const Eigen::Vector2d p = v.Moved(o.position, run.start.object.position);
    Append(translate, Short(p.x() * v.scale) + " " + Short(-p.y() * v.scale));
    Append(rotate, Short(-v.magnify * o.angle * 180.0 / std::numbers::pi) + " " + Short(v.X(0)) + " " + Short(v.Y(0)));
  }
  out.Open("g", {{"id", "object"}});
  AnimateTransform(out, v, "translate", translate);
  out.Open("g", {});
  AnimateTransform(out, v, "rotate", rotate);
  out.Element("polygon", {{"points", out.Points(outline)}},
              "fill=\"#dfe8f5\" fill-opacity=\"0.85\" stroke=\"#1f4e8c\" stroke-width=\"1.5\"");
  out.Circle(v.X(0), v.Y(0), "r=\"2.5\" fill=\"#1f4e8c\"");
  out.Close("g");
  DrawDisturbance(out, v, run);
  out.Close("g");
}

// Each finger, a disc moving with its centre.
void DrawFingers(SvgWriter& out, const TraceView& v, const GraspSetup& grasp, const RunSteps& run) {
  const double finger_r = grasp.scene.finger_radius * v.scale;
  for (int f = 0; f < 3; ++f) {
    std::string cx, cy;
    for (size_t i = 0; i < v.frames.size(); ++i) {
      const Eigen::Vector2d p = v.Moved(run.steps[v.frames[i]]->state.fingers[static_cast<size_t>(f)].position,
                                        run.start.fingers[static_cast<size_t>(f)].position);
      Append(cx, Short(v.X(p.x())));
      Append(cy, Short(v.Y(p.y())));
    }
    const BodyState& s0 = run.start.fingers[static_cast<size_t>(f)];
    out.Open("circle",
             {{"id", "finger-" + std::to_string(f + 1)},
              {"cx", Short(v.X(s0.position.x()))},
              {"cy", Short(v.Y(s0.position.y()))},
              {"r", Short(std::max(finger_r, 3.0))}},
             "fill=\"#444444\"");
    v.Animate(out, "cx", cx);
    v.Animate(out, "cy", cy);
    out.Close("circle");
  }
}

std::string TraceSvg(const SimObject& object, const GraspSetup& grasp, const ProtocolParams& params,
                     const RunSteps& run, const std::string& engine) {
  const TraceView v = MakeTraceView(object, params, run);
  SvgWriter out;
  out.Raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  out.Begin(v.size, v.header + v.size + 24, true, "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\"");
  out.Rect(0, 0, v.size, v.header + v.size + 24, "fill=\"#ffffff\"");
  out.Text(v.size / 2, 20, run.title + " (" + engine + ")", "text-anchor=\"middle\" font-size=\"14\"");
  out.Text(v.size / 2, 40,
           std::string(run.outcome->held ? "held" : "NOT HELD") +
               Printf(": settle %.3g s, then hold %.3g s; ", run.settle_steps * params.time_step,
                      (run.steps.size() - run.settle_steps) * params.time_step) +
               Printf("max displacement %.4g object units", run.outcome->max_displacement / object.length_scale),
           "text-anchor=\"middle\"");
  if (run.outcome->magnitude > 0.0) {
    out.Text(v.size / 2, 58,
             Printf("red, from the end of the settle: the disturbance %g F x (%.2f, %.2f, %.2f rho), force and torque",
                    run.outcome->magnitude, run.outcome->direction.x(), run.outcome->direction.y(),
                    run.outcome->direction.z()),
             "text-anchor=\"middle\" font-size=\"11\" fill=\"#d62728\"");
  }
  DrawObject(out, v, object, run);
  DrawFingers(out, v, grasp, run);
  out.Text(8, v.header + v.size + 16,
           Printf("motion about the start magnified %gx; engine units, %.4g per object unit; real time (%.3g s), "
                  "looping",
                  v.magnify, object.length_scale, v.duration),
           "font-size=\"10\" fill=\"#555555\"");
  out.Close("svg");
  return out.str();
}

}  // namespace

std::unique_ptr<World> TracingEngine::Wrap(std::unique_ptr<World> world) const {
  return std::make_unique<TracingWorld>(std::move(world), worlds_);
}

std::unique_ptr<World> TracingEngine::CreateWorld(const PlanarScene& scene) const {
  return Wrap(inner_.CreateWorld(scene));
}

std::unique_ptr<World> TracingEngine::CreateWorld(const PlanarScene& scene, const WorldState& state) const {
  return Wrap(inner_.CreateWorld(scene, state));
}

std::vector<std::pair<std::string, std::string>> RenderTrialTrace(
    const SimObject& object, const GraspSetup& grasp, const ProtocolParams& params, const TrialResult& trial,
    const std::vector<WorldTrace>& worlds, const std::string& engine, const std::string& prefix) {
  // A settle lost early (params.stop_early) leaves no hold to run: each
  // run is then the settle alone.
  const bool holds = worlds.size() == trial.runs.size() + 1;
  if (worlds.empty() || (!holds && worlds.size() != 1)) {
    throw std::logic_error("RenderTrialTrace: " + std::to_string(worlds.size()) + " traced worlds for " +
                           std::to_string(trial.runs.size()) + " runs and a settle");
  }
  const WorldTrace& settle = worlds.front();
  const std::vector<Eigen::Vector3d> dirs = DisturbanceDirections(params.directions);
  const size_t first = params.undisturbed_run ? 1 : 0;
  std::vector<std::pair<std::string, std::string>> files;
  for (size_t r = 0; r < trial.runs.size(); ++r) {
    RunSteps run;
    run.outcome = &trial.runs[r];
    if (r < first) {
      run.name = "undisturbed";
      run.title = "Undisturbed run";
    } else {
      const Eigen::Vector3d& d = dirs[r - first];
      run.name = Printf("direction-%02zu", r - first + 1);
      run.title = Printf("Direction %zu of %zu, (%.3f, %.3f, %.3f), %g F", r - first + 1, dirs.size(), d.x(), d.y(),
                         d.z(), params.magnitude);
    }
    run.start = settle.start;
    for (const TraceStep& s : settle.steps) run.steps.push_back(&s);
    run.settle_steps = static_cast<int>(settle.steps.size());
    if (holds) {
      for (const TraceStep& s : worlds[r + 1].steps) run.steps.push_back(&s);
    }
    if (run.steps.empty()) continue;
    files.emplace_back(prefix + run.name + ".csv", TraceCsv(object, grasp, params, run, engine));
    files.emplace_back(prefix + run.name + ".svg", TraceSvg(object, grasp, params, run, engine));
  }
  return files;
}

}  // namespace trigrasp::sim
