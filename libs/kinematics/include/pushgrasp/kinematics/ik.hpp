#pragma once
// Inverse kinematics of the tool frame (section III-A1: "compute the Inverse Kinematics on the
// position corresponding to the cell"; section V-B: +-30 deg tolerance about the tool axis).
//
// Fast path: damped least squares / Levenberg-Marquardt on the weighted pose error with joint
// limits (projection + active set). Constrained fallback: NLopt (LD_SLSQP) on the same weighted
// objective with the joint limits as bounds and the Jacobian as gradient. The result is always
// verified by forward kinematics: NLopt's return code is never trusted (2.7.1 can report
// success at infeasible points and throw on roundoff while leaving its best x).

#include "pushgrasp/kinematics/chain.hpp"
#include "pushgrasp/kinematics/collision.hpp"

#include <Eigen/Geometry>

#include <random>
#include <span>
#include <string>

namespace pushgrasp::kinematics {

enum class IkMethod { Dls, Nlopt, DlsThenNlopt };

struct IkOptions {
  double position_tolerance_m = 1e-5;
  double orientation_tolerance_rad = 1e-5;
  double orientation_weight_m = 0.2;  // m per rad in the objective (a 0.2 m lever arm)
  int max_iterations = 60;            // per attempt
  int restarts = 10;                  // random restarts after the given seeds
  double timeout_s = 0;               // time limit per solve, 0: none (keeps builds reproducible)
  bool cpu_time_clock = false;        // timeout on this thread's CPU time instead of wall time
  int stall_iterations = 4;           // give an attempt up after this many steps of < 10 % progress
  double nlopt_gate = 0.02;           // DlsThenNlopt: NLopt only when DLS ended within this weighted error
  IkMethod method = IkMethod::DlsThenNlopt;
  int nlopt_max_evaluations = 150;
  /// Free rotation of the tool about free_axis_G (tool frame) within +-free_angle_rad;
  /// 0 asks for the full pose.
  Eigen::Vector3d free_axis_G = Eigen::Vector3d::UnitY();
  double free_angle_rad = 0;
};

enum class IkStatus {
  Solved,       // FK of q is within tolerance of the target (up to the free rotation)
  Unreachable,  // the target is farther than the chain's reach bound: rejected without solving
  NoSolution,   // every attempt failed (or the timeout hit)
};
std::string statusName(IkStatus s);  // "solved", "unreachable", "no_solution"

struct IkResult {
  IkStatus status = IkStatus::NoSolution;
  Eigen::VectorXd q;                 // best joint vector found (within limits)
  double free_angle_rad = 0;         // rotation about the free axis used: FK(q) = target * Rot(axis, -angle)
  double position_error_m = 0;       // of the best q, by FK
  double orientation_error_rad = 0;  // of the best q, by FK, after the free rotation
  int iterations = 0;
  int attempts = 0;
};

/// Solves IK for the tool pose X_B_target (in the chain base B), trying `seeds` in order, then
/// up to options.restarts random configurations drawn from `rng` (uniform in the limits).
/// Never throws for unreachable targets; throws std::invalid_argument for a seed of wrong size.
IkResult solveIk(const ChainModel& model, ChainData& data, const Eigen::Isometry3d& X_B_target,
                 std::span<const Eigen::VectorXd> seeds, const IkOptions& options,
                 std::mt19937_64& rng);

/// Uniform double in [0, 1) from the top 53 bits (bit-reproducible across platforms).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
/// A configuration drawn uniformly within the joint limits.
Eigen::VectorXd randomConfiguration(const ChainModel& model, std::mt19937_64& rng);

/// Position and orientation error of the tool at q against a target, with the free rotation
/// about free_axis_G chosen optimally within +-free_angle_rad (0: full pose). Runs FK.
struct PoseError {
  double position_m = 0;
  double orientation_rad = 0;
  double free_angle_rad = 0;
};
PoseError poseError(const ChainModel& model, ChainData& data, const Eigen::VectorXd& q,
                    const Eigen::Isometry3d& X_B_target, const Eigen::Vector3d& free_axis_G,
                    double free_angle_rad);

/// Settings of the collision-aware posture repair.
struct RepairOptions {
  int max_rounds = 6;          // null-space lift + pose re-convergence rounds
  double margin_m = 0.004;     // lift offending capsules this far beyond their allowed reach
  double max_step_rad = 0.35;  // largest joint change of one null-space step
};

/// Posture repair of a solved IK result whose arm touches the table (section V-B: the table is a
/// collision object): keeps the tool pose (up to the free rotation of `options`) and moves the
/// arm in the null space of the 6xN task Jacobian (the free angle included) so that the lowest
/// points of the offending capsules rise above the table top (their point Jacobians, projected
/// into that null space), then re-converges the pose by damped least squares. Returns Solved with
/// the repaired q when FK verifies the pose within tolerance and the arm is collision-free,
/// NoSolution otherwise (q: the last posture tried). Deterministic (no random numbers).
IkResult repairCollision(const ChainModel& model, ChainData& data, const CollisionModel& collision,
                         const Eigen::Isometry3d& X_B_target, const IkResult& start, const IkOptions& options,
                         const RepairOptions& repair = {});

/// Joint-limit avoidance in the null space of the tool pose: moves a solved IK result's joints
/// `fraction` of the way towards mid-limits (normalized by each joint's range) along the null space
/// of the 6xN task Jacobian (free angle included), re-converging the pose by damped least
/// squares, for `rounds` rounds. A posture away from the limits keeps room for the Cartesian path
/// checks (section III-A1). Returns Solved with the new q when FK verifies the pose, NoSolution
/// otherwise (q: the start). Not collision-checked. Deterministic.
IkResult centerPosture(const ChainModel& model, ChainData& data, const Eigen::Isometry3d& X_B_target,
                       const IkResult& start, const IkOptions& options, int rounds = 3, double fraction = 0.5,
                       double max_step_rad = 0.35);

}  // namespace pushgrasp::kinematics
