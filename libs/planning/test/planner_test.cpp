#include "pushgrasp/planning/planner.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/learning/kinematic.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

using namespace pushgrasp;
using core::ObjectPose;
using planning::ActionKind;
using planning::Planner;
using planning::PlanMode;
using planning::PlanStatus;

namespace {

constexpr double kPi = 3.14159265358979323846;

core::ObjectDims ssl() { return {0.03, 0.03, 0.10}; }

core::TableConfig table() { return core::TableConfig{}; }  // 30 x 30 cm, 3 cm cells

reachability::ReachMap ubiquitous() {
  const auto t = table();
  return reachability::ReachMap::ubiquitous(t.nx(), t.ny(), t.nz(), t.cell_size_m,
                                            Eigen::Vector3d::Zero());
}

// the local cell (0-8, row-major in y then x) one cell along a push direction in W
int cellAlong(const Eigen::Vector3d& d) {
  const int cx = std::abs(d.x()) > 0.5 ? (d.x() > 0 ? 2 : 0) : 1;
  const int ry = std::abs(d.y()) > 0.5 ? (d.y() > 0 ? 0 : 2) : 1;
  return 3 * ry + cx;
}

/// Our rule with max_edge_risk 0.05 and a target budget: the edge tests' planner.
planning::PlannerParams edgeLimited(int max_targets) {
  planning::PlannerParams p;
  p.rule = planning::ActionRule::Progress;
  p.max_targets = max_targets;
  p.max_edge_risk = 0.05;
  return p;
}

// a model of the lying SSL whose every pushable facet (orientations 12 c) has the outcomes
// `outcomes(d)` gives for its push direction d in W: (local cell, count) pairs; the orientation
// never changes
template <class Outcomes>
learning::PushModel lyingModel(Outcomes outcomes) {
  learning::PushModel m(ssl(), 0.03, 0.0);
  const auto parts = core::objectParts(ssl());
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < m.parts(); ++p) {
      if (!m.pushable(12 * c, p)) continue;
      const Eigen::Vector3d d = core::orientationRotation(12 * c) * (-parts[p].normal);
      for (const auto& [cell, count] : outcomes(d)) m.add(12 * c, p, cell, 12 * c, count);
    }
  return m;
}

using Outcomes = std::vector<std::pair<int, int>>;

// pushing any side facet moves the object one local cell along the push with p = 0.8,
// otherwise it stays
learning::PushModel stepper() {
  return lyingModel([](const Eigen::Vector3d& d) { return Outcomes{{cellAlong(d), 8}, {4, 2}}; });
}

planning::Problem problem(const learning::PushModel& pm, const reachability::ReachMap& map,
                          const learning::GraspModel* gm = nullptr) {
  planning::Problem p;
  p.table = table();
  p.push_model = &pm;
  p.grasp_model = gm;
  p.map = &map;
  return p;
}

// the checks every plan must pass: a chain of expected transitions from the start to the final
// state, each push allowed by the map at the gripper pose of core and probable in the model
void checkPlan(const planning::Plan& plan, const learning::PushModel& pm,
               const reachability::ReachMap& map, double L = 0.03) {
  ObjectPose s = plan.start;
  double prob = 1, cost = 0;
  for (const auto& a : plan.actions) {
    CHECK(a.before == s);
    prob *= a.probability;
    cost += 1 - a.probability;
    CHECK(a.probability > 0);
    if (a.kind == ActionKind::Push) {
      const auto part = core::objectParts(pm.dims())[a.part];
      CHECK(pm.pushable(a.before.ori, a.part));
      const auto g = core::admissibleGripperOrientations(core::ActionType::Push, part.facet);
      REQUIRE(a.gripper_roll >= 0);
      REQUIRE(a.gripper_roll < 4);
      CHECK(a.gripper_ori == g[a.gripper_roll]);
      const auto gp = core::gripperInWorld(a.before, pm.dims(), part, a.gripper_ori);
      CHECK(gp.world_ori == a.gripper_world_ori);
      CHECK((gp.X_WG.translation() - a.gripper_position_W).norm() < 1e-9);
      CHECK(map.pushable(gp.X_WG.translation(), gp.world_ori));
      // the expected state is an outcome of the model row, with the reported probability
      const auto lo = core::toLocalOutcome(a.before, a.expected, L);
      CHECK(core::applyLocalOutcome(a.before, lo.cell, lo.ori, L) == a.expected);
      CHECK(pm.probability(a.before.ori, a.part, lo.cell, lo.ori) == Approx(a.probability));
    }
    s = a.expected;
  }
  CHECK(s == plan.final_pose);
  CHECK(plan.distance == Approx(core::poseDistance(plan.final_pose, plan.goal)).margin(1e-12));
  CHECK(plan.success_probability == Approx(prob));
  CHECK(plan.cost == Approx(cost));
  if (plan.status == PlanStatus::Solved) CHECK(plan.distance <= 0.03 + 1e-12);
  // the path is a chain of parents in the tree
  REQUIRE(!plan.path_nodes.empty());
  for (std::size_t i = 1; i < plan.path_nodes.size(); ++i) {
    const int k = plan.path_nodes[i];
    const int parent = plan.tree.at(k).parent;
    if (parent >= 0) CHECK(parent == plan.path_nodes[i - 1]);
  }
  CHECK(plan.tree.at(plan.path_nodes.front()).pose == plan.start);
}

const ObjectPose kCase1Start{0.20, 0.10, core::nearestOrientation(core::fixedXYZ({kPi, 0, kPi / 3}))};
const ObjectPose kCase1Goal{0.10, 0.20, core::nearestOrientation(core::fixedXYZ({0, -kPi / 2, 0}))};

}  // namespace

TEST_CASE("planner parameters: section V defaults from config/planner.yaml", "[planning]") {
  const auto p = planning::loadPlannerParams(std::string(PUSHGRASP_SOURCE_DIR) +
                                             "/config/planner.yaml");
  CHECK(p.goal_bias == Approx(0.1));
  CHECK(p.eps_m == Approx(0.001));
  CHECK(p.pushes_per_step == 300);
  CHECK(p.max_iter == 3);
  CHECK(p.max_fail == 3);
  CHECK(p.max_targets == 1000);
  CHECK(p.goal_threshold_m == Approx(0.03));
  CHECK(p.orientation_weight == Approx(0.03 / (kPi / 6)));
  planning::PlannerParams q;
  q.set("rule", "progress");
  CHECK(q.rule == planning::ActionRule::Progress);
  CHECK_THROWS_AS(q.set("rule", "ours"), std::invalid_argument);  // a request name, not a rule
  CHECK_THROWS_AS(q.set("goal_bias", "1.5"), std::invalid_argument);
  CHECK(q.goal_bias == Approx(0.1));  // a refused value changes nothing
  CHECK_THROWS_AS(q.set("nonsense", "1"), std::invalid_argument);
  CHECK(p.max_edge_risk == Approx(0.05));
  CHECK(p.unobserved_after == 60);
  q.set("max_edge_risk", "0.2");
  CHECK(q.max_edge_risk == Approx(0.2));
  CHECK_THROWS_AS(q.set("max_edge_risk", "1.5"), std::invalid_argument);
  CHECK_THROWS_AS(q.set("max_edge_risk", "nan"), std::invalid_argument);
  CHECK_THROWS_AS(planning::loadPlannerParams(core::ConfigReader::parse(
                      "planner:\n  max_edge_risk: -0.1\n", "test.yaml")),
                  std::invalid_argument);
  CHECK_THROWS_AS(planning::loadPlannerParams(core::ConfigReader::parse(
                      "planner:\n  pushes_per_step: 0\n", "test.yaml")),
                  std::invalid_argument);
}

