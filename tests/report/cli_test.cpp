// pushgrasp-report end to end: files written by the messaging library in, PNGs out; the error
// paths print one `error:` line and exit 2.
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/files.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/robot.hpp"

#include "pushgrasp/arm_command_t.hpp"
#include "pushgrasp/arm_state_t.hpp"
#include "pushgrasp/exec_status_t.hpp"
#include "pushgrasp/object_state_t.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/task_t.hpp"

#include <lcm/lcm-cpp.hpp>

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

using namespace pushgrasp;
namespace fs = std::filesystem;

namespace {

const std::string kApp = std::string(PUSHGRASP_BIN_DIR) + "/pushgrasp-report";

struct Run {
  int code = -1;
  std::string out, err;
};

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(PUSHGRASP_BINARY_DIR) / "tests" / "report-cli" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Run run(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = kApp + " " + args + " >" + out.string() + " 2>" + err.string();
  const int st = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = core::readFile(out);
  r.err = core::readFile(err);
  return r;
}

void checkUsageError(const Run& r) {
  INFO("stderr: " << r.err);
  CHECK(r.code == 2);
  CHECK(r.err.rfind("error: ", 0) == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

planning::Plan smallPlan() {
  planning::Plan p;
  p.request_id = 3;
  p.status = planning::PlanStatus::Solved;
  p.start = {0.06, 0.06, 0};
  p.goal = {0.12, 0.06, 0};
  p.final_pose = {0.12, 0.06, 0};
  planning::PlanAction a;
  a.before = p.start;
  a.expected = {0.09, 0.06, 0};
  a.gripper_position_W = {0.045, 0.06, 0.02};
  a.push_direction_W = {1, 0, 0};
  a.probability = 0.6;
  planning::PlanAction b = a;
  b.before = a.expected;
  b.expected = p.final_pose;
  b.gripper_position_W = {0.075, 0.06, 0.02};
  p.actions = {a, b};
  p.tree = {{p.start, -1}, {p.final_pose, 0}};
  p.path_nodes = {0, 1};
  return p;
}

reachability::ReachMap smallMap(bool all) {
  reachability::ReachMap m;
  m.nx = m.ny = 10;
  m.nz = 6;
  m.push.assign(m.cells() * 72, 0);
  m.grasp.assign(m.cells() * 72, 0);
  m.done.assign(m.cells(), 1);
  for (int c = 0; c < m.cells(); ++c)
    for (int o = 0; o < 72; ++o) {
      m.push[m.entry(c, o)] = all || (o < (c % 10) * 7);
      m.grasp[m.entry(c, o)] = all || (o < (c / 10) * 4);
    }
  m.provenance.robot = all ? "ubiquitous" : "test-arm";
  return m;
}

}  // namespace

TEST_CASE("report: report plan writes the page and both views, byte-identical on a rerun", "[report][cli]") {
  const fs::path d = scratch("plan");
  messaging::savePlan(d / "p.pgplan", smallPlan());
  const Run a = run("plan " + (d / "p.pgplan").string() + " --out " + (d / "a").string(), d);
  INFO(a.err);
  REQUIRE(a.code == 0);
  for (const char* f : {"plan_3.png", "plan_3_perspective.png", "plan_3_top.png"}) CHECK(fs::exists(d / "a" / f));
  const Run b = run("--json plan " + (d / "p.pgplan").string() + " --out " + (d / "b").string(), d);
  REQUIRE(b.code == 0);
  CHECK(b.out.find("\"files\"") != std::string::npos);
  CHECK(core::readFile(d / "a" / "plan_3.png") == core::readFile(d / "b" / "plan_3.png"));
  CHECK(core::readFile(d / "a" / "plan_3.png").substr(1, 3) == "PNG");
  // the arm (robot.yaml's URDF, IK per action) changes the image; a missing action is an error
  const Run arm = run("plan " + (d / "p.pgplan").string() + " --arm --out " + (d / "arm").string(), d);
  INFO(arm.err);
  CHECK(arm.code == 0);
  CHECK(core::readFile(d / "arm" / "plan_3.png") != core::readFile(d / "a" / "plan_3.png"));
  checkUsageError(run("plan " + (d / "p.pgplan").string() + " --arm --arm-action 9 --out " + (d / "arm").string(), d));
}

TEST_CASE("report: report map and model write their figures", "[report][cli]") {
  const fs::path d = scratch("map");
  messaging::saveReachMap(d / "a.pgmap", smallMap(false));
  messaging::saveReachMap(d / "u.pgmap", smallMap(true));
  const Run m = run("map " + (d / "a.pgmap").string() + " --compare " + (d / "u.pgmap").string() +
                        " --cell 4,3 --out " + (d / "out").string(), d);
  INFO(m.err);
  REQUIRE(m.code == 0);
  CHECK(fs::exists(d / "out" / "map.png"));
  CHECK(fs::exists(d / "out" / "map_cell_4_3.png"));

  learning::PushModel model(core::canonicalDims(0.03, 0.03, 0.10), core::kDefaultD, 0.01);
  model.add(36, 0, 2, 36, 5);
  model.add(36, 0, 1, 38, 3);
  messaging::savePushModel(d / "ssl.pgmodel", model);
  const Run r = run("model " + (d / "ssl.pgmodel").string() + " --row 36,0 --out " + (d / "out").string(), d);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(fs::exists(d / "out" / "model_SSL_ori36_part0.png"));
}

TEST_CASE("report: report policy writes the mean and best-yaw heat maps, bad files exit 2", "[report][cli]") {
  const fs::path d = scratch("policy");
  planning::Policy pol;
  pol.cell_m = 0.05;
  pol.nx = pol.ny = 7;  // 30 cm table
  pol.parts = 10;
  pol.object_class = "SSL";
  pol.goal = {0.10, 0.20, 24};
  pol.value.assign(static_cast<std::size_t>(pol.states()), 0.25f);
  pol.action.assign(static_cast<std::size_t>(pol.states()), {});
  messaging::savePolicy(d / "p.pgpolicy", pol);
  const Run r = run("--json policy " + (d / "p.pgpolicy").string() + " --out " + (d / "out").string(), d);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("policy.png") != std::string::npos);
  CHECK(fs::file_size(d / "out" / "policy.png") > 1000);
  CHECK(fs::file_size(d / "out" / "policy_best.png") > 1000);
  const std::string first = core::readFile(d / "out" / "policy.png");
  REQUIRE(run("policy " + (d / "p.pgpolicy").string() + " --out " + (d / "out").string(), d).code == 0);
  CHECK(core::readFile(d / "out" / "policy.png") == first);  // the same input, the same bytes
  // missing, truncated, not a policy
  checkUsageError(run("policy " + (d / "none.pgpolicy").string() + " --out " + (d / "o").string(), d));
  const std::string bytes = core::readFile(d / "p.pgpolicy");
  core::writeFileAtomic(d / "cut.pgpolicy", bytes.substr(0, bytes.size() / 2));
  checkUsageError(run("policy " + (d / "cut.pgpolicy").string() + " --out " + (d / "o").string(), d));
  core::writeFileAtomic(d / "junk.pgpolicy", "not an lcm log");
  checkUsageError(run("policy " + (d / "junk.pgpolicy").string() + " --out " + (d / "o").string(), d));
  CHECK_FALSE(fs::exists(d / "o"));
}

TEST_CASE("report: report errors: missing file, bad --row, unwritable --out exit 2 with error:", "[report][cli]") {
  const fs::path d = scratch("errors");
  checkUsageError(run("plan " + (d / "none.pgplan").string() + " --out " + (d / "o").string(), d));
  checkUsageError(run("map " + (d / "none.pgmap").string() + " --out " + (d / "o").string(), d));
  checkUsageError(run("model " + (d / "none.pgmodel").string() + " --row 36,0 --out " + (d / "o").string(), d));
  // a file that is not a plan
  core::writeFileAtomic(d / "junk.pgplan", "not an lcm log");
  checkUsageError(run("plan " + (d / "junk.pgplan").string() + " --out " + (d / "o").string(), d));

  learning::PushModel model(core::canonicalDims(0.03, 0.03, 0.10), core::kDefaultD, 0.01);
  model.add(36, 0, 2, 36, 5);
  messaging::savePushModel(d / "ssl.pgmodel", model);
  const std::string mf = (d / "ssl.pgmodel").string();
  for (const char* row : {"99,0", "36,999", "36", "a,b", "0,0"})  // 0,0: a row without data
    checkUsageError(run("model " + mf + " --row " + row + " --out " + (d / "o").string(), d));

  // --out below a regular file cannot be made (root ignores permission bits, so no chmod)
  core::writeFileAtomic(d / "plainfile", "x");
  checkUsageError(run("model " + mf + " --row 36,0 --out " + (d / "plainfile" / "sub").string(), d));
  messaging::savePlan(d / "p.pgplan", smallPlan());
  checkUsageError(run("plan " + (d / "p.pgplan").string() + " --out " + (d / "plainfile").string(), d));
  // no subcommand, unknown object
  checkUsageError(run("", d));
  checkUsageError(run("plan " + (d / "p.pgplan").string() + " --object XYZ --out " + (d / "o").string(), d));
}

namespace {
template <class Msg>
void logEvent(lcm::LogFile& log, std::int64_t t, const char* channel, const Msg& m) {
  std::string buf(m.getEncodedSize(), '\0');
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = t;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  REQUIRE(log.writeEvent(&ev) == 0);
}

/// What a driver logs of one motion of task 5's action `action`: the command, a tracking state
/// and its first DONE state at posture `q` (joint names `names`).
void logMotion(lcm::LogFile& log, std::int64_t& t, std::int64_t id, int action, const std::string& motion,
               const std::vector<std::string>& names, const std::vector<double>& q) {
  pushgrasp::arm_command_t c{};
  c.command_id = id;
  c.task_id = 5;
  c.action_index = action;
  c.motion = motion;
  c.robot = "iCubLisboa01";
  c.num_joints = static_cast<int>(names.size());
  c.joint_names = names;
  c.num_points = 1;
  c.time = {0.5};
  c.positions = {q};
  logEvent(log, ++t, messaging::kChannelArmCommand, c);
  const int statuses[] = {pushgrasp::arm_state_t::TRACKING, pushgrasp::arm_state_t::DONE, pushgrasp::arm_state_t::DONE};
  for (int status : statuses) {
    pushgrasp::arm_state_t s{};
    s.robot = "iCubLisboa01";
    s.num_joints = static_cast<int>(names.size());
    s.joint_names = names;
    s.position = q;
    if (status == pushgrasp::arm_state_t::TRACKING) s.position.assign(q.size(), 0.0);  // not where it ends
    s.velocity.assign(q.size(), 0.0);
    s.effort.assign(q.size(), 0.0);
    s.command_id = id;
    s.status = status;
    logEvent(log, ++t, messaging::kChannelArmState, s);
  }
}

/// A captured run: task 5 with a plan, a replan, two observed states and the final status; with
/// `arm`, the driver's messages of the first plan's first action too: its contact motion done at
/// posture `q` of the iCub's chain (and a retreat elsewhere, which is not drawn).
void writeRunLog(const fs::path& file, const std::vector<double>* arm = nullptr) {
  lcm::LogFile log(file.string(), "w");
  REQUIRE(log.good());
  core::ObjectSpec spec;
  spec.name = "glue_stick";
  spec.cls = core::ObjectClass::SSL;
  spec.dims = core::canonicalDims(0.03, 0.03, 0.10);
  planning::Plan p = smallPlan();
  pushgrasp::task_t task{};
  task.task_id = 5;
  task.object = messaging::toMsg(spec);
  task.start = messaging::toMsg(p.start);
  task.goal = messaging::toMsg(p.goal);
  task.mode = "push";
  task.rule = "paper";
  task.engine = "bullet";
  logEvent(log, 1, messaging::kChannelTask, task);
  pushgrasp::plan_request_t req{};
  req.request_id = 3;
  req.task_id = 5;
  req.object = task.object;
  req.start = task.start;
  req.goal = task.goal;
  req.mode = "push";
  req.rule = "paper";
  logEvent(log, 2, messaging::kChannelPlanRequest, req);
  pushgrasp::plan_t pm = messaging::toMsg(p);
  pm.task_id = 5;
  logEvent(log, 3, messaging::kChannelPlan, pm);
  if (arm) {
    const core::Config cfg = core::loadConfig(fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml");
    const kinematics::Robot robot = kinematics::loadRobot(cfg.robot_file, cfg.table);
    std::int64_t t = 3;
    logMotion(log, t, 7, 0, "contact", robot.chain.jointNames(), *arm);
    const Eigen::VectorXd lo = robot.chain.lowerLimits();
    logMotion(log, t, 8, 0, "retreat", robot.chain.jointNames(), std::vector<double>(lo.data(), lo.data() + lo.size()));
    // garbage on both driver channels: counted and skipped, the rest of the log still read
    std::string junk = "not a message";
    for (const char* ch : {messaging::kChannelArmCommand, messaging::kChannelArmState}) {
      lcm::LogEvent ev;
      ev.eventnum = 0;
      ev.timestamp = ++t;
      ev.channel = ch;
      ev.datalen = static_cast<int32_t>(junk.size());
      ev.data = junk.data();
      REQUIRE(log.writeEvent(&ev) == 0);
    }
  }
  pushgrasp::object_state_t st{};
  st.task_id = 5;
  st.action_index = 1;
  st.pose = messaging::toMsg(core::ObjectPose{0.09, 0.07, 0});
  st.on_table = true;
  logEvent(log, 4, messaging::kChannelObjectState, st);
  p.request_id = 4;
  p.start = {0.09, 0.07, 0};
  p.actions.erase(p.actions.begin());
  p.actions[0].before = p.start;
  p.tree = {{p.start, -1}, {p.final_pose, 0}};
  pm = messaging::toMsg(p);
  pm.task_id = 5;
  logEvent(log, 5, messaging::kChannelPlan, pm);
  st.action_index = 2;
  st.pose = messaging::toMsg(core::ObjectPose{0.12, 0.065, 0});
  logEvent(log, 6, messaging::kChannelObjectState, st);
  pushgrasp::exec_status_t es{};
  es.task_id = 5;
  es.state = "reached";
  es.message = "goal reached";
  es.actions_done = 2;
  es.replans = 1;
  es.pose = st.pose;
  es.distance = 0.005;
  es.planned_probability = 0.36;
  logEvent(log, 7, messaging::kChannelExecStatus, es);
}
}  // namespace

TEST_CASE("report: report run writes a page per plan and an index.html, plan --log picks a request", "[report][cli]") {
  const fs::path d = scratch("run");
  writeRunLog(d / "run.lcmlog");
  const Run r = run("run " + (d / "run.lcmlog").string() + " --out " + (d / "out").string(), d);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(fs::exists(d / "out" / "task_5_plan_1.png"));
  CHECK(fs::exists(d / "out" / "task_5_plan_2.png"));
  const std::string index = core::readFile(d / "out" / "index.html");
  CHECK(index.find("task_5_plan_2.png") != std::string::npos);
  CHECK(index.find("reached") != std::string::npos);
  CHECK(index.find("0.50 cm") != std::string::npos);  // final distance

  const Run p = run("plan --log " + (d / "run.lcmlog").string() + " --request 3 --out " + (d / "p").string(), d);
  INFO(p.err);
  REQUIRE(p.code == 0);
  CHECK(fs::exists(d / "p" / "plan_3.png"));
  checkUsageError(run("plan --log " + (d / "run.lcmlog").string() + " --request 99 --out " + (d / "p").string(), d));
  checkUsageError(run("run " + (d / "none.lcmlog").string() + " --out " + (d / "p").string(), d));
  core::writeFileAtomic(d / "junk.lcmlog", "junk junk junk");
  checkUsageError(run("run " + (d / "junk.lcmlog").string() + " --out " + (d / "p").string(), d));
}

TEST_CASE("report: report run draws the arm at an action's measured posture (ARM_STATE)", "[report][cli][arm]") {
  const fs::path d = scratch("run-arm");
  writeRunLog(d / "none.lcmlog");
  const core::Config cfg = core::loadConfig(fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml");
  const kinematics::Robot robot = kinematics::loadRobot(cfg.robot_file, cfg.table);
  const Eigen::VectorXd mid = robot.chain.midLimits();
  std::vector<double> q(mid.data(), mid.data() + mid.size());
  writeRunLog(d / "arm.lcmlog", &q);
  q[3] += 0.6;  // another shoulder pitch
  writeRunLog(d / "bent.lcmlog", &q);
  for (const char* name : {"none", "arm", "bent"}) {
    const Run r = run(std::string("run ") + (d / (std::string(name) + ".lcmlog")).string() + " --out " + (d / name).string(), d);
    INFO(name << ": " << r.err);
    REQUIRE(r.code == 0);
  }
  const auto page = [&](const char* run, int plan) {
    return core::readFile(d / run / ("task_5_plan_" + std::to_string(plan) + ".png"));
  };
  // the arm is drawn on the page of the plan whose action it executed, at the measured posture
  CHECK(page("arm", 1) != page("none", 1));
  CHECK(page("bent", 1) != page("arm", 1));
  CHECK(page("arm", 2) == page("none", 2));
  CHECK(core::readFile(d / "arm" / "index.html").find("2 undecodable messages skipped") != std::string::npos);
  // the same log, the same pages
  REQUIRE(run("run " + (d / "arm.lcmlog").string() + " --out " + (d / "again").string(), d).code == 0);
  CHECK(page("again", 1) == page("arm", 1));
}

TEST_CASE("report: report --help teaches with examples", "[report][cli]") {
  const fs::path d = scratch("help");
  const Run r = run("--help", d);
  CHECK(r.code == 0);
  CHECK(r.out.find("Examples:") != std::string::npos);
  CHECK(r.out.find("model") != std::string::npos);
}

TEST_CASE("report: report robot draws the collision model at a posture, bad postures exit 2", "[report][cli][robot]") {
  const fs::path d = scratch("robot");
  const Run a = run("robot --out " + (d / "a").string(), d);
  INFO(a.err);
  REQUIRE(a.code == 0);
  CHECK(a.out.find("shapes") != std::string::npos);
  const std::string png = core::readFile(d / "a" / "robot.png");
  CHECK(png.substr(1, 3) == "PNG");
  // the same posture gives the same bytes; another posture another image
  REQUIRE(run("robot --out " + (d / "b").string(), d).code == 0);
  CHECK(core::readFile(d / "b" / "robot.png") == png);
  const Run bent = run("robot --joints 0,0,0,-60,40,20,60,0,0,0 --out " + (d / "c").string(), d);
  INFO(bent.err);
  REQUIRE(bent.code == 0);
  CHECK(core::readFile(d / "c" / "robot.png") != png);
  const Run ik = run("robot --at 0.15,0.10,0.05,18 --out " + (d / "e").string(), d);
  INFO(ik.err);
  CHECK(ik.code == 0);
  checkUsageError(run("robot --joints 1,2 --out " + (d / "x").string(), d));
  checkUsageError(run("robot --joints 0,0,0,0,0,0,0,0,0,900 --out " + (d / "x").string(), d));
  checkUsageError(run("robot --at 0.15,0.15,0.03,99 --out " + (d / "x").string(), d));
  checkUsageError(run("robot --at 5,5,5,0 --out " + (d / "x").string(), d));
  checkUsageError(run("robot --at 0.1,0.1 --out " + (d / "x").string(), d));
}
