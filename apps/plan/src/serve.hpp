#pragma once
// pushgrasp-plan serve: PUSHGRASP_PLAN_REQUEST -> PUSHGRASP_PLAN over LCM.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/plan_t.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/planning/planner.hpp"
#include "pushgrasp/planning/service.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::plan {

/// The LCM edge of planning::PlanningService: plan_request_t in, plan_t out.
class PlanService {
 public:
  PlanService(const core::Config& config, planning::PlannerParams params, std::vector<planning::Obstacle> obstacles = {},
              bool allow_map_mismatch = false);
  /// Swaps the map in. A map built for another robot (its fingerprint is not the configured
  /// robot's) is refused with std::invalid_argument, keeping the old one, unless
  /// allow_map_mismatch; while no map is in, requests get a failed plan saying why it was refused.
  void setMap(reachability::ReachMap map);
  void setModels(learning::PushModel push, std::optional<learning::GraspModel> grasp);
  /// Answers a request. Never throws: bad requests give a failed or invalid plan with a reason.
  pushgrasp::plan_t answer(const pushgrasp::plan_request_t& request);
  /// The number of models swapped in over LCM (and total observations of the last one).
  int modelUpdates() const { return model_updates_; }

 private:
  planning::PlanningService service_;
  std::filesystem::path robot_file_;
  core::TableConfig table_;
  std::string robot_name_, fingerprint_;  // the configured robot's (set when the first robot map arrives)
  bool allow_map_mismatch_ = false;
  std::string refused_;                   // why the last map was refused
  int model_updates_ = -1;
};

/// A failed plan answering `request`, with the reason.
pushgrasp::plan_t failedPlan(const pushgrasp::plan_request_t& request, const std::string& reason);

/// Runs the service loop until SIGINT/SIGTERM.
int servePlans(const core::Config& config, const planning::PlannerParams& params,
               const std::vector<planning::Obstacle>& obstacles, const std::filesystem::path& map_file, const std::vector<std::filesystem::path>& model_files,
               const std::string& lcm_url, bool allow_map_mismatch = false);

}  // namespace pushgrasp::plan
