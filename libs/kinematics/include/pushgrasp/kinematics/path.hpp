#pragma once
// Cartesian path check (section II-A, III-A1): from a solved pose, move the tool along a straight
// line (3 cm along the tip for a push, 3 cm up along world z for a lift) keeping its orientation;
// waypoints every few mm are solved from the previous one. The path is smooth when no joint jumps
// more than max_joint_step_rad between waypoints and every waypoint is collision-free.

#include "pushgrasp/kinematics/chain.hpp"
#include "pushgrasp/kinematics/collision.hpp"
#include "pushgrasp/kinematics/ik.hpp"

#include <string>

namespace pushgrasp::kinematics {

struct PathOptions {
  double length_m = 0.03;           // push length / lift height
  double step_m = 0.005;            // waypoint spacing
  double max_joint_step_rad = 0.2;  // largest joint change between consecutive waypoints
  int max_iterations = 30;          // IK iterations per waypoint (solved from the previous one)
  int nlopt_max_evaluations = 40;   // NLopt SLSQP finish of a waypoint DLS leaves unsolved (at a limit); 0: none
};

enum class PathStatus { Ok, IkFailed, JointJump, Collision };
std::string pathStatusName(PathStatus s);  // "ok", "ik_failed", "joint_jump", "collision"

/// Checks the straight tool path from FK(q_start) along unit direction dir_B (base frame B),
/// orientation fixed. The start configuration itself is not collision-checked here.
PathStatus checkCartesianPath(const ChainModel& model, const CollisionModel& collision,
                              ChainData& data, const Eigen::VectorXd& q_start,
                              const Eigen::Vector3d& dir_B, const PathOptions& path,
                              const IkOptions& ik, std::mt19937_64& rng);

/// The same straight path found from its far end: solves the end pose FK(q_start) + length * dir_B
/// (orientation fixed) seeded by q_start, requires it collision-free, then checks the path back
/// along -dir_B to the start pose. Ok means a smooth collision-free path between the two poses
/// exists (run backwards it starts at the start pose, in a posture that may differ from q_start):
/// a start posture pinned at a joint limit the forward walk cannot leave is not a verdict on the
/// pose.
PathStatus checkCartesianPathFromEnd(const ChainModel& model, const CollisionModel& collision,
                                     ChainData& data, const Eigen::VectorXd& q_start,
                                     const Eigen::Vector3d& dir_B, const PathOptions& path,
                                     const IkOptions& ik, std::mt19937_64& rng);

}  // namespace pushgrasp::kinematics
