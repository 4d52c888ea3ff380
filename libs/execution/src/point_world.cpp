#include "pushgrasp/execution/point_world.hpp"

#include "pushgrasp/core/util.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/physics/trials.hpp"

#include <chrono>
#include <cmath>

namespace pushgrasp::execution {
namespace {

physics::EngineSettings tableSized(physics::EngineSettings s, const core::TableConfig& table) {
  // the simulated table top is the real one (square: the larger side), so objects can fall off
  s.table_half_extent_m = 0.5 * std::max(table.size_x_m, table.size_y_m);
  s.table_thickness_m = table.thickness_m;
  return s;
}

}  // namespace

PointWorld::PointWorld(const core::TableConfig& table, const physics::LearnerConfig& learner, SensingNoise noise)
    : table_(table), learner_(learner), noise_(noise), centre_(0.5 * table.size_x_m, 0.5 * table.size_y_m, 0.0) {
  learner_.engine_settings = tableSized(learner.engine_settings, table);
}

std::string PointWorld::engine() const { return scene_ ? physics::engineName(scene_->engine()) : std::string(); }

WorldStatus PointWorld::reset(const TaskSpec& task, std::string& why) { return resetTurned(task, 0.0, why); }

WorldStatus PointWorld::resetTurned(const TaskSpec& task, double yaw_offset_rad, std::string& /*why*/) {
  object_ = task.object;
  rng_ = physics::trialRng(task.seed, 0x5e5e);
  scene_ = physics::makeScene(task.engine, physics::makeSceneSpec(object_, learner_), learner_.engine_settings);
  place(task.start, yaw_offset_rad);
  return WorldStatus::Done;
}

double PointWorld::gauss() {
  // Box-Muller on the project's bit-reproducible uniform
  const double u1 = std::max(physics::uniform01(rng_), 1e-300);
  const double u2 = physics::uniform01(rng_);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void PointWorld::place(const core::ObjectPose& pose, double yaw_offset_rad) {
  Eigen::Isometry3d X_WO = core::objectInWorld(pose, object_.dims);
  if (yaw_offset_rad != 0) X_WO.linear() = Eigen::AngleAxisd(yaw_offset_rad, Eigen::Vector3d::UnitZ()) * X_WO.linear();
  X_WO.translation() = toScene(X_WO.translation()) + Eigen::Vector3d(0, 0, 1e-4);
  scene_->reset(X_WO);
  settle();
}

Eigen::Isometry3d PointWorld::truePose() const {
  Eigen::Isometry3d X = scene_->state(physics::Body::Object).X_WB;
  X.translation() = toWorld(X.translation());
  return X;
}

WorldStatus PointWorld::observe(Observation& o, std::string& /*why*/) {
  const Eigen::Isometry3d X = truePose();
  o = Observation{};
  o.position_W = X.translation() + Eigen::Vector3d(noise_.position_m * gauss(), noise_.position_m * gauss(), 0);
  const double dyaw = noise_.yaw_rad * gauss();
  o.q_WO = Eigen::Quaterniond(Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()) * X.rotation());
  o.q_WO.normalize();
  o.pose = {o.position_W.x(), o.position_W.y(), core::nearestOrientation(o.q_WO.toRotationMatrix())};
  // off the table: the centre left the table top's area or dropped below it
  o.on_table = X.translation().z() > -0.005 && X.translation().x() >= 0 && X.translation().y() >= 0 &&
               X.translation().x() <= table_.size_x_m && X.translation().y() <= table_.size_y_m;
  return WorldStatus::Done;
}

void PointWorld::settle() {
  const physics::PushSettings& s = learner_.push;
  const int max_steps = static_cast<int>(s.settle_max_s / scene_->timestep());
  int quiet = 0;
  for (int i = 0; i < max_steps && quiet < s.settle_steps; ++i) {
    scene_->step();
    const physics::BodyState b = scene_->state(physics::Body::Object);
    quiet = (b.v_W.norm() < s.settle_linear_m_s && b.w_W.norm() < s.settle_angular_rad_s) ? quiet + 1 : 0;
  }
}

ActionReport PointWorld::push(const Observation& /*seen*/, const PushCommand& cmd) {
  const auto wall = std::chrono::steady_clock::now();
  const double cpu = core::threadCpuSeconds();
  const Eigen::Vector3d& dir = cmd.direction_W;
  const double push_length_m = cmd.length_m;
  const physics::PushSettings& s = learner_.push;
  const double r = s.pusher_radius_m;
  ActionReport m;
  m.tool_start_W = cmd.contact_W - dir * (r + s.contact_gap_m);
  m.tool_start_W.z() = std::max(m.tool_start_W.z(), r + 1e-3);  // the sphere stays above the table top
  m.tool_end_W = m.tool_start_W + dir * (push_length_m + s.contact_gap_m);

  Eigen::Isometry3d X_SP = Eigen::Isometry3d::Identity();
  X_SP.translation() = toScene(m.tool_start_W);
  scene_->enable(physics::Body::Pusher, X_SP);
  const int steps = static_cast<int>(std::ceil((push_length_m + s.contact_gap_m) / (s.speed_m_s * scene_->timestep())));
  for (int i = 0; i < steps; ++i) {
    scene_->setVelocity(physics::Body::Pusher, dir * s.speed_m_s);
    scene_->step();
  }
  scene_->disable(physics::Body::Pusher);
  settle();
  m.sim_time_s = steps * scene_->timestep();
  m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  m.cpu_time_s = core::threadCpuSeconds() - cpu;
  return m;
}

ActionReport PointWorld::graspAndPlace(const Observation& seen, const GraspCommand& cmd) {
  const auto wall = std::chrono::steady_clock::now();
  const double cpu = core::threadCpuSeconds();
  const int part = cmd.part, roll = cmd.roll;
  const core::ObjectPose& place_pose = cmd.place;
  ActionReport rep;
  // the grasp itself runs in a second scene of the same engine with the object as it rests now
  // (its yaw does not change a grasp); the thumb lands where the observation put the part, so
  // sensing error becomes a thumb offset on the facet
  const std::vector<core::Part> parts = core::objectParts(object_.dims);
  const core::Part& p = parts.at(static_cast<std::size_t>(part));
  const Eigen::Isometry3d X_true = truePose();
  const Eigen::Vector3d seen_part = seen.position_W + seen.q_WO.toRotationMatrix() * p.center;
  const Eigen::Vector3d err_O = X_true.rotation().transpose() * (seen_part - X_true * p.center);
  physics::GraspTrial trial;
  trial.ori = seen.pose.ori;
  trial.part = part;
  trial.roll = roll;
  trial.offset_m = Eigen::Vector2d(err_O.dot(p.right), err_O.dot(p.up));
  auto grasp_scene = physics::makeScene(scene_->engine(), physics::makeSceneSpec(object_, learner_),
                                        learner_.engine_settings);
  const physics::GraspResult g =
      physics::runGraspTrial(*grasp_scene, object_.dims, parts, trial, learner_.grasp);
  rep.grasped = g.success();
  if (!rep.grasped) {
    // a failed lift leaves the object where it was, disturbed by the fingers at most
    settle();
  } else {
    place(place_pose);
  }
  rep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  rep.cpu_time_s = core::threadCpuSeconds() - cpu;
  return rep;
}

}  // namespace pushgrasp::execution
