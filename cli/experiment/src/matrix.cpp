#include "trigrasp/experiment/matrix.hpp"

#include "trigrasp/fault/fault.hpp"
#include "trigrasp/planner/planar.hpp"

#include "trigrasp/planner/partition.hpp"
#include "trigrasp/planner/region_planner.hpp"
#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/sim/validation.hpp"
#include "trigrasp/sim_engines/engines.hpp"
#include "trigrasp/support/text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>

namespace trigrasp::experiment {
namespace {

// The object with every inward normal turned by @p angle (rad): the fault
// normals_rotated (fault.hpp).
Object RotatedNormals(Object o, double angle) {
  for (double& t : o.theta) t += angle;
  return o;
}

}  // namespace

std::vector<MatrixCell> EnumerateCells(const ExperimentSpec& spec) {
  std::vector<MatrixCell> cells;
  for (int o = 0; o < static_cast<int>(spec.objects.size()); ++o) {
    for (int m = 0; m < static_cast<int>(spec.mu.size()); ++m) {
      for (int a = 0; a < static_cast<int>(spec.methods.size()); ++a) {
        for (int e = 0; e < static_cast<int>(spec.position_error.size()); ++e) {
          for (int g = 0; g < static_cast<int>(spec.magnitude.size()); ++g) {
            for (int x = 0; x < static_cast<int>(spec.engines.size()); ++x) {
              cells.push_back(MatrixCell{o, m, a, e, g, x});
            }
          }
        }
      }
    }
  }
  return cells;
}

CellLabels LabelCell(const ExperimentSpec& spec, const MatrixCell& c) {
  CellLabels l;
  l.object = spec.objects[static_cast<size_t>(c.object)].name;
  l.mu = Significant(spec.mu[static_cast<size_t>(c.mu)], 6);
  l.method = spec.methods[static_cast<size_t>(c.method)].name;
  l.position_error = Significant(spec.position_error[static_cast<size_t>(c.error)], 6);
  l.magnitude = Significant(spec.magnitude[static_cast<size_t>(c.magnitude)], 6);
  l.engine = spec.engines[static_cast<size_t>(c.engine)];
  return l;
}

std::string CellId(const ExperimentSpec& spec, const MatrixCell& cell) {
  const CellLabels l = LabelCell(spec, cell);
  return l.object + "_mu" + l.mu + "_" + l.method + "_e" + l.position_error + "_m" + l.magnitude + "_" + l.engine;
}

std::string RowName(const CellLabels& l) {
  return l.object + " mu=" + l.mu + " " + l.method + " error=" + l.position_error + " magnitude=" + l.magnitude + " " +
         l.engine;
}

Shard ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  Shard s;
  auto parse = [&](const std::string& part, int& out) {
    const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc() && p == part.data() + part.size() && !part.empty();
  };
  if (slash == std::string::npos || !parse(text.substr(0, slash), s.k) || !parse(text.substr(slash + 1), s.n) ||
      s.n < 1 || s.k < 1 || s.k > s.n) {
    throw InputError("--shard '" + text + "' must be k/n with 1 <= k <= n, e.g. 2/8");
  }
  return s;
}

std::uint64_t Fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t ContactStream(const CellLabels& l) {
  return Fnv1a64(l.object + "|" + l.mu + "|" + l.method + "|" + l.position_error);
}

std::uint64_t CellTrialSeed(std::uint64_t run_seed, const CellLabels& labels, int trial) {
  const int shift = FaultActive(Fault::kSeedShift) ? 1 : 0;  // (fault.hpp)
  return sim::TrialSeed(run_seed, ContactStream(labels), static_cast<std::uint64_t>(trial + shift));
}

const PlannerGrasps& ObjectPlan::For(const std::string& planner) const {
  for (const PlannerGrasps& p : planners)
    if (p.planner == planner) return p;
  throw std::out_of_range("planner '" + planner + "' was not planned");
}

