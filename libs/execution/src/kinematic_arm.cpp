#include "pushgrasp/execution/kinematic_arm.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <cmath>

namespace pushgrasp::execution {

KinematicArm::KinematicArm(kinematics::Robot robot, double step_m)
    : robot_(std::move(robot)), data_(robot_.chain), step_m_(step_m), last_(robot_.chain.midLimits()) {}

pushgrasp::joint_trajectory_t KinematicArm::solve(const std::vector<Eigen::Vector3d>& waypoints_W,
                                                  int gripper_world_ori, double speed_m_s) {
  pushgrasp::joint_trajectory_t t{};
  t.utime = messaging::nowUtime();
  t.robot = robot_.name;
  t.joint_names = robot_.chain.jointNames();
  t.num_joints = static_cast<int32_t>(t.joint_names.size());
  t.feasible = true;
  if (waypoints_W.empty()) return t;

  // densify the Cartesian path, then solve each point seeded by the previous solution
  std::vector<Eigen::Vector3d> points{waypoints_W.front()};
  std::vector<double> times{0.0};
  for (std::size_t i = 1; i < waypoints_W.size(); ++i) {
    const Eigen::Vector3d d = waypoints_W[i] - waypoints_W[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / step_m_)));
    for (int k = 1; k <= n; ++k) {
      points.push_back(waypoints_W[i - 1] + d * (static_cast<double>(k) / n));
      times.push_back(times.back() + d.norm() / n / speed_m_s);
    }
  }
  const Eigen::Matrix3d R_WG = core::orientationRotation(gripper_world_ori);
  kinematics::IkOptions options = robot_.ik;
  options.free_axis_G = robot_.reach.free_axis_G;
  options.free_angle_rad = robot_.reach.free_angle_rad;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = R_WG;
    X_WG.translation() = points[i];
    const Eigen::Isometry3d X_BG = robot_.X_W_B.inverse() * X_WG;
    std::vector<Eigen::VectorXd> seeds{last_};
    for (const Eigen::VectorXd& s : robot_.home_seeds) seeds.push_back(s);
    const kinematics::IkResult r = kinematics::solveIk(robot_.chain, data_, X_BG, seeds, options, rng_);
    if (r.status != kinematics::IkStatus::Solved) t.feasible = false;
    if (r.q.size() == robot_.chain.dof()) last_ = r.q;
    t.positions.emplace_back(last_.data(), last_.data() + last_.size());
    t.time.push_back(times[i]);
  }
  t.num_points = static_cast<int32_t>(t.time.size());
  return t;
}

}  // namespace pushgrasp::execution
