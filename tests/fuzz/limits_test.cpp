// What outside input may cost (issue 8): a message or file claiming a huge array is refused
// before the allocation; absurd planning requests are refused with a reason; a URDF with
// thousands of links or a cycle is refused.
#include <catch2/catch.hpp>

#include "serve.hpp"

#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/kinematic_arm.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/object.hpp"
#include "pushgrasp/kinematics/chain.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/settings.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/messaging/log_file.hpp"
#include "pushgrasp/plan_t.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/planning/service.hpp"
#include "pushgrasp/reach_map_t.hpp"
#include "pushgrasp/transition_model_t.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <iostream>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace pushgrasp;

// --- what a check costs: peak virtual memory (VmPeak of /proc/self/status) of a child process ---
// Each check runs in a fresh child, so the peak is its own; outside sanitizer builds the child
// also runs under RLIMIT_AS (its address space now plus 1 GB), so a loader that tries to
// allocate gigabytes fails there instead of thrashing the machine.
#if defined(__SANITIZE_ADDRESS__)
#define PUSHGRASP_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PUSHGRASP_ASAN 1
#endif
#endif
#ifndef PUSHGRASP_ASAN
#define PUSHGRASP_ASAN 0
#endif

namespace {

long long statusKb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::atoll(line.c_str() + std::strlen(key));
  return -1;
}

struct Cost {
  int exit = -1;                 // 0: the check held (f returned true)
  long long peak_growth_kb = 0;  // VmPeak after minus before
};

/// Runs f (returning whether the input was refused as expected) in a child process.
template <class F>
Cost cost(F&& f) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const long long before = statusKb("VmPeak:");
    if (!PUSHGRASP_ASAN) {
      const rlim_t limit = static_cast<rlim_t>(statusKb("VmSize:") + (1 << 20)) * 1024;
      rlimit lim{limit, limit};
      ::setrlimit(RLIMIT_AS, &lim);
    }
    int code = 1;
    try {
      code = f() ? 0 : 1;
    } catch (const std::bad_alloc&) {
      code = 3;
    } catch (...) {
      code = 4;
    }
    const long long growth = statusKb("VmPeak:") - before;
    if (::write(fds[1], &growth, sizeof growth) != sizeof growth) code = 5;
    std::_Exit(code);
  }
  ::close(fds[1]);
  Cost c;
  if (::read(fds[0], &c.peak_growth_kb, sizeof c.peak_growth_kb) != sizeof c.peak_growth_kb) c.peak_growth_kb = -1;
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  c.exit = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return c;
}

template <class F>
bool refuses(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument&) {
    return true;
  }
  return false;
}

}  // namespace

namespace {

constexpr long long kSmallKb = 64 << 10;  // 64 MB: far below what the claimed arrays would take

std::string encodeMsg(const auto& m) {
  std::string b(static_cast<std::size_t>(m.getEncodedSize()), '\0');
  REQUIRE(m.encode(b.data(), 0, static_cast<int>(b.size())) == static_cast<int>(b.size()));
  return b;
}

void putInt32BE(std::string& b, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<char>((u >> (24 - 8 * i)) & 0xff);
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("pushgrasp-limits-" + std::to_string(::getpid()) + "-" + name);
}

}  // namespace

TEST_CASE("the measurement sees a big allocation", "[limits]") {
  const Cost c = cost([] {
    std::vector<char> v(256u << 20);
    v[100] = 1;
    return v[100] == 1;
  });
  CHECK(c.exit == 0);
  CHECK(c.peak_growth_kb >= (256 << 10));
}

