// config/sim.yaml (the arm world's settings) and the names of the arm world's enums.

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/physics/arm_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pushgrasp::physics {
namespace {

// optional keys keep their defaults; present keys are validated against a range
void num(const core::ConfigReader& r, const char* key, double& v, double lo, double hi) {
  if (r.has(key)) v = r.number(key, lo, hi);
}
// a positive physical quantity with an upper bound (a huge value would run a step or a command
// for ever, or allocate without limit)
void pos(const core::ConfigReader& r, const char* key, double& v, double hi) {
  if (!r.has(key)) return;
  v = r.positive(key);
  if (v > hi) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", hi);
    r.fail(key, std::string("expected a positive number of at most ") + text);
  }
}
void integer(const core::ConfigReader& r, const char* key, int& v, int lo, int hi) {
  if (r.has(key)) v = r.integer(key, lo, hi);
}

ArmWorldSettings fromReader(const core::ConfigReader& top, const std::string& text, const EngineSettings& base) {
  ArmWorldSettings c;
  c.file = top.file();
  c.hash = core::hashHex(text);
  c.engine = base;
  if (!top.has("sim")) top.fail("sim", "missing section");
  const auto r = top.child("sim");
  if (r.has("engine")) {
    const auto e = r.child("engine");
    num(e, "timestep_s", c.engine.timestep_s, 1e-5, 0.01);
    num(e, "gravity_m_s2", c.engine.gravity_m_s2, 0, 100);
    num(e, "bullet_margin_m", c.engine.bullet_margin_m, 0, 0.005);
    integer(e, "bullet_solver_iterations", c.engine.bullet_solver_iterations, 1, 1000);
    integer(e, "bullet_free_solver_iterations", c.engine.bullet_free_solver_iterations, 1, 1000);
    num(e, "bullet_erp", c.engine.bullet_erp, 0, 1);
  }
  if (r.has("ode")) {  // the ODE arm world (learner.yaml's engines.ode keys and ranges)
    const auto o = r.child("ode");
    num(o, "erp", c.engine.ode_erp, 0, 1);
    num(o, "cfm", c.engine.ode_cfm, 0, 1);
    num(o, "surface_layer_m", c.engine.ode_surface_layer_m, 0, 0.005);
    num(o, "max_correcting_vel_m_s", c.engine.ode_max_correcting_vel_m_s, 0, 100);
    integer(o, "max_contacts", c.engine.ode_max_contacts, 1, 64);
    num(o, "stop_fudge_factor", c.ode_stop_fudge_factor, 0, 1);
  }
  pos(r, "state_rate_hz", c.state_rate_hz, 10000);
  num(r, "arm_friction", c.arm_friction, 0, 10);
  num(r, "table_friction", c.table_friction, 0, 10);
  pos(r, "rest_linear_m_s", c.rest_linear_m_s, 10);
  pos(r, "rest_angular_rad_s", c.rest_angular_rad_s, 100);
  num(r, "settle_limit_s", c.settle_limit_s, 0, 600);
  if (r.has("drive")) {
    const auto d = r.child("drive");
    auto& s = c.drive;
    num(d, "kp", s.kp, 1e-3, 1);
    num(d, "kd", s.kd, 0, 10);
    pos(d, "max_speed_rad_s", s.max_speed_rad_s, 100);
    pos(d, "effort_scale", s.effort_scale, 1000);
    pos(d, "min_link_mass_kg", s.min_link_mass_kg, 100);
    pos(d, "min_link_inertia", s.min_link_inertia, 100);
    pos(d, "start_tolerance_rad", s.start_tolerance_rad, 6.3);
    pos(d, "goal_tolerance_rad", s.goal_tolerance_rad, 6.3);
    pos(d, "settle_timeout_s", s.settle_timeout_s, 3600);
    integer(d, "max_points", s.max_points, 1, 100000);
    pos(d, "max_duration_s", s.max_duration_s, 86400);
  }
  if (r.has("gripper")) {
    const auto g = r.child("gripper");
    auto& s = c.gripper;
    pos(g, "max_width_m", s.max_width_m, 1);
    num(g, "min_width_m", s.min_width_m, 0, 1);
    pos(g, "pad_thickness_m", s.pad_thickness_m, 0.1);
    pos(g, "pad_length_m", s.pad_length_m, 0.5);
    pos(g, "pad_depth_m", s.pad_depth_m, 0.5);
    num(g, "pad_offset_y_m", s.pad_offset_y_m, -0.2, 0.2);
    pos(g, "pad_mass_kg", s.pad_mass_kg, 10);
    num(g, "pad_friction", s.pad_friction, 0, 10);
    pos(g, "max_force_n", s.max_force_n, 10000);
    pos(g, "speed_m_s", s.speed_m_s, 10);
    pos(g, "width_tolerance_m", s.width_tolerance_m, 0.1);
    pos(g, "hold_speed_m_s", s.hold_speed_m_s, 10);
    pos(g, "hold_s", s.hold_s, 60);
    if (g.has("pads_replace_fingers")) s.pads_replace_fingers = g.boolean("pads_replace_fingers");
    if (s.min_width_m >= s.max_width_m) g.fail("min_width_m", "must be below max_width_m");
  }
  if (r.has("camera")) {
    const auto k = r.child("camera");
    auto& s = c.camera;
    num(k, "rate_hz", s.rate_hz, 0.1, 10000);
    num(k, "noise_position_m", s.noise_position_m, 0, 0.1);
    if (k.has("noise_yaw_deg")) s.noise_yaw_rad = k.number("noise_yaw_deg", 0, 90) * M_PI / 180.0;
  }
  top.checkAllRead();  // a key no loader read is refused with its path
  return c;
}

}  // namespace

