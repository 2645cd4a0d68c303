#include "trigrasp/sim/judge.hpp"

#include "trigrasp/planner/planar.hpp"
#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/sim/statistics.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace trigrasp::sim {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double Rate(long long k, long long n) { return n > 0 ? static_cast<double>(k) / static_cast<double>(n) : 0.0; }

bool FingersApart(const SimObject& object, const std::array<double, 3>& s, const ProtocolParams& params, double skin) {
  std::array<ContactGeometry, 3> g;
  for (int i = 0; i < 3; ++i)
    g[static_cast<size_t>(i)] = LocateContact(object, s[static_cast<size_t>(i)], params.finger_radius, skin);
  const double gap = 3.0 * 2.0 * (params.finger_radius + skin);
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      if ((g[static_cast<size_t>(i)].finger_centre_engine - g[static_cast<size_t>(j)].finger_centre_engine).norm() <
          gap)
        return false;
    }
  }
  return true;
}

}  // namespace

std::vector<Object> BuiltinJudgeObjects() {
  return {
      MakeEllipse(40, 1.0, 3.0),
      MakePolar(120, "star5", [](double t) { return 1.0 + 0.25 * std::cos(5.0 * t) + 0.08 * std::cos(2.0 * t + 1.0); }),
      MakePolar(96, "bean", [](double t) { return 1.0 + 0.18 * std::cos(2.0 * t) - 0.28 * std::pow(std::sin(t), 3); })};
}

const char* LabelName(Label label) {
  switch (label) {
    case Label::kClearFc: return "clear_fc";
    case Label::kMarginalFc: return "marginal_fc";
    case Label::kNotFc: return "not_fc";
    case Label::kUndecidable: return "undecidable";
  }
  return "?";
}

DiscTorqueCheck CheckDiscTorque(const Engine& engine, int sides, double mu, const ProtocolParams& params,
                                int bisections, double friction_error) {
  DiscTorqueCheck c;
  c.sides = sides;
  c.mu = mu;
  c.friction_error = friction_error;
  const SimObject disc = PrepareObject(MakeDisc(sides, 1.0));
  const double third = sides / 3.0;
  const std::array<double, 3> s = {1.5, 1.5 + third, 1.5 + 2.0 * third};
  const double skin = engine.Info().polygon_skin;
  const GraspSetup g = PrepareGrasp(disc, s, mu, params, skin, friction_error);
  c.grip_force = g.grip_force;
  double radius = 0.0;
  for (const auto& k : g.geometry) radius += -k.p_engine.dot(k.normal_engine) + skin;
  c.contact_radius = radius / 3.0;
  // The preload of a symmetric grasp is F along each normal.
  double force_sum = 0.0;
  for (double f : g.preload.magnitude) force_sum += f;
  c.predicted_torque = g.scene.mu * force_sum * c.contact_radius;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d d(0.0, 0.0, k == 0 ? 1.0 : -1.0);
    const double m = FindBreakingMagnitude(engine, disc, g, d, params, bisections);
    c.breaking_torque[static_cast<size_t>(k)] = m * g.grip_force * disc.radius_of_gyration;
    c.ratio[static_cast<size_t>(k)] = c.breaking_torque[static_cast<size_t>(k)] / c.predicted_torque;
  }
  c.pass = std::abs(c.ratio[0] - 1.0) <= c.tolerance && std::abs(c.ratio[1] - 1.0) <= c.tolerance;
  return c;
}