TEST_CASE("every push of a plan is pushable in the map and probable in the model", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  // a map that allows only every other gripper world orientation: the planner must pick rolls
  auto map = ubiquitous();
  for (std::size_t i = 0; i < map.push.size(); ++i) map.push[i] = (i % 72) % 2 == 0;
  for (auto rule : {planning::ActionRule::Paper, planning::ActionRule::Progress}) {
    planning::PlannerParams params;
    params.rule = rule;
    Planner planner(problem(pm, map), params);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto plan = planner.solve(kCase1Start, kCase1Goal, PlanMode::Push, seed);
      INFO("rule " << planning::actionRuleName(rule) << " seed " << seed << " status "
                   << planning::statusName(plan.status) << " " << plan.reason);
      CHECK(plan.status != PlanStatus::InvalidStart);
      CHECK(!plan.actions.empty());
      checkPlan(plan, pm, map);
      for (const auto& a : plan.actions) CHECK(a.gripper_world_ori % 2 == 0);
    }
  }
}

TEST_CASE("replaying a plan's expected transitions reaches its final state", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  Planner planner(problem(pm, map), {});
  int solved = 0;
  for (std::uint64_t seed = 10; seed < 30; ++seed) {
    const auto plan = planner.solve(kCase1Start, kCase1Goal, PlanMode::Push, seed);
    checkPlan(plan, pm, map);
    solved += plan.status == PlanStatus::Solved;
    // tree statistics are consistent
    CHECK(plan.path_nodes.size() <= plan.tree.size());
    CHECK(plan.targets >= 1);
    CHECK(plan.targets <= 1000);
  }
  CHECK(solved >= 18);
}

TEST_CASE("same seed, same plan", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  Planner a(problem(pm, map), {});
  Planner b(problem(pm, map), {});
  for (std::uint64_t seed : {1ull, 99ull, 12345ull}) {
    const auto p = a.solve(kCase1Start, kCase1Goal, PlanMode::Push, seed);
    a.solve(kCase1Goal, kCase1Start, PlanMode::Push, seed + 1);  // reused buffers do not matter
    const auto q = b.solve(kCase1Start, kCase1Goal, PlanMode::Push, seed);
    const auto r = a.solve(kCase1Start, kCase1Goal, PlanMode::Push, seed);
    for (const auto* other : {&q, &r}) {
      REQUIRE(p.actions.size() == other->actions.size());
      for (std::size_t i = 0; i < p.actions.size(); ++i) {
        CHECK(p.actions[i].part == other->actions[i].part);
        CHECK(p.actions[i].gripper_roll == other->actions[i].gripper_roll);
        CHECK(p.actions[i].expected == other->actions[i].expected);
      }
      CHECK(p.targets == other->targets);
      CHECK(p.tree.size() == other->tree.size());
      CHECK(p.final_pose == other->final_pose);
    }
  }
}

TEST_CASE("a goal one push away is solved with one push", "[planning]") {
  const auto pm = stepper();
  const auto map = ubiquitous();
  for (auto rule : {planning::ActionRule::Paper, planning::ActionRule::Progress,
                    planning::ActionRule::Probability}) {
    planning::PlannerParams params;
    params.goal_bias = 1.0;          // the first target is the goal
    params.goal_threshold_m = 0.01;  // one push (3 cm) is not already "at the goal"
    params.rule = rule;
    Planner planner(problem(pm, map), params);
    for (int yaw = 0; yaw < 12; yaw += 5) {
      const ObjectPose start{0.15, 0.15, yaw};
      // one local cell along the object's +x (pushing its X- facet)
      const ObjectPose goal = core::applyLocalOutcome(start, 5, 0, 0.03);
      const auto plan = planner.solve(start, goal, PlanMode::Push, 7);
      REQUIRE(plan.status == PlanStatus::Solved);
      REQUIRE(plan.actions.size() == 1);
      CHECK(plan.actions[0].expected == goal);
      CHECK(plan.actions[0].probability == Approx(0.8));
      CHECK(plan.cost == Approx(0.2));
      CHECK(plan.distance < 1e-9);
      CHECK(plan.tree.size() == 2);
      CHECK(plan.path_nodes.size() == 2);
      checkPlan(plan, pm, map);
    }
  }
}

TEST_CASE("an obstacle between start and goal is never crossed", "[planning]") {
  const auto pm = stepper();
  const auto map = ubiquitous();
  auto prob = problem(pm, map);
  // a wall across the table at x = 0.15 with a gap at y < 0.07
  planning::Obstacle wall;
  wall.center_W = {0.15, 0.185};
  wall.half_size = {0.02, 0.115};
  wall.height_m = 0.2;
  prob.obstacles.push_back(wall);
  planning::PlannerParams params;
  params.time_limit_s = 10;
  params.max_targets = 5000;
  Planner planner(prob, params);
  auto inside = [&](const Eigen::Vector2d& p) {
    return std::abs(p.x() - 0.15) < 0.02 && std::abs(p.y() - 0.185) < 0.115;
  };
  const ObjectPose start{0.05, 0.22, 0}, goal{0.25, 0.22, 0};
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto plan = planner.solve(start, goal, PlanMode::Push, seed);
    solved += plan.status == PlanStatus::Solved;
    checkPlan(plan, pm, map);
    ObjectPose prev = start;
    for (const auto& a : plan.actions) {
      const ObjectPose& s = a.expected;
      // the footprint's boundary and the centre's path stay out of the wall
      const auto fp = core::footprint(pm.dims(), s.ori, s.x, s.y);
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i <= 20; ++i)
          CHECK(!inside(fp[k] + (fp[(k + 1) % 4] - fp[k]) * (i / 20.0)));
      for (int i = 0; i <= 50; ++i) {
        const double t = i / 50.0;
        CHECK(!inside({prev.x + t * (s.x - prev.x), prev.y + t * (s.y - prev.y)}));
      }
      // the pusher's path too
      const Eigen::Vector2d p = a.gripper_position_W.head<2>(), d = a.push_direction_W.head<2>();
      for (int i = 0; i <= 20; ++i) CHECK(!inside(p + d * (0.03 * i / 20.0)));
      prev = s;
    }
  }
  CHECK(solved >= 4);
  // a start or goal in the wall is invalid input, not a search failure
  const auto bad = planner.solve(start, {0.15, 0.2, 0}, PlanMode::Push, 1);
  CHECK(bad.status == PlanStatus::InvalidGoal);
  CHECK(planning::statusName(bad.status) == "invalid_goal");
  CHECK(bad.targets == 0);
  CHECK(planner.solve({0.15, 0.2, 0}, goal, PlanMode::Push, 1).status == PlanStatus::InvalidStart);
  CHECK(planner.solve(start, {0.299, 0.2, 0}, PlanMode::Push, 1).status == PlanStatus::InvalidGoal);
  // a start whose footprint overhangs the edge is where the object is: planned from, not refused
  CHECK(planner.solve({0.299, 0.05, 0}, goal, PlanMode::Push, 1).status != PlanStatus::InvalidStart);
  // a start whose centre is off the table is not
  CHECK(planner.solve({0.31, 0.05, 0}, goal, PlanMode::Push, 1).status == PlanStatus::InvalidStart);
}

