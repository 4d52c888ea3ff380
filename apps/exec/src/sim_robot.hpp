#pragma once
// The physics-simulated robot the executor acts with: the object on a table of the configured
// size in a Bullet or ODE scene (libs/physics), a pusher sphere for pushes and two finger pads
// for grasps, and a camera-like observation with Gaussian noise.
//
// Frames: W the table frame (corner, z up, top at z = 0). The physics scene S is centred on the
// table: p_S = p_W - (table centre).

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/physics/scene.hpp"
#include "pushgrasp/physics/settings.hpp"
#include "pushgrasp/planning/plan.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <random>

namespace pushgrasp::exec {

struct SensingNoise {
  double position_m = 0.002;  // std. dev. of the observed centre, each of x and y
  double yaw_rad = 0.035;     // std. dev. of the observed yaw (about 2 deg)
};

/// What the robot sees after an action.
struct Observation {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();       // noisy centre
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();   // noisy orientation
  core::ObjectPose pose;  // discretized: (x, y) and the nearest of the 72 orientations
  bool on_table = true;   // false once the object fell off
};

class SimRobot {
 public:
  SimRobot(physics::Engine engine, const core::TableConfig& table, const core::ObjectSpec& object,
           const physics::LearnerConfig& learner, SensingNoise noise, std::uint64_t seed);

  /// Puts the object at rest at `pose` (its centre at the resting height).
  void place(const core::ObjectPose& pose);
  /// A noisy observation of the object as it is now.
  Observation observe();
  /// The true pose in W (for benchmarks that judge the end state without noise).
  Eigen::Isometry3d truePose() const;

  /// Pushes part `part` as a real robot would: the contact point and push direction are taken
  /// from the observed pose (the part centre and the inward facet normal), the pusher travels
  /// push_length, then the object settles. Returns the pusher's start and end in W.
  struct PushMotion {
    Eigen::Vector3d start_W, end_W, direction_W;
  };
  PushMotion push(const Observation& seen, int part, double push_length_m);

  /// Grasps part `part` with roll `roll`, lifts, and when the object came up with the pads carries
  /// it to `place_pose` (kinematically: the pads cannot turn in the scene) and sets it down.
  /// Returns whether the lift succeeded (section III-A2's test).
  bool graspAndPlace(const Observation& seen, int part, int roll, const core::ObjectPose& place_pose);

 private:
  void settle();
  Eigen::Vector3d toScene(const Eigen::Vector3d& p_W) const { return p_W - centre_; }
  Eigen::Vector3d toWorld(const Eigen::Vector3d& p_S) const { return p_S + centre_; }
  double gauss();

  core::TableConfig table_;
  core::ObjectSpec object_;
  physics::LearnerConfig learner_;
  SensingNoise noise_;
  std::mt19937_64 rng_;
  Eigen::Vector3d centre_;
  std::unique_ptr<physics::Scene> scene_;
};

}  // namespace pushgrasp::exec