LabelledTrial RunLabelledTrial(const Engine& engine, const SimObject& object, const std::array<double, 3>& s, double mu,
                               const ProtocolParams& params, double clear_margin_deg) {
  LabelledTrial t;
  t.object = object.object.name;
  t.s = s;
  t.mu = mu;
  const GraspSetup g = PrepareGrasp(object, s, mu, params, engine.Info().polygon_skin);
  t.analytic_fc = g.analytic_fc;
  t.critical_mu = g.critical_mu;
  const double phi_star = std::isfinite(g.critical_mu) ? std::atan(g.critical_mu) : 0.5 * std::numbers::pi;
  t.margin_deg = (std::atan(mu) - phi_star) * kDeg;
  t.faceting_deg = g.local_faceting * kDeg;
  if (std::abs(t.margin_deg) < t.faceting_deg) {
    t.label = Label::kUndecidable;
  } else if (t.analytic_fc) {
    t.label = t.margin_deg >= clear_margin_deg ? Label::kClearFc : Label::kMarginalFc;
  } else {
    t.label = Label::kNotFc;
  }
  t.preload_equilibrium = g.preload.equilibrium;
  t.preload_margin = g.preload.min_margin;
  for (const auto& k : g.geometry) t.moved_out = t.moved_out || k.moved_out;
  t.verdict = RunTrial(engine, object, g, params);
  return t;
}

std::vector<std::array<double, 3>> SampleTriples(const SimObject& object, int count, std::uint64_t seed,
                                                 const ProtocolParams& params, double skin, bool at_samples) {
  std::mt19937_64 rng(seed);
  std::vector<std::array<double, 3>> out;
  for (long long attempt = 0; static_cast<int>(out.size()) < count && attempt < 1000LL * count + 1000; ++attempt) {
    std::array<double, 3> s{};
    for (double& x : s) {
      // UnitDraw (planar.hpp): the same triples on every standard library.
      x = PositionAtArc(object, Uniform01(rng) * object.arc_engine.back());
      if (at_samples) x = std::floor(x);
    }
    if (FingersApart(object, s, params, skin)) out.push_back(s);
  }
  return out;
}

void Confusion::Add(const LabelledTrial& t) { (t.verdict.held ? held : failed)[static_cast<size_t>(t.label)] += 1; }

std::vector<LabelledWork> DrawRandomWork(const std::vector<SimObject>& objects, const JudgeConfig& config, double skin,
                                         bool at_samples) {
  std::vector<LabelledWork> work;
  for (size_t o = 0; o < objects.size(); ++o) {
    const int count = at_samples ? config.vertex_triples_per_object : config.triples_per_object;
    for (const auto& s : SampleTriples(objects[o], count, TrialSeed(config.seed, at_samples ? 0x64 : 0x62, o),
                                       config.params, skin, at_samples)) {
      work.push_back({at_samples ? "vertex" : "random", o, s, config.mu});
    }
  }
  return work;
}

std::vector<LabelledWork> DrawThresholdWork(const std::vector<SimObject>& objects, const JudgeConfig& config,
                                            double skin) {
  std::vector<LabelledWork> work;
  for (size_t o = 0; o < objects.size(); ++o) {
    std::mt19937_64 rng(TrialSeed(config.seed, 0x63, o));
    int found = 0;
    for (int batch = 0; batch < 200 && found < config.threshold_triples_per_object; ++batch) {
      for (const auto& s : SampleTriples(objects[o], 16, rng(), config.params, skin)) {
        if (found >= config.threshold_triples_per_object) break;
        Triple contacts;
        for (int i = 0; i < 3; ++i) {
          contacts[static_cast<size_t>(i)] =
              ToContact(LocateContact(objects[o], s[static_cast<size_t>(i)], config.params.finger_radius, skin));
        }
        const double mu_star = CriticalFriction(contacts);
        if (mu_star >= config.threshold_mu_min && mu_star <= config.threshold_mu_max) {
          work.push_back({"threshold_double", o, s, 2.0 * mu_star});
          work.push_back({"threshold_half", o, s, 0.5 * mu_star});
          ++found;
        }
      }
    }
  }
  return work;
}

