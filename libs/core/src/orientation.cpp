// Discrete orientations: table II (72 object orientations), table III (24 gripper-to-object
// orientations) and the eq. (4) composition map. Every rotation and map is computed once.

#include "pushgrasp/core/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushgrasp::core {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

void checkOrientation(int index, const char* what) {
  if (index < 0 || index >= kNumOrientations) {
    throw std::invalid_argument(std::string(what) + ": orientation index must be in 0..71, got " +
                                std::to_string(index));
  }
}

void checkGripper(int g, const char* what) {
  if (g < 0 || g >= kNumGripperOrientations) {
    throw std::invalid_argument(std::string(what) +
                                ": gripper orientation index must be in 0..23, got " +
                                std::to_string(g));
  }
}

// table II: (alpha, beta) of each block of 12, degrees; gamma = 30 deg * (i % 12)
constexpr double kTable2[6][2] = {
    {0, 0},    // Z up
    {90, 0},   // Y up
    {0, 270},  // X up
    {180, 0},  // Z down
    {270, 0},  // Y down
    {0, 90},   // X down
};

// table III: alpha, beta, gamma in degrees, row g
constexpr double kTable3[24][3] = {
    {0, 0, 0},     {90, 0, 0},    {180, 0, 0},   {270, 0, 0},     // thumb X+
    {90, 0, 90},   {180, 0, 90},  {270, 0, 90},  {0, 0, 90},      // thumb Y+
    {0, 270, 270}, {0, 270, 0},   {0, 270, 90},  {0, 270, 180},   // thumb Z+
    {180, 0, 180}, {90, 0, 180},  {0, 0, 180},   {270, 0, 180},   // thumb X-
    {90, 0, 270},  {0, 0, 270},   {270, 0, 270}, {180, 0, 270},   // thumb Y-
    {0, 90, 270},  {0, 90, 0},    {0, 90, 90},   {0, 90, 180},    // thumb Z-
};

// snap entries within roundoff of -1, 0 or 1 to the exact value (cos 90 deg etc.), so that
// axis-aligned rotations and their products are exact
Eigen::Matrix3d clean(Eigen::Matrix3d R) {
  for (int i = 0; i < 9; ++i) {
    double& v = R.data()[i];
    for (double t : {-1.0, 0.0, 1.0}) {
      if (std::abs(v - t) < 1e-12) v = t;
    }
  }
  return R;
}

struct Tables {
  std::array<FixedXYZ, kNumOrientations> angles;
  std::array<Eigen::Matrix3d, kNumOrientations> R;
  std::array<Axis, kNumOrientations> up;
  std::array<FixedXYZ, kNumGripperOrientations> g_angles;
  std::array<Eigen::Matrix3d, kNumGripperOrientations> G;
  std::array<Axis, kNumGripperOrientations> thumb, tip;
  std::array<std::array<int, kNumGripperOrientations>, kNumOrientations> compose;
  std::array<std::array<double, kNumOrientations>, kNumOrientations> angle;
};

int nearestIn(const std::array<Eigen::Matrix3d, kNumOrientations>& Rs, const Eigen::Matrix3d& R) {
  // max trace(Ri^T R) <=> min geodesic angle; first index wins a tie
  int best = 0;
  double best_trace = -1e300;
  for (int i = 0; i < kNumOrientations; ++i) {
    const double t = Rs[i].cwiseProduct(R).sum();
    if (t > best_trace + 1e-12) {
      best_trace = t;
      best = i;
    }
  }
  return best;
}

Tables build() {
  Tables t;
  // table II
  for (int i = 0; i < kNumOrientations; ++i) {
    const int block = i / kYawSteps;
    t.angles[i] = {kTable2[block][0] * kDeg, kTable2[block][1] * kDeg, 30.0 * (i % kYawSteps) * kDeg};
    t.R[i] = clean(fixedXYZ(t.angles[i]));
    // the object axis that points along world +z: row 2 of R_W_Ob1
    t.up[i] = nearestAxis(t.R[i].transpose() * Eigen::Vector3d::UnitZ());
  }
  // table III
  for (int g = 0; g < kNumGripperOrientations; ++g) {
    t.g_angles[g] = {kTable3[g][0] * kDeg, kTable3[g][1] * kDeg, kTable3[g][2] * kDeg};
    t.G[g] = clean(fixedXYZ(t.g_angles[g]));
    t.thumb[g] = nearestAxis(t.G[g].col(0));
    t.tip[g] = nearestAxis(-t.G[g].col(1));
  }
  // eq. (4): R_W_G1 = R_W_Ob1 * R_Ob1_G1 snapped to the 72; the set is closed, so exact
  for (int o = 0; o < kNumOrientations; ++o) {
    for (int g = 0; g < kNumGripperOrientations; ++g) {
      const Eigen::Matrix3d RG = t.R[o] * t.G[g];
      const int k = nearestIn(t.R, RG);
      if ((t.R[k] - RG).cwiseAbs().maxCoeff() > 1e-9) {
        throw std::logic_error("eq. (4): orientation " + std::to_string(o) + " x gripper " +
                               std::to_string(g) + " is not one of the 72");
      }
      t.compose[o][g] = k;
    }
  }
  // pairwise geodesic angles
  for (int a = 0; a < kNumOrientations; ++a) {
    for (int b = 0; b < kNumOrientations; ++b) t.angle[a][b] = rotationAngle(t.R[a], t.R[b]);
  }
  return t;
}

