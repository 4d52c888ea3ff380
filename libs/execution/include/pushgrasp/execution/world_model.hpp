#pragma once
// A push model learned in a world the way the executor acts there: the yardstick of learning from
// experience (`pushgrasp-exec bench-learning`). The learner's own trials (libs/physics) push with
// a random contact offset and a tilted direction at a box it knows exactly; the executor pushes at
// the facet centre of the box it sees (sensing noise), straight into the facet, and reports the
// outcome between two noisy observations. The outcomes an executor folds into its model are of
// the second kind, so the model they converge to is the one learned here, not the learner's.

#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/learning/models.hpp"

#include <cstdint>
#include <functional>

namespace pushgrasp::execution {

struct WorldModelStats {
  long pushes = 0;         // pushes tried (one per trial)
  long counted = 0;        // outcomes added to the model
  long fell_off = 0;       // the object left the table (not counted)
  long refused = 0;        // a world with an arm: no table III row of the part had feasible arm motions (not made)
  long world_refused = 0;  // a world with an arm: its driver refused a trajectory (not counted)
  double sim_time_s = 0;   // simulated time of the pushes made
  double seconds = 0;      // wall-clock time of the whole run
};

class MotionPlanner;

/// Pushes of every pushable row (canonical orientation, part): `trials_per_row` times with the
/// object placed at the table's centre in the row's orientation, each with its own sensing noise
/// (task seeds derived from `seed`), the contact, direction and (in a world with an arm) the arm's
/// motions as the executor makes them (makePushCommand on the observation: the first table III
/// row of the facet with feasible motions; a push with none is not made and counted `refused`),
/// the outcome as the executor reports it (core::toLocalOutcome of the observed poses before and
/// after). Each start is turned about the vertical by a uniform offset within
/// +-`start_yaw_spread_rad` (World::resetTurned; half a 30 deg yaw step: anywhere in the
/// orientation's bin, where the executor meets the object after a push; 0: exactly at the bin's
/// yaw, where only a task's first push starts); a world with an arm (`motions` required: the
/// arm's motion planner) resets the arm at home. Throws std::invalid_argument for a world that
/// is neither, a spread outside 0..pi/12, or no trials; std::runtime_error when the world does
/// not answer (or cannot place a turned start: the lcm world).
/// The model's prior is `prior_alpha`. `progress` gets one call a trial.
learning::PushModel learnPushModelInWorld(World& world, const core::ObjectSpec& object, const core::TableConfig& table,
                                          const ExecSettings& settings, physics::Engine engine, int trials_per_row,
                                          double start_yaw_spread_rad, double prior_alpha, std::uint64_t seed,
                                          const std::function<void()>& progress = {},
                                          WorldModelStats* stats = nullptr, MotionPlanner* motions = nullptr);

/// Pushes learnPushModelInWorld makes for this object and trial count.
long worldModelPushCount(const core::ObjectSpec& object, const core::TableConfig& table, int trials_per_row);

/// The grasp rows' yardstick: every (canonical orientation, part, roll) grasped `trials_per_row`
/// times as the executor grasps in that world (the object at the table's centre, the thumb where
/// the noisy observation puts the part, placed back where it was), success as the world reports
/// it. Beta(prior_a, prior_b) prior. The same refusals as learnPushModelInWorld; `progress` gets
/// one call a grasp.
learning::GraspModel learnGraspModelInWorld(World& world, const core::ObjectSpec& object, const core::TableConfig& table,
                                            physics::Engine engine, int trials_per_row, double prior_a, double prior_b,
                                            std::uint64_t seed, const std::function<void()>& progress = {});

/// Grasps learnGraspModelInWorld makes for this object and trial count.
long worldModelGraspCount(const core::ObjectSpec& object, const core::TableConfig& table, int trials_per_row);

}  // namespace pushgrasp::execution
