#pragma once
// Gripper poses for actions on object parts: eq. (1)-(7) of the paper.

#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/object.hpp"

#include <Eigen/Geometry>

#include <array>

namespace pushgrasp::core {

enum class ActionType { Push = 0, Grasp = 1 };

/// The 4 table III gripper orientations admissible for an action on a facet:
/// push: tip direction = -facet normal (tip into the facet); grasp: thumb axis = facet.
std::array<int, 4> admissibleGripperOrientations(ActionType type, Axis facet);

/// X_Ob1_G1: gripper pose in the object's current frame. Position: the part centre (push: the
/// tip is there; grasp: the thumb is there). Rotation: table III row g.
Eigen::Isometry3d gripperInObject(const Part& part, int g);

/// X_W_Ob1 of an object resting at `pose` (centre at restingHeight above the table top z = 0).
Eigen::Isometry3d objectInWorld(const ObjectPose& pose, const ObjectDims& dims);

/// Gripper pose in W with its discrete world orientation (eq. 5, rotation via the eq. 4 map).
struct GripperPose {
  Eigen::Isometry3d X_WG;  // pose of the gripper frame G1 in W
  int world_ori = 0;       // 0..71, composeOrientation(pose.ori, g)
  int g = 0;               // 0..23, table III row
};
GripperPose gripperInWorld(const ObjectPose& pose, const ObjectDims& dims, const Part& part, int g);

/// Eq. (6)-(7): the gripper pose in the robot base frame G0, given X_WG0 (robot base in W).
Eigen::Isometry3d gripperInBase(const Eigen::Isometry3d& X_WG0, const Eigen::Isometry3d& X_WG1);

}  // namespace pushgrasp::core
