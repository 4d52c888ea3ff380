#pragma once
// One engine-neutral scene for the learning trials (section V-A): a table (a box, top at z = 0),
// the object box, a pusher sphere and two finger pads (thumb and opposing finger, boxes).
// Backends: Bullet (bullet/) and ODE (ode/). Frames: W is the table frame, z up.
//
// The helper bodies (pusher, thumb, finger) have no gravity, never rotate and collide only with
// the object; trial code drives them each step with a velocity or a force. A scene is reused
// across trials: reset() puts it back to a state that does not depend on earlier trials, so a
// trial's result depends only on its own inputs (bit for bit).

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <string_view>

namespace pushgrasp::physics {

enum class Engine { Bullet = 0, Ode = 1 };
/// "bullet" / "ode".
std::string engineName(Engine e);
/// Parses "bullet" / "ode"; throws std::invalid_argument naming the value.
Engine engineFromName(std::string_view name);

enum class Body { Object = 0, Pusher = 1, Thumb = 2, Finger = 3 };

/// What a scene holds; masses in kg, lengths in m.
struct SceneSpec {
  core::ObjectDims dims;
  double mass_kg = 0.1;
  double friction = 0.5;            // object-table
  double pusher_radius_m = 0.005;
  double pusher_mass_kg = 1.0;
  double pusher_friction = 0.3;     // pusher-object
  Eigen::Vector3d thumb_half_extents_m{0.005, 0.0075, 0.0075};   // in the pad's own frame
  Eigen::Vector3d finger_half_extents_m{0.005, 0.01, 0.005};
  double pad_mass_kg = 0.2;
  double pad_friction = 0.8;        // pad-object
};

/// The scene of a class' trials from the object spec and learner config.
SceneSpec makeSceneSpec(const core::ObjectSpec& object, const LearnerConfig& cfg);

struct BodyState {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s of the body origin (centre)
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  // rad/s
};

class Scene {
 public:
  virtual ~Scene() = default;
  virtual Engine engine() const = 0;
  /// Object at X_WO at rest, helper bodies out of the world, contacts forgotten.
  virtual void reset(const Eigen::Isometry3d& X_WO) = 0;
  /// Puts a helper body (not Object) into the world at X_WB, at rest.
  virtual void enable(Body b, const Eigen::Isometry3d& X_WB) = 0;
  /// Takes a helper body out of the world.
  virtual void disable(Body b) = 0;
  virtual BodyState state(Body b) const = 0;
  /// Linear velocity of a helper body at the start of the next step (a velocity drive).
  virtual void setVelocity(Body b, const Eigen::Vector3d& v_W) = 0;
  /// A force at the body's centre during the next step only, N.
  virtual void addForce(Body b, const Eigen::Vector3d& f_W) = 0;
  /// One fixed step of timestep() seconds.
  virtual void step() = 0;
  virtual double timestep() const = 0;
};

/// A scene of engine `e`. Throws std::invalid_argument for bad dimensions or masses.
std::unique_ptr<Scene> makeScene(Engine e, const SceneSpec& spec, const EngineSettings& s);

}  // namespace pushgrasp::physics
