#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/motion.hpp"
#include "pushgrasp/execution/plan_source.hpp"
#include "pushgrasp/execution/point_world.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/transforms.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pushgrasp::execution {
namespace {

pushgrasp::exec_status_t statusMsg(const TaskSpec& task, const std::string& state, const std::string& message,
                                   int done, int planned, int replans, const core::ObjectPose& pose,
                                   double distance, double planned_probability) {
  pushgrasp::exec_status_t s{};
  s.utime = messaging::nowUtime();
  s.task_id = task.task_id;
  s.state = state;
  s.message = message;
  s.actions_done = done;
  s.actions_planned = planned;
  s.replans = replans;
  s.pose = messaging::toMsg(pose);
  s.distance = distance;
  s.planned_probability = planned_probability;
  return s;
}

pushgrasp::object_state_t stateMsg(const TaskSpec& task, int action_index, const Observation& o) {
  pushgrasp::object_state_t m{};
  m.utime = messaging::nowUtime();
  m.task_id = task.task_id;
  m.action_index = action_index;
  for (int i = 0; i < 3; ++i) m.position[i] = o.position_W[i];
  m.quaternion[0] = o.q_WO.w();
  m.quaternion[1] = o.q_WO.x();
  m.quaternion[2] = o.q_WO.y();
  m.quaternion[3] = o.q_WO.z();
  m.pose = messaging::toMsg(o.pose);
  m.on_table = o.on_table;
  return m;
}

std::string fmtPose(const core::ObjectPose& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f, %.3f, %d", p.x, p.y, p.ori);
  return buf;
}

/// The tool pose at part `part` of the seen object with table III row `g` (eq. 5).
Eigen::Isometry3d toolAtPart(const core::ObjectSpec& object, const Observation& seen, int part, int g) {
  const std::vector<core::Part> parts = core::objectParts(object.dims);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = seen.q_WO.toRotationMatrix();
  X_WO.translation() = seen.position_W;
  return X_WO * core::gripperInObject(parts.at(static_cast<std::size_t>(part)), g);
}

core::Part partOf(const core::ObjectSpec& object, int part) {
  return core::objectParts(object.dims).at(static_cast<std::size_t>(part));
}

bool armFeasible(const std::vector<JointPath>& paths) {
  for (const JointPath& p : paths)
    if (!p.feasible) return false;
  return true;
}

/// Which of the motions were found infeasible ("approach, lift").
std::string infeasibleWhy(const std::vector<JointPath>& paths) {
  std::string s;
  for (const JointPath& p : paths)
    if (!p.feasible) s += (s.empty() ? "" : ", ") + jointPathKindName(p.kind) + (p.why.empty() ? "" : " (" + p.why + ")");
  return s.empty() ? "none" : s;
}

}  // namespace

void pushGeometry(const core::ObjectSpec& object, const Observation& seen, int part, Eigen::Vector3d& contact_W,
                  Eigen::Vector3d& dir_W) {
  const std::vector<core::Part> parts = core::objectParts(object.dims);
  const core::Part& p = parts.at(static_cast<std::size_t>(part));
  const Eigen::Matrix3d R = seen.q_WO.toRotationMatrix();
  dir_W = -(R * p.normal);
  dir_W.z() = 0;
  if (dir_W.norm() < 1e-6) dir_W = Eigen::Vector3d::UnitX();
  dir_W.normalize();
  contact_W = seen.position_W + R * p.center;
}

