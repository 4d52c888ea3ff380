// The optimal policy (value iteration over the table MDP) against independent references: the
// gambler's ruin in closed form on a one-lane table, a direct linear solve, and every RRT plan.
#include "pushgrasp/planning/policy.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/learning/kinematic.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace pushgrasp;
using core::ObjectPose;
using planning::PlanMode;
using planning::Planner;
using planning::Policy;
using planning::PolicyParams;

namespace {

const core::ObjectDims kCube{0.03, 0.03, 0.03};  // SSS: one part per facet
const core::ObjectDims kSsl{0.03, 0.03, 0.10};

// every side facet: the object moves one local cell along the push with probability p, one
// cell against it with 1 - p (weights n_forward, n_back); the orientation never changes
learning::PushModel forwardBack(const core::ObjectDims& dims, double n_forward, double n_back, double alpha = 0) {
  learning::PushModel m(dims, 0.03, alpha);
  const auto parts = core::objectParts(dims);
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < m.parts(); ++p) {
      if (!m.pushable(12 * c, p)) continue;
      const Eigen::Vector3d d = core::orientationRotation(12 * c) * (-parts[static_cast<std::size_t>(p)].normal);
      const int cx = std::abs(d.x()) > 0.5 ? (d.x() > 0 ? 2 : 0) : 1;
      const int ry = std::abs(d.y()) > 0.5 ? (d.y() > 0 ? 0 : 2) : 1;
      const int forward = 3 * ry + cx;
      m.add(12 * c, p, forward, 12 * c, n_forward);
      if (n_back > 0) m.add(12 * c, p, 8 - forward, 12 * c, n_back);
    }
  return m;
}

// a map larger than the table on every side: every push and grasp allowed, also at the edges
reachability::ReachMap everywhere(const core::TableConfig& t) {
  return reachability::ReachMap::ubiquitous(t.nx() + 2, t.ny() + 2, t.nz(), t.cell_size_m,
                                            Eigen::Vector3d(-t.cell_size_m, -t.cell_size_m, 0));
}

planning::Problem problem(const core::TableConfig& t, const learning::PushModel& pm, const reachability::ReachMap& map,
                          const learning::GraspModel* gm = nullptr) {
  planning::Problem p;
  p.table = t;
  p.push_model = &pm;
  p.grasp_model = gm;
  p.map = &map;
  return p;
}

// a lane one cube wide: only pushes along x keep the cube on the table
core::TableConfig lane() {
  core::TableConfig t;
  t.size_x_m = 0.30;
  t.size_y_m = 0.03;
  return t;
}

PolicyParams params(double cell, int threads = 1, double tolerance = 1e-12) {
  PolicyParams p;
  p.cell_m = cell;
  p.tolerance = tolerance;
  p.threads = threads;
  return p;
}

// probability of reaching N before 0 from k with steps +1 (p) / -1 (q = 1 - p)
double ruin(int k, int N, double p) {
  const double r = (1 - p) / p;
  return (1 - std::pow(r, k)) / (1 - std::pow(r, N));
}

}  // namespace

