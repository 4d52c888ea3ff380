#include "pushgrasp/kinematics/path.hpp"

#include <cmath>

namespace pushgrasp::kinematics {

std::string pathStatusName(PathStatus s) {
  switch (s) {
    case PathStatus::Ok: return "ok";
    case PathStatus::IkFailed: return "ik_failed";
    case PathStatus::JointJump: return "joint_jump";
    case PathStatus::Collision: return "collision";
  }
  return "unknown";
}

PathStatus checkCartesianPath(const ChainModel& model, const CollisionModel& collision,
                              ChainData& data, const Eigen::VectorXd& q_start,
                              const Eigen::Vector3d& dir_B, const PathOptions& path,
                              const IkOptions& ik, std::mt19937_64& rng) {
  forwardKinematics(model, data, q_start);
  const Eigen::Isometry3d X_start = data.X_B_G;
  const int steps = std::max(1, static_cast<int>(std::ceil(path.length_m / path.step_m - 1e-9)));
  IkOptions wp = ik;  // each waypoint: the full pose, from the previous solution only
  wp.free_angle_rad = 0;
  wp.restarts = 0;
  // DLS from the previous waypoint; when it stalls at a joint limit, NLopt's bounded SLSQP finishes
  wp.method = path.nlopt_max_evaluations > 0 ? IkMethod::DlsThenNlopt : IkMethod::Dls;
  wp.nlopt_max_evaluations = path.nlopt_max_evaluations;
  wp.max_iterations = path.max_iterations;
  wp.timeout_s = 0;
  Eigen::VectorXd q = q_start;
  for (int k = 1; k <= steps; ++k) {
    Eigen::Isometry3d X = X_start;
    X.translation() += dir_B * (path.length_m * k / steps);
    const IkResult r = solveIk(model, data, X, std::span<const Eigen::VectorXd>(&q, 1), wp, rng);
    if (r.status != IkStatus::Solved) return PathStatus::IkFailed;
    if ((r.q - q).cwiseAbs().maxCoeff() > path.max_joint_step_rad) return PathStatus::JointJump;
    q = r.q;
    forwardKinematics(model, data, q);
    if (inCollision(model, data, collision)) return PathStatus::Collision;
  }
  return PathStatus::Ok;
}

PathStatus checkCartesianPathFromEnd(const ChainModel& model, const CollisionModel& collision,
                                     ChainData& data, const Eigen::VectorXd& q_start,
                                     const Eigen::Vector3d& dir_B, const PathOptions& path,
                                     const IkOptions& ik, std::mt19937_64& rng) {
  forwardKinematics(model, data, q_start);
  Eigen::Isometry3d X_end = data.X_B_G;
  X_end.translation() += dir_B * path.length_m;
  IkOptions end = ik;  // the full end pose, from the start posture only
  end.free_angle_rad = 0;
  end.restarts = 0;
  end.timeout_s = 0;
  const IkResult r = solveIk(model, data, X_end, std::span<const Eigen::VectorXd>(&q_start, 1), end, rng);
  if (r.status != IkStatus::Solved) return PathStatus::IkFailed;
  forwardKinematics(model, data, r.q);
  if (inCollision(model, data, collision)) return PathStatus::Collision;
  return checkCartesianPath(model, collision, data, r.q, -dir_B, path, ik, rng);
}

}  // namespace pushgrasp::kinematics
