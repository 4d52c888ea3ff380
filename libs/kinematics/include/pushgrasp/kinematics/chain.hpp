#pragma once
// Kinematic chain model parsed from a URDF (section V-B: the iCub's torso and right arm), and
// its forward kinematics and geometric Jacobian (section III-A1 builds the maps on them).
//
// Model/data split: a ChainModel is immutable after construction and shared by all threads;
// each thread owns a ChainData workspace. Frames: B is the chain's base link (iCub: root_link),
// Ji the frame of moving joint i (after its motion), T the tip link, G the tool frame
// (T composed with the configured fixed X_TG).

#include <Eigen/Geometry>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pushgrasp::kinematics {

enum class JointType { Revolute, Prismatic };

/// A moving joint of the chain. Fixed joints (and locked ones) are folded into X_prev_joint.
struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  Eigen::Isometry3d X_prev_joint = Eigen::Isometry3d::Identity();  // previous joint frame -> this one at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                   // unit, in this joint's frame
  double lower = 0, upper = 0;                                       // rad or m
};

/// A link of the chain: rigidly attached to moving joint `joint` (-1: the base) by X_joint_link.
struct LinkFrame {
  std::string name;
  int joint = -1;
  Eigen::Isometry3d X_joint_link = Eigen::Isometry3d::Identity();
};

/// The immutable chain: moving joints base -> tip, the links between them and the tool frame.
struct ChainModel {
  std::string base_link, tip_link;
  std::vector<Joint> joints;                                      // moving joints, base to tip
  std::vector<LinkFrame> links;                                   // every link base..tip in order
  Eigen::Isometry3d X_last_tip = Eigen::Isometry3d::Identity();   // last joint frame -> tip link
  Eigen::Isometry3d X_tip_tool = Eigen::Isometry3d::Identity();   // tip link -> tool frame G
  std::map<std::string, double> locked;                           // joints folded at a fixed value
  /// An upper bound on |p_tool - reach_anchor_B| over all configurations (sum of joint-to-joint
  /// offsets, prismatic travel included), m. Used to reject far targets early.
  double reach_bound_m = 0;
  Eigen::Vector3d reach_anchor_B = Eigen::Vector3d::Zero();

  int dof() const { return static_cast<int>(joints.size()); }
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
  Eigen::VectorXd midLimits() const;
  /// Index into `links` of a link name, -1 when the chain has no such link.
  int linkIndex(const std::string& name) const;
  /// Names of the moving joints, base to tip.
  std::vector<std::string> jointNames() const;
};

/// Parses URDF text and extracts the chain base_link -> tip_link. Joints named in `locked` are
/// folded as fixed at the given value. `source` names the URDF in error messages.
/// Throws std::invalid_argument when the URDF does not parse, a link is missing, the tip is not
/// below the base, a locked joint is not in the chain, or a joint type is unsupported.
ChainModel parseChain(const std::string& urdf_xml, const std::string& base_link,
                      const std::string& tip_link, const std::map<std::string, double>& locked = {},
                      const std::string& source = "URDF");

/// Per-thread workspace of forward kinematics and Jacobians.
struct ChainData {
  explicit ChainData(const ChainModel& model);
  std::vector<Eigen::Isometry3d> X_B_J;  // moving joint frames (after motion) in B
  Eigen::Isometry3d X_B_T = Eigen::Isometry3d::Identity();   // tip link in B
  Eigen::Isometry3d X_B_G = Eigen::Isometry3d::Identity();   // tool in B
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;                // geometric Jacobian of G in B: [v; w]
};

/// Forward kinematics: fills data.X_B_J, X_B_T and X_B_G for joint vector q (size dof()).
void forwardKinematics(const ChainModel& model, ChainData& data, const Eigen::Ref<const Eigen::VectorXd>& q);
/// Geometric Jacobian of the tool origin in B (rows: linear velocity, angular velocity), from
/// the frames of the last forwardKinematics call; stored in data.J.
void computeJacobian(const ChainModel& model, ChainData& data);
/// Pose in B of link `link` (index into model.links) after forwardKinematics.
Eigen::Isometry3d linkPose(const ChainModel& model, const ChainData& data, int link);

/// Rotation of angle `angle` about unit `axis` (Rodrigues).
Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle);
/// Rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix: the SO(3) log.
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R);

}  // namespace pushgrasp::kinematics
