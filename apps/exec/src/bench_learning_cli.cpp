#include "bench_learning_cli.hpp"
#include "pushgrasp/execution/learning_bench.hpp"
#include "pushgrasp/execution/plan_source.hpp"
#include "pushgrasp/execution/point_world.hpp"
#include "pushgrasp/execution/world_model.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/physics/runner.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace pushgrasp::exec_app {
using namespace execution;
namespace fs = std::filesystem;

CLI::App* addBenchLearning(CLI::App& app, BenchLearningArgs& a) {
  auto* b = app.add_subcommand("bench-learning",
                               "learning from experience, measured: a prior model executed in a world, every "
                               "outcome learned, per window of tasks against the same sequence without learning");
  b->add_option("--world", a.world,
                "the world the tasks run in: point (the learning scene's free pusher) or arm (the robot of "
                "config/robot.yaml from its URDF, in this process: pushes and grasps made by the arm's own motions)")
      ->capture_default_str()
      ->check(CLI::IsMember({"point", "arm"}));
  b->add_option("--prior", a.prior, "the model the robot starts with (default: <model_dir>/SSL.pgmodel)");
  b->add_option("--map", a.map, "reach map (default: config's map_file)");
  b->add_flag("--allow-map-mismatch", a.allow_map_mismatch,
              "use a map built for another robot (another URDF, robot section or table) with a warning");
  b->add_option("--world-model", a.world_model,
                "the world's own model to measure the distance to (default: learned now in --world and --engine "
                "with the executor's own pushes, learner.push.trials_per_part per row, --seed)");
  b->add_option("--world-trials", a.world_trials,
                "executor pushes per row for the world's own model (default: learner.push.trials_per_part)")
      ->check(CLI::Range(1, 100000));
  b->add_option("--world-grasp-trials", a.world_grasp_trials,
                "executor grasps per grasp row (orientation, part, roll) for the world's own grasp model (default: "
                "learner.grasp.trials_per_roll; with --world-model, that file's grasp section is used if it has one)")
      ->check(CLI::Range(1, 100000));
  b->add_option("--world-yaw-spread", a.world_yaw_spread_deg,
                "the world's own model starts each push turned by a uniform yaw within +-this many degrees of its "
                "row's orientation (default 15: anywhere in the orientation's 30 deg bin, as the executor meets the box "
                "after a push; 0: exactly at the bin's yaw)")
      ->check(CLI::Range(0.0, 15.0));
  b->add_option("--trials-model", a.trials_model,
                "the learner's trial model of --engine, reported beside (default: learned now with config/learner.yaml's "
                "push trials and --seed)");
  b->add_option("--tasks", a.tasks, "tasks in the sequence")->capture_default_str()->check(CLI::Range(1, 100000));
  b->add_option("--window", a.window, "tasks per reported window")->capture_default_str()->check(CLI::Range(1, 100000));
  b->add_option("--mode", a.mode, "planner mode: push, grasp or mixed")->capture_default_str();
  b->add_option("--rule", a.rule, "planner action rule: paper or ours")->capture_default_str();
  b->add_option("--push-weight", a.push_weight, "trials one executed push adds (default: learner.experience.push_weight)")
      ->check(CLI::Range(0.0, 1e6));
  b->add_option("--grasp-weight", a.grasp_weight, "trials one executed grasp adds (default: learner.experience.grasp_weight)")
      ->check(CLI::Range(0.0, 1e6));
  b->add_option("--threads", a.threads, "threads for learning the world's model")->capture_default_str()->check(CLI::Range(1, 256));
  b->add_flag("--no-control", a.no_control, "do not run the sequence without learning");
  b->footer(
      "Global options (before or after the subcommand): --engine: the world's physics engine, bullet or ode "
      "(default ode); --seed: the task sequence, planning, sensing and the world's model (default 1); --json: "
      "windows [{first_task, tasks, success_rate, mean_actions, tv_to_world, grasp_error_to_world}], failures [{task, "
      "case, start, goal, end, end_pose}] (poses {x_m, y_m, ori}), control {windows, failures, success_rate}, final "
      "{last_tasks, success_rate, control_success_rate, tv_to_world, tv_ratio, ...}, experience {push_weight, "
      "grasp_weight}, world_model_stats {pushes, counted, fell_off, refused, world_refused, seconds, pushes_per_s} "
      "(when the bench learned the world's model itself).\n"
      "Examples:\n"
      "  pushgrasp-exec bench-learning --engine ode --prior build/data/models/SSL.pgmodel --tasks 40 --window 20\n"
      "                               # the Bullet model executed in ODE: does it climb? (the README: --tasks 200)\n"
      "  pushgrasp-exec bench-learning --tasks 20 --window 10 --push-weight 5 --json > result.json\n"
      "  pushgrasp-exec bench-learning --world arm --engine bullet --tasks 2 --window 2 --world-trials 1 --no-control\n"
      "                               # in the arm world: the tasks and the world's model made by the arm's own motions\n"
      "  pushgrasp-report learning result.json --out report/   # the learning curve as a PNG\n"
      "Every fourth task is one of table IV's cases, the others random lying-box tasks (the same for a seed).\n"
      "tv_to_world: total variation distance of the push rows to the world's own model, each row weighted by\n"
      "the pushes the learning run executed in it; tv_all_rows: the mean over all rows. The world's own model is\n"
      "learned with the executor's pushes (facet centre of the seen box, straight in, outcome between two noisy\n"
      "observations; the box turned anywhere within its orientation's 30 deg yaw bin, --world-yaw-spread), as the\n"
      "experience the run learns from: the learner's trials (random offsets, a 15 deg tilt cone, the box known\n"
      "exactly at its bin's yaw) give another distribution (reported as tv_to_trials_model).\n"
      "grasp_error_to_world: mean |p - p_world| of the grasp rows' success probability, each row weighted by the\n"
      "grasps the learning run executed in it; the world's grasp model is learned with the executor's grasps\n"
      "(--world-grasp-trials per orientation, part and roll; null when --world-model has no grasp section).\n"
      "--world arm: every task and the world's own model are made by the arm's motions (approach, push, retreat;\n"
      "the first table III roll with feasible motions; a push with none is not made: world_model_stats.refused);\n"
      "its starts are turned within the yaw bin as the point world's (--world-yaw-spread); it learns no grasp yardstick\n"
      "(grasp_error_to_world null unless --world-model has a grasp section); an engine it is not built in is\n"
      "refused before anything runs.");
  return b;
}

