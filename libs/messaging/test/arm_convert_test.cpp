// GCC 12 at -O3 sees lcm-gen's decode() inlined into roundTrip() and warns that its local hash
// may be used uninitialized (it is read by __decode_array first): a false positive in generated code
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "pushgrasp/messaging/arm_convert.hpp"

#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/physics/arm_world.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace pushgrasp;

namespace {

template <class Msg>
Msg roundTrip(const Msg& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  Msg out;
  REQUIRE(out.decode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  return out;
}

physics::ArmCommand command() {
  physics::ArmCommand c;
  c.id = 7;
  c.task_id = 3;
  c.action_index = 1;
  c.motion = "contact";
  c.robot = "test_arm";
  c.joint_names = {"j1", "j2"};
  c.time_s = {0.5, 1.0};
  c.positions = {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.3, std::nan(""))};
  return c;
}

}  // namespace

TEST_CASE("an arm command survives the wire, NaN included (the driver refuses it with a reason)", "[messaging][arm]") {
  const physics::ArmCommand back = messaging::fromMsg(roundTrip(messaging::toMsg(command())));
  CHECK(back.id == 7);
  CHECK(back.task_id == 3);
  CHECK(back.action_index == 1);
  CHECK(back.motion == "contact");
  CHECK(back.joint_names == std::vector<std::string>{"j1", "j2"});
  CHECK(back.time_s == std::vector<double>{0.5, 1.0});
  REQUIRE(back.positions.size() == 2);
  CHECK(back.positions[1][0] == 0.3);
  CHECK(std::isnan(back.positions[1][1]));
}

TEST_CASE("an arm command with a bad structure is refused naming the field", "[messaging][arm]") {
  pushgrasp::arm_command_t m = messaging::toMsg(command());
  m.command_id = 0;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("command_id"));
  m = messaging::toMsg(command());
  m.num_joints = -1;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("num_joints"));
  m = messaging::toMsg(command());
  m.num_points = 3;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("time"));
  m = messaging::toMsg(command());
  m.positions[0].push_back(1.0);
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("positions"));
}

TEST_CASE("an arm state survives the wire, unknown statuses and NaN measurements are refused", "[messaging][arm]") {
  physics::ArmState s;
  s.time_s = 1.25;
  s.q = Eigen::Vector2d(0.1, -0.2);
  s.qdot = Eigen::Vector2d(0.0, 0.5);
  s.effort = Eigen::Vector2d(1.0, 2.0);
  s.command_id = 9;
  s.status = physics::ArmStatus::Refused;
  s.refusal = physics::ArmRefusal::VelocityLimits;
  s.reason = "j2 too fast";
  s.engine = "ode";
  s.X_WG.translation() = Eigen::Vector3d(0.1, 0.2, 0.03);
  s.X_WG.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.tool_error_m = 0.001;
  s.contacts.object_links = {"gripper_thumb_pad", "r_hand"};
  s.contacts.table_links = {"r_forearm"};
  pushgrasp::arm_state_t m = roundTrip(messaging::toMsg(s, "test_arm", {"j1", "j2"}, 4));
  CHECK(m.utime == 1250000);
  CHECK(m.reset_id == 4);
  CHECK(m.status == pushgrasp::arm_state_t::REFUSED);
  CHECK(m.refusal == pushgrasp::arm_state_t::VELOCITY_LIMITS);
  const physics::ArmState back = messaging::fromMsg(m);
  CHECK(back.q.isApprox(s.q));
  CHECK(back.status == physics::ArmStatus::Refused);
  CHECK(back.refusal == physics::ArmRefusal::VelocityLimits);
  CHECK(back.X_WG.isApprox(s.X_WG, 1e-12));
  CHECK(back.contacts.object_links == s.contacts.object_links);
  CHECK(back.contacts.table_links == s.contacts.table_links);
  CHECK(m.engine == "ode");
  CHECK(back.engine == "ode");
  m.status = 4;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("status"));
  m.status = 1;
  m.position[0] = std::nan("");
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("position"));
  m.position[0] = 0;
  m.tool_quaternion[0] = 2;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("tool_quaternion"));
}

TEST_CASE("gripper commands and states survive the wire, unknown modes are refused", "[messaging][arm]") {
  physics::GripperCommand c;
  c.id = 2;
  c.mode = physics::GripperMode::Width;
  c.width_m = 0.04;
  c.max_force_n = 5;
  const physics::GripperCommand back = messaging::fromMsg(roundTrip(messaging::toMsg(c)));
  CHECK(back.mode == physics::GripperMode::Width);
  CHECK(back.width_m == 0.04);
  pushgrasp::gripper_command_t m = messaging::toMsg(c);
  m.mode = 7;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("mode"));
  m.mode = 1;
  m.command_id = -3;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("command_id"));

  physics::GripperState s;
  s.time_s = 0.5;
  s.command_id = 2;
  s.status = physics::GripperStatus::Done;
  s.width_m = 0.03;
  s.holding = true;
  pushgrasp::gripper_state_t sm = roundTrip(messaging::toMsg(s, 1));
  CHECK(messaging::fromMsg(sm).holding);
  CHECK(messaging::fromMsg(sm).status == physics::GripperStatus::Done);
  sm.width = INFINITY;
  CHECK_THROWS_WITH(messaging::fromMsg(sm), Catch::Contains("width"));
}

TEST_CASE("a world reset survives the wire, bad objects, poses and postures are refused", "[messaging][arm]") {
  physics::WorldReset r;
  r.id = 5;
  r.task_id = 11;
  r.object.cls = core::ObjectClass::SSL;
  r.object.dims = core::canonicalDims(0.03, 0.03, 0.10);
  r.object.mass_kg = 0.04;
  r.pose = {0.15, 0.12, 3};
  r.joint_names = {"j1", "j2"};
  r.q = Eigen::Vector2d(0.1, 0.2);
  r.seed = 42;
  const physics::WorldReset back = messaging::fromMsg(roundTrip(messaging::toMsg(r)));
  CHECK(back.id == 5);
  CHECK(back.task_id == 11);
  CHECK(back.object.cls == core::ObjectClass::SSL);
  CHECK(back.pose == r.pose);
  CHECK(back.q.isApprox(r.q));
  CHECK(back.seed == 42);
  pushgrasp::sim_control_t m = messaging::toMsg(r);
  m.command = 3;
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("command"));
  m = messaging::toMsg(r);
  m.pose.ori = 72;
  CHECK_THROWS(messaging::fromMsg(m));
  m = messaging::toMsg(r);
  m.positions[1] = std::nan("");
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("positions"));
  m = messaging::toMsg(r);
  m.object.mass = -1;
  CHECK_THROWS(messaging::fromMsg(m));
}

TEST_CASE("a camera frame becomes an object state in simulated time", "[messaging][arm]") {
  physics::ObjectObservation o;
  o.time_s = 2.0;
  o.position_W = Eigen::Vector3d(0.1, 0.2, 0.015);
  o.q_WO = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  o.pose = {0.1, 0.2, 1};
  pushgrasp::object_state_t m = roundTrip(messaging::toMsg(o, 8));
  CHECK(m.utime == 2000000);
  CHECK(m.task_id == 8);
  CHECK(m.action_index == -1);
  const physics::ObjectObservation back = messaging::observationFromMsg(m);
  CHECK(back.position_W.isApprox(o.position_W));
  CHECK(back.q_WO.isApprox(o.q_WO));
  m.quaternion[0] = std::nan("");
  CHECK_THROWS_WITH(messaging::observationFromMsg(m), Catch::Contains("quaternion"));
}