std::string makePushCommand(const core::ObjectSpec& object, const Observation& seen, int part, int gripper_roll,
                            double length_m, World& world, MotionPlanner* motions, PushCommand& cmd) {
  const core::Part& p = partOf(object, part);
  const auto rows = core::admissibleGripperOrientations(core::ActionType::Push, p.facet);
  const auto withRow = [&](int roll) {
    PushCommand c;
    c.part = part;
    c.length_m = length_m;
    pushGeometry(object, seen, part, c.contact_W, c.direction_W);
    const int g = rows[static_cast<std::size_t>(roll)];
    c.X_WG = toolAtPart(object, seen, part, g);
    c.gripper_world_ori = core::gripperInWorld(seen.pose, object.dims, p, g).world_ori;
    return c;
  };
  cmd = withRow(gripper_roll);
  if (!world.needsArmMotions()) return {};
  if (!motions) throw std::invalid_argument("the " + world.name() + " world needs a motion planner for the arm");
  // the given roll first, then the facet's other table III rows (a push's outcome in the model
  // does not depend on the roll): the first whose motions are all feasible
  cmd.arm = motions->push(world.armPosture(), world.padsClosed(), seen, object, cmd);
  for (int r = 0; r < 4 && !armFeasible(cmd.arm); ++r) {
    if (r == gripper_roll) continue;
    PushCommand other = withRow(r);
    other.arm = motions->push(world.armPosture(), world.padsClosed(), seen, object, other);
    if (armFeasible(other.arm)) cmd = std::move(other);
  }
  if (!armFeasible(cmd.arm)) return "push part " + std::to_string(part) + ": " + infeasibleWhy(cmd.arm);
  return {};
}

std::string jointPathKindName(JointPath::Kind k) {
  switch (k) {
    case JointPath::Kind::Approach: return "approach";
    case JointPath::Kind::Contact: return "contact";
    case JointPath::Kind::Retreat: return "retreat";
    case JointPath::Kind::Lift: return "lift";
    case JointPath::Kind::Carry: return "carry";
    case JointPath::Kind::Place: return "place";
    case JointPath::Kind::Release: return "release";
  }
  return "?";
}

WorldKind worldFromName(const std::string& name) {
  if (name == "point") return WorldKind::Point;
  if (name == "arm") return WorldKind::Arm;
  if (name == "lcm") return WorldKind::Lcm;
  throw std::invalid_argument("unknown world '" + name + "' (point, arm or lcm)");
}

std::string worldName(WorldKind k) {
  switch (k) {
    case WorldKind::Point: return "point";
    case WorldKind::Arm: return "arm";
    case WorldKind::Lcm: return "lcm";
  }
  return "?";
}

ExecSettings loadExecSettings(const std::filesystem::path& file) {
  ExecSettings s;
  const core::ConfigReader root = core::ConfigReader::load(file);
  if (!root.has("executor")) {
    root.checkAllRead();
    return s;
  }
  const core::ConfigReader r = root.child("executor");
  if (r.has("drift_tolerance_m")) s.drift_tolerance_m = r.number("drift_tolerance_m", 1e-6, 1);
  if (r.has("max_replans")) s.max_replans = r.integer("max_replans", 0, 1000);
  if (r.has("search_retries")) s.search_retries = r.integer("search_retries", 0, 1000);
  if (r.has("plan_max_targets")) s.plan_max_targets = r.integer("plan_max_targets", 0, 1000000);
  if (r.has("max_actions")) s.max_actions = r.integer("max_actions", 1, 10000);
  if (r.has("max_refusals")) s.max_refusals = r.integer("max_refusals", 0, planning::kMaxRefusedActions);
  if (r.has("plan_timeout_s")) s.plan_timeout_s = r.number("plan_timeout_s", 0.01, 3600);
  if (r.has("plan_retries")) s.plan_retries = r.integer("plan_retries", 1, 100);
  if (r.has("goal_threshold_m")) s.goal_threshold_m = r.number("goal_threshold_m", 1e-6, 1);
  if (r.has("noise_position_m")) s.noise.position_m = r.number("noise_position_m", 0, 0.05);
  if (r.has("noise_yaw_deg")) s.noise.yaw_rad = r.number("noise_yaw_deg", 0, 45) * M_PI / 180.0;
  root.checkAllRead();  // a key no loader read is refused with its path
  return s;
}

