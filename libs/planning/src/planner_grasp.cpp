#include "planner_internal.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

// Grasp planning (algorithm 6), carry and place.

namespace pushgrasp::planning {

using detail::graspAction;
using detail::kInf;
using detail::kPi;
using detail::uniform01;
using detail::uniformInt;

// ---------------------------------------------------------------------------------------------
// grasp (algorithm 6) + carry + place


Plan Planner::solveGrasp(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) const {
  Plan plan;
  plan.mode = PlanMode::Grasp;
  plan.start = start;
  plan.goal = goal;
  plan.tree.push_back({start, -1});
  plan.path_nodes.push_back(0);
  const auto g = bestGrasp(start, s.p.rule, &s.w);
  if (!g) {
    plan.status = PlanStatus::Failed;
    plan.reason = "no graspable, grippable grasp at the start";
    finishPlan(plan);
    return plan;
  }
  plan.actions.push_back(graspAction(*g, start));
  // carry keeps the grasp: only the yaw of the object can change; place where graspable
  const int family = core::canonicalOf(start.ori);
  core::ObjectPose place;
  bool found = false;
  StopReason stopped = StopReason::None;
  if (core::canonicalOf(goal.ori) == family && placeable(goal, g->part, g->roll)) {
    place = goal, found = true;
  } else {
    // the place scan: a grid of place_step_m, all 12 yaws; the termination is checked once
    // per grid row, so a fine step ends with the best place found by the time limit
    double best = kInf;
    const double step = s.p.place_step_m;
    const long long nx = static_cast<long long>(problem_.table.size_x_m / step) + 1;
    const long long ny = static_cast<long long>(problem_.table.size_y_m / step) + 1;
    for (int k = 0; k < 12 && stopped == StopReason::None; ++k)
      for (long long ix = 0; ix < nx; ++ix) {
        if ((stopped = s.stop.check()) != StopReason::None) break;
        for (long long iy = 0; iy < ny; ++iy) {
          const core::ObjectPose q{static_cast<double>(ix) * step, static_cast<double>(iy) * step, family + k};
          const double d = distance(q, goal);
          if (d < best && placeable(q, g->part, g->roll)) best = d, place = q, found = true;
        }
      }
  }
  const std::string cut = stopped == StopReason::Time ? " (time limit of " + std::to_string(s.p.time_limit_s) +
                                                            " s reached in the place search)"
                          : stopped == StopReason::None ? std::string()
                                                        : " (" + stopReasonName(stopped) + " in the place search)";
  if (!found) {
    plan.status = PlanStatus::Failed;
    plan.reason = "the grasp cannot be placed anywhere on the table" + cut;
    finishPlan(plan);
    return plan;
  }
  plan.actions.push_back(placeAction(*g, start, place));
  plan.tree.push_back({place, 0});
  plan.path_nodes.push_back(1);
  finishPlan(plan);
  plan.status = plan.distance <= s.p.goal_threshold_m ? PlanStatus::Solved
                                                           : PlanStatus::Approximate;
  if (plan.status != PlanStatus::Solved)
    plan.reason = "the goal cannot be reached by grasp and place; placed at the nearest pose" +
                  (stopped == StopReason::None ? std::string() : " found" + cut);
  return plan;
}

}  // namespace pushgrasp::planning
