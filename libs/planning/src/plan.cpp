#include "pushgrasp/planning/plan.hpp"

namespace pushgrasp::planning {

std::string statusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::Approximate: return "approximate";
    case PlanStatus::Failed: return "failed";
    case PlanStatus::InvalidStart:
    case PlanStatus::InvalidGoal: return "invalid";
  }
  return "failed";
}

}  // namespace pushgrasp::planning
