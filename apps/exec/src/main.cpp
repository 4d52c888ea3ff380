// pushgrasp-exec: the executor. Takes tasks, asks the planner, executes every action in a world
// (libs/execution), observes, replans when the object drifts, reports everything on LCM.
#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/kinematic_arm.hpp"
#include "pushgrasp/execution/plan_source.hpp"
#include "pushgrasp/execution/point_world.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/task_t.hpp"

#include <CLI/CLI.hpp>
#include <lcm/eventlog.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <set>
#include <cstring>

using namespace pushgrasp;
namespace fs = std::filesystem;

namespace {

/// Append-only experience file: an LCM log of PUSHGRASP_ACTION_OUTCOME events, flushed per
/// outcome so nothing is lost when a process dies (pushgrasp-learn experience reads it).
class ExperienceLog {
 public:
  explicit ExperienceLog(const fs::path& file) {
    if (file.empty()) return;
    if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
    log_ = lcm_eventlog_create(file.c_str(), "a");
    if (!log_) throw std::invalid_argument("cannot append to the experience file " + file.string());
  }
  ~ExperienceLog() {
    if (log_) lcm_eventlog_destroy(log_);
  }
  void write(const pushgrasp::action_outcome_t& m) {
    if (!log_) return;
    std::string bytes(static_cast<std::size_t>(m.getEncodedSize()), '\0');
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm_eventlog_event_t ev{};
    ev.timestamp = m.utime;
    ev.channel = const_cast<char*>(messaging::kChannelActionOutcome);
    ev.channellen = static_cast<int32_t>(std::strlen(messaging::kChannelActionOutcome));
    ev.datalen = static_cast<int32_t>(bytes.size());
    ev.data = bytes.data();
    lcm_eventlog_write_event(log_, &ev);
    std::fflush(log_->f);
  }

 private:
  lcm_eventlog_t* log_ = nullptr;
};

struct Common {
  std::string config = core::defaultConfigPath().string();
  std::string lcm_url = messaging::defaultLcmUrl();
  std::string engine = "bullet";
};

fs::path executorFile(const core::Config& cfg) { return cfg.file.parent_path() / "executor.yaml"; }

exec::ExecSettings loadSettings(const core::Config& cfg) {
  exec::ExecSettings s = fs::exists(executorFile(cfg)) ? exec::loadExecSettings(executorFile(cfg)) : exec::ExecSettings{};
  s.push_length_m = cfg.table.push_length_m;
  return s;
}

void checkOnTable(const core::TableConfig& table, const core::ObjectPose& p, const std::string& what) {
  if (p.x < 0 || p.y < 0 || p.x > table.size_x_m || p.y > table.size_y_m)
    throw std::invalid_argument(what + " (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                                ") m is off the " + std::to_string(table.size_x_m) + " x " +
                                std::to_string(table.size_y_m) + " m table");
}

std::unique_ptr<exec::KinematicArm> makeArm(const core::Config& cfg, bool enabled) {
  if (!enabled) return nullptr;
  return std::make_unique<exec::KinematicArm>(kinematics::loadRobot(cfg.robot_file, cfg.table));
}

/// Models and map for an in-process planner.
struct LocalModels {
  reachability::ReachMap map;
  std::map<core::ObjectClass, learning::PushModel> push;
  std::map<core::ObjectClass, learning::GraspModel> grasp;
};

LocalModels loadLocal(const core::Config& cfg, const std::string& map_file, const std::string& model_file,
                      core::ObjectClass cls) {
  LocalModels m;
  const fs::path mp = map_file.empty() ? cfg.map_file : fs::path(map_file);
  if (!fs::exists(mp)) throw std::invalid_argument("no map at " + mp.string() + " (make it with: pushgrasp-reach build)");
  m.map = messaging::loadReachMap(mp);
  const fs::path mf = model_file.empty() ? cfg.model_dir / (core::className(cls) + ".pgmodel") : fs::path(model_file);
  if (!fs::exists(mf))
    throw std::invalid_argument("no model at " + mf.string() + " (make it with: pushgrasp-learn all)");
  m.push.emplace(cls, messaging::loadPushModel(mf));
  try {
    m.grasp.emplace(cls, messaging::loadGraspModel(mf));
  } catch (const std::invalid_argument&) {
    // push-only model file: grasp and mixed modes will say so
  }
  return m;
}

