#pragma once
// Pushability and graspability maps (section II-A, III-A1): a push bit and a grasp bit per
// (table cell, gripper world orientation 0..71).

#include "pushgrasp/core/config.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::reachability {

/// Where a map came from (printed by `pushgrasp-reach info`, stored in the file).
struct MapProvenance {
  std::string robot;        // e.g. "iCubLisboa01", or "ubiquitous"
  std::string urdf_hash;    // core::hashHex of the URDF text
  std::string config_hash;  // hash of the robot + table config
  std::string fingerprint;  // kinematics::robotFingerprint of the robot it was built for ("" ubiquitous)
  std::int64_t created_utime = 0;  // microseconds since the epoch
  int shard_k = 0, shard_n = 1;    // a shard covers cells with cell % n == k
};

/// A reach map over the table grid. Cells: ix in [0,nx), iy in [0,ny), iz in [0,nz) of size
/// cell_size_m, with cell (0,0,0) spanning [origin, origin + cell_size) in the world frame W.
struct ReachMap {
  int nx = 0, ny = 0, nz = 0;
  int orientations = 72;
  double cell_size_m = 0.03;
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  // m, lower corner of cell (0,0,0)
  std::vector<std::uint8_t> push;   // size cells() * orientations, 0/1
  std::vector<std::uint8_t> grasp;  // same layout
  std::vector<std::uint8_t> done;   // per cell: 1 where this map (or shard) computed the cell
  MapProvenance provenance;

  /// An empty (all false) map.
  static ReachMap empty(int nx, int ny, int nz, double cell_size_m, const Eigen::Vector3d& origin_W);
  /// The map of an ubiquitous manipulator: every entry true (paper fig. 10(b)).
  static ReachMap ubiquitous(int nx, int ny, int nz, double cell_size_m,
                             const Eigen::Vector3d& origin_W);

  int cells() const { return nx * ny * nz; }
  /// Linear cell index, ix fastest: ix + nx * (iy + ny * iz).
  int cellIndex(int ix, int iy, int iz) const { return ix + nx * (iy + ny * iz); }
  /// Entry index of (cell, orientation).
  std::size_t entry(int cell, int ori) const {
    return static_cast<std::size_t>(cell) * orientations + ori;
  }
  /// Cell of a world point, or -1 when the point is off the grid (off the table or too high).
  /// (Inline: the planners ask it for every candidate push.)
  int cellOf(const Eigen::Vector3d& p_W) const {
    if (!p_W.allFinite() || cell_size_m <= 0) return -1;
    const Eigen::Vector3d u = (p_W - origin_W) / cell_size_m;
    const double ix = std::floor(u.x()), iy = std::floor(u.y()), iz = std::floor(u.z());
    if (ix < 0 || iy < 0 || iz < 0 || ix >= nx || iy >= ny || iz >= nz) return -1;
    return cellIndex(static_cast<int>(ix), static_cast<int>(iy), static_cast<int>(iz));
  }
  /// Centre of a cell in W.
  Eigen::Vector3d cellCenter(int cell) const;
  /// Push / grasp bit at a world point and gripper world orientation; false off the grid.
  bool pushable(const Eigen::Vector3d& p_W, int world_ori) const;
  bool graspable(const Eigen::Vector3d& p_W, int world_ori) const;
  /// Number of pushable (graspable) orientations at a cell.
  int pushCount(int cell) const;
  int graspCount(int cell) const;
};

/// Why `map` does not cover `table`'s grid ("" when it does): the cell counts, the cell size and
/// the origin (the table corner) must be the table's. A map built for another table is refused.
std::string gridMismatch(const ReachMap& map, const core::TableConfig& table);

/// Why `map` is not a map of the configured robot ("" when it is): its recorded fingerprint
/// (kinematics::robotFingerprint) differs from `fingerprint`, the configured robot's. An
/// ubiquitous map (robot "ubiquitous") fits every robot. The message names both robots and
/// fingerprints and the way out (rebuild, or --allow-map-mismatch).
std::string robotMismatch(const ReachMap& map, const std::string& robot_name, const std::string& fingerprint);
/// robotMismatch against the configured robot (config.robot_file loaded with config.table, which
/// also refuses a typo in robot.yaml with its path; an ubiquitous map loads no robot).
/// Throws std::invalid_argument "`source`: <why>" for a map of another robot; with `allow`
/// (--allow-map-mismatch) returns that text instead, for the caller to warn with; "" when it fits.
std::string checkMapRobot(const ReachMap& map, const core::Config& config, const std::string& source, bool allow);

}  // namespace pushgrasp::reachability
