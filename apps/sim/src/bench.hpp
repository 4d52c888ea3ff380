#pragma once
// pushgrasp-sim bench: the arm world's real-time factor on one core.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/arm_world.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace pushgrasp::sim {

struct BenchOptions {
  double seconds = 20;        // simulated seconds per scenario
  std::uint64_t seed = 1;
  core::ObjectClass object = core::ObjectClass::SSL;
  physics::Engine engine = physics::Engine::Bullet;
};

/// Runs each scenario (hold: the arm holds its posture, the object rests; track: random joint
/// trajectories through the joint space; gripper: the pads close and open) for `seconds` of
/// simulated time on this thread and returns {"results": [{scenario, sim_s, cpu_s, wall_s,
/// real_time_factor, steps_per_s, ...}], robot, engine, timestep_s, dof}.
nlohmann::json runBench(const core::Config& config, const kinematics::Robot& robot,
                        const physics::ArmWorldSettings& settings, const BenchOptions& options);
/// The table of runBench's results.
std::string benchTable(const nlohmann::json& results);

}  // namespace pushgrasp::sim
