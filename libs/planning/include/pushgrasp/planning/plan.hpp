#pragma once
// The result of planning (section IV): actions with their expected states, the RRT for
// drawing, and the statistics of the paper's table IV.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::planning {

/// OMPL-like status of a planning call.
enum class PlanStatus {
  Solved = 0,        // final state within the goal threshold
  Approximate = 1,   // a path that ends closer to the goal, not within the threshold
  Failed = 2,        // no path (reason says why: targets exhausted, time limit, ...)
  InvalidStart = 3,  // start off the table, inside an obstacle, or not a valid orientation
  InvalidGoal = 4,   // goal off the table, inside an obstacle, ...
};
/// "solved", "approximate", "failed", "invalid_start", "invalid_goal".
std::string statusName(PlanStatus s);

enum class PlanMode { Push = 0, Grasp = 1, Mixed = 2 };
/// "push", "grasp", "mixed".
std::string modeName(PlanMode m);
/// Parses a mode name ("" is push). Throws std::invalid_argument naming the value.
PlanMode parseMode(const std::string& name);

enum class ActionKind { Push = 0, Grasp = 1, Place = 2 };

/// An action the robot cannot make with the object at a pose (the executor found its arm
/// motions infeasible there, every roll tried): a push, or a grasp with its carry and place, on
/// `part`. A plan from that pose does not begin with it.
struct RefusedAction {
  ActionKind kind = ActionKind::Push;  // Push or Grasp
  int part = 0;                        // table I order
  bool operator==(const RefusedAction&) const = default;
};
/// The most parts an object has: six facets of at most 3 x 3 parts (table I's largest is 54).
inline constexpr int kMaxObjectParts = 54;
/// At most this many refused actions in one request (2 kinds x 54 parts, each at most twice).
inline constexpr int kMaxRefusedActions = 4 * kMaxObjectParts;

/// One action of a plan.
struct PlanAction {
  ActionKind kind = ActionKind::Push;
  int part = 0;               // object part acted on (push: tip there; grasp: thumb there)
  int gripper_roll = 0;       // 0..3, index into core::admissibleGripperOrientations
  int gripper_ori = 0;        // 0..23, table III row
  int gripper_world_ori = 0;  // 0..71, eq. (4)
  Eigen::Vector3d gripper_position_W = Eigen::Vector3d::Zero();  // m, part point in W
  Eigen::Vector3d push_direction_W = Eigen::Vector3d::Zero();    // unit, push: into the facet
  core::ObjectPose before;    // object pose before the action
  core::ObjectPose expected;  // expected object pose after it
  double probability = 0;     // model probability of `expected` (grasp: success probability)
};

/// An RRT node, for drawing and statistics.
struct TreeNode {
  core::ObjectPose pose;
  int parent = -1;  // index into Plan::tree, -1 for the root
};

struct Plan {
  std::int64_t request_id = 0;
  std::uint64_t seed = 0;
  PlanStatus status = PlanStatus::Failed;
  std::string reason;  // for failed/invalid: why (a plan made without max_edge_risk says so too)
  PlanMode mode = PlanMode::Push;
  core::ObjectPose start, goal, final_pose;
  double distance = 0;  // final to goal, pose distance (m)
  std::vector<PlanAction> actions;
  std::vector<TreeNode> tree;
  std::vector<int> path_nodes;  // indices into tree, root first
  int targets = 0;              // targets generated (table IV)
  double cost = 0;              // sum of (1 - p) over actions
  double success_probability = 0;  // product of the actions' probabilities
  double time_ms = 0;
  double push_only_cost = -1;   // mixed mode: cost of each alternative (-1: not found)
  double grasp_path_cost = -1;
};

/// Bounds of a plan that comes from outside (a file or the bus): what an executor may be asked
/// to do and what a decoder may have to hold.
inline constexpr int kMaxPlanActions = 10000;       // an executor's max_actions is at most this
inline constexpr int kMaxPlanTreeNodes = 1000000;   // max_targets is at most 10^6
inline constexpr std::size_t kMaxReasonBytes = 4096;

/// Why `plan` cannot be executed on `table` ("" when it can): more than kMaxPlanActions
/// actions; an object pose (start, goal, final, before or expected of an action) off the table
/// top; a gripper position farther than margin_m outside the table's box (x in [-m, size_x + m],
/// y likewise, z in [-m, max_height + m]). Every
/// motion an executor derives from a plan is then bounded by the table, whatever the plan says.
std::string planOutsideTable(const Plan& plan, const core::TableConfig& table, double margin_m = 0.3);

}  // namespace pushgrasp::planning
