#pragma once
// Cameras for off-screen rendering. The same matrices drive OpenGL and projectToPixel, so a
// test can find where a world point lands in the image.

#include <Eigen/Geometry>

namespace pushgrasp::render {

/// A pinhole (perspective) or orthographic top-down camera, all positions in the world frame W.
struct Camera {
  enum class Kind { Perspective, TopDown };
  Kind kind = Kind::Perspective;
  Eigen::Vector3d eye_W{0.15, -0.35, 0.40};    // m, perspective: camera position
  Eigen::Vector3d target_W{0.15, 0.15, 0.0};   // m, the point looked at (top-down: view centre)
  Eigen::Vector3d up_W{0, 0, 1};               // perspective: world direction shown upwards
  double fov_y_deg = 40;                       // perspective: vertical field of view
  double half_x_m = 0.2, half_y_m = 0.2;      // top-down: half of the rectangle to show, m
  double near_m = 0.01, far_m = 10.0;

  /// A perspective camera at `eye_W` looking at `target_W`.
  static Camera perspective(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                            double fov_y_deg = 40);
  /// A perspective camera on a sphere around `target_W`: azimuth about W z from W +x, elevation
  /// above the table plane, degrees; distance in m.
  static Camera orbit(const Eigen::Vector3d& target_W, double distance_m, double azimuth_deg,
                      double elevation_deg, double fov_y_deg = 40);
  /// An orthographic camera looking down W -z with W +x to the right and W +y up in the image,
  /// showing at least the rectangle [x0, x1] x [y0, y1] (m) for any image aspect.
  static Camera topDown(double x0, double x1, double y0, double y1);

  /// R and t of the view transform (world to camera, OpenGL convention: camera looks along -z).
  Eigen::Matrix4d view() const;
  /// The OpenGL projection matrix for an image of the given aspect (width / height).
  Eigen::Matrix4d projection(double aspect) const;
  /// Top-down only: the visible half width / half height for an aspect, m.
  Eigen::Vector2d topDownHalfSize(double aspect) const;
};

/// Where a world point lands in a width x height image rendered with `camera`: x to the right
/// and y down in pixels from the top-left corner of the image (pixel (i, j) covers [i, i+1)),
/// z the window depth in [0, 1]. Points behind a perspective camera get z outside [0, 1].
Eigen::Vector3d projectToPixel(const Camera& camera, int width, int height,
                               const Eigen::Vector3d& p_W);

}  // namespace pushgrasp::render
