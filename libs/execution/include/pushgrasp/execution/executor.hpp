#pragma once
// The executor's task loop: plan, execute each action in a world (world.hpp: the point pusher,
// the arm in-process, or the sim process over LCM), observe, compare with the plan's expected
// state, replan when the object drifted, stop at the goal, after the replan limit, when the
// object fell off the table, or when the world stopped answering.

#include "pushgrasp/execution/world.hpp"
#include "pushgrasp/physics/settings.hpp"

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

namespace pushgrasp::execution {

struct ExecSettings {
  double drift_tolerance_m = 0.03;  // pose distance from the expected state that triggers a replan
  int max_replans = 10;
  int plan_max_targets = 0;  // the RRT's target budget asked of the planner (0: the planner's own)
  int search_retries = 3;  // searches with new seeds after one that found nothing (each counts as a replan)
  int max_actions = 80;
  // actions refused in a row from one observation (their arm motions infeasible; each named to
  // the planner, which then leaves it out) before the task fails; a refusal is not a replan
  int max_refusals = 10;
  double plan_timeout_s = 10;       // wait this long for each plan request ...
  int plan_retries = 3;             // ... and send it this many times in all
  double goal_threshold_m = 0.03;   // pose distance that counts as reached
  double orientation_weight = core::kDefaultOrientationWeight;  // m per rad
  double push_length_m = 0.03;
  SensingNoise noise;
  core::TableConfig table;  // every plan is checked against it (planning::planOutsideTable)
};

/// config/executor.yaml (`executor:` section; every key optional).
ExecSettings loadExecSettings(const std::filesystem::path& file);
/// The executor's settings of a configuration: executor.yaml beside its top-level file (the
/// defaults when there is none), the table's push length and the table.
ExecSettings execSettingsOf(const core::Config& config);

/// Tasks an executor keeps waiting; beyond, a task is refused at once with a "failed" status
/// ("executor busy: N tasks are waiting").
inline constexpr std::size_t kMaxQueuedTasks = 100;

/// A task from PUSHGRASP_TASK, decoded and validated (object, poses, mode, rule, engine; empty
/// mode/rule/engine take push/paper/bullet). Throws std::invalid_argument naming the bad field.
TaskSpec taskFromMsg(const pushgrasp::task_t& m);

/// One action the world executed, as the executor saw it (a grasp and the place it carries
/// the object to are one action).
struct ExecutedAction {
  planning::ActionKind kind = planning::ActionKind::Push;  // Push or Grasp
  int part = 0;                 // the object part acted on (table I's numbering)
  int gripper_roll = 0;         // table III row of the part's facet that was executed
  bool grasped = false;         // a grasp: the object was held
  core::ObjectPose before;      // observed before the action
  core::ObjectPose expected;    // what the plan expected after it
  core::ObjectPose observed;    // observed after it
  bool on_table = true;         // false: the object left the table (observed is where it was last seen)
};

struct TaskResult {
  bool reached = false;
  std::string message;
  int actions = 0;
  int replans = 0;
  core::ObjectPose final_pose;
  double distance = 0;
  double planned_probability = 0;  // of the first plan
  std::vector<planning::Plan> plans;
  std::vector<ExecutedAction> executed;  // every action executed, in order (size() == actions)
  // what the world reported over the task's actions
  bool world_failed = false;      // the world did not answer or refused (message says why)
  bool arm_contact = false;       // some link other than the pads / pushing surface touched the object
  bool table_contact = false;     // some link of the arm touched the table
  double tracking_error_sum_m = 0;  // sum over actions of the mean tool tracking error
  int tracked_actions = 0;        // actions that reported a tracking error
  double sim_time_s = 0;          // simulated time of all actions
  double wall_time_s = 0;         // wall-clock time the world took for them
  double cpu_time_s = 0;          // CPU time of the executor's thread the world took (in-process worlds: the simulation)
  // actions not executed because the arm's motions for them (every roll of the part) were found
  // infeasible: IK missed a pose or no collision-free approach was found (the task planned
  // again from the same observation without them; not counted in `replans`)
  int refused_actions = 0;
};

/// Where plans come from: the planner service over LCM, or an in-process planner.
class PlanSource {
 public:
  virtual ~PlanSource() = default;
  /// A plan for the request, or nullopt with `why` set (no answer, planner silent, ...).
  virtual std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string& why) = 0;
  /// True for a source that answers with the action of the observed state (the optimal policy,
  /// policy_source.hpp): the executor asks it again after every action, which is not a replan,
  /// and neither drift nor the task's replanning flag matter.
  virtual bool perState() const { return false; }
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

/// The contact point of part `part` on the object as seen, and the push direction: the inward
/// facet normal kept horizontal (the hand pushes over the table). What every push the executor
/// makes starts from.
void pushGeometry(const core::ObjectSpec& object, const Observation& seen, int part, Eigen::Vector3d& contact_W,
                  Eigen::Vector3d& dir_W);

/// The request the executor sends for a task and its request count (replans and refusals so
/// far: ids and seeds are derived from the task so that a replayed log gives the same
/// requests), with the actions the robot found it cannot make at `from`.
pushgrasp::plan_request_t makeRequest(const TaskSpec& task, const core::ObjectPose& from, int replans,
                                      int max_targets = 0, const std::vector<planning::RefusedAction>& refused = {});

class MotionPlanner;

/// The push the executor makes of part `part` of the seen object (what runTask executes and the
/// world-model learner too): the contact and direction (pushGeometry), the tool pose of table III
/// row `gripper_roll` of the part's facet, and for worlds that need arm motions (`motions`
/// required there) the joint paths from the arm's measured posture: that roll first, then the
/// facet's other rows, the first whose motions are all feasible. Returns "" when the push can be
/// made, else why not ("push part 13: approach (no collision-free path ...)"; cmd then holds the
/// given roll's infeasible motions).
std::string makePushCommand(const core::ObjectSpec& object, const Observation& seen, int part, int gripper_roll,
                            double length_m, World& world, MotionPlanner* motions, PushCommand& cmd);

/// Runs one task in `world`: resets it to the task's start, plans, executes, replans. `motions`
/// plans the arm's joint paths for worlds that need them (World::needsArmMotions; required
/// there); `arm` solves the published joint trajectory of the point world's gripper path
/// (optional, for a bridge that follows PUSHGRASP_JOINT_TRAJECTORY).
TaskResult runTask(const TaskSpec& task, const ExecSettings& settings, World& world, PlanSource& planner,
                   const ExecEvents& events, ArmSolver* arm = nullptr, MotionPlanner* motions = nullptr);

/// The same in the point world (the learning scene) of this table and learner configuration.
TaskResult runTask(const TaskSpec& task, const ExecSettings& settings, const physics::LearnerConfig& learner,
                   const core::TableConfig& table, PlanSource& planner, const ExecEvents& events,
                   ArmSolver* arm = nullptr);

}  // namespace pushgrasp::execution