nlohmann::json resultJson(const exec::TaskResult& r) {
  return {{"reached", r.reached},
          {"message", r.message},
          {"actions", r.actions},
          {"replans", r.replans},
          {"final", {{"x", r.final_pose.x}, {"y", r.final_pose.y}, {"ori", r.final_pose.ori}}},
          {"distance", r.distance},
          {"planned_probability", r.planned_probability}};
}

// --- serve -------------------------------------------------------------------------------------

int serve(const Common& c, const std::string& experience, bool arm_enabled) {
  const core::Config cfg = core::loadConfig(c.config);
  const exec::ExecSettings settings = loadSettings(cfg);
  const physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  ExperienceLog log(experience.empty() ? cfg.data_dir / "experience.lcmlog" : fs::path(experience));
  auto arm = makeArm(cfg, arm_enabled);
  messaging::logToStderr("pushgrasp-exec");
  messaging::Bus bus(c.lcm_url);
  messaging::Heartbeat heartbeat(bus, "pushgrasp-exec");
  messaging::installStopHandlers();

  std::deque<exec::TaskSpec> queue;
  std::set<std::int64_t> seen_tasks;  // a task sent twice (UDP can drop, clients resend) runs once
  bus.subscribe<pushgrasp::task_t>(messaging::kChannelTask, [&](const pushgrasp::task_t& m) {
    if (seen_tasks.count(m.task_id)) return;
    exec::TaskSpec t = exec::taskFromMsg(m);
    if (m.engine.empty()) t.engine = physics::engineFromName(c.engine);
    checkOnTable(cfg.table, t.start, "start");
    checkOnTable(cfg.table, t.goal, "goal");
    spdlog::info("task {} queued: ({:.3f}, {:.3f}, {}) -> ({:.3f}, {:.3f}, {})", t.task_id, t.start.x, t.start.y,
                 t.start.ori, t.goal.x, t.goal.y, t.goal.ori);
    seen_tasks.insert(t.task_id);
    queue.push_back(std::move(t));
  });
  std::int64_t current_task = 0;
  exec::LcmPlanSource planner(bus, heartbeat, settings.plan_timeout_s, settings.plan_retries,
                              [&](const std::string& msg) {
                                pushgrasp::exec_status_t s{};
                                s.utime = messaging::nowUtime();
                                s.task_id = current_task;
                                s.state = "planning";
                                s.message = msg;
                                bus.publish(messaging::kChannelExecStatus, s);
                              });
  exec::ExecEvents events;
  events.status = [&](const pushgrasp::exec_status_t& s) {
    bus.publish(messaging::kChannelExecStatus, s);
    heartbeat.tick("busy");
    spdlog::info("task {}: {} - {}", s.task_id, s.state, s.message);
  };
  events.outcome = [&](const pushgrasp::action_outcome_t& o) {
    log.write(o);
    bus.publish(messaging::kChannelActionOutcome, o);
  };
  events.state = [&](const pushgrasp::object_state_t& s) { bus.publish(messaging::kChannelObjectState, s); };
  events.trajectory = [&](const pushgrasp::joint_trajectory_t& t) {
    bus.publish(messaging::kChannelJointTrajectory, t);
  };

  exec::PointWorld world(cfg.table, learner, settings.noise);
  spdlog::info("pushgrasp-exec serving on {} (world {}, engine {})", bus.url(), world.name(), c.engine);
  while (!messaging::stopRequested()) {
    heartbeat.tick("idle");
    bus.handle(100);
    while (!queue.empty() && !messaging::stopRequested()) {
      const exec::TaskSpec t = queue.front();
      queue.pop_front();
      current_task = t.task_id;
      try {
        exec::runTask(t, settings, world, planner, events, arm.get());
      } catch (const std::exception& e) {
        spdlog::warn("task {} failed: {}", t.task_id, e.what());
        pushgrasp::exec_status_t s{};
        s.utime = messaging::nowUtime();
        s.task_id = t.task_id;
        s.state = "failed";
        s.message = e.what();
        bus.publish(messaging::kChannelExecStatus, s);
      }
    }
  }
  heartbeat.tick("stopping", true);
  spdlog::info("pushgrasp-exec stopped");
  return 0;
}

// --- run ---------------------------------------------------------------------------------------

struct RunArgs {
  std::string start, goal, object = "SSL", dims, mode = "push", rule = "paper", map, model, experience;
  std::uint64_t seed = 1;
  bool no_replan = false, local = false, json = false, arm = true;
};

