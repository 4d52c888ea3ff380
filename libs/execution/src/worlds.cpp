#include "pushgrasp/execution/worlds.hpp"

#include "pushgrasp/execution/point_world.hpp"

namespace pushgrasp::execution {

WorldSetup makeWorld(WorldKind kind, const core::Config& config, const physics::LearnerConfig& learner,
                     const ExecSettings& settings, messaging::Bus* bus, std::function<void()> waiting) {
  WorldSetup w;
  if (kind == WorldKind::Point) {
    w.world = std::make_unique<PointWorld>(config.table, learner, settings.noise);
    return w;
  }
  w.robot = std::make_unique<kinematics::Robot>(kinematics::loadRobot(config.robot_file, config.table));
  // the pads as the sim builds them (config/sim.yaml)
  const physics::ArmWorldSettings sim = physics::loadArmWorldSettings(config);
  MotionSettings ms;
  ms.lift_m = w.robot->reach.lift_height_m;
  ms.open_width_m = sim.gripper.max_width_m;
  ms.pad_thickness_m = sim.gripper.pad_thickness_m;
  ms.pad_length_m = sim.gripper.pad_length_m;
  ms.pad_depth_m = sim.gripper.pad_depth_m;
  ms.pad_offset_y_m = sim.gripper.pad_offset_y_m;
  ms.push_closed = sim.gripper.pads_replace_fingers;
  // the motions are checked with the shapes the arm world builds (the pads replace the fingers)
  kinematics::Robot checked = *w.robot;
  kinematics::keepShapes(checked.collision, physics::builtShapes(checked, sim.gripper));
  w.motions = std::make_unique<ArmMotionPlanner>(std::move(checked), ms);
  if (kind == WorldKind::Arm) {
    w.world = std::make_unique<ArmDriverWorld>(std::make_unique<InProcessArmDriver>(*w.robot, config.table, sim), *w.robot);
  } else {
    if (!bus) throw std::invalid_argument("the lcm world needs an LCM bus");
    w.world = std::make_unique<ArmDriverWorld>(
        std::make_unique<LcmArmDriver>(*bus, *w.robot, LcmWorldSettings{}, std::move(waiting)), *w.robot);
  }
  return w;
}

}  // namespace pushgrasp::execution
