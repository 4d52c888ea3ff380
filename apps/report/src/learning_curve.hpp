#pragma once
// `pushgrasp-report learning`: the learning curve of a `pushgrasp-exec bench-learning --json`
// result, success per window of tasks with and without learning, as a grouped bar chart.

#include "pushgrasp/render/image.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace pushgrasp::report {

/// Draws the curve. Throws std::invalid_argument naming `name` and the key for a result that is
/// not a bench-learning result (missing windows, rates outside 0..1, control windows that do not
/// match).
render::Image drawLearningCurve(const nlohmann::json& result, const std::string& name);

}  // namespace pushgrasp::report
