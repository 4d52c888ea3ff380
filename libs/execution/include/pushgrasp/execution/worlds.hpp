#pragma once
// One call that builds a world by name with what it needs (the robot, the motion planner), for
// the CLI and the services.

#include "pushgrasp/execution/arm_motion.hpp"
#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/lcm_world.hpp"
#include "pushgrasp/messaging/bus.hpp"

#include <functional>
#include <memory>

namespace pushgrasp::execution {

/// A world and what drives it; `motions` is null for the point world.
struct WorldSetup {
  std::unique_ptr<kinematics::Robot> robot;
  std::unique_ptr<ArmMotionPlanner> motions;
  std::unique_ptr<World> world;
};

/// point: the learning scene (learner config, the executor's sensing noise); arm: the arm world
/// in this process (config/sim.yaml beside the top-level file, the robot of config/robot.yaml);
/// lcm: pushgrasp-sim on `bus` (required), `waiting` called while it waits. Throws
/// std::invalid_argument for bad config, or lcm without a bus.
WorldSetup makeWorld(WorldKind kind, const core::Config& config, const physics::LearnerConfig& learner,
                     const ExecSettings& settings, messaging::Bus* bus = nullptr, std::function<void()> waiting = {});

}  // namespace pushgrasp::execution
