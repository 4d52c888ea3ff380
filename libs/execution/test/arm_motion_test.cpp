// libs/execution: the arm's motions on the iCub (config/robot.yaml): approaches free of the table,
// the object and the arm itself; contact motions that follow the push and the lift.
#include "pushgrasp/execution/arm_motion.hpp"
#include "pushgrasp/execution/worlds.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/core/util.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

using namespace pushgrasp;

namespace {

struct ArmFixture {
  core::Config cfg = core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  kinematics::Robot robot = kinematics::loadRobot(cfg.robot_file, cfg.table);
  core::ObjectSpec object = cfg.object(core::ObjectClass::SSL);
  core::ObjectPose pose{0.15, 0.12, core::parseOrientation("90:0:0")};

  execution::Observation seen() const {
    const Eigen::Isometry3d X = core::objectInWorld(pose, object.dims);
    execution::Observation o;
    o.position_W = X.translation();
    o.q_WO = Eigen::Quaterniond(X.rotation());
    o.pose = pose;
    return o;
  }
  execution::ObjectObstacle obstacle() const {
    execution::ObjectObstacle ob;
    ob.X_WO = core::objectInWorld(pose, object.dims);
    ob.half_extents = 0.5 * Eigen::Vector3d(object.dims.x, object.dims.y, object.dims.z);
    return ob;
  }
  /// Collision-free pre-contact postures of pushes on the seen object: (part, g, q).
  struct Pre {
    int part, g;
    Eigen::VectorXd q;
    Eigen::Isometry3d X_WG;
  };
  std::vector<Pre> prePushes(execution::ArmMotionPlanner& planner, int want) const {
    std::vector<Pre> out;
    const std::vector<core::Part> parts = core::objectParts(object.dims);
    const execution::ObjectObstacle ob = obstacle();
    for (std::size_t p = 0; p < parts.size() && static_cast<int>(out.size()) < want; ++p) {
      if (parts[p].normal.z() > 0.5 || parts[p].normal.z() < -0.5) continue;  // pushes go over the table
      for (int g : core::admissibleGripperOrientations(core::ActionType::Push, parts[p].facet)) {
        const Eigen::Isometry3d X_WG = ob.X_WO * core::gripperInObject(parts[p], g);
        Eigen::Isometry3d X_pre = X_WG;
        X_pre.translation() -= planner.settings().standoff_m * (ob.X_WO.linear() * -parts[p].normal);
        Eigen::VectorXd q;
        if (planner.solve(X_pre, planner.home(), &ob, q)) {
          out.push_back({static_cast<int>(p), g, q, X_WG});
          break;
        }
      }
    }
    return out;
  }
  /// A grasp of part p with gripper orientation g, placed back where the object is.
  execution::GraspCommand grasp(const std::vector<core::Part>& parts, std::size_t p, int g) const {
    execution::GraspCommand cmd;
    cmd.part = static_cast<int>(p);
    cmd.X_WG = obstacle().X_WO * core::gripperInObject(parts[p], g);
    cmd.contact_W = cmd.X_WG.translation();
    cmd.place = pose;
    return cmd;
  }
};

/// The first path of a kind (end() when there is none).
std::vector<execution::JointPath>::const_iterator firstOf(const std::vector<execution::JointPath>& m,
                                                          execution::JointPath::Kind kind) {
  return std::find_if(m.begin(), m.end(), [kind](const execution::JointPath& j) { return j.kind == kind; });
}

}  // namespace

