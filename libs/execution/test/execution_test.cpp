// libs/execution: the executor loop over the World interface, and the point world.
#include "pushgrasp/execution/bench_tasks.hpp"
#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/learning_bench.hpp"
#include "pushgrasp/execution/point_world.hpp"
#include "pushgrasp/execution/motion.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

using namespace pushgrasp;

namespace {

struct Fixture {
  core::Config cfg = core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  execution::ExecSettings settings;
  execution::TaskSpec task() const {
    execution::TaskSpec t;
    t.task_id = 7;
    t.seed = 11;
    t.object = cfg.object(core::ObjectClass::SSL);
    t.start = {0.15, 0.15, core::parseOrientation("90:0:0")};
    t.goal = {0.10, 0.15, core::parseOrientation("90:0:0")};
    t.replanning = false;
    return t;
  }
};

/// Answers every request with the same plan: `pushes` pushes of part `part`.
class ScriptedPlans : public execution::PlanSource {
 public:
  ScriptedPlans(int part, int pushes) : part_(part), pushes_(pushes) {}
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string&) override {
    planning::Plan p;
    p.request_id = request.request_id;
    p.status = planning::PlanStatus::Approximate;
    p.success_probability = 0.5;
    for (int i = 0; i < pushes_; ++i) {
      planning::PlanAction a;
      a.kind = planning::ActionKind::Push;
      a.part = part_;
      a.expected = messaging::fromMsg(request.goal);
      p.actions.push_back(a);
    }
    ++requests;
    return p;
  }
  int requests = 0;

 private:
  int part_, pushes_;
};

/// A point world that stops answering after `answers` observations.
class FailingWorld : public execution::PointWorld {
 public:
  FailingWorld(const Fixture& f, int answers) : PointWorld(f.cfg.table, f.learner, f.settings.noise), answers_(answers) {}
  execution::WorldStatus observe(execution::Observation& seen, std::string& why) override {
    if (answers_-- <= 0) {
      why = "no object state for 2.0 s";
      return execution::WorldStatus::Failed;
    }
    return PointWorld::observe(seen, why);
  }

 private:
  int answers_;
};

}  // namespace

TEST_CASE("the point world places the object at the task's start and observes it with seeded noise", "[execution]") {
  Fixture f;
  execution::PointWorld a(f.cfg.table, f.learner, f.settings.noise), b(f.cfg.table, f.learner, f.settings.noise);
  std::string why;
  const execution::TaskSpec t = f.task();
  REQUIRE(a.reset(t, why) == execution::WorldStatus::Done);
  REQUIRE(b.reset(t, why) == execution::WorldStatus::Done);
  CHECK(a.name() == "point");
  CHECK(a.engine() == "bullet");
  execution::Observation oa, ob;
  REQUIRE(a.observe(oa, why) == execution::WorldStatus::Done);
  REQUIRE(b.observe(ob, why) == execution::WorldStatus::Done);
  CHECK(oa.position_W == ob.position_W);  // same seed, same noise
  CHECK(oa.on_table);
  CHECK(std::abs(oa.position_W.x() - 0.15) < 0.01);
  CHECK(std::abs(a.truePose().translation().y() - 0.15) < 1e-3);
  CHECK(oa.pose.ori == t.start.ori);
}

TEST_CASE("a push in the point world moves the object along the push, the same seed gives the same run", "[execution]") {
  Fixture f;
  const execution::TaskSpec t = f.task();
  ScriptedPlans plans(0, 1);  // part 0: on facet X+, pushed towards -x
  execution::PointWorld w(f.cfg.table, f.learner, f.settings.noise);
  const execution::TaskResult r1 = execution::runTask(t, f.settings, w, plans, {});
  const execution::TaskResult r2 = execution::runTask(t, f.settings, f.learner, f.cfg.table, plans, {});
  REQUIRE(r1.actions == 1);
  CHECK_FALSE(r1.world_failed);
  CHECK(r1.final_pose.x < t.start.x - 0.01);  // pushed into the X+ facet: the box went towards -x
  CHECK(r1.final_pose.x == r2.final_pose.x);   // the legacy call is the point world
  CHECK(r1.final_pose.y == r2.final_pose.y);
  CHECK(r1.final_pose.ori == r2.final_pose.ori);
  CHECK(r1.message == r2.message);
  CHECK(r1.sim_time_s > 0);
}

