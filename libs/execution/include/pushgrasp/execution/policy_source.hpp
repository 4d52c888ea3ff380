#pragma once
// The optimal policy as the executor's plan source (pushgrasp-exec --planner policy): every
// observed state is answered with the policy's action there (libs/planning policy.hpp), so the
// executor asks again after every action instead of replanning. The policy of a task's goal,
// mode and object class is solved on first use (or given, from a .pgpolicy file) and kept.

#include "pushgrasp/execution/executor.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/planning/planner.hpp"
#include "pushgrasp/planning/policy.hpp"
#include "pushgrasp/planning/service.hpp"

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace pushgrasp::execution {

/// `pushgrasp-exec --planner`: the RRT (plan, execute, replan on drift) or the optimal policy
/// (the action of every observed state).
enum class PlannerKind { Rrt = 0, Policy = 1 };
/// "rrt" or "policy"; throws std::invalid_argument naming the value.
PlannerKind parsePlannerKind(const std::string& name);
std::string plannerKindName(PlannerKind kind);
/// "rrt,policy" -> the kinds in the order given, none twice. Throws std::invalid_argument.
std::vector<PlannerKind> parsePlannerList(const std::string& list);

class PolicyPlanSource : public PlanSource {
 public:
  /// The planners' problem of each class is built from the map and that class's models (push,
  /// and grasp when given) with `params` (the planner.yaml section: gripper, approach,
  /// orientation weight, goal threshold); `policy_params` solve the policies. `tick` (optional)
  /// is called once per value-iteration sweep (a service's heartbeat). Throws
  /// std::invalid_argument for bad policy parameters.
  PolicyPlanSource(const core::Config& config, const reachability::ReachMap& map,
                   std::map<core::ObjectClass, learning::PushModel> push,
                   std::map<core::ObjectClass, learning::GraspModel> grasp, planning::PlannerConfig planner,
                   planning::PolicyParams policy_params, std::function<void()> tick = {});

  /// Uses `policy` (loaded from a .pgpolicy file) for requests with its goal, mode and object
  /// class. Throws std::invalid_argument when it is not over this table, is for a class without
  /// a model here, or for an object with another number of parts than that model.
  void usePolicy(planning::Policy policy);

  /// The greedy plan of the policy from the request's start (its first action is the policy's
  /// action there); success_probability is the optimum from the start (every way counted), not
  /// the product along this one path. A plan without actions when the optimum there is 0.
  /// Never throws: a bad request gives nullopt with `why`.
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string& why) override;
  bool perState() const override { return true; }

  /// The policy for a goal and mode (solved on first use; the last kKept are kept).
  const planning::Policy& policyFor(core::ObjectClass cls, const core::ObjectPose& goal, planning::PlanMode mode);
  /// Policies solved so far (loaded ones not counted).
  int solved() const { return solved_; }
  static constexpr std::size_t kKept = 8;

 private:
  using Key = std::tuple<int, double, double, int, int>;  // class, goal x, y, ori, mode
  planning::Planner& planner(core::ObjectClass cls);
  const core::Config& config_;
  const reachability::ReachMap& map_;
  std::map<core::ObjectClass, learning::PushModel> push_;
  std::map<core::ObjectClass, learning::GraspModel> grasp_;
  planning::PlannerConfig planner_config_;  // parameters and the obstacles standing on the table
  planning::PolicyParams policy_params_;
  std::function<void()> tick_;
  std::map<core::ObjectClass, std::unique_ptr<planning::Planner>> planners_;
  std::map<Key, planning::Policy> loaded_;  // from files: kept for good
  std::deque<std::pair<Key, planning::Policy>> recent_;  // solved here, oldest first
  int solved_ = 0;
};

}  // namespace pushgrasp::execution
