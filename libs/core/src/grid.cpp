// The object's local 3x3 grid (section II-B4), local <-> world outcomes and pose distance.

#include "pushgrasp/core/grid.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushgrasp::core {

namespace {

void checkCell(int cell, const char* what) {
  if (cell < 0 || cell >= kGridCells) {
    throw std::invalid_argument(std::string(what) + ": local grid cell must be in 0..8, got " +
                                std::to_string(cell));
  }
}

void checkCellSize(double s, const char* what) {
  if (!(s > 0) || !std::isfinite(s)) {
    throw std::invalid_argument(std::string(what) + ": cell size must be positive, got " +
                                std::to_string(s));
  }
}

Eigen::Matrix2d yawMatrix(double yaw) { return Eigen::Rotation2Dd(yaw).toRotationMatrix(); }

}  // namespace

Eigen::Vector2d localCellOffset(int cell, double cell_size) {
  checkCell(cell, "localCellOffset");
  const int r = cell / 3, c = cell % 3;
  return {(c - 1) * cell_size, (1 - r) * cell_size};
}

ObjectPose applyLocalOutcome(const ObjectPose& current, int cell, int outcome_ori, double cell_size) {
  checkCellSize(cell_size, "applyLocalOutcome");
  const int steps = yawStep(current.ori);
  const Eigen::Vector2d d = yawMatrix(yawOf(current.ori)) * localCellOffset(cell, cell_size);
  return {current.x + d.x(), current.y + d.y(), rotateYaw(outcome_ori, steps)};
}

LocalOutcome toLocalOutcome(const ObjectPose& before, const ObjectPose& after, double cell_size) {
  checkCellSize(cell_size, "toLocalOutcome");
  // the displacement in the before-pose yaw frame, snapped to the nearest cell and clamped
  const Eigen::Vector2d d =
      yawMatrix(-yawOf(before.ori)) * Eigen::Vector2d(after.x - before.x, after.y - before.y);
  const int c = std::clamp(static_cast<int>(std::lround(d.x() / cell_size)) + 1, 0, 2);
  const int r = std::clamp(1 - static_cast<int>(std::lround(d.y() / cell_size)), 0, 2);
  // the orientation turned back by the before yaw
  return {3 * r + c, rotateYaw(after.ori, -yawStep(before.ori))};
}

double poseDistance(const ObjectPose& a, const ObjectPose& b, double orientation_weight) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  const double t = orientation_weight * orientationAngle(a.ori, b.ori);
  return std::sqrt(dx * dx + dy * dy + t * t);
}

}  // namespace pushgrasp::core