TEST_CASE("policy: the one-lane table is the gambler's ruin in closed form", "[planning][policy]") {
  const auto t = lane();
  const auto pm = forwardBack(kCube, 8, 2);
  const auto map = everywhere(t);
  Planner planner(problem(t, pm, map), {});
  const ObjectPose goal{0.15, 0.015, 0};
  for (int threads : {1, 2, 3}) {
    const Policy pol = planning::solvePolicy(planner, goal, PlanMode::Push, params(0.015, threads));
    INFO("threads " << threads);
    REQUIRE(pol.converged);
    REQUIRE(pol.nx == 21);
    REQUIRE(pol.ny == 3);
    const auto v = [&](int i) { return pol.value[static_cast<std::size_t>(pol.index(i, 1, 0))]; };
    // the goal region: |dx| <= 3 cm, lattice points 8..12
    for (int i = 8; i <= 12; ++i) CHECK(v(i) == 1.0f);
    // steps of two lattice points: odd points run 1, 3, 5, 7 -> 9 (win) or -1 (off the lattice);
    // even points 2, 4, 6 -> 8 (win) or 0 (footprint over the edge: lost)
    for (int k = 1; k <= 4; ++k) {
      CHECK(v(2 * k - 1) == Approx(ruin(k, 5, 0.8)).epsilon(1e-6));
      CHECK(v(21 - 2 * k) == Approx(ruin(k, 5, 0.8)).epsilon(1e-6));  // mirrored side
    }
    for (int k = 1; k <= 3; ++k) {
      CHECK(v(2 * k) == Approx(ruin(k, 4, 0.8)).epsilon(1e-6));
      CHECK(v(20 - 2 * k) == Approx(ruin(k, 4, 0.8)).epsilon(1e-6));
    }
    // the footprint of lattice point 0 hangs over the edge: never entered, but observed there
    // the policy pushes on with one backup
    CHECK(v(0) == Approx(0.8 * ruin(1, 4, 0.8)).epsilon(1e-6));
    // the greedy action pushes towards the goal: from the left the part on the X- facet
    const auto& a = pol.action[static_cast<std::size_t>(pol.index(3, 1, 0))];
    REQUIRE(a.kind == planning::PolicyActionKind::Push);
    CHECK(core::objectParts(kCube)[static_cast<std::size_t>(a.part)].facet == core::Axis::XNeg);
    // lanes with the footprint over the long edges: nothing stays on the table
    CHECK(pol.value[static_cast<std::size_t>(pol.index(3, 0, 0))] == 0.0f);
  }
}

TEST_CASE("policy: unobserved mass as a loss equals a direct linear solve", "[planning][policy]") {
  const auto t = lane();
  const double alpha = 0.01;
  const auto pm = forwardBack(kCube, 8, 2, alpha);
  const auto map = everywhere(t);
  Planner planner(problem(t, pm, map), {});
  PolicyParams pp = params(0.015);
  pp.unobserved = planning::UnobservedOutcomes::Loss;
  const Policy pol = planning::solvePolicy(planner, {0.15, 0.015, 0}, PlanMode::Push, pp);
  REQUIRE(pol.converged);
  // odd chain 1, 3, 5, 7 with forward p, back q and the rest lost: x_k = p x_{k+1} + q x_{k-1},
  // x_0 = 0, x_5 = 1: solved by elimination (Thomas algorithm)
  const double denom = 10 + 648 * alpha, p = (8 + alpha) / denom, q = (2 + alpha) / denom;
  double c[6] = {0}, d[6] = {0};  // x_k = c_k x_{k+1} + d_k
  for (int k = 1; k <= 4; ++k) {
    // x_k - q x_{k-1} = p x_{k+1}, x_{k-1} = c_{k-1} x_k + d_{k-1}
    const double m = 1 - q * c[k - 1];
    c[k] = p / m;
    d[k] = q * d[k - 1] / m;
  }
  double x[6];
  x[5] = 1;
  for (int k = 4; k >= 0; --k) x[k] = c[k] * x[k + 1] + d[k];
  for (int k = 1; k <= 4; ++k)
    CHECK(pol.value[static_cast<std::size_t>(pol.index(2 * k - 1, 1, 0))] == Approx(x[k]).epsilon(1e-6));
  // and less than the renormalised reading
  const Policy full = planning::solvePolicy(planner, {0.15, 0.015, 0}, PlanMode::Push, params(0.015));
  CHECK(pol.value[static_cast<std::size_t>(pol.index(1, 1, 0))] <
        full.value[static_cast<std::size_t>(full.index(1, 1, 0))]);
}