TEST_CASE("an approach is collision-free against the table, the object and the arm, checked finer", "[execution][arm]") {
  ArmFixture f;
  execution::ArmMotionPlanner planner(f.robot, {}, 3);
  execution::MotionSettings fine;
  fine.check_step_rad = 0.005;
  execution::ArmMotionPlanner checker(f.robot, fine, 3);
  const execution::ObjectObstacle ob = f.obstacle();
  const std::vector<ArmFixture::Pre> pre = f.prePushes(planner, 6);
  REQUIRE(pre.size() >= 2);
  REQUIRE(planner.collisionFree(planner.home(), &ob));
  std::set<std::string> methods;
  for (std::size_t i = 0; i < pre.size(); ++i) {
    for (const Eigen::VectorXd& from : {planner.home(), pre[(i + 1) % pre.size()].q}) {
      execution::TransitMethod m = execution::TransitMethod::None;
      const execution::JointPath path = planner.approach(from, pre[i].q, &ob, m);
      methods.insert(execution::transitMethodName(m));
      INFO("approach to part " << pre[i].part << " by " << execution::transitMethodName(m));
      REQUIRE(m != execution::TransitMethod::None);
      CHECK(path.feasible);
      CHECK((path.q.front() - from).norm() < 1e-12);
      CHECK((path.q.back() - pre[i].q).norm() < 1e-12);
      for (std::size_t k = 1; k < path.q.size(); ++k) {
        CHECK(path.time_s[k] > path.time_s[k - 1]);
        CHECK(checker.segmentFree(path.q[k - 1], path.q[k], &ob));
      }
    }
  }
  WARN("methods used: " << [&] { std::string s; for (const auto& m : methods) s += m + " "; return s; }());
  CHECK(methods.size() >= 2);
}

TEST_CASE("the straight line through the object is refused and an RRTConnect path goes around it", "[execution][arm]") {
  ArmFixture f;
  execution::MotionSettings s;
  s.lift_transfer_descend = false;
  execution::ArmMotionPlanner planner(f.robot, s, 5);
  const execution::ObjectObstacle ob = f.obstacle();
  const std::vector<ArmFixture::Pre> pre = f.prePushes(planner, 6);
  REQUIRE(pre.size() >= 2);
  // some pair of pre-contact postures whose straight joint line hits the object or the table
  bool found = false;
  for (std::size_t i = 0; i < pre.size() && !found; ++i)
    for (std::size_t j = 0; j < pre.size() && !found; ++j) {
      if (i == j || planner.segmentFree(pre[i].q, pre[j].q, &ob)) continue;
      found = true;
      execution::TransitMethod m = execution::TransitMethod::None;
      const execution::JointPath path = planner.approach(pre[i].q, pre[j].q, &ob, m);
      INFO(execution::transitMethodName(m));
      CHECK(m == execution::TransitMethod::Rrt);
      CHECK(path.feasible);
      for (std::size_t k = 1; k < path.q.size(); ++k) CHECK(planner.segmentFree(path.q[k - 1], path.q[k], &ob));
    }
  CHECK(found);
}

TEST_CASE("a push's motions: approach, contact along the push, retreat", "[execution][arm]") {
  ArmFixture f;
  execution::ArmMotionPlanner planner(f.robot, {}, 7);
  const std::vector<ArmFixture::Pre> pre = f.prePushes(planner, 1);
  REQUIRE(pre.size() == 1);
  const std::vector<core::Part> parts = core::objectParts(f.object.dims);
  execution::PushCommand cmd;
  cmd.part = pre[0].part;
  cmd.X_WG = pre[0].X_WG;
  cmd.contact_W = pre[0].X_WG.translation();
  cmd.direction_W = f.obstacle().X_WO.linear() * -parts[static_cast<std::size_t>(cmd.part)].normal;
  cmd.length_m = 0.03;
  const std::vector<execution::JointPath> m = planner.push(planner.home(), false, f.seen(), f.object, cmd);
  REQUIRE(m.size() == 3);
  CHECK(m[0].kind == execution::JointPath::Kind::Approach);
  CHECK(m[1].kind == execution::JointPath::Kind::Contact);
  CHECK(m[2].kind == execution::JointPath::Kind::Retreat);
  CHECK(m[0].feasible);
  CHECK(m[1].feasible);
  // the contact motion starts at the standoff and ends the push length past the contact point
  const Eigen::Vector3d start = planner.toolPose(m[1].q.front()).translation();
  const Eigen::Vector3d end = planner.toolPose(m[1].q.back()).translation();
  CHECK((start - (cmd.contact_W - 0.02 * cmd.direction_W)).norm() < 1e-3);
  CHECK((end - (cmd.contact_W + 0.03 * cmd.direction_W)).norm() < 1e-3);
  // segments join
  CHECK((m[1].q.front() - m[0].q.back()).norm() < 1e-12);
  CHECK((m[2].q.front() - m[1].q.back()).norm() < 1e-12);
  CHECK(planner.toolPose(m[2].q.back()).translation().z() > end.z() + 0.02);
}

