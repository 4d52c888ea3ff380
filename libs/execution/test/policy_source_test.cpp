// The executor following the optimal policy (PolicyPlanSource): in a world whose pushes do
// exactly what the push model says, the executed success rate is the policy's optimum (the
// gambler's ruin of a one-lane table, in closed form), every state is asked anew and nothing
// is replanned.
#include "pushgrasp/execution/executor.hpp"
#include "pushgrasp/execution/policy_source.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace pushgrasp;
using core::ObjectPose;

namespace {

const core::ObjectDims kCube{0.03, 0.03, 0.03};

// every side facet: one local cell along the push with weight n_forward, one against it with
// n_back; the orientation never changes (as libs/planning's policy test)
learning::PushModel forwardBack(double n_forward, double n_back) {
  learning::PushModel m(kCube, 0.03, 0);
  const auto parts = core::objectParts(kCube);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < m.parts(); ++p) {
      if (!m.pushable(12 * c, p)) continue;
      const Eigen::Vector3d d = core::orientationRotation(12 * c) * (-parts[static_cast<std::size_t>(p)].normal);
      const int cx = std::abs(d.x()) > 0.5 ? (d.x() > 0 ? 2 : 0) : 1;
      const int ry = std::abs(d.y()) > 0.5 ? (d.y() > 0 ? 0 : 2) : 1;
      const int forward = 3 * ry + cx;
      m.add(12 * c, p, forward, 12 * c, n_forward);
      m.add(12 * c, p, 8 - forward, 12 * c, n_back);
    }
  return m;
}

// a lane one cube wide and 30 cm long
core::TableConfig lane() {
  core::TableConfig t;
  t.size_x_m = 0.30;
  t.size_y_m = 0.03;
  return t;
}

// a world that does what the model says, written without the model: a push moves the cube
// 3 cm along the push direction with probability p_forward, else 3 cm against it; the cube falls
// when its footprint leaves the lane; observations are exact
class ForwardBackWorld : public execution::World {
 public:
  ForwardBackWorld(const core::TableConfig& t, double p_forward) : table_(t), p_(p_forward) {}
  std::string name() const override { return "forward-back"; }
  std::string engine() const override { return ""; }
  execution::WorldStatus reset(const execution::TaskSpec& task, std::string&) override {
    pose_ = task.start;
    on_table_ = true;
    rng_.seed(task.seed);
    return execution::WorldStatus::Done;
  }
  execution::WorldStatus observe(execution::Observation& seen, std::string&) override {
    seen.pose = pose_;
    seen.position_W = Eigen::Vector3d(pose_.x, pose_.y, 0.015);
    seen.on_table = on_table_;
    return execution::WorldStatus::Done;
  }
  Eigen::Isometry3d truePose() const override {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(pose_.x, pose_.y, 0.015);
    return X;
  }
  execution::ActionReport push(const execution::Observation&, const execution::PushCommand& cmd) override {
    ++pushes;
    const double step = std::uniform_real_distribution<double>(0, 1)(rng_) < p_ ? 0.03 : -0.03;
    pose_.x += step * cmd.direction_W.x();
    pose_.y += step * cmd.direction_W.y();
    const double half = 0.015, eps = 1e-9;  // the cube's half side
    on_table_ = pose_.x >= half - eps && pose_.x <= table_.size_x_m - half + eps && pose_.y >= half - eps &&
                pose_.y <= table_.size_y_m - half + eps;
    return {};
  }
  execution::ActionReport graspAndPlace(const execution::Observation&, const execution::GraspCommand&) override {
    ++grasps;
    return {};
  }
  int pushes = 0, grasps = 0;

 private:
  core::TableConfig table_;
  double p_;
  ObjectPose pose_;
  bool on_table_ = true;
  std::mt19937_64 rng_;
};

double ruin(int k, int N, double p) {
  const double r = (1 - p) / p;
  return (1 - std::pow(r, k)) / (1 - std::pow(r, N));
}

struct Lane {
  core::Config cfg;
  learning::PushModel pm = forwardBack(8, 2);
  reachability::ReachMap map;
  planning::PolicyParams pp;
  Lane() {
    cfg.table = lane();
    const auto& t = cfg.table;
    // larger than the table on every side: every push allowed, also at the ends
    map = reachability::ReachMap::ubiquitous(t.nx() + 2, t.ny() + 2, t.nz(), t.cell_size_m,
                                             Eigen::Vector3d(-t.cell_size_m, -t.cell_size_m, 0));
    pp.cell_m = 0.015;
    pp.tolerance = 1e-12;
    pp.threads = 1;
  }
  core::ObjectClass cls() const { return core::classify(kCube); }
  execution::PolicyPlanSource source(std::vector<planning::Obstacle> obstacles = {}) const {
    return {cfg, map, {{cls(), pm}}, {}, planning::PlannerConfig{planning::PlannerParams{}, std::move(obstacles)}, pp};
  }
  execution::TaskSpec task(const ObjectPose& start, std::uint64_t seed) const {
    execution::TaskSpec t;
    t.task_id = static_cast<std::int64_t>(seed);
    t.seed = seed;
    t.object.dims = kCube;
    t.object.cls = cls();
    t.object.name = "cube";
    t.start = start;
    t.goal = {0.15, 0.015, 0};
    t.mode = "push";
    t.replanning = false;  // the policy asks at every state anyway
    return t;
  }
  execution::ExecSettings settings() const {
    execution::ExecSettings s;
    s.table = cfg.table;
    s.max_actions = 200;
    return s;
  }
};

}  // namespace

