#pragma once
// Building, merging, checking and summarizing reach maps (section II-A, III-A1, V-B).
//
// For each grid cell centre p_W and each gripper world orientation o (table II, R_WG =
// core::orientationRotation(o)) the builder solves IK for the tool frame G at (p_W, R_WG) with a
// free rotation about G's push axis (the tip, -Y) within +-reach.free_angle_rad; the entry is
// pushable when also the straight 3 cm path along the tip is smooth and collision-free, graspable
// when the 3 cm path straight up (W z) is. A cell's result depends only on the cell, the robot, the
// table and the seed, so shards merged equal a one-shot build: IK seeds are neighbour solutions
// from a fixed set of probe cells solved first (the same in every shard), nearest first, then the
// same cell's previous orientation; restarts come from a per-entry random stream.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace pushgrasp::reachability {

/// Neighbour seeds: solutions at probe cells spread over the grid, per orientation.
struct ProbeSeeds {
  std::vector<Eigen::Vector3d> points_W;  // probe cell centres
  // per orientation: (probe index, joint solution) of the probes where it was solved
  std::vector<std::vector<std::pair<int, Eigen::VectorXd>>> solutions;
  /// Seeds for orientation `ori` at p_W, nearest probe first.
  std::vector<Eigen::VectorXd> seedsFor(int ori, const Eigen::Vector3d& p_W) const;
};
/// Solves every orientation at the probe cells with `restarts` restarts (deterministic).
ProbeSeeds solveProbes(const kinematics::Robot& robot, const ReachMap& grid, int restarts, int threads);

struct BuildOptions {
  int threads = 0;          // 0: all cores
  int shard_k = 0, shard_n = 1;  // this build covers cells with cell % shard_n == shard_k
  bool progress = true;     // core::Progress on stderr
  std::int64_t created_utime = 0;  // provenance time (0: now)
};

/// The empty map over the table grid of `table` (origin W (0,0,0), nz = max height / cell).
ReachMap emptyMapFor(const core::TableConfig& table);

/// Result of one (cell, orientation) entry.
struct EntryResult {
  bool reachable = false;  // IK solved and the start pose is collision-free
  bool push = false;
  bool grasp = false;
  Eigen::VectorXd q;       // the joint solution used (when reachable)
};

/// Per-thread evaluator of map entries; shares the immutable robot.
class EntrySolver {
 public:
  explicit EntrySolver(const kinematics::Robot& robot);
  /// Evaluates orientation `ori` at world point p_W. The first `first_seeds` of `seeds` and
  /// `restarts` random restarts (stream seeded by `stream_seed`) find the first IK solution; when a
  /// path check fails, up to reach.path_retries more solutions are tried from the remaining seeds,
  /// then from random starts.
  EntryResult solve(const Eigen::Vector3d& p_W, int ori, std::span<const Eigen::VectorXd> seeds,
                    int first_seeds, int restarts, std::uint64_t stream_seed);
  /// Overrides reach.path_retries (the thorough solver of verify uses more); < 0: the robot's.
  void setPathRetries(int n) { path_retries_ = n; }

 private:
  const kinematics::Robot& robot_;
  int path_retries_ = -1;
  kinematics::ChainData data_;
  std::vector<Eigen::VectorXd> tried_;  // IK solutions of the entry being solved (retries skip repeats)
};

/// Evaluates every orientation of one cell exactly as buildReachMap does: a forward pass over
/// the orientations seeded by the nearest probe solutions and the previous orientation's
/// solution, then (reach.orientation_pass) a backward pass that re-solves an entry lacking a bit
/// one of its yaw neighbours has, seeded by their postures. Depends only on the cell, the robot,
/// the probes and reach.seed (so shards merged equal a one-shot build).
std::vector<EntryResult> solveCell(EntrySolver& solver, const kinematics::Robot& robot, const ProbeSeeds& probes,
                                   const ReachMap& grid, int cell);
/// Seed of the random stream of entry (cell, ori) under base seed `seed` (splitmix64 mixing).
std::uint64_t entrySeed(std::uint64_t seed, int cell, int ori);

/// Builds the push and grasp map (or one shard of it) with `options.threads` threads.
ReachMap buildReachMap(const kinematics::Robot& robot, const core::TableConfig& table,
                       const BuildOptions& options);

/// Joins shards into one map. Throws std::invalid_argument when the grids, orientations or
/// provenance (robot, URDF and config hashes) differ, a cell is computed twice, or cells are
/// missing (the message names them).
ReachMap mergeMaps(const std::vector<ReachMap>& shards);

/// Checks a map's internal consistency (sizes, 0/1 bits). Throws std::invalid_argument naming
/// `source` and the problem.
void validateMap(const ReachMap& map, const std::string& source);

/// Pushable / graspable entries per height level iz.
struct LevelStats {
  int level = 0;
  double z_m = 0;       // height of the level's cell centres in W
  int cells = 0;        // cells of the level computed (done)
  long push = 0, grasp = 0;
  int push_cells = 0;   // cells with at least one pushable orientation
};
std::vector<LevelStats> levelStats(const ReachMap& map);
/// Pushable (graspable) cells per orientation 0..71.
std::vector<int> orientationPushCounts(const ReachMap& map);
std::vector<int> orientationGraspCounts(const ReachMap& map);

/// Re-solves `samples` random computed entries with a thorough solver (`restarts` restarts each)
/// and counts the entries whose push and grasp bits agree with the map (section V-B check).
struct VerifyResult {
  int checked = 0;
  int agree = 0;
  int map_true_thorough_false = 0;  // the map claims an entry the thorough solver rejects
  int map_false_thorough_true = 0;  // the thorough solver finds what the map missed
  double agreement = 0;
};
/// The check is a superset of the builder's search: each sampled entry's cell is first solved
/// exactly as buildReachMap does (same probes, passes and random streams, so a map built with this
/// robot config and reach.seed is reproduced), then an entry left (partly) false is searched again
/// from the thorough probe seeds (solved with `restarts` restarts), the home seeds and the builder's
/// postures of it and its yaw neighbours, with `restarts` random restarts and `path_retries`
/// further IK solutions when a path check fails.
VerifyResult verifyMap(const ReachMap& map, const kinematics::Robot& robot, int samples,
                       std::uint64_t seed, int restarts, int path_retries, int threads, bool progress);

}  // namespace pushgrasp::reachability