TEST_CASE("a world that stops answering ends the task failed with its reason", "[execution]") {
  Fixture f;
  const execution::TaskSpec t = f.task();
  ScriptedPlans plans(0, 3);
  SECTION("silent from the start") {
    FailingWorld w(f, 0);
    const execution::TaskResult r = execution::runTask(t, f.settings, w, plans, {});
    CHECK_FALSE(r.reached);
    CHECK(r.world_failed);
    CHECK(r.actions == 0);
    CHECK(plans.requests == 0);
    CHECK(r.message == "the point world: no object state for 2.0 s");
  }
  SECTION("silent after the first action") {
    FailingWorld w(f, 1);
    std::vector<std::string> states;
    execution::ExecEvents ev;
    ev.status = [&](const pushgrasp::exec_status_t& s) { states.push_back(s.state); };
    const execution::TaskResult r = execution::runTask(t, f.settings, w, plans, ev);
    CHECK(r.world_failed);
    CHECK(r.actions == 1);
    REQUIRE_FALSE(states.empty());
    CHECK(states.back() == "failed");
  }
}

TEST_CASE("world names", "[execution]") {
  CHECK(execution::worldFromName("point") == execution::WorldKind::Point);
  CHECK(execution::worldFromName("arm") == execution::WorldKind::Arm);
  CHECK(execution::worldName(execution::worldFromName("lcm")) == "lcm");
  CHECK_THROWS_AS(execution::worldFromName("gazebo"), std::invalid_argument);
}

TEST_CASE("random lying-box tasks keep the box's footprint on the table, start and goal", "[execution]") {
  const Fixture f;
  const core::ObjectDims dims = f.cfg.object(core::ObjectClass::SSL).dims;  // 3 x 3 x 10 cm
  const auto inside = [&](const core::ObjectPose& p) {
    for (const Eigen::Vector2d& c : core::footprint(dims, p.ori, p.x, p.y))
      if (c.x() < 0 || c.x() > f.cfg.table.size_x_m || c.y() < 0 || c.y() > f.cfg.table.size_y_m) return false;
    return true;
  };
  // bench-learning's 150 random tasks of 200 for three seeds (seed 2's tasks 75 and 173 had goals
  // whose footprint reached over the edge), and exec bench's 50
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const std::vector<execution::BenchCase> tasks = execution::randomLyingBoxTasks(150, seed, dims, f.cfg.table);
    REQUIRE(tasks.size() == 150);
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      INFO("seed " << seed << ", random task " << i);
      CHECK(inside(tasks[i].start));
      CHECK(inside(tasks[i].goal));
      CHECK(core::poseDistance(tasks[i].start, tasks[i].goal) > 0.06);
    }
    const std::vector<execution::BenchCase> again = execution::randomLyingBoxTasks(150, seed, dims, f.cfg.table);
    CHECK(again.back().goal == tasks.back().goal);
    const std::vector<execution::BenchCase> seq = execution::learningTaskSequence(200, seed, dims, f.cfg.table);
    for (const execution::BenchCase& k : seq) CHECK((inside(k.start) && inside(k.goal)));
  }
  // the rule itself: a lying 10 cm box whose centre is 1 cm from an edge always overhangs it, at
  // the table's centre it never does; a smaller box may come closer to the edge
  for (int ori = 12; ori < 24; ++ori) {
    CHECK(execution::footprintOnTable(dims, f.cfg.table, {0.15, 0.15, ori}));
    CHECK_FALSE(execution::footprintOnTable(dims, f.cfg.table, {0.01, 0.15, ori}));
    CHECK_FALSE(execution::footprintOnTable(dims, f.cfg.table, {0.15, 0.29, ori}));
  }
  const core::ObjectDims dice = f.cfg.object(core::ObjectClass::SSS).dims;  // 2.5 cm
  CHECK(execution::footprintOnTable(dice, f.cfg.table, {0.0125, 0.0125, 12}));
  CHECK_FALSE(execution::footprintOnTable(dice, f.cfg.table, {0.012, 0.15, 12}));
}

