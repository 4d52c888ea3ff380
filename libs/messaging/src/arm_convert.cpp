#include "pushgrasp/messaging/arm_convert.hpp"

#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/physics/arm_world.hpp"

#include <cmath>
#include <stdexcept>

namespace pushgrasp::messaging {
namespace {

[[noreturn]] void bad(const std::string& type, const std::string& field, const std::string& what) {
  throw std::invalid_argument(type + "." + field + ": " + what);
}

void requireFinite(const std::string& type, const std::string& field, double v) {
  if (!std::isfinite(v)) bad(type, field, "not a finite number");
}

void requireCount(const std::string& type, const std::string& field, long long v, long long hi) {
  if (v < 0 || v > hi) bad(type, field, std::to_string(v) + " is outside 0.." + std::to_string(hi));
}

void requireSize(const std::string& type, const std::string& field, std::size_t size, long long n) {
  if (static_cast<long long>(size) != n)
    bad(type, field, "holds " + std::to_string(size) + " values, the count says " + std::to_string(n));
}

void requireId(const std::string& type, const std::string& field, std::int64_t id) {
  if (id <= 0) bad(type, field, std::to_string(id) + " is not positive");
}

Eigen::Quaterniond unitQuaternion(const std::string& type, const std::string& field, const double q[4]) {
  for (int i = 0; i < 4; ++i) requireFinite(type, field, q[i]);
  const Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
  const double norm = r.norm();
  if (std::abs(norm - 1.0) > 1e-3) bad(type, field, "not a unit quaternion (norm " + std::to_string(norm) + ")");
  // unit to rounding: kept as sent, bit for bit (renormalizing changes the last bits, and an
  // observation over LCM must be the one the in-process world gives)
  return std::abs(norm - 1.0) <= 1e-12 ? r : r.normalized();
}

std::vector<std::string> links(const std::string& type, const std::string& field, int n,
                               const std::vector<std::string>& v) {
  requireCount(type, "num_" + field, n, kMaxContactLinks);
  requireSize(type, field, v.size(), n);
  return v;
}

}  // namespace

std::int64_t simUtime(double time_s) { return static_cast<std::int64_t>(std::llround(time_s * 1e6)); }

pushgrasp::arm_command_t toMsg(const physics::ArmCommand& c) {
  pushgrasp::arm_command_t m{};
  m.utime = nowUtime();
  m.command_id = c.id;
  m.task_id = c.task_id;
  m.action_index = c.action_index;
  m.motion = c.motion;
  m.robot = c.robot;
  int n = static_cast<int>(c.joint_names.size());
  if (n == 0 && !c.positions.empty()) n = static_cast<int>(c.positions.front().size());
  m.num_joints = n;
  m.joint_names = c.joint_names;
  m.joint_names.resize(static_cast<std::size_t>(n));
  m.num_points = static_cast<int>(c.time_s.size());
  m.time = c.time_s;
  m.positions.assign(c.time_s.size(), std::vector<double>(static_cast<std::size_t>(n), 0.0));
  for (std::size_t k = 0; k < c.time_s.size() && k < c.positions.size(); ++k)
    for (int j = 0; j < n && j < c.positions[k].size(); ++j) m.positions[k][static_cast<std::size_t>(j)] = c.positions[k][j];
  return m;
}

physics::ArmCommand fromMsg(const pushgrasp::arm_command_t& m) {
  const std::string t = "arm_command_t";
  requireId(t, "command_id", m.command_id);
  requireCount(t, "num_joints", m.num_joints, kMaxArmJoints);
  requireCount(t, "num_points", m.num_points, kMaxTrajectoryPoints);
  requireSize(t, "joint_names", m.joint_names.size(), m.num_joints);
  requireSize(t, "time", m.time.size(), m.num_points);
  requireSize(t, "positions", m.positions.size(), m.num_points);
  physics::ArmCommand c;
  c.id = m.command_id;
  c.task_id = m.task_id;
  c.action_index = m.action_index;
  c.motion = m.motion;
  c.robot = m.robot;
  c.joint_names = m.joint_names;
  c.time_s = m.time;
  c.positions.reserve(m.positions.size());
  for (const std::vector<double>& row : m.positions) {
    requireSize(t, "positions[]", row.size(), m.num_joints);
    c.positions.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), static_cast<Eigen::Index>(row.size())));
  }
  return c;
}

