#include "serve.hpp"

#include "pushgrasp/messaging/arm_convert.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace pushgrasp::sim {

double parseRate(const std::string& s) {
  if (s == "max") return 0;
  std::size_t used = 0;
  double r = 0;
  try {
    r = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !std::isfinite(r) || r <= 0 || r > 1000)
    throw std::invalid_argument("--rate: expected max or a real-time factor in (0, 1000], got '" + s + "'");
  return r;
}

int serve(const core::Config& config, const kinematics::Robot& robot, const physics::ArmWorldSettings& settings,
          const ServeOptions& options) {
  using Clock = std::chrono::steady_clock;
  physics::ArmWorld world(robot, config.table, config.object(options.object), settings, options.seed, options.engine);
  const std::vector<std::string> joints = robot.chain.jointNames();
  messaging::logToStderr("pushgrasp-sim");
  messaging::Bus bus(options.lcm_url);
  messaging::Heartbeat heartbeat(bus, "pushgrasp-sim");
  messaging::installStopHandlers();

  std::int64_t reset_id = 0, task_id = 0, last_frame = -1, refused = 0;
  const double period = 1.0 / settings.state_rate_hz;
  double next_state_s = 0;
  Clock::time_point last_publish = Clock::now();
  // real-time pacing: simulated time `anchor_sim` was reached at wall time `anchor_wall`
  Clock::time_point anchor_wall = Clock::now();
  double anchor_sim = 0;

  auto publishStates = [&] {
    bus.publish(messaging::kChannelArmState, messaging::toMsg(world.armState(), robot.name, joints, reset_id));
    bus.publish(messaging::kChannelGripperState, messaging::toMsg(world.gripperState(), reset_id));
    last_publish = Clock::now();
  };
  auto publishFrame = [&] {
    const physics::ObjectObservation o = world.observation();
    bus.publish(messaging::kChannelObjectState, messaging::toMsg(o, task_id));
    last_frame = o.frame;
  };
  auto afterStep = [&] {
    if (world.time_s() + 1e-9 >= next_state_s) {
      publishStates();
      while (next_state_s <= world.time_s() + 1e-9) next_state_s += period;
    }
    if (world.observation().frame != last_frame) publishFrame();
  };

  bus.subscribe<pushgrasp::arm_command_t>(messaging::kChannelArmCommand, [&](const pushgrasp::arm_command_t& m) {
    const physics::ArmCommand cmd = messaging::fromMsg(m);
    const physics::CommandResult r = world.commandTrajectory(cmd);
    if (r.accepted())
      spdlog::info("arm command {} ({}, {} waypoints, {:.2f} s) accepted at t = {:.3f} s", cmd.id, cmd.motion,
                   cmd.time_s.size(), cmd.time_s.back(), world.time_s());
    else {
      ++refused;
      spdlog::warn("arm command {} refused ({}): {}", cmd.id, physics::armRefusalName(r.refusal), r.reason);
    }
    publishStates();
  });
  bus.subscribe<pushgrasp::gripper_command_t>(messaging::kChannelGripperCommand, [&](const pushgrasp::gripper_command_t& m) {
    const physics::GripperCommand cmd = messaging::fromMsg(m);
    const physics::CommandResult r = world.commandGripper(cmd);
    if (!r.accepted()) {
      ++refused;
      spdlog::warn("gripper command {} refused: {}", cmd.id, r.reason);
    }
    publishStates();
  });
  bus.subscribe<pushgrasp::sim_control_t>(messaging::kChannelSimControl, [&](const pushgrasp::sim_control_t& m) {
    const physics::WorldReset r = messaging::fromMsg(m);
    if (!r.joint_names.empty() && r.joint_names != joints)
      throw std::invalid_argument("sim_control_t.joint_names: not the chain's joints in chain order");
    world.reset(r.object, r.pose, r.q, r.seed);
    reset_id = r.id;
    task_id = r.task_id;
    next_state_s = 0;
    anchor_wall = Clock::now();
    anchor_sim = 0;
    spdlog::info("reset {} (task {}): {} at ({:.3f}, {:.3f}, {}), seed {}", r.id, r.task_id, core::className(r.object.cls),
                 r.pose.x, r.pose.y, r.pose.ori, r.seed);
    publishStates();
    publishFrame();
  });

  spdlog::info("pushgrasp-sim serving {} ({} joints) on {}, rate {}", robot.name, world.dof(), bus.url(),
               options.rate > 0 ? std::to_string(options.rate) : std::string("max"));
  publishStates();
  publishFrame();
  while (!messaging::stopRequested()) {
    const bool busy = world.busy();
    heartbeat.tick(busy ? "busy" : "idle");
    if (options.rate <= 0) {
      if (busy) {
        // a few milliseconds of simulated time, then whatever arrived
        for (int i = 0; i < 5 && world.busy(); ++i) {
          world.step();
          afterStep();
        }
        if (!world.busy()) publishStates();  // the end of a motion at once
        while (bus.raw().handleTimeout(0) > 0) {
        }
      } else {
        bus.handle(20);
        if (Clock::now() - last_publish > std::chrono::duration<double>(options.idle_republish_s)) {
          publishStates();
          publishFrame();
        }
      }
    } else {
      // follow rate x the wall clock
      const double wall = std::chrono::duration<double>(Clock::now() - anchor_wall).count();
      const double target = anchor_sim + options.rate * wall;
      int n = 0;
      while (world.time_s() + world.timestep() <= target && n < 1000) {
        world.step();
        afterStep();
        ++n;
      }
      if (n == 1000) {  // behind: do not try to catch up for ever
        anchor_wall = Clock::now();
        anchor_sim = world.time_s();
      }
      const double ahead_s = (world.time_s() + world.timestep() - target) / options.rate;
      bus.handle(std::max(0, std::min(5, static_cast<int>(ahead_s * 1000))));
    }
  }
  spdlog::info("stopping: {} messages handled, {} rejected, {} commands refused", bus.handled(), bus.rejected(), refused);
  heartbeat.tick("stopping", true);
  return 0;
}

}  // namespace pushgrasp::sim
