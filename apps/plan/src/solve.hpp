#pragma once
// One planning request -> a plan, and the plan as JSON / text. Shared by `solve` and (later)
// the `serve` loop, which decodes a PUSHGRASP_PLAN_REQUEST into a SolveRequest.

#include "resources.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::app {

struct SolveRequest {
  std::int64_t request_id = 0;
  core::ObjectPose start, goal;
  planning::PlanMode mode = planning::PlanMode::Push;
  std::uint64_t seed = 0;
  std::vector<planning::Obstacle> obstacles;  // in addition to the config's
};

/// Plans one request over the resources.
planning::Plan solveRequest(const Resources& resources, const SolveRequest& request);

std::string actionName(planning::ActionKind k);

/// The JSON of issue 5: status, actions, final, distance, targets, tree_nodes, path_nodes, cost,
/// success_probability, time_ms (plus reason, mode, and the mixed alternatives' costs).
nlohmann::json planJson(const planning::Plan& plan);
/// A short human-readable report.
std::string planText(const planning::Plan& plan);

}  // namespace pushgrasp::app
