#pragma once
// The arm's joint motions for each action (issue 13), planned on the robot of config/robot.yaml
// (libs/kinematics: chain, IK, collision capsules):
//  - approach: a joint-space path from the arm's posture to the pre-contact pose that is free of
//    the table, the object (its observed box) and the arm itself. Tried in order: the straight
//    joint-space line; retreat-lift-transfer-descend (up to a safe height, across, down); OMPL's
//    geometric RRTConnect over the arm's joints. Found by none: the straight line, marked
//    infeasible.
//  - push: the contact motion (the tool `standoff_m` behind the contact point, then the standoff
//    and the map's push length along the push direction, orientation fixed), then a retreat
//    (back and up).
//  - grasp: approach to `standoff_m` behind the part along the tool's tip (the open pads straddle
//    the object as the hand moves in tip first), in to the part, close,
//    the map's lift straight up, carry at that height to the place pose (the tool keeps its pose
//    on the object; where that straight line leaves the arm's reach, a joint-space line to the
//    lifted place pose with the held box above the table), down, open, back off and up (a
//    release, like a push's retreat, ends at its last solved waypoint where IK misses one).
// Cartesian segments are solved every `step_m` by IK seeded with the previous point (a point
// whose IK fails, or a joint jump above the path limit, marks the segment infeasible).
//
// Frames: W the table frame, B the chain base (robot.X_W_B), G the tool frame (table III).

#include "pushgrasp/execution/motion.hpp"
#include "pushgrasp/kinematics/robot.hpp"

#include <array>
#include <random>

namespace pushgrasp::execution {

struct MotionSettings {
  double standoff_m = 0.02;        // pre-contact: the tool this far from the contact point
  double safe_height_m = 0.10;     // retreat-lift-transfer-descend: transfer at this tool height over the table
  double above_object_m = 0.05;    // ... or, where the object's top is higher, this far above its top
  double retreat_m = 0.03;         // back off after a contact, and up as much
  double lift_m = 0.03;            // grasp lift (the map's lift height)
  double tool_speed_m_s = 0.05;    // Cartesian segments
  double joint_speed_rad_s = 0.8;  // joint-space segments: the fastest joint moves at this speed
  double step_m = 0.005;           // Cartesian waypoint spacing
  double check_step_rad = 0.02;    // joint-space collision checks at least this dense
  double object_margin_m = 0.005;  // the object's box grown by this in the approach checks
  int rrt_iterations = 5000;       // RRTConnect's budget per approach (iterations, not seconds: a seed repeats under any load)
  bool lift_transfer_descend = true;  // false: straight line, else RRTConnect (tests, comparisons)
  bool escape_cartesian = true;       // false: an escape from the object only by the joint line to the rest posture (tests)
  // the gripper's pads (physics::GripperSpec), checked as capsules along Y_G on the tool frame:
  // the thumb's inner face at x_G = 0, the finger's at x_G = -open_width_m (open)
  double open_width_m = 0.10;
  double pad_thickness_m = 0.01, pad_length_m = 0.02, pad_depth_m = 0.015, pad_offset_y_m = 0.01;
  // pushes with the pads closed (physics::GripperSpec::pads_replace_fingers: the pads are the
  // hand's fingers, closed they are its pushing surface centred on the tool origin)
  bool push_closed = false;
  // a grasp's thumb stops this far outside the facet before closing: beyond the object margin and
  // the 2.5 mm by which the pad's capsule (radius pad_depth_m / 2) overhangs its inner face
  double grasp_clearance_m = 0.01;
  double max_joint_step_rad = 0.2; // Cartesian segment: larger jumps between waypoints mark it infeasible
  // an escape from a posture touching the object may turn the tool this much off its orientation
  // (straight up with the orientation kept often leaves the arm's reach after a push near the table)
  double escape_orientation_tolerance_rad = 0.35;
};

/// How an approach was found.
enum class TransitMethod { Direct, LiftTransferDescend, Rrt, None };
std::string transitMethodName(TransitMethod m);  // "direct", "lift_transfer_descend", "rrt", "none"

/// The obstacle the approach avoids: the object's box (half extents, m) at a pose in W.
struct ObjectObstacle {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

class ArmMotionPlanner : public MotionPlanner {
 public:
  /// `seed` seeds IK restarts and RRTConnect (same seed and inputs: same motions).
  ArmMotionPlanner(kinematics::Robot robot, MotionSettings settings = {}, std::uint64_t seed = 1);