TEST_CASE("policy: sweeps raise values monotonically, goal 1, off the table 0", "[planning][policy]") {
  const core::TableConfig t;  // 30 x 30 cm
  const auto pm = learning::kinematicPushModel(kSsl, 0.03);
  const auto map = everywhere(t);
  Planner planner(problem(t, pm, map), {});
  const ObjectPose goal{0.10, 0.20, 24};
  PolicyParams pp = params(0.03, 2, 1e-6);
  std::vector<double> residuals;
  const Policy full = planning::solvePolicy(planner, goal, PlanMode::Push, pp,
                                            [&](int, double r) { residuals.push_back(r); });
  REQUIRE(full.converged);
  CHECK(static_cast<int>(residuals.size()) == full.iterations);
  CHECK(full.residual < pp.tolerance);
  std::vector<float> prev(static_cast<std::size_t>(full.states()), 0.0f);
  for (int k = 1; k <= 6; ++k) {
    pp.max_iterations = k;
    const Policy part = planning::solvePolicy(planner, goal, PlanMode::Push, pp);
    CHECK(part.iterations == k);
    int raised = 0;
    for (std::size_t s = 0; s < prev.size(); ++s) {
      CHECK(part.value[s] >= prev[s]);
      CHECK(part.value[s] <= full.value[s] + 1e-6f);
      raised += part.value[s] > prev[s];
    }
    CHECK(raised > 0);
    prev = part.value;
  }
  CHECK(full.valueAt(goal) == 1.0f);
  CHECK(full.valueAt({goal.x + 0.01, goal.y, goal.ori}) == 1.0f);  // inside the goal region
  CHECK(full.valueAt({-0.01, 0.1, 0}) == 0.0);                     // off the table
  CHECK(full.nearest({0.31, 0.1, 0}) == -1);
  CHECK(full.nearest({std::nan(""), 0.1, 0}) == -1);
  CHECK(full.nearest({0.1, 0.1, 72}) == -1);
  // the kinematic model moves a box anywhere on an ubiquitous table
  CHECK(full.valueAt({0.20, 0.10, 24}) > 0.5);
  CHECK(full.state_actions > 0);
  CHECK_NOTHROW(full.validate());
}

TEST_CASE("policy: every RRT plan is at most the optimum, the greedy plan is a chain", "[planning][policy]") {
  const core::TableConfig t;
  // alpha > 0: the plans' probabilities are posterior means, the optimum reads them as `loss`
  const auto pm = forwardBack(kSsl, 8, 2, 0.01);
  const auto map = everywhere(t);
  planning::PlannerParams rp;
  rp.rule = planning::ActionRule::Progress;
  Planner planner(problem(t, pm, map), rp);
  const ObjectPose start{0.09, 0.09, 12}, goal{0.21, 0.21, 12};  // lying box, on the 3 cm lattice
  PolicyParams pp = params(0.03, 2);
  pp.unobserved = planning::UnobservedOutcomes::Loss;
  const Policy pol = planning::solvePolicy(planner, goal, PlanMode::Push, pp);
  const double optimum = pol.valueAt(start);
  CHECK(optimum > 0);
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto plan = planner.solve(start, goal, PlanMode::Push, seed);
    if (plan.status != planning::PlanStatus::Solved) continue;
    ++solved;
    CHECK(plan.success_probability <= optimum * (1 + 1e-6));
  }
  CHECK(solved > 0);
  const auto g = planning::greedyPlan(planner, pol, start);
  CHECK(g.status == planning::PlanStatus::Solved);
  ObjectPose s = start;
  double prob = 1;
  for (const auto& a : g.actions) {
    CHECK(a.before == s);
    CHECK(a.kind == planning::ActionKind::Push);
    prob *= a.probability;
    s = a.expected;
  }
  CHECK(g.final_pose == s);
  CHECK(g.success_probability == Approx(prob));
  CHECK(g.success_probability <= optimum * (1 + 1e-6));
}

