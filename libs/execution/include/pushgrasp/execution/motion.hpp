#pragma once
// The arm's motions for one action, in joint space: an approach to the pre-contact pose (a
// collision-free path), the contact motion (the map's push or the grasp's lift), a retreat; a
// grasp closes, lifts, carries, places, opens. The arm worlds (`arm`, `lcm`) execute them.

#include "pushgrasp/execution/world.hpp"

#include <vector>

namespace pushgrasp::execution {

class MotionPlanner {
 public:
  virtual ~MotionPlanner() = default;
  /// Restarts the planner's random streams (the executor calls it at each task with its seed).
  virtual void reset(std::uint64_t /*seed*/) {}
  /// The joint paths of a push from posture q_now with the gripper's pads as they are now
  /// (`pads_closed_now`, World::padsClosed: open after a grasp's release, where they may straddle
  /// the object): approach, contact (cmd.length_m along cmd.direction_W from the pre-contact
  /// pose), retreat. `object` and `seen` give the obstacle.
  virtual std::vector<JointPath> push(const Eigen::VectorXd& q_now, bool pads_closed_now, const Observation& seen,
                                      const core::ObjectSpec& object, const PushCommand& cmd) = 0;
  /// The joint paths of a grasp-and-place from q_now and the pads as they are now: approach,
  /// contact (the pads around the part), lift (closed), carry, place, release (open, retreat).
  virtual std::vector<JointPath> graspAndPlace(const Eigen::VectorXd& q_now, bool pads_closed_now, const Observation& seen,
                                               const core::ObjectSpec& object, const GraspCommand& cmd) = 0;
};

}  // namespace pushgrasp::execution
