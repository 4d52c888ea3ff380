#include "pushgrasp/execution/world_model.hpp"
#include "pushgrasp/execution/point_world.hpp"

#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/physics/trials.hpp"

#include "pushgrasp/execution/motion.hpp"

#include <chrono>
#include <cmath>

#include <stdexcept>
#include <string>

namespace pushgrasp::execution {
namespace {

// canonical orientation c is orientation 12 c (yaw 0), as the learner's rows
constexpr int kOrisPerCanonical = 12;

PointWorld& pointWorldFor(World& world) {
  if (world.needsArmMotions())
    throw std::invalid_argument("the " + world.name() +
                                " world needs arm motions: a model learned in it is not supported yet (use the point world)");
  auto* point = dynamic_cast<PointWorld*>(&world);
  if (!point)
    throw std::invalid_argument("world model: only the point world can place the object for it (the " + world.name() +
                                " world cannot)");
  return *point;
}

}  // namespace

long worldModelGraspCount(const core::ObjectSpec& object, const core::TableConfig& table, int trials_per_row) {
  const learning::GraspModel shape(object.dims, table.D_m, 1, 1);
  return static_cast<long>(learning::kCanonical) * shape.parts() * 4 * trials_per_row;
}

learning::GraspModel learnGraspModelInWorld(World& world, const core::ObjectSpec& object, const core::TableConfig& table,
                                            physics::Engine engine, int trials_per_row, double prior_a, double prior_b,
                                            std::uint64_t seed, const std::function<void()>& progress) {
  PointWorld& point = pointWorldFor(world);
  if (trials_per_row < 1) throw std::invalid_argument("world model: trials per row must be at least 1");
  learning::GraspModel model(object.dims, table.D_m, prior_a, prior_b);
  model.provenance.engine = physics::engineName(engine);
  std::int64_t trial = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int part = 0; part < model.parts(); ++part)
      for (int roll = 0; roll < 4; ++roll)
        for (int k = 0; k < trials_per_row; ++k, ++trial) {
          TaskSpec t;
          t.task_id = trial + 1;
          t.seed = seed + 6151u * static_cast<std::uint64_t>(trial);
          t.object = object;
          t.start = core::ObjectPose{0.5 * table.size_x_m, 0.5 * table.size_y_m, kOrisPerCanonical * c};
          t.goal = t.start;
          t.engine = engine;
          std::string why;
          Observation before;
          if (point.reset(t, why) != WorldStatus::Done || point.observe(before, why) != WorldStatus::Done)
            throw std::runtime_error("world model: the point world did not answer: " + why);
          GraspCommand cmd;
          cmd.part = part;
          cmd.roll = roll;
          cmd.place = t.start;
          const ActionReport done = point.graspAndPlace(before, cmd);
          if (done.status != WorldStatus::Done)
            throw std::runtime_error("world model: the point world did not answer: " + done.reason);
          if (progress) progress();
          // as the executor reports it: the observed orientation before the grasp names the row
          model.add(before.pose.ori, part, roll, done.grasped);
        }
  return model;
}

long worldModelPushCount(const core::ObjectSpec& object, const core::TableConfig& table, int trials_per_row) {
  const learning::PushModel shape(object.dims, table.D_m, 0.0);
  long n = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < shape.parts(); ++p)
      if (shape.pushable(kOrisPerCanonical * c, p)) n += trials_per_row;
  return n;
}

learning::PushModel learnPushModelInWorld(World& world, const core::ObjectSpec& object, const core::TableConfig& table,
                                          const ExecSettings& settings, physics::Engine engine, int trials_per_row,
                                          double start_yaw_spread_rad, double prior_alpha, std::uint64_t seed,
                                          const std::function<void()>& progress, WorldModelStats* stats,
                                          MotionPlanner* motions) {
  // both worlds place a turned start; a world with an arm is driven through the executor's own
  // push motions (makePushCommand)
  auto* point = dynamic_cast<PointWorld*>(&world);
  if (world.needsArmMotions() && !motions)
    throw std::invalid_argument("world model: the " + world.name() + " world needs arm motions: give a motion planner");
  if (!point && !world.needsArmMotions())
    throw std::invalid_argument("world model: only the point world or a world with an arm can be learned in (the " +
                                world.name() + " world cannot)");
  if (trials_per_row < 1) throw std::invalid_argument("world model: trials per row must be at least 1");
  if (!(start_yaw_spread_rad >= 0 && start_yaw_spread_rad <= M_PI / 12 + 1e-12))
    throw std::invalid_argument("world model: the start yaw spread must be 0..15 deg, got " +
                                std::to_string(start_yaw_spread_rad * 180 / M_PI) + " deg");
  learning::PushModel model(object.dims, table.D_m, prior_alpha);
  // a model of a world with an arm names it ("bullet+arm"); the point world's, its engine only
  model.provenance.engine = physics::engineName(engine);
  if (world.needsArmMotions()) model.provenance.engine.append("+").append(world.name());
  model.provenance.seed = seed;
  WorldModelStats st;
  const auto wall = std::chrono::steady_clock::now();
  std::int64_t trial = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int part = 0; part < model.parts(); ++part) {
      const int ori = kOrisPerCanonical * c;
      if (!model.pushable(ori, part)) continue;
      for (int k = 0; k < trials_per_row; ++k, ++trial) {
        TaskSpec t;
        t.task_id = trial + 1;
        t.seed = seed + 7919u * static_cast<std::uint64_t>(trial);
        t.object = object;
        t.start = core::ObjectPose{0.5 * table.size_x_m, 0.5 * table.size_y_m, ori};
        t.goal = t.start;
        t.engine = engine;
        std::string why;
        Observation before, after;
        std::mt19937_64 rng = physics::trialRng(t.seed, 0x7a3);
        const double yaw = start_yaw_spread_rad * (2 * physics::uniform01(rng) - 1);
        const WorldStatus placed = world.resetTurned(t, yaw, why);
        if (placed != WorldStatus::Done || world.observe(before, why) != WorldStatus::Done)
          throw std::runtime_error("world model: the " + world.name() + " world did not answer: " + why);
        if (motions) motions->reset(t.seed);
        ++st.pushes;
        PushCommand cmd;
        // as the executor pushes: the first table III row of the part's facet whose arm motions are feasible
        if (!makePushCommand(object, before, part, 0, settings.push_length_m, world, motions, cmd).empty()) {
          ++st.refused;
          if (progress) progress();
          continue;
        }
        const ActionReport done = world.push(before, cmd);
        if (done.status != WorldStatus::Done) {
          // an arm world's driver refused a trajectory: nothing learned from it
          if (!world.needsArmMotions()) throw std::runtime_error("world model: the " + world.name() + " world did not answer: " + done.reason);
          ++st.world_refused;
          if (progress) progress();
          continue;
        }
        if (world.observe(after, why) != WorldStatus::Done)
          throw std::runtime_error("world model: the " + world.name() + " world did not answer: " + why);
        st.sim_time_s += done.sim_time_s;
        if (progress) progress();
        if (!after.on_table) {
          ++st.fell_off;
          continue;
        }
        const core::LocalOutcome lo = core::toLocalOutcome(before.pose, after.pose, settings.push_length_m);
        model.add(before.pose.ori, part, lo.cell, lo.ori);
        ++st.counted;
      }
    }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  if (stats) *stats = st;
  return model;
}

}  // namespace pushgrasp::execution