const Tables& tables() {
  static const Tables t = build();
  return t;
}

}  // namespace

Eigen::Vector3d axisVector(Axis a) {
  switch (a) {
    case Axis::XPos: return Eigen::Vector3d::UnitX();
    case Axis::YPos: return Eigen::Vector3d::UnitY();
    case Axis::ZPos: return Eigen::Vector3d::UnitZ();
    case Axis::XNeg: return -Eigen::Vector3d::UnitX();
    case Axis::YNeg: return -Eigen::Vector3d::UnitY();
    case Axis::ZNeg: return -Eigen::Vector3d::UnitZ();
  }
  throw std::invalid_argument("axisVector: invalid axis " + std::to_string(static_cast<int>(a)));
}

std::string axisName(Axis a) {
  switch (a) {
    case Axis::XPos: return "X+";
    case Axis::YPos: return "Y+";
    case Axis::ZPos: return "Z+";
    case Axis::XNeg: return "X-";
    case Axis::YNeg: return "Y-";
    case Axis::ZNeg: return "Z-";
  }
  throw std::invalid_argument("axisName: invalid axis " + std::to_string(static_cast<int>(a)));
}

Axis nearestAxis(const Eigen::Vector3d& v) {
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return static_cast<Axis>(v[k] >= 0 ? k : k + 3);
}

Eigen::Matrix3d fixedXYZ(const FixedXYZ& a) {
  return (Eigen::AngleAxisd(a.gamma, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(a.beta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.alpha, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

FixedXYZ orientationAngles(int index) {
  checkOrientation(index, "orientationAngles");
  return tables().angles[index];
}

const Eigen::Matrix3d& orientationRotation(int index) {
  checkOrientation(index, "orientationRotation");
  return tables().R[index];
}

int nearestOrientation(const Eigen::Matrix3d& R) { return nearestIn(tables().R, R); }

Axis upAxis(int index) {
  checkOrientation(index, "upAxis");
  return tables().up[index];
}

double yawOf(int index) {
  checkOrientation(index, "yawOf");
  return 30.0 * (index % kYawSteps) * kDeg;
}

int yawStep(int index) {
  checkOrientation(index, "yawStep");
  return index % kYawSteps;
}

int canonicalOf(int index) {
  checkOrientation(index, "canonicalOf");
  return kYawSteps * (index / kYawSteps);
}

int rotateYaw(int index, int steps) {
  checkOrientation(index, "rotateYaw");
  const int s = ((index % kYawSteps + steps) % kYawSteps + kYawSteps) % kYawSteps;
  return kYawSteps * (index / kYawSteps) + s;
}

double orientationAngle(int a, int b) {
  checkOrientation(a, "orientationAngle");
  checkOrientation(b, "orientationAngle");
  return tables().angle[a][b];
}

double rotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  // angle of E = A^T B from cos = (tr E - 1) / 2 and sin = |vee(E - E^T)| / 2
  const Eigen::Matrix3d E = A.transpose() * B;
  const double c = (E.trace() - 1.0) / 2.0;
  const Eigen::Vector3d v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  const double s = v.norm() / 2.0;
  return std::atan2(s, c);
}

FixedXYZ gripperAngles(int g) {
  checkGripper(g, "gripperAngles");
  return tables().g_angles[g];
}

const Eigen::Matrix3d& gripperRotation(int g) {
  checkGripper(g, "gripperRotation");
  return tables().G[g];
}

Axis gripperThumbAxis(int g) {
  checkGripper(g, "gripperThumbAxis");
  return tables().thumb[g];
}

Axis gripperTipDirection(int g) {
  checkGripper(g, "gripperTipDirection");
  return tables().tip[g];
}

int composeOrientation(int object_ori, int g) {
  checkOrientation(object_ori, "composeOrientation");
  checkGripper(g, "composeOrientation");
  return tables().compose[object_ori][g];
}

}  // namespace pushgrasp::core
