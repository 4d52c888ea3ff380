#include "arm.hpp"

#include "pushgrasp/core/transforms.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace pushgrasp::report {

std::vector<render::Capsule> armCapsules(const kinematics::Robot& robot, kinematics::ChainData& data,
                                         const Eigen::VectorXd& q, Eigen::Isometry3d* tool_W) {
  kinematics::forwardKinematics(robot.chain, data, q);
  std::vector<render::Capsule> arm;
  for (const auto& c : robot.collision.capsules) {
    if (c.link_index < 0) continue;
    const Eigen::Isometry3d X_W_L = robot.X_W_B * kinematics::linkPose(robot.chain, data, c.link_index);
    render::Capsule cap;
    cap.from_W = X_W_L * c.from_L;
    cap.to_W = X_W_L * c.to_L;
    cap.radius_m = c.radius_m;
    cap.color = c.gripper ? render::Color::rgb8(150, 150, 160) : render::Color::rgb8(205, 205, 212);
    arm.push_back(cap);
  }
  if (tool_W) *tool_W = robot.X_W_B * data.X_B_G;
  return arm;
}

bool chainPosture(const kinematics::ChainModel& chain, const std::vector<std::string>& names,
                  const std::vector<double>& positions, Eigen::VectorXd& q) {
  if (names.size() != positions.size()) return false;
  q.resize(chain.dof());
  for (int j = 0; j < chain.dof(); ++j) {
    const auto it = std::find(names.begin(), names.end(), chain.joints[j].name);
    if (it == names.end()) return false;
    q[j] = positions[static_cast<std::size_t>(it - names.begin())];
    if (!std::isfinite(q[j])) return false;
  }
  return true;
}

ArmDrawing armAtActions(const kinematics::Robot& robot, const planning::Plan& plan,
                        const core::ObjectDims& dims, int only, std::uint64_t seed) {
  if (only >= static_cast<int>(plan.actions.size()))
    throw std::invalid_argument("--arm-action " + std::to_string(only + 1) + ": the plan has " +
                                std::to_string(plan.actions.size()) + " actions");
  const std::vector<core::Part> parts = core::objectParts(dims);
  kinematics::ChainData data(robot.chain);
  kinematics::IkOptions ik = robot.ik;
  ik.free_axis_G = robot.reach.free_axis_G;
  ik.free_angle_rad = robot.reach.free_angle_rad;
  std::mt19937_64 rng(seed);
  const Eigen::Isometry3d X_B_W = robot.X_W_B.inverse();
  ArmDrawing out;
  for (int i = 0; i < static_cast<int>(plan.actions.size()); ++i) {
    if (only >= 0 && i != only) continue;
    const planning::PlanAction& a = plan.actions[i];
    if (a.part < 0 || a.part >= static_cast<int>(parts.size()))
      throw std::invalid_argument("plan: action " + std::to_string(i + 1) + " acts on part " +
                                  std::to_string(a.part) + " of a " + std::to_string(parts.size()) +
                                  "-part object");
    // the gripper pose of the action in W (eq. 5) and in the chain base (eq. 6-7)
    const core::GripperPose gp = core::gripperInWorld(a.before, dims, parts[a.part], a.gripper_ori);
    const kinematics::IkResult r =
        kinematics::solveIk(robot.chain, data, X_B_W * gp.X_WG, robot.home_seeds, ik, rng);
    if (r.status != kinematics::IkStatus::Solved) {
      ++out.unsolved;
      continue;
    }
    Eigen::Isometry3d tool_W;
    out.arms.push_back(armCapsules(robot, data, r.q, &tool_W));
    out.tools_W.push_back(tool_W);
    out.actions.push_back(i);
  }
  return out;
}

}  // namespace pushgrasp::report
