#pragma once
// The articulated robot world (issue 13): the table, the object box and the robot from its URDF
// in Bullet (a btMultiBody) or ODE (bodies joined by hinges and sliders): link inertias and joint
// limits from the URDF, position-controlled joint motors bounded by the URDF's effort and velocity
// limits, collision shapes from kinematics::Robot, and a two-pad parallel gripper on the tool
// frame G. It speaks what a robot's driver speaks: joint trajectories in, measured joint state
// out; a camera reports the object with noise at a fixed rate. pushgrasp-sim serves it over LCM;
// benches use it in-process.
//
// Frames: W is the table frame (a table corner, z up, top at z = 0), B the chain's base link
// (robot.X_W_B), G the tool frame (robot.chain.X_tip_tool on the tip link). The table is the
// configured table top (size_x_m x size_y_m, top at z = 0); an object whose centre drops below
// the table top has fallen off. The arm's links beyond the chain (other arm, head, legs) are not
// simulated; the base link is fixed.
//
// Clock: time_s() starts at 0 at reset() and advances by timestep_s per step(). Everything is
// deterministic: the same reset (seed included) and the same command sequence at the same
// simulated times give the same run bit for bit.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/object.hpp"
#include "pushgrasp/physics/scene.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pushgrasp::kinematics {
struct Robot;  // pushgrasp/kinematics/robot.hpp (link pushgrasp::kinematics to construct a world)
}  // namespace pushgrasp::kinematics

