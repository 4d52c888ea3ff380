#include "pushgrasp/learning/kinematic.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pushgrasp::learning {

namespace {
// local cell (yaw 0 = W axes) one step along a horizontal direction
int cellAlong(const Eigen::Vector3d& d) {
  const int cx = std::abs(d.x()) > 0.4 ? (d.x() > 0 ? 2 : 0) : 1;
  const int ry = std::abs(d.y()) > 0.4 ? (d.y() > 0 ? 0 : 2) : 1;
  return 3 * ry + cx;
}
}  // namespace

PushModel kinematicPushModel(const core::ObjectDims& dims, double D,
                             const KinematicModelOptions& o) {
  PushModel m(dims, D, o.prior_alpha);
  m.provenance.engine = "kinematic";
  const auto parts = core::objectParts(dims, D);
  for (int c = 0; c < kCanonical; ++c) {
    const int ori = 12 * c;
    const Eigen::Matrix3d& R = core::orientationRotation(ori);
    const Eigen::Vector3d ext = (R * dims.vec()).cwiseAbs();  // box extents in W
    for (int p = 0; p < m.parts(); ++p) {
      if (!m.pushable(ori, p)) continue;
      const auto& part = parts[p];
      const Eigen::Vector3d d = R * (-part.normal);  // push direction in W (horizontal)
      const Eigen::Vector3d q = R * part.center;     // part point relative to the centre
      const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(d);
      const double depth = std::abs(ext.dot(d.cwiseAbs()));    // footprint along the push
      const double width = std::abs(ext.dot(side.cwiseAbs())); // footprint across it
      const double height = q.z() + 0.5 * ext.z();             // part height above the table
      const double lateral = q.dot(side);
      const double torque = q.x() * d.y() - q.y() * d.x();     // (q x d).z
      const double p_rot =
          width > 0 ? o.p_rotate * std::clamp(std::abs(lateral) / (0.5 * width), 0.0, 1.0) : 0;
      const double p_top = o.p_topple * std::clamp((height / depth - 0.3) / 2.0, 0.0, 1.0);
      const double p_stay = o.p_stay;
      const double p_move =
          std::max(0.0, 1.0 - p_rot - p_top - p_stay - o.p_drift - o.p_yaw_noise);
      const int ahead = cellAlong(d);
      m.add(ori, p, ahead, ori, o.trials * p_move);
      // noise of a real push: drift to a diagonal cell, a turn either way
      m.add(ori, p, cellAlong(d + side), ori, o.trials * o.p_drift / 2);
      m.add(ori, p, cellAlong(d - side), ori, o.trials * o.p_drift / 2);
      m.add(ori, p, ahead, core::rotateYaw(ori, 1), o.trials * o.p_yaw_noise / 2);
      m.add(ori, p, ahead, core::rotateYaw(ori, -1), o.trials * o.p_yaw_noise / 2);
      m.add(ori, p, 4, ori, o.trials * p_stay);
      if (p_rot > 0)
        m.add(ori, p, ahead, core::rotateYaw(ori, torque > 0 ? 1 : -1), o.trials * p_rot);
      if (p_top > 0) {
        const Eigen::Matrix3d Rt =
            Eigen::AngleAxisd(3.14159265358979323846 / 2, side.normalized()).toRotationMatrix() * R;
        m.add(ori, p, ahead, core::nearestOrientation(Rt), o.trials * p_top);
      }
    }
  }
  return m;
}

}  // namespace pushgrasp::learning
