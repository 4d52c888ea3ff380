#include "solve.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::app {

planning::Plan solveRequest(const Resources& resources, planning::PlanRequest request) {
  planning::PlanningService service = resources.service();
  request.object = resources.push->objectClass();
  return service.plan(request);
}

std::string actionName(planning::ActionKind k) {
  switch (k) {
    case planning::ActionKind::Push: return "push";
    case planning::ActionKind::Grasp: return "grasp";
    case planning::ActionKind::Place: return "place";
  }
  return "push";
}

namespace {
nlohmann::json poseJson(const core::ObjectPose& p) { return {{"x", p.x}, {"y", p.y}, {"ori", p.ori}}; }
nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
}  // namespace

nlohmann::json planJson(const planning::Plan& plan) {
  nlohmann::json j;
  j["status"] = planning::statusName(plan.status);
  if (!plan.reason.empty()) j["reason"] = plan.reason;
  j["mode"] = planning::modeName(plan.mode);
  j["request_id"] = plan.request_id;
  j["seed"] = plan.seed;
  j["start"] = poseJson(plan.start);
  j["goal"] = poseJson(plan.goal);
  j["actions"] = nlohmann::json::array();
  for (const auto& a : plan.actions) {
    j["actions"].push_back({{"type", actionName(a.kind)},
                            {"part", a.part},
                            {"gripper_roll", a.gripper_roll},
                            {"gripper_ori", a.gripper_ori},
                            {"gripper_world_ori", a.gripper_world_ori},
                            {"gripper_position", vec(a.gripper_position_W)},
                            {"push_direction", vec(a.push_direction_W)},
                            {"before", poseJson(a.before)},
                            {"expected", poseJson(a.expected)},
                            {"probability", a.probability}});
  }
  j["final"] = poseJson(plan.final_pose);
  j["distance"] = plan.distance;
  j["targets"] = plan.targets;
  j["tree_nodes"] = plan.tree.size();
  j["path_nodes"] = plan.path_nodes.size();
  j["cost"] = plan.cost;
  j["success_probability"] = plan.success_probability;
  j["time_ms"] = plan.time_ms;
  if (plan.mode == planning::PlanMode::Mixed) {
    j["push_only_cost"] = plan.push_only_cost;
    j["grasp_path_cost"] = plan.grasp_path_cost;
  }
  return j;
}

std::string planText(const planning::Plan& plan) {
  std::ostringstream o;
  char buf[256];
  auto pose = [&](const core::ObjectPose& p) {
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f) m, ori %d", p.x, p.y, p.ori);
    return std::string(buf);
  };
  o << "status: " << planning::statusName(plan.status);
  if (!plan.reason.empty()) o << " (" << plan.reason << ")";
  o << "\nstart " << pose(plan.start) << " -> goal " << pose(plan.goal) << "\n";
  int i = 0;
  for (const auto& a : plan.actions) {
    std::snprintf(buf, sizeof buf, "%3d %-5s part %2d roll %d world ori %2d  p %.3f  -> ", ++i,
                  actionName(a.kind).c_str(), a.part, a.gripper_roll, a.gripper_world_ori,
                  a.probability);
    o << buf << pose(a.expected) << "\n";
  }
  std::snprintf(buf, sizeof buf,
                "final %s, distance %.4f m\ntargets %d, tree nodes %zu, path nodes %zu, cost %.3f, "
                "success probability %.4g, time %.2f ms\n",
                pose(plan.final_pose).c_str(), plan.distance, plan.targets, plan.tree.size(),
                plan.path_nodes.size(), plan.cost, plan.success_probability, plan.time_ms);
  o << buf;
  if (plan.mode == planning::PlanMode::Mixed) {
    std::snprintf(buf, sizeof buf, "push-only cost %.3f, grasp path cost %.3f (-1: not found)\n",
                  plan.push_only_cost, plan.grasp_path_cost);
    o << buf;
  }
  return o.str();
}

}  // namespace pushgrasp::app
