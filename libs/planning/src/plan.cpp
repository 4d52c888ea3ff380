#include "pushgrasp/planning/plan.hpp"

#include <stdexcept>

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

std::string modeName(PlanMode m) {
  switch (m) {
    case PlanMode::Push: return "push";
    case PlanMode::Grasp: return "grasp";
    case PlanMode::Mixed: return "mixed";
  }
  return "push";
}

PlanMode parseMode(const std::string& name) {
  if (name == "push" || name.empty()) return PlanMode::Push;
  if (name == "grasp") return PlanMode::Grasp;
  if (name == "mixed") return PlanMode::Mixed;
  throw std::invalid_argument("mode '" + name + "': expected push, grasp or mixed");
}

}  // namespace pushgrasp::planning