core::ObjectSpec objectFor(const core::Config& cfg, const std::string& cls, const std::string& dims) {
  if (dims.empty()) return cfg.object(core::classFromName(cls));
  const std::vector<double> d = core::parseNumbers(dims, "--dims");
  if (d.size() != 3) throw std::invalid_argument("--dims takes three sides in metres, got '" + dims + "'");
  core::ObjectSpec s;
  s.dims = core::canonicalDims(d[0], d[1], d[2]);
  s.cls = core::classify(s.dims);
  s.name = "custom " + core::className(s.cls);
  s.mass_kg = cfg.object(s.cls).mass_kg;
  s.friction = cfg.object(s.cls).friction;
  return s;
}

int run(const Common& c, const RunArgs& a) {
  const core::Config cfg = core::loadConfig(c.config);
  const exec::ExecSettings settings = loadSettings(cfg);
  const physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  exec::TaskSpec t;
  t.task_id = 1;
  t.seed = a.seed;
  t.object = objectFor(cfg, a.object, a.dims);
  t.start = core::parsePose(a.start);
  t.goal = core::parsePose(a.goal);
  checkOnTable(cfg.table, t.start, "start");
  checkOnTable(cfg.table, t.goal, "goal");
  t.mode = a.mode;
  planning::parseMode(t.mode);
  t.rule = a.rule;
  exec::ruleFromName(t.rule);
  t.replanning = !a.no_replan;
  t.engine = physics::engineFromName(c.engine);

  exec::ExecEvents events;
  events.status = [&](const pushgrasp::exec_status_t& s) {
    if (!a.json)
      std::printf("[%-10s] %s  (%d actions, %d replans, %.3f m to go)\n", s.state.c_str(), s.message.c_str(),
                  s.actions_done, s.replans, s.distance);
  };
  std::unique_ptr<exec::PlanSource> source;
  std::unique_ptr<messaging::Bus> bus;
  std::unique_ptr<messaging::Heartbeat> hb;
  LocalModels local;
  if (a.local) {
    local = loadLocal(cfg, a.map, a.model, t.object.cls);
    source = std::make_unique<exec::LocalPlanSource>(cfg, local.map, local.push, local.grasp,
                                                     planning::loadPlannerParams(cfg.planner_file));
  } else {
    bus = std::make_unique<messaging::Bus>(c.lcm_url);
    hb = std::make_unique<messaging::Heartbeat>(*bus, "pushgrasp-exec");
    source = std::make_unique<exec::LcmPlanSource>(*bus, *hb, settings.plan_timeout_s, settings.plan_retries,
                                                   [&](const std::string& m) {
                                                     if (!a.json) std::printf("[planning  ] %s\n", m.c_str());
                                                   });
    events.outcome = [&](const pushgrasp::action_outcome_t& o) { bus->publish(messaging::kChannelActionOutcome, o); };
    events.state = [&](const pushgrasp::object_state_t& s) { bus->publish(messaging::kChannelObjectState, s); };
    events.trajectory = [&](const pushgrasp::joint_trajectory_t& tr) { bus->publish(messaging::kChannelJointTrajectory, tr); };
    auto status = events.status;
    events.status = [&, status](const pushgrasp::exec_status_t& s) {
      bus->publish(messaging::kChannelExecStatus, s);
      status(s);
    };
  }
  ExperienceLog log(a.experience);
  if (!a.experience.empty()) {
    auto outcome = events.outcome;
    events.outcome = [&, outcome](const pushgrasp::action_outcome_t& o) {
      log.write(o);
      if (outcome) outcome(o);
    };
  }
  auto arm = makeArm(cfg, a.arm && !a.local);
  exec::PointWorld world(cfg.table, learner, settings.noise);
  const exec::TaskResult r = exec::runTask(t, settings, world, *source, events, arm.get());
  if (a.json) std::cout << resultJson(r).dump(2) << "\n";
  return r.reached ? 0 : 1;
}

// --- bench -------------------------------------------------------------------------------------

