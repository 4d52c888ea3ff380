#include "pushgrasp/render/camera.hpp"

#include <cmath>
#include <stdexcept>

namespace pushgrasp::render {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kTopDownHeight = 5.0;  // m above the table: the orthographic eye
}  // namespace

Camera Camera::perspective(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                           double fov_y_deg) {
  Camera c;
  c.kind = Kind::Perspective;
  c.eye_W = eye_W;
  c.target_W = target_W;
  c.fov_y_deg = fov_y_deg;
  return c;
}

Camera Camera::orbit(const Eigen::Vector3d& target_W, double distance_m, double azimuth_deg,
                     double elevation_deg, double fov_y_deg) {
  const double az = azimuth_deg * kPi / 180.0, el = elevation_deg * kPi / 180.0;
  const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                            std::sin(el));
  return perspective(target_W + distance_m * dir, target_W, fov_y_deg);
}

Camera Camera::topDown(double x0, double x1, double y0, double y1) {
  if (!(x1 > x0) || !(y1 > y0))
    throw std::invalid_argument("Camera::topDown: empty rectangle");
  Camera c;
  c.kind = Kind::TopDown;
  c.target_W = {0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0};
  c.eye_W = c.target_W + Eigen::Vector3d(0, 0, kTopDownHeight);
  c.up_W = Eigen::Vector3d::UnitY();
  c.half_x_m = 0.5 * (x1 - x0);
  c.half_y_m = 0.5 * (y1 - y0);
  c.near_m = 0.1;
  c.far_m = 2 * kTopDownHeight;
  return c;
}

Eigen::Matrix4d Camera::view() const {
  Eigen::Vector3d eye = eye_W, up = up_W;
  if (kind == Kind::TopDown) {
    eye = target_W + Eigen::Vector3d(0, 0, kTopDownHeight);
    up = Eigen::Vector3d::UnitY();
  }
  // gluLookAt
  const Eigen::Vector3d f = (target_W - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-9) s = f.cross(Eigen::Vector3d::UnitY());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.block<1, 3>(0, 0) = s.transpose();
  M.block<1, 3>(1, 0) = u.transpose();
  M.block<1, 3>(2, 0) = -f.transpose();
  M(0, 3) = -s.dot(eye);
  M(1, 3) = -u.dot(eye);
  M(2, 3) = f.dot(eye);
  return M;
}

Eigen::Vector2d Camera::topDownHalfSize(double aspect) const {
  // fit the asked rectangle, widening one side to the image aspect
  double hx = half_x_m, hy = half_y_m;
  if (hx / hy < aspect)
    hx = hy * aspect;
  else
    hy = hx / aspect;
  return {hx, hy};
}

Eigen::Matrix4d Camera::projection(double aspect) const {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  const double n = near_m, f = far_m;
  if (kind == Kind::Perspective) {
    // gluPerspective
    const double t = 1.0 / std::tan(0.5 * fov_y_deg * kPi / 180.0);
    P(0, 0) = t / aspect;
    P(1, 1) = t;
    P(2, 2) = (f + n) / (n - f);
    P(2, 3) = 2 * f * n / (n - f);
    P(3, 2) = -1;
  } else {
    // glOrtho(-hx, hx, -hy, hy, n, f)
    const Eigen::Vector2d h = topDownHalfSize(aspect);
    P(0, 0) = 1.0 / h.x();
    P(1, 1) = 1.0 / h.y();
    P(2, 2) = -2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1;
  }
  return P;
}

Eigen::Vector3d projectToPixel(const Camera& camera, int width, int height,
                               const Eigen::Vector3d& p_W) {
  const double aspect = static_cast<double>(width) / height;
  const Eigen::Vector4d clip =
      camera.projection(aspect) * camera.view() * Eigen::Vector4d(p_W.x(), p_W.y(), p_W.z(), 1);
  if (clip.w() <= 0) return {0, 0, -1};
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  // viewport transform; image rows run top to bottom
  return {(ndc.x() + 1) * 0.5 * width, (1 - ndc.y()) * 0.5 * height, (ndc.z() + 1) * 0.5};
}

}  // namespace pushgrasp::render
