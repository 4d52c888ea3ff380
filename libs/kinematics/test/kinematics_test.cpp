// Unit tests of libs/kinematics: FK against an analytic arm, the Jacobian against finite
// differences on the iCub chain, IK round trips, early rejects, collision and paths, errors.
#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/kinematics/chain.hpp"
#include "pushgrasp/kinematics/collision.hpp"
#include "pushgrasp/kinematics/ik.hpp"
#include "pushgrasp/kinematics/path.hpp"
#include "pushgrasp/kinematics/robot.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

using namespace pushgrasp;
using namespace pushgrasp::kinematics;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = PUSHGRASP_SOURCE_DIR;

std::string testArmUrdf() { return core::readFile(kSource / "tests/data/test_arm.urdf"); }

std::string icubUrdf() {
  return core::readFile(resolveUrdf("icub-models:iCubLisboa01", kSource / "config"));
}

ChainModel icubChain(bool lock_torso = false) {
  std::map<std::string, double> locked;
  if (lock_torso) locked = {{"torso_pitch", 0.0}, {"torso_roll", 0.0}, {"torso_yaw", 0.0}};
  return parseChain(icubUrdf(), "root_link", "r_hand_dh_frame", locked, "iCub");
}

Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d rotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

}  // namespace

TEST_CASE("test arm: chain structure, fixed joints folded, limits read", "[kinematics]") {
  const ChainModel m = parseChain(testArmUrdf(), "base", "tool");
  REQUIRE(m.dof() == 5);
  CHECK(m.jointNames() == std::vector<std::string>{"lift", "yaw", "shoulder", "elbow", "wrist"});
  CHECK(m.joints[0].type == JointType::Prismatic);
  CHECK(m.joints[0].upper == Approx(0.2));
  CHECK(m.joints[3].lower == Approx(-2.5));
  CHECK(m.links.size() == 8);
  CHECK(m.linkIndex("fore_end") >= 0);
  CHECK(m.linkIndex("nope") == -1);
}

TEST_CASE("test arm: FK equals the analytic FK", "[kinematics]") {
  const ChainModel m = parseChain(testArmUrdf(), "base", "tool");
  ChainData d(m);
  std::mt19937_64 rng(7);
  for (int n = 0; n < 200; ++n) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    forwardKinematics(m, d, q);
    const double dd = q[0], a = q[1], b = q[2], c = q[3], e = q[4];
    const double r = 0.25 * std::cos(b) + 0.25 * std::cos(b + c);
    const double h = 0.4 + dd - 0.25 * std::sin(b) - 0.25 * std::sin(b + c);
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), h);
    const Eigen::Matrix3d R = rotZ(a) * rotY(b + c) * rotX(e);
    CHECK((d.X_B_G.translation() - p).norm() < 1e-12);
    CHECK((d.X_B_G.linear() - R).norm() < 1e-12);
    // a link frame in the middle: fore_end = elbow frame + 0.2 m along its x
    const Eigen::Isometry3d X = linkPose(m, d, m.linkIndex("fore_end"));
    const Eigen::Vector3d elbow(0.25 * std::cos(b) * std::cos(a), 0.25 * std::cos(b) * std::sin(a),
                                0.4 + dd - 0.25 * std::sin(b));
    CHECK((X.translation() - (elbow + rotZ(a) * rotY(b + c) * Eigen::Vector3d(0.2, 0, 0))).norm() < 1e-12);
  }
}