int bench(const Common& c, int runs, bool json, const std::string& map, const std::string& model, std::uint64_t seed,
          bool verbose, const std::string& modes_arg) {
  std::vector<std::string> modes;
  for (std::size_t b = 0; b <= modes_arg.size();) {
    const std::size_t e = std::min(modes_arg.find(',', b), modes_arg.size());
    modes.push_back(modes_arg.substr(b, e - b));
    planning::parseMode(modes.back());  // validates
    b = e + 1;
  }
  const core::Config cfg = core::loadConfig(c.config);
  exec::ExecSettings settings = loadSettings(cfg);
  const physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  const core::ObjectSpec ssl = cfg.object(core::ObjectClass::SSL);
  LocalModels local = loadLocal(cfg, map, model, ssl.cls);
  exec::LocalPlanSource source(cfg, local.map, local.push, local.grasp, planning::loadPlannerParams(cfg.planner_file));
  exec::PointWorld world(cfg.table, learner, settings.noise);

  // table IV's two cases, and 50 random tasks with a fixed seed
  struct Case {
    core::ObjectPose start, goal;
  };
  std::vector<Case> table4 = {{{0.20, 0.10, core::parseOrientation("180:0:60")}, {0.10, 0.20, core::parseOrientation("0:-90:0")}},
                              {{0.25, 0.12, core::parseOrientation("90:0:210")}, {0.10, 0.20, core::parseOrientation("90:0:0")}}};
  std::vector<Case> random50;
  std::mt19937_64 rng(seed);
  const auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  // move a lying box (one of the X and Y reference axes up or down) to another place and yaw on
  // the same face: pushes topple a box that stands on its end and seldom turn one face up
  // exactly, so a random face change would mostly test luck
  while (random50.size() < 50) {
    static const int groups[4] = {1, 2, 4, 5};
    const int g = 12 * groups[rng() % 4];
    Case k{{0.05 + 0.20 * u(), 0.05 + 0.20 * u(), g + static_cast<int>(rng() % 12)},
           {0.05 + 0.20 * u(), 0.05 + 0.20 * u(), g + static_cast<int>(rng() % 12)}};
    if (core::poseDistance(k.start, k.goal) > 0.06) random50.push_back(k);
  }

  nlohmann::json results = nlohmann::json::array();
  if (!json) std::printf("%-9s %-6s %-6s %-10s %5s %8s %8s %12s %12s %10s\n", "tasks", "mode", "rule", "replanning",
                         "runs", "reached", "rate", "mean_actions", "mean_replans", "planned_p");
  for (const std::string set : {"table4", "random50"}) {
    const std::vector<Case>& cases = set == "table4" ? table4 : random50;
    const int per_case = set == "table4" ? runs : 1;
    for (const std::string& mode : modes)
    for (const std::string rule : {"paper", "ours"}) {
      for (bool replanning : {true, false}) {
        int total = 0, reached = 0;
        double actions = 0, replans = 0, planned = 0;
        core::Progress progress(set + " " + mode + " " + rule + (replanning ? " replan" : " open-loop"),
                                static_cast<std::int64_t>(cases.size()) * per_case, !json);
        for (std::size_t ci = 0; ci < cases.size(); ++ci) {
          for (int k = 0; k < per_case; ++k) {
            exec::TaskSpec t;
            t.task_id = static_cast<std::int64_t>(ci * 1000 + k + 1);
            t.seed = seed + 104729u * (ci * 1000 + k);
            t.object = ssl;
            t.start = cases[ci].start;
            t.goal = cases[ci].goal;
            t.rule = rule;
            t.mode = mode;
            t.replanning = replanning;
            t.engine = physics::engineFromName(c.engine);
            const exec::TaskResult r = exec::runTask(t, settings, world, source, {}, nullptr);
            if (!r.reached && verbose)
              std::fprintf(stderr, "%s %s %s %s task %lld (%.3f, %.3f, %d) -> (%.3f, %.3f, %d): %s\n", set.c_str(),
                           mode.c_str(), rule.c_str(), replanning ? "replan" : "open-loop", static_cast<long long>(t.task_id),
                           t.start.x, t.start.y, t.start.ori, t.goal.x, t.goal.y, t.goal.ori, r.message.c_str());
            ++total;
            reached += r.reached;
            actions += r.actions;
            replans += r.replans;
            planned += r.planned_probability;
            progress.advance();
          }
        }
        progress.finish();
        const double rate = total ? static_cast<double>(reached) / total : 0;
        results.push_back({{"tasks", set}, {"mode", mode}, {"rule", rule}, {"replanning", replanning}, {"runs", total},
                           {"reached", reached}, {"success_rate", rate}, {"mean_actions", actions / total},
                           {"mean_replans", replans / total}, {"mean_planned_probability", planned / total}});
        if (!json)
          std::printf("%-9s %-6s %-6s %-10s %5d %8d %7.1f%% %12.2f %12.2f %10.3f\n", set.c_str(), mode.c_str(), rule.c_str(),
                      replanning ? "yes" : "no", total, reached, 100 * rate, actions / total, replans / total,
                      planned / total);
      }
    }
  }
  if (json) std::cout << nlohmann::json{{"results", results}}.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return core::guardedMain([&]() -> int {
    CLI::App app{"pushgrasp-exec: the physics-simulated robot that executes push and grasp plans"};
    app.footer(
        "Examples:\n"
        "  pushgrasp-exec serve                       # take tasks on PUSHGRASP_TASK, plan over LCM\n"
        "  pushgrasp-exec run --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --local\n"
        "  pushgrasp-exec run --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --local --mode mixed --rule ours\n"
        "                                             # pushes and grasps: what reaches case 1 on the iCub\n"
        "  pushgrasp-exec bench --runs 20 --json      # executed success rate, table IV + 50 random tasks,\n"
        "                                             # push-only and mixed, both rules, with and without replanning\n"
        "Poses are X,Y,ORI: metres in the table frame (origin at a table corner) and an orientation\n"
        "index 0..71 or alpha:beta:gamma in degrees (paper table II).");
    Common c;
    app.add_option("--config", c.config, "top-level config file")->capture_default_str();
    app.add_option("--lcm-url", c.lcm_url, "LCM URL (ttl=0 only)")->capture_default_str();
    app.add_option("--engine", c.engine, "physics engine of the simulated robot: bullet or ode")->capture_default_str();
    app.require_subcommand(1);

    auto* s = app.add_subcommand("serve", "execute tasks from PUSHGRASP_TASK until SIGINT/SIGTERM");
    std::string experience;
    bool no_arm = false;
    s->add_option("--experience", experience, "append outcomes to this LCM log (default <data_dir>/experience.lcmlog)");
    s->add_flag("--no-arm", no_arm, "do not solve and publish arm joint trajectories");

    auto* r = app.add_subcommand("run", "execute one task given on the command line");
    RunArgs ra;
    r->add_option("--start", ra.start, "start pose X,Y,ORI")->required();
    r->add_option("--goal", ra.goal, "goal pose X,Y,ORI")->required();
    r->add_option("--object", ra.object, "object class (an example object of config/objects.yaml)")->capture_default_str();
    r->add_option("--dims", ra.dims, "object sides in metres a,b,c (instead of --object)");
    r->add_option("--mode", ra.mode, "push, grasp or mixed")->capture_default_str();
    r->add_option("--rule", ra.rule, "planner action rule: paper or ours")->capture_default_str();
    r->add_option("--seed", ra.seed, "seed of planning, sensing and simulation")->capture_default_str();
    r->add_flag("--no-replan", ra.no_replan, "execute the first plan open-loop");
    r->add_flag("--local", ra.local, "plan in this process (map and model files) instead of over LCM");
    r->add_option("--map", ra.map, "reach map for --local (default: config's map_file)");
    r->add_option("--model", ra.model, "model file for --local (default: <model_dir>/<CLASS>.pgmodel)");
    r->add_option("--experience", ra.experience, "append outcomes to this LCM log");
    r->add_flag("--json", ra.json, "print the result as JSON");

    auto* b = app.add_subcommand("bench", "executed success rate: table IV's cases and 50 random tasks");
    int runs = 20;
    bool bjson = false;
    std::string bmap, bmodel;
    std::uint64_t bseed = 1;
    b->add_option("--runs", runs, "runs per table IV case")->capture_default_str()->check(CLI::Range(1, 100000));
    b->add_option("--map", bmap, "reach map (default: config's map_file)");
    b->add_option("--model", bmodel, "SSL model (default: <model_dir>/SSL.pgmodel)");
    b->add_option("--seed", bseed, "seed")->capture_default_str();
    b->add_flag("--json", bjson, "print JSON");
    bool bverbose = false;
    std::string bmode = "push,mixed";
    b->add_option("--mode", bmode, "planner modes to compare, comma-separated: push, grasp, mixed")->capture_default_str();
    b->add_flag("--failures", bverbose, "print every task that did not reach its goal, with the reason");

    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      throw std::invalid_argument(e.what());
    }
    physics::engineFromName(c.engine);
    if (s->parsed()) return serve(c, experience, !no_arm);
    if (r->parsed()) return run(c, ra);
    return bench(c, runs, bjson, bmap, bmodel, bseed, bverbose, bmode);
  });
}