TEST_CASE("policy: grasp and place carry the box where pushes cannot", "[planning][policy]") {
  const core::TableConfig t;
  const auto pm = forwardBack(kSsl, 8, 2);
  learning::GraspModel gm(kSsl, 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int part = 0; part < gm.parts(); ++part)
      for (int roll = 0; roll < 4; ++roll) gm.add(12 * c, part, roll, true, 8);  // p = 0.9
  auto map = everywhere(t);
  std::fill(map.push.begin(), map.push.end(), 0);  // no push anywhere: only grasps move the box
  Planner planner(problem(t, pm, map, &gm), {});
  const ObjectPose start{0.08, 0.08, 12}, goal{0.22, 0.20, 15};
  const Policy push = planning::solvePolicy(planner, goal, PlanMode::Push, params(0.01, 2));
  CHECK(push.valueAt(start) == 0.0);
  CHECK(push.state_actions == 0);
  for (auto mode : {PlanMode::Grasp, PlanMode::Mixed}) {
    const Policy pol = planning::solvePolicy(planner, goal, mode, params(0.01, 2));
    // one grasp (0.9), carried and placed in the goal region
    CHECK(pol.valueAt(start) == Approx(0.9).epsilon(1e-6));
    const auto& a = pol.action[static_cast<std::size_t>(pol.nearest(start))];
    REQUIRE(a.kind == planning::PolicyActionKind::GraspPlace);
    const ObjectPose place = pol.pose(a.place);
    CHECK(planner.distance(place, goal) <= 0.03 + 1e-12);
    CHECK(core::canonicalOf(place.ori) == core::canonicalOf(start.ori));  // the carry keeps the face
    const auto g = planning::greedyPlan(planner, pol, start);
    REQUIRE(g.actions.size() == 2);
    CHECK(g.actions[0].kind == planning::ActionKind::Grasp);
    CHECK(g.actions[1].kind == planning::ActionKind::Place);
    CHECK(g.status == planning::PlanStatus::Solved);
  }
  // a grasp the trials never saw succeed is not taken
  learning::GraspModel never(kSsl, 0.03, 1.0, 1.0);
  for (int c = 0; c < 6; ++c)
    for (int part = 0; part < never.parts(); ++part)
      for (int roll = 0; roll < 4; ++roll) never.add(12 * c, part, roll, false, 10);
  Planner blind(problem(t, pm, map, &never), {});
  CHECK(planning::solvePolicy(blind, goal, PlanMode::Mixed, params(0.01, 2)).valueAt(start) == 0.0);
}

TEST_CASE("policy: the same for any number of threads", "[planning][policy]") {
  const core::TableConfig t;
  const auto pm = learning::kinematicPushModel(kSsl, 0.03);
  learning::GraspModel gm(kSsl, 0.03, 1.0, 1.0);
  gm.add(12, 0, 0, true, 3);
  gm.add(12, 0, 0, false, 1);
  const auto map = everywhere(t);
  Planner planner(problem(t, pm, map, &gm), {});
  const ObjectPose goal{0.12, 0.18, 14};
  const Policy a = planning::solvePolicy(planner, goal, PlanMode::Mixed, params(0.03, 1, 1e-6));
  const Policy b = planning::solvePolicy(planner, goal, PlanMode::Mixed, params(0.03, 2, 1e-6));
  const Policy c = planning::solvePolicy(planner, goal, PlanMode::Mixed, params(0.03, 5, 1e-6));
  for (const Policy* o : {&b, &c}) {
    CHECK(o->iterations == a.iterations);
    CHECK(o->value == a.value);
    bool same = true;
    for (std::size_t s = 0; s < a.action.size(); ++s)
      same = same && o->action[s].kind == a.action[s].kind && o->action[s].part == a.action[s].part &&
             o->action[s].roll == a.action[s].roll && o->action[s].place == a.action[s].place;
    CHECK(same);
  }
}

