#include "pushgrasp/physics/settings.hpp"

#include "pushgrasp/core/util.hpp"

namespace pushgrasp::physics {
namespace {

// optional keys keep their defaults; present keys are validated against a range
void num(const core::ConfigReader& r, const char* key, double& v, double lo, double hi) {
  if (r.has(key)) v = r.number(key, lo, hi);
}
// positive, and at most `hi`: no setting of a simulated trial is unbounded (a speed of 1e300 or a
// settle time of a year would run a trial forever)
void pos(const core::ConfigReader& r, const char* key, double& v, double hi) {
  if (!r.has(key)) return;
  r.positive(key);            // > 0, with its own message
  v = r.number(key, 0, hi);  // and the range, with the reader's message
}
void integer(const core::ConfigReader& r, const char* key, int& v, int lo, int hi) {
  if (r.has(key)) v = r.integer(key, lo, hi);
}

LearnerConfig fromReader(const core::ConfigReader& top, const std::string& text) {
  LearnerConfig c;
  c.file = top.file();
  c.hash = core::hashHex(text);
  if (!top.has("learner")) top.fail("learner", "missing section");
  const auto r = top.child("learner");
  if (r.has("engine")) {
    c.engine = r.string("engine");
    if (c.engine != "bullet" && c.engine != "ode") r.fail("engine", "expected bullet or ode, got '" + c.engine + "'");
  }
  if (r.has("engines")) {
    const auto e = r.child("engines");
    auto& s = c.engine_settings;
    num(e, "timestep_s", s.timestep_s, 1e-5, 0.01);
    num(e, "gravity_m_s2", s.gravity_m_s2, 0, 100);
    pos(e, "table_half_extent_m", s.table_half_extent_m, 10);
    pos(e, "table_thickness_m", s.table_thickness_m, 1);
    if (e.has("bullet")) {
      const auto b = e.child("bullet");
      num(b, "margin_m", s.bullet_margin_m, 0, 0.005);
      integer(b, "solver_iterations", s.bullet_solver_iterations, 1, 1000);
      num(b, "erp", s.bullet_erp, 0, 1);
      if (b.has("split_impulse")) s.bullet_split_impulse = b.boolean("split_impulse");
    }
    if (e.has("ode")) {
      const auto o = e.child("ode");
      num(o, "erp", s.ode_erp, 0, 1);
      num(o, "cfm", s.ode_cfm, 0, 1);
      num(o, "surface_layer_m", s.ode_surface_layer_m, 0, 0.005);
      num(o, "max_correcting_vel_m_s", s.ode_max_correcting_vel_m_s, 0, 100);
      integer(o, "max_contacts", s.ode_max_contacts, 1, 64);
    }
  }
  if (r.has("push")) {
    const auto p = r.child("push");
    auto& s = c.push;
    integer(p, "trials_per_part", s.trials_per_part, 1, 1000000);
    pos(p, "speed_m_s", s.speed_m_s, 10);
    num(p, "offset_max_m", s.offset_max_m, 0, 0.05);
    num(p, "tilt_cone_deg", s.tilt_cone_deg, 0, 60);
    pos(p, "pusher_radius_m", s.pusher_radius_m, 0.1);
    pos(p, "pusher_mass_ratio", s.pusher_mass_ratio, 1e4);
    num(p, "pusher_friction", s.pusher_friction, 0, 10);
    num(p, "contact_gap_m", s.contact_gap_m, 0, 0.01);
    pos(p, "settle_max_s", s.settle_max_s, 60);
    pos(p, "settle_linear_m_s", s.settle_linear_m_s, 1);
    pos(p, "settle_angular_rad_s", s.settle_angular_rad_s, 100);
    integer(p, "settle_steps", s.settle_steps, 1, 100000);
    num(p, "lean_tolerance_deg", s.lean_tolerance_deg, 0, 45);
  }
  if (r.has("grasp")) {
    const auto g = r.child("grasp");
    auto& s = c.grasp;
    integer(g, "trials_per_roll", s.trials_per_roll, 1, 1000000);
    num(g, "offset_max_m", s.offset_max_m, 0, 0.05);
    pos(g, "close_force_n", s.close_force_n, 1000);
    pos(g, "lift_height_m", s.lift_height_m, 1);
    pos(g, "lift_speed_m_s", s.lift_speed_m_s, 10);
    num(g, "hold_s", s.hold_s, 0, 10);
    pos(g, "close_s", s.close_s, 10);
    num(g, "tolerance_deg", s.tolerance_deg, 0, 180);
    num(g, "lifted_fraction", s.lifted_fraction, 0, 1);
    pos(g, "max_opening_m", s.max_opening_m, 1);
    pos(g, "pad_thickness_m", s.pad_thickness_m, 0.1);
    pos(g, "thumb_pad_m", s.thumb_pad_m, 0.2);
    pos(g, "finger_pad_length_m", s.finger_pad_length_m, 0.2);
    pos(g, "finger_pad_width_m", s.finger_pad_width_m, 0.2);
    num(g, "finger_tip_offset_m", s.finger_tip_offset_m, -0.1, 0.1);
    pos(g, "pad_mass_kg", s.pad_mass_kg, 100);
    num(g, "pad_friction", s.pad_friction, 0, 10);
    pos(g, "stiffness_n_m", s.stiffness_n_m, 1e7);
    num(g, "damping_n_s_m", s.damping_n_s_m, 0, 1e6);
    num(g, "table_clearance_m", s.table_clearance_m, 0, 0.05);
  }
  if (r.has("prior")) {
    const auto p = r.child("prior");
    num(p, "push_alpha", c.prior.push_alpha, 0, 1e6);
    num(p, "grasp_a", c.prior.grasp_a, 0, 1e6);
    num(p, "grasp_b", c.prior.grasp_b, 0, 1e6);
  }
  if (r.has("experience")) {
    const auto x = r.child("experience");
    num(x, "push_weight", c.experience.push_weight, 0, 1e6);
    num(x, "grasp_weight", c.experience.grasp_weight, 0, 1e6);
  }
  top.checkAllRead();  // a key no loader read is refused with its path
  return c;
}

}  // namespace

LearnerConfig loadLearnerConfig(const std::filesystem::path& file) {
  const std::string text = core::readFile(file, core::kMaxConfigBytes);
  return fromReader(core::ConfigReader::parse(text, file.string()), text);
}

LearnerConfig parseLearnerConfig(const std::string& text, const std::string& name) {
  return fromReader(core::ConfigReader::parse(text, name), text);
}

}  // namespace pushgrasp::physics