ObjectPlan PlanObject(const ExperimentSpec& spec, int object, double mu) {
  const Object& o = spec.objects[static_cast<size_t>(object)].object;
  ObjectPlan plan;
  PlannerOptions options;
  options.max_grasps = spec.max_grasps;
  options.max_cells = spec.max_cells;
  options.min_quality = FaultActive(Fault::kMarginIgnored) ? 0.0 : spec.min_quality;        // (fault.hpp)
  const double planned_mu = mu * (FaultActive(Fault::kConeWide) ? 1.1 : 1.0);               // (fault.hpp)
  const Object turned = FaultActive(Fault::kNormalsRotated) ? RotatedNormals(o, 0.02) : o;  // (fault.hpp)
  for (const std::string& name : SpecPlanners(spec)) {
    Plan planned = MakeRegionPlanner(name)->Run(turned, planned_mu, options);
    PlannerGrasps p;
    p.planner = name;
    p.grasps = std::move(planned.grasps);
    for (const IndependentRegions& g : p.grasps) {
      p.grasp_cells.push_back(g.cell_index >= 0 ? planned.partition->cells.at(static_cast<size_t>(g.cell_index))
                                                : trigrasp::Cell{});
    }
    plan.planners.push_back(std::move(p));
  }
  const bool best = std::any_of(spec.methods.begin(), spec.methods.end(),
                                [](const Arm& a) { return a.method == Method::kBestQuality; });
  if (best) {
    plan.best = FindBestQualityGrasp(turned, planned_mu);
    plan.best_computed = true;
  }
  return plan;
}

sim::FingerRest SpecFingerRest(const ExperimentSpec& spec) {
  return sim::FingerRest{spec.protocol.finger_radius, sim::EngineSkins()};
}

std::optional<std::array<double, 3>> PlaceContacts(const ExperimentSpec& spec, const sim::SimObject& object,
                                                   const ObjectPlan& plan, const Arm& arm, double mu, double error,
                                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double perimeter = object.arc_engine.back();
  std::array<double, 3> arc{};
  std::array<double, 3> aims{};  // a regions arm's resting aims, as positions
  switch (arm.method) {
    case Method::kRegions:
    case Method::kCentres: {
      const IndependentRegions* best = BestPlaceableGrasp(plan.For(arm.planner).grasps);
      if (!best) return std::nullopt;
      IndependentRegions g = *best;
      if (FaultActive(Fault::kRegionsWidened)) {  // one sample beyond each end (fault.hpp)
        const int n = object.object.size();
        for (PositionArc& positions : g.arcs) {
          positions.begin = WrapPosition(positions.begin - 1.0, n);
          positions.length = std::min<double>(positions.length + 2.0, n);
        }
      }
      const std::array<sim::RegionArc, 3> regions = sim::GraspArcs(object, g);
      if (arm.method == Method::kCentres) {
        for (size_t f = 0; f < 3; ++f) arc[f] = regions[f].arc_begin + 0.5 * regions[f].arc_length;
        break;
      }
      const sim::FingerRest rest = SpecFingerRest(spec);
      for (size_t f = 0; f < 3; ++f) {
        const std::optional<double> aim = regions[f].DrawAim(object, rng, rest);
        if (!aim) return std::nullopt;
        aims[f] = *aim;
        arc[f] = sim::ArcAtPosition(object, *aim);
      }
      break;
    }
    case Method::kBestQuality: {
      if (!plan.best) return std::nullopt;
      for (size_t f = 0; f < 3; ++f) arc[f] = sim::ArcAtPosition(object, plan.best->samples[f] + 1.0);
      break;
    }
    case Method::kRandomFc: {
      const auto g = DrawRandomForceClosureGrasp(object.object, mu, rng(), spec.random_fc_draws);
      if (!g) return std::nullopt;
      for (size_t f = 0; f < 3; ++f) arc[f] = sim::ArcAtPosition(object, g->samples[f] + 1.0);
      break;
    }
  }
  // The positioning error, for every method: drawn after the aim, so the
  // aims of trial t are the same at every error level.
  const double range = error * perimeter * (FaultActive(Fault::kErrorDrawHalf) ? 0.5 : 1.0);  // (fault.hpp)
  for (size_t f = 0; f < 3; ++f) arc[f] += (2.0 * UnitDraw(rng()) - 1.0) * range;
  // Without an error a regions arm's fingers go exactly where they rest, not
  // through a round trip by arc length that may move them by a rounding.
  if (arm.method == Method::kRegions && error == 0) return aims;
  std::array<double, 3> s{};
  for (size_t f = 0; f < 3; ++f) {
    double a = std::fmod(arc[f], perimeter);
    if (a < 0) a += perimeter;
    s[f] = sim::PositionAtArc(object, a);
  }
  return s;
}

}  // namespace trigrasp::experiment
