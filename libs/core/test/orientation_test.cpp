// Table II (72 object orientations), table III (24 gripper orientations), eq. (4).

#include "pushgrasp/core/orientation.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <stdexcept>
#include <string>

using namespace pushgrasp::core;
using namespace pushgrasp::core::test;

namespace {

// table II transcribed from the paper: alpha, beta (degrees) of each block of 12 and the
// reference axis that points up; gamma = 30 deg * (i - 12 * block)
struct Table2Row {
  double alpha, beta;
  Eigen::Vector3d up_in_object;  // the object axis that points to world +z
  const char* name;
};
const Table2Row kTable2[6] = {
    {0, 0, {0, 0, 1}, "Z up"},      // i = 0..11
    {90, 0, {0, 1, 0}, "Y up"},     // i = 12..23
    {0, 270, {1, 0, 0}, "X up"},    // i = 24..35
    {180, 0, {0, 0, -1}, "Z down"}, // i = 36..47
    {270, 0, {0, -1, 0}, "Y down"}, // i = 48..59
    {0, 90, {-1, 0, 0}, "X down"},  // i = 60..71
};

// table III transcribed from the paper: thumb, #, alpha, beta, gamma, tip direction
struct Table3Row {
  const char* thumb;
  int g;
  double alpha, beta, gamma;
  const char* tip;
};
const Table3Row kTable3[24] = {
    {"X+", 0, 0, 0, 0, "Y-"},      {"X+", 1, 90, 0, 0, "Z-"},
    {"X+", 2, 180, 0, 0, "Y+"},    {"X+", 3, 270, 0, 0, "Z+"},
    {"Y+", 4, 90, 0, 90, "Z-"},    {"Y+", 5, 180, 0, 90, "X-"},
    {"Y+", 6, 270, 0, 90, "Z+"},   {"Y+", 7, 0, 0, 90, "X+"},
    {"Z+", 8, 0, 270, 270, "X-"},  {"Z+", 9, 0, 270, 0, "Y-"},
    {"Z+", 10, 0, 270, 90, "X+"},  {"Z+", 11, 0, 270, 180, "Y+"},
    {"X-", 12, 180, 0, 180, "Y-"}, {"X-", 13, 90, 0, 180, "Z-"},
    {"X-", 14, 0, 0, 180, "Y+"},   {"X-", 15, 270, 0, 180, "Z+"},
    {"Y-", 16, 90, 0, 270, "Z-"},  {"Y-", 17, 0, 0, 270, "X-"},
    {"Y-", 18, 270, 0, 270, "Z+"}, {"Y-", 19, 180, 0, 270, "X+"},
    {"Z-", 20, 0, 90, 270, "X-"},  {"Z-", 21, 0, 90, 0, "Y-"},
    {"Z-", 22, 0, 90, 90, "X+"},   {"Z-", 23, 0, 90, 180, "Y+"},
};

Eigen::Vector3d vecOfName(const std::string& n) {
  const double s = n[1] == '+' ? 1.0 : -1.0;
  if (n[0] == 'X') return {s, 0, 0};
  if (n[0] == 'Y') return {0, s, 0};
  return {0, 0, s};
}

}  // namespace

TEST_CASE("axes: vectors, names and nearest axis", "[orientation]") {
  const char* names[6] = {"X+", "Y+", "Z+", "X-", "Y-", "Z-"};
  for (int a = 0; a < 6; ++a) {
    const Axis ax = static_cast<Axis>(a);
    CHECK(axisName(ax) == names[a]);
    CHECK(maxAbsDiff(axisVector(ax), vecOfName(names[a])) == 0.0);
    CHECK(nearestAxis(vecOfName(names[a])) == ax);
    CHECK(nearestAxis(0.9 * vecOfName(names[a]) + Eigen::Vector3d(0.3, -0.2, 0.25)) == ax);
  }
}

TEST_CASE("fixedXYZ is Rz(gamma) Ry(beta) Rx(alpha)", "[orientation]") {
  for (double a : {0.0, 30.0, 90.0, 200.0}) {
    for (double b : {0.0, 45.0, 270.0}) {
      for (double g : {0.0, 60.0, 330.0}) {
        CHECK(maxAbsDiff(fixedXYZ({a * kDeg, b * kDeg, g * kDeg}), fixedXYZDeg(a, b, g)) < 1e-12);
      }
    }
  }
}

