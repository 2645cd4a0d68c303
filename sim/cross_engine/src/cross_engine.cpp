#include "trigrasp/sim_cross/cross_engine.hpp"

#include "trigrasp/sim/statistics.hpp"
#include "trigrasp/support/text.hpp"

#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <tuple>

namespace trigrasp::sim {
namespace {

using Key = std::tuple<std::string, double, double, double>;

}  // namespace

Agreement ComputeAgreement(const std::vector<PairedTrial>& trials) {
  Agreement a;
  for (const auto& t : trials) {
    ++a.trials;
    a.agree += t.agree ? 1 : 0;
    if (t.label != LabelName(Label::kUndecidable)) {
      ++a.decidable;
      a.decidable_agree += t.agree ? 1 : 0;
    }
  }
  a.rate = a.trials > 0 ? static_cast<double>(a.agree) / static_cast<double>(a.trials) : 0.0;
  a.decidable_rate = a.decidable > 0 ? static_cast<double>(a.decidable_agree) / static_cast<double>(a.decidable) : 0.0;
  return a;
}

std::vector<PairedTrial> PairLabelled(const std::string& set, const std::vector<LabelledTrial>& first,
                                      const std::vector<LabelledTrial>& second, long long& unpaired) {
  std::map<Key, const LabelledTrial*> by_key;
  for (const auto& t : second) by_key.emplace(Key{t.object, t.s[0], t.s[1], t.s[2]}, &t);
  std::vector<PairedTrial> out;
  long long matched = 0;
  for (const auto& a : first) {
    const auto it = by_key.find(Key{a.object, a.s[0], a.s[1], a.s[2]});
    if (it == by_key.end()) {
      ++unpaired;
      continue;
    }
    ++matched;
    const LabelledTrial& b = *it->second;
    PairedTrial p;
    p.set = set;
    p.object = a.object;
    p.s = a.s;
    p.analytic_fc = a.analytic_fc;
    p.label = LabelName(a.label);
    p.margin_deg = a.margin_deg;
    p.faceting_deg = std::max(a.faceting_deg, b.faceting_deg);
    p.moved_out = a.moved_out || b.moved_out;
    p.verdict = {a.verdict, b.verdict};
    p.mu = {a.mu, b.mu};
    p.agree = a.verdict.held == b.verdict.held;
    out.push_back(std::move(p));
  }
  unpaired += static_cast<long long>(second.size()) - matched;
  return out;
}

std::vector<PairedTrial> PairValidation(const std::string& object, double mu, const ValidationResult& first,
                                        const ValidationResult& second, long long& unpaired) {
  std::vector<PairedTrial> out;
  auto pair_arm = [&](const std::vector<ValidationTrial>& a, const std::vector<ValidationTrial>& b, const char* set) {
    std::map<long long, const ValidationTrial*> by_index;
    for (const auto& t : b) by_index.emplace(t.index, &t);
    long long matched = 0;
    for (const auto& ta : a) {
      const auto it = by_index.find(ta.index);
      if (it == by_index.end() || it->second->s != ta.s) {
        ++unpaired;
        continue;
      }
      ++matched;
      const ValidationTrial& tb = *it->second;
      PairedTrial p;
      p.set = set;
      p.object = object;
      p.s = ta.s;
      p.analytic_fc = ta.analytic_fc;
      p.verdict = {ta.verdict, tb.verdict};
      p.mu = {mu, mu};
      p.agree = ta.verdict.held == tb.verdict.held;
      out.push_back(std::move(p));
    }
    unpaired += static_cast<long long>(b.size()) - matched;
  };
  pair_arm(first.regions, second.regions, "validate_regions");
  pair_arm(first.baseline, second.baseline, "validate_baseline");
  return out;
}

std::string ExplainDisagreement(const PairedTrial& t, const std::array<std::string, 2>& names,
                                double max_displacement_object) {
  if (t.agree) return "";
  const int held = t.verdict[0].held ? 0 : 1;
  const int failed = 1 - held;
  const TrialVerdict& f = t.verdict[static_cast<size_t>(failed)];
  const TrialVerdict& h = t.verdict[static_cast<size_t>(held)];
  std::vector<std::string> why;
  if (t.mu[0] != t.mu[1]) {
    why.push_back("the engines simulated different mu (" + Fixed(t.mu[0], 4) + " vs " + Fixed(t.mu[1], 4) +
                  ": mu* was computed with each engine's skin)");
  }
  if (t.label == LabelName(Label::kUndecidable)) {
    why.push_back("friction margin " + Fixed(t.margin_deg, 2) + " deg is below the local faceting " +
                  Fixed(t.faceting_deg, 2) +
                  " deg: the normal at the vertex decides, and Box2D's 0.01 skin rounds vertices where "
                  "Bullet's 0.001 margin does not");
  } else if (t.label == LabelName(Label::kMarginalFc)) {
    why.push_back("marginal force closure (friction margin " + Fixed(t.margin_deg, 2) +
                  " deg): near the cone edge the solvers' friction limits decide");
  } else if (!t.label.empty() && std::abs(t.margin_deg) < 5.0) {
    why.push_back("near the friction threshold (margin " + Fixed(t.margin_deg, 2) + " deg)");
  }
  if (t.moved_out) why.emplace_back("a finger sits in a concave corner, where the contact depends on the skin");
  if (!t.analytic_fc && h.held) {
    why.push_back("not force closure, yet " + names[static_cast<size_t>(held)] +
                  " kept the object within the thresholds for the whole run (max displacement " +
                  Fixed(h.max_displacement, 4) + ", threshold " + Fixed(max_displacement_object, 4) +
                  "): the escape was slower than the trial");
  }
  if (!f.undisturbed_held && f.held_directions == 0) {
    why.push_back(names[static_cast<size_t>(failed)] + " lost the grasp already while settling (undisturbed run)");
  } else if (f.directions - f.held_directions <= 3) {
    why.push_back(names[static_cast<size_t>(failed)] + " failed only " +
                  std::to_string(f.directions - f.held_directions) + " of " + std::to_string(f.directions) +
                  " directions: a borderline disturbance");
  }
  if (h.max_displacement > 0.5 * max_displacement_object) {
    why.push_back(names[static_cast<size_t>(held)] + " held with a displacement of " +
                  Fixed(h.max_displacement / max_displacement_object, 2) + " of the threshold");
  }
  if (why.empty()) why.emplace_back("no recorded cause: replay it");
  std::string s = names[static_cast<size_t>(held)] + " held, " + names[static_cast<size_t>(failed)] + " failed (" +
                  std::to_string(f.held_directions) + "/" + std::to_string(f.directions) + " directions): ";
  for (size_t k = 0; k < why.size(); ++k) s += (k ? "; " : "") + why[k];
  return s;
}

std::string DisagreementCause(const PairedTrial& t) {
  if (t.agree) return "";
  const TrialVerdict& f = t.verdict[t.verdict[0].held ? 1 : 0];
  const bool lost_settling = !f.undisturbed_held && f.held_directions == 0;
  if (t.label == LabelName(Label::kUndecidable)) return "undecidable: friction margin below the vertex faceting";
  if (t.label == LabelName(Label::kMarginalFc)) return "marginal force closure";
  if (t.moved_out) return "finger in a concave corner";
  if (!lost_settling && f.directions - f.held_directions <= 3) return "borderline disturbance (few directions)";
  if (lost_settling) return "lost while settling";
  return "other";
}

std::vector<LabelledWork> DrawLabelledWork(const std::vector<SimObject>& objects, const JudgeConfig& config,
                                           double skin) {
  std::vector<LabelledWork> work = DrawRandomWork(objects, config, skin, false);
  const std::vector<LabelledWork> vertex = DrawRandomWork(objects, config, skin, true);
  const std::vector<LabelledWork> threshold = DrawThresholdWork(objects, config, skin);
  work.insert(work.end(), vertex.begin(), vertex.end());
  work.insert(work.end(), threshold.begin(), threshold.end());
  return work;
}

CrossJudge RunCrossJudge(const std::array<const Engine*, 2>& engines, const std::vector<SimObject>& objects,
                         const JudgeConfig& config, const std::vector<LabelledWork>& work, const RunControl& control) {
  CrossJudge c;
  for (int e = 0; e < 2; ++e) {
    EngineJudge& j = c.judge[static_cast<std::size_t>(e)];
    const EngineInfo info = engines[static_cast<std::size_t>(e)]->Info();
    j.engine = info.name;
    j.version = info.version;
    j.polygon_skin = info.polygon_skin;
    j.disc = CheckDiscTorque(*engines[static_cast<std::size_t>(e)], config.disc_sides, config.disc_mu, config.params);
  }
  const long long n = static_cast<long long>(work.size());
  std::vector<std::array<LabelledTrial, 2>> trials(work.size());
  const auto ran = ParallelFor(
      2 * n, config.threads,
      [&](long long i, int) {
        const LabelledWork& w = work[static_cast<std::size_t>(i / 2)];
        trials[static_cast<std::size_t>(i / 2)][static_cast<std::size_t>(i % 2)] =
            RunLabelledTrial(*engines[static_cast<std::size_t>(i % 2)], objects[w.object], w.s, w.mu, config.params,
                             config.clear_margin_deg);
      },
      control);
  // The friction-threshold pair is dropped whole when either half did not run.
  std::map<std::pair<std::size_t, std::array<double, 3>>, bool> threshold_ran;
  for (std::size_t k = 0; k < work.size(); ++k) {
    if (work[k].set.rfind("threshold", 0) != 0) continue;
    const bool done = ran[2 * k] && ran[2 * k + 1];
    auto [it, fresh] = threshold_ran.emplace(std::pair{work[k].object, work[k].s}, done);
    if (!fresh) it->second = it->second && done;
  }
  for (std::size_t k = 0; k < work.size(); ++k) {
    const LabelledWork& w = work[k];
    const bool threshold = w.set.rfind("threshold", 0) == 0;
    if (!ran[2 * k] || !ran[2 * k + 1]) continue;
    if (threshold && !threshold_ran[{w.object, w.s}]) continue;
    for (int e = 0; e < 2; ++e) {
      EngineJudge& j = c.judge[static_cast<std::size_t>(e)];
      const LabelledTrial& t = trials[k][static_cast<std::size_t>(e)];
      if (w.set == "random") {
        j.random.trials.push_back(t);
      } else if (w.set == "vertex") {
        j.vertex.trials.push_back(t);
      } else {
        (w.set == "threshold_double" ? j.threshold.at_double : j.threshold.at_half).push_back(t);
      }
    }
    long long ignored = 0;
    auto paired = PairLabelled(w.set, {trials[k][0]}, {trials[k][1]}, ignored);
    for (auto& p : paired) {
      // Both engines ran the same (s, mu); the label is the first engine's.
      (w.set == "vertex" ? c.vertex : c.labelled).push_back(std::move(p));
    }
  }
  for (EngineJudge& j : c.judge) {
    SummarizeRandomTriples(j.random, config);
    SummarizeRandomTriples(j.vertex, config);
    SummarizeThreshold(j.threshold, config);
  }
  return c;
}

}  // namespace trigrasp::sim