TEST_CASE("an unreachable goal fails with the right status inside the budget", "[planning]") {
  const auto pm = stepper();  // never changes the orientation
  const auto map = ubiquitous();
  planning::PlannerParams params;
  params.time_limit_s = 20;
  Planner planner(problem(pm, map), params);
  const ObjectPose start{0.05, 0.05, 0}, goal{0.2, 0.2, 24};
  const auto plan = planner.solve(start, goal, PlanMode::Push, 3);
  CHECK(plan.status == PlanStatus::Approximate);  // closer, never within the threshold
  CHECK(plan.targets == 1000);
  CHECK(!plan.reason.empty());
  CHECK(plan.distance > 0.03);
  CHECK(plan.distance < core::poseDistance(start, goal));
  checkPlan(plan, pm, map);
  // the time limit is a budget too
  planning::PlannerParams tight = params;
  tight.time_limit_s = 1e-4;
  const auto quick = planner.solve(start, goal, PlanMode::Push, 3, tight);
  CHECK(quick.status != PlanStatus::Solved);
  CHECK(quick.targets < 1000);
  CHECK(quick.reason.find("time limit") != std::string::npos);
}

TEST_CASE("nearest node by the grid index equals a linear scan", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  planning::PlannerParams params;
  params.max_targets = 300;
  Planner planner(problem(pm, map), params);
  const auto plan = planner.solve({0.05, 0.05, 0}, {0.25, 0.25, 30}, PlanMode::Push, 5);
  REQUIRE(plan.tree.size() > 10);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 0.3);
  for (int i = 0; i < 500; ++i) {
    const ObjectPose t{u(rng), u(rng), static_cast<int>(rng() % 72)};
    double best = 1e9;
    for (const auto& n : plan.tree) best = std::min(best, planner.distance(n.pose, t));
    const int k = planner.nearestIn(plan.tree, t);
    CHECK(planner.distance(plan.tree[k].pose, t) == Approx(best).margin(1e-12));
  }
}

TEST_CASE("nearest node equals a linear scan in sparse and crowded orientation buckets", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  const Planner planner(problem(pm, map), planning::PlannerParams{});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 0.3);
  // orientation 0 crowded (scanned ring by ring), the others sparse (scanned node by node)
  std::vector<planning::TreeNode> tree;
  for (int i = 0; i < 400; ++i) tree.push_back({ObjectPose{u(rng), u(rng), 0}, i - 1});
  for (int i = 0; i < 60; ++i) tree.push_back({ObjectPose{u(rng), u(rng), static_cast<int>(1 + rng() % 71)}, 0});
  for (int i = 0; i < 2000; ++i) {
    const ObjectPose t{u(rng), u(rng), static_cast<int>(rng() % 72)};
    int best = -1;
    double best_d = 1e9;
    for (std::size_t k = 0; k < tree.size(); ++k) {
      const double d = planner.distance(tree[k].pose, t);
      if (d < best_d) best_d = d, best = static_cast<int>(k);
    }
    const int k = planner.nearestIn(tree, t);
    CHECK(planner.distance(tree[k].pose, t) == Approx(best_d).margin(1e-12));
    CHECK(k == best);
  }
}

TEST_CASE("one planner plans on several threads at once as it does alone", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  planning::PlannerParams params;
  params.max_targets = 300;
  const Planner planner(problem(pm, map), params);  // const: solve() keeps its data per call
  const ObjectPose start{0.05, 0.05, 0}, goal{0.25, 0.25, 30};
  std::vector<planning::Plan> alone;
  for (std::uint64_t seed = 0; seed < 8; ++seed) alone.push_back(planner.solve(start, goal, PlanMode::Push, seed));
  std::vector<planning::Plan> together(8);
  std::vector<std::thread> threads;
  for (std::uint64_t seed = 0; seed < 8; ++seed)
    threads.emplace_back([&, seed] { together[seed] = planner.solve(start, goal, PlanMode::Push, seed); });
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < alone.size(); ++i) {
    CHECK(together[i].targets == alone[i].targets);
    CHECK(together[i].tree.size() == alone[i].tree.size());
    CHECK(together[i].actions.size() == alone[i].actions.size());
    CHECK(together[i].final_pose.x == alone[i].final_pose.x);
    CHECK(together[i].final_pose.ori == alone[i].final_pose.ori);
  }
}

TEST_CASE("grasp planning picks the most probable graspable grasp", "[planning]") {
  const auto pm = stepper();
  auto map = ubiquitous();
  learning::GraspModel gm(ssl(), 0.03, 1.0, 1.0);
  const ObjectPose start{0.15, 0.15, 0};  // standing: grasps on the side facets
  planning::PlannerParams params;
  Planner probe(problem(pm, map, &gm), params);
  // collect grippable grasps; make two of them the most probable
  std::vector<std::pair<int, int>> grippable;
  for (int p = 0; p < pm.parts(); ++p)
    for (int r = 0; r < 4; ++r)
      if (probe.grippable(start.ori, p, r)) grippable.push_back({p, r});
  REQUIRE(grippable.size() >= 2);
  const auto [pa, ra] = grippable.front();
  const auto [pb, rb] = grippable.back();
  gm.add(start.ori, pa, ra, true, 18);   // 0.95
  gm.add(start.ori, pb, rb, true, 8);    // 0.9
  {
    Planner planner(problem(pm, map, &gm), params);
    const auto g = planner.bestGrasp(start);
    REQUIRE(g);
    CHECK(g->part == pa);
    CHECK(g->roll == ra);
    CHECK(g->probability == Approx(19.0 / 20.0));
  }
  // the best one is not graspable in the map: the next best is chosen
  const auto parts = core::objectParts(ssl());
  const int ga = core::admissibleGripperOrientations(core::ActionType::Grasp, parts[pa].facet)[ra];
  const auto gpa = core::gripperInWorld(start, ssl(), parts[pa], ga);
  map.grasp[map.entry(map.cellOf(gpa.X_WG.translation()), gpa.world_ori)] = 0;
  Planner planner(problem(pm, map, &gm), params);
  const auto g = planner.bestGrasp(start);
  REQUIRE(g);
  CHECK(g->part == pb);
  CHECK(g->roll == rb);
  // brute force over every part and roll agrees
  double best = 0;
  for (int p = 0; p < pm.parts(); ++p)
    for (int r = 0; r < 4; ++r) {
      if (!planner.grippable(start.ori, p, r)) continue;
      const int gg = core::admissibleGripperOrientations(core::ActionType::Grasp, parts[p].facet)[r];
      const auto gp = core::gripperInWorld(start, ssl(), parts[p], gg);
      if (!map.graspable(gp.X_WG.translation(), gp.world_ori)) continue;
      best = std::max(best, gm.probability(start.ori, p, r));
    }
  CHECK(g->probability == Approx(best));
  // the top and bottom facets are never grippable for a standing object
  for (int p = 0; p < pm.parts(); ++p)
    if (parts[p].facet == core::Axis::ZPos || parts[p].facet == core::Axis::ZNeg)
      for (int r = 0; r < 4; ++r) CHECK(!planner.grippable(0, p, r));
  // grasp mode: grasp, carry, place at the goal (same up axis, new yaw)
  const ObjectPose goal{0.25, 0.05, 3};
  const auto plan = planner.solve(start, goal, PlanMode::Grasp, 1);
  REQUIRE(plan.status == PlanStatus::Solved);
  REQUIRE(plan.actions.size() == 2);
  CHECK(plan.actions[0].kind == ActionKind::Grasp);
  CHECK(plan.actions[0].part == pb);
  CHECK(plan.actions[1].kind == ActionKind::Place);
  CHECK(plan.actions[1].expected == goal);
  CHECK(plan.success_probability == Approx(0.9));
  checkPlan(plan, pm, map);
  // a goal on another facet cannot be placed directly: the nearest place pose, approximate
  const auto other = planner.solve(start, {0.25, 0.05, 24}, PlanMode::Grasp, 1);
  CHECK(other.status == PlanStatus::Approximate);
  CHECK(core::canonicalOf(other.final_pose.ori) == 0);
}

