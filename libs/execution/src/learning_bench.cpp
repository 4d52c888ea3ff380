#include "pushgrasp/execution/learning_bench.hpp"
#include "pushgrasp/execution/plan_source.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/learning/compare.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

namespace pushgrasp::execution {
namespace {

/// Plans in this process with the learner's current models: a planner is rebuilt with the
/// models as they are after each learned outcome (what the planner service does when the
/// learner publishes an updated model).
class LearningPlanSource : public PlanSource {
 public:
  LearningPlanSource(const core::Config& config, const reachability::ReachMap& map, core::ObjectClass cls,
                     const learning::PushModel& push, const learning::GraspModel* grasp, planning::PlannerConfig planner)
      : config_(config), map_(map), cls_(cls), push_(push), grasp_(grasp), planner_(std::move(planner)) {}
  void modelsChanged() { inner_.reset(); }
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string& why) override {
    if (!inner_) {
      std::map<core::ObjectClass, learning::PushModel> push{{cls_, push_}};
      std::map<core::ObjectClass, learning::GraspModel> grasp;
      if (grasp_) grasp.emplace(cls_, *grasp_);
      inner_ = std::make_unique<LocalPlanSource>(config_, map_, std::move(push), std::move(grasp), planner_);
    }
    return inner_->plan(request, why);
  }

 private:
  const core::Config& config_;
  const reachability::ReachMap& map_;
  core::ObjectClass cls_;
  const learning::PushModel& push_;
  const learning::GraspModel* grasp_;
  planning::PlannerConfig planner_;
  std::unique_ptr<LocalPlanSource> inner_;
};

std::size_t rowOf(const learning::PushModel& m, int ori, int part) {
  return static_cast<std::size_t>(core::canonicalOf(ori) / core::kYawSteps) * m.parts() + part;
}

}  // namespace

double weightedTv(const learning::PushModel& m, const learning::PushModel& world, const std::vector<double>& visits) {
  double sum = 0, weight = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < m.parts(); ++p) {
      const double w = visits[static_cast<std::size_t>(c) * m.parts() + p];
      if (w <= 0) continue;
      sum += w * learning::rowTotalVariation(m, world, c, p);
      weight += w;
    }
  return weight > 0 ? sum / weight : 0.0;
}

double weightedGraspError(const learning::GraspModel& m, const learning::GraspModel& world,
                          const std::vector<double>& visits) {
  double sum = 0, weight = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < m.parts(); ++p)
      for (int roll = 0; roll < 4; ++roll) {
        const double w = visits[(static_cast<std::size_t>(c) * m.parts() + p) * 4 + roll];
        if (w <= 0) continue;
        sum += w * std::abs(m.probability(12 * c, p, roll) - world.probability(12 * c, p, roll));
        weight += w;
      }
  return weight > 0 ? sum / weight : -1.0;
}

int learningTaskCase(int i) { return i % 4 == 0 ? 1 + (i / 4) % 2 : 0; }

std::vector<BenchCase> learningTaskSequence(int tasks, std::uint64_t seed, const core::ObjectDims& dims,
                                            const core::TableConfig& table) {
  const std::vector<BenchCase> table4 = table4Cases();
  const int n_table4 = (tasks + 3) / 4;
  const std::vector<BenchCase> random = randomLyingBoxTasks(tasks - n_table4, seed, dims, table);
  std::vector<BenchCase> out;
  out.reserve(static_cast<std::size_t>(tasks));
  std::size_t r = 0;
  for (int i = 0; i < tasks; ++i)
    out.push_back(learningTaskCase(i) > 0 ? table4[static_cast<std::size_t>(learningTaskCase(i) - 1)] : random[r++]);
  return out;
}

double LearningRun::success_rate(int from, int to) const {
  from = std::max(from, 0);
  to = std::min(to, static_cast<int>(reached.size()));
  if (to <= from) return 0;
  int n = 0;
  for (int i = from; i < to; ++i) n += reached[static_cast<std::size_t>(i)] ? 1 : 0;
  return static_cast<double>(n) / (to - from);
}

