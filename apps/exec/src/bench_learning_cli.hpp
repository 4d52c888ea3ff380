#pragma once
// `pushgrasp-exec bench-learning`: the command line of the learning bench (learning_bench.hpp).

#include "pushgrasp/execution/executor.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace pushgrasp::exec_app {

struct BenchLearningArgs {
  std::string world = "point", engine = "ode", prior, map, world_model, trials_model, mode = "mixed", rule = "ours";
  int tasks = 200, window = 25, threads = 2, world_trials = 0;  // 0: learner.push.trials_per_part
  int world_grasp_trials = 0;                                   // 0: learner.grasp.trials_per_roll
  std::uint64_t seed = 1;
  double push_weight = -1, grasp_weight = -1;  // < 0: learner.yaml's
  double world_yaw_spread_deg = -1;  // the world model's starts: < 0: anywhere in their yaw bin (15)
  bool no_control = false, json = false, allow_map_mismatch = false;
};

/// Declares the subcommand on `app`.
CLI::App* addBenchLearning(CLI::App& app, BenchLearningArgs& args);

/// Runs it: prints a table, or JSON with --json. Throws std::invalid_argument for bad input.
int benchLearning(const core::Config& config, const execution::ExecSettings& settings, const BenchLearningArgs& args);

}  // namespace pushgrasp::exec_app