namespace {

/// A point world that asks for arm motions and records the pushes it executes.
class ArmLikeWorld : public execution::PointWorld {
 public:
  explicit ArmLikeWorld(const Fixture& f) : PointWorld(f.cfg.table, f.learner, f.settings.noise) {}
  bool needsArmMotions() const override { return true; }
  execution::ActionReport push(const execution::Observation& seen, const execution::PushCommand& cmd) override {
    executed.push_back(cmd);
    return PointWorld::push(seen, cmd);
  }
  std::vector<execution::PushCommand> executed;
};

/// Motions whose approach is infeasible for the first `infeasible` pushes asked, feasible after.
class RefusingMotions : public execution::MotionPlanner {
 public:
  explicit RefusingMotions(int infeasible) : infeasible_(infeasible) {}
  std::vector<execution::JointPath> push(const Eigen::VectorXd&, bool, const execution::Observation&, const core::ObjectSpec&,
                                         const execution::PushCommand& cmd) override {
    asked.push_back(cmd.X_WG);
    execution::JointPath approach;
    approach.q = {Eigen::VectorXd::Zero(1)};
    approach.time_s = {0.0};
    approach.feasible = static_cast<int>(asked.size()) > infeasible_;
    if (!approach.feasible) approach.why = "no collision-free path";
    return {approach};
  }
  std::vector<execution::JointPath> graspAndPlace(const Eigen::VectorXd&, bool, const execution::Observation&,
                                                  const core::ObjectSpec&, const execution::GraspCommand&) override {
    return {};
  }
  std::vector<Eigen::Isometry3d> asked;

 private:
  int infeasible_;
};

/// One push per plan, of the lowest part the request does not name as refused (all refused:
/// no plan); records every request. `obey = false`: part 0 whatever the request says.
class RefusalAwarePlans : public execution::PlanSource {
 public:
  explicit RefusalAwarePlans(bool obey = true) : obey_(obey) {}
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string& why) override {
    requests.push_back(request);
    const planning::PlanRequest r = messaging::fromMsg(request);
    int part = 0;
    while (obey_ && std::find(r.refused.begin(), r.refused.end(),
                              planning::RefusedAction{planning::ActionKind::Push, part}) != r.refused.end())
      ++part;
    if (part >= 2) {
      why = "every part refused";
      return std::nullopt;
    }
    planning::Plan p;
    p.request_id = request.request_id;
    p.status = planning::PlanStatus::Approximate;
    p.success_probability = 0.5;
    planning::PlanAction a;
    a.kind = planning::ActionKind::Push;
    a.part = part;
    a.expected = messaging::fromMsg(request.goal);
    p.actions.push_back(a);
    return p;
  }
  std::vector<pushgrasp::plan_request_t> requests;

 private:
  bool obey_;
};

}  // namespace