namespace pushgrasp::physics {

// ---------------------------------------------------------------------------------------------
// settings (config/sim.yaml, section `sim`)

/// The two-pad parallel gripper on the tool frame G (table III: thumb +X, tip -Y). The thumb pad
/// is fixed on the tip link with its inner face in the plane x_G = 0 (the grasp frame's origin,
/// where the thumb meets the part); the finger pad slides along G's X on a prismatic drive, its
/// inner face at x_G = -width. Pads are boxes centred on the y_G, z_G given below.
struct GripperSpec {
  double max_width_m = 0.10;        // widest opening (inner faces)
  double min_width_m = 0.0;         // pads touching
  double pad_thickness_m = 0.01;    // along G x
  double pad_length_m = 0.02;       // along G y (the tip direction is -y)
  double pad_depth_m = 0.015;       // along G z
  double pad_offset_y_m = 0.01;     // pad centre along G y: the pads end flush with the tool origin (tip side)
  double pad_mass_kg = 0.02;        // the sliding finger pad's mass
  double pad_friction = 0.8;        // pad-object Coulomb coefficient
  double max_force_n = 4.0;         // drive force limit (default of a command)
  double speed_m_s = 0.1;           // drive speed
  double width_tolerance_m = 0.001; // WIDTH/OPEN done within this
  double hold_speed_m_s = 0.002;    // CLOSE done when the pad moves slower than this ...
  double hold_s = 0.05;             // ... for this long (the pads hold); any command ends at the
                                    // latest when its travel at speed_m_s and drive.settle_timeout_s
                                    // have passed (a pad blocked on the table judders, never at rest)
  /// The pads are the hand's fingers: the robot's gripper shapes that reach the pads' slab
  /// along Z_G (|z_G| <= pad_depth_m / 2: the fingers of the iCub, past the palm) are not built,
  /// and a push is made with the pads closed (their faces at y_G = 0 centred on the tool origin).
  /// false: every shape is built and the pads are extra (the gantry test's finger pushes).
  bool pads_replace_fingers = true;
};

/// Which of robot.collision.shapes the arm world builds (GripperSpec::pads_replace_fingers):
/// false for a gripper shape on the links the last joint moves whose extent along Z_G (its convex
/// hull) reaches the pads' slab |z_G| <= pad_depth_m / 2; true for every other shape.
std::vector<bool> builtShapes(const kinematics::Robot& robot, const GripperSpec& gripper);

/// Joint drives and trajectory checks.
struct ArmDriveSettings {
  double kp = 0.3;                   // Bullet motor position gain (fraction of the position error corrected per step)
  double kd = 1.0;                   // velocity gain
  double max_speed_rad_s = 3.0;      // velocity limit: min(URDF limit, this)
  double effort_scale = 1.0;         // effort limit: URDF effort x this
  double min_link_mass_kg = 0.1;     // links with less mass (URDF frames with zero mass) get this ...
  double min_link_inertia = 1e-3;    // ... and this principal inertia, kg m^2
  double start_tolerance_rad = 0.05; // a first waypoint at time 0 must be this close to the measured posture
  double goal_tolerance_rad = 0.01;  // done: every joint this close to the last waypoint ...
  double settle_timeout_s = 0.5;     // ... or this long after the last waypoint's time
  int max_points = 10000;            // a longer trajectory is refused
  double max_duration_s = 600;       // so is a longer one
};

/// The camera that reports the object (OBJECT_STATE).
struct CameraSettings {
  double rate_hz = 30;               // frames per second of simulated time
  double noise_position_m = 0.002;   // std. dev. of the reported centre, x and y
  double noise_yaw_rad = 0.035;      // std. dev. of the reported yaw (about 2 deg)
};

/// Everything of the arm world besides the robot, the table and the object.
struct ArmWorldSettings {
  std::filesystem::path file;        // the sim.yaml read (empty: defaults)
  EngineSettings engine;             // timestep, gravity, Bullet margins and solver, ODE's contacts (learner.yaml's values
                                     // by default; sim.yaml's `engine` and `ode` sections)
  ArmDriveSettings drive;
  GripperSpec gripper;
  CameraSettings camera;
  double state_rate_hz = 100;        // ARM_STATE / GRIPPER_STATE per second of simulated time
  double arm_friction = 0.5;         // arm links - object Coulomb coefficient
  double table_friction = 1.0;       // combined with the object's friction (product), so the object's objects.yaml value rules
  double rest_linear_m_s = 0.002;    // the object is at rest below this speed ...
  double rest_angular_rad_s = 0.05;  // ... and this angular speed
  /// The world is idle (busy() false) once the arm and the gripper are still and the object is at
  /// rest, or this long after they stopped when it is not (pressed against the hand, rocking):
  /// pushgrasp-sim --rate max stops its clock there, as the in-process world does.
  double settle_limit_s = 5.0;
  /// ODE's dParamFudgeFactor of the arm's joints and the finger's slider (sim.yaml
  /// `ode.stop_fudge_factor`, 0..1). ODE solves a joint's stop and motor in one row: a joint past
  /// a stop whose motor drives it back gets, for that step, the motor's whole force limit (the
  /// URDF effort) as a force outside the solve, times this factor. ODE's default 1 spun an iCub
  /// shoulder joint to 19 rad/s when a carry ended on its limit, and the grasped box flew off the table.
  double ode_stop_fudge_factor = 0.1;
  std::string hash;                  // of sim.yaml's text
};

/// Reads sim.yaml's `sim` section (every key optional) over `base` (engine settings usually from
/// learner.yaml). Throws std::invalid_argument naming file, key and value.
ArmWorldSettings loadArmWorldSettings(const std::filesystem::path& file, const EngineSettings& base);
/// The arm world's settings of a configuration: sim.yaml beside the top-level file (as
/// executor.yaml is; built-in defaults when there is none) over learner.yaml's engine settings.
ArmWorldSettings loadArmWorldSettings(const core::Config& config);
/// As loadArmWorldSettings from YAML text; `name` stands in for the file name.
ArmWorldSettings parseArmWorldSettings(const std::string& text, const std::string& name, const EngineSettings& base);

// ---------------------------------------------------------------------------------------------
// commands and states (the robot-driver protocol; libs/messaging converts them to lcmtypes)

/// A joint trajectory: positions (rad, m for prismatic) of every moving joint of the chain, in
/// chain order, at times (s after acceptance, strictly increasing, >= 0). Linear interpolation
/// between waypoints, from the measured posture at acceptance to the first waypoint when its
/// time is > 0.
struct ArmCommand {
  std::int64_t id = 0;                   // > 0
  std::int64_t task_id = 0;
  int action_index = -1;
  std::string motion;                    // "approach", "contact", ... (logs)
  std::string robot;                     // empty: any
  std::vector<std::string> joint_names;  // must equal the chain's (empty: chain order implied)
  std::vector<double> time_s;
  std::vector<Eigen::VectorXd> positions;
};

enum class ArmStatus { Idle = 0, Tracking = 1, Done = 2, Refused = 3 };
/// Why a command was refused (values as arm_state_t's constants).
enum class ArmRefusal {
  None = 0,
  Empty = 1,           // no waypoints
  NotFinite = 2,       // NaN or infinity in a time or a position
  JointNames = 3,      // not the chain's joints in chain order, or a waypoint of the wrong size
  Times = 4,           // negative, not strictly increasing, or too long
  JointLimits = 5,     // a waypoint outside the URDF's limits
  VelocityLimits = 6,  // a segment faster than the velocity limit
  StartMismatch = 7,   // a waypoint at time 0 away from the measured posture
  TooLarge = 8,        // more than max_points waypoints
  WrongRobot = 9,      // names another robot
};
std::string armStatusName(ArmStatus s);
std::string armRefusalName(ArmRefusal r);

/// Outcome of commandTrajectory: accepted (refusal None) or refused with the reason.
struct CommandResult {
  ArmRefusal refusal = ArmRefusal::None;
  std::string reason;
  bool accepted() const { return refusal == ArmRefusal::None; }
};

/// Links that touched the object / the table (arm link names from the URDF, the pads as
/// "gripper_thumb_pad" / "gripper_finger_pad"), sorted, each once.
struct ContactReport {
  std::vector<std::string> object_links;
  std::vector<std::string> table_links;
  /// An arm link other than the pads and `allowed` touched the object.
  bool otherThan(const std::vector<std::string>& allowed) const;
};
inline constexpr const char* kThumbPadLink = "gripper_thumb_pad";
inline constexpr const char* kFingerPadLink = "gripper_finger_pad";

struct ArmState {
  double time_s = 0;                     // world clock
  std::string engine;                    // the world's physics engine ("bullet", "ode"; empty: not a simulation)
  Eigen::VectorXd q, qdot, effort;       // measured, chain order (rad, rad/s, N m)
  std::int64_t command_id = 0;           // last command received
  ArmStatus status = ArmStatus::Idle;
  ArmRefusal refusal = ArmRefusal::None;
  std::string reason;                    // of a refusal; of a Done by the clock (settle timeout: the joint and how far off)
  double time_from_start_s = 0;          // since acceptance
  double duration_s = 0;                 // last waypoint time
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // measured tool frame in W
  double tool_error_m = 0;               // |p_WG measured - p_WG commanded| now
  double mean_tool_error_m = 0;          // over the command so far
  double max_tool_error_m = 0;
  double max_joint_error_rad = 0;        // now
  ContactReport contacts;                // since acceptance
};

enum class GripperMode { Open = 0, Close = 1, Width = 2 };
struct GripperCommand {
  std::int64_t id = 0;                   // > 0
  GripperMode mode = GripperMode::Open;
  double width_m = 0;                    // Width only
  double max_force_n = 0;                // 0: GripperSpec::max_force_n
};
enum class GripperStatus { Idle = 0, Moving = 1, Done = 2, Refused = 3 };
std::string gripperStatusName(GripperStatus s);

struct GripperState {
  double time_s = 0;
  std::int64_t command_id = 0;
  GripperStatus status = GripperStatus::Idle;
  std::string reason;                    // of a refusal
  double width_m = 0;                    // measured (inner faces)
  double target_width_m = 0;
  double velocity_m_s = 0;               // opening speed
  double force_n = 0;                    // drive force in the last step (closing positive)
  bool holding = false;                  // both pads touch the object
};

/// The camera's report of the object (a frame at time_s).
struct ObjectObservation {
  double time_s = 0;
  std::int64_t frame = 0;                // frame number since reset
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();      // noisy centre (x, y noisy, z true)
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();  // noisy yaw applied to the true orientation
  core::ObjectPose pose;                 // discretized: (x, y) and the nearest of the 72 orientations
  bool on_table = true;
};

/// A reset to a task's start (SIM_CONTROL RESET).
struct WorldReset {
  std::int64_t id = 0;                    // > 0
  std::int64_t task_id = 0;
  core::ObjectSpec object;
  core::ObjectPose pose;                  // resting on the table
  double yaw_offset_rad = 0;              // the object turned about the vertical by this much from
                                          // pose.ori's yaw (|offset| <= 15 deg: inside its yaw bin)
  std::vector<std::string> joint_names;   // empty with q: the home posture
  Eigen::VectorXd q;                      // rad, chain order (empty: home)
  std::uint64_t seed = 1;                 // the camera's noise stream
};

// ---------------------------------------------------------------------------------------------
// the world

class ArmWorld {
 public:
  /// Builds the world. The URDF is read again (robot.urdf_file) for link inertias and the
  /// joints' effort and velocity limits. Engine::Bullet (a btMultiBody) or Engine::Ode (bodies
  /// joined by hinges and sliders). Throws std::invalid_argument for an unreadable URDF, bad
  /// settings, or in ODE a revolute joint whose limits leave [-pi, pi].
  ArmWorld(const kinematics::Robot& robot, const core::TableConfig& table, const core::ObjectSpec& object,
           const ArmWorldSettings& settings, std::uint64_t seed, Engine engine = Engine::Bullet);
  ~ArmWorld();
  ArmWorld(const ArmWorld&) = delete;
  ArmWorld& operator=(const ArmWorld&) = delete;

