#include "pushgrasp/planning/plan.hpp"

#include <stdexcept>

#include <cmath>
#include <cstdio>

namespace pushgrasp::planning {

std::string statusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::Approximate: return "approximate";
    case PlanStatus::Failed: return "failed";
    case PlanStatus::InvalidStart: return "invalid_start";
    case PlanStatus::InvalidGoal: return "invalid_goal";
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

std::string planOutsideTable(const Plan& plan, const core::TableConfig& table, double margin_m) {
  if (plan.actions.size() > static_cast<std::size_t>(kMaxPlanActions))
    return std::to_string(plan.actions.size()) + " actions, more than " + std::to_string(kMaxPlanActions);
  const auto offTable = [&](const core::ObjectPose& p) {
    return !(p.x >= 0 && p.y >= 0 && p.x <= table.size_x_m && p.y <= table.size_y_m);
  };
  const auto poseText = [](const core::ObjectPose& p) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.4g, %.4g) m", p.x, p.y);
    return std::string(buf);
  };
  const std::string size = std::to_string(table.size_x_m) + " x " + std::to_string(table.size_y_m) + " m table";
  if (plan.actions.empty()) return "";  // nothing to execute
  if (offTable(plan.start)) return "start " + poseText(plan.start) + " is off the " + size;
  if (offTable(plan.goal)) return "goal " + poseText(plan.goal) + " is off the " + size;
  if (offTable(plan.final_pose))
    return "final pose " + poseText(plan.final_pose) + " is off the " + size;
  for (std::size_t i = 0; i < plan.actions.size(); ++i) {
    const PlanAction& a = plan.actions[i];
    const std::string which = "action " + std::to_string(i + 1) + ": ";
    if (offTable(a.before)) return which + "pose before " + poseText(a.before) + " is off the " + size;
    if (offTable(a.expected)) return which + "expected pose " + poseText(a.expected) + " is off the " + size;
    const Eigen::Vector3d& g = a.gripper_position_W;
    const bool inside = g.allFinite() && g.x() >= -margin_m && g.y() >= -margin_m && g.z() >= -margin_m &&
                        g.x() <= table.size_x_m + margin_m && g.y() <= table.size_y_m + margin_m &&
                        g.z() <= table.max_height_m + margin_m;
    if (!inside) return which + "gripper position is more than " + std::to_string(margin_m) + " m outside the table";
  }
  return "";
}

}  // namespace pushgrasp::planning
