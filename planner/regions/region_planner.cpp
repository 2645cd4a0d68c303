#include "trigrasp/planner/region_planner.hpp"

#include "trigrasp/planner/arc_certificate.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/optimal_regions.hpp"

#include "trigrasp/support/parallel.hpp"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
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
  ResolveThreads(o.threads);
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

// Grasps as a search publishes them, for the arc certificates that run
// beside the search.
class GraspStream {
 public:
  void Publish(const IndependentRegions& g) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      grasps_.push_back(g);
    }
    changed_.notify_all();
  }
  void Finish() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    changed_.notify_all();
  }
  // Grasp i once published; nullopt when the search finished with fewer.
  std::optional<IndependentRegions> Wait(size_t i) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return grasps_.size() > i || finished_; });
    if (grasps_.size() > i) return grasps_[i];
    return std::nullopt;
  }
  std::vector<IndependentRegions> Take() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return std::move(grasps_);
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<IndependentRegions> grasps_;
  bool finished_ = false;
};

// Runs @p search, which publishes up to options.max_grasps grasps, while the arc
// certificate (arc_certificate.hpp) of each grasp runs as soon as it is
// published, on options.threads workers: work item 0 is the search, item
// g + 1 the certificate of grasp g (items start in index order, so the
// search never waits and one worker runs everything in order). Each
// certificate writes only its grasp's arcs, so the plan does not depend on
// the thread count. Times: timings.regions is the search's wall time,
// timings.arcs the certificates' wall times summed.
void SearchAndCertify(const Object& object, const GraspPredicate& predicate, const PlannerOptions& options,
                      const std::function<void(GraspStream&)>& search, Plan& plan) {
  const ArcCertifier certifier(object, predicate);
  const int n = object.size();
  GraspStream stream;
  const size_t slots = static_cast<size_t>(options.max_grasps);
  std::vector<ArcCertificate> certificates(slots);
  std::vector<double> arc_seconds(slots, 0.0);
  // Each worker's certificates reuse one memory (a worker runs one item at a time).
  std::vector<ArcCertifier::TrimMemory> memories(slots + 1);
  ParallelFor(static_cast<long long>(slots) + 1, options.threads, [&](long long item, int worker) {
    if (item == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      struct Finisher {
        GraspStream& s;
        ~Finisher() { s.Finish(); }
      } finisher{stream};
      search(stream);
      plan.timings.regions = Seconds(t0);
      return;
    }
    const size_t g = static_cast<size_t>(item - 1);
    const std::optional<IndependentRegions> grasp = stream.Wait(g);
    if (!grasp) return;
    const auto t0 = std::chrono::steady_clock::now();
    certificates[g] = certifier.Trim({SampleArc(grasp->I, n), SampleArc(grasp->J, n), SampleArc(grasp->K, n)}, {},
                                     &memories[static_cast<size_t>(worker)]);
    arc_seconds[g] = Seconds(t0);
  });
  plan.grasps = stream.Take();
  plan.timings.arcs = 0.0;
  for (size_t g = 0; g < plan.grasps.size(); ++g) {
    plan.grasps[g].arcs = certificates[g].arcs;
    plan.grasps[g].arcs_certified = certificates[g].certified;
    plan.timings.arcs += arc_seconds[g];
  }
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
    for (const IndependentRegions& g : FindOptimalRegions(predicate, oo).grasps) {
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

// The frame every planner runs in: the checked options, T_pn when
// @p partition (timed), then @p search with the arc certificates beside it
// (SearchAndCertify).
Plan RunPlanner(std::string_view method, const Object& object, double mu, const PlannerOptions& options, bool partition,
                const std::function<void(Plan&, const GraspPredicate&, GraspStream&)>& search) {
  const auto t0 = std::chrono::steady_clock::now();
  Plan plan = StartPlan(method, mu, options);
  if (partition) {
    plan.partition = ComputePartition(object, mu);
    plan.timings.partition = Seconds(t0);
  }
  if (options.max_grasps > 0) {
    const GraspPredicate predicate(object, mu, options.min_quality);
    SearchAndCertify(
        object, predicate, options, [&](GraspStream& stream) { search(plan, predicate, stream); }, plan);
  }
  plan.timings.total = Seconds(t0);
  return plan;
}

// The paper's method: T_pn, then Algorithm 2 on the cells of maximum C,
// each result certified; with a margin, the grasps that also pass it.
class PaperPlanner final : public RegionPlanner {
 public:
  std::string_view Name() const override { return "paper"; }
  Plan Run(const Object& object, double mu, const PlannerOptions& options) const override {
    return RunPlanner(
        Name(), object, mu, options, true, [&](Plan& plan, const GraspPredicate& predicate, GraspStream& stream) {
          RegionOptions ro;
          ro.max_cells = options.max_cells;
          // Every certified grasp, so that a margin can still leave max_grasps.
          ro.max_grasps = options.min_quality > 0.0 ? options.max_cells : options.max_grasps;
          std::vector<IndependentRegions> grasps = FindIndependentRegions(object, mu, *plan.partition, ro);
          if (options.min_quality > 0.0) {
            std::erase_if(grasps, [&](const IndependentRegions& g) {
              return !predicate.Certify(g.I, g.J, g.K).all_force_closure;
            });
          }
          if (static_cast<int>(grasps.size()) > options.max_grasps) {
            grasps.resize(static_cast<size_t>(options.max_grasps));
          }
          for (const IndependentRegions& g : grasps) stream.Publish(g);
        });
  }
};

// The branch and bound of optimal_regions.hpp.
class OptimalPlanner final : public RegionPlanner {
 public:
  std::string_view Name() const override { return "optimal"; }
  Plan Run(const Object& object, double mu, const PlannerOptions& options) const override {
    const bool partition = options.with_partition || options.max_grasps == 0;
    return RunPlanner(Name(), object, mu, options, partition,
                      [&](Plan& plan, const GraspPredicate& predicate, GraspStream& stream) {
                        OptimalRegionOptions oo;
                        oo.max_grasps = options.max_grasps;
                        oo.node_budget = options.node_budget;
                        oo.threads = options.threads;
                        if (object.size() > oo.exact_max_points) {
                          oo.seeds = CoarseSeeds(object, mu, options, oo.exact_max_points / 3);
                        }
                        oo.on_grasp = [&](const IndependentRegions& g) { stream.Publish(g); };
                        const OptimalRegions found = FindOptimalRegions(predicate, oo);
                        plan.upper_bound = found.upper_bound;
                        plan.nodes = found.nodes;
                      });
  }
};

}  // namespace

std::unique_ptr<RegionPlanner> MakeRegionPlanner(std::string_view method) {
  if (method == "optimal") return std::make_unique<OptimalPlanner>();
  if (method == "paper") return std::make_unique<PaperPlanner>();
  throw InputError("unknown planning method '" + std::string(method) + "' (known: optimal, paper)");
}

std::vector<std::string> RegionPlannerNames() { return {"optimal", "paper"}; }

const IndependentRegions* BestPlaceableGrasp(const std::vector<IndependentRegions>& grasps) {
  for (const IndependentRegions& g : grasps) {
    if (g.verified && g.arcs_certified) return &g;
  }
  return nullptr;
}

bool GraspsOverlap(const IndependentRegions& a, const IndependentRegions& b, int n) {
  return RegionsOverlap({a.I, a.J, a.K}, {b.I, b.J, b.K}, n);
}

}  // namespace trigrasp
