#include "pushgrasp/messaging/convert.hpp"

#include "pushgrasp/joint_trajectory_t.hpp"

#include <catch2/catch.hpp>

using namespace pushgrasp;

TEST_CASE("a transition model message refuses dims that contradict its class", "[messaging][convert]") {
  const core::ObjectDims dims = core::canonicalDims(0.03, 0.03, 0.10);
  learning::PushModel push(dims, 0.03, 0.01);
  push.add(0, 0, 4, 0, 1);
  pushgrasp::transition_model_t m = messaging::toMsg(&push, nullptr);
  CHECK(m.class_name == "SSL");
  CHECK(m.num_parts == 14);
  CHECK(m.num_push == 1);
  CHECK(messaging::fromMsg(m).push.has_value());
  m.class_name = "SSS";
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("does not match dims"));
  m.class_name = "SSL";
  m.push_outcome[0] = 648;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("push_outcome"));
  m.push_outcome[0] = 4;
  m.push_row[0] = 6 * 14;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("push_row"));
  m.push_row[0] = 0;
  m.push_count[0] = -2;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("push_count"));
}

TEST_CASE("a plan message refuses a tree whose parents point nowhere", "[messaging][convert]") {
  planning::Plan plan;
  plan.tree = {{{0.1, 0.1, 0}, -1}, {{0.13, 0.1, 0}, 0}};
  pushgrasp::plan_t m = messaging::toMsg(plan);
  CHECK(m.num_nodes == 2);
  CHECK(messaging::fromMsg(m).tree.size() == 2);
  m.tree[1].parent = 5;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("tree.parent"));
  m.tree[1].parent = 0;
  m.mode = "teleport";
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("mode"));
}

TEST_CASE("a message that claims more elements than it has bytes is refused before allocating",
          "[messaging][convert]") {
  pushgrasp::joint_trajectory_t t{};
  t.robot = "";
  std::string bytes(static_cast<std::size_t>(t.getEncodedSize()), '\0');
  REQUIRE(t.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
  // fingerprint 8, utime 8, task_id 8, action_index 4, robot "" (4 + 1): then num_joints
  const std::size_t at = 8 + 8 + 8 + 4 + 5;
  for (const std::uint32_t claim : {0x7fffffffu, 0x80000000u, 1000000u}) {
    std::string bad = bytes;
    for (int i = 0; i < 4; ++i) bad[at + i] = static_cast<char>((claim >> (24 - 8 * i)) & 0xff);
    pushgrasp::joint_trajectory_t d;
    CHECK(d.decode(bad.data(), 0, static_cast<int>(bad.size())) < 0);
    CHECK(d.joint_names.capacity() < 1000);
  }
}

TEST_CASE("an array count is bounded by the bytes left over an element's smallest encoding", "[messaging][convert]") {
  // a plan whose num_actions claims as many actions as it has bytes left (each needs ~110)
  pushgrasp::plan_t m{};
  m.status = pushgrasp::plan_t::SOLVED;
  m.mode = "push";
  std::string bytes(static_cast<std::size_t>(m.getEncodedSize()), '\0');
  REQUIRE(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
  bytes += std::string(200000, '\0');  // zeros: they would decode as empty actions
  // find num_actions: after the three poses and distance (count from the end instead: the tail
  // of an empty plan is num_actions, num_nodes, num_path_nodes, targets and six doubles)
  const std::size_t tail = 4 + 4 + 4 + 4 + 6 * 8;
  const std::size_t at = bytes.size() - 200000 - tail;
  {
    pushgrasp::plan_t same;  // the offset is right: with the count untouched the plan decodes
    CHECK(same.decode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()) - 200000);
    CHECK(bytes.substr(at, 4) == std::string(4, '\0'));
  }
  const std::uint32_t claim = 200000;
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>((claim >> (24 - 8 * i)) & 0xff);
  pushgrasp::plan_t d;
  CHECK(d.decode(bytes.data(), 0, static_cast<int>(bytes.size())) < 0);
  CHECK(d.actions.capacity() < 10000);  // 200000 / ~110 bytes at most
  // and a plan over the semantic bound is refused by fromMsg
  pushgrasp::plan_t big{};
  big.status = pushgrasp::plan_t::SOLVED;
  big.mode = "push";
  big.num_actions = planning::kMaxPlanActions + 1;
  big.actions.resize(static_cast<std::size_t>(big.num_actions));
  CHECK_THROWS_WITH(messaging::fromMsg(big), Catch::Contains("plan_t.num_actions"));
}

TEST_CASE("message fields that size work or memory are bounded", "[messaging][convert]") {
  pushgrasp::object_pose_t p{};
  p.x = -3e4;
  p.y = 0.1;
  CHECK_THROWS_WITH(messaging::fromMsg(p), Catch::Contains("is not on any table"));
  pushgrasp::object_spec_t s{};
  s.dims[0] = 0.03;
  s.dims[1] = 0.10;
  s.dims[2] = 0.03;
  s.mass = 0.1;
  s.friction = 0.5;
  s.name = std::string(60000, 'n');
  CHECK_THROWS_WITH(messaging::fromMsg(s), Catch::Contains("object_spec_t.name: 60000 bytes"));
  // model counts near DBL_MAX would make every probability 1
  const core::ObjectDims dims = core::canonicalDims(0.03, 0.03, 0.10);
  learning::PushModel push(dims, 0.03, 0.01);
  push.add(0, 0, 4, 0, 1);
  learning::GraspModel grasp(dims, 0.03, 1, 1);
  pushgrasp::transition_model_t m = messaging::toMsg(&push, &grasp);
  m.push_count[0] = 1e308;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("push_count"));
  m.push_count[0] = 1;
  m.grasp_total[0] = 1e308;
  m.grasp_success[0] = 1e308;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("grasp_total"));
  m.grasp_total[0] = m.grasp_success[0] = 0;
  m.push_prior = 1e308;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("push_prior"));
}