namespace {

/// A world with an arm builds its physics on the first reset: one reset now, so that an engine it
/// does not run in (or a robot it cannot build) is refused before anything is learned or run.
void checkWorldAnswers(World& world, const core::ObjectSpec& object, const core::TableConfig& table,
                       physics::Engine engine) {
  TaskSpec t;
  t.object = object;
  t.engine = engine;
  t.start = {0.5 * table.size_x_m, 0.5 * table.size_y_m, 0};
  std::string why;
  if (world.reset(t, why) != WorldStatus::Done)
    throw std::invalid_argument("--world " + world.name() + " --engine " + physics::engineName(engine) + ": " + why);
}

nlohmann::json orNull(double v) { return v < 0 ? nlohmann::json() : nlohmann::json(v); }

std::string numberText(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string yawSpreadText(double deg) { return ", start yaw +-" + numberText(deg) + " deg"; }

nlohmann::json windowsJson(const std::vector<LearningWindow>& ws) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& w : ws)
    out.push_back({{"first_task", w.first_task}, {"tasks", w.tasks}, {"success_rate", w.success_rate},
                   {"mean_actions", w.mean_actions}, {"tv_to_world", w.tv_to_world}, {"tv_all_rows", w.tv_all_rows},
                   {"grasp_error_to_world", orNull(w.grasp_error_to_world)}});
  return out;
}

nlohmann::json poseJson(const core::ObjectPose& p) { return {{"x_m", p.x}, {"y_m", p.y}, {"ori", p.ori}}; }

