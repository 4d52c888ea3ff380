#pragma once
// `pushgrasp-reach robot`: the robot as the maps see it (chain, collision shapes per link with
// their source, the self-collision pairs, the tool frame).

#include "pushgrasp/kinematics/robot.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace pushgrasp::reach_app {

/// The description as JSON: {name, urdf, srdf, base_link, tip_link, joints[], links[] (each with
/// shapes[] and capsules[]), self_collision {enabled, samples, pairs[]}, tool {xyz, rpy_deg, in}}.
nlohmann::json robotJson(const kinematics::Robot& robot);
/// The same as readable text.
std::string robotText(const kinematics::Robot& robot);

}  // namespace pushgrasp::reach_app
