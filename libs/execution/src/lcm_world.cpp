#include "pushgrasp/execution/lcm_world.hpp"

#include "pushgrasp/messaging/arm_convert.hpp"
#include "pushgrasp/messaging/channels.hpp"

#include <chrono>
#include <cstdio>

namespace pushgrasp::execution {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

}  // namespace

LcmArmDriver::LcmArmDriver(messaging::Bus& bus, const kinematics::Robot& robot, LcmWorldSettings settings,
                           std::function<void()> waiting)
    : bus_(bus), robot_(robot.name), settings_(settings), waiting_(std::move(waiting)) {
  bus_.subscribe<pushgrasp::arm_state_t>(messaging::kChannelArmState, [this](const pushgrasp::arm_state_t& m) {
    physics::ArmState s = messaging::fromMsg(m);  // throws (refused, counted) on garbage
    if (!m.robot.empty() && !robot_.empty() && m.robot != robot_)
      throw std::invalid_argument("arm_state_t.robot: '" + m.robot + "', expected '" + robot_ + "'");
    prev_arm_time_s_ = arm_ ? arm_->time_s : -1;
    arm_ = std::move(s);
    arm_reset_id_ = m.reset_id;
    last_arm_ = Clock::now();
    ++arm_states_;
  });
  bus_.subscribe<pushgrasp::gripper_state_t>(messaging::kChannelGripperState,
                                             [this](const pushgrasp::gripper_state_t& m) { gripper_ = messaging::fromMsg(m); });
  bus_.subscribe<pushgrasp::object_state_t>(messaging::kChannelObjectState, [this](const pushgrasp::object_state_t& m) {
    if (m.action_index >= 0) return;  // the executor's own observations, not the camera's
    object_ = messaging::observationFromMsg(m);
    object_task_ = m.task_id;
    ++object_states_;
  });
}

bool LcmArmDriver::waitFor(const std::function<bool()>& done, const std::function<void()>& resend,
                           const std::string& what, std::string& why) {
  const Clock::time_point started = Clock::now();
  Clock::time_point sent = started;
  while (true) {
    bus_.handle(10);
    if (done()) return true;
    if (waiting_) waiting_();
    // silent: no arm state for silence_timeout_s (none since we started waiting counts from then)
    const double quiet = arm_states_ > 0 && last_arm_ > started ? since(last_arm_) : since(started);
    if (quiet > settings_.silence_timeout_s) {
      why = "pushgrasp-sim silent: no PUSHGRASP_ARM_STATE for " + seconds(quiet) + " while waiting for " + what;
      return false;
    }
    if (resend && since(sent) > settings_.resend_s) {
      resend();
      sent = Clock::now();
    }
  }
}

bool LcmArmDriver::reset(const physics::WorldReset& r, physics::Engine engine, std::string& why) {
  // SIM_CONTROL's reset names a pose of the 72 orientations: a turned start has no field there
  if (r.yaw_offset_rad != 0) {
    why = "the lcm world resets the object at its orientation's yaw only (SIM_CONTROL has no yaw offset)";
    return false;
  }
  const pushgrasp::sim_control_t msg = messaging::toMsg(r);
  const auto send = [&] { bus_.publish(messaging::kChannelSimControl, msg); };
  send();
  const std::int64_t frames = object_states_;
  if (!waitFor([&] { return arm_ && arm_reset_id_ == r.id; }, send, "the reset", why)) return false;
  // a simulation in another engine than the task's would give another run than the in-process
  // world of that engine (a real robot's driver reports none)
  if (!arm_->engine.empty() && arm_->engine != physics::engineName(engine)) {
    why = "pushgrasp-sim runs " + arm_->engine + ", the task asks for " + physics::engineName(engine) +
          " (start pushgrasp-sim --engine " + physics::engineName(engine) + ")";
    return false;
  }
  // the camera's first frame of this task
  return waitFor([&] { return object_ && object_task_ == r.task_id && object_states_ > frames; }, send,
                 "the first object state", why);
}

bool LcmArmDriver::track(const physics::ArmCommand& c, physics::ArmState& state, std::string& why) {
  const pushgrasp::arm_command_t msg = messaging::toMsg(c);
  const auto send = [&] {
    if (!(arm_ && arm_->command_id == c.id)) bus_.publish(messaging::kChannelArmCommand, msg);
  };
  bus_.publish(messaging::kChannelArmCommand, msg);
  double done_at = -1;
  const bool ok = waitFor(
      [&] {
        if (!arm_ || arm_->command_id != c.id) return false;
        if (arm_->status == physics::ArmStatus::Refused) return true;
        if (arm_->status != physics::ArmStatus::Done) return false;
        if (done_at < 0) done_at = arm_->time_s;
        // at rest: the driver's clock stopped (two states at the same time), or done long enough
        return prev_arm_time_s_ == arm_->time_s || arm_->time_s - done_at >= settings_.rest_after_done_s;
      },
      send, "arm command " + std::to_string(c.id) + " (" + c.motion + ")", why);
  if (ok) state = *arm_;
  return ok;
}

bool LcmArmDriver::grip(const physics::GripperCommand& c, physics::GripperState& state, std::string& why) {
  const pushgrasp::gripper_command_t msg = messaging::toMsg(c);
  const auto send = [&] {
    if (!(gripper_ && gripper_->command_id == c.id)) bus_.publish(messaging::kChannelGripperCommand, msg);
  };
  bus_.publish(messaging::kChannelGripperCommand, msg);
  double done_at = -1;
  const bool ok = waitFor(
      [&] {
        if (!gripper_ || gripper_->command_id != c.id || !arm_) return false;
        if (gripper_->status == physics::GripperStatus::Refused) return true;
        if (gripper_->status != physics::GripperStatus::Done) return false;
        if (done_at < 0) done_at = arm_->time_s;
        return prev_arm_time_s_ == arm_->time_s || arm_->time_s - done_at >= settings_.rest_after_done_s;
      },
      send, "gripper command " + std::to_string(c.id), why);
  if (ok) state = *gripper_;
  return ok;
}

bool LcmArmDriver::observe(physics::ObjectObservation& o, std::string& why) {
  // a frame taken at rest: the next one the driver sends
  const std::int64_t frames = object_states_;
  if (!waitFor([&] { return object_ && object_states_ > frames; }, {}, "an object state", why)) return false;
  o = *object_;
  return true;
}

Eigen::Isometry3d LcmArmDriver::objectPose() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (object_) {
    X.linear() = object_->q_WO.toRotationMatrix();
    X.translation() = object_->position_W;
  }
  return X;
}

}  // namespace pushgrasp::execution
