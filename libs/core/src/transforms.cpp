// Gripper poses for actions on object parts: eq. (1)-(7).

#include "pushgrasp/core/transforms.hpp"

#include <stdexcept>
#include <string>

namespace pushgrasp::core {

namespace {

Axis opposite(Axis a) { return static_cast<Axis>((static_cast<int>(a) + 3) % 6); }

std::array<std::array<int, 4>, 12> buildAdmissible() {
  std::array<std::array<int, 4>, 12> t{};
  for (int type = 0; type < 2; ++type) {
    for (int f = 0; f < 6; ++f) {
      const Axis facet = static_cast<Axis>(f);
      int k = 0;
      for (int g = 0; g < kNumGripperOrientations; ++g) {
        // push: the tip goes into the facet; grasp: the thumb lies on the facet's normal
        const bool ok = type == 0 ? gripperTipDirection(g) == opposite(facet)
                                  : gripperThumbAxis(g) == facet;
        if (ok) {
          if (k >= 4) throw std::logic_error("table III: more than 4 rows for a facet");
          t[6 * type + f][k++] = g;
        }
      }
      if (k != 4) throw std::logic_error("table III: fewer than 4 rows for a facet");
    }
  }
  return t;
}

}  // namespace

std::array<int, 4> admissibleGripperOrientations(ActionType type, Axis facet) {
  static const std::array<std::array<int, 4>, 12> table = buildAdmissible();
  const int t = static_cast<int>(type), f = static_cast<int>(facet);
  if (t < 0 || t > 1 || f < 0 || f > 5) {
    throw std::invalid_argument("admissibleGripperOrientations: invalid action type " +
                                std::to_string(t) + " or facet " + std::to_string(f));
  }
  return table[6 * t + f];
}

Eigen::Isometry3d gripperInObject(const Part& part, int g) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = gripperRotation(g);
  X.translation() = part.center;
  return X;
}

Eigen::Isometry3d objectInWorld(const ObjectPose& pose, const ObjectDims& dims) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = orientationRotation(pose.ori);
  X.translation() = Eigen::Vector3d(pose.x, pose.y, restingHeight(dims, pose.ori));
  return X;
}

GripperPose gripperInWorld(const ObjectPose& pose, const ObjectDims& dims, const Part& part, int g) {
  // eq. (5): R_W_G1 = R_Ob0_G1 from the eq. (4) index (R_W_Ob0 = I, eq. 1);
  // P_W_G1 = R_Ob0_Ob1 * P_Ob1_G1 + P_W_Ob0
  GripperPose out;
  out.g = g;
  out.world_ori = composeOrientation(pose.ori, g);
  out.X_WG = Eigen::Isometry3d::Identity();
  out.X_WG.linear() = orientationRotation(out.world_ori);
  out.X_WG.translation() = orientationRotation(pose.ori) * part.center +
                           Eigen::Vector3d(pose.x, pose.y, restingHeight(dims, pose.ori));
  return out;
}

Eigen::Isometry3d gripperInBase(const Eigen::Isometry3d& X_WG0, const Eigen::Isometry3d& X_WG1) {
  // eq. (6)-(7): R_G0_G1 = R_W_G0^T R_W_G1, P_G0_G1 = R_W_G0^T (P_W_G1 - P_W_G0)
  const Eigen::Matrix3d Rt = X_WG0.linear().transpose();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rt * X_WG1.linear();
  X.translation() = Rt * (X_WG1.translation() - X_WG0.translation());
  return X;
}

}  // namespace pushgrasp::core
