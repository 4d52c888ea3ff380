#include "policy_cmd.hpp"

#include "solve.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/files.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <iostream>
#include <sstream>

namespace pushgrasp::app {

namespace {

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

nlohmann::json poseJson(const core::ObjectPose& p) { return {{"x", p.x}, {"y", p.y}, {"ori", p.ori}}; }

}  // namespace

std::unique_ptr<PolicyCommand> addPolicyCommand(CLI::App& cli, const GlobalOptions& globals, const AddSources& add,
                                                FinishSources finish) {
  auto c = std::make_unique<PolicyCommand>();
  c->finish = std::move(finish);
  c->globals = &globals;
  c->cmd = cli.add_subcommand("policy", "the optimal policy for one goal: the table as a Markov decision process "
                                        "solved by value iteration, the yardstick of every plan");
  CLI::App* p = c->cmd;
  add(p, c->sources, c->dims);
  p->add_option("--goal", c->goal, "goal pose X,Y,ORI")->required();
  p->add_option("--start", c->start, "start pose X,Y,ORI: print its optimal success probability and greedy plan");
  p->add_option("--mode", c->mode, "push | grasp | mixed")->capture_default_str();
  p->add_option("--cell", c->cell_m, "lattice step in metres (default: policy.cell_m of planner.yaml, 0.01)");
  p->add_option("--tolerance", c->tolerance, "stop when a sweep changes no value by more (default: policy.tolerance)");
  p->add_option("--threads", c->threads, "worker threads, 0 = every core (default: policy.threads)")
      ->check(CLI::Range(0, 1024));
  p->add_option("--unobserved", c->unobserved,
                "renormalise (observed outcomes at their frequencies) | loss (posterior means, the "
                "unobserved prior mass lost); default: policy.unobserved");
  p->add_option("--show", c->show, "greedy plan actions to print")->capture_default_str()->check(CLI::Range(0, 1000));
  p->add_option("--out", c->out, "write the policy as an LCM log file (.pgpolicy)");
  p->footer(
      "States: the lattice of cell_m over the table x 72 orientations, plus off the table; actions: the pushes "
      "the map allows (the model's observed outcomes spread over the lattice points around each outcome pose) "
      "and grasp-and-place (the grasp model's probability, only grasps seen to succeed). The goal region "
      "(pose distance <= goal_threshold_m) is success; an outcome whose footprint leaves the table is lost.\n"
      "JSON: {success_probability (from --start, else null), mean_success_probability, time_ms, iterations, "
      "converged, residual, states, actions, peak_rss_mb, greedy: {status, success_probability, actions: [...]}}.\n"
      "Exit codes: 0 done, 1 the optimum from --start is 0 (no way to the goal), 2 bad input.\n\n"
      "Examples:\n"
      "  pushgrasp-plan policy --goal 0.10,0.20,0:-90:0 --start 0.20,0.10,180:0:60\n"
      "  pushgrasp-plan policy --goal 0.10,0.20,0:-90:0 --mode push --json\n"
      "  pushgrasp-plan policy --goal 0.10,0.20,90:0:0 --out build/data/case2.pgpolicy\n"
      "  pushgrasp-plan policy --ubiquitous --kinematic-model --goal 0.15,0.15,12 --cell 0.02");
  return c;
}

nlohmann::json policyJson(const planning::Planner& planner, const planning::Policy& pol, const core::ObjectPose* start,
                          int show) {
  nlohmann::json j;
  j["goal"] = poseJson(pol.goal);
  j["mode"] = planning::modeName(pol.mode);
  j["cell_m"] = pol.cell_m;
  j["unobserved"] = planning::unobservedName(pol.unobserved);
  j["states"] = pol.states() + 1;  // the lattice and the off-table state
  j["actions"] = pol.state_actions;
  j["iterations"] = pol.iterations;
  j["converged"] = pol.converged;
  j["residual"] = pol.residual;
  j["tolerance"] = pol.tolerance;
  j["threads"] = pol.threads;
  j["time_ms"] = pol.time_ms;
  j["peak_rss_mb"] = peakRssMb();
  // over every valid start outside the goal region
  double sum = 0;
  int count = 0, reachable = 0;
  for (int s = 0; s < pol.states(); ++s) {
    const core::ObjectPose p = pol.pose(s);
    if (!planner.stateValid(p) || planner.distance(p, pol.goal) <= pol.goal_threshold_m) continue;
    const double v = pol.value[static_cast<std::size_t>(s)];
    sum += v;
    ++count;
    reachable += v > 0;
  }
  j["mean_success_probability"] = count ? sum / count : 0.0;
  j["reachable_fraction"] = count ? static_cast<double>(reachable) / count : 0.0;
  if (start) {
    j["start"] = poseJson(*start);
    j["success_probability"] = pol.valueAt(*start);
    planning::Plan g = planning::greedyPlan(planner, pol, *start);
    nlohmann::json pj = planJson(g);
    nlohmann::json acts = nlohmann::json::array();
    for (std::size_t k = 0; k < pj["actions"].size() && static_cast<int>(k) < show; ++k) acts.push_back(pj["actions"][k]);
    j["greedy"] = {{"status", pj["status"]},
                   {"length", g.actions.size()},
                   {"success_probability", g.success_probability},
                   {"actions", acts}};
    if (!g.reason.empty()) j["greedy"]["reason"] = g.reason;
  } else {
    j["success_probability"] = nullptr;
  }
  return j;
}

int PolicyCommand::run() {
  finish(sources, dims);
  const Resources res = loadResources(sources);
  planning::PolicyParams pp = planning::loadPolicyParams(core::ConfigReader::load(res.config.planner_file));
  if (cell_m != 0) pp.set("cell_m", std::to_string(cell_m));
  if (tolerance != 0) pp.set("tolerance", std::to_string(tolerance));
  if (threads >= 0) pp.set("threads", std::to_string(threads));
  if (!unobserved.empty()) pp.set("unobserved", unobserved);
  const planning::PlanMode m = fromFlag("--mode", mode, planning::parseMode);
  const core::ObjectPose g = fromFlag("--goal", goal, core::parsePose);
  std::optional<core::ObjectPose> s;
  if (!start.empty()) s = fromFlag("--start", start, core::parsePose);
  planning::PlanningService service = res.service();
  const planning::Planner& planner = service.planner(res.push->objectClass());
  if (s) {
    const planning::StateCheck bad = planner.checkState(*s);
    // the start is where the object is: a footprint over the edge is still a start
    if (bad != planning::StateCheck::Valid &&
        !(bad == planning::StateCheck::OffTable && s->x >= 0 && s->y >= 0 && s->x <= res.config.table.size_x_m &&
          s->y <= res.config.table.size_y_m))
      throw std::invalid_argument("--start '" + start + "': invalid start: " + planner.stateProblem(*s));
  }
  if (const std::string bad = planner.stateProblem(g); !bad.empty())
    throw std::invalid_argument("--goal '" + goal + "': invalid goal: " + bad);
  planning::Policy pol = planning::solvePolicy(planner, g, m, pp);  // about a second: no progress bar
  pol.map_name = res.map_name;
  pol.model_name = res.model_name;
  if (!out.empty()) messaging::savePolicy(out, pol);
  const nlohmann::json j = policyJson(planner, pol, s ? &*s : nullptr, show);
  if (globals->json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("goal (%.3f, %.3f) m, ori %d, mode %s, cell %.3f m, unobserved outcomes: %s\n", g.x, g.y, g.ori,
                mode.c_str(), pol.cell_m, planning::unobservedName(pol.unobserved).c_str());
    std::printf("states %d (+ off the table), state-action pairs %lld\n", pol.states(),
                static_cast<long long>(pol.state_actions));
    std::printf("value iteration: %d sweeps, %s (residual %.2g, tolerance %.2g), %.1f ms on %d threads, peak RSS %.1f MB\n",
                pol.iterations, pol.converged ? "converged" : "NOT converged", pol.residual, pol.tolerance, pol.time_ms,
                pol.threads, j["peak_rss_mb"].get<double>());
    std::printf("over every start: mean optimal success probability %.4f, %.1f %% can reach the goal\n",
                j["mean_success_probability"].get<double>(), 100 * j["reachable_fraction"].get<double>());
    if (s) {
      std::printf("from (%.3f, %.3f) m, ori %d: optimal success probability %.6g\n", s->x, s->y, s->ori,
                  j["success_probability"].get<double>());
      const auto& gj = j["greedy"];
      std::printf("greedy plan along the most likely outcomes: %s, %zu actions, path probability %.4g\n",
                  gj["status"].get<std::string>().c_str(), gj["length"].get<std::size_t>(),
                  gj["success_probability"].get<double>());
      int k = 0;
      for (const auto& a : gj["actions"])
        std::printf("%3d %-5s part %2d roll %d  p %.3f  -> (%.3f, %.3f) m, ori %d\n", ++k,
                    a["type"].get<std::string>().c_str(), a["part"].get<int>(), a["gripper_roll"].get<int>(),
                    a["probability"].get<double>(), a["expected"]["x"].get<double>(), a["expected"]["y"].get<double>(),
                    a["expected"]["ori"].get<int>());
    }
    if (!out.empty()) std::printf("wrote %s\n", out.c_str());
  }
  return s && !(pol.valueAt(*s) > 0) ? 1 : 0;
}

}  // namespace pushgrasp::app
