#pragma once
// pushgrasp-sim serve: the arm world (libs/physics) behind the robot-driver protocol on LCM.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/arm_world.hpp"

#include <cstdint>
#include <string>

namespace pushgrasp::sim {

struct ServeOptions {
  std::string lcm_url;
  double rate = 0;             // real-time factor; 0: as fast as possible (--rate max)
  std::uint64_t seed = 1;      // camera noise stream until the first reset names its own
  core::ObjectClass object = core::ObjectClass::SSL;  // the object until the first reset
  physics::Engine engine = physics::Engine::Bullet;
  double idle_republish_s = 0.1;  // wall seconds between repeats of the last state when idle (max mode)
};

/// Parses --rate: "max" (0) or a positive real-time factor. Throws std::invalid_argument.
double parseRate(const std::string& s);

/// Serves until SIGINT/SIGTERM. Subscribes PUSHGRASP_ARM_COMMAND, PUSHGRASP_GRIPPER_COMMAND and
/// PUSHGRASP_SIM_CONTROL; publishes PUSHGRASP_ARM_STATE and PUSHGRASP_GRIPPER_STATE at
/// settings.state_rate_hz of simulated time (and at once after every command), PUSHGRASP_OBJECT_STATE
/// at each camera frame, and a heartbeat. With rate 0 the clock advances only while something
/// moves (the arm tracks, the gripper moves, the object is not at rest), so the same commands
/// give the same run; with a rate r it follows r x the wall clock. Returns 0.
int serve(const core::Config& config, const kinematics::Robot& robot, const physics::ArmWorldSettings& settings,
          const ServeOptions& options);

}  // namespace pushgrasp::sim