TEST_CASE("a held box is carried only where the arm is free and the box stays above the table", "[execution][arm][carry]") {
  ArmFixture f;
  execution::ArmMotionPlanner planner(f.robot, {}, 11);
  const Eigen::VectorXd q = planner.home();
  REQUIRE(planner.collisionFree(q, nullptr));
  const double z_tool = planner.toolPose(q).translation().z();
  REQUIRE(z_tool > 0.02);
  const Eigen::Vector3d half(0.005, 0.005, 0.005);
  // a box at the tool origin is above the table; the same box hung below the table top is not
  CHECK(planner.carryFree(q, q, Eigen::Isometry3d::Identity(), half));
  Eigen::Isometry3d below = Eigen::Isometry3d::Identity();
  below.translation() = planner.toolPose(q).linear().transpose() * Eigen::Vector3d(0, 0, -z_tool);
  CHECK_FALSE(planner.carryFree(q, q, below, half));

  // grasps of the lying box placed around the table: a carry is the straight tool line or, where
  // that leaves the arm's reach, a joint line to the lifted place pose with the held box above the
  // table (checked again four times finer)
  execution::MotionSettings fine;
  fine.check_step_rad = 0.005;
  execution::ArmMotionPlanner checker(f.robot, fine, 11);
  const std::vector<core::Part> parts = core::objectParts(f.object.dims);
  const execution::ObjectObstacle ob = f.obstacle();
  int carries = 0, joint_carries = 0;
  const int family = core::canonicalOf(f.pose.ori);
  for (std::size_t p = 0; p < parts.size() && joint_carries < 2; ++p) {
    if (parts[p].normal.z() > 0.5 || parts[p].normal.z() < -0.5) continue;
    const int g = core::admissibleGripperOrientations(core::ActionType::Grasp, parts[p].facet)[0];
    for (int k = 0; k < 12 * 4 && joint_carries < 2; ++k) {
      // the four corners of the table, the yaw turned by 0, 30, 60 ... 330 degrees
      const Eigen::Vector2d xy((k & 1) ? 0.25 : 0.05, (k & 2) ? 0.25 : 0.05);
      execution::GraspCommand cmd;
      cmd.part = static_cast<int>(p);
      cmd.X_WG = ob.X_WO * core::gripperInObject(parts[p], g);
      cmd.contact_W = cmd.X_WG.translation();
      cmd.place = {xy.x(), xy.y(), family + (core::yawStep(f.pose.ori) + k / 4) % 12};
      const std::vector<execution::JointPath> m = planner.graspAndPlace(q, false, f.seen(), f.object, cmd);
      const auto carry = std::find_if(m.begin(), m.end(), [](const execution::JointPath& j) {
        return j.kind == execution::JointPath::Kind::Carry;
      });
      REQUIRE(carry != m.end());
      if (!carry->feasible || !(carry - 1)->feasible || !(carry - 2)->feasible) continue;
      ++carries;
      CHECK((carry->q.front() - (carry - 1)->q.back()).norm() < 1e-12);
      const Eigen::Isometry3d X_place =
          core::objectInWorld(cmd.place, f.object.dims) * ob.X_WO.inverse() * cmd.X_WG;
      CHECK((planner.toolPose(carry->q.back()).translation() - X_place.translation() -
             Eigen::Vector3d(0, 0, planner.settings().lift_m)).norm() < 2e-3);
      if (carry->q.size() != 2) continue;  // the straight tool line, every 5 mm
      ++joint_carries;
      const Eigen::Vector3d x_W = cmd.X_WG.linear().col(0);
      Eigen::Isometry3d held = ob.X_WO;
      held.translation() += planner.settings().grasp_clearance_m * x_W;
      const Eigen::Isometry3d X_GO = planner.toolPose((carry - 2)->q.back()).inverse() * held;
      CHECK(checker.carryFree(carry->q.front(), carry->q.back(), X_GO, ob.half_extents));
    }
  }
  WARN(carries << " carries, " << joint_carries << " of them joint lines");
  CHECK(carries > 0);
  CHECK(joint_carries > 0);
}

