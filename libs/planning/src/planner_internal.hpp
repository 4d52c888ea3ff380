#pragma once
// What the planner's sources share (planner.cpp: the model; planner_rrt.cpp: the push RRT;
// planner_grasp.cpp: grasp planning; planner_mixed.cpp: the mixed planners). Not installed.

#include "pushgrasp/planning/planner.hpp"

#include <cstdint>
#include <limits>
#include <random>

namespace pushgrasp::planning::detail {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// uniform double in [0, 1) from 53 bits of one draw
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}
// uniform integer in [0, n) from the high 32 bits of one draw
inline int uniformInt(std::mt19937_64& rng, int n) {
  return static_cast<int>(((rng() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
}

// the grasp action of grasp `g` made at `at` (the object is held where it was grasped)
PlanAction graspAction(const GraspChoice& g, const core::ObjectPose& at);

}  // namespace pushgrasp::planning::detail