void SummarizeRandomTriples(RandomTriplesCheck& c, const JudgeConfig& config) {
  c.confusion = Confusion{};
  for (const auto& t : c.trials) c.confusion.Add(t);
  const auto& h = c.confusion.held;
  const auto& f = c.confusion.failed;
  const size_t clear = static_cast<size_t>(Label::kClearFc);
  const size_t notfc = static_cast<size_t>(Label::kNotFc);
  c.held_rate_clear_fc = Rate(h[clear], h[clear] + f[clear]);
  c.failed_rate_not_fc = Rate(f[notfc], h[notfc] + f[notfc]);
  c.pass = h[clear] + f[clear] > 0 && h[notfc] + f[notfc] > 0 && c.held_rate_clear_fc >= config.required_rate &&
           c.failed_rate_not_fc >= config.required_rate;
}

void SummarizeThreshold(ThresholdCheck& c, const JudgeConfig& config) {
  c.decided_double = c.held_double = c.decided_half = c.failed_half = c.undecidable = 0;
  for (size_t k = 0; k < c.at_double.size() && k < c.at_half.size(); ++k) {
    const auto& a = c.at_double[k];
    const auto& b = c.at_half[k];
    if (a.label == Label::kUndecidable || b.label == Label::kUndecidable) ++c.undecidable;
    if (a.label != Label::kUndecidable) {
      ++c.decided_double;
      c.held_double += a.verdict.held ? 1 : 0;
    }
    if (b.label != Label::kUndecidable) {
      ++c.decided_half;
      c.failed_half += b.verdict.held ? 0 : 1;
    }
  }
  c.held_rate_double = Rate(c.held_double, c.decided_double);
  c.failed_rate_half = Rate(c.failed_half, c.decided_half);
  c.pass = c.decided_double > 0 && c.decided_half > 0 && c.held_rate_double >= config.required_rate &&
           c.failed_rate_half >= config.required_rate;
}

namespace {

// Runs @p work in @p engine; false where a stop request left a trial unrun.
std::vector<char> RunWork(const Engine& engine, const std::vector<SimObject>& objects, const JudgeConfig& config,
                          const std::vector<LabelledWork>& work, std::vector<LabelledTrial>& trials,
                          const RunControl& control) {
  trials.resize(work.size());
  return ParallelFor(
      static_cast<long long>(work.size()), config.threads,
      [&](long long i, int) {
        const LabelledWork& w = work[static_cast<size_t>(i)];
        trials[static_cast<size_t>(i)] =
            RunLabelledTrial(engine, objects[w.object], w.s, w.mu, config.params, config.clear_margin_deg);
      },
      control);
}

}  // namespace

RandomTriplesCheck CheckRandomTriples(const Engine& engine, const std::vector<SimObject>& objects,
                                      const JudgeConfig& config, const RunControl& control, bool at_samples) {
  RandomTriplesCheck c;
  const auto work = DrawRandomWork(objects, config, engine.Info().polygon_skin, at_samples);
  std::vector<LabelledTrial> trials;
  const auto ran = RunWork(engine, objects, config, work, trials, control);
  for (size_t i = 0; i < ran.size(); ++i) {
    if (ran[i]) c.trials.push_back(trials[i]);
  }
  SummarizeRandomTriples(c, config);
  return c;
}

ThresholdCheck CheckFrictionThreshold(const Engine& engine, const std::vector<SimObject>& objects,
                                      const JudgeConfig& config, const RunControl& control) {
  ThresholdCheck c;
  const auto work = DrawThresholdWork(objects, config, engine.Info().polygon_skin);
  std::vector<LabelledTrial> trials;
  const auto ran = RunWork(engine, objects, config, work, trials, control);
  // A pair is kept whole or dropped whole.
  for (size_t k = 0; k + 1 < work.size(); k += 2) {
    if (!ran[k] || !ran[k + 1]) continue;
    c.at_double.push_back(trials[k]);
    c.at_half.push_back(trials[k + 1]);
  }
  SummarizeThreshold(c, config);
  return c;
}

}  // namespace trigrasp::sim
