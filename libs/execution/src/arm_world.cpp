#include "pushgrasp/execution/arm_world.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/util.hpp"

#include <chrono>
#include <cmath>

namespace pushgrasp::execution {
namespace {

constexpr double kJoinSpeedRadS = 0.5;   // from the measured posture to a path's first waypoint
constexpr double kLimitMarginRad = 1e-4;  // commands stay this far inside the joint limits

Observation toObservation(const physics::ObjectObservation& o) {
  Observation s;
  s.position_W = o.position_W;
  s.q_WO = o.q_WO;
  s.pose = o.pose;
  s.on_table = o.on_table;
  return s;
}

}  // namespace

// --- the World over a driver ----------------------------------------------------------------

ArmDriverWorld::ArmDriverWorld(std::unique_ptr<ArmDriver> driver, const kinematics::Robot& robot)
    : driver_(std::move(driver)), joint_names_(robot.chain.jointNames()), robot_name_(robot.name),
      lower_(robot.chain.lowerLimits().array() + kLimitMarginRad), upper_(robot.chain.upperLimits().array() - kLimitMarginRad) {
  // the pushing surface: the links the last joint moves (the hand); the pads are always allowed
  for (const kinematics::LinkFrame& l : robot.chain.links)
    if (l.joint == robot.chain.dof() - 1) allowed_links_.push_back(l.name);
}

WorldStatus ArmDriverWorld::resetTurned(const TaskSpec& task, double yaw_offset_rad, std::string& why) {
  physics::WorldReset r;
  r.id = next_id_++;
  r.task_id = task.task_id;
  r.object = task.object;
  r.pose = task.start;
  r.yaw_offset_rad = yaw_offset_rad;
  r.seed = task.seed;
  task_id_ = task.task_id;
  action_ = 0;
  object_ = task.object;
  gripper_closed_ = false;
  return driver_->reset(r, task.engine, why) ? WorldStatus::Done : WorldStatus::Failed;
}

WorldStatus ArmDriverWorld::observe(Observation& seen, std::string& why) {
  physics::ObjectObservation o;
  if (!driver_->observe(o, why)) return WorldStatus::Failed;
  seen = toObservation(o);
  return WorldStatus::Done;
}

bool ArmDriverWorld::execute(const std::vector<JointPath>& paths, ActionReport& report, std::int64_t task_id,
                             int action, const std::function<bool(const JointPath&)>& stop) {
  const auto wall = std::chrono::steady_clock::now();
  const double cpu = core::threadCpuSeconds();
  const double t0 = driver_->armState().time_s;
  double error_sum = 0, error_time = 0;
  bool ok = true;
  for (const JointPath& path : paths) {
    // the gripper first, where the path wants it otherwise
    if (path.gripper_closed != gripper_closed_) {
      physics::GripperCommand g;
      g.id = next_id_++;
      g.mode = path.gripper_closed ? physics::GripperMode::Close : physics::GripperMode::Open;
      physics::GripperState gs;
      if (!driver_->grip(g, gs, report.reason)) {
        ok = false;
        break;
      }
      if (gs.status == physics::GripperStatus::Refused) {
        report.reason = "gripper command refused: " + gs.reason;
        ok = false;
        break;
      }
      gripper_closed_ = path.gripper_closed;
    }
    // the trajectory: the waypoints after the path's start (the driver starts from the measured posture)
    physics::ArmCommand c;
    c.id = next_id_++;
    c.task_id = task_id;
    c.action_index = action;
    c.motion = jointPathKindName(path.kind);
    c.robot = robot_name_;
    c.joint_names = joint_names_;
    // inside the limits (IK may end a hair outside them: its tolerance); from the measured
    // posture, which may lag the planned one: the first waypoint no sooner than kJoinSpeedRadS
    // allows, the rest shifted by as much
    for (std::size_t i = 1; i < path.q.size(); ++i) {
      c.time_s.push_back(path.time_s[i]);
      c.positions.push_back(path.q[i].cwiseMax(lower_).cwiseMin(upper_));
    }
    const Eigen::VectorXd q_now = driver_->armState().q;
    if (!c.positions.empty() && q_now.size() == c.positions.front().size()) {
      const double shift =
          std::max(0.0, (c.positions.front() - q_now).cwiseAbs().maxCoeff() / kJoinSpeedRadS - c.time_s.front());
      for (double& t : c.time_s) t += shift;
    }
    if (c.positions.empty()) continue;
    physics::ArmState st;
    if (!driver_->track(c, st, report.reason)) {
      ok = false;
      break;
    }
    if (st.status == physics::ArmStatus::Refused) {
      report.reason = "the " + c.motion + " trajectory was refused (" + physics::armRefusalName(st.refusal) + "): " + st.reason;
      ok = false;
      break;
    }
    error_sum += st.mean_tool_error_m * st.duration_s;
    error_time += st.duration_s;
    report.max_tracking_error_m = std::max(report.max_tracking_error_m, st.max_tool_error_m);
    std::vector<std::string> allowed = allowed_links_;
    if (st.contacts.otherThan(allowed)) report.arm_contact = true;
    for (const std::string& l : st.contacts.table_links)
      if (l != physics::kThumbPadLink && l != physics::kFingerPadLink) report.table_contact = true;
    if (stop && stop(path)) break;
  }
  report.mean_tracking_error_m = error_time > 0 ? error_sum / error_time : 0;
  report.sim_time_s = driver_->armState().time_s - t0;
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  report.cpu_time_s = core::threadCpuSeconds() - cpu;
  report.status = ok ? WorldStatus::Done : WorldStatus::Failed;
  return ok;
}

ActionReport ArmDriverWorld::push(const Observation&, const PushCommand& cmd) {
  ActionReport r;
  r.tool_start_W = cmd.contact_W;
  r.tool_end_W = cmd.contact_W + cmd.length_m * cmd.direction_W;
  execute(cmd.arm, r, task_id_, action_++);
  return r;
}

ActionReport ArmDriverWorld::graspAndPlace(const Observation& seen, const GraspCommand& cmd) {
  ActionReport r;
  r.tool_start_W = cmd.contact_W;
  // after the lift: held when the camera sees the object come up (section III-A2's test)
  const double rest_z = core::restingHeight(object_.dims, seen.pose.ori);
  const auto stop = [&](const JointPath& p) {
    if (p.kind != JointPath::Kind::Lift) return false;
    physics::ObjectObservation o;
    std::string why;
    r.grasped = driver_->observe(o, why) && o.position_W.z() > rest_z + 0.5 * (p.q.size() > 1 ? 0.03 : 0.0);
    return !r.grasped;
  };
  if (execute(cmd.arm, r, task_id_, action_++, stop) && !r.grasped) {
    // the object slipped: open and leave it where it lies
    const JointPath open{JointPath::Kind::Release, {0.0}, {driver_->armState().q}, false, true, {}, -1};
    ActionReport o;
    if (!execute({open}, o, task_id_, action_ - 1)) {
      r.status = o.status;
      r.reason = o.reason;
    }
    r.sim_time_s += o.sim_time_s;
    r.wall_time_s += o.wall_time_s;
    r.cpu_time_s += o.cpu_time_s;
  }
  r.tool_end_W = cmd.contact_W;
  return r;
}

// --- in process -----------------------------------------------------------------------------

InProcessArmDriver::InProcessArmDriver(const kinematics::Robot& robot, const core::TableConfig& table,
                                       const physics::ArmWorldSettings& settings)
    : robot_(robot), table_(table), settings_(settings) {}

bool InProcessArmDriver::reset(const physics::WorldReset& r, physics::Engine engine, std::string& why) {
  try {
    if (!world_ || engine != engine_ || !(object_.dims.x == r.object.dims.x && object_.dims.y == r.object.dims.y &&
                                          object_.dims.z == r.object.dims.z && object_.mass_kg == r.object.mass_kg &&
                                          object_.friction == r.object.friction)) {
      world_.reset();
      world_ = std::make_unique<physics::ArmWorld>(robot_, table_, r.object, settings_, r.seed, engine);
      engine_ = engine;
      object_ = r.object;
    }
    world_->reset(r.object, r.pose, r.q, r.seed, r.yaw_offset_rad);
  } catch (const std::invalid_argument& e) {
    why = e.what();
    return false;
  }
  return true;
}

bool InProcessArmDriver::track(const physics::ArmCommand& c, physics::ArmState& state, std::string&) {
  const physics::CommandResult r = world_->commandTrajectory(c);
  // until idle: the world bounds that itself (done at most settle_timeout_s after the last
  // waypoint, the object's settling at most settle_limit_s after that), as pushgrasp-sim's clock
  // does with --rate max; the cap only guards against a world that never stops
  if (r.accepted()) world_->runUntilIdle(c.time_s.back() + settings_.drive.settle_timeout_s + settings_.settle_limit_s + kArmSettleLimitS);
  state = world_->armState();
  return true;
}

bool InProcessArmDriver::grip(const physics::GripperCommand& c, physics::GripperState& state, std::string&) {
  const physics::CommandResult r = world_->commandGripper(c);
  if (r.accepted()) world_->runUntilIdle(settings_.settle_limit_s + 2 * kArmSettleLimitS);
  state = world_->gripperState();
  return true;
}

bool InProcessArmDriver::observe(physics::ObjectObservation& o, std::string&) {
  o = world_->observation();
  return true;
}

physics::ArmState InProcessArmDriver::armState() const { return world_ ? world_->armState() : physics::ArmState{}; }

Eigen::Isometry3d InProcessArmDriver::objectPose() const {
  return world_ ? world_->objectPose() : Eigen::Isometry3d::Identity();
}

}  // namespace pushgrasp::execution
