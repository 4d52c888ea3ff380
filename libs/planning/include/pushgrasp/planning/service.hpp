#pragma once
// One way to answer a plan request: pushgrasp-plan serve, the executor's in-process planner and
// the benchmarks all go through PlanningService, so a plan made by one is the plan the others
// make for the same request and seed (obstacles, rule names, limits included).

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/planning/planner.hpp"
#include "pushgrasp/planning/termination.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::planning {

/// A request to plan, in domain types (messaging converts plan_request_t to it).
struct PlanRequest {
  std::int64_t request_id = 0;
  std::uint64_t seed = 0;
  core::ObjectClass object = core::ObjectClass::SSL;  // the class whose models plan
  core::ObjectPose start, goal;
  PlanMode mode = PlanMode::Push;
  std::string rule;               // "" (the configured rule) or a name of ruleNames()
  double time_limit_s = 0;        // 0: the configured time_limit_s
  long long max_targets = 0;      // 0: the configured max_targets
  std::vector<Obstacle> obstacles;  // on the table besides the configured ones
  std::vector<RefusedAction> refused;  // actions the robot cannot make at `start`
};

/// config/planner.yaml: the parameters and the obstacles standing on the table.
struct PlannerConfig {
  PlannerParams params;
  std::vector<Obstacle> obstacles;
};
/// Reads config/planner.yaml. Throws std::invalid_argument naming the file and key.
PlannerConfig loadPlannerConfig(const std::filesystem::path& file);
PlannerConfig loadPlannerConfig(const core::ConfigReader& file_root);

class PlanningService {
 public:
  PlanningService(core::TableConfig table, PlannerConfig config);

  /// Replaces the reach map (every planner is rebuilt on its next request). Throws
  /// std::invalid_argument, keeping the old map, when its grid is not the table's.
  void setMap(std::shared_ptr<const reachability::ReachMap> map);
  /// Replaces the models of the push model's class (prepared here).
  void setModels(learning::PushModel push, std::optional<learning::GraspModel> grasp);
  bool hasMap() const { return map_ != nullptr; }
  /// The push model of a class, or nullptr.
  const learning::PushModel* pushModel(core::ObjectClass cls) const;
  const PlannerConfig& config() const { return config_; }

  /// Plans what the request asks, within its time limit (and `stop`). Throws
  /// std::invalid_argument for a request that cannot be planned at all (no map, no model of the
  /// class, a grasp or mixed mode without a grasp model, a bad rule, limit or obstacle); every
  /// other outcome is a Plan status with a reason.
  Plan plan(const PlanRequest& request, const Termination& stop = {});

  /// The planner of a class with the configured obstacles (built on first use), for tools that
  /// need the planning model itself (the OMPL baseline). Throws like plan().
  const Planner& planner(core::ObjectClass cls);

 private:
  Planner& plannerFor(core::ObjectClass cls);
  Problem problemFor(core::ObjectClass cls) const;

  core::TableConfig table_;
  PlannerConfig config_;
  std::shared_ptr<const reachability::ReachMap> map_;
  std::map<core::ObjectClass, learning::PushModel> push_;
  std::map<core::ObjectClass, learning::GraspModel> grasp_;
  std::map<core::ObjectClass, std::unique_ptr<Planner>> planners_;
};

}  // namespace pushgrasp::planning