TEST_CASE("a grasp's approach is free with the pads as each of its paths has them", "[execution][arm][grasp]") {
  // the box standing on its end (table IV case 1): travelling with the pads open may find no
  // path; the hand then travels closed to a pose behind the box, opens, and moves in
  ArmFixture f;
  f.pose = {0.20, 0.10, core::parseOrientation("180:0:60")};
  execution::MotionSettings s;
  s.push_closed = true;
  execution::ArmMotionPlanner planner(f.robot, s, 13);
  execution::MotionSettings fine = s;
  fine.check_step_rad = 0.005;
  execution::ArmMotionPlanner checker(f.robot, fine, 13);
  const std::vector<core::Part> parts = core::objectParts(f.object.dims);
  const execution::ObjectObstacle ob = f.obstacle();
  int feasible = 0, closed_travels = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (parts[p].normal.z() > 0.5 || parts[p].normal.z() < -0.5) continue;
    for (int g : core::admissibleGripperOrientations(core::ActionType::Grasp, parts[p].facet)) {
      const std::vector<execution::JointPath> m =
          planner.graspAndPlace(planner.home(), false, f.seen(), f.object, f.grasp(parts, p, g));
      const auto contact = firstOf(m, execution::JointPath::Kind::Contact);
      REQUIRE(contact != m.end());
      bool ok = true;
      for (auto it = m.begin(); it != contact; ++it) ok = ok && it->feasible;
      if (!ok) continue;
      ++feasible;
      if (contact - m.begin() >= 2 && (contact - 2)->gripper_closed && !(contact - 1)->gripper_closed) ++closed_travels;
      for (auto it = m.begin(); it != contact; ++it) {
        checker.padsClosed(it->gripper_closed);
        CHECK((it == m.begin() ? planner.home() : (it - 1)->q.back()).isApprox(it->q.front(), 1e-12));
        for (std::size_t k = 1; k < it->q.size(); ++k) CHECK(checker.segmentFree(it->q[k - 1], it->q[k], &ob));
      }
    }
  }
  WARN(feasible << " feasible grasp approaches, " << closed_travels << " with the pads closed on the way");
  CHECK(feasible > 0);
  CHECK(closed_travels > 0);  // travelling open, none of this box's grasps had a free approach
}