TEST_CASE("policy: an observed pose between lattice points takes a neighbour's action", "[planning][policy]") {
  const auto t = lane();
  const auto pm = forwardBack(kCube, 8, 2);
  const auto map = everywhere(t);
  Planner planner(problem(t, pm, map), {});
  const ObjectPose goal{0.15, 0.015, 0};
  const Policy pol = planning::solvePolicy(planner, goal, PlanMode::Push, params(0.015));
  // y = 7 mm: the nearest lattice lane (y = 0) overhangs the long edge, value 0; the lane above
  // (y = 1.5 cm) has the gambler's ruin value and its push towards the goal
  const ObjectPose between{0.045, 0.007, 0};
  REQUIRE(pol.valueAt(between) == 0.0);
  const auto acts = planning::policyActions(planner, pol, between);
  REQUIRE(acts.size() == 1);
  CHECK(acts[0].kind == planning::ActionKind::Push);
  CHECK(acts[0].before == between);
  CHECK(core::objectParts(kCube)[static_cast<std::size_t>(acts[0].part)].facet == core::Axis::XNeg);
  // on a lattice point the nearest state's own action, as before
  const auto on = planning::policyActions(planner, pol, {0.045, 0.015, 0});
  REQUIRE(on.size() == 1);
  CHECK(on[0].part == pol.action[static_cast<std::size_t>(pol.index(3, 1, 0))].part);
  // y = 0 lies on the edge lane, whose square still has the lane above as a corner
  CHECK(planning::policyActions(planner, pol, {0.045, 0.0, 0}).size() == 1);
  // off the table: no action
  CHECK(planning::policyActions(planner, pol, {-0.02, 0.015, 0}).empty());
}

TEST_CASE("policy: bad input is refused", "[planning][policy]") {
  const core::TableConfig t;
  const auto pm = learning::kinematicPushModel(kSsl, 0.03);
  const auto map = everywhere(t);
  Planner planner(problem(t, pm, map), {});
  const PolicyParams pp = params(0.03, 2, 1e-4);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(planning::solvePolicy(planner, {0.40, 0.10, 0}, PlanMode::Push, pp), std::invalid_argument);
  CHECK_THROWS_AS(planning::solvePolicy(planner, {nan, 0.10, 0}, PlanMode::Push, pp), std::invalid_argument);
  CHECK_THROWS_AS(planning::solvePolicy(planner, {0.10, 0.10, 80}, PlanMode::Push, pp), std::invalid_argument);
  CHECK_THROWS_AS(planning::solvePolicy(planner, {0.10, 0.10, 0}, PlanMode::Mixed, pp), std::invalid_argument);
  PolicyParams q;
  CHECK_THROWS_AS(q.set("cell_m", "0"), std::invalid_argument);
  CHECK_THROWS_AS(q.set("cell_m", "nan"), std::invalid_argument);
  CHECK_THROWS_AS(q.set("tolerance", "-1"), std::invalid_argument);
  CHECK_THROWS_AS(q.set("unobserved", "maybe"), std::invalid_argument);
  CHECK_THROWS_AS(q.set("nonsense", "1"), std::invalid_argument);
  CHECK(q.cell_m == Approx(0.01));  // refused values change nothing
  q.set("cell_m", "0.02");
  CHECK(q.cell_m == Approx(0.02));
  CHECK_THROWS_AS(planning::loadPolicyParams(core::ConfigReader::parse("policy:\n  cell_m: 0.5\n", "t.yaml")),
                  std::invalid_argument);
  CHECK_THROWS_AS(planning::loadPolicyParams(core::ConfigReader::parse("policy:\n  unobserved: x\n", "t.yaml")),
                  std::invalid_argument);
  const auto cfg = planning::loadPolicyParams(core::ConfigReader::load(std::string(PUSHGRASP_SOURCE_DIR) +
                                                                       "/config/planner.yaml"));
  CHECK(cfg.cell_m == Approx(0.01));
  // a policy whose arrays do not match its lattice
  Policy pol = planning::solvePolicy(planner, {0.10, 0.20, 24}, PlanMode::Push, pp);
  CHECK_NOTHROW(pol.validate());
  Policy cut = pol;
  cut.value.pop_back();
  CHECK_THROWS_AS(cut.validate(), std::invalid_argument);
  Policy wrong = pol;
  wrong.value[5] = 2.0f;
  CHECK_THROWS_AS(wrong.validate(), std::invalid_argument);
  wrong = pol;
  wrong.nx += 1;
  CHECK_THROWS_AS(wrong.validate(), std::invalid_argument);
  wrong = pol;
  wrong.action[3] = {planning::PolicyActionKind::GraspPlace, 0, 0, pol.states()};
  CHECK_THROWS_AS(wrong.validate(), std::invalid_argument);
}