TEST_CASE("a message claiming a huge array is refused before allocating it", "[limits]") {
  SECTION("plan_request_t with num_obstacles = 2^31 - 1") {
    const Cost c = cost([] {
      pushgrasp::plan_request_t m{};
      m.object.class_name = "SSL";
      std::string b = encodeMsg(m);
      putInt32BE(b, b.size() - 4, std::numeric_limits<std::int32_t>::max());  // the last field
      return m.decode(b.data(), 0, static_cast<int>(b.size())) < 0;
    });
    CHECK(c.exit == 0);
    CHECK(c.peak_growth_kb < kSmallKb);
  }
  SECTION("reach_map_t with num_done_bytes = 2^31 - 1") {
    const Cost c = cost([] {
      pushgrasp::reach_map_t m{};
      std::string b = encodeMsg(m);
      putInt32BE(b, b.size() - 4, std::numeric_limits<std::int32_t>::max());
      return m.decode(b.data(), 0, static_cast<int>(b.size())) < 0;
    });
    CHECK(c.exit == 0);
    CHECK(c.peak_growth_kb < kSmallKb);
  }
  SECTION("plan_t: 3 MB of zeros claiming an action per byte (cause 11)") {
    const Cost c = cost([] {
      pushgrasp::plan_t m{};
      m.status = pushgrasp::plan_t::SOLVED;
      m.mode = "push";
      std::string b = encodeMsg(m);
      const std::size_t at = b.size() - (4 + 4 + 4 + 4 + 6 * 8);  // num_actions of an empty plan
      b += std::string(3u << 20, '\0');
      putInt32BE(b, at, static_cast<std::int32_t>(3u << 20));
      pushgrasp::plan_t d;
      (void)d.decode(b.data(), 0, static_cast<int>(b.size()));
      return d.actions.size() < 40000;  // at most the bytes over an action's ~110-byte encoding
    });
    CHECK(c.exit == 0);
    CHECK(c.peak_growth_kb < kSmallKb);
  }
}

namespace {

std::string logEvent(const std::string& channel, std::uint32_t claimed_bytes, std::size_t real_bytes) {
  // an LCM log event: sync word, event number, timestamp, channel length, data length
  std::string f;
  const auto be = [&](std::uint64_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) f.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  be(0xEDA1DA01, 4);
  be(0, 8);
  be(1, 8);
  be(channel.size(), 4);
  be(claimed_bytes, 4);
  f += channel;
  f += std::string(real_bytes, '\0');
  return f;
}

}  // namespace

TEST_CASE("a log event claiming 2 GB is refused by every file loader before allocation (cause 1)", "[limits]") {
  const fs::path dir = scratch("claims");
  fs::create_directories(dir);
  for (const std::uint32_t claim : {0x7ffffff0u, 0x7fffffffu}) {
    std::ofstream(dir / "huge.pgmap", std::ios::binary) << logEvent("PUSHGRASP_REACH_MAP", claim, 64);
    std::ofstream(dir / "huge.pgmodel", std::ios::binary) << logEvent("PUSHGRASP_MODEL", claim, 64);
    std::ofstream(dir / "huge.pgplan", std::ios::binary) << logEvent("PUSHGRASP_PLAN", claim, 64);
    std::ofstream(dir / "huge.lcmlog", std::ios::binary)
        << logEvent("PUSHGRASP_ACTION_OUTCOME", 4, 4) << logEvent("PUSHGRASP_ACTION_OUTCOME", claim, 64);
    INFO("claimed " << claim << " bytes");
    const Cost map = cost([&] { return refuses([&] { (void)messaging::loadReachMap(dir / "huge.pgmap"); }); });
    CHECK(map.exit == 0);
    CHECK(map.peak_growth_kb < kSmallKb);
    const Cost model = cost([&] { return refuses([&] { (void)messaging::loadPushModel(dir / "huge.pgmodel"); }); });
    CHECK(model.exit == 0);
    CHECK(model.peak_growth_kb < kSmallKb);
    const Cost plan = cost([&] { return refuses([&] { (void)messaging::loadPlan(dir / "huge.pgplan"); }); });
    CHECK(plan.exit == 0);
    CHECK(plan.peak_growth_kb < kSmallKb);
    // an experience file: read to its end, the damage counted, nothing allocated for the claim
    const Cost exp = cost([&] {
      messaging::LogReader r(dir / "huge.lcmlog");
      messaging::LogEvent ev;
      int n = 0;
      while (r.next(ev) == messaging::LogReader::Next::Event) ++n;
      return n == 1 && r.truncated();
    });
    CHECK(exp.exit == 0);
    CHECK(exp.peak_growth_kb < kSmallKb);
  }
  // a device or a FIFO is no file: refused at once
  const Cost zero = cost([] { return refuses([] { (void)messaging::loadReachMap("/dev/zero"); }); });
  CHECK(zero.exit == 0);
  fs::remove_all(dir);
}

