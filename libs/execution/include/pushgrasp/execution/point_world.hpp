#pragma once
// The `point` world: the learning scene the models come from. The object on a table of the
// configured size in a Bullet or ODE scene (libs/physics), a free pusher sphere for pushes, two
// floating finger pads for grasps (the carry is kinematic), and a camera-like observation with
// Gaussian noise.
//
// Frames: W the table frame (corner, z up, top at z = 0). The physics scene S is centred on the
// table: p_S = p_W - (table centre).

#include "pushgrasp/execution/world.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <memory>
#include <random>

namespace pushgrasp::execution {

class PointWorld : public World {
 public:
  /// The engine comes from each task (TaskSpec::engine); the scene is rebuilt at every reset.
  PointWorld(const core::TableConfig& table, const physics::LearnerConfig& learner, SensingNoise noise);

  std::string name() const override { return "point"; }
  std::string engine() const override;
  WorldStatus reset(const TaskSpec& task, std::string& why) override;
  /// reset, with the start turned about the vertical by `yaw_offset_rad` from its orientation's
  /// yaw: a start inside the orientation's 30 deg bin, as the executor meets the object after a
  /// push (execution::learnPushModelInWorld).
  WorldStatus resetTurned(const TaskSpec& task, double yaw_offset_rad, std::string& why) override;
  WorldStatus observe(Observation& seen, std::string& why) override;
  Eigen::Isometry3d truePose() const override;
  /// The pusher sphere starts its radius and the contact gap behind the contact point (above
  /// the table top), travels the push length and the gap, then the object settles.
  ActionReport push(const Observation& seen, const PushCommand& cmd) override;
  /// Grasps part `part` with roll `roll` (in a second scene of the same engine with the object as
  /// it rests now: its yaw does not change a grasp; the thumb lands where the observation put the
  /// part, so sensing error becomes a thumb offset on the facet), lifts, and when the object came
  /// up carries it to the place pose kinematically and sets it down (section III-A2's test).
  ActionReport graspAndPlace(const Observation& seen, const GraspCommand& cmd) override;

 private:
  void place(const core::ObjectPose& pose, double yaw_offset_rad = 0);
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

}  // namespace pushgrasp::execution
