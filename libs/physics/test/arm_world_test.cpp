// The arm world (issue 13): the iCub from its URDF as a Bullet multibody (its links where the
// kinematics' FK puts them, trajectories tracked, bad commands refused, runs repeatable), and a
// gantry arm whose motions are exact (no IK) for the contact physics: a push against the learning
// scene's point pusher, a grasp that lifts and holds the box.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/kinematics/collision.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/arm_world.hpp"
#include "pushgrasp/physics/trials.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

using namespace pushgrasp;
namespace fs = std::filesystem;

namespace {

core::Config projectConfig() { return core::loadConfig(fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml"); }

physics::ArmWorldSettings defaultSettings(const core::Config& c) { return physics::loadArmWorldSettings(c); }

const kinematics::Robot& icub() {
  static const kinematics::Robot r = kinematics::loadRobot(projectConfig().robot_file, projectConfig().table);
  return r;
}

// a Cartesian gantry: x, y, z slides and a yaw joint; the tool frame G looks down with its tip
// direction (-Y_G) along W +x: R_WG = [-y, -x, -z]. The base sits at the table corner, so q's
// slides are the tool's W coordinates.
constexpr const char* kGantryUrdf = R"(<?xml version="1.0"?>
<robot name="gantry">
  <link name="base"/>
  <link name="sx"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="sy"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="sz"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="head"><inertial><origin xyz="0 0 0.02"/><mass value="0.3"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="x" type="prismatic"><parent link="base"/><child link="sx"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.5" effort="200" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="sx"/><child link="sy"/><axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.5" effort="200" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="sy"/><child link="sz"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.3" effort="200" velocity="1"/></joint>
  <joint name="yaw" type="revolute"><parent link="sz"/><child link="head"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="3"/></joint>
  <joint name="tool_fixed" type="fixed"><parent link="head"/><child link="tool"/></joint>
</robot>)";

// capsules in the tool link's frame T (= head): a vertical 5 mm finger whose surface touches the
// tool origin on the tip side (its axis 5 mm behind, along +Y_G = -x_W)
kinematics::Robot gantry(bool finger, const std::string& urdf_text = kGantryUrdf, const std::string& file = "gantry.urdf") {
  const fs::path dir = fs::temp_directory_path() / "pushgrasp-arm-world-test";
  fs::create_directories(dir);
  const fs::path urdf = dir / file;  // tests run in parallel: another URDF text, another file
  {
    std::ofstream out(urdf);
    out << urdf_text;
  }
  std::string yaml = R"(robot:
  name: gantry
  urdf: gantry.urdf
  base_link: base
  tip_link: tool
  base_in_table: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}
  tool: {xyz: [0, 0, 0], rpy_deg: [180, 0, -90]}
  ik: {position_tolerance_m: 1.0e-5, orientation_tolerance_rad: 1.0e-5, orientation_weight_m: 0.2,
       max_iterations: 60, restarts: 10, nlopt_max_evaluations: 100, method: dls+nlopt}
  path: {step_m: 0.005, max_joint_step_deg: 10, max_iterations: 30}
  reach: {free_angle_deg: 30, free_axis: [0, -1, 0], first_seeds: 2, restarts: 2, path_retries: 1,
          probe_restarts: 10, lift_height_m: 0.03, seed: 1}
  collision:
    contact_tolerance_m: 0.003
    clearance_m: 0.0
    extra:
)";
  if (finger)
    yaml += "      - {link: tool, radius_m: 0.005, from: [-0.005, 0, 0.06], to: [-0.005, 0, -0.003], gripper: true}\n";
  else
    yaml += "      - {link: tool, radius_m: 0.01, from: [0, 0, 0.10], to: [0, 0, 0.06], gripper: true}\n";
  const core::ConfigReader top = core::ConfigReader::parse(yaml, (dir / "gantry.yaml").string());
  kinematics::Robot r = kinematics::makeRobot(top.child("robot"), urdf_text, urdf.string(), projectConfig().table);
  r.urdf_file = urdf;
  return r;
}