TEST_CASE("FK about coordinate axes (the two-column path) equals the product of joint transforms", "[kinematics]") {
  // a chain of joints about +-x, +-y, +-z (exact and within 1e-12, as URDF rpy conversions leave
  // them), a generic axis and a prismatic joint, each behind a turned and shifted origin
  const std::vector<Eigen::Vector3d> axes = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {-1, 0, 0},
                                             {0, 1, 6.12323e-17}, {0, 0, -1}, Eigen::Vector3d(1, 2, 3).normalized()};
  ChainModel m;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (std::size_t i = 0; i <= axes.size(); ++i) {
    Joint j;
    j.name = "j";
    j.name += std::to_string(i);
    j.type = i < axes.size() ? JointType::Revolute : JointType::Prismatic;
    j.axis = i < axes.size() ? axes[i] : Eigen::Vector3d(0, 0, 1);
    j.lower = -3, j.upper = 3;
    j.X_prev_joint.linear() = axisRotation(Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized(), u(rng));
    j.X_prev_joint.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1;
    m.joints.push_back(j);
  }
  ChainData d(m);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i) q[i] = u(rng) * 2;
    forwardKinematics(m, d, q);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int i = 0; i < m.dof(); ++i) {
      const Joint& j = m.joints[static_cast<std::size_t>(i)];
      Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
      if (j.type == JointType::Revolute) M.linear() = axisRotation(j.axis, q[i]);
      else M.translation() = j.axis * q[i];
      X = X * j.X_prev_joint * M;
      CHECK((d.X_B_J[static_cast<std::size_t>(i)].matrix() - X.matrix()).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("iCub chain: torso + right arm in the URDF's order, torso lock", "[kinematics]") {
  const ChainModel m = icubChain();
  CHECK(m.jointNames() == std::vector<std::string>{"torso_pitch", "torso_roll", "torso_yaw",
                                                   "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw",
                                                   "r_elbow", "r_wrist_prosup", "r_wrist_pitch", "r_wrist_yaw"});
  const ChainModel arm = icubChain(true);
  CHECK(arm.dof() == 7);
  ChainData d(m), da(arm);
  const Eigen::VectorXd q = m.midLimits();
  Eigen::VectorXd q10 = q;
  q10.head(3).setZero();
  forwardKinematics(m, d, q10);
  forwardKinematics(arm, da, q.tail(7));
  CHECK((d.X_B_G.matrix() - da.X_B_G.matrix()).norm() < 1e-12);
  // root_link: x backward, y to the right, z up: the right shoulder is at +y, above the root
  const Eigen::Isometry3d X_shoulder = linkPose(m, d, m.linkIndex("r_shoulder_1"));
  CHECK(X_shoulder.translation().y() > 0.08);
  CHECK(X_shoulder.translation().z() > 0.1);
}

TEST_CASE("iCub chain: geometric Jacobian equals finite differences", "[kinematics]") {
  const ChainModel m = icubChain();
  ChainData d(m), dp(m);
  std::mt19937_64 rng(11);
  const double h = 1e-6;
  for (int n = 0; n < 50; ++n) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    forwardKinematics(m, d, q);
    computeJacobian(m, d);
    for (int i = 0; i < m.dof(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      forwardKinematics(m, dp, qp);
      const Eigen::Isometry3d Xp = dp.X_B_G;
      forwardKinematics(m, dp, qm);
      const Eigen::Isometry3d Xm = dp.X_B_G;
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::Vector3d w = rotationLog(Xp.linear() * Xm.linear().transpose()) / (2 * h);
      CHECK((d.J.col(i).head<3>() - v).norm() < 1e-7);
      CHECK((d.J.col(i).tail<3>() - w).norm() < 1e-7);
    }
  }
}

TEST_CASE("rotationLog inverts axisRotation, also near pi", "[kinematics]") {
  std::mt19937_64 rng(3);
  for (int n = 0; n < 100; ++n) {
    Eigen::Vector3d a(uniform01(rng) - 0.5, uniform01(rng) - 0.5, uniform01(rng) - 0.5);
    a.normalize();
    const double angle = n < 10 ? M_PI - 1e-7 * n : uniform01(rng) * M_PI;
    const Eigen::Vector3d w = rotationLog(axisRotation(a, angle));
    CHECK((axisRotation(w.normalized(), w.norm()) - axisRotation(a, angle)).norm() < 1e-6);
  }
}

TEST_CASE("iCub IK round-trips FK on random configurations", "[kinematics]") {
  const ChainModel m = icubChain();
  ChainData d(m);
  std::mt19937_64 rng(5);
  IkOptions opt;
  opt.restarts = 30;
  const Eigen::VectorXd seed = m.midLimits();
  int solved = 0;
  const int samples = 300;
  for (int n = 0; n < samples; ++n) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    forwardKinematics(m, d, q);
    const Eigen::Isometry3d target = d.X_B_G;
    const IkResult r = solveIk(m, d, target, std::span<const Eigen::VectorXd>(&seed, 1), opt, rng);
    if (r.status != IkStatus::Solved) continue;
    ++solved;
    // the status is backed by an independent FK check
    forwardKinematics(m, d, r.q);
    CHECK((d.X_B_G.translation() - target.translation()).norm() < 1e-5);
    CHECK(rotationLog(d.X_B_G.linear().transpose() * target.linear()).norm() < 1e-5);
    CHECK((r.q.array() >= m.lowerLimits().array()).all());
    CHECK((r.q.array() <= m.upperLimits().array()).all());
  }
  CHECK(solved >= samples - 1);
}

TEST_CASE("IK with NLopt alone also round-trips (checked by FK)", "[kinematics]") {
  const ChainModel m = icubChain(true);
  ChainData d(m);
  std::mt19937_64 rng(9);
  IkOptions opt;
  opt.method = IkMethod::Nlopt;
  opt.restarts = 30;
  opt.nlopt_max_evaluations = 400;
  const Eigen::VectorXd seed = m.midLimits();
  int solved = 0;
  for (int n = 0; n < 40; ++n) {
    forwardKinematics(m, d, randomConfiguration(m, rng));
    const Eigen::Isometry3d target = d.X_B_G;
    const IkResult r = solveIk(m, d, target, std::span<const Eigen::VectorXd>(&seed, 1), opt, rng);
    if (r.status == IkStatus::Solved) {
      ++solved;
      const PoseError pe = poseError(m, d, r.q, target, Eigen::Vector3d::UnitY(), 0);
      CHECK(pe.position_m < 1e-5);
      CHECK(pe.orientation_rad < 1e-5);
    }
  }
  CHECK(solved >= 36);
}

TEST_CASE("IK with a free rotation about the tool axis stays within the tolerance", "[kinematics]") {
  const ChainModel m = icubChain();
  ChainData d(m);
  std::mt19937_64 rng(21);
  IkOptions opt;
  opt.restarts = 20;
  opt.free_axis_G = Eigen::Vector3d(0, -1, 0);
  opt.free_angle_rad = 30 * M_PI / 180;
  const Eigen::VectorXd seed = m.midLimits();
  for (int n = 0; n < 50; ++n) {
    forwardKinematics(m, d, randomConfiguration(m, rng));
    // ask for the reached pose turned by 20 deg about the free axis: solvable within +-30 deg
    Eigen::Isometry3d target = d.X_B_G;
    target.linear() = target.linear() * axisRotation(opt.free_axis_G.normalized(), 20 * M_PI / 180);
    const IkResult r = solveIk(m, d, target, std::span<const Eigen::VectorXd>(&seed, 1), opt, rng);
    REQUIRE(r.status == IkStatus::Solved);
    CHECK(std::abs(r.free_angle_rad) <= opt.free_angle_rad + 1e-12);
    const PoseError pe = poseError(m, d, r.q, target, opt.free_axis_G, opt.free_angle_rad);
    CHECK(pe.position_m < 1e-5);
    CHECK(pe.orientation_rad < 1e-5);
    // the push axis itself is matched exactly
    forwardKinematics(m, d, r.q);
    CHECK((d.X_B_G.linear() * opt.free_axis_G - target.linear() * opt.free_axis_G).norm() < 2e-5);
  }
}

TEST_CASE("a pose far outside the workspace is unreachable, quickly", "[kinematics]") {
  const ChainModel m = icubChain();
  ChainData d(m);
  std::mt19937_64 rng(1);
  IkOptions opt;
  opt.restarts = 1000;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(-2.0, 1.5, 0.3);
  const Eigen::VectorXd seed = m.midLimits();
  const auto t0 = std::chrono::steady_clock::now();
  const IkResult r = solveIk(m, d, target, std::span<const Eigen::VectorXd>(&seed, 1), opt, rng);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.status == IkStatus::Unreachable);
  CHECK(r.attempts == 0);
  CHECK(us < 1000.0);
  CHECK(statusName(r.status) == "unreachable");
}

