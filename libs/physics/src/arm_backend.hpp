#pragma once
// The arm world's engine backends (internal to libs/physics). arm_world.cpp holds everything that
// does not depend on the engine: the model built from the URDF (inertias, limits, shapes per
// link), command checks, trajectory interpolation, the tracking and gripper state machines, the
// camera and the contact report. A backend builds that model in one engine and steps it:
// bullet/bullet_arm_world.cpp (btMultiBody) and ode/ode_arm_world.cpp (ODE bodies and joints).

#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/arm_world.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pushgrasp::physics::detail {

/// A body frame C at a moving link's centre of mass along its principal axes: X_JC (in the
/// joint frame J) and the principal moments (kg m^2).
struct BodyFrame {
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal = Eigen::Vector3d::Ones();
  double mass = 1;
};

/// The engine-neutral model of the arm world, fixed at construction. Slots: 0..n-1 the moving
/// joints' links, n the thumb pad, n + 1 the finger pad (its joint coordinate is the width
/// between the pads' inner faces), n + 2 the base link.
struct ArmModel {
  kinematics::Robot robot;
  core::TableConfig table;
  ArmWorldSettings settings;
  int n = 0;
  Eigen::VectorXd lower, upper, vlimit, elimit;  // URDF limits (rad or m), min(URDF, max_speed), URDF effort x scale
  std::vector<std::string> joint_names;
  std::vector<BodyFrame> frames;                 // per moving joint
  std::vector<std::string> link_names;           // per slot
  std::vector<std::vector<int>> shapes_of;       // indices into robot.collision.shapes per slot
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_Clast_G = Eigen::Isometry3d::Identity();  // tool frame in the last link's body frame
  double dt = 0.002;

  int thumbSlot() const { return n; }
  int fingerSlot() const { return n + 1; }
  int baseSlot() const { return n + 2; }
  /// The lower / upper end stop of joint j (0..n-1) or of the finger (n + 1: the width range).
  double lo(int j) const { return j == fingerSlot() ? settings.gripper.min_width_m : lower[j]; }
  double hi(int j) const { return j == fingerSlot() ? settings.gripper.max_width_m : upper[j]; }
};

/// Reads the URDF again (inertias, effort and velocity limits) and builds the model. Throws
/// std::invalid_argument for an unreadable URDF or a joint without usable limits.
ArmModel buildArmModel(const kinematics::Robot& robot, const core::TableConfig& table, const ArmWorldSettings& settings);

/// Principal moments of a solid box of mass m and half extents `half`.
Eigen::Vector3d boxInertia(double m, const Eigen::Vector3d& half);

/// What a step asks the drives for: joint positions and velocities (chain order) and the finger's
/// width target and force limit (N).
struct ArmTargets {
  Eigen::VectorXd q, v;
  double finger_width_m = 0;
  double finger_force_n = 0;
};

/// What one step found: contacts as bit masks over the slots, and the end stops.
struct StepReport {
  std::uint64_t object_mask = 0, table_mask = 0;  // slots touching the object / the table
  double limit_excess = 0;   // the largest excess past an arm joint's limit the solver left (rad or m)
  int end_stops = 0;         // arm joints put back on a limit in this step
  bool arm_contact = false;  // an arm link or pad had contact points (Bullet: solved with the full iterations)
};

class ArmBackend {
 public:
  virtual ~ArmBackend() = default;
  /// A fresh world: the table, the object `object` at X_WO at rest, the arm at rest at q (within
  /// the limits), the gripper open at max_width_m.
  virtual void build(const core::ObjectSpec& object, const Eigen::Isometry3d& X_WO, const Eigen::VectorXd& q) = 0;
  /// One step of dt towards the targets, then the end stops.
  virtual StepReport step(const ArmTargets& targets) = 0;
  /// Joint j's coordinate / rate (0..n-1, or fingerSlot(): the width and its rate).
  virtual double jointPos(int j) const = 0;
  virtual double jointVel(int j) const = 0;
  /// The drive's force (N m, N for the finger, along the joint's positive direction) in the last step.
  virtual double jointEffort(int j) const = 0;
  virtual Eigen::Isometry3d objectPose() const = 0;
  virtual Eigen::Vector3d objectLinearVelocity() const = 0;
  virtual Eigen::Vector3d objectAngularVelocity() const = 0;
  /// Takes the object out of the world (it fell off the table).
  virtual void removeObject() = 0;
  /// Pose in W of moving link j's body frame C.
  virtual Eigen::Isometry3d bodyPose(int j) = 0;
};

std::unique_ptr<ArmBackend> makeBulletArmBackend(const ArmModel& model);
std::unique_ptr<ArmBackend> makeOdeArmBackend(const ArmModel& model);

}  // namespace pushgrasp::physics::detail
