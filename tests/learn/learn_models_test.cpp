// Whole-model physics checks (issue 4): Bullet and ODE agree on the SSL push model, and a row
// derived by rotation (section V-A) equals a direct simulation at that yaw within sampling error.

#include "pushgrasp/learning/compare.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/physics/runner.hpp"
#include "pushgrasp/physics/trials.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

using namespace pushgrasp;

namespace {

struct Fixture {
  core::Config cfg = core::loadConfig(std::filesystem::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml");
  physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}

using Histogram = std::map<int, double>;  // outcome index -> frequency

double tv(const Histogram& a, const Histogram& b) {
  double s = 0;
  for (const auto& [o, p] : a) s += std::abs(p - (b.count(o) ? b.at(o) : 0.0));
  for (const auto& [o, p] : b)
    if (!a.count(o)) s += p;
  return s / 2;
}

}  // namespace

// The figure: at least 80 % of the SSL rows must have the same most likely outcome in both
// engines (20 trials per row). Measured: 100 % for seeds 1-3 at 20 and 40 trials (mean TV
// 0.09-0.10). Most rows are near-deterministic (a slide into the next cell, or a topple), so a
// systematic difference (friction, contact or toppling model) would break many of them; 80 %
// leaves room for rows whose two most likely outcomes nearly tie and can swap by sampling.
TEST_CASE("Bullet and ODE agree on the most likely outcome for most rows of the SSL push model", "[physics][slow]") {
  const auto& f = fixture();
  const auto& ssl = f.cfg.object(core::ObjectClass::SSL);
  physics::RunOptions opt;
  opt.seed = 21;
  opt.threads = 2;
  opt.trials = 20;
  const auto bullet = physics::learnPushModel(ssl, f.cfg.table, f.learner, physics::Engine::Bullet, opt);
  const auto ode = physics::learnPushModel(ssl, f.cfg.table, f.learner, physics::Engine::Ode, opt);
  const auto c = learning::comparePushModels(bullet, ode);
  INFO("rows " << c.rows.size() << " modal agreement " << c.modal_agreement << " mean TV " << c.mean_tv);
  CHECK(c.rows.size() == 56);  // 6 canonical orientations x pushable parts of the SSL box
  CHECK(c.modal_agreement >= 0.8);
  CHECK(c.mean_tv <= 0.25);
}

// A row at yaw k*30 deg is the canonical row turned (section V-A). Here it is checked against a
// direct simulation with the object turned (other seeds): the TV between the derived row and the
// direct one must be within sampling error, i.e. not above the 99th percentile of the TV under a
// permutation test of the pooled samples (p >= 0.01), and the most likely outcomes must appear
// in both.
TEST_CASE("a derived push row equals a direct simulation at that yaw within sampling error", "[physics][slow]") {
  const auto& f = fixture();
  const auto& ssl = f.cfg.object(core::ObjectClass::SSL);
  const auto parts = core::objectParts(ssl.dims, f.cfg.table.D_m);
  const int n = 60;
  for (const auto engine : {physics::Engine::Bullet, physics::Engine::Ode}) {
    for (const auto& [canonical, part] : std::vector<std::pair<int, int>>{{36, 0}, {12, 0}}) {
      // the canonical row (yaw 0), as the learner makes it
      learning::PushModel model(ssl.dims, f.cfg.table.D_m, f.learner.prior.push_alpha);
      auto scene = physics::makeScene(engine, physics::makeSceneSpec(ssl, f.learner), f.learner.engine_settings);
      for (int i = 0; i < n; ++i) {
        auto rng = physics::trialRng(100, std::uint64_t(i));
        const auto t = physics::samplePushTrial(parts[std::size_t(part)], canonical, f.learner.push, rng);
        const auto r = physics::runPushTrial(*scene, ssl.dims, parts, t, f.learner.push, f.cfg.table.push_length_m);
        if (r.status == physics::PushStatus::Ok) model.add(canonical, part, r.outcome.cell, r.outcome.ori);
      }
      std::vector<std::pair<int, double>> canon;
      const double L = model.trials(canonical, part);
      for (int o = 0; o < learning::kOutcomes; ++o)
        if (model.count(canonical / 12, part, o) > 0) canon.emplace_back(o, model.count(canonical / 12, part, o) / L);

      for (const int k : {1, 3}) {
        const int ori = core::rotateYaw(canonical, k);
        // derived row: the model queried at the turned orientation
        Histogram derived;
        for (const auto& [o, p] : canon) {
          const double q = model.probability(ori, part, o / 72, o % 72);
          const double prior = f.learner.prior.push_alpha / (L + learning::kOutcomes * f.learner.prior.push_alpha);
          derived[o] = (q - prior) * (L + learning::kOutcomes * f.learner.prior.push_alpha) / L;  // back to frequency
        }
        // direct simulation with the object turned by k*30 deg, other seeds
        Histogram direct;
        int counted = 0;
        std::vector<int> outcomes;
        for (int i = 0; i < n; ++i) {
          auto rng = physics::trialRng(200 + std::uint64_t(k), std::uint64_t(i));
          const auto t = physics::samplePushTrial(parts[std::size_t(part)], ori, f.learner.push, rng);
          const auto r = physics::runPushTrial(*scene, ssl.dims, parts, t, f.learner.push, f.cfg.table.push_length_m);
          if (r.status != physics::PushStatus::Ok) continue;
          outcomes.push_back(learning::outcomeIndex(r.outcome.cell, r.outcome.ori));
          ++counted;
        }
        for (const int o : outcomes) direct[o] += 1.0 / counted;
        const auto modal = [](const Histogram& h) {
          return std::max_element(h.begin(), h.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
        };
        const double d = tv(derived, direct);
        // sampling error: permutation test on the pooled outcomes (canonical sample + direct)
        std::vector<int> pooled = outcomes;
        for (const auto& [o, p] : canon)
          for (int c = 0; c < int(std::lround(p * L)); ++c) pooled.push_back(o);
        std::mt19937_64 perm(7);
        std::vector<double> null_tv;
        for (int b = 0; b < 200; ++b) {
          for (std::size_t i = pooled.size() - 1; i > 0; --i)
            std::swap(pooled[i], pooled[std::size_t(perm() % (i + 1))]);
          Histogram h1, h2;
          const std::size_t split = outcomes.size();
          for (std::size_t i = 0; i < pooled.size(); ++i) {
            if (i < split) h1[pooled[i]] += 1.0 / double(split);
            else h2[pooled[i]] += 1.0 / double(pooled.size() - split);
          }
          null_tv.push_back(tv(h1, h2));
        }
        std::sort(null_tv.begin(), null_tv.end());
        const double bound = null_tv[197] + 1e-12;  // 99th percentile: p >= 0.01
        INFO(physics::engineName(engine) << " row " << canonical << "," << part << " yaw " << 30 * k << " deg: TV "
                                         << d << " bound " << bound << " modal " << modal(derived) << " vs " << modal(direct));
        CHECK(counted >= n - 2);
        CHECK(d <= bound);
        CHECK(direct.count(modal(derived)) == 1);
        CHECK(derived.at(modal(direct)) > 0);
      }
    }
  }
}