TEST_CASE("segment-box distance", "[kinematics][collision]") {
  Box b{Eigen::Vector3d(0, 0, -0.03), Eigen::Vector3d(0.3, 0.3, 0)};
  CHECK(segmentBoxDistance({0.1, 0.1, 0.05}, {0.2, 0.2, 0.05}, b) == Approx(0.05));
  CHECK(segmentBoxDistance({0.1, 0.1, 0.05}, {0.1, 0.1, -0.01}, b) == 0.0);
  CHECK(segmentBoxDistance({-0.1, 0.1, 0.0}, {-0.1, 0.1, -0.02}, b) == Approx(0.1));
  CHECK(segmentBoxDistance({-0.1, -0.1, 0.1}, {0.5, 0.5, 0.1}, b) == Approx(0.1).margin(1e-6));
}

namespace {
// the iCub of config/robot.yaml, loaded once, and the reach builder's IK options for it
const Robot& icub() {
  static const Robot robot = loadRobot(kSource / "config/robot.yaml", core::TableConfig{});
  return robot;
}
IkOptions reachIk(const Robot& robot, int restarts) {
  IkOptions opt = robot.ik;
  opt.free_axis_G = robot.reach.free_axis_G;
  opt.free_angle_rad = robot.reach.free_angle_rad;
  opt.restarts = restarts;
  return opt;
}
}  // namespace