TEST_CASE("mixed mode chooses the cheaper of push-only and grasp paths", "[planning]") {
  const auto pm = stepper();
  const auto map = ubiquitous();
  learning::GraspModel gm(ssl(), 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      for (int r = 0; r < 4; ++r) gm.add(12 * c, p, r, true, 18);  // 0.95
  planning::PlannerParams params;
  params.rule = planning::ActionRule::Progress;
  Planner planner(problem(pm, map, &gm), params);
  // far goal: pushes cost 0.2 each, the grasp 0.05
  const ObjectPose start{0.05, 0.05, 0}, far{0.25, 0.25, 0};
  const auto p1 = planner.solve(start, far, PlanMode::Mixed, 1);
  REQUIRE(p1.status == PlanStatus::Solved);
  REQUIRE(p1.grasp_path_cost >= 0);
  CHECK(p1.grasp_path_cost == Approx(0.05));
  if (p1.push_only_cost >= 0) CHECK(p1.push_only_cost > p1.grasp_path_cost);
  CHECK(p1.cost == Approx(p1.grasp_path_cost));
  bool grasped = false;
  for (const auto& a : p1.actions) grasped |= a.kind == ActionKind::Grasp;
  CHECK(grasped);
  checkPlan(p1, pm, map);

  // near goal with poor grasps: one push (0.2) beats the grasp (0.8)
  learning::GraspModel poor(ssl(), 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      for (int r = 0; r < 4; ++r) {
        poor.add(12 * c, p, r, true, 1);
        poor.add(12 * c, p, r, false, 7);  // (1 + 1) / (2 + 8) = 0.2
      }
  params.goal_bias = 1.0;
  params.goal_threshold_m = 0.01;
  Planner planner2(problem(pm, map, &poor), params);
  const ObjectPose near = core::applyLocalOutcome(start, 5, 0, 0.03);
  const auto p2 = planner2.solve(start, near, PlanMode::Mixed, 1);
  REQUIRE(p2.status == PlanStatus::Solved);
  CHECK(p2.push_only_cost == Approx(0.2));
  CHECK(p2.grasp_path_cost == Approx(0.8));
  CHECK(p2.cost == Approx(0.2));
  for (const auto& a : p2.actions) CHECK(a.kind == ActionKind::Push);
  checkPlan(p2, pm, map);
}

TEST_CASE("ours reaches a goal that no observed push leads to, through prior mass", "[planning]") {
  // a sparse model with prior mass (the stepper plus alpha = 0.01 per outcome) on a map that
  // only allows pushes along +x: no observed outcome ever moves the object along y, so only
  // unobserved outcomes (prior mass, what the paper's rule samples too) reach the goal
  learning::PushModel pm(ssl(), 0.03, 0.01);
  pm.merge(stepper());
  const auto t = table();
  auto map = reachability::ReachMap::empty(t.nx(), t.ny(), t.nz(), t.cell_size_m,
                                           Eigen::Vector3d::Zero());
  const auto parts = core::objectParts(ssl());
  int allowed = 0;
  for (int p = 0; p < pm.parts(); ++p) {
    if (!pm.pushable(0, p)) continue;
    const Eigen::Vector3d d = -parts[p].normal;  // orientation 0: object frame = W
    if (d.x() < 0.5) continue;
    const auto g = core::admissibleGripperOrientations(core::ActionType::Push, parts[p].facet);
    for (int r = 0; r < 4; ++r) {
      const int w = core::gripperInWorld({0, 0, 0}, ssl(), parts[p], g[r]).world_ori;
      for (int c = 0; c < map.cells(); ++c) map.push[map.entry(c, w)] = 1;
      ++allowed;
    }
  }
  REQUIRE(allowed > 0);
  const ObjectPose start{0.06, 0.06, 0}, goal{0.12, 0.18, 0};
  for (const auto rule : {planning::ActionRule::Progress, planning::ActionRule::Probability}) {
    planning::PlannerParams params;
    params.rule = rule;
    params.time_limit_s = 20;
    Planner planner(problem(pm, map), params);
    const auto plan = planner.solve(start, goal, PlanMode::Push, 5);
    CHECK(plan.status == PlanStatus::Solved);
    checkPlan(plan, pm, map);
    // the observed +x pushes are used where they help: some push of the plan is likely
    double best_p = 0;
    for (const auto& a : plan.actions) best_p = std::max(best_p, a.probability);
    CHECK(best_p > 0.3);
    const auto again = planner.solve(start, goal, PlanMode::Push, 5);
    CHECK(again.actions.size() == plan.actions.size());
    CHECK(again.final_pose == plan.final_pose);
    CHECK(again.success_probability == plan.success_probability);
    // without the prior-mass candidates (a budget that never stalls long enough) it cannot
    planning::PlannerParams observed = params;
    observed.unobserved_after = params.max_targets;
    const auto observed_only = planner.solve(start, goal, PlanMode::Push, 5, observed);
    CHECK(observed_only.status != PlanStatus::Solved);
  }
}

TEST_CASE("our rules never take a grasp that the trials never saw succeed", "[planning]") {
  const auto pm = stepper();
  const auto map = ubiquitous();
  const ObjectPose start{0.05, 0.05, 0}, goal{0.25, 0.25, 0};
  planning::PlannerParams paper;
  planning::PlannerParams ours;
  ours.rule = planning::ActionRule::Progress;
  // some grasps succeeded once, the others failed once: both rules take a successful one
  learning::GraspModel some(ssl(), 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      for (int r = 0; r < 4; ++r) some.add(12 * c, p, r, (p + r) % 2 == 1, 1);
  Planner a(problem(pm, map, &some), paper);
  Planner b(problem(pm, map, &some), ours);
  const auto ga = a.bestGrasp(start), gb = b.bestGrasp(start);
  REQUIRE(ga);
  REQUIRE(gb);
  CHECK(ga->observed);
  CHECK(gb->observed);
  CHECK(ga->part == gb->part);
  CHECK(ga->roll == gb->roll);
  CHECK(gb->probability == Approx(2.0 / 3.0));
  // no grasp ever succeeded: the paper's rule still grasps (algorithm 6 takes the best of the
  // prior's 1/3), ours does not, and its mixed plan pushes only
  learning::GraspModel never(ssl(), 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      for (int r = 0; r < 4; ++r) never.add(12 * c, p, r, false, 1);
  Planner c(problem(pm, map, &never), paper);
  Planner d(problem(pm, map, &never), ours);
  const auto gc = c.bestGrasp(start);
  REQUIRE(gc);
  CHECK_FALSE(gc->observed);
  CHECK(gc->probability == Approx(1.0 / 3.0));
  CHECK_FALSE(d.bestGrasp(start));
  const auto plan = d.solve(start, goal, PlanMode::Mixed, 3);
  REQUIRE(!plan.actions.empty());
  for (const auto& act : plan.actions) CHECK(act.kind == ActionKind::Push);
  CHECK(plan.grasp_path_cost < 0);
}

TEST_CASE("our rules refuse pushes whose observed outcomes leave the table", "[planning]") {
  // a push along y moves the object one cell along it (p 0.6) or one cell along it and one in
  // +x (0.4); pushes along x move it one cell (0.8) or not at all. A lying SSL (3 cm across in
  // x) 3 cm from the x = 0.30 edge, to be moved 6 cm in +y: the likely outcome stays on the
  // table, the other leaves it.
  const auto pm = lyingModel([](const Eigen::Vector3d& d) {
    if (std::abs(d.y()) > 0.5) {
      const int ry = d.y() > 0 ? 0 : 2;
      return Outcomes{{3 * ry + 1, 6}, {3 * ry + 2, 4}};
    }
    if (std::abs(d.x()) > 0.5) return Outcomes{{3 + (d.x() > 0 ? 2 : 0), 8}, {4, 2}};
    return Outcomes{};
  });
  const auto map = ubiquitous();
  planning::PlannerParams ours;
  ours.rule = planning::ActionRule::Progress;
  ours.max_targets = 300;
  const ObjectPose start{0.27, 0.10, 12}, goal{0.27, 0.16, 12};
  auto pushesAlongY = [&](double max_risk) {
    ours.max_edge_risk = max_risk;
    Planner planner(problem(pm, map), ours);
    REQUIRE(planner.insideTable(start));
    REQUIRE_FALSE(planner.insideTable({0.30, 0.13, 12}));  // the +x outcome from the start
    int along_y = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto plan = planner.solve(start, goal, PlanMode::Push, seed);
      // a push away from the edge leads on (no dead end): the limit is never lifted here
      CHECK(plan.reason.find("without that limit") == std::string::npos);
      for (const auto& a : plan.actions) along_y += std::abs(a.push_direction_W.y()) > 0.5 && a.before.x > 0.26;
    }
    return along_y;
  };
  CHECK(pushesAlongY(0.05) == 0);  // 0.4 of the outcomes off the table: never taken there
  CHECK(pushesAlongY(1.0) > 0);    // the same search without the limit takes them
}

TEST_CASE("a start where every push risks the edge is planned with the least risky push from it", "[planning]") {
  // every push moves the object one cell along it (p 0.6) or one cell in +x (0.4). A lying SSL
  // 3 cm from the x = 0.30 edge: each push from there puts 0.4 or more off the table, so with
  // max_edge_risk 0.05 none is taken and the object would stay there for good; one cell further
  // in, the +x outcome stays on the table.
  const auto pm = lyingModel([](const Eigen::Vector3d& d) { return Outcomes{{cellAlong(d), 6}, {5, 4}}; });
  const auto map = ubiquitous();
  const planning::PlannerParams ours = edgeLimited(200);
  const ObjectPose start{0.27, 0.15, 12}, goal{0.18, 0.15, 12};
  Planner planner(problem(pm, map), ours);
  REQUIRE(planner.insideTable(start));
  REQUIRE_FALSE(planner.insideTable({0.30, 0.15, 12}));
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto plan = planner.solve(start, goal, PlanMode::Push, seed);
    INFO("seed " << seed << ": " << plan.reason);
    REQUIRE_FALSE(plan.actions.empty());
    CHECK(plan.status == PlanStatus::Solved);
    CHECK(plan.reason.find("the least risky push from the start (risk 0.40), the limit kept after it") != std::string::npos);
    checkPlan(plan, pm, map);
    // only the first push is taken from the risky column; every later one keeps the limit
    CHECK(plan.actions.front().before.x == Approx(start.x));
    for (std::size_t k = 1; k < plan.actions.size(); ++k) CHECK(plan.actions[k].before.x < 0.26);
  }
  // away from the edge the limit holds as before: no push from there is planned differently
  const ObjectPose inner{0.21, 0.15, 12};
  const auto plan = planner.solve(inner, {0.12, 0.15, 12}, PlanMode::Push, 1);
  CHECK(plan.status == PlanStatus::Solved);
  CHECK(plan.reason.empty());
}

TEST_CASE("a dead-end start's rescue takes the least risky push and keeps the edge limit after it", "[planning]") {
  // a lying SSL 3 cm from the x = 0.30 edge, to be moved 9 cm along it (+y). Pushes along y move
  // it one cell along (p 0.5) or one cell in +x (0.5); pushes along -x one cell along (0.6) or in
  // +x (0.4); pushes along +x one cell in +x. From the start every push risks 0.4 or more: a dead
  // end under max_edge_risk 0.05. Without the limit anywhere the plan would push along the edge,
  // risking half of the mass at every push; the rescue steps away from the edge first (risk 0.4)
  // and then pushes along it one cell in, where no outcome leaves the table.
  const auto pm = lyingModel([](const Eigen::Vector3d& d) {
    if (std::abs(d.y()) > 0.5) return Outcomes{{cellAlong(d), 5}, {5, 5}};
    if (d.x() < -0.5) return Outcomes{{3, 6}, {5, 4}};
    return Outcomes{{5, 10}};
  });
  const auto map = ubiquitous();
  planning::PlannerParams ours = edgeLimited(300);
  const ObjectPose start{0.27, 0.10, 12}, goal{0.27, 0.19, 12};
  Planner planner(problem(pm, map), ours);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto plan = planner.solve(start, goal, PlanMode::Push, seed);
    INFO("seed " << seed << ": " << plan.reason);
    REQUIRE_FALSE(plan.actions.empty());
    CHECK(plan.reason.find("least risky push from the start (risk 0.40)") != std::string::npos);
    checkPlan(plan, pm, map);
    CHECK(plan.actions.front().push_direction_W.x() < -0.5);  // away from the edge
    for (std::size_t k = 1; k < plan.actions.size(); ++k) CHECK(plan.actions[k].before.x < 0.26);
  }
  // along the edge only (only pushes along y are observed): after the first push the object is
  // at the edge again, where every push keeps the limit; the rescue's plan is that one push
  // towards the goal (approximate: the executor takes it and plans again from where it lands),
  // not a walk along the edge risking 0.4 at every push
  const auto along = lyingModel([](const Eigen::Vector3d& d) {
    if (std::abs(d.y()) > 0.5) return Outcomes{{cellAlong(d), 6}, {5, 4}};
    return Outcomes{};
  });
  Planner edge(problem(along, map), ours);
  const auto plan = edge.solve(start, goal, PlanMode::Push, 1);
  INFO(plan.reason);
  REQUIRE(plan.actions.size() == 1);
  CHECK(plan.status == PlanStatus::Approximate);
  CHECK(plan.actions.front().push_direction_W.y() > 0.5);
  CHECK(plan.reason.find("least risky push from the start (risk 0.40)") != std::string::npos);
  ours.max_edge_risk = 1;  // without the limit, the same search walks along the edge to the goal
  Planner free(problem(along, map), ours);
  const auto walk = free.solve(start, goal, PlanMode::Push, 1);
  CHECK(walk.status == PlanStatus::Solved);
  CHECK(walk.actions.size() >= 2);
}

TEST_CASE("the edge risk counts the share of an outcome's cell beyond the edge, where the box falls", "[planning]") {
  // the executed push leaves the box's centre anywhere in the outcome's cell (3 cm): an outcome
  // centred on the x = 0.30 edge falls half of the time, one centred in the corner three
  // quarters, one half a cell inside never; the footprint measure counts any overhang as a fall
  const auto pm = stepper();
  const auto map = ubiquitous();
  Planner planner(problem(pm, map), {});
  CHECK(planner.outcomeOffTable({0.30, 0.15, 12}, true) == Approx(0.5));
  CHECK(planner.outcomeOffTable({0.30, 0.30, 12}, true) == Approx(0.75));
  CHECK(planner.outcomeOffTable({0.0, 0.15, 12}, true) == Approx(0.5));
  CHECK(planner.outcomeOffTable({0.285, 0.15, 12}, true) == Approx(0.0).margin(1e-12));
  CHECK(planner.outcomeOffTable({0.2925, 0.15, 12}, true) == Approx(0.25));
  CHECK(planner.outcomeOffTable({0.33, 0.15, 12}, true) == Approx(1.0));
  CHECK(planner.outcomeOffTable({0.15, 0.15, 12}, true) == Approx(0.0).margin(1e-12));
  // the lying SSL is 3 cm across in x, 10 cm along y: its footprint reaches over the edge
  // beyond x = 0.285, and near y = 0.05
  CHECK(planner.outcomeOffTable({0.2925, 0.15, 12}, false) == Approx(1.0));
  CHECK(planner.outcomeOffTable({0.15, 0.04, 12}, false) == Approx(1.0));
  CHECK(planner.outcomeOffTable({0.15, 0.04, 12}, true) == Approx(0.0).margin(1e-12));
  CHECK(planner.outcomeOffTable({0.285, 0.15, 12}, false) == Approx(0.0).margin(1e-12));
}

TEST_CASE("a dead-end start's rescue never takes a push whose observed outcomes fall off the table", "[planning]") {
  // a lying SSL whose footprint already overhangs the x = 0.30 edge (centre 1 cm from it): every
  // push was seen to move it one cell in +x, off the table. The goal is 9 cm back in. The prior
  // gives the unobserved outcomes some mass, and once the search stalls they may be planned for:
  // the -x cell, towards the goal. The rescue for a dead-end start used to take such a push for
  // that outcome (the object fell off the table in every one of the arm world's five such
  // failures of the exec bench, traced); with rescue_max_edge_risk it refuses a push whose
  // observed outcomes leave the table more often than not, and the object stays where it is.
  learning::PushModel pm(ssl(), 0.03, 0.5);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      if (pm.pushable(12 * c, p)) pm.add(12 * c, p, 5, 12 * c, 10);
  const auto map = ubiquitous();
  planning::PlannerParams ours;
  ours.rule = planning::ActionRule::Progress;
  ours.max_targets = 200;
  ours.unobserved_after = 0;
  ours.max_edge_risk = 0.05;
  const ObjectPose start{0.29, 0.15, 12}, goal{0.20, 0.15, 12};
  ours.rescue_max_edge_risk = 1;  // as before: the rescue pushes for an unobserved outcome
  {
    Planner planner(problem(pm, map), ours);
    REQUIRE_FALSE(planner.insideTable(start));
    REQUIRE(planner.outcomeOffTable({0.32, 0.15, 12}, true) == Approx(1.0));
    const auto plan = planner.solve(start, goal, PlanMode::Push, 1);
    INFO(plan.reason);
    REQUIRE_FALSE(plan.actions.empty());
    CHECK(plan.reason.find("risk 1.00") != std::string::npos);
    CHECK(plan.actions.front().probability < 0.05);
  }
  ours.rescue_max_edge_risk = 0.5;  // no push that falls more often than not
  Planner planner(problem(pm, map), ours);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto plan = planner.solve(start, goal, PlanMode::Push, seed);
    INFO("seed " << seed << ": " << plan.reason);
    CHECK(plan.actions.empty());
    CHECK(plan.status == PlanStatus::Failed);
  }
  // one cell further in the +x outcome stays on the table: planned as before, no rescue
  const auto inner = planner.solve({0.23, 0.15, 12}, {0.17, 0.15, 12}, PlanMode::Push, 1);
  CHECK_FALSE(inner.actions.empty());
  CHECK(inner.reason.empty());
}

