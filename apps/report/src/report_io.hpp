#pragma once
// File loading for the report, behind small functions so the format can change in one place.
// Files are the messaging library's LCM event logs (.pgplan, .pgmap, .pgmodel).

#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <filesystem>
#include <string_view>

namespace pushgrasp::report {

/// Each throws std::invalid_argument naming the file when it is missing or not of its kind.
planning::Plan readPlan(const std::filesystem::path& file);
reachability::ReachMap readReachMap(const std::filesystem::path& file);
learning::PushModel readPushModel(const std::filesystem::path& file);

/// Makes `dir` (and parents) and checks it can be written: throws std::invalid_argument
/// ("--out DIR: reason") otherwise.
void prepareOutDir(const std::filesystem::path& dir);
/// Writes a PNG atomically; returns the path written.
std::filesystem::path writePng(const std::filesystem::path& dir, std::string_view name,
                               const std::string& png_bytes);

}  // namespace pushgrasp::report
