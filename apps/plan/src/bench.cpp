#include "bench.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/planning/policy.hpp"

#ifdef PUSHGRASP_HAVE_OMPL
#include "ompl_baseline.hpp"
#endif

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace pushgrasp::app {

namespace {

struct Case {
  std::string name;
  core::ObjectPose start, goal;
};

// table IV: positions in cm, orientations as Fixed-XYZ degrees
std::vector<Case> paperCases() {
  return {{"case1", core::ObjectPose{0.20, 0.10, core::parseOrientation("180:0:60")},
           core::ObjectPose{0.10, 0.20, core::parseOrientation("0:-90:0")}},
          {"case2", core::ObjectPose{0.25, 0.12, core::parseOrientation("90:0:210")},
           core::ObjectPose{0.10, 0.20, core::parseOrientation("90:0:0")}}};
}

struct Run {
  bool solved = false;
  int targets = 0, tree = 0, path = 0;
  double time_ms = 0;
  double success_probability = -1;  // product of the plan's action probabilities (-1: n/a)
  double cpu_ms = -1;               // CPU time of the planning thread (-1: not measured)
};

// CPU time of the calling thread: unlike wall-clock time, it does not grow with the machine's load
double threadCpuMs() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

nlohmann::json stats(std::vector<double> v) {
  if (v.empty()) return {{"min", nullptr}, {"median", nullptr}, {"max", nullptr}};
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {{"min", v.front()}, {"median", med}, {"max", v.back()}};
}

nlohmann::json summarize(const std::string& cs, const std::string& planner, const std::string& mode,
                         const std::string& rule, const std::string& map, const std::vector<Run>& runs) {
  std::vector<double> targets, tree, path, failed_tree, times, cpu, sp;
  int ok = 0;
  for (const auto& r : runs) {
    times.push_back(r.time_ms);
    if (r.cpu_ms >= 0) cpu.push_back(r.cpu_ms);
    if (r.solved) {
      ++ok;
      targets.push_back(r.targets);
      tree.push_back(r.tree);
      path.push_back(r.path);
      if (r.success_probability >= 0) sp.push_back(r.success_probability);
    } else {
      failed_tree.push_back(r.tree);
    }
  }
  const auto t = stats(times);
  const auto c = stats(cpu);
  return {{"case", cs},
          {"planner", planner},
          {"mode", mode},
          {"rule", rule},
          {"map", map},
          {"runs", runs.size()},
          {"successes", ok},
          {"failures", static_cast<int>(runs.size()) - ok},
          {"targets", stats(targets)},
          {"tree_nodes", stats(tree)},
          {"path_nodes", stats(path)},
          {"failed_tree_nodes", stats(failed_tree)},
          {"success_probability", stats(sp)},
          {"time_ms", {{"median", t["median"]}, {"max", t["max"]}}},
          {"cpu_ms", {{"median", c["median"]}, {"max", c["max"]}}}};
}

}  // namespace

nlohmann::json runBench(const Resources& icub, const Resources& ubiq, const BenchOptions& o) {
  nlohmann::json results = nlohmann::json::array();
  const auto cases = paperCases();
  const bool push_mode = std::find(o.modes.begin(), o.modes.end(), planning::PlanMode::Push) != o.modes.end();
  const int planners = 2 * static_cast<int>(o.modes.size()) + (o.ompl && push_mode ? 1 : 0);
  core::Progress progress("bench", static_cast<std::int64_t>(o.maps.size()) * cases.size() *
                                       planners * o.runs,
                          o.progress);
#ifdef PUSHGRASP_HAVE_OMPL
  if (o.ompl) seedOmpl(o.seed);
#endif
  for (const auto& map : o.maps) {
    const Resources& res = map == "icub" ? icub : ubiq;
    // the service pushgrasp-plan serve runs: requests with the rule names it reads
    planning::PlanningService service = res.service();
    const core::ObjectClass cls = res.push->objectClass();
    for (const auto& cs : cases) {
      for (const planning::PlanMode mode : o.modes) {
        planning::PolicyParams pp = planning::loadPolicyParams(core::ConfigReader::load(res.config.planner_file));
        pp.unobserved = planning::UnobservedOutcomes::Loss;
        const double optimum = planning::solvePolicy(service.planner(cls), cs.goal, mode, pp).valueAt(cs.start);
        for (const std::string rule : {"paper", "ours"}) {
          // "paper": algorithm 5 as published, each node may be extended to the goal repeatedly;
          // "ours": the config's rule when it is not the paper's (else progress), goal_once on
          std::vector<Run> runs;
          for (int i = 0; i < o.runs; ++i) {
            planning::PlanRequest req;
            req.object = cls;
            req.start = cs.start;
            req.goal = cs.goal;
            req.mode = mode;
            req.rule = rule;
            req.seed = o.seed * 1000003ull + static_cast<std::uint64_t>(i);
            const double cpu0 = threadCpuMs();
            const auto plan = service.plan(req);
            const double cpu_ms = threadCpuMs() - cpu0;
            runs.push_back({plan.status == planning::PlanStatus::Solved, plan.targets,
                            static_cast<int>(plan.tree.size()), static_cast<int>(plan.path_nodes.size()),
                            plan.time_ms, plan.success_probability, cpu_ms});
            progress.advance();
          }
          results.push_back(summarize(cs.name, "pushgrasp", planning::modeName(mode), rule, map, runs));
          // the optimum under the same model beside the plans' probability (unobserved outcomes
          // read as `loss`: posterior means, the way a plan's probability counts its actions)
          nlohmann::json& row = results.back();
          row["optimum"] = optimum;
          const nlohmann::json& med = row["success_probability"]["median"];
          row["probability_over_optimum"] = optimum > 0 && !med.is_null() ? nlohmann::json(med.get<double>() / optimum)
                                                                          : nlohmann::json(nullptr);
        }
      }
#ifdef PUSHGRASP_HAVE_OMPL
      if (o.ompl && push_mode) {
        const planning::Planner& planner = service.planner(cls);
        std::vector<Run> runs;
        for (int i = 0; i < o.runs; ++i) {
          const double cpu0 = threadCpuMs();
          const auto r = omplSolve(planner, cs.start, cs.goal,
                                   o.seed * 1000003ull + static_cast<std::uint64_t>(i));
          const double cpu_ms = threadCpuMs() - cpu0;
          runs.push_back({r.solved, r.targets, r.tree_nodes, r.path_nodes, r.time_ms, -1, cpu_ms});
          progress.advance();
        }
        results.push_back(summarize(cs.name, "ompl_rrt", "push", "paper", map, runs));
      }
#endif
    }
  }
  progress.finish();
  return {{"results", results}};
}

std::string benchTable(const nlohmann::json& j) {
  // the paper's table IV (iCub map, SSL 3 x 3 x 10 cm, 200 runs)
  struct Paper {
    int succ, fail, t_max, t_min, t_med, n_max, n_min, n_med, p_max, p_min, p_med, f_max, f_min,
        f_med;
  };
  const Paper paper[2] = {{186, 14, 844, 2, 11, 18, 3, 5, 7, 3, 4, 21, 13, 15},
                          {159, 41, 972, 3, 36, 26, 4, 10, 8, 3, 5, 24, 11, 17}};
  std::ostringstream out;
  char buf[512];
  for (int c = 0; c < 2; ++c) {
    const std::string cs = c == 0 ? "case1" : "case2";
    std::vector<nlohmann::json> cols;
    for (const auto& r : j["results"])
      if (r["case"] == cs) cols.push_back(r);
    if (cols.empty()) continue;
    out << "\n" << cs << (c == 0 ? ": (20,10) cm (180,0,60) deg -> (10,20) cm (0,-90,0) deg\n"
                                 : ": (25,12) cm (90,0,210) deg -> (10,20) cm (90,0,0) deg\n");
    std::snprintf(buf, sizeof buf, "%-26s %8s", "", "paper");
    out << buf;
    for (const auto& col : cols) {
      const std::string head = col["map"].get<std::string>().substr(0, 4) + "/" +
                               (col["planner"] == "ompl_rrt" ? std::string("ompl")
                                                             : col["mode"].get<std::string>().substr(0, 3) + "/" +
                                                                   col["rule"].get<std::string>());
      std::snprintf(buf, sizeof buf, " %15s", head.c_str());
      out << buf;
    }
    out << "\n";
    auto num = [](const nlohmann::json& v) {
      char b[32];
      if (v.is_null()) return std::string("-");
      std::snprintf(b, sizeof b, "%.4g", v.get<double>());
      return std::string(b);
    };
    auto row = [&](const char* label, int p, auto get) {
      std::snprintf(buf, sizeof buf, "%-26s %8s", label, p < 0 ? "-" : std::to_string(p).c_str());
      out << buf;
      for (const auto& col : cols) {
        std::snprintf(buf, sizeof buf, " %15s", num(get(col)).c_str());
        out << buf;
      }
      out << "\n";
    };
    const Paper& P = paper[c];
    row("#runs", 200, [](const nlohmann::json& r) { return r["runs"]; });
    row("#successes", P.succ, [](const nlohmann::json& r) { return r["successes"]; });
    row("#failures", P.fail, [](const nlohmann::json& r) { return r["failures"]; });
    const char* keys[4] = {"targets", "tree_nodes", "path_nodes", "failed_tree_nodes"};
    const char* labels[4] = {"targets (success)", "RRT nodes (success)", "path nodes (success)",
                             "RRT nodes (failed)"};
    const int pv[4][3] = {{P.t_max, P.t_min, P.t_med}, {P.n_max, P.n_min, P.n_med},
                          {P.p_max, P.p_min, P.p_med}, {P.f_max, P.f_min, P.f_med}};
    const char* which[3] = {"max", "min", "median"};
    for (int k = 0; k < 4; ++k)
      for (int w = 0; w < 3; ++w) {
        const std::string label = std::string(labels[k]) + " " + which[w];
        const std::string key = keys[k], sub = which[w];
        row(label.c_str(), pv[k][w],
            [&](const nlohmann::json& r) { return r[key][sub]; });
      }
    row("plan success prob. median", -1,
        [](const nlohmann::json& r) { return r["success_probability"]["median"]; });
    row("optimum (policy, loss)", -1,
        [](const nlohmann::json& r) { return r.contains("optimum") ? r["optimum"] : nlohmann::json(nullptr); });
    row("plan prob. / optimum", -1, [](const nlohmann::json& r) {
      return r.contains("probability_over_optimum") ? r["probability_over_optimum"] : nlohmann::json(nullptr);
    });
    row("time ms median", -1, [](const nlohmann::json& r) { return r["time_ms"]["median"]; });
    row("time ms max", -1, [](const nlohmann::json& r) { return r["time_ms"]["max"]; });
    row("CPU ms median", -1, [](const nlohmann::json& r) { return r["cpu_ms"]["median"]; });
  }
  return out.str();
}

}  // namespace pushgrasp::app
