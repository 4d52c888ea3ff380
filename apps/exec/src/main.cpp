// pushgrasp-exec: the executor. Takes tasks, asks the planner, executes every action in a world
// (libs/execution), observes, replans when the object drifts, reports everything on LCM.
#include "bench.hpp"
#include "bench_learning_cli.hpp"

#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/kinematic_arm.hpp"
#include "pushgrasp/execution/plan_source.hpp"
#include "pushgrasp/execution/point_world.hpp"
#include "pushgrasp/execution/policy_source.hpp"
#include "pushgrasp/execution/worlds.hpp"

#include "pushgrasp/app/cli.hpp"
#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/messaging/log_file.hpp"
#include "pushgrasp/messaging/task_claims.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/planning/policy.hpp"
#include "pushgrasp/task_t.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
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

/// Append-only experience file: an LCM log of PUSHGRASP_ACTION_OUTCOME events, one whole event
/// per outcome (messaging::LogAppender), so nothing is lost or half-written when a process dies
/// (pushgrasp-learn experience reads it). A write that fails is logged and the run goes on.
class ExperienceLog {
 public:
  explicit ExperienceLog(const fs::path& file) {
    if (!file.empty()) log_ = std::make_unique<messaging::LogAppender>(file);
  }
  void write(const pushgrasp::action_outcome_t& m) {
    if (!log_) return;
    messaging::LogEvent ev;
    ev.timestamp = m.utime;
    ev.channel = messaging::kChannelActionOutcome;
    ev.data.assign(static_cast<std::size_t>(m.getEncodedSize()), '\0');
    m.encode(ev.data.data(), 0, static_cast<int>(ev.data.size()));
    try {
      log_->append(std::move(ev));
    } catch (const std::exception& e) {
      spdlog::warn("experience not recorded: {}", e.what());
    }
  }

 private:
  std::unique_ptr<messaging::LogAppender> log_;
};

struct Common {
  std::string config = core::defaultConfigPath().string();
  std::string lcm_url = messaging::defaultLcmUrl();
  std::string engine = "bullet";
  std::string world = "point";
};

exec::ExecSettings loadSettings(const core::Config& cfg) { return exec::execSettingsOf(cfg); }

/// Empty when `p` lies on the table, else "(0.500, 0.100) m is off the 0.300 x 0.300 m table".
std::string offTable(const core::TableConfig& table, const core::ObjectPose& p) {
  if (p.x >= 0 && p.y >= 0 && p.x <= table.size_x_m && p.y <= table.size_y_m) return "";
  char where[160];
  std::snprintf(where, sizeof where, "(%.3f, %.3f) m is off the %.3f x %.3f m table", p.x, p.y, table.size_x_m,
                table.size_y_m);
  return where;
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
                      core::ObjectClass cls, bool allow_map_mismatch) {
  LocalModels m;
  const fs::path mp = map_file.empty() ? cfg.map_file : fs::path(map_file);
  if (!fs::exists(mp)) throw std::invalid_argument(core::missingMapMessage(mp));
  m.map = messaging::loadReachMap(mp);
  if (const std::string bad = reachability::gridMismatch(m.map, cfg.table); !bad.empty())
    throw std::invalid_argument(mp.string() + ": " + bad);
  if (const std::string w = reachability::checkMapRobot(m.map, cfg, mp.string(), allow_map_mismatch); !w.empty())
    std::fprintf(stderr, "warning: %s (used anyway: --allow-map-mismatch)\n", w.c_str());
  const fs::path mf = model_file.empty() ? core::modelFile(cfg, cls) : fs::path(model_file);
  if (!fs::exists(mf)) throw std::invalid_argument(core::missingModelMessage(mf, cls));
  m.push.emplace(cls, messaging::loadPushModel(mf));
  try {
    m.grasp.emplace(cls, messaging::loadGraspModel(mf));
  } catch (const std::invalid_argument&) {
    // push-only model file: grasp and mixed modes will say so
  }
  return m;
}

