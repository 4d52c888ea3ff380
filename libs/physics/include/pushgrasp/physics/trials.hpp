#pragma once
// Push and grasp trials (sections III-A2, III-A3, V-A) on an engine-neutral Scene.

#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/object.hpp"
#include "pushgrasp/physics/scene.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <vector>

namespace pushgrasp::physics {

/// Independent random stream of trial `index` under `seed` (splitmix64 of both), so results do
/// not depend on the order trials run in or on the number of threads.
std::mt19937_64 trialRng(std::uint64_t seed, std::uint64_t index);
/// Uniform double in [0, 1) from 53 bits (same on every platform, unlike std distributions).
double uniform01(std::mt19937_64& rng);

/// One push: the object rests at the origin in orientation `ori`; the pusher touches `part` at
/// its centre + offset (along the part's right and up, m) and moves along `direction_O`
/// (object frame, unit, into the facet).
struct PushTrial {
  int ori = 0;
  int part = 0;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  Eigen::Vector3d direction_O = Eigen::Vector3d::Zero();
};

/// A push trial with offset uniform in the square +-offset_max (kept inside the part) and the
/// direction uniform in the cone of tilt_cone_deg about -normal.
PushTrial samplePushTrial(const core::Part& part, int ori, const PushSettings& s,
                          std::mt19937_64& rng);
/// The centred push straight into the facet.
PushTrial centredPushTrial(const core::Part& part, int ori);

enum class PushStatus {
  Ok = 0,      // came to rest on a face: outcome valid
  FellOff,     // left the table
  Unsettled,   // still moving after settle_max_s, or leaning (not on a face)
};

struct PushResult {
  PushStatus status = PushStatus::Ok;
  core::LocalOutcome outcome;       // cell 0..8 and orientation (canonical frame of the start)
  bool toppled = false;             // the up axis changed
  Eigen::Isometry3d X_WO_final = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WO_start = Eigen::Isometry3d::Identity();
  int steps = 0;
};

/// Runs one push (push_length_m along the direction, then settle) and discretizes the final
/// pose with core::toLocalOutcome relative to the start pose (grid cell = push length).
PushResult runPushTrial(Scene& scene, const core::ObjectDims& dims, const std::vector<core::Part>& parts,
                        const PushTrial& trial, const PushSettings& s, double push_length_m);

/// One grasp: thumb on `part` at centre + offset, finger on the opposite facet, gripper roll
/// 0..3 (index into core::admissibleGripperOrientations(Grasp, facet)).
struct GraspTrial {
  int ori = 0;
  int part = 0;
  int roll = 0;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
};

GraspTrial sampleGraspTrial(const core::Part& part, int ori, int roll, const GraspSettings& s,
                            std::mt19937_64& rng);

enum class GraspStatus {
  Success = 0,
  Infeasible,  // the pads would start in the table, or the object is too wide
  Dropped,     // did not come up with the gripper
  Turned,      // came up but turned beyond the tolerance
};

struct GraspResult {
  GraspStatus status = GraspStatus::Infeasible;
  double lifted_m = 0;      // rise of the object centre
  double turned_rad = 0;    // rotation of the object from its start
  int steps = 0;
  bool success() const { return status == GraspStatus::Success; }
};

/// Runs one grasp: close with the force limit, lift, hold; success when the object rose with
/// the pads and turned less than the tolerance (section III-A2).
GraspResult runGraspTrial(Scene& scene, const core::ObjectDims& dims, const std::vector<core::Part>& parts,
                          const GraspTrial& trial, const GraspSettings& s);

}  // namespace pushgrasp::physics