TEST_CASE("policy source: executed in the model's own world, the success rate is the optimum", "[execution][policy]") {
  Lane lane;
  auto source = lane.source();
  ForwardBackWorld world(lane.cfg.table, 0.8);
  // from x = 1.5 cm the goal region (|dx| <= 3 cm of 15 cm) is 5 steps of 3 cm up, the edge one
  // step down: the gambler's ruin from 1 of 5 with p = 0.8
  const ObjectPose start{0.015, 0.015, 0};
  const double optimum = ruin(1, 5, 0.8);
  const int runs = 400;
  int reached = 0;
  for (int k = 0; k < runs; ++k) {
    const execution::TaskResult r = execution::runTask(lane.task(start, 1000 + k), lane.settings(), world, source, {});
    INFO("run " << k << ": " << r.message);
    reached += r.reached;
    REQUIRE(r.replans == 0);
    CHECK(r.planned_probability == Approx(optimum).epsilon(1e-5));
    // one request before the first action and one after every action that did not end the task
    CHECK(static_cast<int>(r.plans.size()) == std::max(1, r.actions));
    for (const planning::Plan& p : r.plans) CHECK(p.success_probability > 0);
    if (!r.reached) CHECK(r.message == "the object fell off the table");
  }
  CHECK(source.solved() == 1);  // one goal, solved once
  CHECK(world.grasps == 0);
  // binomial standard deviation sqrt(0.75 * 0.25 / 400) = 0.022: within 3.5 of them
  const double rate = static_cast<double>(reached) / runs;
  INFO("executed " << rate << ", optimum " << optimum);
  CHECK(std::abs(rate - optimum) < 0.075);
}

TEST_CASE("policy source: the configured obstacles stand in the policy's way", "[execution][policy]") {
  Lane lane;
  const ObjectPose start{0.045, 0.015, 0}, goal{0.15, 0.015, 0};
  auto open = lane.source();
  CHECK(open.policyFor(lane.cls(), goal, planning::PlanMode::Push).valueAt(start) > 0.5);
  planning::Obstacle wall;  // across the lane between the start and the goal
  wall.center_W = Eigen::Vector2d(0.09, 0.015);
  wall.half_size = Eigen::Vector2d(0.004, 0.03);
  auto blocked = lane.source({wall});
  CHECK(blocked.policyFor(lane.cls(), goal, planning::PlanMode::Push).valueAt(start) == 0);
}

TEST_CASE("policy source: a given policy is used for its goal, bad ones are refused", "[execution][policy]") {
  Lane lane;
  auto solved = lane.source();
  const planning::Policy pol = solved.policyFor(lane.cls(), {0.15, 0.015, 0}, planning::PlanMode::Push);
  auto given = lane.source();
  given.usePolicy(pol);
  ForwardBackWorld w1(lane.cfg.table, 0.8), w2(lane.cfg.table, 0.8);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto a = execution::runTask(lane.task({0.045, 0.015, 0}, seed), lane.settings(), w1, solved, {});
    const auto b = execution::runTask(lane.task({0.045, 0.015, 0}, seed), lane.settings(), w2, given, {});
    CHECK(a.reached == b.reached);
    CHECK(a.actions == b.actions);
  }
  CHECK(given.solved() == 0);  // never solved: the given policy answered every request

  planning::Policy other = pol;
  other.table_x_m = 0.315;  // a consistent policy of a longer lane
  other.nx = 22;
  other.value.assign(static_cast<std::size_t>(other.states()), 0.0f);
  other.action.assign(static_cast<std::size_t>(other.states()), {});
  CHECK_THROWS_WITH(given.usePolicy(other), Catch::Contains("0.315") && Catch::Contains("table"));
  other = pol;
  other.object_class = "LLL";
  CHECK_THROWS_WITH(given.usePolicy(other), Catch::Contains("LLL"));
  other = pol;
  other.value.pop_back();
  CHECK_THROWS_AS(given.usePolicy(other), std::invalid_argument);

  // a request the policy cannot answer says why (mixed needs a grasp model)
  execution::TaskSpec t = lane.task({0.045, 0.015, 0}, 1);
  t.mode = "mixed";
  std::string why;
  CHECK_FALSE(given.plan(execution::makeRequest(t, t.start, 0), why));
  CHECK(why.find("grasp") != std::string::npos);
}

TEST_CASE("planner kinds: rrt and policy, lists checked", "[execution][policy]") {
  using execution::PlannerKind;
  CHECK(execution::parsePlannerKind("rrt") == PlannerKind::Rrt);
  CHECK(execution::parsePlannerKind("policy") == PlannerKind::Policy);
  CHECK_THROWS_WITH(execution::parsePlannerKind("mdp"), Catch::Contains("'mdp'"));
  CHECK(execution::parsePlannerList("rrt,policy") == std::vector<PlannerKind>{PlannerKind::Rrt, PlannerKind::Policy});
  CHECK_THROWS_WITH(execution::parsePlannerList("policy,policy"), Catch::Contains("twice"));
  CHECK_THROWS(execution::parsePlannerList(""));
  CHECK_THROWS(execution::parsePlannerList("rrt,"));
}
