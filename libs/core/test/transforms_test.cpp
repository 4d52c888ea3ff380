// Gripper poses for actions on object parts: eq. (1)-(7).

#include "pushgrasp/core/transforms.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace pushgrasp::core;
using namespace pushgrasp::core::test;

namespace {

Eigen::Isometry3d iso(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

double isoDiff(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("admissible gripper orientations: 4 distinct rows with the right tip or thumb", "[transforms]") {
  // transcribed from table III: rows per thumb axis and per tip direction
  const std::set<int> by_thumb[6] = {{0, 1, 2, 3},     {4, 5, 6, 7},     {8, 9, 10, 11},
                                     {12, 13, 14, 15}, {16, 17, 18, 19}, {20, 21, 22, 23}};
  const std::set<int> by_tip[6] = {{7, 10, 19, 22}, {2, 11, 14, 23}, {3, 6, 15, 18},   // X+ Y+ Z+
                                   {5, 8, 17, 20},  {0, 9, 12, 21},  {1, 4, 13, 16}};  // X- Y- Z-
  for (int f = 0; f < 6; ++f) {
    const Axis facet = static_cast<Axis>(f);
    INFO("facet " << axisName(facet));
    const auto push = admissibleGripperOrientations(ActionType::Push, facet);
    const auto grasp = admissibleGripperOrientations(ActionType::Grasp, facet);
    const std::set<int> ps(push.begin(), push.end()), gs(grasp.begin(), grasp.end());
    CHECK(ps.size() == 4);
    CHECK(gs.size() == 4);
    // push: tip into the facet (tip direction = -normal); grasp: thumb along the facet normal
    CHECK(ps == by_tip[(f + 3) % 6]);
    CHECK(gs == by_thumb[f]);
    for (int g : push) {
      CHECK(maxAbsDiff(-gripperRotation(g).col(1), -axisVector(facet)) < 1e-12);
    }
    for (int g : grasp) {
      CHECK(maxAbsDiff(gripperRotation(g).col(0), axisVector(facet)) < 1e-12);
    }
  }
}

TEST_CASE("gripper and object frames", "[transforms]") {
  const ObjectDims d{0.03, 0.03, 0.10};
  const auto parts = objectParts(d);
  const Eigen::Isometry3d X_OG = gripperInObject(parts[3], 5);
  CHECK(maxAbsDiff(X_OG.linear(), gripperRotation(5)) == 0.0);
  CHECK(maxAbsDiff(X_OG.translation(), parts[3].center) == 0.0);
  // lying on its side (Y up) at yaw 60 deg: centre 1.5 cm above the table
  const Eigen::Isometry3d X_WO = objectInWorld({0.1, 0.2, 14}, d);
  CHECK(maxAbsDiff(X_WO.translation(), Eigen::Vector3d(0.1, 0.2, 0.015)) < 1e-15);
  CHECK(maxAbsDiff(X_WO.linear(), fixedXYZDeg(90, 0, 60)) < 1e-12);
}

TEST_CASE("eq. (2): W_T_G1 by composing matrices equals eq. (5) via the eq. (4) index", "[transforms][eq2]") {
  const ObjectDims d{0.03, 0.05, 0.10};
  const auto parts = objectParts(d);
  for (int ori = 0; ori < kNumOrientations; ++ori) {
    const ObjectPose pose{0.07 + 0.001 * ori, 0.21 - 0.002 * ori, ori};
    // X_W_Ob1 built independently: translation of Ob0 (eq. 1) times the table II rotation
    // resting height: half the side along the object axis that points up (row 2 of R_W_Ob1)
    const double h = std::abs(orientationRotation(ori).row(2).dot(d.vec())) / 2;
    const Eigen::Isometry3d X_W_Ob0 = iso(Eigen::Matrix3d::Identity(), Eigen::Vector3d(pose.x, pose.y, h));
    const Eigen::Isometry3d X_Ob0_Ob1 = iso(orientationRotation(ori), Eigen::Vector3d::Zero());
    for (const Part& part : parts) {
      for (ActionType type : {ActionType::Push, ActionType::Grasp}) {
        for (int g : admissibleGripperOrientations(type, part.facet)) {
          INFO("ori " << ori << " part " << part.index << " g " << g);
          const Eigen::Isometry3d X_Ob1_G1 = iso(gripperRotation(g), part.center);
          const Eigen::Isometry3d composed = X_W_Ob0 * X_Ob0_Ob1 * X_Ob1_G1;
          const GripperPose gp = gripperInWorld(pose, d, part, g);
          CHECK(gp.g == g);
          CHECK(gp.world_ori == composeOrientation(ori, g));
          CHECK(isoDiff(gp.X_WG, composed) < 1e-12);
          CHECK(isoDiff(objectInWorld(pose, d) * gripperInObject(part, g), composed) < 1e-12);
        }
      }
    }
  }
}

TEST_CASE("eq. (6)-(7): gripper in the robot base frame", "[transforms]") {
  const Eigen::Isometry3d X_WG0 = iso(fixedXYZDeg(10, -20, 135), Eigen::Vector3d(-0.3, 0.25, 0.4));
  const ObjectDims d{0.02, 0.04, 0.10};
  const auto parts = objectParts(d);
  for (int ori : {0, 5, 17, 30, 44, 59, 71}) {
    const ObjectPose pose{0.15, 0.1, ori};
    for (const Part& part : parts) {
      const int g = admissibleGripperOrientations(ActionType::Push, part.facet)[1];
      const GripperPose gp = gripperInWorld(pose, d, part, g);
      const Eigen::Isometry3d X_G0G1 = gripperInBase(X_WG0, gp.X_WG);
      CHECK(isoDiff(X_WG0 * X_G0G1, gp.X_WG) < 1e-12);
      // eq. (6)-(7) written out: G0_R_Ob0 Ob0_R_G1 and G0_R_Ob0 Ob0_P_G1 + G0_P_Ob0
      const Eigen::Matrix3d R_G0_Ob0 = X_WG0.linear().transpose();
      const Eigen::Vector3d P_W_Ob0(pose.x, pose.y, restingHeight(d, ori));
      const Eigen::Vector3d P_G0_Ob0 = R_G0_Ob0 * (P_W_Ob0 - X_WG0.translation());
      const Eigen::Vector3d P_Ob0_G1 = orientationRotation(ori) * part.center;
      CHECK(maxAbsDiff(X_G0G1.linear(), R_G0_Ob0 * orientationRotation(gp.world_ori)) < 1e-12);
      CHECK(maxAbsDiff(X_G0G1.translation(), R_G0_Ob0 * P_Ob0_G1 + P_G0_Ob0) < 1e-12);
    }
  }
}