// a straight-line trajectory of the gantry through tool positions (yaw 0) at `speed`
physics::ArmCommand gantryPath(std::int64_t id, const Eigen::Vector3d& from, const std::vector<Eigen::Vector3d>& to,
                               double speed) {
  physics::ArmCommand c;
  c.id = id;
  double t = 0;
  Eigen::Vector3d prev = from;
  for (const Eigen::Vector3d& p : to) {
    t += std::max((p - prev).norm() / speed, 0.01);
    Eigen::VectorXd q(4);
    q << p.x(), p.y(), p.z(), 0;
    c.time_s.push_back(t);
    c.positions.push_back(q);
    prev = p;
  }
  return c;
}

Eigen::VectorXd gantryQ(const Eigen::Vector3d& p) {
  Eigen::VectorXd q(4);
  q << p.x(), p.y(), p.z(), 0;
  return q;
}

physics::ArmCommand icubMove(const physics::ArmWorld& w, std::int64_t id, double delta, double duration) {
  physics::ArmCommand c;
  c.id = id;
  c.joint_names = w.robot().chain.jointNames();
  const Eigen::VectorXd q0 = w.armState().q;
  Eigen::VectorXd q1 = q0;
  for (int j = 0; j < q1.size(); ++j)
    q1[j] = std::clamp(q0[j] + (j % 2 ? -delta : delta), w.lowerLimits()[j], w.upperLimits()[j]);
  for (int k = 1; k <= 10; ++k) {
    c.time_s.push_back(duration * k / 10);
    c.positions.push_back(q0 + (q1 - q0) * (k / 10.0));
  }
  return c;
}

}  // namespace