TEST_CASE("iCub robot config: tool frame is G1 on the palm, a pose below the table collides", "[kinematics][collision]") {
  const core::TableConfig table;
  const Robot robot = loadRobot(kSource / "config/robot.yaml", table);
  CHECK(robot.name == "iCubLisboa01");
  CHECK(robot.chain.dof() == 10);
  // R_TG = [-y_T, -z_T, x_T]: the tip (-Y_G) is the palm normal +z_T, the thumb +X_G is -y_T
  const Eigen::Matrix3d R_TG = robot.chain.X_tip_tool.linear();
  CHECK((R_TG * -Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  CHECK((R_TG * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitY()).norm() < 1e-12);

  ChainData d(robot.chain);
  std::mt19937_64 rng(4);
  IkOptions opt = robot.ik;
  opt.restarts = 50;
  // palm down (tip -Y_G along -z_W), fingers Z_G forward (+x_W), thumb X_G to the left (+y_W)
  Eigen::Matrix3d R_WG;
  R_WG.col(0) = Eigen::Vector3d::UnitY();
  R_WG.col(1) = Eigen::Vector3d::UnitZ();
  R_WG.col(2) = Eigen::Vector3d::UnitX();
  const Eigen::Isometry3d X_BW = robot.X_W_B.inverse();
  auto solveAt = [&](double z) {
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = R_WG;
    X_WG.translation() = Eigen::Vector3d(0.06, 0.15, z);
    const IkResult r = solveIk(robot.chain, d, X_BW * X_WG, robot.home_seeds, opt, rng);
    REQUIRE(r.status == IkStatus::Solved);
    forwardKinematics(robot.chain, d, r.q);
    return firstCollision(robot.chain, d, robot.collision);
  };
  CHECK(solveAt(0.04) == -1);  // hovering 4 cm above the table: free
  const int hit = solveAt(-0.04);  // palm 4 cm below the table top: the hand is in the table
  CHECK(hit >= 0);
}

TEST_CASE("cartesian path: a free straight line is smooth, a line into the table collides", "[kinematics][path]") {
  const core::TableConfig table;
  const Robot robot = loadRobot(kSource / "config/robot.yaml", table);
  ChainData d(robot.chain);
  std::mt19937_64 rng(8);
  IkOptions opt = robot.ik;
  opt.restarts = 50;
  Eigen::Matrix3d R_WG;  // palm down: tip -Y_G points down, fingers forward, thumb left
  R_WG.col(0) = Eigen::Vector3d::UnitY();
  R_WG.col(1) = Eigen::Vector3d::UnitZ();
  R_WG.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = R_WG;
  X_WG.translation() = Eigen::Vector3d(0.06, 0.15, 0.015);
  const Eigen::Isometry3d X_BW = robot.X_W_B.inverse();
  const IkResult r = solveIk(robot.chain, d, X_BW * X_WG, robot.home_seeds, opt, rng);
  REQUIRE(r.status == IkStatus::Solved);
  const Eigen::Vector3d up_B = X_BW.linear() * Eigen::Vector3d::UnitZ();
  CHECK(checkCartesianPath(robot.chain, robot.collision, d, r.q, up_B, robot.path, robot.ik, rng) == PathStatus::Ok);
  // the same straight path found backwards from its far end; 3 cm down, that far end is in the table
  CHECK(checkCartesianPathFromEnd(robot.chain, robot.collision, d, r.q, up_B, robot.path, robot.ik, rng) == PathStatus::Ok);
  CHECK(checkCartesianPathFromEnd(robot.chain, robot.collision, d, r.q, -up_B, robot.path, robot.ik, rng) ==
        PathStatus::Collision);
  // pushing 3 cm along the tip (down) drives the palm 1.5 cm into the table
  CHECK(checkCartesianPath(robot.chain, robot.collision, d, r.q, -up_B, robot.path, robot.ik, rng) == PathStatus::Collision);
}

TEST_CASE("iCub: the reach bound includes the tool offset (fingertip pads off the tip link)", "[kinematics]") {
  const core::TableConfig table;
  const Robot robot = loadRobot(kSource / "config/robot.yaml", table);
  REQUIRE(robot.chain.X_tip_tool.translation().norm() > 0.01);
  ChainData d(robot.chain);
  std::mt19937_64 rng(21);
  double farthest = 0;
  for (int i = 0; i < 2000; ++i) {
    forwardKinematics(robot.chain, d, randomConfiguration(robot.chain, rng));
    farthest = std::max(farthest, (d.X_B_G.translation() - robot.chain.reach_anchor_B).norm());
  }
  CHECK(farthest <= robot.chain.reach_bound_m);
}

TEST_CASE("iCub: a push at the lowest level (z = 1.5 cm) with the fingertip pads, fingers down", "[kinematics][path]") {
  // section V-B: a box lying on the table is pushed at z = 1.5 cm. The tool point is on the
  // fingertip pads, so with the fingers pointing down the tips stay above the table, the wrist and
  // forearm above them, and the 3 cm push along the palm normal is collision-free and smooth.
  const Robot& robot = icub();
  ChainData d(robot.chain);
  std::mt19937_64 rng(11);
  IkOptions opt = reachIk(robot, 0);
  Eigen::Matrix3d R_WG;  // tip -Y_G along -y_W (to the robot's right), fingers Z_G down, thumb X_G -x_W
  R_WG.col(0) = -Eigen::Vector3d::UnitX();
  R_WG.col(1) = Eigen::Vector3d::UnitY();
  R_WG.col(2) = -Eigen::Vector3d::UnitZ();
  const Eigen::Isometry3d X_BW = robot.X_W_B.inverse();
  const Eigen::Vector3d tip_B = X_BW.linear() * -Eigen::Vector3d::UnitY();
  PathOptions push = robot.path;
  push.length_m = robot.reach.push_length_m;
  int pushable = 0;
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(0.105, 0.135), Eigen::Vector2d(0.105, 0.195),
                                   Eigen::Vector2d(0.165, 0.135), Eigen::Vector2d(0.165, 0.195)}) {
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = R_WG;
    X_WG.translation() = Eigen::Vector3d(xy.x(), xy.y(), 0.015);
    bool ok = false;
    for (int attempt = 0; attempt < 30 && !ok; ++attempt) {
      const Eigen::VectorXd seed = attempt == 0 ? robot.home_seeds.front() : randomConfiguration(robot.chain, rng);
      const IkResult r = solveIk(robot.chain, d, X_BW * X_WG, std::span<const Eigen::VectorXd>(&seed, 1), opt, rng);
      if (r.status != IkStatus::Solved) continue;
      forwardKinematics(robot.chain, d, r.q);
      if (firstCollision(robot.chain, d, robot.collision) >= 0) continue;
      // honest contact: no shape's surface lower than the contact tolerance below the table top
      // (a mesh: its lowest vertex; an extra capsule: its segment's lowest end minus the radius)
      for (const LinkShape& s : robot.collision.shapes) {
        const Eigen::Isometry3d X_WS = robot.X_W_B * linkPose(robot.chain, d, s.link_index) * s.X_L_S;
        double bottom = 1e9;
        for (const auto& v : s.vertices_S) bottom = std::min(bottom, (X_WS * v).z());
        if (s.kind == ShapeKind::Capsule)
          bottom = std::min((X_WS * Eigen::Vector3d(0, 0, -0.5 * s.size.y())).z(),
                            (X_WS * Eigen::Vector3d(0, 0, 0.5 * s.size.y())).z()) - s.size.x();
        // only what is over the table top counts (the forearm may hang below it in front of the table)
        const Eigen::Vector3d o = X_WS.translation();
        if (o.x() < 0 || o.y() < 0 || o.x() > 0.3 || o.y() > 0.3) continue;
        CHECK(bottom >= -robot.collision.contact_tolerance_m - 1e-9);
      }
      ok = checkCartesianPath(robot.chain, robot.collision, d, r.q, tip_B, push, robot.ik, rng) == PathStatus::Ok;
    }
    pushable += ok;
  }
  CHECK(pushable >= 3);
  CHECK(robot.collision.contact_tolerance_m <= 0.005);  // a few mm of pad compliance, not a capsule radius
}

