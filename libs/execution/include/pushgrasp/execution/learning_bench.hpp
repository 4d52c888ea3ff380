#pragma once
// Learning from experience, measured (`pushgrasp-exec bench-learning`): a sequence of tasks runs
// one after another in one world (engine); every executed outcome is folded into the model with
// learning::applyExperience (the code of `pushgrasp-learn serve`) and the planner replans with
// the updated model. The same sequence with the prior alone runs beside it as the control.
// Reported per window of tasks: success rate, mean actions, and the model's total variation
// distance to a model learned directly in that world.

#include "pushgrasp/execution/bench_tasks.hpp"
#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/worlds.hpp"

#include "pushgrasp/learning/experience.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/service.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace pushgrasp::execution {

struct LearningBenchOptions {
  WorldKind world = WorldKind::Point;  // point or arm (the arm world in this process, config/sim.yaml)
  physics::Engine engine = physics::Engine::Ode;
  int tasks = 200;
  int window = 25;
  std::uint64_t seed = 1;
  std::string mode = "mixed";
  std::string rule = "ours";
  learning::ExperienceSettings experience;  // the learner's setting (config/learner.yaml)
  bool control = true;                      // run the same sequence without learning too
};

/// The bench's sequence: every fourth task is one of table IV's cases (alternating), the others
/// random lying-box tasks of a box of `dims` on `table` (randomLyingBoxTasks); the same for a seed.
std::vector<BenchCase> learningTaskSequence(int tasks, std::uint64_t seed, const core::ObjectDims& dims,
                                            const core::TableConfig& table);
/// What task `i` (0-based) of that sequence is: 1 or 2 for table IV's case, 0 for a random task.
int learningTaskCase(int i);

struct LearningWindow {
  int first_task = 0;  // 0-based index of the window's first task
  int tasks = 0;
  double success_rate = 0;
  double mean_actions = 0;
  double tv_to_world = 0;  // push rows, weighted by how often the run's executed pushes used them
  double tv_all_rows = 0;  // mean over every pushable row observed in both models
  // grasp rows: mean |model - world| of the success probability, weighted by the run's executed
  // grasps per row (-1 without the world's grasp model or executed grasps)
  double grasp_error_to_world = -1;
};

struct LearningRun {
  std::vector<LearningWindow> windows;
  std::vector<bool> reached;  // per task
  std::vector<std::string> ends;  // per task: why it ended (the executor's message)
  std::vector<core::ObjectPose> final_poses;  // per task: the object's last observed pose
  learning::ExperienceCounts outcomes;
  double success_rate(int from, int to) const;  // tasks [from, to)
};

struct LearningBenchResult {
  LearningRun learning;
  std::optional<LearningRun> control;
  double prior_tv_to_world = 0, prior_tv_all_rows = 0;  // the prior before any task
  double final_tv_to_world = 0, final_tv_all_rows = 0;
  long executed_pushes = 0, executed_grasps = 0;
  double prior_grasp_error = -1, final_grasp_error = -1;  // as LearningWindow::grasp_error_to_world
  std::vector<double> visits;     // executed pushes per push row (canonical * parts + part) in the learning run
  std::vector<double> grasp_visits;  // executed grasps per grasp row ((canonical * parts + part) * 4 + roll)
  learning::PushModel final_push;  // the learning run's push model at the end
};

/// Total variation of model `m` to `world` over the push rows, each weighted by `visits` (indexed
/// canonical * parts + part); 0 when no row was visited.
double weightedTv(const learning::PushModel& m, const learning::PushModel& world, const std::vector<double>& visits);

/// Mean |m - world| of the grasp rows' posterior success probability, each row weighted by
/// `visits` (indexed (canonical * parts + part) * 4 + roll); -1 when no row was visited.
double weightedGraspError(const learning::GraspModel& m, const learning::GraspModel& world,
                          const std::vector<double>& visits);

/// Runs the bench in options.world (the lcm world is refused: std::invalid_argument). `prior_push` / `prior_grasp` must be of `object` (the caller checks with
/// learning::checkModelObject); `world` is the push model learned in options.engine, `world_grasp`
/// (may be null) its grasp model.
/// `progress` is called once per finished task.
LearningBenchResult runLearningBench(const core::Config& config, const ExecSettings& settings,
                                     const physics::LearnerConfig& learner, const reachability::ReachMap& map,
                                     const core::ObjectSpec& object, const learning::PushModel& prior_push,
                                     const learning::GraspModel* prior_grasp, const learning::PushModel& world,
                                     const learning::GraspModel* world_grasp, const planning::PlannerConfig& planner, const LearningBenchOptions& options,
                                     const std::function<void()>& progress = {});

}  // namespace pushgrasp::execution