/// The map and the models of every class with a model file in model_dir (serve's policy).
LocalModels loadAllLocal(const core::Config& cfg) {
  LocalModels m;
  for (const core::ObjectSpec& o : cfg.objects) {
    if (!fs::exists(core::modelFile(cfg, o.cls))) continue;
    LocalModels one = loadLocal(cfg, cfg.map_file.string(), "", o.cls, false);
    if (m.push.empty()) m.map = std::move(one.map);
    m.push.insert(one.push.begin(), one.push.end());
    m.grasp.insert(one.grasp.begin(), one.grasp.end());
  }
  if (m.push.empty())
    throw std::invalid_argument("--planner policy: no model in " + cfg.model_dir.string() + " (make them with: pushgrasp-learn all)");
  return m;
}

/// The optimal policy as the plan source, over `m` (which must outlive it), with the policies
/// of `files` (.pgpolicy) for their goals; others are solved on first use.
std::unique_ptr<exec::PolicyPlanSource> makePolicySource(const core::Config& cfg, const LocalModels& m,
                                                         const std::vector<std::string>& files,
                                                         std::function<void()> tick = {}) {
  const core::ConfigReader yaml = core::ConfigReader::load(cfg.planner_file);
  auto source = std::make_unique<exec::PolicyPlanSource>(cfg, m.map, m.push, m.grasp, planning::loadPlannerConfig(yaml),
                                                         planning::loadPolicyParams(yaml), std::move(tick));
  for (const std::string& f : files) {
    try {
      source->usePolicy(messaging::loadPolicy(f));
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      throw std::invalid_argument(what.rfind(f, 0) == 0 ? what : f + ": " + what);
    }
  }
  return source;
}

nlohmann::json poseJson(const core::ObjectPose& p) { return {{"x", p.x}, {"y", p.y}, {"ori", p.ori}}; }

nlohmann::json resultJson(const exec::TaskResult& r) {
  nlohmann::json executed = nlohmann::json::array();
  for (const exec::ExecutedAction& a : r.executed) {
    nlohmann::json j = {{"type", a.kind == planning::ActionKind::Push ? "push" : "grasp"},
                        {"part", a.part},
                        {"gripper_roll", a.gripper_roll},
                        {"before", poseJson(a.before)},
                        {"expected", poseJson(a.expected)},
                        {"observed", poseJson(a.observed)},
                        {"on_table", a.on_table}};
    if (a.kind != planning::ActionKind::Push) j["grasped"] = a.grasped;
    executed.push_back(std::move(j));
  }
  return {{"reached", r.reached},
          {"message", r.message},
          {"actions", r.actions},
          {"executed", executed},
          {"replans", r.replans},
          {"final", {{"x", r.final_pose.x}, {"y", r.final_pose.y}, {"ori", r.final_pose.ori}}},
          {"distance", r.distance},
          {"planned_probability", r.planned_probability}};
}

// --- serve -------------------------------------------------------------------------------------

struct ServeArgs {
  std::string experience, planner = "rrt";
  std::vector<std::string> policies;
  bool no_arm = false;
};