TEST_CASE("mixed plans do not depend on what the planner solved before", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  learning::GraspModel gm(ssl(), 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      for (int r = 0; r < 4; ++r) gm.add(12 * c, p, r, (p + r) % 3 != 0, 6);
  for (auto rule : {planning::ActionRule::Paper, planning::ActionRule::Progress}) {
    planning::PlannerParams params;
    params.rule = rule;
    Planner a(problem(pm, map, &gm), params);
    Planner b(problem(pm, map, &gm), params);
    int grasps = 0;
    for (std::uint64_t seed : {1ull, 7ull}) {
      a.solve(kCase1Goal, kCase1Start, PlanMode::Mixed, seed + 11);
      a.solve(kCase1Start, kCase1Goal, PlanMode::Push, seed + 12);
      const auto p = a.solve(kCase1Start, kCase1Goal, PlanMode::Mixed, seed);
      const auto q = b.solve(kCase1Start, kCase1Goal, PlanMode::Mixed, seed);
      REQUIRE(p.actions.size() == q.actions.size());
      for (std::size_t i = 0; i < p.actions.size(); ++i) {
        CHECK(p.actions[i].kind == q.actions[i].kind);
        CHECK(p.actions[i].part == q.actions[i].part);
        CHECK(p.actions[i].expected == q.actions[i].expected);
      }
      CHECK(p.final_pose == q.final_pose);
      // a chain of expected states; every grasp is followed by its place, which is placeable
      checkPlan(p, pm, map);
      for (std::size_t i = 0; i < p.actions.size(); ++i) {
        if (p.actions[i].kind != ActionKind::Grasp) continue;
        ++grasps;
        REQUIRE(i + 1 < p.actions.size());
        const auto& place = p.actions[i + 1];
        CHECK(place.kind == ActionKind::Place);
        CHECK(place.part == p.actions[i].part);
        CHECK(place.gripper_roll == p.actions[i].gripper_roll);
        CHECK(core::canonicalOf(place.expected.ori) == core::canonicalOf(p.actions[i].before.ori));
        CHECK(a.placeable(place.expected, place.part, place.gripper_roll));
      }
    }
    CHECK(grasps > 0);  // case 1 changes the face: every mixed plan here carries the box
  }
}

TEST_CASE("a plan request's rule, time limit and target budget", "[planning]") {
  planning::PlannerParams base;
  base.time_limit_s = 1.0;
  base.max_targets = 1000;
  const auto same = planning::paramsForRequest(base, "", 0, 0);
  CHECK(same.rule == planning::ActionRule::Paper);
  CHECK_FALSE(same.goal_once);
  CHECK(same.time_limit_s == 1.0);
  CHECK(same.max_targets == 1000);
  const auto ours = planning::paramsForRequest(base, "ours", 0.5, 2000);
  CHECK(ours.rule == planning::ActionRule::Progress);  // the base rule is the paper's
  CHECK(ours.goal_once);
  CHECK(ours.time_limit_s == 0.5);
  CHECK(ours.max_targets == 2000);
  base.rule = planning::ActionRule::Probability;
  CHECK(planning::paramsForRequest(base, "ours", 0, 0).rule == planning::ActionRule::Probability);
  CHECK(planning::paramsForRequest(base, "paper", 0, 0).rule == planning::ActionRule::Paper);
  CHECK_THROWS_AS(planning::paramsForRequest(base, "best", 0, 0), std::invalid_argument);
  CHECK_THROWS_AS(planning::paramsForRequest(base, "", std::nan(""), 0), std::invalid_argument);
  CHECK_THROWS_AS(planning::paramsForRequest(base, "", 61, 0), std::invalid_argument);
  CHECK_THROWS_AS(planning::paramsForRequest(base, "", -1, 0), std::invalid_argument);
  CHECK_THROWS_AS(planning::paramsForRequest(base, "", 0, -1), std::invalid_argument);
  CHECK_THROWS_AS(planning::paramsForRequest(base, "", 0, 100000001), std::invalid_argument);
}

TEST_CASE("the parameters a planner was built with cannot be changed behind its tables", "[planning]") {
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  planning::PlannerParams params;
  Planner planner(problem(pm, map), params);
  // no mutable params(): the orientation-distance table is built once from the weight
  static_assert(!std::is_assignable_v<decltype(planner.params()), planning::PlannerParams>);
  static_assert(std::is_const_v<std::remove_reference_t<decltype(planner.params())>>);
  const ObjectPose a{0.1, 0.1, 0}, b{0.1, 0.1, 3};  // same place, 90 deg of yaw apart
  CHECK(planner.distance(a, b) == Approx(0.09));
  // a weight of 0 is a planner of its own, and its distance ignores the orientation
  params.orientation_weight = 0;
  Planner flat(problem(pm, map), params);
  CHECK(flat.distance(a, b) == 0);
  // a solve with other model parameters is refused, search parameters are taken
  CHECK_THROWS_WITH(planner.solve(a, {0.2, 0.2, 0}, PlanMode::Push, 1, params),
                    Catch::Contains("orientation_weight_m_per_30deg"));
  planning::PlannerParams search;
  search.rule = planning::ActionRule::Progress;
  search.max_targets = 5;
  const auto p = planner.solve(a, {0.25, 0.25, 30}, PlanMode::Push, 1, search);
  CHECK(p.targets <= 5);
  CHECK(planner.params().rule == planning::ActionRule::Paper);  // unchanged by the solve
}

TEST_CASE("a termination composes deadlines, target budgets and a cancel flag", "[planning]") {
  using planning::StopReason;
  using planning::Termination;
  CHECK(Termination().check() == StopReason::None);
  CHECK(Termination::after(0).check() == StopReason::Time);
  CHECK(Termination::after(100).check() == StopReason::None);
  CHECK_THROWS_AS(Termination::after(-1), std::invalid_argument);
  CHECK_THROWS_AS(Termination::after(std::nan("")), std::invalid_argument);
  // a budget counted through a composition counts for its parts
  const Termination outer = Termination::targets(5);
  const Termination inner = outer || Termination::targets(3) || Termination::after(100);
  for (int i = 0; i < 3; ++i) {
    CHECK(inner.check() == StopReason::None);
    inner.countTarget();
  }
  CHECK(inner.check() == StopReason::Targets);
  CHECK(outer.targetsLeft() == 2);
  CHECK(outer.check() == StopReason::None);
  // the earliest deadline wins; a cancel flag stops everything composed from it
  const auto soon = Termination::Clock::now();
  CHECK((Termination::after(100) || Termination::at(soon)).deadline() == soon);
  std::atomic<bool> cancel{false};
  const Termination c = Termination::after(100) || Termination::cancelledBy(cancel);
  CHECK(c.check() == StopReason::None);
  cancel = true;
  CHECK(c.check() == StopReason::Cancelled);
}

TEST_CASE("a tight time limit bounds every mode whatever the budgets", "[planning]") {
  // huge budgets and an unreachable threshold: only the time limit can end these searches.
  // Before one termination was handed down, each stage of a mixed plan got a fresh deadline
  // (mixed ran many limits long), the grasp place scan and the local planner's loop checked
  // none (a fine place step or a large MaxFail ran for minutes).
  const auto pm = learning::kinematicPushModel(ssl(), 0.03);
  const auto map = ubiquitous();
  learning::GraspModel gm(ssl(), 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      for (int r = 0; r < 4; ++r) gm.add(12 * c, p, r, true, 6);
  planning::PlannerParams params;
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"time_limit_s", "0.1"}, {"max_targets", "100000000"}, {"goal_threshold_m", "0.000001"},
           {"mixed.targets", "100000000"}, {"mixed.samples", "100000"}, {"pushes_per_step", "1000000"},
           {"max_iter", "1000"}, {"max_fail", "1000"}, {"mixed.place_step_m", "0.00001"}})
    params.set(name, value);
  Planner planner(problem(pm, map, &gm), params);
  const double limit_ms = 100;
  // the goal in another face family: grasp mode must scan for a place
  for (const auto& [mode, rule] : std::vector<std::pair<PlanMode, std::string>>{
           {PlanMode::Push, "paper"}, {PlanMode::Push, "ours"}, {PlanMode::Grasp, "paper"},
           {PlanMode::Mixed, "paper"}, {PlanMode::Mixed, "ours"}}) {
    const auto search = planning::withRuleName(params, rule);
    const auto t0 = std::chrono::steady_clock::now();
    const auto plan = planner.solve(kCase1Start, kCase1Goal, mode, 3, search);
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    INFO(planning::modeName(mode) << " " << rule << ": " << wall_ms << " ms, " << plan.reason);
    // (ours in mixed mode may still solve: a node of the push tree in the goal's face family
    // lets a grasp place the box exactly at the goal; the others cannot reach 1 µm)
    if (!(mode == PlanMode::Mixed && rule == "ours")) {
      CHECK(plan.status != PlanStatus::Solved);
      CHECK(plan.reason.find("time limit") != std::string::npos);
    }
    // the limit plus what assembling the answer takes; generous for a loaded machine, far
    // below the many limits a search with fresh deadlines takes
    CHECK(wall_ms < limit_ms + 250);
    CHECK(plan.time_ms < limit_ms + 250);
  }
  // a caller's cancel flag ends the search as well
  std::atomic<bool> cancel{true};
  const auto cancelled = planner.solve(kCase1Start, kCase1Goal, PlanMode::Mixed, 3,
                                       planning::Termination::cancelledBy(cancel));
  CHECK(cancelled.reason.find("cancelled") != std::string::npos);
  CHECK(cancelled.targets == 0);
}

