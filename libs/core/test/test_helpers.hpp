#pragma once
// Independent helpers for core's tests: rotation matrices written out by hand (not through
// Eigen's AngleAxis nor core::fixedXYZ), so the tests check the library against a second path.

#include <Eigen/Core>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

namespace pushgrasp::core::test {

/// A fresh folder under the build tree, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix) {
    std::random_device rd;
    path = std::filesystem::path(PUSHGRASP_BINARY_DIR) / "tmp" / (prefix + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  /// Writes a file in the folder and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return path / name;
  }
};

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// exact cos/sin for multiples of 90 degrees, std::cos/std::sin otherwise
inline void cosSin(double deg, double& c, double& s) {
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360.0;
  if (d == 0) { c = 1; s = 0; return; }
  if (d == 90) { c = 0; s = 1; return; }
  if (d == 180) { c = -1; s = 0; return; }
  if (d == 270) { c = 0; s = -1; return; }
  c = std::cos(d * kDeg);
  s = std::sin(d * kDeg);
}

inline Eigen::Matrix3d rotX(double deg) {
  double c, s;
  cosSin(deg, c, s);
  Eigen::Matrix3d R;
  R << 1, 0, 0,
       0, c, -s,
       0, s, c;
  return R;
}

inline Eigen::Matrix3d rotY(double deg) {
  double c, s;
  cosSin(deg, c, s);
  Eigen::Matrix3d R;
  R << c, 0, s,
       0, 1, 0,
       -s, 0, c;
  return R;
}

inline Eigen::Matrix3d rotZ(double deg) {
  double c, s;
  cosSin(deg, c, s);
  Eigen::Matrix3d R;
  R << c, -s, 0,
       s, c, 0,
       0, 0, 1;
  return R;
}

// Fixed-XYZ: R = Rz(gamma) Ry(beta) Rx(alpha), degrees (ARCHITECTURE.md)
inline Eigen::Matrix3d fixedXYZDeg(double alpha, double beta, double gamma) {
  return rotZ(gamma) * rotY(beta) * rotX(alpha);
}

inline double maxAbsDiff(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).cwiseAbs().maxCoeff();
}

}  // namespace pushgrasp::core::test
