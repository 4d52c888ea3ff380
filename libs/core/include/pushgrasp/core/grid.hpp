#pragma once
// Object pose on the table, the object's local 3x3 grid (section II-B4) and pose distance.

#include <Eigen/Core>

namespace pushgrasp::core {

inline constexpr int kGridCells = 9;  // local 3x3 grid

/// Object pose: bounding-box centre (x, y) in the world (table) frame W, metres, and the
/// discrete orientation 0..71. The centre's height follows from orientation and dims.
struct ObjectPose {
  double x = 0;
  double y = 0;
  int ori = 0;
  bool operator==(const ObjectPose&) const = default;
};

/// Offset of local cell `cell` (0..8) from the centre cell, in the object's yaw frame, m.
/// Index 3r + c: c = 0,1,2 -> x offset -1,0,+1 cells; r = 0,1,2 -> y offset +1,0,-1 cells.
Eigen::Vector2d localCellOffset(int cell, double cell_size);

/// The world pose reached from `current` when a push outcome lands in local cell `cell` with
/// canonical-frame outcome orientation `outcome_ori` (as learned at yaw 0): the grid is turned by
/// the current yaw and the outcome orientation turned by the same yaw (section V-A).
ObjectPose applyLocalOutcome(const ObjectPose& current, int cell, int outcome_ori, double cell_size);

/// Inverse of applyLocalOutcome for an observed world pose: the nearest local cell (clamped to the
/// 3x3 grid) and the outcome orientation in the canonical frame of `before`.
struct LocalOutcome {
  int cell = 4;
  int ori = 0;
};
LocalOutcome toLocalOutcome(const ObjectPose& before, const ObjectPose& after, double cell_size);

/// Weight of orientation in pose distance: metres per radian. The default is 0.03 m per 30 deg.
inline constexpr double kDefaultOrientationWeight = 0.03 / (3.14159265358979323846 / 6.0);

/// sqrt(|dp|^2 + (w * theta)^2), theta the geodesic angle between the orientations.
double poseDistance(const ObjectPose& a, const ObjectPose& b,
                    double orientation_weight = kDefaultOrientationWeight);

}  // namespace pushgrasp::core