ArmWorldSettings loadArmWorldSettings(const std::filesystem::path& file, const EngineSettings& base) {
  // read once through the checked file layer: the same text is parsed and hashed
  const std::string text = core::readFile(file, core::kMaxConfigBytes);
  return fromReader(core::ConfigReader::parse(text, file.string()), text, base);
}

ArmWorldSettings loadArmWorldSettings(const core::Config& config) {
  const EngineSettings base = loadLearnerConfig(config.learner_file).engine_settings;
  const std::filesystem::path file = config.file.parent_path() / "sim.yaml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    ArmWorldSettings s;
    s.engine = base;
    return s;
  }
  return loadArmWorldSettings(file, base);
}

ArmWorldSettings parseArmWorldSettings(const std::string& text, const std::string& name, const EngineSettings& base) {
  return fromReader(core::ConfigReader::parse(text, name), text, base);
}

std::string armStatusName(ArmStatus s) {
  switch (s) {
    case ArmStatus::Idle: return "idle";
    case ArmStatus::Tracking: return "tracking";
    case ArmStatus::Done: return "done";
    case ArmStatus::Refused: return "refused";
  }
  return "unknown";
}

std::string armRefusalName(ArmRefusal r) {
  switch (r) {
    case ArmRefusal::None: return "none";
    case ArmRefusal::Empty: return "empty";
    case ArmRefusal::NotFinite: return "not_finite";
    case ArmRefusal::JointNames: return "joint_names";
    case ArmRefusal::Times: return "times";
    case ArmRefusal::JointLimits: return "joint_limits";
    case ArmRefusal::VelocityLimits: return "velocity_limits";
    case ArmRefusal::StartMismatch: return "start_mismatch";
    case ArmRefusal::TooLarge: return "too_large";
    case ArmRefusal::WrongRobot: return "wrong_robot";
  }
  return "unknown";
}

std::string gripperStatusName(GripperStatus s) {
  switch (s) {
    case GripperStatus::Idle: return "idle";
    case GripperStatus::Moving: return "moving";
    case GripperStatus::Done: return "done";
    case GripperStatus::Refused: return "refused";
  }
  return "unknown";
}

bool ContactReport::otherThan(const std::vector<std::string>& allowed) const {
  for (const std::string& l : object_links) {
    if (l == kThumbPadLink || l == kFingerPadLink) continue;
    if (std::find(allowed.begin(), allowed.end(), l) == allowed.end()) return true;
  }
  return false;
}

}  // namespace pushgrasp::physics
