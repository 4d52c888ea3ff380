#include "pushgrasp/physics/runner.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/physics/trials.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace pushgrasp::physics {
namespace {

int trialsPerRow(int opt, int cfg) { return opt > 0 ? opt : cfg; }

void checkOptions(const RunOptions& opt) {
  if (opt.threads < 1) throw std::invalid_argument("threads: expected >= 1, got " + std::to_string(opt.threads));
  if (opt.shard.n < 1 || opt.shard.k < 0 || opt.shard.k >= opt.shard.n)
    throw std::invalid_argument("shard: expected K/N with 0 <= K < N, got " + std::to_string(opt.shard.k) + "/" +
                                std::to_string(opt.shard.n));
}

// the trial indices of this shard: rows in a fixed order, trial i of the run belongs to shard i mod N
std::vector<std::int64_t> jobs(int rows, const std::vector<bool>& active, int per_row, const core::Shard& shard) {
  std::vector<std::int64_t> out;
  for (int r = 0; r < rows; ++r) {
    if (!active[std::size_t(r)]) continue;
    for (int k = 0; k < per_row; ++k) {
      const std::int64_t i = std::int64_t(r) * per_row + k;
      if (i % shard.n == shard.k) out.push_back(i);
    }
  }
  return out;
}

// runs fn(scene, job) for every job on `threads` threads, one scene per thread
template <class Result, class Fn>
std::vector<Result> runParallel(const std::vector<std::int64_t>& todo, int threads, Engine engine,
                                const SceneSpec& spec, const EngineSettings& es,
                                const std::function<void(std::int64_t)>& progress, Fn fn) {
  std::vector<Result> results(todo.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    try {
      auto scene = makeScene(engine, spec, es);
      std::int64_t pending = 0;
      for (std::size_t j; (j = next.fetch_add(1)) < todo.size();) {
        results[j] = fn(*scene, todo[j]);
        if (progress && ++pending == 16) {
          progress(pending);
          pending = 0;
        }
      }
      if (progress && pending) progress(pending);
    } catch (...) {
      std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      next = todo.size();
    }
  };
  const int n = std::max(1, std::min<int>(threads, int(todo.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

void fillProvenance(learning::ModelProvenance& p, Engine engine, const LearnerConfig& cfg,
                    const core::ObjectSpec& object, const RunOptions& opt) {
  p.engine = engineName(engine);
  // the learner settings and the object's physical properties decide the model
  p.config_hash = core::hashHex(cfg.hash + "|" + object.name + "|" + std::to_string(object.dims.x) + "," +
                                std::to_string(object.dims.y) + "," + std::to_string(object.dims.z) + "|" +
                                std::to_string(object.mass_kg) + "|" + std::to_string(object.friction));
  p.seed = opt.seed;
  p.shard_k = opt.shard.k;
  p.shard_n = opt.shard.n;
}

}  // namespace

std::int64_t pushTrialCount(const core::ObjectSpec& object, const core::TableConfig& table,
                            const LearnerConfig& cfg, const RunOptions& opt) {
  checkOptions(opt);
  const learning::PushModel model(object.dims, table.D_m, cfg.prior.push_alpha);
  const int parts = model.parts();
  std::vector<bool> active(std::size_t(learning::kCanonical * parts));
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < parts; ++p) active[std::size_t(c * parts + p)] = model.pushable(12 * c, p);
  return std::int64_t(jobs(int(active.size()), active, trialsPerRow(opt.trials, cfg.push.trials_per_part), opt.shard).size());
}

learning::PushModel learnPushModel(const core::ObjectSpec& object, const core::TableConfig& table,
                                   const LearnerConfig& cfg, Engine engine, const RunOptions& opt,
                                   RunStats* stats) {
  checkOptions(opt);
  const auto t0 = std::chrono::steady_clock::now();
  learning::PushModel model(object.dims, table.D_m, cfg.prior.push_alpha);
  fillProvenance(model.provenance, engine, cfg, object, opt);
  const auto parts = core::objectParts(object.dims, table.D_m);
  const int P = model.parts();
  const int per_row = trialsPerRow(opt.trials, cfg.push.trials_per_part);

  // rows: six canonical orientations x pushable parts
  std::vector<bool> active(std::size_t(learning::kCanonical * P));
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < P; ++p) active[std::size_t(c * P + p)] = model.pushable(12 * c, p);
  const auto todo = jobs(int(active.size()), active, per_row, opt.shard);

  const SceneSpec spec = makeSceneSpec(object, cfg);
  const auto results = runParallel<PushResult>(
      todo, opt.threads, engine, spec, cfg.engine_settings, opt.progress, [&](Scene& scene, std::int64_t i) {
        const int row = int(i / per_row);
        const int ori = 12 * (row / P), part = row % P;
        auto rng = trialRng(opt.seed, std::uint64_t(i));
        const PushTrial trial = samplePushTrial(parts[std::size_t(part)], ori, cfg.push, rng);
        return runPushTrial(scene, object.dims, parts, trial, cfg.push, table.push_length_m);
      });

  // counts in trial order (the same for any thread count)
  RunStats st;
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const auto& r = results[j];
    const int row = int(todo[j] / per_row);
    ++st.trials;
    st.steps += r.steps;
    if (r.status == PushStatus::FellOff) ++st.fell_off;
    if (r.status == PushStatus::Unsettled) ++st.unsettled;
    if (r.status != PushStatus::Ok) continue;
    if (r.toppled) ++st.toppled;
    model.add(12 * (row / P), row % P, r.outcome.cell, r.outcome.ori);
    ++st.counted;
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return model;
}

std::int64_t graspTrialCount(const core::ObjectSpec& object, const core::TableConfig& table,
                             const LearnerConfig& cfg, const RunOptions& opt) {
  checkOptions(opt);
  const int P = int(core::objectParts(object.dims, table.D_m).size());
  std::vector<bool> active(std::size_t(learning::kCanonical * P * 4), true);
  return std::int64_t(jobs(int(active.size()), active, trialsPerRow(opt.trials, cfg.grasp.trials_per_roll), opt.shard).size());
}

learning::GraspModel learnGraspModel(const core::ObjectSpec& object, const core::TableConfig& table,
                                     const LearnerConfig& cfg, Engine engine, const RunOptions& opt,
                                     RunStats* stats) {
  checkOptions(opt);
  const auto t0 = std::chrono::steady_clock::now();
  learning::GraspModel model(object.dims, table.D_m, cfg.prior.grasp_a, cfg.prior.grasp_b);
  fillProvenance(model.provenance, engine, cfg, object, opt);
  const auto parts = core::objectParts(object.dims, table.D_m);
  const int P = int(parts.size());
  const int per_row = trialsPerRow(opt.trials, cfg.grasp.trials_per_roll);
  // rows: six canonical orientations x parts x 4 rolls
  std::vector<bool> active(std::size_t(learning::kCanonical * P * 4), true);
  const auto todo = jobs(int(active.size()), active, per_row, opt.shard);

  const SceneSpec spec = makeSceneSpec(object, cfg);
  const auto results = runParallel<GraspResult>(
      todo, opt.threads, engine, spec, cfg.engine_settings, opt.progress, [&](Scene& scene, std::int64_t i) {
        const int row = int(i / per_row);
        const int roll = row % 4, part = (row / 4) % P, ori = 12 * (row / 4 / P);
        auto rng = trialRng(opt.seed, std::uint64_t(i));
        const GraspTrial trial = sampleGraspTrial(parts[std::size_t(part)], ori, roll, cfg.grasp, rng);
        return runGraspTrial(scene, object.dims, parts, trial, cfg.grasp);
      });

  RunStats st;
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const auto& r = results[j];
    const int row = int(todo[j] / per_row);
    ++st.trials;
    ++st.counted;
    st.steps += r.steps;
    if (r.status == GraspStatus::Infeasible) ++st.infeasible;
    if (r.success()) ++st.successes;
    model.add(12 * (row / 4 / P), (row / 4) % P, row % 4, r.success());
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return model;
}

}  // namespace pushgrasp::physics
