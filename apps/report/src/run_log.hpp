#pragma once
// A captured run (lcm-logger log of every channel) read into per-task records for the report:
// the task, every plan made for it (the first and the replans), the observed states after each
// action and the executor's last status.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/planning/plan.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::report {

struct LoggedStatus {
  std::string state;    // "accepted", "planning", "executing", "replanning", "reached", "failed"
  std::string message;
  int actions_done = 0, actions_planned = 0, replans = 0;
  core::ObjectPose pose;
  double distance_m = 0;
  double planned_probability = 0;
};

/// The arm as its driver measured it (PUSHGRASP_ARM_STATE) when an action's contact motion was
/// done: the hand at the object, at the end of a push or in a grasp.
struct ArmPosture {
  int action = -1;                        // 0-based, in the plan being executed
  std::string robot;
  std::vector<std::string> joint_names;   // URDF names, as the driver sent them
  std::vector<double> position;           // rad (m for prismatic joints)
};

struct LoggedTask {
  std::int64_t task_id = 0;
  bool has_task = false;        // the PUSHGRASP_TASK message was in the log
  core::ObjectSpec object;      // from the task or its first plan request
  bool has_object = false;
  core::ObjectPose start, goal;
  std::string mode, engine;
  std::vector<planning::Plan> plans;           // in log order
  std::vector<std::vector<ArmPosture>> arm_postures;  // per plan (same index): its actions' measured postures
  std::vector<core::ObjectPose> observed;      // after each action, in log order
  std::optional<LoggedStatus> last_status;
};

struct RunLog {
  std::vector<LoggedTask> tasks;               // in order of first appearance
  std::vector<planning::Plan> plans;           // every plan, in log order
  std::map<std::int64_t, core::ObjectSpec> request_objects;  // request_id -> object
  struct ArmMotion {
    std::int64_t task_id = 0;
    int action = -1;
    std::string motion;   // "approach", "contact", ... (arm_command_t.motion)
    bool done = false;    // its first DONE state was taken
  };
  std::map<std::int64_t, ArmMotion> arm_commands;  // command_id -> what it moved the arm for
  int events = 0;
  int undecodable = 0;                         // events on our channels that did not decode
};

/// What one message changed in a RunLog.
enum class RunLogChange {
  None,      // not a channel of the report, or a message that did not decode (counted)
  Task,      // a task, request, observed state or a status that is not the task's last
  NewPlan,   // a plan for a task (its pages change)
  TaskEnded  // a task's status became "reached" or "failed"
};

/// Builds a RunLog one message at a time, as a log file or live LCM traffic delivers them.
class RunLogBuilder {
 public:
  /// Folds one message in; `task_id` is set to the task it concerns (0 when none).
  RunLogChange add(const std::string& channel, const void* data, int size, std::int64_t* task_id = nullptr);
  RunLog& log() { return log_; }
  const RunLog& log() const { return log_; }

 private:
  RunLog log_;
};

/// Reads an LCM event log. Throws std::invalid_argument when the file is missing or not an LCM
/// log; events that do not decode are counted and skipped.
RunLog readRunLog(const std::filesystem::path& file);

}  // namespace pushgrasp::report