TEST_CASE("sim.yaml loads, and its bad values are refused naming the key", "[physics][arm]") {
  const core::Config c = projectConfig();
  const physics::ArmWorldSettings s = defaultSettings(c);
  CHECK(s.state_rate_hz == 100);
  CHECK(s.gripper.max_width_m > s.gripper.min_width_m);
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {drive: {kp: -1}}", "s.yaml", {}), Catch::Contains("sim.drive.kp"));
  // every positive quantity has an upper bound: a year-long settle or a 1e300 speed is refused
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {gripper: {speed_m_s: 1.0e300}}", "s.yaml", {}),
                    Catch::Contains("sim.gripper.speed_m_s") && Catch::Contains("at most 10"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {drive: {settle_timeout_s: 3.2e7}}", "s.yaml", {}),
                    Catch::Contains("sim.drive.settle_timeout_s"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {state_rate_hz: 1.0e9}", "s.yaml", {}),
                    Catch::Contains("sim.state_rate_hz"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {gripper: {min_width_m: 0.2}}", "s.yaml", {}),
                    Catch::Contains("min_width_m"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("other: 1", "s.yaml", {}), Catch::Contains("sim"));
  // a typo anywhere is refused with its path, as in the other config files
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {drive: {kpp: 0.5}}", "s.yaml", {}),
                    Catch::Contains("sim.drive.kpp: unknown key"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {state_rate_hz: 100, camra: {rate_hz: 30}}", "s.yaml", {}),
                    Catch::Contains("sim.camra"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {gripper: {pads_replace_fingers: maybe}}", "s.yaml", {}),
                    Catch::Contains("sim.gripper.pads_replace_fingers"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {settle_limit_s: -1}", "s.yaml", {}), Catch::Contains("sim.settle_limit_s"));
  CHECK_FALSE(physics::parseArmWorldSettings("sim: {gripper: {pads_replace_fingers: false}}", "s.yaml", {}).gripper.pads_replace_fingers);
  // the ODE world's section
  CHECK(s.engine.ode_max_contacts == 4);
  CHECK(physics::parseArmWorldSettings("sim: {ode: {erp: 0.5}}", "s.yaml", {}).engine.ode_erp == 0.5);
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {ode: {max_contacts: 0}}", "s.yaml", {}), Catch::Contains("sim.ode.max_contacts"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {ode: {stepper: quick}}", "s.yaml", {}), Catch::Contains("sim.ode.stepper"));
  CHECK(s.ode_stop_fudge_factor == 0.1);
  CHECK(physics::parseArmWorldSettings("sim: {ode: {stop_fudge_factor: 0.5}}", "s.yaml", {}).ode_stop_fudge_factor == 0.5);
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {ode: {stop_fudge_factor: 1.5}}", "s.yaml", {}),
                    Catch::Contains("sim.ode.stop_fudge_factor"));
  CHECK_THROWS_WITH(physics::parseArmWorldSettings("sim: {ode: {stop_fudge_factor: .nan}}", "s.yaml", {}),
                    Catch::Contains("sim.ode.stop_fudge_factor"));
}

TEST_CASE("the iCub multibody puts every link where the chain's FK does", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  physics::ArmWorld w(icub(), c.table, c.object(core::ObjectClass::SSL), defaultSettings(c), 1, engine);
  REQUIRE(w.dof() == 10);
  // the URDF's limits: the iCub's wrist may give 0.65 N m, its velocity limit is capped by sim.yaml
  CHECK(w.effortLimits()[9] == Approx(0.65));
  CHECK(w.velocityLimits().maxCoeff() <= w.settings().drive.max_speed_rad_s);
  kinematics::ChainData data(icub().chain);
  for (int round = 0; round < 2; ++round) {
    const Eigen::VectorXd q = w.armState().q;
    kinematics::forwardKinematics(icub().chain, data, q);
    for (int l = 0; l < static_cast<int>(icub().chain.links.size()); ++l) {
      const Eigen::Isometry3d X_fk = icub().X_W_B * kinematics::linkPose(icub().chain, data, l);
      const Eigen::Isometry3d X_mb = w.linkPose(l);
      INFO("link " << icub().chain.links[static_cast<std::size_t>(l)].name);
      CHECK((X_fk.translation() - X_mb.translation()).norm() < 1e-4);
      CHECK(kinematics::rotationLog(X_fk.linear().transpose() * X_mb.linear()).norm() < 1e-3);
    }
    REQUIRE(w.commandTrajectory(icubMove(w, 1, 0.15, 1.0)).accepted());
    w.runUntilIdle(3.0);
  }
}

TEST_CASE("on the iCub the pads are the fingers: nothing of the hand is left between the open pads", "[physics][arm]") {
  const core::Config c = projectConfig();
  const kinematics::Robot& r = icub();
  physics::GripperSpec g = defaultSettings(c).gripper;
  REQUIRE(g.pads_replace_fingers);
  // the space between the open pads, in the tool frame G: x_G from the finger's inner face to the
  // thumb's, the pads' length along y_G and depth along z_G
  kinematics::Box between;
  between.min_W = Eigen::Vector3d(-g.max_width_m, g.pad_offset_y_m - 0.5 * g.pad_length_m, -0.5 * g.pad_depth_m);
  between.max_W = Eigen::Vector3d(0, g.pad_offset_y_m + 0.5 * g.pad_length_m, 0.5 * g.pad_depth_m);
  const Eigen::Isometry3d X_GJ = (r.chain.X_last_tip * r.chain.X_tip_tool).inverse();
  const auto boxSupport = [&](const Eigen::Vector3d& d) {
    return Eigen::Vector3d(d.x() >= 0 ? between.max_W.x() : between.min_W.x(), d.y() >= 0 ? between.max_W.y() : between.min_W.y(),
                           d.z() >= 0 ? between.max_W.z() : between.min_W.z());
  };
  const std::vector<kinematics::LinkShape>& shapes = r.collision.shapes;
  const auto onHand = [&](const kinematics::LinkShape& sh) {
    return r.chain.links[static_cast<std::size_t>(sh.link_index)].joint == r.chain.dof() - 1;
  };
  const auto hits = [&](const std::vector<bool>& built) {
    int n = 0;
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const kinematics::LinkShape& sh = shapes[i];
      if (!built[i] || !onHand(sh)) continue;
      const Eigen::Isometry3d X_GS = X_GJ * r.chain.links[static_cast<std::size_t>(sh.link_index)].X_joint_link * sh.X_L_S;
      if (kinematics::convexIntersect([&](const Eigen::Vector3d& d) { return kinematics::shapeSupport(sh, X_GS, d); }, boxSupport)) ++n;
    }
    return n;
  };
  const std::vector<bool> built = physics::builtShapes(r, g);
  REQUIRE(built.size() == shapes.size());
  INFO("shapes left out: " << std::count(built.begin(), built.end(), false) << " of " << built.size());
  CHECK(hits(built) == 0);
  // the hand's shapes that are built: the palm (the URDF's r_hand mesh), none off the hand left out
  int hand_built = 0, extras_left_out = 0;
  for (std::size_t i = 0; i < built.size(); ++i) {
    if (!onHand(shapes[i])) CHECK(built[i]);
    if (onHand(shapes[i]) && built[i]) ++hand_built;
    if (!built[i] && shapes[i].source == kinematics::ShapeSource::Extra) ++extras_left_out;
  }
  CHECK(hand_built >= 1);
  CHECK(extras_left_out == 2);  // robot.yaml's two finger capsules
  // with every shape built, the iCub's fingers lie between the pads (why they are left out)
  g.pads_replace_fingers = false;
  CHECK(hits(physics::builtShapes(r, g)) >= 1);
}

TEST_CASE("the iCub tracks a joint trajectory within 5 mm at the tool and ends within the goal tolerance", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  physics::ArmWorld w(icub(), c.table, c.object(core::ObjectClass::SSL), defaultSettings(c), 1, engine);
  const physics::ArmCommand cmd = icubMove(w, 3, 0.2, 1.5);
  REQUIRE(w.commandTrajectory(cmd).accepted());
  CHECK(w.armState().status == physics::ArmStatus::Tracking);
  w.advance(0.75);
  CHECK(w.armState().status == physics::ArmStatus::Tracking);
  const double spent = w.runUntilIdle(5.0);
  const physics::ArmState s = w.armState();
  CHECK(s.status == physics::ArmStatus::Done);
  CHECK(s.command_id == 3);
  CHECK(spent < 1.5);  // the rest of the 1.5 s, plus settling
  CHECK(s.max_tool_error_m < 0.005);
  CHECK(s.mean_tool_error_m < 0.002);
  CHECK(w.contactSteps() == 0);  // in the air: Bullet solved every step with bullet_free_solver_iterations
  CHECK((s.q - cmd.positions.back()).cwiseAbs().maxCoeff() <= w.settings().drive.goal_tolerance_rad);
}

TEST_CASE("a trajectory the arm cannot follow ends by the clock, with the joint and how far off as the reason", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  physics::ArmWorldSettings weak = defaultSettings(c);
  weak.drive.effort_scale = 1e-4;  // the motors cannot hold the arm up against gravity
  physics::ArmWorld w(icub(), c.table, c.object(core::ObjectClass::SSL), weak, 1, engine);
  const physics::ArmCommand cmd = icubMove(w, 4, 0.2, 0.5);
  REQUIRE(w.commandTrajectory(cmd).accepted());
  w.runUntilIdle(0.5 + weak.drive.settle_timeout_s + 0.1);
  const physics::ArmState s = w.armState();
  CHECK(s.status == physics::ArmStatus::Done);
  CHECK(s.time_from_start_s == Approx(0.5 + weak.drive.settle_timeout_s).margin(2 * w.timestep()));
  CHECK(s.reason.rfind("settle timeout: ", 0) == 0);
  INFO(s.reason);
  CHECK((s.q - cmd.positions.back()).cwiseAbs().maxCoeff() > weak.drive.goal_tolerance_rad);
  // the next command tracked to its goal clears the reason
  physics::ArmWorld ok(icub(), c.table, c.object(core::ObjectClass::SSL), defaultSettings(c), 1, engine);
  REQUIRE(ok.commandTrajectory(icubMove(ok, 5, 0.1, 0.5)).accepted());
  ok.runUntilIdle(3);
  CHECK(ok.armState().status == physics::ArmStatus::Done);
  CHECK(ok.armState().reason.empty());
}

TEST_CASE("a trajectory that ends on a joint limit stops there without a jump", "[physics][arm]") {
  // ODE's joint stop and motor share one row: a joint past its stop whose motor drives it back
  // gets the motor's force limit as a force outside the solve for one step (times ODE's fudge
  // factor); with ODE's default (1) the gantry's x slide (200 N on 1.8 kg) jumped back at
  // 0.4 m/s, and the iCub's shoulder threw a grasped box off the table at the end of a carry
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  physics::ArmWorld w(gantry(true), c.table, c.object(core::ObjectClass::SSS), defaultSettings(c), 1, engine);
  const Eigen::Vector3d from(-0.05, 0.15, 0.10), to(-0.10, 0.15, 0.10);  // x's lower limit is -0.1
  w.reset(c.object(core::ObjectClass::SSS), {0.15, 0.15, 0}, gantryQ(from), 1);
  w.runUntilIdle(1.0);
  const double speed = 0.1;
  REQUIRE(w.commandTrajectory(gantryPath(1, from, {to}, speed)).accepted());
  double fastest = 0;
  for (int k = 0; k < 300 && (k < 10 || w.armState().status == physics::ArmStatus::Tracking); ++k) {
    w.step();
    fastest = std::max(fastest, std::abs(w.armState().qdot[0]));
  }
  for (int k = 0; k < 60; ++k) {  // holding on the limit
    w.step();
    fastest = std::max(fastest, std::abs(w.armState().qdot[0]));
  }
  INFO("fastest x " << fastest << " m/s, x " << w.armState().q[0]);
  CHECK(w.armState().status == physics::ArmStatus::Done);
  CHECK(fastest < 1.5 * speed);
  CHECK(std::abs(w.armState().q[0] - to.x()) < 0.002);
  // and a motion away from the limit leaves it (ODE's factor 0 would leave the joint on its stop)
  REQUIRE(w.commandTrajectory(gantryPath(2, to, {from}, speed)).accepted());
  w.runUntilIdle(2.0);
  CHECK(w.armState().status == physics::ArmStatus::Done);
  CHECK(std::abs(w.armState().q[0] - from.x()) < 0.002);
}

TEST_CASE("commands outside the limits, too fast, with NaN or off the measured posture are refused and nothing moves", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  physics::ArmWorld w(icub(), c.table, c.object(core::ObjectClass::SSL), defaultSettings(c), 1, engine);
  w.advance(0.5);  // the arm takes up its weight (a few mrad), the object settles
  const Eigen::VectorXd q0 = w.armState().q;
  const Eigen::Isometry3d X0 = w.objectPose();
  auto refused = [&](physics::ArmCommand cmd, physics::ArmRefusal why, const char* words) {
    const physics::CommandResult r = w.commandTrajectory(cmd);
    CHECK(r.refusal == why);
    CHECK_THAT(r.reason, Catch::Contains(words));
    const physics::ArmState s = w.armState();
    CHECK(s.status == physics::ArmStatus::Refused);
    CHECK(s.refusal == why);
    CHECK(s.command_id == cmd.id);
    w.advance(0.3);
    CHECK((w.armState().q - q0).cwiseAbs().maxCoeff() < 1e-3);
    CHECK((w.objectPose().translation() - X0.translation()).norm() < 1e-4);
  };
  physics::ArmCommand ok = icubMove(w, 10, 0.1, 1.0);
  REQUIRE(w.checkTrajectory(ok).accepted());

  physics::ArmCommand cmd = ok;
  cmd.positions[5][3] = std::nan("");
  refused(cmd, physics::ArmRefusal::NotFinite, "not finite");
  cmd = ok;
  cmd.id = 11;
  cmd.positions[9][6] = w.upperLimits()[6] + 0.1;
  refused(cmd, physics::ArmRefusal::JointLimits, "outside");
  cmd = ok;
  cmd.id = 12;
  for (double& t : cmd.time_s) t *= 0.01;  // 0.1 rad in 10 ms: 10 rad/s
  refused(cmd, physics::ArmRefusal::VelocityLimits, "rad/s");
  cmd = ok;
  cmd.id = 13;
  cmd.time_s.insert(cmd.time_s.begin(), 0.0);
  cmd.positions.insert(cmd.positions.begin(), ok.positions.back());
  refused(cmd, physics::ArmRefusal::StartMismatch, "measured");
  cmd = ok;
  cmd.id = 14;
  std::swap(cmd.time_s[2], cmd.time_s[3]);
  refused(cmd, physics::ArmRefusal::Times, "increase");
  cmd = ok;
  cmd.id = 15;
  std::swap(cmd.joint_names[0], cmd.joint_names[1]);
  refused(cmd, physics::ArmRefusal::JointNames, "joint names");
  cmd = ok;
  cmd.id = 16;
  cmd.time_s.clear();
  cmd.positions.clear();
  refused(cmd, physics::ArmRefusal::Empty, "no waypoints");
  cmd = ok;
  cmd.id = 17;
  cmd.robot = "someone_else";
  refused(cmd, physics::ArmRefusal::WrongRobot, "someone_else");

  physics::GripperCommand g;
  g.id = 1;
  g.mode = physics::GripperMode::Width;
  g.width_m = 0.5;
  CHECK_FALSE(w.commandGripper(g).accepted());
  CHECK(w.gripperState().status == physics::GripperStatus::Refused);
  g.width_m = std::nan("");
  CHECK_FALSE(w.commandGripper(g).accepted());

  // the good one moves
  REQUIRE(w.commandTrajectory(ok).accepted());
  w.runUntilIdle(3.0);
  CHECK(w.armState().status == physics::ArmStatus::Done);
  CHECK((w.armState().q - q0).cwiseAbs().maxCoeff() > 0.05);
  CHECK_THROWS_WITH(w.reset(core::ObjectPose{0.5, 0.1, 0}), Catch::Contains("off the table"));
}

TEST_CASE("the same reset and commands give the same run, bit for bit, in one world or two", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  auto run = [&](physics::ArmWorld& w) {
    w.reset(c.object(core::ObjectClass::SSL), core::ObjectPose{0.15, 0.12, 0}, Eigen::VectorXd(), 7);
    REQUIRE(w.commandTrajectory(icubMove(w, 1, 0.2, 0.5)).accepted());
    w.runUntilIdle(2.0);
    const Eigen::VectorXd q = w.armState().q;
    std::vector<double> out(q.data(), q.data() + q.size());
    const Eigen::Isometry3d X = w.objectPose();
    out.insert(out.end(), X.data(), X.data() + 16);
    out.push_back(w.observation().position_W.x());
    out.push_back(w.time_s());
    return out;
  };
  physics::ArmWorld a(icub(), c.table, c.object(core::ObjectClass::SSL), defaultSettings(c), 7, engine);
  physics::ArmWorld b(icub(), c.table, c.object(core::ObjectClass::SSL), defaultSettings(c), 7, engine);
  const std::vector<double> first = run(a);
  CHECK(run(a) == first);
  CHECK(run(b) == first);
  // the camera: the same frame under the same seed, another under another
  a.reset(c.object(core::ObjectClass::SSL), core::ObjectPose{0.15, 0.12, 0}, Eigen::VectorXd(), 8);
  REQUIRE(a.commandTrajectory(icubMove(a, 1, 0.2, 0.5)).accepted());
  a.runUntilIdle(2.0);
  CHECK(a.observation().position_W.x() != first[first.size() - 2]);
}

TEST_CASE("an arm push moves the box as the learning scene's point pusher does for a centred push", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  const core::ObjectSpec dice = c.object(core::ObjectClass::SSS);
  const physics::LearnerConfig learner = physics::loadLearnerConfig(c.learner_file);
  // the point pusher: dice at rest in orientation 0, centred push into its X- facet (along +x)
  const std::vector<core::Part> parts = core::objectParts(dice.dims);
  const core::Part* part = nullptr;
  for (const core::Part& p : parts)
    if (p.facet == core::Axis::XNeg) part = &p;
  REQUIRE(part);
  auto scene = physics::makeScene(engine, physics::makeSceneSpec(dice, learner), learner.engine_settings);
  const physics::PushResult point =
      physics::runPushTrial(*scene, dice.dims, parts, physics::centredPushTrial(*part, 0), learner.push, c.table.push_length_m);
  REQUIRE(point.status == physics::PushStatus::Ok);
  const Eigen::Vector3d d_point = point.X_WO_final.translation() - point.X_WO_start.translation();
  const double yaw_point = kinematics::rotationLog(point.X_WO_start.linear().transpose() * point.X_WO_final.linear()).norm();

  // the arm: the gantry's finger touches the facet centre and pushes 3 cm along +x at the same
  // speed (the pads 2 cm behind the finger, so that the finger alone pushes, as the sphere does)
  physics::ArmWorldSettings s = defaultSettings(c);
  s.gripper.pad_offset_y_m = 0.03;
  s.gripper.pads_replace_fingers = false;  // the finger pushes, the pads stay out of the way
  physics::ArmWorld w(gantry(true), c.table, dice, s, 1, engine);
  const core::ObjectPose start{0.15, 0.15, 0};
  const Eigen::Vector3d contact(start.x - 0.5 * dice.dims.x, start.y, 0.5 * dice.dims.z);
  const Eigen::Vector3d pre = contact - Eigen::Vector3d(learner.push.contact_gap_m, 0, 0);
  const Eigen::Vector3d above = pre + Eigen::Vector3d(0, 0, 0.05);
  w.reset(dice, start, gantryQ(above), 1);
  w.runUntilIdle(1.0);
  REQUIRE(w.commandTrajectory(gantryPath(1, above, {pre}, 0.1)).accepted());
  w.runUntilIdle(2.0);
  const Eigen::Isometry3d X_start = w.objectPose();
  CHECK(w.contacts().object_links.empty());
  const double travel = learner.push.contact_gap_m + c.table.push_length_m;
  REQUIRE(w.commandTrajectory(gantryPath(2, pre, {pre + Eigen::Vector3d(travel, 0, 0)}, learner.push.speed_m_s)).accepted());
  w.runUntilIdle(2.0);
  REQUIRE(w.armState().status == physics::ArmStatus::Done);
  REQUIRE(w.commandTrajectory(gantryPath(3, pre + Eigen::Vector3d(travel, 0, 0), {pre + Eigen::Vector3d(travel - 0.01, 0, 0.05)}, 0.1)).accepted());
  w.runUntilIdle(2.0);
  const Eigen::Isometry3d X_end = w.objectPose();
  const Eigen::Vector3d d_arm = X_end.translation() - X_start.translation();
  const double yaw_arm = kinematics::rotationLog(X_start.linear().transpose() * X_end.linear()).norm();
  INFO("point pusher moved " << d_point.transpose() << " turned " << yaw_point << "; arm moved " << d_arm.transpose()
                             << " turned " << yaw_arm);
  CHECK(w.contacts().object_links == std::vector<std::string>{"head"});
  CHECK(d_point.x() > 0.02);
  CHECK(std::abs(d_arm.x() - d_point.x()) < 0.004);
  CHECK(std::abs(d_arm.y() - d_point.y()) < 0.003);
  CHECK(std::abs(yaw_arm - yaw_point) < 0.1);
  CHECK(w.objectOnTable());
}

namespace {

// The box at (15, 15) cm, the gantry's tool lowered from 5 cm above to the grasp pose: G's
// closing axis X_G = -y_W, the thumb's inner face on the box's -y facet, the pads at mid-height.
// Returns that pose's tool position.
Eigen::Vector3d descendToGrasp(physics::ArmWorld& w, const core::ObjectSpec& box) {
  const core::ObjectPose start{0.15, 0.15, 0};
  const Eigen::Vector3d grasp(start.x, start.y - 0.5 * box.dims.y, 0.5 * box.dims.z);
  const Eigen::Vector3d above = grasp + Eigen::Vector3d(0, 0, 0.05);
  w.reset(box, start, gantryQ(above), 1);
  w.runUntilIdle(1.0);
  REQUIRE(w.commandTrajectory(gantryPath(1, above, {grasp}, 0.1)).accepted());
  w.runUntilIdle(2.0);
  return grasp;
}

}  // namespace

TEST_CASE("a grasp closes the pads on the box, lifts it 3 cm and holds it, opening drops it", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  const core::ObjectSpec dice = c.object(core::ObjectClass::SSS);
  physics::ArmWorldSettings s = defaultSettings(c);
  s.gripper.pad_offset_y_m = 0;  // the pads centred on the tool origin
  physics::ArmWorld w(gantry(false), c.table, dice, s, 1, engine);
  const double h = 0.5 * dice.dims.z;
  const Eigen::Vector3d grasp = descendToGrasp(w, dice);
  physics::GripperCommand close;
  close.id = 1;
  close.mode = physics::GripperMode::Close;
  close.max_force_n = 5;
  REQUIRE(w.commandGripper(close).accepted());
  w.runUntilIdle(3.0);
  physics::GripperState g = w.gripperState();
  CHECK(g.status == physics::GripperStatus::Done);
  CHECK(g.holding);
  CHECK(g.width_m == Approx(dice.dims.y).margin(0.002));
  CHECK(w.contactSteps() > 0);  // the pads on the box: solved with the full iterations
  const double z0 = w.objectPose().translation().z();
  REQUIRE(w.commandTrajectory(gantryPath(2, grasp, {grasp + Eigen::Vector3d(0, 0, 0.03)}, 0.1)).accepted());
  w.runUntilIdle(2.0);
  w.advance(0.5);  // hold
  CHECK(w.objectPose().translation().z() - z0 == Approx(0.03).margin(0.003));
  CHECK(w.gripperState().holding);
  CHECK(kinematics::rotationLog(w.objectPose().linear()).norm() < 0.1);
  physics::GripperCommand open;
  open.id = 2;
  open.mode = physics::GripperMode::Open;
  REQUIRE(w.commandGripper(open).accepted());
  w.runUntilIdle(3.0);
  CHECK(w.gripperState().width_m == Approx(s.gripper.max_width_m).margin(0.002));
  CHECK(w.objectPose().translation().z() == Approx(h).margin(0.002));
}

TEST_CASE("a gripper command that never comes to rest ends after its travel time and settle_timeout_s", "[physics][arm]") {
  const physics::Engine engine = GENERATE(physics::Engine::Bullet, physics::Engine::Ode);
  INFO("engine " << physics::engineName(engine));
  const core::Config c = projectConfig();
  const core::ObjectSpec dice = c.object(core::ObjectClass::SSS);
  physics::ArmWorldSettings s = defaultSettings(c);
  s.gripper.pad_offset_y_m = 0;
  s.gripper.hold_s = 1e6;  // the pads on the box never count as holding: only the time bound ends the close
  physics::ArmWorld w(gantry(false), c.table, dice, s, 1, engine);
  descendToGrasp(w, dice);
  physics::GripperCommand close;
  close.id = 1;
  close.mode = physics::GripperMode::Close;
  REQUIRE(w.commandGripper(close).accepted());
  const double bound = (s.gripper.max_width_m - s.gripper.min_width_m) / s.gripper.speed_m_s + s.drive.settle_timeout_s;
  const double t0 = w.time_s();
  while (w.gripperState().status == physics::GripperStatus::Moving && w.time_s() - t0 < 10.0) w.step();
  const double took = w.time_s() - t0;
  w.runUntilIdle(2.0);  // the box settles
  const physics::GripperState g = w.gripperState();
  INFO("closed for " << took << " s, bound " << bound << " s: " << g.reason);
  CHECK(g.status == physics::GripperStatus::Done);
  CHECK(took == Approx(bound).margin(0.01));
  CHECK(g.width_m == Approx(dice.dims.y).margin(0.002));  // stopped on the box
  CHECK_THAT(g.reason, Catch::Contains("not reached in time"));
  CHECK_FALSE(w.busy());
}

TEST_CASE("in ODE a revolute joint whose limits leave the hinge angle's range [-pi, pi] is refused, Bullet takes it", "[physics][arm]") {
  const core::Config c = projectConfig();
  std::string urdf = kGantryUrdf;
  const std::string yaw = R"(lower="-3.1" upper="3.1")";
  REQUIRE(urdf.find(yaw) != std::string::npos);
  urdf.replace(urdf.find(yaw), yaw.size(), R"(lower="-3.5" upper="3.5")");
  const kinematics::Robot r = gantry(false, urdf, "gantry_wide_yaw.urdf");
  const core::ObjectSpec dice = c.object(core::ObjectClass::SSS);
  CHECK_THROWS_WITH(physics::ArmWorld(r, c.table, dice, defaultSettings(c), 1, physics::Engine::Ode),
                    Catch::Contains("joint yaw") && Catch::Contains("[-pi, pi]"));
  CHECK_NOTHROW(physics::ArmWorld(r, c.table, dice, defaultSettings(c), 1, physics::Engine::Bullet));
}