namespace {

plan::PlanService& service() {
  static plan::PlanService* s = [] {
    const core::Config cfg = core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
    planning::PlannerParams params = planning::loadPlannerParams(cfg.planner_file);
    params.time_limit_s = 0.05;
    params.max_targets = 20;
    auto* svc = new plan::PlanService(cfg, params);
    svc->setMap(reachability::ReachMap::ubiquitous(10, 10, 6, 0.03, Eigen::Vector3d(0, 0, 0)));
    const core::ObjectSpec& o = cfg.object(core::classFromName("SSL"));
    svc->setModels(learning::PushModel(o.dims, cfg.table.D_m, 1.0), std::nullopt);
    return svc;
  }();
  return *s;
}

pushgrasp::plan_request_t request() {
  pushgrasp::plan_request_t r{};
  r.request_id = 7;
  r.task_id = 3;
  r.seed = 1;
  r.object.name = "SSL";
  r.object.class_name = "SSL";
  r.object.dims[0] = 0.03;
  r.object.dims[1] = 0.03;
  r.object.dims[2] = 0.10;
  r.object.mass = 0.1;
  r.object.friction = 0.5;
  r.start.x = 0.20;
  r.start.y = 0.10;
  r.start.ori = 38;
  r.goal.x = 0.10;
  r.goal.y = 0.20;
  r.goal.ori = 60;
  r.mode = "push";
  r.rule = "paper";
  return r;
}

}  // namespace

TEST_CASE("a plan request with absurd parameters is refused with a reason", "[limits]") {
  const auto refused = [](pushgrasp::plan_request_t r, const std::string& field) {
    const pushgrasp::plan_t p = service().answer(r);
    CHECK(p.request_id == r.request_id);
    CHECK(p.status == pushgrasp::plan_t::FAILED);
    CHECK(p.reason.find(field) != std::string::npos);
  };
  pushgrasp::plan_request_t r = request();
  r.time_limit = 1e9;
  refused(r, "time_limit");
  r.time_limit = std::numeric_limits<double>::quiet_NaN();
  refused(r, "time_limit");
  r.time_limit = -1;
  refused(r, "time_limit");
  r = request();
  r.max_targets = 1000000000;
  refused(r, "max_targets");
  r.max_targets = -5;
  refused(r, "max_targets");
  r = request();
  r.num_obstacles = 1000000;  // claims more obstacles than it carries
  refused(r, "num_obstacles");
  r = request();
  r.mode = "teleport";
  refused(r, "mode");
  // refused actions: a count unlike its arrays or beyond 216, a kind other than push or grasp,
  // a part the object does not have
  r = request();
  r.num_refused = 3;  // claims more refused actions than it carries
  refused(r, "num_refused");
  r = request();
  r.num_refused = 217;
  r.refused_kind.assign(217, 0);
  r.refused_part.assign(217, 0);
  refused(r, "num_refused");
  r = request();
  r.num_refused = 1;
  r.refused_kind = {2};
  r.refused_part = {0};
  refused(r, "refused_kind");
  r.refused_kind = {0};
  r.refused_part = {-1};
  refused(r, "refused_part");
  r.refused_part = {30};  // the SSL box has 22 parts
  refused(r, "part 30");
  r.refused_part = {3};  // a part it has: planned without it
  CHECK(service().answer(r).reason.find("refused") == std::string::npos);
  // a sane request still plans (and fast: the service's own limits apply)
  const pushgrasp::plan_t ok = service().answer(request());
  CHECK(ok.request_id == 7);
  CHECK(ok.time_ms < 5000);
}

TEST_CASE("planner parameters beyond their range are refused (N, MaxTargets)", "[limits]") {
  planning::PlannerParams p;
  CHECK_THROWS_AS(p.set("pushes_per_step", "1000000000"), std::invalid_argument);
  CHECK_THROWS_AS(p.set("max_targets", "1000000000"), std::invalid_argument);
  CHECK_THROWS_AS(p.set("time_limit_s", "nan"), std::invalid_argument);
  const fs::path f = scratch("planner.yaml");
  std::ofstream(f) << "planner:\n  pushes_per_step: 1000000000\n";
  CHECK_THROWS_AS(planning::loadPlannerParams(f), std::invalid_argument);
  std::ofstream(f) << "planner:\n  max_targets: 1000000000\n";
  CHECK_THROWS_AS(planning::loadPlannerParams(f), std::invalid_argument);
  fs::remove(f);
}