TEST_CASE("robot.yaml: the repair and path settings are read and bad values refused", "[kinematics][errors]") {
  const std::string text = core::readFile(kSource / "config/robot.yaml");
  const Robot& robot = icub();
  CHECK(robot.reach.repair_rounds == 6);
  CHECK(robot.reach.center_rounds == 3);
  CHECK(robot.reach.pass_restarts == 2);
  CHECK(robot.reach.reverse_paths);
  CHECK(robot.reach.orientation_pass);
  CHECK(robot.path.nlopt_max_evaluations == 40);
  const std::string urdf = core::readFile(robot.urdf_file);
  // one setting replaced: the section must be refused with a message naming the key
  auto withSetting = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    t.replace(at, from.size(), to);
    const core::ConfigReader top = core::ConfigReader::parse(t, "robot.yaml");
    return makeRobot(top.child("robot"), urdf, robot.urdf_file.string(), core::TableConfig{});
  };
  CHECK(withSetting("repair_rounds: 6", "repair_rounds: 0").reach.repair_rounds == 0);
  for (const auto& [from, to, key] : std::vector<std::array<std::string, 3>>{
           {"repair_rounds: 6", "repair_rounds: -1", "repair_rounds"},
           {"center_rounds: 3", "center_rounds: 1001", "center_rounds"},
           {"pass_restarts: 2", "pass_restarts: two", "pass_restarts"},
           {"reverse_paths: true", "reverse_paths: 3", "reverse_paths"},
           {"orientation_pass: true", "orientation_pass: maybe", "orientation_pass"},
           {"nlopt_max_evaluations: 40 ", "nlopt_max_evaluations: -5 ", "nlopt_max_evaluations"}}) {
    INFO(to);
    try {
      withSetting(from, to);
      FAIL("accepted " << to);
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find(key) != std::string::npos);
    }
  }
}

