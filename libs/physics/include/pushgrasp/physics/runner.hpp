#pragma once
// The trial runner: fills a push model (section III-A3) or a grasp model (III-A2) of one object
// class from simulated trials, with threads and shards. Trial i of the run is seeded from
// (seed, i) alone, so the counts do not depend on --threads, and shards K/N (trial i belongs to
// shard i mod N) merge to exactly the one-machine result.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/physics/scene.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <cstdint>
#include <functional>

namespace pushgrasp::physics {

struct RunOptions {
  std::uint64_t seed = 1;
  int threads = 1;
  core::Shard shard;
  int trials = 0;  // per row; 0: from the config (push.trials_per_part / grasp.trials_per_roll)
  std::function<void(std::int64_t)> progress;  // called with trials done since the last call
};

struct RunStats {
  std::int64_t trials = 0;        // simulated here
  std::int64_t counted = 0;       // added to the model
  std::int64_t toppled = 0, fell_off = 0, unsettled = 0;   // push
  std::int64_t successes = 0, infeasible = 0;              // grasp
  std::int64_t steps = 0;
  double seconds = 0;
};

/// Number of push trials a run would make (this shard).
std::int64_t pushTrialCount(const core::ObjectSpec& object, const core::TableConfig& table,
                            const LearnerConfig& cfg, const RunOptions& opt);

/// Learns the push model of `object`: only the six canonical orientations, pushable parts
/// (learning::PushModel::pushable), `trials` pushes each. Unsettled / fallen trials are not counted.
learning::PushModel learnPushModel(const core::ObjectSpec& object, const core::TableConfig& table,
                                   const LearnerConfig& cfg, Engine engine, const RunOptions& opt,
                                   RunStats* stats = nullptr);

std::int64_t graspTrialCount(const core::ObjectSpec& object, const core::TableConfig& table,
                             const LearnerConfig& cfg, const RunOptions& opt);

/// Learns the grasp model: six canonical orientations x all parts x 4 rolls, `trials` each.
learning::GraspModel learnGraspModel(const core::ObjectSpec& object, const core::TableConfig& table,
                                     const LearnerConfig& cfg, Engine engine, const RunOptions& opt,
                                     RunStats* stats = nullptr);

}  // namespace pushgrasp::physics
