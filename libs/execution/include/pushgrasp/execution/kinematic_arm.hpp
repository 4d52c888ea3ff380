#pragma once
// The arm's joint trajectory for a gripper motion, solved with libs/kinematics along the
// Cartesian path (what a bridge to the real robot would consume on PUSHGRASP_JOINT_TRAJECTORY).

#include "pushgrasp/execution/executor.hpp"

#include "pushgrasp/kinematics/robot.hpp"

namespace pushgrasp::execution {

class KinematicArm : public ArmSolver {
 public:
  explicit KinematicArm(kinematics::Robot robot, double step_m = 0.005);
  pushgrasp::joint_trajectory_t solve(const std::vector<Eigen::Vector3d>& waypoints_W, int gripper_world_ori,
                                      double speed_m_s) override;

 private:
  kinematics::Robot robot_;
  kinematics::ChainData data_;
  double step_m_;
  std::mt19937_64 rng_{12345};
  Eigen::VectorXd last_;
};

}  // namespace pushgrasp::execution