TEST_CASE("URDF errors name the problem", "[kinematics][errors]") {
  CHECK_THROWS_AS(parseChain("<robot name='x'><link", "a", "b", {}, "bad.urdf"), std::invalid_argument);
  try {
    parseChain("this is not xml", "a", "b", {}, "bad.urdf");
    FAIL("no throw");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("bad.urdf") != std::string::npos);
  }
  const std::string arm = testArmUrdf();
  try {
    parseChain(arm, "base", "r_hand_dh_frame", {}, "arm.urdf");
    FAIL("no throw");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("r_hand_dh_frame") != std::string::npos);
  }
  CHECK_THROWS_AS(parseChain(arm, "tool", "base", {}, "arm.urdf"), std::invalid_argument);  // tip above base
  CHECK_THROWS_AS(parseChain(arm, "base", "tool", {{"torso_pitch", 0.0}}, "arm.urdf"), std::invalid_argument);
  CHECK_THROWS_AS(resolveUrdf("icub-models:noSuchRobot", kSource / "config"), std::invalid_argument);
  CHECK_THROWS_AS(resolveUrdf("no/such/file.urdf", kSource / "config"), std::invalid_argument);
}

TEST_CASE("iCub: collision repair lifts the arm off the table and keeps the tool pose", "[kinematics][collision][repair]") {
  // IK solutions of low, reachable tool poses whose forearm or upper arm lies on the table (the
  // postures the reach builder used to throw away) are repaired in the null space of the tool pose
  const Robot& robot = icub();
  ChainData d(robot.chain);
  std::mt19937_64 rng(11);
  IkOptions opt = reachIk(robot, 0);
  const Eigen::Isometry3d X_BW = robot.X_W_B.inverse();
  int arm_collisions = 0, repaired = 0;
  // the reach map's targets: table II orientations at cell centres of the two lowest levels
  for (int k = 0; k < 1500 && arm_collisions < 40; ++k) {
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    X_WG.linear() = core::orientationRotation(static_cast<int>(rng() % core::kNumOrientations));
    X_WG.translation() = Eigen::Vector3d(0.015 + 0.03 * static_cast<double>(rng() % 10),
                                         0.015 + 0.03 * static_cast<double>(rng() % 10),
                                         0.015 + 0.03 * static_cast<double>(rng() % 2));
    const Eigen::Isometry3d X_BG = X_BW * X_WG;
    const std::vector<Eigen::VectorXd> seeds{randomConfiguration(robot.chain, rng)};
    const IkResult r = solveIk(robot.chain, d, X_BG, seeds, opt, rng);
    if (r.status != IkStatus::Solved) continue;
    forwardKinematics(robot.chain, d, r.q);
    const int hit = firstCollision(robot.chain, d, robot.collision);
    if (hit < 0 || robot.collision.capsules[static_cast<std::size_t>(hit)].gripper) continue;
    ++arm_collisions;
    const IkResult fixed = repairCollision(robot.chain, d, robot.collision, X_BG, r, opt);
    if (fixed.status != IkStatus::Solved) continue;
    ++repaired;
    // verified independently: same tool pose (up to the free rotation), within limits, collision-free
    const PoseError pe = poseError(robot.chain, d, fixed.q, X_BG, opt.free_axis_G, opt.free_angle_rad);
    CHECK(pe.position_m < opt.position_tolerance_m);
    CHECK(pe.orientation_rad < opt.orientation_tolerance_rad);
    CHECK((fixed.q.array() >= robot.chain.lowerLimits().array()).all());
    CHECK((fixed.q.array() <= robot.chain.upperLimits().array()).all());
    forwardKinematics(robot.chain, d, fixed.q);
    CHECK(firstCollision(robot.chain, d, robot.collision) == -1);
    CHECK((fixed.q - r.q).norm() > 1e-3);  // the posture really moved
  }
  INFO("arm-on-table IK solutions " << arm_collisions << ", repaired " << repaired);
  REQUIRE(arm_collisions >= 10);
  CHECK(repaired >= arm_collisions / 8);
}