LearningBenchResult runLearningBench(const core::Config& config, const ExecSettings& settings,
                                     const physics::LearnerConfig& learner, const reachability::ReachMap& map,
                                     const core::ObjectSpec& object, const learning::PushModel& prior_push,
                                     const learning::GraspModel* prior_grasp, const learning::PushModel& world,
                                     const learning::GraspModel* world_grasp, const planning::PlannerConfig& planner, const LearningBenchOptions& options,
                                     const std::function<void()>& progress) {
  if (options.tasks < 1) throw std::invalid_argument("bench-learning: --tasks must be at least 1");
  if (options.window < 1) throw std::invalid_argument("bench-learning: the window must be at least 1 task");
  if (options.world == WorldKind::Lcm)
    throw std::invalid_argument("bench-learning: the lcm world is not a bench world (point or arm)");
  learning::checkModelObject(prior_push, object.dims, "--prior");
  learning::checkModelObject(world, object.dims, "the world's model");
  if (world_grasp && prior_grasp && world_grasp->parts() != prior_grasp->parts())
    throw std::invalid_argument("the world's grasp model is of another object than the prior's");
  const std::vector<BenchCase> sequence = learningTaskSequence(options.tasks, options.seed, object.dims, config.table);
  const std::size_t rows = static_cast<std::size_t>(learning::kCanonical) * prior_push.parts();

  LearningBenchResult result;
  std::vector<double> visits(rows, 0.0);  // executed pushes per row in the learning run
  std::vector<double> grasp_visits(rows * 4, 0.0);  // executed grasps per grasp row in the learning run
  std::vector<learning::PushModel> snapshots;  // the learning run's push model after each window
  std::vector<learning::GraspModel> grasp_snapshots;

  const auto runSequence = [&](bool learn) {
    LearningRun run;
    learning::PushModel push = prior_push;
    std::optional<learning::GraspModel> grasp;
    if (prior_grasp) grasp = *prior_grasp;
    LearningPlanSource source(config, map, object.cls, push, grasp ? &*grasp : nullptr, planner);
    // the world the tasks run in: one for the whole sequence (each task resets it)
    WorldSetup ws = makeWorld(options.world, config, learner, settings);
    ExecSettings on_table = settings;
    on_table.table = config.table;
    ExecEvents events;
    events.outcome = [&](const pushgrasp::action_outcome_t& o) {
      if (learn && o.kind == 0 && o.ori >= 0 && o.ori < core::kNumOrientations && o.part >= 0 &&
          o.part < push.parts()) {
        visits[rowOf(push, o.ori, o.part)] += 1;
        ++result.executed_pushes;
      }
      if (learn && o.kind == 1 && o.ori >= 0 && o.ori < core::kNumOrientations && o.part >= 0 &&
          o.part < push.parts() && o.gripper_roll >= 0 && o.gripper_roll < 4) {
        grasp_visits[rowOf(push, o.ori, o.part) * 4 + static_cast<std::size_t>(o.gripper_roll)] += 1;
        ++result.executed_grasps;
      }
      if (!learn) return;
      learning::ExperienceResult r;
      try {
        r = learning::applyExperience(push, grasp ? &*grasp : nullptr, messaging::fromMsg(o), options.experience);
      } catch (const std::invalid_argument& e) {
        r = {learning::ExperienceStatus::BadIndex, e.what()};
      }
      run.outcomes.add(r);
      if (r.learned()) source.modelsChanged();
    };
    int in_window = 0, actions = 0, reached = 0;
    for (int i = 0; i < options.tasks; ++i) {
      TaskSpec t;
      t.task_id = i + 1;
      t.seed = options.seed + 104729u * static_cast<std::uint64_t>(i);
      t.object = object;
      t.start = sequence[static_cast<std::size_t>(i)].start;
      t.goal = sequence[static_cast<std::size_t>(i)].goal;
      t.mode = options.mode;
      t.rule = options.rule;
      t.replanning = true;
      t.engine = options.engine;
      const TaskResult r = runTask(t, on_table, *ws.world, source, events, nullptr, ws.motions.get());
      run.reached.push_back(r.reached);
      run.ends.push_back(r.message);
      run.final_poses.push_back(r.final_pose);
      ++in_window;
      actions += r.actions;
      reached += r.reached ? 1 : 0;
      if (progress) progress();
      if (in_window == options.window || i + 1 == options.tasks) {
        LearningWindow w;
        w.first_task = i + 1 - in_window;
        w.tasks = in_window;
        w.success_rate = static_cast<double>(reached) / in_window;
        w.mean_actions = static_cast<double>(actions) / in_window;
        run.windows.push_back(w);
        if (learn) snapshots.push_back(push);
        if (learn && grasp) grasp_snapshots.push_back(*grasp);
        in_window = actions = reached = 0;
      }
    }
    return run;
  };

  result.learning = runSequence(true);
  if (options.control) result.control = runSequence(false);

  // distances to the world's model, with the rows weighted as the learning run used them
  result.prior_tv_to_world = weightedTv(prior_push, world, visits);
  result.prior_tv_all_rows = learning::comparePushModels(prior_push, world).mean_tv;
  for (std::size_t k = 0; k < snapshots.size(); ++k) {
    result.learning.windows[k].tv_to_world = weightedTv(snapshots[k], world, visits);
    result.learning.windows[k].tv_all_rows = learning::comparePushModels(snapshots[k], world).mean_tv;
  }
  const bool grasps = world_grasp && prior_grasp && grasp_snapshots.size() == snapshots.size();
  if (grasps) {
    result.prior_grasp_error = weightedGraspError(*prior_grasp, *world_grasp, grasp_visits);
    for (std::size_t k = 0; k < grasp_snapshots.size(); ++k)
      result.learning.windows[k].grasp_error_to_world = weightedGraspError(grasp_snapshots[k], *world_grasp, grasp_visits);
    result.final_grasp_error =
        grasp_snapshots.empty() ? result.prior_grasp_error : result.learning.windows.back().grasp_error_to_world;
  }
  if (result.control)
    for (LearningWindow& w : result.control->windows) {
      w.tv_to_world = result.prior_tv_to_world;
      w.tv_all_rows = result.prior_tv_all_rows;
      w.grasp_error_to_world = result.prior_grasp_error;
    }
  result.final_tv_to_world = snapshots.empty() ? result.prior_tv_to_world : result.learning.windows.back().tv_to_world;
  result.final_tv_all_rows = snapshots.empty() ? result.prior_tv_all_rows : result.learning.windows.back().tv_all_rows;
  result.visits = std::move(visits);
  result.grasp_visits = std::move(grasp_visits);
  result.final_push = snapshots.empty() ? prior_push : snapshots.back();
  return result;
}

}  // namespace pushgrasp::execution
