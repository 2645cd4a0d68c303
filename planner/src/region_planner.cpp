#include "trigrasp/planner/region_planner.hpp"

#include "trigrasp/planner/arc_certificate.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/optimal_regions.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace trigrasp {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void CheckOptions(double mu, const PlannerOptions& o) {
  FrictionHalfAngle(mu);
  if (o.max_grasps < 0) throw InputError("grasps to return must be >= 0, got " + std::to_string(o.max_grasps));
  if (!std::isfinite(o.min_quality) || !(o.min_quality >= 0.0)) {
    std::ostringstream m;
    m << "minimum grasp quality must be finite and >= 0, got " << o.min_quality;
    throw InputError(m.str());
  }
  if (o.max_cells < 1) throw InputError("cells to grow from must be >= 1, got " + std::to_string(o.max_cells));
}

// The checked options and the fields every plan starts with.
Plan StartPlan(std::string_view method, double mu, const PlannerOptions& options) {
  CheckOptions(mu, options);
  Plan plan;
  plan.method = std::string(method);
  plan.mu = mu;
  plan.min_quality = options.min_quality;
  return plan;
}

// The arc certificate of every grasp (arc_certificate.hpp), timed.
void CertifyGraspArcs(const Object& object, const GraspPredicate& predicate, Plan& plan) {
  const auto t0 = std::chrono::steady_clock::now();
  const ArcCertifier certifier(object, predicate);
  const int n = object.size();
  for (Grasp& g : plan.grasps) {
    const ArcCertificate c = certifier.Trim({SampleArc(g.I, n), SampleArc(g.J, n), SampleArc(g.K, n)});
    g.arcs = c.arcs;
    g.arcs_certified = c.certified;
  }
  plan.timings.arcs = Seconds(t0);
}

// Beyond the exact search's size: the exact optimum of every s-th sample
// (about @p points of them, with their own normals), its grasps mapped back
// to runs of this object, to seed the anytime search. None when the coarse
// polygon is not a valid object (decimation can make a thin part cross
// itself).
std::vector<std::array<CyclicInterval, 3>> CoarseSeeds(const Object& object, double mu, const PlannerOptions& options,
                                                       int points) {
  const int n = object.size();
  const int step = (n + points - 1) / points;
  std::vector<Eigen::Vector2d> p;
  std::vector<double> theta;
  for (int i = 0; i < n; i += step) {
    p.push_back(object.points[static_cast<size_t>(i)]);
    theta.push_back(object.theta[static_cast<size_t>(i)]);
  }
  std::vector<std::array<CyclicInterval, 3>> seeds;
  try {
    const Object coarse = MakeObject(std::move(p), std::move(theta), object.name);
    const GraspPredicate predicate(coarse, mu, options.min_quality);
    OptimalRegionOptions oo;
    oo.max_grasps = options.max_grasps;
    oo.node_budget = options.node_budget;
    for (const Grasp& g : FindOptimalRegions(predicate, oo).grasps) {
      std::array<CyclicInterval, 3> seed;
      const std::array<CyclicInterval, 3> runs = {g.I, g.J, g.K};
      for (size_t f = 0; f < 3; ++f) seed[f] = CyclicInterval{runs[f].first * step, (runs[f].count - 1) * step + 1};
      seeds.push_back(seed);
    }
  } catch (const InputError&) {
    seeds.clear();
  }
  return seeds;
}

// The paper's method: T_pn, then Algorithm 2 on the cells of maximum C,
// each result certified; with a margin, the grasps that also pass it.
class PaperPlanner final : public RegionPlanner {
 public:
  std::string_view Name() const override { return "paper"; }
  Plan Run(const Object& object, double mu, const PlannerOptions& options) const override {
    const auto t0 = std::chrono::steady_clock::now();
    Plan plan = StartPlan(Name(), mu, options);
    plan.partition = ComputePartition(object, mu);
    plan.timings.partition = Seconds(t0);
    if (options.max_grasps > 0) {
      const auto t1 = std::chrono::steady_clock::now();
      RegionOptions ro;
      ro.max_cells = options.max_cells;
      // Every certified grasp, so that a margin can still leave max_grasps.
      ro.max_grasps = options.min_quality > 0.0 ? options.max_cells : options.max_grasps;
      std::vector<Grasp> grasps = FindIndependentRegions(object, mu, *plan.partition, ro);
      const GraspPredicate predicate(object, mu, options.min_quality);
      if (options.min_quality > 0.0) {
        std::erase_if(grasps, [&](const Grasp& g) { return !predicate.Certify(g.I, g.J, g.K).all_force_closure; });
      }
      if (static_cast<int>(grasps.size()) > options.max_grasps) grasps.resize(static_cast<size_t>(options.max_grasps));
      plan.grasps = std::move(grasps);
      plan.timings.regions = Seconds(t1);
      CertifyGraspArcs(object, predicate, plan);
    }
    plan.timings.total = Seconds(t0);
    return plan;
  }
};

// The branch and bound of optimal_regions.hpp.
class OptimalPlanner final : public RegionPlanner {
 public:
  std::string_view Name() const override { return "optimal"; }
  Plan Run(const Object& object, double mu, const PlannerOptions& options) const override {
    const auto t0 = std::chrono::steady_clock::now();
    Plan plan = StartPlan(Name(), mu, options);
    if (options.with_partition || options.max_grasps == 0) {
      plan.partition = ComputePartition(object, mu);
      plan.timings.partition = Seconds(t0);
    }
    if (options.max_grasps > 0) {
      const auto t1 = std::chrono::steady_clock::now();
      const GraspPredicate predicate(object, mu, options.min_quality);
      OptimalRegionOptions oo;
      oo.max_grasps = options.max_grasps;
      oo.node_budget = options.node_budget;
      if (object.size() > oo.exact_max_points) oo.seeds = CoarseSeeds(object, mu, options, oo.exact_max_points / 3);
      OptimalRegions found = FindOptimalRegions(predicate, oo);
      plan.grasps = std::move(found.grasps);
      plan.upper_bound = found.upper_bound;
      plan.nodes = found.nodes;
      plan.timings.regions = Seconds(t1);
      CertifyGraspArcs(object, predicate, plan);
    }
    plan.timings.total = Seconds(t0);
    return plan;
  }
};

}  // namespace

std::unique_ptr<RegionPlanner> MakeRegionPlanner(std::string_view method) {
  if (method == "optimal") return std::make_unique<OptimalPlanner>();
  if (method == "paper") return std::make_unique<PaperPlanner>();
  throw InputError("unknown planning method '" + std::string(method) + "' (known: optimal, paper)");
}

std::vector<std::string> RegionPlannerNames() { return {"optimal", "paper"}; }

const Grasp* BestPlaceableGrasp(const std::vector<Grasp>& grasps) {
  for (const Grasp& g : grasps) {
    if (g.verified && g.arcs_certified) return &g;
  }
  return nullptr;
}

bool GraspsOverlap(const Grasp& a, const Grasp& b, int n) {
  return RegionsOverlap({a.I, a.J, a.K}, {b.I, b.J, b.K}, n);
}

}  // namespace trigrasp