TEST_CASE("a posture inside the object's margin or pressed into it escapes along the joint line, never (back) into the object", "[execution][arm][escape]") {
  ArmFixture f;
  execution::MotionSettings s;
  s.escape_cartesian = false;  // the joint line to the rest posture only (the way out of a posture pressed into limits)
  execution::ArmMotionPlanner planner(f.robot, s, 11);
  execution::MotionSettings fine;
  fine.check_step_rad = 0.005;
  fine.object_margin_m = 0;  // the object's own box
  execution::ArmMotionPlanner checker(f.robot, fine, 11);
  const std::vector<ArmFixture::Pre> pre = f.prePushes(planner, 4);
  REQUIRE(!pre.empty());
  const std::vector<core::Part> parts = core::objectParts(f.object.dims);
  int escaped = 0;
  for (const bool pressed : {false, true})
  for (const ArmFixture::Pre& p : pre) {
    // the object moved towards the hand in 0.5 mm steps until the pre-contact posture is inside
    // its 5 mm margin (not yet in the box itself), or (pressed) in the box itself
    const Eigen::Vector3d dir = f.obstacle().X_WO.linear() * -parts[static_cast<std::size_t>(p.part)].normal;
    execution::ObjectObstacle ob = f.obstacle();
    double shift = 0;
    while ((pressed ? checker : planner).collisionFree(p.q, &ob) && shift < 0.05) {
      shift += 0.0005;
      ob.X_WO.translation() = f.obstacle().X_WO.translation() - shift * dir;
    }
    INFO("part " << p.part << ", object moved " << shift << " m" << (pressed ? ", pressed into it" : ""));
    REQUIRE(!planner.collisionFree(p.q, &ob));
    REQUIRE(checker.collisionFree(p.q, &ob) != pressed);
    execution::Observation seen = f.seen();
    seen.position_W = ob.X_WO.translation();
    execution::PushCommand cmd;
    cmd.part = p.part;
    cmd.X_WG = p.X_WG;
    cmd.X_WG.translation() -= shift * dir;
    cmd.contact_W = cmd.X_WG.translation();
    cmd.direction_W = dir;
    cmd.length_m = 0.03;
    const std::vector<execution::JointPath> m = planner.push(p.q, planner.settings().push_closed, seen, f.object, cmd);  // the pads as a push has them
    if (m.size() == 3) {  // no free way out: the approach is infeasible, with its reason
      CHECK(!m[0].feasible);
      CHECK(!m[0].why.empty());
      continue;
    }
    REQUIRE(m.size() == 4);  // the escape, then the push's approach, contact and retreat
    const execution::JointPath& out = m[0];
    CHECK(out.kind == execution::JointPath::Kind::Approach);
    CHECK(out.feasible);
    CHECK((out.q.front() - p.q).norm() < 1e-12);
    // free of the table and the arm at 0.005 rad; of the object's own box once it left it (from a
    // pressed posture the tool moves away from the box's centre until then); clear of its margin at the end
    REQUIRE(out.q.size() == 2);
    const Eigen::VectorXd a = out.q[0], b = out.q[1];
    bool left = !pressed;
    double d_last = 0;
    for (int k = 0; k <= 400; ++k) {
      const Eigen::VectorXd q = a + (b - a) * (k / 400.0);
      CHECK(checker.collisionFree(q, nullptr));
      const bool in = !checker.collisionFree(q, &ob);
      const double d = (checker.toolPose(q).translation() - ob.X_WO.translation()).norm();
      if (!left && in) CHECK(d >= d_last - 1e-4);
      if (!in) left = true;
      if (left) CHECK(!in);
      d_last = d;
    }
    CHECK(planner.collisionFree(out.q.back(), &ob));
    CHECK((m[1].q.front() - out.q.back()).norm() < 1e-12);
    ++escaped;
  }
  WARN(escaped << " of " << 2 * pre.size() << " postures escaped");
  CHECK(escaped >= 2);
}