pushgrasp::arm_state_t toMsg(const physics::ArmState& s, const std::string& robot,
                             const std::vector<std::string>& joint_names, std::int64_t reset_id) {
  pushgrasp::arm_state_t m{};
  m.utime = simUtime(s.time_s);
  m.reset_id = reset_id;
  m.robot = robot;
  m.engine = s.engine;
  const auto n = static_cast<std::size_t>(s.q.size());
  m.num_joints = static_cast<int>(n);
  m.joint_names = joint_names;
  m.joint_names.resize(n);
  m.position.assign(s.q.data(), s.q.data() + n);
  m.velocity.assign(n, 0.0);
  m.effort.assign(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    if (static_cast<Eigen::Index>(j) < s.qdot.size()) m.velocity[j] = s.qdot[static_cast<Eigen::Index>(j)];
    if (static_cast<Eigen::Index>(j) < s.effort.size()) m.effort[j] = s.effort[static_cast<Eigen::Index>(j)];
  }
  m.command_id = s.command_id;
  m.status = static_cast<int>(s.status);
  m.refusal = static_cast<int>(s.refusal);
  m.reason = s.reason;
  m.time_from_start = s.time_from_start_s;
  m.duration = s.duration_s;
  const Eigen::Vector3d p = s.X_WG.translation();
  const Eigen::Quaterniond q(s.X_WG.linear());
  for (int i = 0; i < 3; ++i) m.tool_position[i] = p[i];
  m.tool_quaternion[0] = q.w();
  m.tool_quaternion[1] = q.x();
  m.tool_quaternion[2] = q.y();
  m.tool_quaternion[3] = q.z();
  m.tool_error = s.tool_error_m;
  m.mean_tool_error = s.mean_tool_error_m;
  m.max_tool_error = s.max_tool_error_m;
  m.max_joint_error = s.max_joint_error_rad;
  m.num_object_links = static_cast<int>(s.contacts.object_links.size());
  m.object_links = s.contacts.object_links;
  m.num_table_links = static_cast<int>(s.contacts.table_links.size());
  m.table_links = s.contacts.table_links;
  return m;
}

physics::ArmState fromMsg(const pushgrasp::arm_state_t& m) {
  const std::string t = "arm_state_t";
  requireCount(t, "num_joints", m.num_joints, kMaxArmJoints);
  requireSize(t, "joint_names", m.joint_names.size(), m.num_joints);
  requireSize(t, "position", m.position.size(), m.num_joints);
  requireSize(t, "velocity", m.velocity.size(), m.num_joints);
  requireSize(t, "effort", m.effort.size(), m.num_joints);
  if (m.status < 0 || m.status > 3) bad(t, "status", std::to_string(m.status) + " is not IDLE, TRACKING, DONE or REFUSED");
  if (m.refusal < 0 || m.refusal > 9) bad(t, "refusal", "unknown refusal " + std::to_string(m.refusal));
  physics::ArmState s;
  s.engine = m.engine;
  s.time_s = static_cast<double>(m.utime) * 1e-6;
  const auto n = static_cast<Eigen::Index>(m.num_joints);
  s.q.resize(n);
  s.qdot.resize(n);
  s.effort.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    requireFinite(t, "position", m.position[k]);
    requireFinite(t, "velocity", m.velocity[k]);
    requireFinite(t, "effort", m.effort[k]);
    s.q[j] = m.position[k];
    s.qdot[j] = m.velocity[k];
    s.effort[j] = m.effort[k];
  }
  s.command_id = m.command_id;
  s.status = static_cast<physics::ArmStatus>(m.status);
  s.refusal = static_cast<physics::ArmRefusal>(m.refusal);
  s.reason = m.reason;
  for (double v : {m.time_from_start, m.duration, m.tool_error, m.mean_tool_error, m.max_tool_error, m.max_joint_error})
    requireFinite(t, "time_from_start/duration/errors", v);
  s.time_from_start_s = m.time_from_start;
  s.duration_s = m.duration;
  for (int i = 0; i < 3; ++i) requireFinite(t, "tool_position", m.tool_position[i]);
  s.X_WG.setIdentity();
  s.X_WG.linear() = unitQuaternion(t, "tool_quaternion", m.tool_quaternion).toRotationMatrix();
  s.X_WG.translation() = Eigen::Vector3d(m.tool_position[0], m.tool_position[1], m.tool_position[2]);
  s.tool_error_m = m.tool_error;
  s.mean_tool_error_m = m.mean_tool_error;
  s.max_tool_error_m = m.max_tool_error;
  s.max_joint_error_rad = m.max_joint_error;
  s.contacts.object_links = links(t, "object_links", m.num_object_links, m.object_links);
  s.contacts.table_links = links(t, "table_links", m.num_table_links, m.table_links);
  return s;
}

pushgrasp::gripper_command_t toMsg(const physics::GripperCommand& c) {
  pushgrasp::gripper_command_t m{};
  m.utime = nowUtime();
  m.command_id = c.id;
  m.mode = static_cast<int>(c.mode);
  m.width = c.width_m;
  m.max_force = c.max_force_n;
  return m;
}

