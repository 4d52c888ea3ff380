#include "pushgrasp/learning/compare.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <stdexcept>

namespace pushgrasp::learning {

int modalOutcome(const PushModel& m, int canonical, int part) {
  int best = 0;
  for (int o = 1; o < kOutcomes; ++o)
    if (m.count(canonical, part, o) > m.count(canonical, part, best)) best = o;
  return best;
}

double rowTotalVariation(const PushModel& a, const PushModel& b, int canonical, int part) {
  const double na = a.trials(12 * canonical, part), nb = b.trials(12 * canonical, part);
  if (na <= 0 || nb <= 0) return 1.0;
  double sum = 0;
  for (int o = 0; o < kOutcomes; ++o) sum += std::abs(a.count(canonical, part, o) / na - b.count(canonical, part, o) / nb);
  return 0.5 * sum;
}

Comparison comparePushModels(const PushModel& a, const PushModel& b) {
  const auto da = a.dims(), db = b.dims();
  if (a.parts() != b.parts() || std::abs(da.x - db.x) > 1e-9 || std::abs(da.y - db.y) > 1e-9 ||
      std::abs(da.z - db.z) > 1e-9)
    throw std::invalid_argument("compare: the models are of different objects");
  Comparison out;
  for (int c = 0; c < kCanonical; ++c) {
    for (int p = 0; p < a.parts(); ++p) {
      const double na = a.trials(12 * c, p), nb = b.trials(12 * c, p);
      if (na <= 0 || nb <= 0) continue;
      RowComparison r;
      r.ori = 12 * c;
      r.part = p;
      r.trials_a = na;
      r.trials_b = nb;
      r.tv = rowTotalVariation(a, b, c, p);
      r.modal_a = modalOutcome(a, c, p);
      r.modal_b = modalOutcome(b, c, p);
      r.modal_agree = r.modal_a == r.modal_b;
      out.rows.push_back(r);
    }
  }
  if (!out.rows.empty()) {
    double agree = 0, tv = 0;
    for (const auto& r : out.rows) {
      agree += r.modal_agree ? 1 : 0;
      tv += r.tv;
    }
    out.modal_agreement = agree / double(out.rows.size());
    out.mean_tv = tv / double(out.rows.size());
  }
  return out;
}

namespace {

/// Mean TV between `n` outcomes drawn from row (c, part)'s empirical distribution and that
/// distribution, over `draws` draws.
double samplingTv(const PushModel& m, int c, int part, int n, int draws, std::mt19937_64& rng) {
  const double total = m.trials(12 * c, part);
  std::vector<int> outcomes;
  std::vector<double> p, cum;
  for (int o = 0; o < kOutcomes; ++o)
    if (const double k = m.count(c, part, o); k > 0) {
      outcomes.push_back(o);
      p.push_back(k / total);
      cum.push_back((cum.empty() ? 0.0 : cum.back()) + k / total);
    }
  std::vector<int> hits(outcomes.size());
  double sum = 0;
  for (int d = 0; d < draws; ++d) {
    std::fill(hits.begin(), hits.end(), 0);
    for (int i = 0; i < n; ++i) {
      const double u = std::uniform_real_distribution<double>(0.0, cum.back())(rng);
      const auto k = static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), u) - cum.begin());
      ++hits[std::min(k, hits.size() - 1)];
    }
    double tv = 0;
    for (std::size_t k = 0; k < hits.size(); ++k) tv += std::abs(hits[k] / double(n) - p[k]);
    sum += 0.5 * tv;  // outcomes the row never saw are never drawn: they add nothing
  }
  return sum / draws;
}

}  // namespace

ExperienceComparison compareWithExperience(const PushModel& model, const GraspModel* grasp,
                                           const std::vector<Experience>& outcomes, std::uint64_t seed) {
  // the outcomes counted as the learner counts them (weight 1, no prior)
  PushModel counted(model.dims(), model.D(), 0.0);
  GraspModel grasps(model.dims(), model.D(), 1, 1);
  const ExperienceSettings one{1.0, 1.0};
  ExperienceComparison out;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const ExperienceResult r = applyExperience(counted, &grasps, outcomes[i], one);
    if (!r.learned())
      throw std::invalid_argument("outcome " + std::to_string(i + 1) + " (" + experienceStatusName(r.status) +
                                  "): " + r.reason);
    (outcomes[i].kind == Experience::Kind::Push ? out.push_outcomes : out.grasp_outcomes) += 1;
  }
  if (out.push_outcomes + out.grasp_outcomes == 0) throw std::invalid_argument("no executed push or grasp outcome");
  out.push = comparePushModels(model, counted);
  std::mt19937_64 rng(seed);
  double tv = 0, floor = 0, weight = 0;
  for (const RowComparison& r : out.push.rows) {
    const double f = samplingTv(model, r.ori / 12, r.part, static_cast<int>(std::lround(r.trials_b)), 200, rng);
    out.row_sampling_tv.push_back(f);
    tv += r.trials_b * r.tv;
    floor += r.trials_b * f;
    weight += r.trials_b;
  }
  if (weight > 0) {
    out.weighted_tv = tv / weight;
    out.sampling_tv = floor / weight;
  }
  for (int c = 0; c < kCanonical; ++c)
    for (int p = 0; p < model.parts(); ++p)
      if (counted.trials(12 * c, p) > 0 && model.trials(12 * c, p) <= 0) ++out.push_rows_unobserved;
  if (grasp && grasp->parts() == model.parts()) {
    double err = 0, n = 0;
    for (int c = 0; c < kCanonical; ++c)
      for (int p = 0; p < model.parts(); ++p)
        for (int roll = 0; roll < 4; ++roll) {
          const double k = grasps.trials(12 * c, p, roll);
          if (k <= 0) continue;
          GraspRowComparison g;
          g.ori = 12 * c;
          g.part = p;
          g.roll = roll;
          g.outcomes = k;
          g.observed = grasps.successes(c, p, roll) / k;
          g.model = grasp->probability(12 * c, p, roll);
          err += k * std::abs(g.observed - g.model);
          n += k;
          out.grasp.push_back(g);
        }
    if (n > 0) out.grasp_error = err / n;
  }
  return out;
}

}  // namespace pushgrasp::learning