  /// Restarts the world: clock at 0, the object `object` at rest at `pose` (on the table), the
  /// arm at rest at `q` (empty: homePosture(); clamped to the joint limits), the gripper open,
  /// commands, contacts and camera forgotten; the camera's noise stream from `seed`. The object
  /// is turned about the vertical through its centre by `yaw_offset_rad` from the orientation's
  /// yaw (anywhere in its 30 deg yaw bin, where an executor meets it after a push). Throws
  /// std::invalid_argument for a pose off the table, an offset beyond +-15 deg or not finite, a
  /// posture of the wrong size or not finite.
  void reset(const core::ObjectSpec& object, const core::ObjectPose& pose, const Eigen::VectorXd& q,
             std::uint64_t seed, double yaw_offset_rad = 0);
  /// As above with the object of construction (or of the last reset).
  void reset(const core::ObjectPose& pose, const Eigen::VectorXd& q = {});

  /// Checks a command against the joint limits, velocity limits and the measured posture and,
  /// when it passes, starts tracking it (replacing the current one). A refused command changes
  /// nothing but the reported status: the arm keeps its current target.
  CommandResult commandTrajectory(const ArmCommand& cmd);
  /// As commandTrajectory without acting: what it would answer now.
  CommandResult checkTrajectory(const ArmCommand& cmd) const;
  /// Gripper: open, close with a force limit, or go to a width. Refuses (status Refused) a
  /// width outside [min_width, max_width], a negative or non-finite force.
  CommandResult commandGripper(const GripperCommand& cmd);

