#pragma once
// The executor's task loop: plan, execute each action on the simulated robot, observe, compare
// with the plan's expected state, replan when the object drifted, stop at the goal, after the
// replan limit, or when the object fell off the table.

#include "sim_robot.hpp"

#include "pushgrasp/action_outcome_t.hpp"
#include "pushgrasp/exec_status_t.hpp"
#include "pushgrasp/joint_trajectory_t.hpp"
#include "pushgrasp/object_state_t.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/task_t.hpp"
#include "pushgrasp/planning/plan.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::exec {

struct ExecSettings {
  double drift_tolerance_m = 0.03;  // pose distance from the expected state that triggers a replan
  int max_replans = 10;
  int plan_max_targets = 0;  // the RRT's target budget asked of the planner (0: the planner's own)
  int search_retries = 3;  // searches with new seeds after one that found nothing (each counts as a replan)
  int max_actions = 80;
  double plan_timeout_s = 10;       // wait this long for each plan request ...
  int plan_retries = 3;             // ... and send it this many times in all
  double goal_threshold_m = 0.03;   // pose distance that counts as reached
  double orientation_weight = core::kDefaultOrientationWeight;  // m per rad
  double push_length_m = 0.03;
  SensingNoise noise;
};

/// config/executor.yaml (`executor:` section; every key optional).
ExecSettings loadExecSettings(const std::filesystem::path& file);

struct TaskSpec {
  std::int64_t task_id = 1;
  std::uint64_t seed = 1;
  core::ObjectSpec object;
  core::ObjectPose start, goal;
  std::string mode = "push";
  std::string rule = "paper";
  bool replanning = true;
  physics::Engine engine = physics::Engine::Bullet;
};

/// A task from PUSHGRASP_TASK, decoded and validated (object, poses, mode, rule, engine; empty
/// mode/rule/engine take push/paper/bullet). Throws std::invalid_argument naming the bad field.
TaskSpec taskFromMsg(const pushgrasp::task_t& m);

struct TaskResult {
  bool reached = false;
  std::string message;
  int actions = 0;
  int replans = 0;
  core::ObjectPose final_pose;
  double distance = 0;
  double planned_probability = 0;  // of the first plan
  std::vector<planning::Plan> plans;
};

/// Where plans come from: the planner service over LCM, or an in-process planner.
class PlanSource {
 public:
  virtual ~PlanSource() = default;
  /// A plan for the request, or nullopt with `why` set (no answer, planner silent, ...).
  virtual std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string& why) = 0;
};

/// Everything the executor reports, as the LCM messages it publishes.
struct ExecEvents {
  std::function<void(const pushgrasp::exec_status_t&)> status;
  std::function<void(const pushgrasp::action_outcome_t&)> outcome;
  std::function<void(const pushgrasp::object_state_t&)> state;
  std::function<void(const pushgrasp::joint_trajectory_t&)> trajectory;
};

/// Solves the arm's joint trajectory for a gripper motion (libs/kinematics); optional.
class ArmSolver {
 public:
  virtual ~ArmSolver() = default;
  /// waypoints: gripper positions in W with the gripper world orientation index
  virtual pushgrasp::joint_trajectory_t solve(const std::vector<Eigen::Vector3d>& waypoints_W,
                                              int gripper_world_ori, double speed_m_s) = 0;
};

/// The request the executor sends for a task and a replan count (ids and seeds are derived
/// from the task so that a replayed log gives the same requests).
pushgrasp::plan_request_t makeRequest(const TaskSpec& task, const core::ObjectPose& from, int replans,
                                      int max_targets = 0);

TaskResult runTask(const TaskSpec& task, const ExecSettings& settings, const physics::LearnerConfig& learner,
                   const core::TableConfig& table, PlanSource& planner, const ExecEvents& events,
                   ArmSolver* arm = nullptr);

}  // namespace pushgrasp::exec
