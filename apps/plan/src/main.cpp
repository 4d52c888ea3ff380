// pushgrasp-plan: push, grasp and mixed planning (paper section IV) from the command line.
#include "bench.hpp"
#include "policy_cmd.hpp"
#include "resources.hpp"
#include "solve.hpp"
#include "serve.hpp"
#include "pushgrasp/app/cli.hpp"
#include "pushgrasp/messaging/bus.hpp"

#include "pushgrasp/core/util.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <sstream>

using namespace pushgrasp;

namespace {

void addSources(CLI::App* cmd, app::Sources& s, std::string& dims) {
  cmd->add_option("--map", s.map, "reach map file (.pgmap); default: the config's map_file");
  cmd->add_flag("--allow-map-mismatch", s.allow_map_mismatch,
                "use a map built for another robot (another URDF, robot section or table) with a warning");
  cmd->add_flag("--ubiquitous", s.ubiquitous,
                "use the ubiquitous map (every push and grasp reachable, paper fig. 10(b))");
  cmd->add_option("--model", s.model,
                  "model file (.pgmodel); default: <model_dir>/<CLASS>.pgmodel from the config");
  cmd->add_flag("--kinematic-model", s.kinematic,
                "use the hand-made geometric push model (learning::kinematicPushModel) and a flat "
                "Beta(1,1) grasp model instead of a learned model file");
  cmd->add_option("--object", s.object, "object class of table I (SSS ... LLL); its example "
                                        "object comes from config/objects.yaml")
      ->default_str("SSL");
  cmd->add_option("--dims", dims, "box sides a,b,c in metres (instead of --object)");
  cmd->add_option("--set", s.set, "override a planner parameter, NAME=VALUE (repeatable; the names and "
                                  "ranges of planner.yaml, listed below), e.g. --set rule=progress --set "
                                  "mixed.samples=24");
}

app::GlobalOptions globals;

void finishSources(app::Sources& s, const std::string& dims) {
  s.config_file = globals.configPath();
  if (!dims.empty()) s.dims = core::parseNumbers(dims, "--dims");
}

}  // namespace