/// The tasks a run did not reach: index (0-based), table IV's case or random, its start and goal,
/// why it ended and where (the last observed pose).
nlohmann::json failuresJson(const LearningRun& run, const std::vector<BenchCase>& sequence, int tasks) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < tasks && i < static_cast<int>(run.reached.size()); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (run.reached[k]) continue;
    out.push_back({{"task", i},
                   {"case", learningTaskCase(i) == 0 ? std::string("random") : "table IV case " + std::to_string(learningTaskCase(i))},
                   {"start", poseJson(sequence[k].start)},
                   {"goal", poseJson(sequence[k].goal)},
                   {"end", run.ends[k]},
                   {"end_pose", poseJson(run.final_poses[k])}});
  }
  return out;
}

}  // namespace

int benchLearning(const core::Config& cfg, const ExecSettings& settings, const BenchLearningArgs& a) {
  const physics::Engine engine = physics::engineFromName(a.engine);
  const WorldKind world_kind = worldFromName(a.world);
  if (world_kind == WorldKind::Lcm) throw std::invalid_argument("--world lcm: not a bench world (point or arm)");
  const double spread_deg = a.world_yaw_spread_deg >= 0 ? a.world_yaw_spread_deg : 15.0;
  physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  planning::parseMode(a.mode);
  planning::withRuleName({}, a.rule);  // validates
  LearningBenchOptions opt;
  opt.engine = engine;
  opt.tasks = a.tasks;
  opt.window = a.window;
  opt.seed = a.seed;
  opt.mode = a.mode;
  opt.rule = a.rule;
  opt.control = !a.no_control;
  opt.experience = learner.experience;
  if (a.push_weight >= 0) opt.experience.push_weight = a.push_weight;
  if (a.grasp_weight >= 0) opt.experience.grasp_weight = a.grasp_weight;

  const core::ObjectSpec object = cfg.object(core::ObjectClass::SSL);
  const fs::path map_file = a.map.empty() ? cfg.map_file : fs::path(a.map);
  if (!fs::exists(map_file)) throw std::invalid_argument(core::missingMapMessage(map_file));
  const reachability::ReachMap map = messaging::loadReachMap(map_file);
  if (const std::string w = reachability::checkMapRobot(map, cfg, map_file.string(), a.allow_map_mismatch); !w.empty())
    std::fprintf(stderr, "warning: %s (used anyway: --allow-map-mismatch)\n", w.c_str());
  const fs::path prior_file = a.prior.empty() ? core::modelFile(cfg, object.cls) : fs::path(a.prior);
  if (!fs::exists(prior_file))
    throw std::invalid_argument("prior: " + core::missingModelMessage(prior_file, object.cls));
  const learning::PushModel prior = messaging::loadPushModel(prior_file);
  learning::checkModelObject(prior, object.dims, "--prior " + prior_file.string());
  std::optional<learning::GraspModel> prior_grasp;
  try {
    prior_grasp = messaging::loadGraspModel(prior_file);
  } catch (const std::invalid_argument&) {
    // a push-only prior: grasps and mixed plans will say so
  }

  // the world's own model: learned with the executor's pushes in that world (the yardstick), and
  // the learner's trial model of that engine beside it
  learning::PushModel world, trials_model;
  const int per_row = a.world_trials > 0 ? a.world_trials : learner.push.trials_per_part;
  std::optional<learning::GraspModel> world_grasp;
  WorldModelStats world_stats;
  if (world_kind != WorldKind::Point && !a.world_model.empty()) {
    // the tasks run in the arm world: it must build in this engine before anything else runs
    WorldSetup ws = makeWorld(world_kind, cfg, learner, settings);
    checkWorldAnswers(*ws.world, object, cfg.table, engine);
  }
  if (!a.world_model.empty()) {
    world = messaging::loadPushModel(a.world_model);
    learning::checkModelObject(world, object.dims, "--world-model " + a.world_model);
    try {
      world_grasp = messaging::loadGraspModel(a.world_model);
    } catch (const std::invalid_argument&) {
      // a push-only world model: no grasp yardstick
    }
  } else {
    WorldSetup ws = makeWorld(world_kind, cfg, learner, settings);
    if (world_kind != WorldKind::Point) checkWorldAnswers(*ws.world, object, cfg.table, engine);
    core::Progress progress("world model (" + a.world + ", " + a.engine + ", executor pushes)",
                            worldModelPushCount(object, cfg.table, per_row), !a.json);
    world = learnPushModelInWorld(*ws.world, object, cfg.table, settings, engine, per_row, spread_deg * M_PI / 180,
                                  learner.prior.push_alpha, a.seed, [&] { progress.advance(); }, &world_stats,
                                  ws.motions.get());
    progress.finish();
    if (prior_grasp && world_kind == WorldKind::Point) {
      PointWorld point(cfg.table, learner, settings.noise);
      const int grasps = a.world_grasp_trials > 0 ? a.world_grasp_trials : learner.grasp.trials_per_roll;
      core::Progress gp("world grasp model (" + a.world + ", " + a.engine + ", executor grasps)",
                        worldModelGraspCount(object, cfg.table, grasps), !a.json);
      world_grasp = learnGraspModelInWorld(point, object, cfg.table, engine, grasps, learner.prior.grasp_a,
                                           learner.prior.grasp_b, a.seed, [&] { gp.advance(); });
      gp.finish();
    }
  }
  if (!a.trials_model.empty()) {
    trials_model = messaging::loadPushModel(a.trials_model);
    learning::checkModelObject(trials_model, object.dims, "--trials-model " + a.trials_model);
  } else {
    physics::RunOptions ro;
    ro.seed = a.seed;
    ro.threads = a.threads;
    core::Progress progress("trial model (" + a.engine + ")", physics::pushTrialCount(object, cfg.table, learner, ro), !a.json);
    ro.progress = [&](std::int64_t n) { progress.advance(n); };
    trials_model = physics::learnPushModel(object, cfg.table, learner, engine, ro);
    progress.finish();
  }

  core::Progress progress("tasks (" + a.world + ", " + a.engine + ")", static_cast<std::int64_t>(a.tasks) * (opt.control ? 2 : 1), !a.json);
  opt.world = world_kind;
  const LearningBenchResult r = runLearningBench(cfg, settings, learner, map, object, prior, prior_grasp ? &*prior_grasp : nullptr,
                                                 world, world_grasp ? &*world_grasp : nullptr, planning::loadPlannerConfig(cfg.planner_file), opt,
                                                 [&] { progress.advance(); });
  progress.finish();

  const std::vector<BenchCase> sequence = learningTaskSequence(a.tasks, a.seed, object.dims, cfg.table);
  const int last = std::min(50, a.tasks);
  const double last_rate = r.learning.success_rate(a.tasks - last, a.tasks);
  const double control_last = r.control ? r.control->success_rate(a.tasks - last, a.tasks) : 0.0;
  if (a.json) {
    nlohmann::json j{{"world", a.world},
                     {"engine", a.engine},
                     {"prior", prior_file.string()},
                     {"prior_engine", prior.provenance.engine},
                     {"tasks", a.tasks},
                     {"window", a.window},
                     {"seed", a.seed},
                     {"mode", a.mode},
                     {"rule", a.rule},
                     {"world_model", a.world_model.empty() ? "executor pushes, " + std::to_string(per_row) + " per row" + yawSpreadText(spread_deg) : a.world_model},
                     {"experience", {{"push_weight", opt.experience.push_weight}, {"grasp_weight", opt.experience.grasp_weight}}},
                     {"windows", windowsJson(r.learning.windows)},
                     {"failures", failuresJson(r.learning, sequence, a.tasks)}};
    if (r.control)
      j["control"] = {{"windows", windowsJson(r.control->windows)},
                      {"success_rate", r.control->success_rate(0, a.tasks)},
                      {"failures", failuresJson(*r.control, sequence, a.tasks)}};
    j["final"] = {{"last_tasks", last},
                  {"success_rate", last_rate},
                  {"control_success_rate", r.control ? nlohmann::json(control_last) : nlohmann::json()},
                  {"overall_success_rate", r.learning.success_rate(0, a.tasks)},
                  {"prior_tv_to_world", r.prior_tv_to_world},
                  {"tv_to_world", r.final_tv_to_world},
                  {"tv_ratio", r.prior_tv_to_world > 0 ? r.final_tv_to_world / r.prior_tv_to_world : 0.0},
                  {"prior_tv_all_rows", r.prior_tv_all_rows},
                  {"tv_all_rows", r.final_tv_all_rows},
                  {"prior_tv_to_trials_model", weightedTv(prior, trials_model, r.visits)},
                  {"tv_to_trials_model", weightedTv(r.final_push, trials_model, r.visits)},
                  {"prior_grasp_error_to_world", orNull(r.prior_grasp_error)},
                  {"grasp_error_to_world", orNull(r.final_grasp_error)},
                  {"executed_pushes", r.executed_pushes},
                  {"executed_grasps", r.executed_grasps},
                  {"outcomes_learned", r.learning.outcomes.learned},
                  {"outcomes_refused", r.learning.outcomes.refused}};
    if (a.world_model.empty())
      j["world_model_stats"] = {{"pushes", world_stats.pushes}, {"counted", world_stats.counted},
                                {"fell_off", world_stats.fell_off}, {"refused", world_stats.refused},
                                {"world_refused", world_stats.world_refused}, {"seconds", world_stats.seconds},
                                {"pushes_per_s", world_stats.seconds > 0 ? world_stats.pushes / world_stats.seconds : 0.0}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("world %s, engine %s, prior %s (%s), push weight %g, grasp weight %g\n", a.world.c_str(), a.engine.c_str(),
              prior_file.c_str(), prior.provenance.engine.c_str(), opt.experience.push_weight, opt.experience.grasp_weight);
  std::printf("%-9s | %-30s | %-16s\n", "", "learning", "control");
  std::printf("%-9s | %8s %8s %12s | %8s %8s\n", "tasks", "reached", "actions", "tv_to_world", "reached", "actions");
  for (std::size_t k = 0; k < r.learning.windows.size(); ++k) {
    const LearningWindow& w = r.learning.windows[k];
    char range[32];
    std::snprintf(range, sizeof range, "%d-%d", w.first_task + 1, w.first_task + w.tasks);
    std::printf("%-9s | %7.1f%% %8.2f %12.3f |", range, 100 * w.success_rate, w.mean_actions, w.tv_to_world);
    if (r.control) std::printf(" %7.1f%% %8.2f", 100 * r.control->windows[k].success_rate, r.control->windows[k].mean_actions);
    std::printf("\n");
  }
  std::printf("last %d tasks: %.1f %% with learning", last, 100 * last_rate);
  if (r.control) std::printf(", %.1f %% without", 100 * control_last);
  std::printf("; tv_to_world %.3f -> %.3f (all rows %.3f -> %.3f); %ld outcomes learned, %ld refused\n", r.prior_tv_to_world,
              r.final_tv_to_world, r.prior_tv_all_rows, r.final_tv_all_rows, r.learning.outcomes.learned,
              r.learning.outcomes.refused);
  if (r.prior_grasp_error >= 0)
    std::printf("grasp rows: mean |p - world| %.3f -> %.3f over %ld executed grasps\n", r.prior_grasp_error,
                r.final_grasp_error, r.executed_grasps);
  if (a.world_model.empty())
    std::printf("world's model: %ld executor pushes in %.1f s (%.1f pushes/s), %ld counted, %ld fell off, %ld without "
                "feasible arm motions, %ld refused by the world\n",
                world_stats.pushes, world_stats.seconds, world_stats.seconds > 0 ? world_stats.pushes / world_stats.seconds : 0.0,
                world_stats.counted, world_stats.fell_off, world_stats.refused, world_stats.world_refused);
  std::printf("tv_to_trials_model (the learner's own trials in %s) %.3f -> %.3f\n", a.engine.c_str(),
              weightedTv(prior, trials_model, r.visits), weightedTv(r.final_push, trials_model, r.visits));
  return 0;
}

}  // namespace pushgrasp::exec_app