TEST_CASE("a plan survives the wire: every status, reason, cost and action kind", "[messaging][convert]") {
  using planning::ActionKind;
  using planning::PlanStatus;
  for (const PlanStatus status : {PlanStatus::Solved, PlanStatus::Approximate, PlanStatus::Failed,
                                  PlanStatus::InvalidStart, PlanStatus::InvalidGoal}) {
    planning::Plan plan;
    plan.request_id = 17;
    plan.seed = 99;
    plan.status = status;
    // an invalid start whose reason does not start with "start" (it used to come back as an
    // invalid goal: the wire carried "invalid" and the kind was guessed from the reason)
    plan.reason = "invalid start: footprint off the table (" + planning::statusName(status) + ")";
    plan.mode = planning::PlanMode::Mixed;
    plan.start = {0.2, 0.1, 38};
    plan.goal = {0.1, 0.2, 60};
    plan.final_pose = {0.11, 0.19, 60};
    plan.distance = 0.0141;
    for (const ActionKind kind : {ActionKind::Push, ActionKind::Grasp, ActionKind::Place}) {
      planning::PlanAction a;
      a.kind = kind;
      a.part = 3 + static_cast<int>(kind);
      a.gripper_roll = 2;
      a.gripper_ori = 17;
      a.gripper_world_ori = 55;
      a.gripper_position_W = {0.2, 0.1, 0.015};
      a.push_direction_W = {0, 1, 0};
      a.before = {0.2, 0.1, 38};
      a.expected = {0.2, 0.13, 38};
      a.probability = 0.25 * (1 + static_cast<int>(kind));
      plan.actions.push_back(a);
    }
    plan.tree = {{{0.2, 0.1, 38}, -1}, {{0.2, 0.13, 38}, 0}};
    plan.path_nodes = {0, 1};
    plan.targets = 42;
    plan.cost = 1.5;
    plan.success_probability = 0.0234375;
    plan.time_ms = 3.25;
    plan.push_only_cost = -1;
    plan.grasp_path_cost = 1.5;
    // through the bytes, as a receiver sees it
    const pushgrasp::plan_t m = messaging::toMsg(plan);
    CHECK(m.status == static_cast<int>(status));
    std::string bytes(static_cast<std::size_t>(m.getEncodedSize()), '\0');
    REQUIRE(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
    pushgrasp::plan_t d;
    REQUIRE(d.decode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
    const planning::Plan back = messaging::fromMsg(d);
    INFO(planning::statusName(status));
    CHECK(back.status == status);
    CHECK(back.reason == plan.reason);
    CHECK(back.request_id == 17);
    CHECK(back.seed == 99);
    CHECK(back.mode == planning::PlanMode::Mixed);
    CHECK(back.final_pose == plan.final_pose);
    CHECK(back.distance == plan.distance);
    CHECK(back.targets == 42);
    CHECK(back.cost == plan.cost);
    CHECK(back.success_probability == plan.success_probability);
    CHECK(back.time_ms == plan.time_ms);
    CHECK(back.push_only_cost == -1);
    CHECK(back.grasp_path_cost == 1.5);
    REQUIRE(back.actions.size() == 3);
    for (std::size_t i = 0; i < 3; ++i) {
      CHECK(back.actions[i].kind == plan.actions[i].kind);
      CHECK(back.actions[i].part == plan.actions[i].part);
      CHECK(back.actions[i].probability == plan.actions[i].probability);
      CHECK(back.actions[i].expected == plan.actions[i].expected);
      CHECK((back.actions[i].gripper_position_W - plan.actions[i].gripper_position_W).norm() == 0);
    }
    CHECK(back.tree.size() == 2);
    CHECK(back.path_nodes == plan.path_nodes);
  }
  // a status or kind outside the enums is refused
  planning::Plan plan;
  plan.tree = {{{0.1, 0.1, 0}, -1}};
  pushgrasp::plan_t m = messaging::toMsg(plan);
  for (const int bad : {-1, 5, 100}) {
    m.status = static_cast<int8_t>(bad);
    CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("status"));
  }
  m.status = pushgrasp::plan_t::SOLVED;
  m.actions.resize(1);
  m.num_actions = 1;
  m.actions[0].kind = 3;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("kind"));
}