  void reset(std::uint64_t seed) override;
  std::vector<JointPath> push(const Eigen::VectorXd& q_now, bool pads_closed_now, const Observation& seen,
                              const core::ObjectSpec& object, const PushCommand& cmd) override;
  std::vector<JointPath> graspAndPlace(const Eigen::VectorXd& q_now, bool pads_closed_now, const Observation& seen,
                                       const core::ObjectSpec& object, const GraspCommand& cmd) override;

  /// A collision-free joint path from q_from to q_to (see the header comment); `method` says
  /// which way was found (None: the straight line, feasible = false).
  JointPath approach(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to, const ObjectObstacle* object,
                     TransitMethod& method);
  /// Whether posture q is free of the table, the object (when given) and the arm itself.
  bool collisionFree(const Eigen::VectorXd& q, const ObjectObstacle* object);
  /// Whether the straight joint-space line is collision-free, checked every check_step_rad.
  bool segmentFree(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const ObjectObstacle* object);
  /// Whether the joint line a -> b carries a held box (half extents, at X_GO in the tool frame)
  /// with the arm free of the table and itself and the box's lowest corner at least
  /// object_margin_m above the table, checked every check_step_rad.
  bool carryFree(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::Isometry3d& X_GO,
                 const Eigen::Vector3d& half_extents);
  /// IK of tool pose X_WG seeded by `seed` (then the robot's home seeds and random restarts);
  /// when `object` is given the posture must also be collision-free. False when none was found.
  bool solve(const Eigen::Isometry3d& X_WG, const Eigen::VectorXd& seed, const ObjectObstacle* object,
             Eigen::VectorXd& q);
  /// The tool pose in W at q.
  Eigen::Isometry3d toolPose(const Eigen::VectorXd& q);
  /// The finger's pad capsule in the checks from here on: open (the approach of a grasp) or
  /// closed (a push with the pads closed).
  void padsClosed(bool closed);
  /// The finger's pad capsule at an opening of width_m (inner faces; 0: closed, open_width_m: open).
  void padsAt(double width_m);
  /// Whether posture q is free (collisionFree) with the pads closed_now and, where the next
  /// motion wants them otherwise, at every opening the finger's pad sweeps on the way (checked
  /// every pad_thickness_m): the world opens or closes them there before it moves. Leaves the
  /// checks with the pads closed_next.
  bool padsSwitchFree(const Eigen::VectorXd& q, const ObjectObstacle* object, bool closed_now, bool closed_next);

  const kinematics::Robot& robot() const { return robot_; }
  const MotionSettings& settings() const { return settings_; }
  /// The arm's rest posture (the robot's first home seed: mid-limits unless configured).
  Eigen::VectorXd home() const;
  /// Approaches planned so far by each method (index: TransitMethod).
  const std::array<int, 4>& transitCounts() const { return transit_counts_; }

 private:
  /// `orientation_tolerance_rad` > 0: each waypoint's orientation may be this far off (an escape
  /// from the object); 0: the robot's IK tolerance.
  JointPath cartesian(JointPath::Kind kind, const Eigen::VectorXd& q_start, const std::vector<Eigen::Isometry3d>& poses_W,
                      bool closed, double orientation_tolerance_rad = 0);
  JointPath jointLine(JointPath::Kind kind, const std::vector<Eigen::VectorXd>& points, bool closed) const;
  bool rrt(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const ObjectObstacle* object,
           std::vector<Eigen::VectorXd>& path);

  /// From posture q0 touching the object: the tool to the transfer height with the pads `closed`
  /// or open, then clear of the object with them as `closed_after`. Tried in order: straight up
  /// with the tool's orientation kept; straight up with it free within
  /// escape_orientation_tolerance_rad; retreat_m horizontally away from the object's centre, then
  /// up, as free; the joint line towards the rest posture, free of the table, the arm and the
  /// object's own box, to its first posture clear of the grown box. Appends the first path that is free (the table and the arm itself all the way,
  /// the object at its end) to `out` and sets q_end; false (nothing appended) when none is.
  bool escapeUp(const Eigen::VectorXd& q0, const ObjectObstacle& object, bool closed, bool closed_after,
                std::vector<JointPath>& out, Eigen::VectorXd& q_end);

  /// The tool height for a transfer from height z: at least z, safe_height_m and above_object_m over the object's top.
  double transferHeight(const ObjectObstacle* object, double z) const;

  kinematics::Robot robot_;
  MotionSettings settings_;
  int finger_pad_ = -1;  // index of the finger's pad in robot_.collision.capsules
  kinematics::ChainData data_;
  std::mt19937_64 rng_;
  std::uint64_t seed_;
  std::array<int, 4> transit_counts_{};
};

}  // namespace pushgrasp::execution