TEST_CASE("table II: every orientation has the stated angles, up axis and yaw", "[orientation][table2]") {
  for (int i = 0; i < kNumOrientations; ++i) {
    INFO("orientation " << i);
    const Table2Row& row = kTable2[i / 12];
    const double gamma = 30.0 * (i - 12 * (i / 12));
    const FixedXYZ a = orientationAngles(i);
    CHECK(a.alpha == Approx(row.alpha * kDeg).margin(1e-12));
    CHECK(a.beta == Approx(row.beta * kDeg).margin(1e-12));
    CHECK(a.gamma == Approx(gamma * kDeg).margin(1e-12));

    // the rotation against an independent Rz Ry Rx product
    const Eigen::Matrix3d R = fixedXYZDeg(row.alpha, row.beta, gamma);
    CHECK(maxAbsDiff(orientationRotation(i), R) < 1e-12);

    // the stated reference axis points up: R * axis = world +z
    CHECK(maxAbsDiff(orientationRotation(i) * row.up_in_object, Eigen::Vector3d::UnitZ()) < 1e-12);
    CHECK(maxAbsDiff(axisVector(upAxis(i)), row.up_in_object) == 0.0);

    // the stated yaw: R = Rz(gamma) * R(canonical of the block)
    CHECK(maxAbsDiff(orientationRotation(i), rotZ(gamma) * fixedXYZDeg(row.alpha, row.beta, 0)) < 1e-12);
    CHECK(yawOf(i) == Approx(gamma * kDeg).margin(1e-12));
    CHECK(yawStep(i) == i % 12);
    CHECK(canonicalOf(i) == 12 * (i / 12));

    // nearest orientation of its own rotation and of a slightly perturbed one
    CHECK(nearestOrientation(orientationRotation(i)) == i);
    CHECK(nearestOrientation(rotZ(10) * rotX(8) * orientationRotation(i)) == i);
    CHECK(nearestOrientation(rotZ(-14) * orientationRotation(i)) == i);
    CHECK(nearestOrientation(rotZ(16) * orientationRotation(i)) == rotateYaw(i, 1));
  }
}

TEST_CASE("table II rotations are distinct and orthonormal", "[orientation][table2]") {
  for (int i = 0; i < kNumOrientations; ++i) {
    const Eigen::Matrix3d& R = orientationRotation(i);
    CHECK(maxAbsDiff(R.transpose() * R, Eigen::Matrix3d::Identity()) < 1e-12);
    CHECK(R.determinant() == Approx(1.0));
    for (int j = 0; j < i; ++j) CHECK(orientationAngle(i, j) > 29.9 * kDeg);
  }
}

TEST_CASE("yaw rotation and orientation angles", "[orientation]") {
  CHECK(rotateYaw(0, 1) == 1);
  CHECK(rotateYaw(11, 1) == 0);
  CHECK(rotateYaw(12, -1) == 23);
  CHECK(rotateYaw(30, 25) == 31);
  CHECK(rotateYaw(60, -13) == 71);
  for (int i = 0; i < kNumOrientations; ++i) {
    for (int s = -14; s <= 14; ++s) {
      const int j = rotateYaw(i, s);
      CHECK(maxAbsDiff(orientationRotation(j), rotZ(30.0 * s) * orientationRotation(i)) < 1e-9);
    }
  }
  CHECK(orientationAngle(0, 0) == 0.0);
  CHECK(orientationAngle(0, 1) == Approx(30 * kDeg));
  CHECK(orientationAngle(0, 6) == Approx(kPi));
  CHECK(orientationAngle(0, 36) == Approx(kPi));  // Z down: 180 deg about X
  CHECK(orientationAngle(0, 12) == Approx(kPi / 2));
  CHECK(orientationAngle(5, 17) == orientationAngle(17, 5));
  CHECK(rotationAngle(rotX(1e-5), Eigen::Matrix3d::Identity()) == Approx(1e-5 * kDeg).epsilon(1e-6));
  CHECK(rotationAngle(rotY(179.0), Eigen::Matrix3d::Identity()) == Approx(179 * kDeg));
}