TEST_CASE("pads left open around the object (a grasp's release) are not closed on it: the next push rises with them open first", "[execution][arm][escape]") {
  // the arm world's own motion planner (the pads replace the fingers, pushes with them closed)
  ArmFixture f;
  execution::WorldSetup ws =
      execution::makeWorld(execution::WorldKind::Arm, f.cfg, physics::loadLearnerConfig(f.cfg.learner_file), {});
  execution::ArmMotionPlanner& planner = *ws.motions;
  planner.reset(13);
  REQUIRE(planner.settings().push_closed);
  const std::vector<core::Part> parts = core::objectParts(f.object.dims);
  const execution::ObjectObstacle ob = f.obstacle();
  // a posture with the open pads around a part: where a grasp's contact motion ends before closing
  Eigen::VectorXd q_in;
  for (std::size_t p = 0; p < parts.size() && q_in.size() == 0; ++p) {
    if (parts[p].normal.z() > 0.5 || parts[p].normal.z() < -0.5) continue;
    for (int g : core::admissibleGripperOrientations(core::ActionType::Grasp, parts[p].facet)) {
      const std::vector<execution::JointPath> m =
          planner.graspAndPlace(planner.home(), false, f.seen(), f.object, f.grasp(parts, p, g));
      const auto contact = firstOf(m, execution::JointPath::Kind::Contact);
      if (contact == m.end() || !contact->feasible || contact->gripper_closed) continue;
      planner.padsClosed(false);
      if (!planner.collisionFree(contact->q.back(), nullptr)) continue;
      q_in = contact->q.back();
      // the release opens, takes the thumb off the facet (1 cm along +X_G, solved every 5 mm),
      // then backs off and up
      const execution::JointPath& release = m.back();
      REQUIRE(release.kind == execution::JointPath::Kind::Release);
      CHECK_FALSE(release.gripper_closed);
      REQUIRE(release.q.size() >= 3);
      const Eigen::Isometry3d X_0 = planner.toolPose(release.q[0]);
      const Eigen::Vector3d first = planner.toolPose(release.q[1]).translation() - X_0.translation();
      CHECK(first.norm() > 0.002);
      CHECK(first.dot(X_0.linear().col(0)) > 0.8 * first.norm());  // first off the facet, along +X_G (IK within its tolerance)
      CHECK(planner.toolPose(release.q.back()).translation().z() > X_0.translation().z() + 0.02);
      break;
    }
  }
  REQUIRE(q_in.size() > 0);
  // there the open pads straddle the box: closing them would take it
  CHECK_FALSE(planner.padsSwitchFree(q_in, &ob, false, true));

  const std::vector<ArmFixture::Pre> pre = f.prePushes(planner, 1);
  REQUIRE(pre.size() == 1);
  execution::PushCommand cmd;
  cmd.part = pre[0].part;
  cmd.X_WG = pre[0].X_WG;
  cmd.contact_W = pre[0].X_WG.translation();
  cmd.direction_W = ob.X_WO.linear() * -parts[static_cast<std::size_t>(cmd.part)].normal;
  cmd.length_m = 0.03;
  // with the Cartesian ways out (up with the pads open) and without them (the joint line, or an
  // approach that travels open and closes them at the pre-contact pose)
  int escaped = 0;
  for (const bool cartesian_ways : {true, false}) {
    execution::MotionSettings s = planner.settings();
    s.escape_cartesian = cartesian_ways;
    execution::ArmMotionPlanner p(planner.robot(), s, 13);
    const std::vector<execution::JointPath> m = p.push(q_in, false, f.seen(), f.object, cmd);
    INFO((cartesian_ways ? "with" : "without") << " the Cartesian ways out");
    REQUIRE(m.size() >= 3);
    CHECK(m[0].kind == execution::JointPath::Kind::Approach);
    if (!m[0].feasible) {  // no way out with the pads open: refused with its reason, nothing moves
      CHECK(!m[0].why.empty());
      continue;
    }
    CHECK_FALSE(m[0].gripper_closed);  // the pads stay open at the start
    CHECK((m[0].q.front() - q_in).norm() < 1e-12);
    // the world closes the pads where the first closed path starts: there they sweep free of the object
    const auto closed = std::find_if(m.begin(), m.end(), [](const execution::JointPath& j) { return j.gripper_closed; });
    REQUIRE(closed != m.end());
    REQUIRE(closed != m.begin());
    CHECK((closed->q.front() - (closed - 1)->q.back()).norm() < 1e-12);
    bool all = true;
    for (auto it = m.begin(); it != closed; ++it) all = all && it->feasible;
    REQUIRE(all);
    CHECK(p.padsSwitchFree(closed->q.front(), &ob, false, true));
    // an approach that travels open is free of the object with them open
    if (m.size() == 3) {
      p.padsClosed(false);
      for (std::size_t k = 1; k < m[0].q.size(); ++k) CHECK(p.segmentFree(m[0].q[k - 1], m[0].q[k], &ob));
    }
    if (cartesian_ways) CHECK(m.size() == 4);  // up with them open, then the push
    ++escaped;
  }
  CHECK(escaped >= 1);
}
