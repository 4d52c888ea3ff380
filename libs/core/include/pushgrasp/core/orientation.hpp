#pragma once
// Discrete orientations of the paper: table II (72 object orientations), table III (24
// gripper-to-object orientations) and the composition map of eq. (4).
//
// Frames: X_AB is the pose of frame B in frame A; R_AB its rotation. W is the world (table)
// frame, Ob0 the object's reference frame (axes parallel to W, eq. 1), Ob1 the object's
// current frame, G1 the gripper frame.
// Angles: Fixed-XYZ, R = Rz(gamma) * Ry(beta) * Rx(alpha), radians.

#include <Eigen/Geometry>

#include <array>
#include <string>

namespace pushgrasp::core {

inline constexpr int kNumOrientations = 72;         // table II
inline constexpr int kNumGripperOrientations = 24;  // table III
inline constexpr int kYawSteps = 12;                // 30 degree bins about world z

/// Signed principal axes of a frame. The order is the facet order of the paper (section II-B2):
/// X+ (front), Y+ (right), Z+ (top), X- (back), Y- (left), Z- (bottom).
enum class Axis { XPos = 0, YPos = 1, ZPos = 2, XNeg = 3, YNeg = 4, ZNeg = 5 };

/// Unit vector of a signed axis.
Eigen::Vector3d axisVector(Axis a);
/// "X+", "Y-", ...
std::string axisName(Axis a);
/// The signed axis a unit vector is closest to.
Axis nearestAxis(const Eigen::Vector3d& v);

struct FixedXYZ {
  double alpha = 0;  // rad, about fixed X
  double beta = 0;   // rad, about fixed Y
  double gamma = 0;  // rad, about fixed Z
};

/// R = Rz(gamma) * Ry(beta) * Rx(alpha).
Eigen::Matrix3d fixedXYZ(const FixedXYZ& a);

// --- table II: object orientations, index 0..71 ------------------------------------------

/// Table II angles of object orientation `index`. Throws std::invalid_argument out of 0..71.
FixedXYZ orientationAngles(int index);
/// R_W_Ob1 (= R_Ob0_Ob1) of orientation `index` (precomputed). Throws out of range.
const Eigen::Matrix3d& orientationRotation(int index);
/// The orientation index whose rotation is nearest (geodesic angle) to R.
int nearestOrientation(const Eigen::Matrix3d& R);
/// The object axis that points up (world +z) in orientation `index`: table II's reference axis.
Axis upAxis(int index);
/// Yaw gamma of the index in rad: 30 deg * (index % 12).
double yawOf(int index);
/// Yaw step 0..11 of the index.
int yawStep(int index);
/// The canonical (gamma = 0) orientation of the same reference axis: 12 * (index / 12).
int canonicalOf(int index);
/// The orientation reached by turning `index` by steps * 30 deg about world z (steps may be < 0).
int rotateYaw(int index, int steps);
/// Geodesic angle between two orientations, rad in [0, pi].
double orientationAngle(int a, int b);
/// Geodesic angle between two rotations, rad in [0, pi].
double rotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

// --- table III: gripper orientations relative to the object, index 0..23 ----------------

/// Table III angles of gripper orientation `g`. Throws out of 0..23.
FixedXYZ gripperAngles(int g);
/// R_Ob1_G1 of gripper orientation `g` (precomputed). Throws out of range.
const Eigen::Matrix3d& gripperRotation(int g);
/// Object axis the gripper's thumb (+X of G1) points along: table III's "Thumb" column.
Axis gripperThumbAxis(int g);
/// Object axis the gripper's tip (-Y of G1) points along: table III's "Tip Direction" column.
Axis gripperTipDirection(int g);

// --- eq. (4): 72 x 24 -> 72 ----------------------------------------------------------------

/// Ob0Ori x Ob1Ori -> Ob0Ori: the world orientation index of gripper orientation `g` on an
/// object in orientation `object_ori` (R_W_G1 = R_W_Ob1 * R_Ob1_G1), from a precomputed table.
/// Throws out of range.
int composeOrientation(int object_ori, int g);

}  // namespace pushgrasp::core