namespace {

std::string chainUrdf(int links) {
  std::string u = "<robot name=\"long\">\n";
  for (int i = 0; i <= links; ++i) u += "<link name=\"l" + std::to_string(i) + "\"/>\n";
  for (int i = 0; i < links; ++i)
    u += "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"l" + std::to_string(i) +
         "\"/><child link=\"l" + std::to_string(i + 1) +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
  return u + "</robot>\n";
}

}  // namespace

TEST_CASE("a URDF with thousands of links or a cycle is refused", "[limits]") {
  // a normal long-ish chain loads
  CHECK(kinematics::parseChain(chainUrdf(20), "l0", "l20").dof() == 20);
  // thousands of links
  try {
    (void)kinematics::parseChain(chainUrdf(5000), "l0", "l5000", {}, "long.urdf");
    FAIL("a 5000-link URDF was accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("long.urdf") != std::string::npos);
  }
  // a cycle: l1 -> l2 -> l3 -> l1
  std::string cyc = "<robot name=\"cycle\"><link name=\"l0\"/><link name=\"l1\"/><link name=\"l2\"/><link name=\"l3\"/>";
  const auto joint = [](int j, int a, int b) {
    return "<joint name=\"j" + std::to_string(j) + "\" type=\"revolute\"><parent link=\"l" + std::to_string(a) +
           "\"/><child link=\"l" + std::to_string(b) +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  };
  cyc += joint(0, 1, 2) + joint(1, 2, 3) + joint(2, 3, 1) + "</robot>";
  CHECK_THROWS_AS(kinematics::parseChain(cyc, "l0", "l3", {}, "cycle.urdf"), std::invalid_argument);
  CHECK_THROWS_AS(kinematics::parseChain(cyc, "l1", "l3", {}, "cycle.urdf"), std::invalid_argument);
}

namespace {

/// A planner that answers every request with the same plan (a spoofed one, as anyone on the bus
/// could send).
class FixedPlanSource : public exec::PlanSource {
 public:
  explicit FixedPlanSource(planning::Plan p) : plan_(std::move(p)) {}
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string&) override {
    planning::Plan p = plan_;
    p.request_id = request.request_id;
    return p;
  }

 private:
  planning::Plan plan_;
};

}  // namespace

TEST_CASE("a spoofed plan cannot size the executor's work: poses off the table are refused (cause 13)", "[limits]") {
  const core::Config cfg = core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  const physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  exec::TaskSpec task;
  task.task_id = 1;
  task.object = cfg.object(core::classFromName("SSL"));
  task.start = {0.15, 0.15, 38};
  task.goal = {0.10, 0.20, 38};
  planning::Plan p;
  p.status = planning::PlanStatus::Solved;
  p.start = task.start;
  p.goal = task.goal;
  p.final_pose = task.goal;
  planning::PlanAction a;
  a.kind = planning::ActionKind::Grasp;
  a.before = {-3e4, 0.15, 38};  // the grasp's carry would span 30 km of arm trajectory
  a.expected = task.goal;
  a.gripper_position_W = Eigen::Vector3d(0.15, 0.15, 0.02);
  p.actions.push_back(a);
  CHECK_THAT(planning::planOutsideTable(p, cfg.table), Catch::Contains("pose before (-3e+04, 0.15) m is off the"));
  const Cost c = cost([&] {
    FixedPlanSource source(p);
    exec::KinematicArm arm(kinematics::loadRobot(cfg.robot_file, cfg.table));
    exec::ExecEvents events;
    events.trajectory = [](const pushgrasp::joint_trajectory_t&) {};
    const exec::TaskResult r = exec::runTask(task, exec::ExecSettings{}, learner, cfg.table, source, events, &arm);
    return !r.reached && r.message.find("refused the plan") != std::string::npos && r.actions == 0;
  });
  CHECK(c.exit == 0);
  CHECK(c.peak_growth_kb < 256 << 10);  // the scene and the robot model; no trajectory of 30 km
  // a plan of 10^4 + 1 actions is refused too
  planning::Plan many = p;
  many.actions.assign(planning::kMaxPlanActions + 1, p.actions[0]);
  CHECK_THAT(planning::planOutsideTable(many, cfg.table), Catch::Contains("more than 10000"));
  // a gripper far above the table, a push direction that is not unit
  planning::Plan high = p;
  high.actions[0].before = task.start;
  high.actions[0].gripper_position_W.z() = 50;
  CHECK_THAT(planning::planOutsideTable(high, cfg.table), Catch::Contains("gripper position"));
  high.actions[0].gripper_position_W.z() = 0.02;
  CHECK(planning::planOutsideTable(high, cfg.table).empty());
}