int main(int argc, char** argv) {
  return core::guardedMain([&]() -> int {
    CLI::App cli{"pushgrasp-plan: plans pushes, grasps and mixed push-grasp actions that take a "
                 "box from one pose on the table to another (RRT of the paper's algorithms 1-6)."};
    app::addGlobalOptions(cli, globals);
    cli.require_subcommand(1);
    cli.footer(
        "Poses are X,Y,ORI: metres in the table frame (a table corner, z up) and an orientation "
        "index 0-71 (table II) or alpha:beta:gamma in degrees, snapped to the nearest of the 72.\n"
        "Exit codes: 0 done (plan solved), 1 task failed (no plan within the threshold), 2 bad "
        "input.\n\nExamples:\n"
        "  pushgrasp-plan solve --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0\n"
        "  pushgrasp-plan solve --start 0.05,0.05,0 --goal 0.25,0.25,0 --mode mixed --json\n"
        "  pushgrasp-plan solve --ubiquitous --kinematic-model --start 0.2,0.1,38 --goal 0.1,0.2,24\n"
        "  pushgrasp-plan bench --runs 200 --json\n"
        "  pushgrasp-plan policy --goal 0.10,0.20,0:-90:0 --start 0.20,0.10,180:0:60   # the optimum\n"
        "  pushgrasp-plan bench --maps ubiquitous --kinematic-model --runs 200 --json   # fig. 10(b)'s setting\n"
        "  pushgrasp-plan --json solve --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --seed 3   # globals on either side");

    // solve
    auto* solve = cli.add_subcommand("solve", "plan one task and print the plan");
    app::Sources ss;
    std::string sdims, start, goal, mode = "mixed", rule = "ours", out;
    addSources(solve, ss, sdims);
    solve->add_option("--start", start, "start pose X,Y,ORI")->required();
    solve->add_option("--goal", goal, "goal pose X,Y,ORI")->required();
    solve->add_option("--mode", mode, "push | grasp | mixed (--mode push --rule paper: the paper's planner)")
        ->default_str("mixed");
    solve->add_option("--rule", rule, "action rule, as a task names it for the executor: ours (the rule of "
                                      "planner.yaml when it is not the paper's, else progress, with goal_once), "
                                      "paper, progress or probability")
        ->default_str("ours");
    solve->add_option("--out", out, "write the plan as an LCM log file (.pgplan)");
    solve->footer(
        "JSON: {status, actions: [{type, part, gripper_roll, gripper_world_ori, expected: {x, y, "
        "ori}, probability, ...}], final, distance, targets, tree_nodes, path_nodes, cost, "
        "success_probability, time_ms}.\nStatus: solved | approximate | failed | invalid_start | invalid_goal.\n\n"
        "Examples:\n"
        "  pushgrasp-plan solve --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --seed 3\n"
        "  pushgrasp-plan solve --start 0.1,0.1,0 --goal 0.2,0.2,4 --mode grasp   # grasps and places only\n"
        "  pushgrasp-plan solve --ubiquitous --kinematic-model --start 0.05,0.05,0 "
        "--goal 0.25,0.25,0 --mode mixed --json\n"
        "  pushgrasp-plan solve --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --mode mixed "
        "--set rule=progress --set goal_once=true --set time_limit_s=0.2\n" + app::globalOptionsHelp(false) +
        " --seed: the plan's random seed (default 0).\n\n" +
        planning::plannerParametersHelp());

    // bench
    auto* bench = cli.add_subcommand("bench", "the paper's table IV: 2 cases x N runs per "
                                              "planner, rule and map, with OMPL's control::RRT");
    app::Sources bs;
    std::string bdims, maps = "icub,ubiquitous", bmodes = "push";
    app::BenchOptions bo;
    bool no_ompl = false;
    addSources(bench, bs, bdims);
    bench->add_option("--runs", bo.runs, "runs per case, planner, rule and map")
        ->default_str("200")->check(CLI::Range(1, 1000000));
    bench->add_option("--maps", maps, "comma-separated: icub (the --map file) and/or ubiquitous")
        ->default_str("icub,ubiquitous");
    bench->add_option("--mode", bmodes, "comma-separated planner modes: push and/or mixed (rows carry a mode key)")
        ->default_str("push");
    bench->add_flag("--no-ompl", no_ompl, "skip the OMPL control::RRT baseline");
    bench->footer(
        "Rows: successes, failures, targets / RRT nodes / path nodes when successful (max, min, "
        "median), RRT nodes when failed, planning time; beside the paper's numbers.\n"
        "rule 'ours' is the config's rule when it is not 'paper', else 'progress', with goal_once on; "
        "every run is a request to the planning service, as pushgrasp-plan serve answers it.\n\n"
        "Examples:\n"
        "  pushgrasp-plan bench\n"
        "  pushgrasp-plan bench --mode push,mixed --maps icub --no-ompl --runs 200\n"
        "  pushgrasp-plan bench --maps ubiquitous --kinematic-model --runs 200 --json\n" + app::globalOptionsHelp(false) +
        " --seed: the base seed, run i uses seed*1000003+i (default 0); --json: {\"results\": [...]}.\n\n" +
        planning::plannerParametersHelp());

    std::string serve_map;
    std::vector<std::string> serve_models;
    auto* serve = cli.add_subcommand("serve", "answer PUSHGRASP_PLAN_REQUEST with PUSHGRASP_PLAN over LCM; maps "
                                              "and models arriving on LCM replace the loaded ones");
    serve->add_option("--map", serve_map, "reach map (default: the config's map_file)");
    bool serve_allow_mismatch = false;
    serve->add_flag("--allow-map-mismatch", serve_allow_mismatch,
                    "accept maps (file or LCM) built for another robot (another URDF, robot section or table), "
                    "with a warning; without it such a map is refused and requests get a failed plan saying why");
    serve->add_option("--model", serve_models, "model files, one per class (default: every <model_dir>/<CLASS>.pgmodel)");
    serve->footer("Example: pushgrasp-plan serve --map build/data/iCubLisboa01.pgmap --model build/data/models/SSL.pgmodel\n" +
                  app::globalOptionsHelp(false));

    const auto policy = app::addPolicyCommand(cli, globals, addSources, finishSources);

    if (const auto code = app::parseCommandLine(cli, argc, argv)) return *code;
    const bool json = globals.json;

    if (solve->parsed()) {
      finishSources(ss, sdims);
      auto res = app::loadResources(ss);
      res.params = app::fromFlag("--rule", rule, [&](const std::string& r) {  // what a task's rule means
        return planning::withRuleName(res.params, r);
      });
      planning::PlanRequest req;
      req.start = app::fromFlag("--start", start, core::parsePose);
      req.goal = app::fromFlag("--goal", goal, core::parsePose);
      req.mode = app::fromFlag("--mode", mode, planning::parseMode);
      req.seed = globals.seedOr(0);
      const auto plan = app::solveRequest(res, req);
      if (!out.empty()) app::savePlanFile(out, plan);
      if (json) std::cout << app::planJson(plan).dump(2) << "\n";
      else std::cout << app::planText(plan);
      if (plan.status == planning::PlanStatus::InvalidStart || plan.status == planning::PlanStatus::InvalidGoal) {
        std::cout.flush();
        std::cerr << "error: --" << (plan.status == planning::PlanStatus::InvalidStart ? "start" : "goal") << " '"
                  << (plan.status == planning::PlanStatus::InvalidStart ? start : goal) << "': " << plan.reason << "\n";
        return 2;  // bad input, as every pushgrasp command
      }
      return plan.status == planning::PlanStatus::Solved ? 0 : 1;
    }
    if (policy->cmd->parsed()) return policy->run();
    if (serve->parsed()) {
      const core::Config cfg = core::loadConfig(globals.configPath());
      const planning::PlannerConfig planner_config = planning::loadPlannerConfig(cfg.planner_file);
      const planning::PlannerParams& params = planner_config.params;
      const auto& obstacles = planner_config.obstacles;
      std::vector<std::filesystem::path> models(serve_models.begin(), serve_models.end());
      if (models.empty())
        for (const auto& obj : cfg.objects) {
          const auto f = core::modelFile(cfg, obj.cls);
          if (std::filesystem::exists(f)) models.push_back(f);
        }
      return plan::servePlans(cfg, params, obstacles, serve_map.empty() ? cfg.map_file : std::filesystem::path(serve_map),
                              models, globals.lcmUrl(), serve_allow_mismatch);
    }
    if (bench->parsed()) {
      finishSources(bs, bdims);
      bo.maps.clear();
      std::stringstream list(maps);
      for (std::string m; std::getline(list, m, ',');) {
        if (m != "icub" && m != "ubiquitous")
          throw std::invalid_argument("--maps: expected icub and/or ubiquitous, got '" + m + "'");
        bo.maps.push_back(m);
      }
      bo.modes.clear();
      std::stringstream mlist(bmodes);
      for (std::string m; std::getline(mlist, m, ',');) {
        if (m != "push" && m != "mixed")
          throw std::invalid_argument("--mode: expected push and/or mixed, got '" + m + "'");
        bo.modes.push_back(planning::parseMode(m));
      }
      bo.ompl = !no_ompl;
      bo.seed = globals.seedOr(0);
      bo.progress = !json && !globals.quiet;
      app::Sources us = bs;
      us.ubiquitous = true;
      const auto ubiq = app::loadResources(us);
      const bool need_icub =
          std::find(bo.maps.begin(), bo.maps.end(), "icub") != bo.maps.end();
      const auto icub = need_icub ? app::loadResources(bs) : ubiq;
      const auto results = app::runBench(icub, ubiq, bo);
      std::cout << (json ? results.dump(2) + "\n" : app::benchTable(results));
      return 0;
    }
    return 2;
  });
}
