#pragma once
// `pushgrasp-plan bench`: the paper's table IV (section V-C) for our planner with the paper's
// action rule and ours, and OMPL's control::RRT on the same model, per map.

#include "resources.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::app {

struct BenchOptions {
  int runs = 200;
  std::uint64_t seed = 0;
  std::vector<std::string> maps{"icub", "ubiquitous"};
  std::vector<planning::PlanMode> modes{planning::PlanMode::Push};  // push and/or mixed
  bool ompl = true;
  bool progress = true;
};

/// Runs the benchmark through planning::PlanningService (requests as serve answers them), per
/// map, case, mode and rule; `icub` uses `icub` resources' map, `ubiquitous` the ubiquitous map
/// over the same table. Returns {"results": [...]}, one row per case, planner, mode, rule, map;
/// our planner's rows also carry `optimum` (the optimal policy's success probability from the
/// case's start, libs/planning policy.hpp, unobserved outcomes read as `loss`) and
/// `probability_over_optimum` (the median plan success probability over it; null when the
/// optimum is 0 or no plan succeeded).
nlohmann::json runBench(const Resources& icub, const Resources& ubiquitous,
                        const BenchOptions& options);
/// The table: each row of table IV, with the paper's numbers beside ours.
std::string benchTable(const nlohmann::json& results);

}  // namespace pushgrasp::app