TEST_CASE("every shipped config file has no unknown key, a typo in any of them is refused with its path", "[limits][config]") {
  const fs::path src = PUSHGRASP_SOURCE_DIR "/config";
  const core::Config cfg = core::loadConfig(src / "pushgrasp.yaml");
  CHECK_NOTHROW(kinematics::loadRobot(cfg.robot_file, cfg.table));
  CHECK_NOTHROW(planning::loadPlannerParams(cfg.planner_file));
  CHECK_NOTHROW(physics::loadLearnerConfig(cfg.learner_file));
  CHECK_NOTHROW(exec::loadExecSettings(src / "executor.yaml"));
  CHECK_NOTHROW(kinematics::loadRobot(PUSHGRASP_SOURCE_DIR "/tests/data/test_arm_robot.yaml", cfg.table));
  // a typo in each: the message names the file and the dotted key. The copies live outside the
  // checkout, where no .venv is found above them: the URDF comes from the build's environment.
  ::setenv("PUSHGRASP_VENV", fs::path(PUSHGRASP_PYTHON).parent_path().parent_path().c_str(), 0);
  const fs::path dir = scratch("typos");
  fs::create_directories(dir);
  const auto typo = [&](const std::string& file, const std::string& from, const std::string& to) {
    std::ifstream in(src / file);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const std::size_t k = text.find(from);
    REQUIRE(k != std::string::npos);
    text.replace(k, from.size(), to);
    std::ofstream(dir / file) << text;
    return dir / file;
  };
  const auto error = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  const fs::path robot = typo("robot.yaml", "    center_rounds:", "    center_round:");
  CHECK(error([&] { kinematics::loadRobot(robot, cfg.table); }) ==
        robot.string() + ": robot.reach.center_round: unknown key (did you mean 'center_rounds'?)");
  // a typo of a required key is named as the unknown key it is
  CHECK(error([&] { kinematics::loadRobot(typo("robot.yaml", "    restarts: 1 ", "    restrats: 1 "), cfg.table); }) ==
        robot.string() + ": robot.reach.restrats: unknown key (did you mean 'restarts'?)");
  // reach.seed takes what --seed takes: any 64-bit unsigned integer, nothing else
  CHECK(kinematics::loadRobot(typo("robot.yaml", "    seed: 1 ", "    seed: 18446744073709551615 "), cfg.table).reach.seed ==
        18446744073709551615ull);
  CHECK_THAT(error([&] { kinematics::loadRobot(typo("robot.yaml", "    seed: 1 ", "    seed: -1 "), cfg.table); }),
             Catch::Contains("robot.reach.seed: expected a seed, an integer in [0, 18446744073709551615], got '-1'"));
  CHECK(error([&] { planning::loadPlannerParams(typo("planner.yaml", "  max_fail:", "  max_fial:")); }) ==
        (dir / "planner.yaml").string() + ": planner.max_fial: unknown key (did you mean 'max_fail'?)");
  CHECK(error([&] { physics::loadLearnerConfig(typo("learner.yaml", "    settle_steps:", "    settle_step:")); }) ==
        (dir / "learner.yaml").string() + ": learner.push.settle_step: unknown key (did you mean 'settle_steps'?)");
  CHECK(error([&] { exec::loadExecSettings(typo("executor.yaml", "  max_replans:", "  max_replan:")); }) ==
        (dir / "executor.yaml").string() + ": executor.max_replan: unknown key (did you mean 'max_replans'?)");
  // every physical quantity is bounded above too
  CHECK_THAT(error([&] { exec::loadExecSettings(typo("executor.yaml", "  drift_tolerance_m: 0.03", "  drift_tolerance_m: 1.0e300")); }),
             Catch::Contains("executor.drift_tolerance_m"));
  CHECK_THAT(error([&] {
               planning::loadPlannerConfig(typo("planner.yaml", "  obstacles: []",
                                                "  obstacles: [{center_m: [0.1, 0.1], half_size_m: [0.02, 0.02], height_m: 1.0e300}]"));
             }),
             Catch::Contains("height_m"));
  fs::remove_all(dir);
}
