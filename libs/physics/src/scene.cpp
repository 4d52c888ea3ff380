#include "pushgrasp/physics/scene.hpp"

#include "scene_factories.hpp"

#include <cmath>
#include <stdexcept>

namespace pushgrasp::physics {

std::string engineName(Engine e) { return e == Engine::Bullet ? "bullet" : "ode"; }

Engine engineFromName(std::string_view name) {
  if (name == "bullet") return Engine::Bullet;
  if (name == "ode") return Engine::Ode;
  throw std::invalid_argument("engine: expected bullet or ode, got '" + std::string(name) + "'");
}

SceneSpec makeSceneSpec(const core::ObjectSpec& object, const LearnerConfig& cfg) {
  SceneSpec s;
  s.dims = object.dims;
  s.mass_kg = object.mass_kg;
  s.friction = object.friction;
  s.pusher_radius_m = cfg.push.pusher_radius_m;
  s.pusher_mass_kg = cfg.push.pusher_mass_ratio * object.mass_kg;
  s.pusher_friction = cfg.push.pusher_friction;
  const auto& g = cfg.grasp;
  // pad frames: x along the closing axis (the gripper X), y along the gripper Y (tip is -y)
  s.thumb_half_extents_m = Eigen::Vector3d(g.pad_thickness_m, g.thumb_pad_m, g.thumb_pad_m) / 2;
  s.finger_half_extents_m = Eigen::Vector3d(g.pad_thickness_m, g.finger_pad_length_m, g.finger_pad_width_m) / 2;
  s.pad_mass_kg = g.pad_mass_kg;
  s.pad_friction = g.pad_friction;
  return s;
}

std::unique_ptr<Scene> makeScene(Engine e, const SceneSpec& spec, const EngineSettings& s) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(spec.dims.x) || !positive(spec.dims.y) || !positive(spec.dims.z))
    throw std::invalid_argument("physics scene: object dimensions must be positive");
  if (!positive(spec.mass_kg) || !positive(spec.pusher_mass_kg) || !positive(spec.pad_mass_kg))
    throw std::invalid_argument("physics scene: masses must be positive");
  if (!positive(s.timestep_s)) throw std::invalid_argument("physics scene: timestep must be positive");
  return e == Engine::Bullet ? makeBulletScene(spec, s) : makeOdeScene(spec, s);
}

}  // namespace pushgrasp::physics
