#include "trigrasp/sim/validation.hpp"

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace trigrasp::sim {
namespace {

bool Apart(const SimObject& object, const std::array<double, 3>& s, const ProtocolParams& params, double skin) {
  std::array<Eigen::Vector2d, 3> c;
  for (int i = 0; i < 3; ++i) {
    c[static_cast<size_t>(i)] =
        LocateContact(object, s[static_cast<size_t>(i)], params.finger_radius, skin).finger_centre_engine;
  }
  const double gap = 2.0 * (params.finger_radius + skin);
  return (c[0] - c[1]).norm() >= gap && (c[1] - c[2]).norm() >= gap && (c[0] - c[2]).norm() >= gap;
}

}  // namespace

double RegionArc::PositionAt(const SimObject& object, double f) const {
  return PositionAtArc(object, arc_begin + f * arc_length);
}

bool FingerRest::At(const SimObject& object, double s) const {
  for (double skin : skins) {
    if (LocateContact(object, s, finger_radius, skin).moved_out) return false;
  }
  return true;
}

std::string AimRuleText(const FingerRest& rest) {
  std::string skins;
  for (double skin : rest.skins) skins += (skins.empty() ? "" : ", ") + Shortest(skin);
  return "uniform by arc length on its certified arc, redrawn (at most " + std::to_string(kMaxAimDraws) +
         " draws) while a finger disc of radius " + Shortest(rest.finger_radius) +
         " aimed there would be moved out of a concave corner with skin " + skins +
         " (engine units), so that every engine sees the aimed contact";
}

std::optional<double> RegionArc::DrawAim(const SimObject& object, std::mt19937_64& rng, const FingerRest& rest) const {
  for (int draw = 0; draw < kMaxAimDraws; ++draw) {
    const double s = PositionAt(object, Uniform01(rng));
    if (rest.At(object, s)) return s;
  }
  return std::nullopt;
}

RegionArc MakeRegionArc(const SimObject& object, const PositionArc& arc) {
  const int n = object.object.size();
  const double perimeter = object.arc_engine.back();
  RegionArc r;
  r.positions = arc;
  r.arc_begin = ArcAtPosition(object, WrapPosition(arc.begin, n));
  if (arc.length >= n) {
    r.arc_length = perimeter;
  } else if (arc.length > 0) {
    r.arc_length = std::fmod(ArcAtPosition(object, arc.end(n)) - r.arc_begin + perimeter, perimeter);
  }
  r.s_begin = PositionAtArc(object, r.arc_begin);
  r.s_end = PositionAtArc(object, r.arc_begin + r.arc_length);
  r.s_centre = r.PositionAt(object, 0.5);
  return r;
}

std::array<RegionArc, 3> GraspArcs(const SimObject& object, const IndependentRegions& grasp) {
  if (!grasp.arcs_certified) throw InputError("the grasp has no certified arcs to place fingers on");
  return {MakeRegionArc(object, grasp.arcs[0]), MakeRegionArc(object, grasp.arcs[1]),
          MakeRegionArc(object, grasp.arcs[2])};
}

ArmSummary Summarize(const std::vector<ValidationTrial>& trials) {
  ArmSummary a;
  for (const auto& t : trials) {
    ++a.trials;
    a.held += t.verdict.held ? 1 : 0;
    a.analytic_fc += t.analytic_fc ? 1 : 0;
    a.agree += t.verdict.held == t.analytic_fc ? 1 : 0;
  }
  if (a.trials > 0) {
    const double n = static_cast<double>(a.trials);
    a.held_rate = static_cast<double>(a.held) / n;
    a.analytic_rate = static_cast<double>(a.analytic_fc) / n;
    a.agreement = static_cast<double>(a.agree) / n;
  }
  a.ci95 = WilsonInterval(a.held, a.trials);
  return a;
}

ValidationResult RunValidation(const Engine& engine, const SimObject& object, const Plan& plan,
                               const ValidationConfig& config, const RunControl& control) {
  FrictionHalfAngle(config.mu);
  CheckParams(config.params);
  if (config.trials < 1) throw InputError("--trials must be >= 1, got " + std::to_string(config.trials));
  if (config.trials > kMaxTrials) {
    throw InputError("--trials must be at most " + std::to_string(kMaxTrials) + ", got " +
                     std::to_string(config.trials));
  }
  if (plan.mu != config.mu) {
    throw InputError("validate: the plan was made at mu " + std::to_string(plan.mu) + ", the run is at mu " +
                     std::to_string(config.mu));
  }
  const int n = object.object.size();
  for (const IndependentRegions& g : plan.grasps) {
    for (const CyclicInterval* r : {&g.I, &g.J, &g.K}) {
      if (r->first < 0 || r->first >= n || r->count < 1 || r->count > n) {
        throw InputError("validate: the plan's regions do not belong to this " + std::to_string(n) + "-point object");
      }
    }
  }
  ResolveThreads(config.threads);
  ValidationResult result;
  const IndependentRegions* best = BestPlaceableGrasp(plan.grasps);
  if (!best) return result;
  result.found = true;
  result.grasp = *best;
  result.arcs = GraspArcs(object, *best);
  result.baseline_spread = (result.arcs[0].arc_length + result.arcs[1].arc_length + result.arcs[2].arc_length) / 6.0;
  const double skin = engine.Info().polygon_skin;
  FingerRest rest{config.params.finger_radius, config.rest_skins};
  if (std::find(rest.skins.begin(), rest.skins.end(), skin) == rest.skins.end()) rest.skins.push_back(skin);

  const long long total = 2 * config.trials;
  std::vector<ValidationTrial> all(static_cast<size_t>(total));
  const auto ran = ParallelFor(
      total, config.threads,
      [&](long long i, int) {
        ValidationTrial& t = all[static_cast<size_t>(i)];
        t.baseline = i % 2 == 1;
        t.index = i / 2;
        t.seed = TrialSeed(config.seed, t.baseline ? 2 : 1, static_cast<std::uint64_t>(t.index));
        std::mt19937_64 rng(t.seed);
        for (int attempt = 0;; ++attempt) {
          for (int k = 0; k < 3; ++k) {
            const RegionArc& arc = result.arcs[static_cast<size_t>(k)];
            if (t.baseline) {
              t.s[static_cast<size_t>(k)] = PositionAtArc(
                  object, arc.arc_begin + 0.5 * arc.arc_length + (2.0 * Uniform01(rng) - 1.0) * result.baseline_spread);
              continue;
            }
            const std::optional<double> aim = arc.DrawAim(object, rng, rest);
            if (!aim) {
              throw InputError("validate: no finger rests on arc " + std::to_string(k + 1) + " of the grasp in " +
                               std::to_string(kMaxAimDraws) + " draws (every draw inside a concave corner)");
            }
            t.s[static_cast<size_t>(k)] = *aim;
          }
          if (Apart(object, t.s, config.params, skin)) break;
          if (attempt == 1000) throw InputError("validate: fingers overlap in every draw (regions too close)");
        }
        const GraspSetup g = PrepareGrasp(object, t.s, config.mu, config.params, skin);
        t.analytic_fc = g.analytic_fc;
        t.verdict = RunTrial(engine, object, g, config.params);
      },
      control);
  for (long long i = 0; i < total; ++i) {
    if (!ran[static_cast<size_t>(i)]) {
      result.interrupted = true;
      continue;
    }
    (i % 2 == 1 ? result.baseline : result.regions).push_back(all[static_cast<size_t>(i)]);
  }
  result.regions_summary = Summarize(result.regions);
  result.baseline_summary = Summarize(result.baseline);
  return result;
}

}  // namespace trigrasp::sim