physics::GripperCommand fromMsg(const pushgrasp::gripper_command_t& m) {
  const std::string t = "gripper_command_t";
  requireId(t, "command_id", m.command_id);
  if (m.mode < 0 || m.mode > 2) bad(t, "mode", std::to_string(m.mode) + " is not OPEN, CLOSE or WIDTH");
  physics::GripperCommand c;
  c.id = m.command_id;
  c.mode = static_cast<physics::GripperMode>(m.mode);
  c.width_m = m.width;
  c.max_force_n = m.max_force;
  return c;
}

pushgrasp::gripper_state_t toMsg(const physics::GripperState& s, std::int64_t reset_id) {
  pushgrasp::gripper_state_t m{};
  m.utime = simUtime(s.time_s);
  m.reset_id = reset_id;
  m.command_id = s.command_id;
  m.status = static_cast<int>(s.status);
  m.reason = s.reason;
  m.width = s.width_m;
  m.target_width = s.target_width_m;
  m.velocity = s.velocity_m_s;
  m.force = s.force_n;
  m.holding = s.holding;
  return m;
}

physics::GripperState fromMsg(const pushgrasp::gripper_state_t& m) {
  const std::string t = "gripper_state_t";
  if (m.status < 0 || m.status > 3) bad(t, "status", std::to_string(m.status) + " is not IDLE, MOVING, DONE or REFUSED");
  for (double v : {m.width, m.target_width, m.velocity, m.force}) requireFinite(t, "width/target_width/velocity/force", v);
  physics::GripperState s;
  s.time_s = static_cast<double>(m.utime) * 1e-6;
  s.command_id = m.command_id;
  s.status = static_cast<physics::GripperStatus>(m.status);
  s.reason = m.reason;
  s.width_m = m.width;
  s.target_width_m = m.target_width;
  s.velocity_m_s = m.velocity;
  s.force_n = m.force;
  s.holding = m.holding;
  return s;
}

pushgrasp::sim_control_t toMsg(const physics::WorldReset& r) {
  pushgrasp::sim_control_t m{};
  m.utime = nowUtime();
  m.control_id = r.id;
  m.command = pushgrasp::sim_control_t::RESET;
  m.task_id = r.task_id;
  m.object = toMsg(r.object);
  m.pose = toMsg(r.pose);
  const auto n = static_cast<std::size_t>(r.q.size());
  m.num_joints = static_cast<int>(n);
  m.joint_names = r.joint_names;
  m.joint_names.resize(n);
  m.positions.assign(r.q.data(), r.q.data() + n);
  m.seed = static_cast<std::int64_t>(r.seed);
  return m;
}

physics::WorldReset fromMsg(const pushgrasp::sim_control_t& m) {
  const std::string t = "sim_control_t";
  requireId(t, "control_id", m.control_id);
  if (m.command != pushgrasp::sim_control_t::RESET) bad(t, "command", "unknown command " + std::to_string(m.command));
  requireCount(t, "num_joints", m.num_joints, kMaxArmJoints);
  requireSize(t, "joint_names", m.joint_names.size(), m.num_joints);
  requireSize(t, "positions", m.positions.size(), m.num_joints);
  if (m.seed < 0) bad(t, "seed", std::to_string(m.seed) + " is negative");
  physics::WorldReset r;
  r.id = m.control_id;
  r.task_id = m.task_id;
  r.object = fromMsg(m.object);
  r.pose = fromMsg(m.pose);
  r.joint_names = m.joint_names;
  r.q.resize(m.num_joints);
  for (int j = 0; j < m.num_joints; ++j) {
    requireFinite(t, "positions", m.positions[static_cast<std::size_t>(j)]);
    r.q[j] = m.positions[static_cast<std::size_t>(j)];
  }
  r.seed = static_cast<std::uint64_t>(m.seed);
  return r;
}

pushgrasp::object_state_t toMsg(const physics::ObjectObservation& o, std::int64_t task_id) {
  pushgrasp::object_state_t m{};
  m.utime = simUtime(o.time_s);
  m.task_id = task_id;
  m.action_index = -1;
  for (int i = 0; i < 3; ++i) m.position[i] = o.position_W[i];
  m.quaternion[0] = o.q_WO.w();
  m.quaternion[1] = o.q_WO.x();
  m.quaternion[2] = o.q_WO.y();
  m.quaternion[3] = o.q_WO.z();
  m.pose = toMsg(o.pose);
  m.on_table = o.on_table;
  return m;
}

physics::ObjectObservation observationFromMsg(const pushgrasp::object_state_t& m) {
  const std::string t = "object_state_t";
  physics::ObjectObservation o;
  o.time_s = static_cast<double>(m.utime) * 1e-6;
  for (int i = 0; i < 3; ++i) requireFinite(t, "position", m.position[i]);
  o.position_W = Eigen::Vector3d(m.position[0], m.position[1], m.position[2]);
  o.q_WO = unitQuaternion(t, "quaternion", m.quaternion);
  o.pose = fromMsg(m.pose);
  o.on_table = m.on_table;
  return o;
}

}  // namespace pushgrasp::messaging