TEST_CASE("iCub: posture centering keeps the tool pose and moves away from the joint limits", "[kinematics][repair]") {
  const Robot& robot = icub();
  ChainData d(robot.chain);
  std::mt19937_64 rng(12);
  IkOptions opt = reachIk(robot, robot.ik.restarts);
  const Eigen::VectorXd mid = robot.chain.midLimits();
  const Eigen::VectorXd range = robot.chain.upperLimits() - robot.chain.lowerLimits();
  int centred = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q0 = randomConfiguration(robot.chain, rng);
    forwardKinematics(robot.chain, d, q0);
    const Eigen::Isometry3d X_BG = d.X_B_G;
    IkResult start;
    start.status = IkStatus::Solved;
    start.q = q0;
    const IkResult c = centerPosture(robot.chain, d, X_BG, start, opt, 3);
    if (c.status != IkStatus::Solved) continue;
    const PoseError pe = poseError(robot.chain, d, c.q, X_BG, opt.free_axis_G, opt.free_angle_rad);
    CHECK(pe.position_m < opt.position_tolerance_m);
    CHECK(pe.orientation_rad < opt.orientation_tolerance_rad);
    const double before = (q0 - mid).cwiseQuotient(range).squaredNorm();
    const double after = (c.q - mid).cwiseQuotient(range).squaredNorm();
    CHECK(after < before);
    ++centred;
  }
  CHECK(centred >= 15);
}
