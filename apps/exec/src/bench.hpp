#pragma once
// pushgrasp-exec bench: table IV's two cases and random lying-box tasks, executed in the
// simulation with and without replanning, for each planner mode and rule (the RRT), and with the
// optimal policy (`--planner policy`: the action of every observed state, no replanning). The tasks form one
// list in a fixed order; shard K/N executes the tasks i with i mod N == K and writes one record
// per task, and merge joins the records of all N shards and sums them in the same order as a
// one-process run, so the merged "results" and "provenance" equal a one-shot run's byte for byte.
// Wall-clock figures (real_time_factor) are kept apart, under "timing": they differ between
// runs and machines, so merged shards sum their times there and nothing else depends on them.

#include "pushgrasp/execution/executor.hpp"

#include "pushgrasp/core/util.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pushgrasp::exec_app {

using execution::ExecSettings;
using execution::PlanSource;
using execution::World;

/// What decides the benchmark's results: the task list and everything the tasks run with.
struct BenchParams {
  int runs = 20;                   // runs per table IV case
  int random_tasks = 50;           // random lying-box tasks, each run once
  std::vector<std::string> worlds{"point"};          // worlds to run the same tasks in (point, arm)
  std::vector<std::string> modes;  // planner modes (push, grasp, mixed)
  std::vector<std::string> rules{"paper", "ours"};   // the RRT's action rules
  std::vector<bool> replanning{true, false};         // the RRT with and without replanning
  std::vector<std::string> planners{"rrt"};  // rrt (both rules, replanning on and off) and/or policy
  std::uint64_t seed = 1;          // seeds the random tasks and every task's simulation
  std::string engine = "bullet";
  core::ObjectDims object_dims;    // the box the random tasks are drawn for (their footprints on the table)
  core::TableConfig table;         // the table top (size_x_m, size_y_m are what the tasks read)
  nlohmann::json inputs;           // provenance of the config, map and model (compared by merge)
};

/// One executed task of the list.
struct BenchTask {
  std::string world;  // "point" or "arm"
  std::string set;  // "table4" or "random<N>"
  std::string planner = "rrt";  // rrt or policy (rule "-", replanning true: it follows every state)
  std::string mode, rule;
  bool replanning = true;
  core::ObjectPose start, goal;
  std::int64_t task_id = 0;
  std::uint64_t seed = 0;
};

/// The outcome of task `index` of the list.
struct BenchRecord {
  std::int64_t index = 0;
  bool reached = false;
  int actions = 0;
  int replans = 0;
  double planned_probability = 0;
  // what the world reported (execution::TaskResult)
  bool arm_contact = false;
  bool table_contact = false;
  double tracking_error_sum_m = 0;
  int tracked_actions = 0;
  double sim_time_s = 0;   // the timing part: simulated ...
  double wall_time_s = 0;  // ... and wall-clock time of the world's actions
  int refused_actions = 0; // actions refused: their arm motions were found infeasible
  double cpu_time_s = 0;   // CPU time of the executor's thread in the world's actions (in-process: the simulation)
};

/// A world of the bench: where the tasks run, and the arm's motion planner if it has an arm.
struct BenchWorld {
  World* world = nullptr;
  execution::MotionPlanner* motions = nullptr;
};

/// "push,mixed" -> {"push", "mixed"}, each checked. Throws std::invalid_argument.
std::vector<std::string> parseModes(const std::string& text);
/// "point,arm" -> {"point", "arm"}: the worlds a bench runs (lcm is not one). Throws std::invalid_argument.
std::vector<std::string> parseBenchWorlds(const std::string& text);
/// "paper,ours" -> {"paper", "ours"}. Throws std::invalid_argument.
std::vector<std::string> parseRules(const std::string& text);
/// "yes,no" -> {true, false}. Throws std::invalid_argument.
std::vector<bool> parseReplanning(const std::string& text);
/// "rrt,policy" -> {"rrt", "policy"}, each checked, none twice. Throws std::invalid_argument.
std::vector<std::string> parsePlanners(const std::string& text);

/// The whole task list in its fixed order: for each world, set (table4, random), planner, mode,
/// and for the RRT rule (params.rules) and replanning (params.replanning), the set's tasks (the
/// same tasks and seeds in every world). Throws std::invalid_argument on bad params.
std::vector<BenchTask> benchTasks(const BenchParams& params);

/// Executes the tasks of `shard` (i mod N == K), each in its world of `worlds` (by name), with the in-process planners (`rrt`,
/// and `policy` for the policy's tasks: required when there are any); returns their records in
/// list order. `failures` prints each task that missed its goal on stderr.
std::vector<BenchRecord> runBenchShard(const std::vector<BenchTask>& tasks, const core::Shard& shard,
                                       const core::ObjectSpec& object, physics::Engine engine,
                                       const ExecSettings& settings, const std::map<std::string, BenchWorld>& worlds,
                                       PlanSource& rrt, PlanSource* policy, bool failures, bool progress);

/// The result document of a complete run: {"results": [one row per world, set, planner, mode,
/// rule, replanning: runs, reached, rates, world, engine, arm_contacts, table_contacts,
/// mean_tracking_error_m, refused_actions], "provenance": params, "timing": [per row: sim_time_s, wall_time_s,
/// real_time_factor, cpu_time_s, real_time_factor_cpu]}. `records` must cover every task exactly once.
nlohmann::json benchResult(const BenchParams& params, const std::vector<BenchTask>& tasks,
                           const std::vector<BenchRecord>& records);
/// The result as the table `bench` prints.
std::string benchTable(const nlohmann::json& result);

/// A shard's file: {"pushgrasp_bench_shard": 1, "shard": "K/N", "params": ..., "records": [...]}.
nlohmann::json benchShardJson(const BenchParams& params, const core::Shard& shard,
                              const std::vector<BenchRecord>& records);
/// Reads shard files, checks they are the N distinct shards of one benchmark (same params,
/// every task once) and returns the result document. Throws std::invalid_argument naming the
/// file and what is wrong.
nlohmann::json mergeBenchShards(const std::vector<std::filesystem::path>& files);

/// The file a shard writes for `--out FILE`: FILE with ".shardKofN" before its extension.
std::filesystem::path benchShardPath(const std::filesystem::path& out, const core::Shard& shard);

/// Hash of the text of every YAML file in the config folder (the benchmark's configuration).
std::string configFolderHash(const std::filesystem::path& config_file);

}  // namespace pushgrasp::exec_app