int serve(const Common& c, const ServeArgs& a) {
  const std::string& experience = a.experience;
  const bool arm_enabled = !a.no_arm;
  const exec::PlannerKind kind = exec::parsePlannerKind(a.planner);
  if (!a.policies.empty() && kind != exec::PlannerKind::Policy)
    throw std::invalid_argument("--policy FILE is for --planner policy");
  const core::Config cfg = core::loadConfig(c.config);
  const exec::ExecSettings settings = loadSettings(cfg);
  const physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  ExperienceLog log(experience.empty() ? cfg.data_dir / "experience.lcmlog" : fs::path(experience));
  auto arm = makeArm(cfg, arm_enabled);
  messaging::logToStderr("pushgrasp-exec");
  messaging::Bus bus(c.lcm_url);
  messaging::Heartbeat heartbeat(bus, "pushgrasp-exec");
  messaging::installStopHandlers();

  // tasks wait here until their claim window has passed (one executor per task id on a bus)
  struct Queued {
    exec::TaskSpec task;
    std::chrono::steady_clock::time_point ready;
  };
  std::deque<Queued> queue;
  messaging::TaskClaims claims(messaging::executorId());
  const auto refuse = [&](std::int64_t task_id, const std::string& why) {
    pushgrasp::exec_status_t s{};
    s.utime = messaging::nowUtime();
    s.task_id = task_id;
    s.state = "failed";
    s.message = why;
    s.executor = claims.me();
    bus.publish(messaging::kChannelExecStatus, s);
    spdlog::warn("task {} refused: {}", task_id, why);
  };
  bus.subscribe<pushgrasp::task_t>(messaging::kChannelTask, [&](const pushgrasp::task_t& m) {
    // a task sent twice (UDP can drop, clients resend) runs once; a holder re-asserts its claim
    const std::string holder = claims.holder(m.task_id);
    if (holder == claims.me()) {
      bus.publish(messaging::kChannelExecStatus, claims.claimMsg(m.task_id));
      return;
    }
    if (!holder.empty()) {
      bus.publish(messaging::kChannelExecStatus, claims.takenMsg(m.task_id));
      return;
    }
    if (queue.size() >= exec::kMaxQueuedTasks) {
      refuse(m.task_id, "executor busy: " + std::to_string(queue.size()) + " tasks are waiting");
      return;
    }
    exec::TaskSpec t;
    try {
      t = exec::taskFromMsg(m);
      if (m.engine.empty()) t.engine = physics::engineFromName(c.engine);
      for (const auto& [what, pose] : {std::pair{"start ", t.start}, std::pair{"goal ", t.goal}})
        if (const std::string off = offTable(cfg.table, pose); !off.empty()) throw std::invalid_argument(what + off);
    } catch (const std::invalid_argument& e) {
      refuse(m.task_id, std::string("refused: ") + e.what());  // the sender sees why
      throw;                                                    // and the bus counts it
    }
    claims.task(t.task_id, messaging::nowUtime());
    spdlog::info("task {} queued: ({:.3f}, {:.3f}, {}) -> ({:.3f}, {:.3f}, {})", t.task_id, t.start.x, t.start.y,
                 t.start.ori, t.goal.x, t.goal.y, t.goal.ori);
    bus.publish(messaging::kChannelExecStatus, claims.claimMsg(t.task_id));
    queue.push_back({std::move(t), std::chrono::steady_clock::now() + messaging::kClaimWindow});
  });
  bus.subscribe<pushgrasp::exec_status_t>(messaging::kChannelExecStatus, [&](const pushgrasp::exec_status_t& s) {
    if (s.state != "claimed" || s.executor.empty()) return;
    switch (claims.heard(s.task_id, {s.utime, s.executor})) {
      case messaging::TaskClaims::OnClaim::Lost: {
        const auto it = std::find_if(queue.begin(), queue.end(), [&](const Queued& q) { return q.task.task_id == s.task_id; });
        if (it != queue.end()) queue.erase(it);
        bus.publish(messaging::kChannelExecStatus, claims.takenMsg(s.task_id));
        spdlog::info("task {} taken by {}", s.task_id, s.executor);
        break;
      }
      case messaging::TaskClaims::OnClaim::Reassert:
        bus.publish(messaging::kChannelExecStatus, claims.claimMsg(s.task_id));
        break;
      case messaging::TaskClaims::OnClaim::Nothing: break;
    }
  });
  std::int64_t current_task = 0;
  exec::LcmPlanSource planner(bus, heartbeat, settings.plan_timeout_s, settings.plan_retries,
                              [&](const std::string& msg) {
                                pushgrasp::exec_status_t s{};
                                s.utime = messaging::nowUtime();
                                s.task_id = current_task;
                                s.state = "planning";
                                s.message = msg;
                                s.executor = claims.me();
                                bus.publish(messaging::kChannelExecStatus, s);
                              });
  // --planner policy: the policies are solved here, from the config's map and models
  LocalModels local;
  std::unique_ptr<exec::PolicyPlanSource> policy;
  if (kind == exec::PlannerKind::Policy) {
    local = loadAllLocal(cfg);
    policy = makePolicySource(cfg, local, a.policies, [&] { heartbeat.tick("busy"); });
  }
  exec::PlanSource& source = policy ? static_cast<exec::PlanSource&>(*policy) : planner;
  exec::ExecEvents events;
  events.status = [&](const pushgrasp::exec_status_t& status) {
    pushgrasp::exec_status_t s = status;
    s.executor = claims.me();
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

  exec::WorldSetup ws = exec::makeWorld(exec::worldFromName(c.world), cfg, learner, settings, &bus,
                                        [&] { heartbeat.tick("busy"); });
  spdlog::info("pushgrasp-exec serving on {} (world {}, engine {}, planner {})", bus.url(), ws.world->name(), c.engine,
               a.planner);
  while (!messaging::stopRequested()) {
    heartbeat.tick("idle");
    bus.handle(100);
    while (!queue.empty() && !messaging::stopRequested() && queue.front().ready <= std::chrono::steady_clock::now()) {
      const exec::TaskSpec t = queue.front().task;
      queue.pop_front();
      if (!claims.mine(t.task_id)) continue;  // an earlier claim was heard meanwhile
      current_task = t.task_id;
      try {
        exec::runTask(t, settings, *ws.world, source, events, arm.get(), ws.motions.get());
      } catch (const std::exception& e) {
        spdlog::warn("task {} failed: {}", t.task_id, e.what());
        pushgrasp::exec_status_t s{};
        s.utime = messaging::nowUtime();
        s.task_id = t.task_id;
        s.state = "failed";
        s.message = e.what();
        s.executor = claims.me();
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
  std::string start, goal, object = "SSL", dims, mode = "mixed", rule = "ours", map, model, experience, planner = "rrt",
      policy;
  std::uint64_t seed = 1;
  bool no_replan = false, local = false, json = false, arm = true, allow_map_mismatch = false;
};

core::ObjectSpec objectFor(const core::Config& cfg, const std::string& cls, const std::string& dims) {
  if (dims.empty()) return cfg.object(app::fromFlag("--object", cls, core::classFromName));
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
  t.start = app::fromFlag("--start", a.start, core::parsePose);
  t.goal = app::fromFlag("--goal", a.goal, core::parsePose);
  if (const std::string off = offTable(cfg.table, t.start); !off.empty())
    throw std::invalid_argument("--start '" + a.start + "': " + off);
  if (const std::string off = offTable(cfg.table, t.goal); !off.empty())
    throw std::invalid_argument("--goal '" + a.goal + "': " + off);
  t.mode = a.mode;
  app::fromFlag("--mode", t.mode, planning::parseMode);
  t.rule = a.rule;
  app::fromFlag("--rule", t.rule, [](const std::string& r) { return planning::withRuleName({}, r); });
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
  const exec::PlannerKind kind = exec::parsePlannerKind(a.planner);
  if (!a.policy.empty() && kind != exec::PlannerKind::Policy)
    throw std::invalid_argument("--policy FILE is for --planner policy");
  if (kind == exec::PlannerKind::Policy) {  // solved (or loaded) here, from the map and models
    if (a.no_replan)
      throw std::invalid_argument("--no-replan: the policy takes the action of every observed state, it has no open-loop run");
    local = loadLocal(cfg, a.map, a.model, t.object.cls, a.allow_map_mismatch);
    auto ps = makePolicySource(cfg, local, {});
    if (!a.policy.empty()) {
      planning::Policy pol = messaging::loadPolicy(a.policy);
      if (pol.goal.x != t.goal.x || pol.goal.y != t.goal.y || pol.goal.ori != t.goal.ori ||
          planning::modeName(pol.mode) != t.mode || pol.object_class != core::className(t.object.cls))
        throw std::invalid_argument(a.policy + ": the policy is for goal (" + std::to_string(pol.goal.x) + ", " +
                                    std::to_string(pol.goal.y) + ", " + std::to_string(pol.goal.ori) + "), mode " +
                                    planning::modeName(pol.mode) + ", class " + pol.object_class +
                                    "; the task asks for (" + std::to_string(t.goal.x) + ", " + std::to_string(t.goal.y) +
                                    ", " + std::to_string(t.goal.ori) + "), mode " + t.mode + ", class " +
                                    core::className(t.object.cls));
      try {
        ps->usePolicy(std::move(pol));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(a.policy + ": " + e.what());
      }
    }
    source = std::move(ps);
  } else if (a.local) {
    local = loadLocal(cfg, a.map, a.model, t.object.cls, a.allow_map_mismatch);
    source = std::make_unique<exec::LocalPlanSource>(cfg, local.map, local.push, local.grasp);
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
  auto arm = makeArm(cfg, a.arm && !a.local && kind == exec::PlannerKind::Rrt);  // trajectories go on LCM
  if (!bus && c.world == "lcm") bus = std::make_unique<messaging::Bus>(c.lcm_url);
  exec::WorldSetup ws = exec::makeWorld(exec::worldFromName(c.world), cfg, learner, settings, bus.get());
  const exec::TaskResult r = exec::runTask(t, settings, *ws.world, *source, events, arm.get(), ws.motions.get());
  if (a.json) std::cout << resultJson(r).dump(2) << "\n";
  return r.reached ? 0 : 1;
}

// --- bench (bench.cpp: the task list, shards, merge) -------------------------------------------

struct BenchArgs {
  int runs = 20, random = 50;
  bool json = false, failures = false, allow_map_mismatch = false;
  std::string map, model, modes = "push,mixed", planners = "rrt", rules = "paper,ours", replanning = "yes,no", shard = "0/1", out;
  std::uint64_t seed = 1;
};

void writeBenchOutput(const std::string& out, const nlohmann::json& j) {
  if (!out.empty()) core::writeFileAtomic(out, j.dump(2) + "\n");
}

int bench(const Common& c, const BenchArgs& a) {
  exec_app::BenchParams p;
  p.runs = a.runs;
  p.random_tasks = a.random;
  p.modes = app::fromFlag("--mode", a.modes, exec_app::parseModes);
  p.planners = exec_app::parsePlanners(a.planners);
  p.worlds = exec_app::parseBenchWorlds(c.world);
  p.rules = exec_app::parseRules(a.rules);
  p.replanning = exec_app::parseReplanning(a.replanning);
  p.seed = a.seed;
  p.engine = c.engine;
  const core::Shard shard = app::fromFlag("--shard", a.shard, [](const std::string& t) { return core::parseShard(t); });
  if (shard.n > 1 && a.out.empty()) throw std::invalid_argument("--shard " + a.shard + ": give --out FILE for the shard's records");
  const core::Config cfg = core::loadConfig(c.config);
  const core::ObjectSpec ssl = cfg.object(core::ObjectClass::SSL);
  p.object_dims = ssl.dims;
  p.table = cfg.table;
  const std::vector<exec_app::BenchTask> tasks = exec_app::benchTasks(p);
  exec::ExecSettings settings = loadSettings(cfg);
  const physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  LocalModels local = loadLocal(cfg, a.map, a.model, ssl.cls, a.allow_map_mismatch);
  const learning::ModelProvenance& mp = local.push.at(ssl.cls).provenance;
  p.inputs = {{"config_hash", exec_app::configFolderHash(cfg.file)},
              {"map", {{"robot", local.map.provenance.robot}, {"urdf_hash", local.map.provenance.urdf_hash},
                       {"config_hash", local.map.provenance.config_hash}}},
              {"model", {{"engine", mp.engine}, {"config_hash", mp.config_hash}, {"seed", mp.seed}}}};
  exec::LocalPlanSource source(cfg, local.map, local.push, local.grasp);
  std::unique_ptr<exec::PolicyPlanSource> policy;
  if (std::find(p.planners.begin(), p.planners.end(), "policy") != p.planners.end())
    policy = makePolicySource(cfg, local, {});
  std::map<std::string, exec_app::BenchWorld> worlds;
  std::vector<exec::WorldSetup> setups;
  for (const std::string& w : p.worlds) {
    setups.push_back(exec::makeWorld(exec::worldFromName(w), cfg, learner, settings, nullptr));
    worlds[w] = {setups.back().world.get(), setups.back().motions.get()};
  }
  const auto records = exec_app::runBenchShard(tasks, shard, ssl, physics::engineFromName(c.engine), settings, worlds,
                                               source, policy.get(), a.failures, !a.json);
  if (shard.n > 1) {
    const fs::path file = exec_app::benchShardPath(a.out, shard);
    writeBenchOutput(file.string(), exec_app::benchShardJson(p, shard, records));
    if (!a.json) std::printf("wrote %s: %zu of %zu tasks (shard %d/%d)\n", file.c_str(), records.size(), tasks.size(), shard.k, shard.n);
    else std::cout << nlohmann::json{{"file", file.string()}, {"shard", a.shard}, {"tasks", records.size()}}.dump(2) << "\n";
    return 0;
  }
  const nlohmann::json result = exec_app::benchResult(p, tasks, records);
  writeBenchOutput(a.out, result);
  std::cout << (a.json ? result.dump(2) + "\n" : exec_app::benchTable(result));
  return 0;
}

int mergeBench(const std::vector<std::string>& inputs, const std::string& out, bool json) {
  const nlohmann::json result = exec_app::mergeBenchShards({inputs.begin(), inputs.end()});
  writeBenchOutput(out, result);
  std::cout << (json ? result.dump(2) + "\n" : exec_app::benchTable(result));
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
        "                                             # case 1, mixed (pushes and grasps), our rule: the defaults\n"
        "  pushgrasp-exec run --start 0.25,0.12,90:0:210 --goal 0.10,0.20,90:0:0 --local --json   # case 2\n"
        "  pushgrasp-exec bench --runs 2 --random 4 --json   # executed success rate: table IV + random tasks,\n"
        "                                             # push-only and mixed, both rules, with and without replanning\n"
        "                                             # (the README's table: --runs 20, 50 random tasks)\n"
        "  pushgrasp-exec run --start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --planner policy\n"
        "                                             # the optimal policy: the action of every observed state\n"
        "  pushgrasp-exec bench --runs 2 --random 4 --planner rrt,policy   # ... and the optimal policy's rows\n"
        "  pushgrasp-exec bench --runs 2 --random 4 --shard 0/2 --out b.json   # half the tasks ...\n"
        "  pushgrasp-exec bench --runs 2 --random 4 --shard 1/2 --out b.json   # ... the other half, elsewhere\n"
        "  pushgrasp-exec merge --out b.json b.shard*of2.json   # the table of one whole run\n"
        "  pushgrasp-exec --world arm run --start 0.15,0.15,90:0:0 --goal 0.18,0.15,90:0:0 --local --mode push\n"
        "                                             # a push done by the iCub's arm in Bullet (in this process; its\n"
        "                                             # grasps do not hold the box yet, see the README)\n"
        "  pushgrasp-exec --world lcm serve           # act through pushgrasp-sim (start: pushgrasp-sim serve --rate max)\n"
        "  pushgrasp-exec --world arm --engine ode bench --mode mixed --runs 2 --random 4\n"
        "                                             # the arm world in ODE (over lcm: pushgrasp-sim --engine ode)\n"
        "Poses are X,Y,ORI: metres in the table frame (origin at a table corner) and an orientation\n"
        "index 0..71 or alpha:beta:gamma in degrees (paper table II). --mode push --rule paper is the\n"
        "paper's own experiment (push-only, its action rule); on the iCub map it seldom reaches a goal.");
    Common c;
    app::GlobalOptions g;
    app::addGlobalOptions(app, g, "physics engine of the simulated world: bullet or ode (default bullet; "
                                  "bench-learning: ode)");
    app.add_option("--world", c.world,
                   "where actions run: point (the learning scene's free pusher), arm (the arm from the URDF in --engine, in this process) "
                   "or lcm (pushgrasp-sim over LCM); bench takes a comma-separated list of point and arm (the same tasks in each)")
        ->capture_default_str();
    app.require_subcommand(1);

    auto* s = app.add_subcommand("serve", "execute tasks from PUSHGRASP_TASK until SIGINT/SIGTERM");
    ServeArgs sa;
    s->add_option("--experience", sa.experience, "append outcomes to this LCM log (default <data_dir>/experience.lcmlog)");
    s->add_flag("--no-arm", sa.no_arm, "do not solve and publish arm joint trajectories");
    s->add_option("--planner", sa.planner,
                  "rrt (ask pushgrasp-plan serve over LCM, replan on drift) or policy (solve each task's optimal "
                  "policy here from the config's map and models, take the action of every observed state)")
        ->capture_default_str();
    s->add_option("--policy", sa.policies, ".pgpolicy file(s) of pushgrasp-plan policy --out, used for their goal and "
                                           "mode (with --planner policy; other goals are solved)");

    auto* r = app.add_subcommand("run", "execute one task given on the command line");
    RunArgs ra;
    r->add_option("--start", ra.start, "start pose X,Y,ORI")->required();
    r->add_option("--goal", ra.goal, "goal pose X,Y,ORI")->required();
    r->add_option("--object", ra.object, "object class (an example object of config/objects.yaml)")->capture_default_str();
    r->add_option("--dims", ra.dims, "object sides in metres a,b,c (instead of --object)");
    r->add_option("--mode", ra.mode, "push, grasp or mixed (--mode push --rule paper: the paper's experiment)")
        ->capture_default_str();
    r->add_option("--rule", ra.rule, "planner action rule: ours (expected progress) or paper")->capture_default_str();
    r->add_flag("--no-replan", ra.no_replan, "execute the first plan open-loop");
    r->add_flag("--local", ra.local, "plan in this process (map and model files) instead of over LCM");
    r->add_option("--map", ra.map, "reach map for --local (default: config's map_file)");
    r->add_flag("--allow-map-mismatch", ra.allow_map_mismatch,
                "use a --local map built for another robot (another URDF, robot section or table) with a warning");
    r->add_option("--model", ra.model, "model file for --local (default: <model_dir>/<CLASS>.pgmodel)");
    r->add_option("--experience", ra.experience, "append outcomes to this LCM log");
    r->add_option("--planner", ra.planner,
                  "rrt (plan, execute, replan on drift; --local or over LCM) or policy (the optimal policy, solved "
                  "in this process from --map/--model: every observed state takes its action, --rule is not read)")
        ->capture_default_str();
    r->add_option("--policy", ra.policy, "with --planner policy: a .pgpolicy of pushgrasp-plan policy --out for this "
                                         "task's goal, mode and class (instead of solving it)");
    r->footer("Example: pushgrasp-exec run --start 0.25,0.12,90:0:210 --goal 0.10,0.20,90:0:0 --local --json\n"
              "JSON: {reached, message, actions, executed: [{type (push | grasp: a grasp and its place), part,\n"
              "gripper_roll, grasped (grasps), before, expected, observed: {x, y, ori}, on_table}], replans, final,\n"
              "distance, planned_probability}. Exit 0 when the goal was reached, 1 when not.");

    auto* b = app.add_subcommand("bench", "executed success rate: table IV's cases and 50 random tasks");
    BenchArgs ba;
    b->add_option("--runs", ba.runs, "runs per table IV case")->capture_default_str()->check(CLI::Range(1, 100000));
    b->add_option("--random", ba.random, "random lying-box tasks")->capture_default_str()->check(CLI::Range(0, 100000));
    b->add_option("--map", ba.map, "reach map (default: config's map_file)");
    b->add_flag("--allow-map-mismatch", ba.allow_map_mismatch,
                "use a map built for another robot (another URDF, robot section or table) with a warning");
    b->add_option("--model", ba.model, "SSL model (default: <model_dir>/SSL.pgmodel)");
    b->add_option("--mode", ba.modes, "planner modes to compare, comma-separated: push, grasp, mixed")->capture_default_str();
    b->add_option("--planner", ba.planners, "planners to compare, comma-separated: rrt (both rules, replanning on and "
                                            "off) and/or policy (the optimal policy, per state)")
        ->capture_default_str();
    b->add_option("--rule", ba.rules, "the RRT's action rules to compare, comma-separated: paper, ours")->capture_default_str();
    b->add_option("--replanning", ba.replanning, "the RRT with (yes) and/or without (no) replanning, comma-separated")
        ->capture_default_str();
    b->add_flag("--failures", ba.failures, "print every task that did not reach its goal, with the reason and the pushgrasp-exec run command that runs it alone (its seed, its exact poses)");
    b->add_option("--shard", ba.shard, "K/N: execute only tasks i with i mod N == K and write their records to "
                                       "--out with .shardKofN (join them with merge)")->capture_default_str();
    b->add_option("--out", ba.out, "also write the result JSON to this file (with --shard: the shard's records)");
    b->footer("Examples:\n"
              "  pushgrasp-exec bench --runs 5 --random 10 --mode mixed --json   # the README's table: --runs 20, 50 random\n"
              "  pushgrasp-exec bench --runs 2 --random 4 --planner rrt,policy --mode mixed   # the RRT's rows and the policy's\n"
              "  pushgrasp-exec bench --runs 2 --random 4 --shard 0/2 --out bench.json   # -> bench.shard0of2.json, on one machine ...\n"
              "  pushgrasp-exec bench --runs 2 --random 4 --shard 1/2 --out bench.json   # -> bench.shard1of2.json, ... and another\n"
              "  pushgrasp-exec merge --out bench.json bench.shard0of2.json bench.shard1of2.json\n"
              "  pushgrasp-exec --world point,arm bench --runs 10 --mode mixed --rule ours --replanning yes --json\n"
              "                                # the same tasks by the free pusher and by the iCub's arm, side by side\n"
              "The merged results are the ones a single bench with the same options prints (the timing part,\n"
              "wall-clock real-time factors, is summed over the shards and differs from run to run).");

    auto* m = app.add_subcommand("merge", "join bench shard files into the table one bench run prints");
    std::vector<std::string> merge_in;
    std::string merge_out;
    bool merge_json = false;
    m->add_option("shards", merge_in, "shard files of bench --shard K/N --out FILE")->required();
    m->add_option("--out", merge_out, "also write the result JSON to this file");
    m->footer("Example: pushgrasp-exec merge --out bench.json bench.shard0of2.json bench.shard1of2.json\n"
              "--json (before or after the subcommand): print JSON, as bench --json.");

    exec_app::BenchLearningArgs bla;
    auto* bl = exec_app::addBenchLearning(app, bla);

    if (const auto code = app::parseCommandLine(app, argc, argv)) return *code;
    c.config = g.configPath().string();
    c.lcm_url = g.lcmUrl();
    if (!g.engine.empty()) c.engine = bla.engine = g.engine;
    ra.seed = g.seedOr(ra.seed);
    ba.seed = g.seedOr(ba.seed);
    bla.seed = g.seedOr(bla.seed);
    ra.json = ba.json = bla.json = merge_json = g.json;
    app::fromFlag("--engine", c.engine, physics::engineFromName);
    if (!b->parsed()) app::fromFlag("--world", c.world, exec::worldFromName);  // bench reads a list (exec_app::parseBenchWorlds)
    if (s->parsed()) return serve(c, sa);
    if (r->parsed()) return run(c, ra);
    if (bl->parsed()) {
      const core::Config cfg = core::loadConfig(c.config);
      return exec_app::benchLearning(cfg, loadSettings(cfg), bla);
    }
    if (m->parsed()) return mergeBench(merge_in, merge_out, merge_json);
    return bench(c, ba);
  });
}
