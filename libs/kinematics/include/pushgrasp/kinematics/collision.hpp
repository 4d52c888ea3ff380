#pragma once
// Arm-versus-table collision proxies (section V-B: "the table ... is used as a collision
// object"): each link is a capsule (segment + radius, from config since the iCub's URDF collision
// geometry is meshes), the table top is an axis-aligned box in the world frame W. Gripper capsules
// may touch the table within a contact tolerance (a push or grasp happens at the table top).

#include "pushgrasp/kinematics/chain.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pushgrasp::kinematics {

struct Capsule {
  std::string link;          // chain link the capsule is attached to
  int link_index = -1;       // index into ChainModel::links
  Eigen::Vector3d from_L = Eigen::Vector3d::Zero(), to_L = Eigen::Vector3d::Zero();  // m, link frame
  double radius_m = 0.02;
  bool gripper = false;      // part of the hand: may touch the table within contact_tolerance_m
};

/// Axis-aligned box in W (the table top slab: x, y over the table, z from -thickness to 0).
struct Box {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero(), max_W = Eigen::Vector3d::Zero();
};

struct CollisionModel {
  std::vector<Capsule> capsules;
  Box table;
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();  // chain base in W
  double contact_tolerance_m = 0.01;  // allowed gripper penetration into the table
  double clearance_m = 0.0;           // required arm distance from the table
};

/// Distance from segment [a, b] to a box (0 when they intersect), m.
double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box);
/// As segmentBoxDistance, also giving the segment parameter t in [0, 1] of a closest point
/// a + t (b - a) (one of them when the segment runs inside the box).
double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box, double& t);
/// Reach of a capsule against the table: it collides when its segment is nearer than this, m
/// (radius + clearance, or radius - contact tolerance for gripper capsules).
double capsuleReach(const Capsule& c, const CollisionModel& cm);

/// Attaches capsules to chain links (sets link_index). Throws std::invalid_argument naming a
/// capsule whose link is not in the chain.
void bindCapsules(const ChainModel& model, std::vector<Capsule>& capsules, const std::string& source);

/// First capsule in collision with the table at the configuration of the last
/// forwardKinematics(model, data, q) call, or -1 when collision-free.
int firstCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm);

}  // namespace pushgrasp::kinematics