TEST_CASE("one parameter table: planner.yaml, --set and requests refuse the same values", "[planning]") {
  const planning::PlannerParams defaults;
  int checked = 0;
  for (const auto& spec : planning::plannerParameters()) {
    INFO(spec.name);
    // the YAML of one parameter at its dotted path
    auto yaml = [&](const std::string& value) {
      std::string text = "planner:\n", indent = "  ", key = spec.name;
      for (std::size_t dot; (dot = key.find('.')) != std::string::npos; key = key.substr(dot + 1)) {
        text += indent + key.substr(0, dot) + ":\n";
        indent += "  ";
      }
      return text + indent + key + ": " + value + "\n";
    };
    auto yamlOk = [&](const std::string& v) {
      try {
        planning::loadPlannerParams(core::ConfigReader::parse(yaml(v), "planner.yaml"));
        return true;
      } catch (const std::invalid_argument&) {
        return false;
      }
    };
    auto setOk = [&](const std::string& v) {
      planning::PlannerParams p;
      try {
        p.set(spec.name, v);
        return true;
      } catch (const std::invalid_argument&) {
        return false;
      }
    };
    // the default is accepted by both and reads back the same
    const std::string def = planning::parameterText(defaults, spec);
    CHECK(yamlOk(def));
    CHECK(setOk(def));
    std::vector<std::string> refused{"nan", "1e9x"};
    if (spec.type == planning::ParamType::Real || spec.type == planning::ParamType::Integer) {
      refused.push_back(std::to_string(spec.max * 10 + 1));
      refused.push_back(std::to_string(spec.min - 1));
      CHECK(yamlOk(std::to_string(spec.max)));
      CHECK(setOk(std::to_string(spec.max)));
    }
    if (spec.type == planning::ParamType::Integer) refused.push_back("1.5");
    for (const auto& v : refused) {
      INFO(v);
      CHECK_FALSE(yamlOk(v));
      CHECK_FALSE(setOk(v));
    }
    ++checked;
  }
  CHECK(checked == static_cast<int>(planning::plannerParameters().size()));
  // issue 19: max_fail = 1e9 was accepted by --set and refused by planner.yaml
  planning::PlannerParams p;
  CHECK_THROWS_WITH(p.set("max_fail", "1e9"), Catch::Contains("planner.max_fail"));
  CHECK(p.max_fail == 3);
  // nested YAML names are the --set names
  p.set("mixed.samples", "5");
  CHECK(p.mixed_samples == 5);
  const auto y = planning::loadPlannerParams(core::ConfigReader::parse("planner:\n  mixed:\n    samples: 5\n", "t.yaml"));
  CHECK(y.mixed_samples == 5);
  // the help lists every parameter with its default
  const std::string help = planning::plannerParametersHelp();
  for (const auto& spec : planning::plannerParameters()) CHECK(help.find(spec.name) != std::string::npos);
  // a request's time limit and budget go through the same ranges
  CHECK_THROWS_WITH(planning::paramsForRequest(defaults, "", 61, 0), Catch::Contains("time_limit"));
  CHECK_THROWS_WITH(planning::paramsForRequest(defaults, "", 0, 100000001), Catch::Contains("max_targets"));
  CHECK(planning::paramsForRequest(defaults, "", 0, 100000000).max_targets == 100000000);
}

