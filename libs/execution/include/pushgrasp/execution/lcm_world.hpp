#pragma once
// The `lcm` world: pushgrasp-sim (or a bridge to a real robot) over the robot-driver protocol.
// Sends PUSHGRASP_SIM_CONTROL (reset to the task's start), PUSHGRASP_ARM_COMMAND and
// PUSHGRASP_GRIPPER_COMMAND; reads PUSHGRASP_ARM_STATE, PUSHGRASP_GRIPPER_STATE and
// PUSHGRASP_OBJECT_STATE. A command is sent when the world is at rest and done when its state
// says so and the world is at rest again (two states with the same driver time, or the command
// done for rest_after_done_s of driver time when the driver's clock runs on). A driver that
// sends no ARM_STATE for silence_timeout_s of wall time is silent or dead: the call fails with
// that reason (the executor then ends the task failed). Unanswered commands are sent again every
// resend_s. Garbage on these channels is refused and counted (messaging::Bus::rejected).

#include "pushgrasp/execution/arm_world.hpp"
#include "pushgrasp/messaging/bus.hpp"

#include <functional>
#include <optional>

namespace pushgrasp::execution {

struct LcmWorldSettings {
  double silence_timeout_s = 3.0;   // wall seconds without ARM_STATE: the driver is silent
  double resend_s = 1.0;            // wall seconds before an unanswered command is sent again
  double rest_after_done_s = 5.0;   // driver seconds after done that count as at rest (real-time drivers; kArmSettleLimitS)
};

class LcmArmDriver : public ArmDriver {
 public:
  /// `waiting` is called while the driver waits (a service ticks its heartbeat there).
  LcmArmDriver(messaging::Bus& bus, const kinematics::Robot& robot, LcmWorldSettings settings = {},
               std::function<void()> waiting = {});
  std::string name() const override { return "lcm"; }
  /// The engine the driver reports in ARM_STATE (pushgrasp-sim --engine; empty before its first state).
  std::string engine() const override { return arm_ ? arm_->engine : std::string(); }
  bool reset(const physics::WorldReset& r, physics::Engine engine, std::string& why) override;
  bool track(const physics::ArmCommand& c, physics::ArmState& state, std::string& why) override;
  bool grip(const physics::GripperCommand& c, physics::GripperState& state, std::string& why) override;
  bool observe(physics::ObjectObservation& o, std::string& why) override;
  physics::ArmState armState() const override { return arm_ ? *arm_ : physics::ArmState{}; }
  Eigen::Isometry3d objectPose() const override;

 private:
  /// Handles the bus until `done()` (true) or silence (false, `why` set); `resend` every resend_s.
  bool waitFor(const std::function<bool()>& done, const std::function<void()>& resend, const std::string& what,
               std::string& why);

  messaging::Bus& bus_;
  std::string robot_;
  LcmWorldSettings settings_;
  std::function<void()> waiting_;
  std::optional<physics::ArmState> arm_;
  std::int64_t arm_reset_id_ = 0;
  std::optional<physics::GripperState> gripper_;
  std::optional<physics::ObjectObservation> object_;
  std::int64_t object_task_ = 0;
  std::int64_t arm_states_ = 0, object_states_ = 0;  // received so far
  double prev_arm_time_s_ = -1;  // driver time of the state before the latest
  std::chrono::steady_clock::time_point last_arm_{};
};

}  // namespace pushgrasp::execution