TEST_CASE("orientation functions reject indices out of range", "[orientation]") {
  for (int bad : {-1, 72, 1000}) {
    CHECK_THROWS_AS(orientationRotation(bad), std::invalid_argument);
    CHECK_THROWS_AS(orientationAngles(bad), std::invalid_argument);
    CHECK_THROWS_AS(upAxis(bad), std::invalid_argument);
    CHECK_THROWS_AS(yawOf(bad), std::invalid_argument);
    CHECK_THROWS_AS(rotateYaw(bad, 1), std::invalid_argument);
    CHECK_THROWS_AS(orientationAngle(0, bad), std::invalid_argument);
    CHECK_THROWS_AS(composeOrientation(bad, 0), std::invalid_argument);
  }
  for (int bad : {-1, 24}) {
    CHECK_THROWS_AS(gripperRotation(bad), std::invalid_argument);
    CHECK_THROWS_AS(gripperAngles(bad), std::invalid_argument);
    CHECK_THROWS_AS(gripperThumbAxis(bad), std::invalid_argument);
    CHECK_THROWS_AS(gripperTipDirection(bad), std::invalid_argument);
    CHECK_THROWS_AS(composeOrientation(0, bad), std::invalid_argument);
  }
}

TEST_CASE("table III: every row has the stated angles, thumb axis and tip direction", "[orientation][table3]") {
  std::set<std::pair<int, int>> thumb_tip;
  for (const Table3Row& row : kTable3) {
    INFO("gripper orientation " << row.g);
    const FixedXYZ a = gripperAngles(row.g);
    CHECK(a.alpha == Approx(row.alpha * kDeg).margin(1e-12));
    CHECK(a.beta == Approx(row.beta * kDeg).margin(1e-12));
    CHECK(a.gamma == Approx(row.gamma * kDeg).margin(1e-12));
    const Eigen::Matrix3d R = fixedXYZDeg(row.alpha, row.beta, row.gamma);
    CHECK(maxAbsDiff(gripperRotation(row.g), R) < 1e-12);
    // thumb = +X of G1 and tip = -Y of G1, in the object frame
    CHECK(maxAbsDiff(R.col(0), vecOfName(row.thumb)) < 1e-12);
    CHECK(maxAbsDiff(-R.col(1), vecOfName(row.tip)) < 1e-12);
    CHECK(axisName(gripperThumbAxis(row.g)) == row.thumb);
    CHECK(axisName(gripperTipDirection(row.g)) == row.tip);
    thumb_tip.insert({static_cast<int>(gripperThumbAxis(row.g)), static_cast<int>(gripperTipDirection(row.g))});
  }
  // the 24 rows are the 24 axis-aligned rotations: every (thumb, tip) pair exactly once
  CHECK(thumb_tip.size() == 24);
}

TEST_CASE("eq. (4): the 72 x 24 map agrees with composing rotations and is closed", "[orientation][eq4]") {
  for (int o = 0; o < kNumOrientations; ++o) {
    const Table2Row& row = kTable2[o / 12];
    const Eigen::Matrix3d R_W_Ob1 = fixedXYZDeg(row.alpha, row.beta, 30.0 * (o % 12));
    std::set<int> seen;
    for (const Table3Row& g : kTable3) {
      INFO("object orientation " << o << ", gripper orientation " << g.g);
      const Eigen::Matrix3d R_W_G1 = R_W_Ob1 * fixedXYZDeg(g.alpha, g.beta, g.gamma);
      const int k = composeOrientation(o, g.g);
      REQUIRE(k >= 0);
      REQUIRE(k < kNumOrientations);
      // closed: the product is exactly one of the 72
      CHECK(maxAbsDiff(orientationRotation(k), R_W_G1) < 1e-9);
      seen.insert(k);
    }
    // distinct gripper orientations give distinct world orientations
    CHECK(seen.size() == 24);
  }
}