TEST_CASE("an arm motion found infeasible is never executed: another roll of the part, else refused and replanned",
          "[execution][refuse]") {
  Fixture f;
  ArmLikeWorld w(f);
  SECTION("the plan's roll infeasible, the next one feasible: that one is executed") {
    RefusingMotions motions(1);
    ScriptedPlans plans(0, 1);
    const execution::TaskResult r = execution::runTask(f.task(), f.settings, w, plans, {}, nullptr, &motions);
    REQUIRE(motions.asked.size() == 2);
    REQUIRE(w.executed.size() == 1);
    CHECK(r.refused_actions == 0);
    CHECK(w.executed[0].X_WG.isApprox(motions.asked[1]));
    CHECK_FALSE(w.executed[0].X_WG.linear().isApprox(motions.asked[0].linear()));  // another gripper orientation
    CHECK(w.executed[0].X_WG.translation().isApprox(motions.asked[0].translation()));  // at the same part
  }
  SECTION("every roll infeasible, no replanning: nothing moves, the task fails with the reason") {
    RefusingMotions motions(1000);
    ScriptedPlans plans(0, 1);
    const execution::TaskResult r = execution::runTask(f.task(), f.settings, w, plans, {}, nullptr, &motions);
    CHECK(motions.asked.size() == 4);  // the facet's four table III rows
    CHECK(w.executed.empty());
    CHECK_FALSE(r.reached);
    CHECK(r.actions == 0);
    CHECK(r.refused_actions == 1);
    CHECK(r.message == "action 1 refused: no feasible arm motion for push part 0: approach (no collision-free path)");
  }
  SECTION("every roll infeasible, replanning: the next request names the refused push, in the task's mode, not as a replan") {
    RefusingMotions motions(4);  // the first push's four rolls
    RefusalAwarePlans plans;
    execution::TaskSpec t = f.task();
    t.replanning = true;
    execution::ExecSettings s = f.settings;
    s.max_replans = 0;  // a refusal needs no replan left
    std::vector<std::string> messages;
    execution::ExecEvents ev;
    ev.status = [&](const pushgrasp::exec_status_t& st) { messages.push_back(st.message); };
    const execution::TaskResult r = execution::runTask(t, s, w, plans, ev, nullptr, &motions);
    CHECK(r.refused_actions == 1);
    CHECK(r.replans == 0);
    REQUIRE(plans.requests.size() >= 2);
    CHECK(plans.requests[0].num_refused == 0);
    REQUIRE(plans.requests[1].num_refused == 1);
    CHECK(plans.requests[1].refused_kind[0] == 0);
    CHECK(plans.requests[1].refused_part[0] == 0);
    CHECK(plans.requests[1].mode == "mixed");
    CHECK(plans.requests[1].request_id != plans.requests[0].request_id);
    CHECK(plans.requests[1].seed != plans.requests[0].seed);
    REQUIRE_FALSE(w.executed.empty());
    CHECK(w.executed[0].part == 1);  // the part the planner chose instead
    CHECK(std::find_if(messages.begin(), messages.end(), [](const std::string& m) {
            return m.find("refused") != std::string::npos && m.find("planning again without it") != std::string::npos;
          }) != messages.end());
  }
  SECTION("every part refused: the planner finds nothing and the task fails with both reasons") {
    RefusingMotions motions(1000);
    RefusalAwarePlans plans;
    execution::TaskSpec t = f.task();
    t.replanning = true;
    execution::ExecSettings s = f.settings;
    s.search_retries = 0;
    const execution::TaskResult r = execution::runTask(t, s, w, plans, {}, nullptr, &motions);
    CHECK(w.executed.empty());
    CHECK(r.refused_actions == 2);
    CHECK(r.replans == 0);
    REQUIRE(plans.requests.size() == 3);
    CHECK(plans.requests[2].num_refused == 2);
    CHECK(r.message == "action 1 refused: no feasible arm motion for push part 1: approach (no collision-free path); "
                       "every part refused");
  }
  SECTION("a planner that offers a refused action again: the task ends after max_refusals") {
    RefusingMotions motions(1000);
    RefusalAwarePlans plans(false);
    execution::TaskSpec t = f.task();
    t.replanning = true;
    execution::ExecSettings s = f.settings;
    s.max_refusals = 3;
    const execution::TaskResult r = execution::runTask(t, s, w, plans, {}, nullptr, &motions);
    CHECK(w.executed.empty());
    CHECK_FALSE(r.reached);
    CHECK(r.refused_actions == 4);
    CHECK(plans.requests.size() == 4);
    CHECK(r.message.find("max_refusals 3") != std::string::npos);
  }
}
