#pragma once
// The world the executor acts in, behind one interface: it resets to a task's start, reports the
// object as a camera would, and executes one push or one grasp-and-place. Implementations:
//   point  the learning scene's free pusher sphere and floating pads (point_world.hpp), kept for
//          comparison with the model's own world;
//   arm    the articulated arm from the URDF in Bullet, in this process (arm_world.hpp);
//   lcm    the pushgrasp-sim process (or a real robot's bridge) over LCM (lcm_world.hpp).
// The executor decides what to do (contact point, direction, place pose: from what it observed)
// and, for the arm worlds, the joint motions (motion.hpp); a world only executes and reports.
//
// Frames: W the table frame (a table corner, z up, top at z = 0).

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/physics/scene.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::execution {

/// What a task asks of the world and the executor (decoded from PUSHGRASP_TASK or the CLI).
struct TaskSpec {
  std::int64_t task_id = 1;
  std::uint64_t seed = 1;
  core::ObjectSpec object;
  core::ObjectPose start, goal;
  std::string mode = "mixed";  // the project's default everywhere: mixed mode with our rule
  std::string rule = "ours";
  bool replanning = true;
  physics::Engine engine = physics::Engine::Bullet;
};

struct SensingNoise {
  double position_m = 0.002;  // std. dev. of the observed centre, each of x and y
  double yaw_rad = 0.035;     // std. dev. of the observed yaw (about 2 deg)
};

/// What the robot sees of the object.
struct Observation {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();       // noisy centre
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();   // noisy orientation
  core::ObjectPose pose;  // discretized: (x, y) and the nearest of the 72 orientations
  bool on_table = true;   // false once the object fell off
};

/// A joint-space trajectory for the arm (positions in rad, times in s from the segment start),
/// with the gripper opening to hold during it.
struct JointPath {
  enum class Kind { Approach, Contact, Retreat, Lift, Carry, Place, Release };
  Kind kind = Kind::Approach;
  std::vector<double> time_s;
  std::vector<Eigen::VectorXd> q;
  bool gripper_closed = false;  // pads closed on the object during this segment
  bool feasible = true;         // false: some point missed its pose or the path is not collision-free
  std::string why;              // when not feasible: why ("no collision-free IK at the pre-contact pose", ...)
  int first_missed = -1;        // a Cartesian segment: the index of its first waypoint that missed (-1: none)
};
std::string jointPathKindName(JointPath::Kind k);

/// One push: the contact point on the observed object, the push direction (horizontal, into the
/// facet) and length, and the arm's motions for worlds with an arm (empty for the point world).
struct PushCommand {
  int part = 0;
  Eigen::Vector3d contact_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();
  double length_m = 0.03;
  int gripper_world_ori = 0;  // gripper orientation index in W (table III composed with the object)
  /// The tool at the contact: the seen object's pose composed with the plan's table III row
  /// (eq. 5 on the observed, not the discretized, pose).
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  std::vector<JointPath> arm;
};

/// One grasp-and-place: the part and roll to grasp, where to put the object, the thumb's contact
/// point in W, and the arm's motions (approach, close, lift, carry, place, open, retreat).
struct GraspCommand {
  int part = 0;
  int roll = 0;
  core::ObjectPose place;
  Eigen::Vector3d contact_W = Eigen::Vector3d::Zero();
  int gripper_world_ori = 0;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // the tool at the part (as PushCommand's)
  std::vector<JointPath> arm;
};

/// How the world executed an action.
enum class WorldStatus { Done, Failed };
struct ActionReport {
  WorldStatus status = WorldStatus::Done;
  std::string reason;               // why it failed (a dead or silent sim, a refused command)
  bool grasped = false;             // a grasp: the object came up with the pads
  bool arm_contact = false;         // a link other than the pads / the pushing surface touched the object
  bool table_contact = false;       // a link of the arm touched the table
  double max_tracking_error_m = 0;  // tool position, commanded vs measured
  double mean_tracking_error_m = 0;
  double sim_time_s = 0;            // simulated time the action took
  double wall_time_s = 0;           // wall-clock time it took
  double cpu_time_s = 0;            // CPU time of the executor's thread it took (in-process worlds: the simulation)
  Eigen::Vector3d tool_start_W = Eigen::Vector3d::Zero(), tool_end_W = Eigen::Vector3d::Zero();
};

class World {
 public:
  virtual ~World() = default;
  /// "point", "arm" or "lcm".
  virtual std::string name() const = 0;
  /// The physics engine the world runs (empty when unknown, e.g. a real robot).
  virtual std::string engine() const = 0;
  /// Puts the world at the task's start: the object at rest at `task.start`, the arm at home,
  /// sensing noise seeded from `task.seed`. Failed (with `why`) when the world did not answer.
  virtual WorldStatus reset(const TaskSpec& task, std::string& why) = 0;
  /// reset, with the object turned about the vertical by `yaw_offset_rad` (within +-15 deg)
  /// from its orientation's yaw: anywhere in the orientation's yaw bin, where the executor meets
  /// the object after a push (the world-model learner's starts). A world that cannot place a
  /// turned object answers Failed with `why` for any offset but 0 (this default).
  virtual WorldStatus resetTurned(const TaskSpec& task, double yaw_offset_rad, std::string& why) {
    if (yaw_offset_rad == 0) return reset(task, why);
    why = "the " + name() + " world places the object at its orientation's yaw only";
    return WorldStatus::Failed;
  }
  /// The object as a camera reports it now. Failed (with `why`) when no report came.
  virtual WorldStatus observe(Observation& seen, std::string& why) = 0;
  /// The object's true pose in W (benchmarks judge end states without noise; a world without
  /// ground truth returns its latest report).
  virtual Eigen::Isometry3d truePose() const = 0;
  virtual ActionReport push(const Observation& seen, const PushCommand& cmd) = 0;
  virtual ActionReport graspAndPlace(const Observation& seen, const GraspCommand& cmd) = 0;
  /// Whether the executor must plan arm motions (PushCommand::arm, GraspCommand::arm) for it.
  virtual bool needsArmMotions() const { return false; }
  /// The arm's measured joint positions (rad; the chain's moving joints), empty without an arm.
  virtual Eigen::VectorXd armPosture() const { return {}; }
  /// Whether the gripper's pads are closed (as last commanded; open at a reset), false without an arm.
  virtual bool padsClosed() const { return false; }
};

/// "point", "arm" or "lcm"; throws std::invalid_argument for any other name.
enum class WorldKind { Point, Arm, Lcm };
WorldKind worldFromName(const std::string& name);
std::string worldName(WorldKind k);

}  // namespace pushgrasp::execution

namespace pushgrasp {
namespace exec = execution;  // the executor's namespace before it became a library
}
