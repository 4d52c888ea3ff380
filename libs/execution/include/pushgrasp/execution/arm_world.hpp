#pragma once
// The worlds with an arm: the executor's joint motions (arm_motion.hpp) executed by a robot
// driver that speaks the robot-driver protocol (physics/arm_world.hpp: a joint trajectory in,
// the measured joint state, gripper state and a camera's object reports out).
//  - `arm`: the arm world of libs/physics in this process (benches);
//  - `lcm`: pushgrasp-sim over LCM (lcm_world.hpp), what a bridge to a real robot would speak.
// Both drive their world through the same ArmDriverWorld, command for command: each segment is
// sent when the world is at rest, and the next one only once it is at rest again, so the same
// task and seed give the same run in both.

#include "pushgrasp/execution/world.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/arm_world.hpp"

#include <functional>
#include <memory>

namespace pushgrasp::execution {

/// What a world with an arm must do; every call may fail (a silent or dead driver) with `why`.
class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  virtual std::string name() const = 0;
  virtual std::string engine() const = 0;
  /// Resets the world to `r` (in `engine` where the driver can choose) and waits until it answers.
  virtual bool reset(const physics::WorldReset& r, physics::Engine engine, std::string& why) = 0;
  /// Sends the trajectory and waits until the world is at rest again; `state` is the arm's
  /// state then (status Done, or Refused with the reason).
  virtual bool track(const physics::ArmCommand& c, physics::ArmState& state, std::string& why) = 0;
  /// Sends the gripper command and waits until the world is at rest again.
  virtual bool grip(const physics::GripperCommand& c, physics::GripperState& state, std::string& why) = 0;
  /// The camera's latest report of the object.
  virtual bool observe(physics::ObjectObservation& o, std::string& why) = 0;
  /// The arm's latest measured state.
  virtual physics::ArmState armState() const = 0;
  /// The object's true pose (a driver without ground truth: its latest report).
  virtual Eigen::Isometry3d objectPose() const = 0;
};

/// The World over an ArmDriver: pushes and grasps as the joint paths of the commands.
class ArmDriverWorld : public World {
 public:
  /// `robot` names the hand link (the pushing surface: contacts there are not arm contacts).
  ArmDriverWorld(std::unique_ptr<ArmDriver> driver, const kinematics::Robot& robot);
  std::string name() const override { return driver_->name(); }
  std::string engine() const override { return driver_->engine(); }
  WorldStatus reset(const TaskSpec& task, std::string& why) override { return resetTurned(task, 0.0, why); }
  /// The driver's reset with the object turned (physics::WorldReset::yaw_offset_rad); a driver
  /// that cannot turn it (pushgrasp-sim over LCM) refuses any offset but 0.
  WorldStatus resetTurned(const TaskSpec& task, double yaw_offset_rad, std::string& why) override;
  WorldStatus observe(Observation& seen, std::string& why) override;
  Eigen::Isometry3d truePose() const override { return driver_->objectPose(); }
  ActionReport push(const Observation& seen, const PushCommand& cmd) override;
  ActionReport graspAndPlace(const Observation& seen, const GraspCommand& cmd) override;
  bool needsArmMotions() const override { return true; }
  Eigen::VectorXd armPosture() const override { return driver_->armState().q; }
  bool padsClosed() const override { return gripper_closed_; }
  ArmDriver& driver() { return *driver_; }

 private:
  /// Executes paths in order (gripper commands where gripper_closed changes); `until` stops
  /// after the path of that kind when `stop` says so (a grasp that did not hold).
  bool execute(const std::vector<JointPath>& paths, ActionReport& report, std::int64_t task_id, int action,
               const std::function<bool(const JointPath&)>& stop = {});

  std::unique_ptr<ArmDriver> driver_;
  std::vector<std::string> joint_names_, allowed_links_;
  std::string robot_name_;
  Eigen::VectorXd lower_, upper_;
  std::int64_t next_id_ = 1, task_id_ = 0;
  int action_ = 0;
  core::ObjectSpec object_;
  bool gripper_closed_ = false;
};

/// The arm world of libs/physics in this process (`arm`). The physics world is built on the
/// first reset and again when a task names another object or engine.
class InProcessArmDriver : public ArmDriver {
 public:
  InProcessArmDriver(const kinematics::Robot& robot, const core::TableConfig& table,
                     const physics::ArmWorldSettings& settings);
  std::string name() const override { return "arm"; }
  std::string engine() const override { return world_ ? physics::engineName(engine_) : "bullet"; }
  bool reset(const physics::WorldReset& r, physics::Engine engine, std::string& why) override;
  bool track(const physics::ArmCommand& c, physics::ArmState& state, std::string& why) override;
  bool grip(const physics::GripperCommand& c, physics::GripperState& state, std::string& why) override;
  bool observe(physics::ObjectObservation& o, std::string& why) override;
  physics::ArmState armState() const override;
  Eigen::Isometry3d objectPose() const override;
  physics::ArmWorld* world() { return world_.get(); }

 private:
  const kinematics::Robot& robot_;
  core::TableConfig table_;
  physics::ArmWorldSettings settings_;
  std::unique_ptr<physics::ArmWorld> world_;
  core::ObjectSpec object_;
  physics::Engine engine_ = physics::Engine::Bullet;
};

/// Seconds of simulated time a command may take beyond its last waypoint before the executor
/// stops waiting for the world to come to rest.
inline constexpr double kArmSettleLimitS = 5.0;

}  // namespace pushgrasp::execution
