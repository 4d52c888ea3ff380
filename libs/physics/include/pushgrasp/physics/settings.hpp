#pragma once
// Settings of the simulated learning trials (section III-A2/3, V-A), read from config/learner.yaml.
// Every value has a comment in the YAML file saying why it was chosen.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/learning/experience.hpp"

#include <filesystem>
#include <string>

namespace pushgrasp::physics {

/// Physics engine settings shared by both backends and the ones specific to each.
struct EngineSettings {
  double timestep_s = 0.002;       // fixed step of both engines
  double gravity_m_s2 = 9.81;
  double table_half_extent_m = 0.25;  // the simulated table is a box, larger than the 3x3 grid
  double table_thickness_m = 0.03;
  // Bullet
  double bullet_margin_m = 0.0005;    // collision margin of boxes (default 0.04 m is > the object)
  int bullet_solver_iterations = 30;
  // the arm world's steps in which no arm link or pad has a contact point (its joint motors are
  // then the arm's only rows, warm-started from the step before); 0: bullet_solver_iterations.
  // Not used by the learning scene.
  int bullet_free_solver_iterations = 0;
  double bullet_erp = 0.2;
  bool bullet_split_impulse = true;
  // ODE
  double ode_erp = 0.2;
  double ode_cfm = 1e-5;
  double ode_surface_layer_m = 0.0002;
  double ode_max_correcting_vel_m_s = 0.1;
  int ode_max_contacts = 4;
};

/// Push trials (section III-A3, V-A).
struct PushSettings {
  int trials_per_part = 40;        // L_P per (canonical orientation, part)
  double speed_m_s = 0.1;          // pusher speed along the push direction
  double offset_max_m = 0.005;     // contact point: part centre + uniform offset in the facet plane
  double tilt_cone_deg = 15;       // push direction: -normal tilted uniformly within this cone
  double pusher_radius_m = 0.005;  // the paper's 0.5 cm sphere
  double pusher_mass_ratio = 10;   // pusher mass / object mass (paper: 10)
  double pusher_friction = 0.3;    // pusher-object Coulomb coefficient
  double contact_gap_m = 0.001;    // pusher starts this far off the facet (no initial overlap)
  double settle_max_s = 1.0;       // simulate at most this long after the push
  double settle_linear_m_s = 0.002;     // at rest: |v| below this ...
  double settle_angular_rad_s = 0.05;   // ... and |w| below this ...
  int settle_steps = 10;                // ... for this many consecutive steps
  double lean_tolerance_deg = 20;  // a final pose further than this from every stable pose: unsettled
};

/// Grasp trials (section III-A2).
struct GraspSettings {
  int trials_per_roll = 10;        // L_G per (canonical orientation, part, roll)
  double offset_max_m = 0.003;     // thumb position: part centre + uniform offset in the facet plane
  double close_force_n = 4.0;      // force limit of the closing fingers
  double lift_height_m = 0.03;     // lift this high ...
  double lift_speed_m_s = 0.1;     // ... at this speed ...
  double hold_s = 0.3;             // ... then hold
  double close_s = 0.15;           // time given to close
  double tolerance_deg = 15;       // success: object turned by at most this
  double lifted_fraction = 0.7;    // success: object raised by at least this fraction of the lift
  double max_opening_m = 0.10;     // widest object the gripper can take
  double pad_thickness_m = 0.01;   // finger pads are boxes: thickness along the closing axis
  double thumb_pad_m = 0.015;      // thumb pad: square side
  double finger_pad_length_m = 0.02;  // opposing finger pad: length along the tip direction
  double finger_pad_width_m = 0.01;   // and across it
  double finger_tip_offset_m = 0.01;  // the finger presses this far beyond the thumb, along the tip
  double pad_mass_kg = 0.2;
  double pad_friction = 0.8;       // pad-object Coulomb coefficient
  double stiffness_n_m = 3000;     // pad position servo (the axes other than closing)
  double damping_n_s_m = 40;
  double table_clearance_m = 0.001;  // pads must start this far above the table
};

/// Dirichlet / Beta priors of the learned models.
struct PriorSettings {
  double push_alpha = 0.01;  // per outcome of the 648 in a push row
  double grasp_a = 1, grasp_b = 1;
};

/// config/learner.yaml.
struct LearnerConfig {
  std::filesystem::path file;
  std::string engine = "bullet";  // default --engine
  EngineSettings engine_settings;
  PushSettings push;
  GraspSettings grasp;
  PriorSettings prior;
  learning::ExperienceSettings experience;  // weight of an executed outcome (learning from experience)
  std::string hash;  // of the learner file's text
};

/// Reads config/learner.yaml (the `learner:` section). Throws std::invalid_argument naming
/// file, key and value.
LearnerConfig loadLearnerConfig(const std::filesystem::path& file);
/// Parses YAML text (tests); `name` stands in for the file name.
LearnerConfig parseLearnerConfig(const std::string& text, const std::string& name);

}  // namespace pushgrasp::physics