ExecSettings execSettingsOf(const core::Config& config) {
  const std::filesystem::path file = config.file.parent_path() / "executor.yaml";
  ExecSettings s = std::filesystem::exists(file) ? loadExecSettings(file) : ExecSettings{};
  s.push_length_m = config.table.push_length_m;
  s.table = config.table;
  return s;
}

pushgrasp::plan_request_t makeRequest(const TaskSpec& task, const core::ObjectPose& from, int replans,
                                      int max_targets, const std::vector<planning::RefusedAction>& refused) {
  pushgrasp::plan_request_t r{};
  r.utime = messaging::nowUtime();
  // wraps (not UB) for a task id beyond 9.2e15: any 64-bit task id is valid on the wire
  r.request_id = static_cast<std::int64_t>(static_cast<std::uint64_t>(task.task_id) * 1000u +
                                           static_cast<std::uint64_t>(replans));
  r.task_id = task.task_id;
  r.seed = static_cast<int64_t>(task.seed + 7919u * static_cast<std::uint64_t>(replans));
  r.object = messaging::toMsg(task.object);
  r.start = messaging::toMsg(from);
  r.goal = messaging::toMsg(task.goal);
  r.mode = task.mode;
  r.rule = task.rule;
  r.time_limit = 0;
  r.max_targets = max_targets;
  r.num_obstacles = 0;
  for (const planning::RefusedAction& a : refused) {
    r.refused_kind.push_back(static_cast<int8_t>(a.kind == planning::ActionKind::Push ? 0 : 1));
    r.refused_part.push_back(static_cast<int16_t>(a.part));
  }
  r.num_refused = static_cast<int32_t>(r.refused_kind.size());
  return r;
}

TaskResult runTask(const TaskSpec& task, const ExecSettings& settings, const physics::LearnerConfig& learner,
                   const core::TableConfig& table, PlanSource& planner, const ExecEvents& events,
                   ArmSolver* arm) {
  PointWorld world(table, learner, settings.noise);
  ExecSettings on_table = settings;
  on_table.table = table;
  return runTask(task, on_table, world, planner, events, arm, nullptr);
}

