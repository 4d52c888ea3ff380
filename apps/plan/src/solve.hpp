#pragma once
// One planning request -> a plan (through planning::PlanningService, as `serve` plans), and the
// plan as JSON / text.

#include "resources.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::app {

/// Plans one request over the resources (the request's object is the resources' class).
planning::Plan solveRequest(const Resources& resources, planning::PlanRequest request);

std::string actionName(planning::ActionKind k);

/// The JSON of issue 5: status, actions, final, distance, targets, tree_nodes, path_nodes, cost,
/// success_probability, time_ms (plus reason, mode, and the mixed alternatives' costs).
nlohmann::json planJson(const planning::Plan& plan);
/// A short human-readable report.
std::string planText(const planning::Plan& plan);

}  // namespace pushgrasp::app
