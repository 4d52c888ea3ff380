#pragma once
// `pushgrasp-plan policy`: the optimal policy for one goal (libs/planning policy.hpp), its
// success probability from a start or over the table, the greedy plan, a .pgpolicy file.

#include "resources.hpp"

#include "pushgrasp/app/cli.hpp"

#include "pushgrasp/planning/policy.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>

namespace pushgrasp::app {

/// The source options (--map, --model, ...) as the other subcommands declare them.
using AddSources = std::function<void(CLI::App*, Sources&, std::string&)>;
using FinishSources = std::function<void(Sources&, const std::string&)>;

struct PolicyCommand {
  CLI::App* cmd = nullptr;
  Sources sources;
  std::string dims, goal, start, mode = "mixed", out, unobserved;
  double cell_m = 0, tolerance = 0;
  int threads = -1, show = 10;
  const GlobalOptions* globals = nullptr;  ///< --config, --json
  FinishSources finish;
  /// Runs the parsed command: 0 done, 1 the optimum from --start is 0.
  int run();
};

/// Declares the subcommand on `cli`; the returned object must outlive the parse.
std::unique_ptr<PolicyCommand> addPolicyCommand(CLI::App& cli, const GlobalOptions& globals, const AddSources& add,
                                                FinishSources finish);

/// The summary of a solved policy as JSON (success_probability at `start` when given, time_ms,
/// iterations, states, actions, ...); `greedy` the greedy plan's first actions.
nlohmann::json policyJson(const planning::Planner& planner, const planning::Policy& policy,
                          const core::ObjectPose* start, int show);

}  // namespace pushgrasp::app