TaskResult runTask(const TaskSpec& task, const ExecSettings& settings, World& world, PlanSource& planner,
                   const ExecEvents& events, ArmSolver* arm, MotionPlanner* motions) {
  if (world.needsArmMotions() && !motions)
    throw std::invalid_argument("the " + world.name() + " world needs a motion planner for the arm");
  TaskResult result;
  if (motions) motions->reset(task.seed);
  const auto dist = [&](const core::ObjectPose& a, const core::ObjectPose& b) {
    return core::poseDistance(a, b, settings.orientation_weight);
  };
  const auto report = [&](const std::string& state, const std::string& message, int planned,
                          const core::ObjectPose& pose) {
    if (events.status)
      events.status(statusMsg(task, state, message, result.actions, planned, result.replans, pose,
                              dist(pose, task.goal), result.planned_probability));
  };

  Observation seen;
  seen.pose = task.start;
  const auto finish = [&](bool reached, const std::string& message) {
    result.reached = reached;
    result.message = message;
    result.final_pose = seen.pose;
    result.distance = dist(seen.pose, task.goal);
    report(reached ? "reached" : "failed", message, 0, seen.pose);
    return result;
  };
  const auto worldFailed = [&](const std::string& why) {
    result.world_failed = true;
    return finish(false, "the " + world.name() + " world: " + why);
  };
  {
    std::string why;
    if (world.reset(task, why) != WorldStatus::Done) return worldFailed(why);
    if (world.observe(seen, why) != WorldStatus::Done) return worldFailed(why);
  }
  if (events.state) events.state(stateMsg(task, 0, seen));
  report("accepted", "object placed at the start", 0, seen.pose);

  // plan (or replan) from what the robot sees now
  planning::Plan plan;
  // the actions the arm could not make from the current observation, named in every request
  // until an action was executed (the planner leaves them out)
  std::vector<planning::RefusedAction> refused_here;
  int refusals_here = 0;  // refusals since the last executed action (a planner may offer one again)
  std::string replan_why = "the object drifted: replanning";
  const auto requestPlan = [&](const std::string& state) -> std::optional<std::string> {
    report(state,
           planner.perState()    ? "asking the policy for the observed state's action"
           : state == "planning" ? "asking the planner"
                                 : replan_why,
           0, seen.pose);
    std::string why;
    // one id and seed per request of the task: replans and refusals both ask anew
    pushgrasp::plan_request_t request = makeRequest(task, seen.pose, result.replans + result.refused_actions,
                                                    settings.plan_max_targets, refused_here);
    std::optional<planning::Plan> p = planner.plan(request, why);
    if (!p) return why.empty() ? std::string("no plan") : why;
    // whatever a plan says, every motion derived from it stays at the table (bounded work)
    if (const std::string bad = planning::planOutsideTable(*p, settings.table); !bad.empty())
      return "refused the plan: " + bad;
    plan = std::move(*p);
    result.plans.push_back(plan);
    if (result.plans.size() == 1) result.planned_probability = plan.success_probability;
    if (plan.actions.empty() && dist(seen.pose, task.goal) > settings.goal_threshold_m)
      return "the planner found no plan (" + planning::statusName(plan.status) +
             (plan.reason.empty() ? "" : ": " + plan.reason) + ")";
    return std::nullopt;
  };

  if (dist(seen.pose, task.goal) <= settings.goal_threshold_m) return finish(true, "already at the goal");
  // the RRT is randomized: a search that found nothing is tried again with the next seed while
  // replans are left (a replan's request id and seed follow from the replan count)
  const auto planWithRetries = [&](const std::string& state) -> std::optional<std::string> {
    std::optional<std::string> err = requestPlan(state);
    for (int retry = 0; err && !planner.perState() && retry < settings.search_retries && task.replanning &&
                        result.replans < settings.max_replans &&
                        plan.actions.empty() && plan.status == planning::PlanStatus::Failed && !result.plans.empty();
         ++retry) {
      ++result.replans;
      err = requestPlan("replanning");
    }
    return err;
  };
  if (auto err = planWithRetries("planning")) return finish(false, *err);

  std::size_t next = 0;
  int planned_at = 0;  // actions done when the current plan came
  while (true) {
    if (dist(seen.pose, task.goal) <= settings.goal_threshold_m)
      return finish(true, "reached the goal after " + std::to_string(result.actions) + " actions");
    if (result.actions >= settings.max_actions)
      return finish(false, "gave up after " + std::to_string(result.actions) + " actions");
    if (planner.perState() && result.actions > planned_at) {  // the action of the state seen now
      if (auto err = requestPlan("planning")) return finish(false, *err);
      planned_at = result.actions;
      next = 0;
    }
    if (next >= plan.actions.size()) {
      if (!task.replanning || result.replans >= settings.max_replans)
        return finish(false, "the plan ended " + std::to_string(dist(seen.pose, task.goal)) +
                                 " m from the goal");
      ++result.replans;
      if (auto err = planWithRetries("replanning")) return finish(false, *err);
      next = 0;
      continue;
    }

    // execute one action
    const planning::PlanAction& a = plan.actions[next];
    const Observation before = seen;
    pushgrasp::action_outcome_t out{};
    out.task_id = task.task_id;
    out.action_index = result.actions;
    out.class_name = core::className(task.object.cls);
    out.dims[0] = task.object.dims.x;
    out.dims[1] = task.object.dims.y;
    out.dims[2] = task.object.dims.z;
    out.ori = static_cast<int16_t>(before.pose.ori);
    out.part = static_cast<int16_t>(a.part);
    out.gripper_roll = static_cast<int8_t>(a.gripper_roll);
    report("executing", "action " + std::to_string(result.actions + 1) + ": " +
                            (a.kind == planning::ActionKind::Push ? "push part " : "grasp part ") +
                            std::to_string(a.part),
           static_cast<int>(plan.actions.size()), seen.pose);
    core::ObjectPose expected = a.expected;
    ActionReport done;
    std::string refused;  // the arm's motions for the action were found infeasible: not executed
    if (a.kind == planning::ActionKind::Push) {
      PushCommand cmd;
      refused = makePushCommand(task.object, before, a.part, a.gripper_roll, settings.push_length_m, world, motions, cmd);
      if (refused.empty()) done = world.push(before, cmd);
      if (arm && events.trajectory && done.status == WorldStatus::Done) {
        pushgrasp::joint_trajectory_t t = arm->solve(
            {done.tool_start_W - 0.03 * cmd.direction_W, done.tool_start_W, done.tool_end_W}, a.gripper_world_ori, 0.1);
        t.task_id = task.task_id;
        t.action_index = result.actions;
        events.trajectory(t);
      }
      out.kind = 0;
    } else {
      // a grasp carries the object to the following place action's pose (or its own expected)
      core::ObjectPose place = a.expected;
      if (next + 1 < plan.actions.size() && plan.actions[next + 1].kind == planning::ActionKind::Place) {
        place = plan.actions[next + 1].expected;
        ++next;
      }
      expected = place;
      out.kind = 1;
      GraspCommand cmd;
      cmd.part = a.part;
      cmd.roll = a.gripper_roll;
      cmd.place = place;
      cmd.gripper_world_ori = a.gripper_world_ori;
      cmd.X_WG = toolAtPart(task.object, before, a.part, a.gripper_ori);
      cmd.contact_W = cmd.X_WG.translation();
      if (world.needsArmMotions()) {
        // the plan's roll first, then the part's other grasp rolls: the first whose motions are
        // all feasible
        cmd.arm = motions->graspAndPlace(world.armPosture(), world.padsClosed(), before, task.object, cmd);
        const auto rows = core::admissibleGripperOrientations(core::ActionType::Grasp, partOf(task.object, a.part).facet);
        for (int r = 0; r < 4 && !armFeasible(cmd.arm); ++r) {
          if (r == a.gripper_roll) continue;
          GraspCommand other = cmd;
          other.roll = r;
          other.X_WG = toolAtPart(task.object, before, a.part, rows[static_cast<std::size_t>(r)]);
          other.contact_W = other.X_WG.translation();
          other.gripper_world_ori = core::gripperInWorld(before.pose, task.object.dims, partOf(task.object, a.part),
                                                         rows[static_cast<std::size_t>(r)]).world_ori;
          other.arm = motions->graspAndPlace(world.armPosture(), world.padsClosed(), before, task.object, other);
          if (armFeasible(other.arm)) cmd = std::move(other);
        }
        if (!armFeasible(cmd.arm)) refused = "grasp part " + std::to_string(a.part) + ": " + infeasibleWhy(cmd.arm);
        out.gripper_roll = static_cast<int8_t>(cmd.roll);
      }
      if (refused.empty()) done = world.graspAndPlace(before, cmd);
      out.success = done.grasped;
      if (arm && events.trajectory && done.status == WorldStatus::Done) {
        const Eigen::Vector3d lift(0, 0, 0.03);
        const Eigen::Vector3d place_W = a.gripper_position_W + Eigen::Vector3d(place.x - a.before.x, place.y - a.before.y, 0);
        pushgrasp::joint_trajectory_t t = arm->solve(
            {a.gripper_position_W + lift, a.gripper_position_W, a.gripper_position_W + lift, place_W + lift, place_W},
            a.gripper_world_ori, 0.1);
        t.task_id = task.task_id;
        t.action_index = result.actions;
        events.trajectory(t);
      }
    }
    if (!refused.empty()) {
      // never run a motion the checks found infeasible: nothing moved; plan again from here,
      // telling the planner which actions the arm cannot make from this observation (not a
      // replan: the object did not drift)
      ++result.refused_actions;
      const std::string why = "action " + std::to_string(result.actions + 1) + " refused: no feasible arm motion for " + refused;
      if (planner.perState() || !task.replanning) return finish(false, why);
      const planning::RefusedAction r{a.kind == planning::ActionKind::Push ? planning::ActionKind::Push
                                                                           : planning::ActionKind::Grasp,
                                      a.part};
      if (std::find(refused_here.begin(), refused_here.end(), r) == refused_here.end()) refused_here.push_back(r);
      if (++refusals_here > settings.max_refusals)
        return finish(false, why + "; " + std::to_string(refusals_here) +
                                 " actions refused from this observation (max_refusals " +
                                 std::to_string(settings.max_refusals) + ")");
      replan_why = why + ": planning again without it";
      std::optional<std::string> err = planWithRetries("replanning");
      replan_why = "the object drifted: replanning";
      if (err) return finish(false, why + "; " + *err);
      next = 0;
      continue;
    }
    // the arm moved: what it could not make before may be possible now
    refused_here.clear();
    refusals_here = 0;
    if (done.status != WorldStatus::Done) return worldFailed(done.reason);
    result.arm_contact = result.arm_contact || done.arm_contact;
    result.table_contact = result.table_contact || done.table_contact;
    if (world.needsArmMotions()) {
      result.tracking_error_sum_m += done.mean_tracking_error_m;
      ++result.tracked_actions;
    }
    result.sim_time_s += done.sim_time_s;
    result.wall_time_s += done.wall_time_s;
    result.cpu_time_s += done.cpu_time_s;
    ++result.actions;
    ++next;
    {
      std::string why;
      if (world.observe(seen, why) != WorldStatus::Done) return worldFailed(why);
    }
    out.utime = messaging::nowUtime();
    out.before = messaging::toMsg(before.pose);
    out.after = messaging::toMsg(seen.pose);
    const core::LocalOutcome lo = core::toLocalOutcome(before.pose, seen.pose, settings.push_length_m);
    out.cell = static_cast<int8_t>(lo.cell);
    out.outcome_ori = static_cast<int16_t>(lo.ori);
    result.executed.push_back({a.kind, a.part, out.gripper_roll, out.success != 0, before.pose, expected, seen.pose,
                               seen.on_table});
    if (events.state) events.state(stateMsg(task, result.actions, seen));
    if (!seen.on_table)  // no outcome to learn: the model's cells are on the table (status and state say it)
      return finish(false, "the object fell off the table");
    if (events.outcome) events.outcome(out);
    report("observed", "after action " + std::to_string(result.actions) + ": at (" + fmtPose(seen.pose) +
                           "), the plan expected (" + fmtPose(expected) + ")",
           static_cast<int>(plan.actions.size()), seen.pose);

    // drifted from the plan?
    if (dist(seen.pose, expected) > settings.drift_tolerance_m &&
        dist(seen.pose, task.goal) > settings.goal_threshold_m && task.replanning && !planner.perState()) {
      if (result.replans >= settings.max_replans)
        return finish(false, "the object drifted and the replan limit (" + std::to_string(settings.max_replans) +
                                 ") is reached");
      ++result.replans;
      if (auto err = planWithRetries("replanning")) return finish(false, *err);
      next = 0;
    }
  }
}

TaskSpec taskFromMsg(const pushgrasp::task_t& m) {
  TaskSpec t;
  t.task_id = m.task_id;
  t.seed = static_cast<std::uint64_t>(m.seed);
  t.object = messaging::fromMsg(m.object);
  t.start = messaging::fromMsg(m.start);
  t.goal = messaging::fromMsg(m.goal);
  t.mode = m.mode.empty() ? TaskSpec{}.mode : m.mode;  // the defaults: mixed, our rule
  planning::parseMode(t.mode);  // validates
  t.rule = m.rule.empty() ? TaskSpec{}.rule : m.rule;
  planning::withRuleName({}, t.rule);  // validates
  t.replanning = m.replanning;
  t.engine = physics::engineFromName(m.engine.empty() ? "bullet" : m.engine);
  return t;
}

}  // namespace pushgrasp::execution