TEST_CASE("an action the robot refused at the start never begins the plan", "[planning][refused]") {
  const auto pm = stepper();
  const auto map = ubiquitous();
  learning::GraspModel gm(ssl(), 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < pm.parts(); ++p)
      for (int r = 0; r < 4; ++r) gm.add(12 * c, p, r, true, 18);  // 0.95
  const ObjectPose start{0.05, 0.05, 0};
  for (auto rule : {planning::ActionRule::Paper, planning::ActionRule::Progress}) {
    planning::PlannerParams params;
    params.rule = rule;
    params.goal_bias = 1.0;
    params.goal_threshold_m = 0.01;
    Planner planner(problem(pm, map, &gm), params);
    // push: the goal one push away; refusing the push the plan takes gives another first push
    const ObjectPose near = core::applyLocalOutcome(start, 5, 0, 0.03);
    const auto first = planner.solve(start, near, PlanMode::Push, 5);
    REQUIRE(first.status == PlanStatus::Solved);
    REQUIRE(first.actions.size() == 1);
    std::vector<planning::RefusedAction> refused{{ActionKind::Push, first.actions[0].part}};
    const auto other = planner.solve(start, near, PlanMode::Push, 5, params, refused);
    REQUIRE_FALSE(other.actions.empty());
    CHECK(other.actions[0].part != first.actions[0].part);
    checkPlan(other, pm, map);
    // every push of the start refused: nothing to push there
    refused.clear();
    for (int p = 0; p < pm.parts(); ++p) refused.push_back({ActionKind::Push, p});
    const auto none = planner.solve(start, near, PlanMode::Push, 5, params, refused);
    CHECK(none.actions.empty());
    CHECK(none.status == PlanStatus::Failed);
    // grasp: the best grasp refused, the plan grasps another part
    const ObjectPose goal{0.25, 0.05, 3};
    const auto grasp = planner.solve(start, goal, PlanMode::Grasp, 1);
    REQUIRE(grasp.actions.size() == 2);
    const auto regrasp = planner.solve(start, goal, PlanMode::Grasp, 1, params, {{ActionKind::Grasp, grasp.actions[0].part}});
    REQUIRE(regrasp.actions.size() == 2);
    CHECK(regrasp.actions[0].kind == ActionKind::Grasp);
    CHECK(regrasp.actions[0].part != grasp.actions[0].part);
    checkPlan(regrasp, pm, map);
    // mixed, far goal: the grasp path wins; every grasp at the start refused, the plan begins
    // with a push (a grasp may follow elsewhere)
    const ObjectPose far{0.25, 0.25, 0};
    const auto mixed = planner.solve(start, far, PlanMode::Mixed, 1);
    REQUIRE_FALSE(mixed.actions.empty());
    CHECK(mixed.actions[0].kind == ActionKind::Grasp);
    refused.clear();
    for (int p = 0; p < pm.parts(); ++p) refused.push_back({ActionKind::Grasp, p});
    const auto pushed = planner.solve(start, far, PlanMode::Mixed, 1, params, refused);
    REQUIRE_FALSE(pushed.actions.empty());
    CHECK(pushed.actions[0].kind == ActionKind::Push);
    checkPlan(pushed, pm, map);
    // a refused action that is no action of this object is bad input
    CHECK_THROWS_AS(planner.solve(start, far, PlanMode::Mixed, 1, params, {{ActionKind::Push, pm.parts()}}),
                    std::invalid_argument);
    CHECK_THROWS_AS(planner.solve(start, far, PlanMode::Mixed, 1, params, {{ActionKind::Place, 0}}),
                    std::invalid_argument);
  }
}
