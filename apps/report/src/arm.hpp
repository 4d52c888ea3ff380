#pragma once
// The arm at each push of a plan, for the plan figure: IK of the gripper pose of the action
// (eq. 5-7 with the table III orientation), FK of the solution, the collision capsules of the
// links posed in W and the tool frame G1 (so the push direction can be checked by eye).

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/render/scene.hpp"

#include <cstdint>
#include <vector>

namespace pushgrasp::report {

struct ArmDrawing {
  std::vector<std::vector<render::Capsule>> arms;  // one capsule set per solved action
  std::vector<Eigen::Isometry3d> tools_W;          // the tool frame G1 of each solved action
  std::vector<int> actions;                        // which actions (0-based) were drawn
  int unsolved = 0;                                // actions whose IK found no solution
};

/// The robot's collision capsules posed in W at joint vector `q` (chain order), and the tool
/// frame G1 in W.
std::vector<render::Capsule> armCapsules(const kinematics::Robot& robot, kinematics::ChainData& data,
                                         const Eigen::VectorXd& q, Eigen::Isometry3d* tool_W);

/// A measured posture (joint names and positions as a driver sends them) as the chain's joint
/// vector; false when a moving joint of the chain is not among the names or a value is not finite.
bool chainPosture(const kinematics::ChainModel& chain, const std::vector<std::string>& names,
                  const std::vector<double>& positions, Eigen::VectorXd& q);

/// Poses the arm for every action of `plan` (only action `only` when >= 0). IK uses the robot's
/// home seeds, then random restarts from `seed` (same seed, same drawing); the tool may turn
/// about its push axis as in the reach maps (robot.yaml reach.free_angle_deg).
ArmDrawing armAtActions(const kinematics::Robot& robot, const planning::Plan& plan,
                        const core::ObjectDims& dims, int only, std::uint64_t seed);

}  // namespace pushgrasp::report
