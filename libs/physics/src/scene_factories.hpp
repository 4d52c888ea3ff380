#pragma once
// Backend factories (private to libs/physics).

#include "pushgrasp/physics/scene.hpp"

namespace pushgrasp::physics {

std::unique_ptr<Scene> makeBulletScene(const SceneSpec& spec, const EngineSettings& s);
std::unique_ptr<Scene> makeOdeScene(const SceneSpec& spec, const EngineSettings& s);
/// ODE messages (non-fatal LCP notes) swallowed so far, all threads.
long odeMessageCount();

}  // namespace pushgrasp::physics
