#pragma once
// OMPL's control::RRT on the same problem: state (x, y, orientation index) with the pose distance
// of ARCHITECTURE.md, control = the object part to push, a propagator that applies the same
// learned push model (sampled outcome, map pushability at any admissible roll, obstacles).

#include "pushgrasp/planning/planner.hpp"

#include <cstdint>

namespace pushgrasp::app {

struct OmplResult {
  bool solved = false;
  int targets = 0;     // RRT iterations (one random target and one propagation each)
  int tree_nodes = 0;  // vertices of the tree
  int path_nodes = 0;  // states of the solution path (0 when not solved)
  double time_ms = 0;
};

/// True when this build has OMPL.
bool haveOmpl();
/// Seeds OMPL's global RNG; call once before the first omplSolve.
void seedOmpl(std::uint64_t seed);
/// Runs control::RRT with the planner's goal bias, threshold, time limit and max_targets
/// iterations. Uses the planner's checks (stateValid, pushRoll, pushClear, distance).
OmplResult omplSolve(const planning::Planner& planner, const core::ObjectPose& start,
                     const core::ObjectPose& goal, std::uint64_t seed);

}  // namespace pushgrasp::app