  /// One fixed step of timestep_s.
  void step();
  /// Steps for at least `seconds` (whole steps).
  void advance(double seconds);
  /// Something is moving: the arm tracks a command, the gripper moves, or the object is not at
  /// rest and the arm and gripper stopped less than settle_limit_s ago.
  bool busy() const;
  /// Steps until !busy() or `max_s` passed; returns the simulated time spent.
  double runUntilIdle(double max_s);

  double timestep() const;
  double time_s() const;
  const kinematics::Robot& robot() const;
  int dof() const;
  /// Middle of the joint limits (the chain's midLimits()) with robot.home_seeds' first posture
  /// when there is one.
  Eigen::VectorXd homePosture() const;
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
  Eigen::VectorXd velocityLimits() const;  // rad/s, min(URDF, max_speed_rad_s)
  Eigen::VectorXd effortLimits() const;    // N m, URDF effort x effort_scale

  ArmState armState() const;
  GripperState gripperState() const;
  /// The object's true pose in W (no noise).
  Eigen::Isometry3d objectPose() const;
  bool objectOnTable() const;
  /// The latest camera frame (at or before time_s(); frame 0 is taken at reset).
  ObjectObservation observation() const;
  /// End stops since the last reset: steps in which a joint the solver had left more than 2 mrad
  /// past a URDF limit was put back on it (its velocity past the limit removed), and the largest
  /// excess (rad) the solver left before that. The measured posture is never further out than 2 mrad.
  std::int64_t endStopCount() const;
  double maxLimitExcess() const;
  /// Steps since the last reset in which an arm link or pad had a contact point (with the table,
  /// the object; in Bullet also one within the collision margin). Bullet solves those with
  /// bullet_solver_iterations, the others with bullet_free_solver_iterations.
  std::int64_t contactSteps() const;
  /// Contacts since the last reset or clearContacts().
  ContactReport contacts() const;
  void clearContacts();
  /// Measured pose in W of chain link `link` (index into robot.chain.links).
  Eigen::Isometry3d linkPose(int link) const;

  const ArmWorldSettings& settings() const;
  const core::ObjectSpec& object() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushgrasp::physics
