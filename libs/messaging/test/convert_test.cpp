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
