#include "trigrasp/experiment/trial_metrics.hpp"

#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

// The analytic measures of a trial: the Ferrari-Canny qualities and the
// critical friction at the simulated contacts, where each contact lies on
// its certified arc, and what the grasp's plan certified.
namespace trigrasp::experiment {

double PlanMargin(const Object& object, double mu, const IndependentRegions& grasp) {
  const double phi = FrictionHalfAngle(mu);
  const WrenchFrame frame = ObjectWrenchFrame(object);
  const int n = object.size();
  const auto wrenches = [&](const CyclicInterval& run) {
    std::vector<std::array<Eigen::Vector3d, 2>> w;
    w.reserve(static_cast<size_t>(run.count));
    for (int k = 0; k < run.count; ++k) w.push_back(PrimitiveWrenches(SampleContact(object, run.at(k, n)), phi, frame));
    return w;
  };
  const auto wi = wrenches(grasp.I), wj = wrenches(grasp.J), wk = wrenches(grasp.K);
  double least = std::numeric_limits<double>::infinity();
  std::array<Eigen::Vector3d, 6> w;
  for (const auto& a : wi) {
    w[0] = a[0];
    w[1] = a[1];
    for (const auto& b : wj) {
      w[2] = b[0];
      w[3] = b[1];
      for (const auto& c : wk) {
        w[4] = c[0];
        w[5] = c[1];
        least = std::min(least, LargestBallRadius(w));
        if (least <= 0.0) return 0.0;
      }
    }
  }
  return std::isfinite(least) ? least : 0.0;
}

ArmPlanMetrics MakeArmPlanMetrics(const ExperimentSpec& spec, const sim::SimObject& object, const ObjectPlan& plan,
                                  const Arm& arm, double mu) {
  ArmPlanMetrics m;
  m.mu = mu;
  // The contacts of a trial are in engine units (points_engine = (p -
  // origin_object) length_scale): the object's frame moved there.
  m.frame = ObjectWrenchFrame(object.object);
  m.frame.origin = (m.frame.origin - object.origin_object) * object.length_scale;
  m.frame.length *= object.length_scale;
  m.perimeter = object.arc_engine.back();
  if (arm.method != Method::kRegions && arm.method != Method::kCentres) return m;
  const IndependentRegions* g = BestPlaceableGrasp(plan.For(arm.planner).grasps);
  if (!g) return m;
  m.has_grasp = true;
  m.arcs = sim::GraspArcs(object, *g);
  m.margin_q = spec.min_quality;
  m.plan_margin = PlanMargin(object.object, mu, *g);
  m.shortest_region = g->min_region;
  m.shortest_arc = std::min({m.arcs[0].arc_length, m.arcs[1].arc_length, m.arcs[2].arc_length}) / m.perimeter;
  return m;
}

double ArcEndDistance(const sim::SimObject& object, const sim::RegionArc& arc, double s) {
  const double perimeter = object.arc_engine.back();
  double d = std::fmod(sim::ArcAtPosition(object, s) - arc.arc_begin, perimeter);
  if (d < 0) d += perimeter;
  const double inside =
      d <= arc.arc_length ? std::min(d, arc.arc_length - d) : -std::min(d - arc.arc_length, perimeter - d);
  return inside / perimeter;
}

TrialMetrics ComputeTrialMetrics(const ArmPlanMetrics& plan, const sim::SimObject& object,
                                 const std::array<double, 3>& s, const Triple& contacts, double critical_mu) {
  TrialMetrics t;
  t.quality_l1 = FerrariCannyQuality(contacts, plan.mu, plan.frame);
  t.quality_linf = FerrariCannyQualityLinf(contacts, plan.mu, plan.frame);
  t.critical_mu = critical_mu;
  t.mu_ratio = std::isfinite(critical_mu) && critical_mu > 0.0 ? plan.mu / critical_mu : 0.0;
  if (plan.has_grasp) {
    std::array<double, 3> d{};
    for (size_t f = 0; f < 3; ++f) d[f] = ArcEndDistance(object, plan.arcs[f], s[f]);
    t.arc_distance = d;
  }
  return t;
}

std::string MetricFields(const ArmPlanMetrics& plan, const std::optional<TrialMetrics>& metrics) {
  if (!metrics) return ",,,,,,,,,,,";
  const auto number = [](double v) { return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : Printf("%.6g", v); };
  std::string out = "," + number(metrics->quality_l1) + "," + number(metrics->quality_linf) + "," +
                    number(metrics->critical_mu) + "," + number(metrics->mu_ratio);
  for (size_t f = 0; f < 3; ++f) out += "," + (metrics->arc_distance ? number((*metrics->arc_distance)[f]) : "");
  if (plan.has_grasp) {
    out += "," + number(plan.margin_q) + "," + number(plan.plan_margin) + "," + std::to_string(plan.shortest_region) +
           "," + number(plan.shortest_arc);
  } else {
    out += ",,,,";
  }
  return out;
}

}  // namespace trigrasp::experiment
