// Bullet backend of the arm world (arm_world.hpp): the chain as a btMultiBody.
//
// Choices (and why):
// - One multibody link per moving joint of the kinematic chain; the URDF links rigidly attached to
//   it (fixed joints folded, as kinematics::ChainModel folds them) are lumped: masses added,
//   inertias combined about the common centre of mass and diagonalised (Bullet wants principal
//   axes), so each link's body frame C sits at its centre of mass along its principal axes. URDF
//   links with no mass (iCub: torso_1, torso_2, r_wrist_1) get min_link_mass_kg / min_link_inertia:
//   Featherstone's algorithm needs a positive mass on every link. Branches off the chain (other
//   arm, head, legs) are not simulated; the base link is fixed.
// - Joints are driven by btMultiBodyJointMotor, an implicit velocity constraint: target velocity
//   = kp (q_des - q) / dt + qdot_des (+ kd (qdot_des - qdot)), clamped to the velocity limit, with
//   the impulse per step bounded by the URDF effort x dt. Stable at any gain, unlike an explicit
//   PD torque on links of a few grams. Joint limits are end stops (endStops()), not
//   btMultiBodyJointLimitConstraint.
// - Collision shapes: the robot's collision shapes (kinematics::CollisionModel::shapesOf: the URDF's
//   boxes, cylinders, spheres and meshes, and config's extra capsules) as children of one
//   btCompoundShape per link: btBoxShape, btCylinderShapeZ, btSphereShape, btCapsuleShapeZ (exact:
//   a capsule's margin is its radius) and a mesh's convex hull (btConvexHullShape, margin at most
//   1 mm), the same solids as the executor's exact collision checks.
//   Boxes (table, object, pads) with margin bullet_margin_m (Bullet's default 4 cm is larger than
//   the objects). No self-collision (the executor plans self-collision-free paths).
// - The gripper: the thumb pad a fixed link and the finger pad a prismatic link on the last arm
//   link, both in the tool frame G; the finger's joint coordinate is the width between the pads.
// - A fresh dynamics world at every reset (as the learning scene does): Bullet keeps contact
//   caches and solver state that would make a run depend on the one before.
// - Friction combines as a product: the table has table_friction (1), the object its objects.yaml
//   coefficient, arm links arm_friction, pads pad_friction.

#include "pushgrasp/physics/arm_world.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/trials.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::physics {
namespace {

btVector3 bt(const Eigen::Vector3d& v) { return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())}; }
Eigen::Vector3d eig(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }
btMatrix3x3 bt(const Eigen::Matrix3d& R) {
  return btMatrix3x3(btScalar(R(0, 0)), btScalar(R(0, 1)), btScalar(R(0, 2)), btScalar(R(1, 0)), btScalar(R(1, 1)),
                     btScalar(R(1, 2)), btScalar(R(2, 0)), btScalar(R(2, 1)), btScalar(R(2, 2)));
}
btTransform bt(const Eigen::Isometry3d& X) { return btTransform(bt(Eigen::Matrix3d(X.linear())), bt(Eigen::Vector3d(X.translation()))); }
btQuaternion btq(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}
Eigen::Isometry3d eig(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = T.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = double(m[i][j]);
  X.translation() = eig(T.getOrigin());
  return X;
}

constexpr int kGroupTable = 1, kGroupObject = 2, kGroupArm = 4;

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot read the URDF");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// inertial data of one multibody link, in its joint frame J
struct Inertial {
  double mass = 0;
  Eigen::Vector3d com_J = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_J = Eigen::Matrix3d::Zero();  // about com, axes of J
};

// a body frame C at the centre of mass along principal axes: X_JC and the principal moments
struct BodyFrame {
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal = Eigen::Vector3d::Ones();
  double mass = 1;
};

BodyFrame principalFrame(const Inertial& in, const ArmDriveSettings& d) {
  BodyFrame f;
  if (in.mass < d.min_link_mass_kg) {
    f.mass = d.min_link_mass_kg;
    f.X_JC.translation() = in.mass > 0 ? in.com_J : Eigen::Vector3d::Zero();
    f.principal = Eigen::Vector3d::Constant(d.min_link_inertia);
    return f;
  }
  f.mass = in.mass;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (in.I_J + in.I_J.transpose()));
  Eigen::Matrix3d R = es.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  f.X_JC.linear() = R;
  f.X_JC.translation() = in.com_J;
  f.principal = es.eigenvalues().cwiseMax(d.min_link_inertia);
  return f;
}

Eigen::Vector3d boxInertia(double m, const Eigen::Vector3d& half) {
  const Eigen::Vector3d s = 2 * half;
  return {m / 12 * (s.y() * s.y() + s.z() * s.z()), m / 12 * (s.x() * s.x() + s.z() * s.z()),
          m / 12 * (s.x() * s.x() + s.y() * s.y())};
}

double gauss(std::mt19937_64& rng) {
  const double u1 = std::max(uniform01(rng), 1e-300);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace

std::vector<bool> builtShapes(const kinematics::Robot& robot, const GripperSpec& gripper) {
  const kinematics::ChainModel& chain = robot.chain;
  const std::vector<kinematics::LinkShape>& shapes = robot.collision.shapes;
  std::vector<bool> built(shapes.size(), true);
  if (!gripper.pads_replace_fingers) return built;
  // X_GJ: the last joint's frame seen from the tool frame
  const Eigen::Isometry3d X_GJ = (chain.X_last_tip * chain.X_tip_tool).inverse();
  const double half_depth = 0.5 * gripper.pad_depth_m;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const kinematics::LinkShape& sh = shapes[i];
    if (!sh.gripper || sh.link_index < 0 || sh.link_index >= static_cast<int>(chain.links.size())) continue;
    const kinematics::LinkFrame& lf = chain.links[static_cast<std::size_t>(sh.link_index)];
    if (lf.joint != chain.dof() - 1) continue;
    const Eigen::Isometry3d X_GS = X_GJ * lf.X_joint_link * sh.X_L_S;
    const double zmax = kinematics::shapeSupport(sh, X_GS, Eigen::Vector3d::UnitZ()).z();
    const double zmin = kinematics::shapeSupport(sh, X_GS, -Eigen::Vector3d::UnitZ()).z();
    if (zmin <= half_depth && zmax >= -half_depth) built[i] = false;
  }
  return built;
}

struct ArmWorld::Impl {
  // model (fixed at construction)
  kinematics::Robot robot;
  core::TableConfig table;
  core::ObjectSpec object;
  ArmWorldSettings settings;
  std::uint64_t seed = 1;
  int n = 0;                                  // moving joints
  Eigen::VectorXd lower, upper, vlimit, elimit;
  std::vector<std::string> joint_names;
  std::vector<BodyFrame> frames;              // per moving joint
  std::vector<std::string> link_names;        // per multibody link (n arm links, thumb, finger), then base
  std::vector<std::vector<int>> shapes_of;    // robot.collision.shapes per multibody link (-1 base -> index n + 2)
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_Clast_G = Eigen::Isometry3d::Identity();  // tool frame in the last link's body frame
  double dt = 0.002;

  // bullet state (rebuilt at every reset)
  struct World {
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btMultiBodyConstraintSolver solver;
    std::unique_ptr<btMultiBodyDynamicsWorld> world;
    std::vector<std::unique_ptr<btCollisionShape>> shapes;
    std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
    std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
    std::vector<btMultiBodyJointMotor*> motors;  // n arm + finger
    std::unique_ptr<btMultiBody> mb;
    std::unique_ptr<btDefaultMotionState> object_motion, table_motion;
    std::unique_ptr<btRigidBody> object_body, table_body;
    World() = default;
    ~World() {
      if (!world) return;
      for (auto& c : constraints) world->removeMultiBodyConstraint(c.get());
      if (mb) world->removeMultiBody(mb.get());
      for (auto& c : colliders) world->removeCollisionObject(c.get());
      if (object_body && object_body->isInWorld()) world->removeRigidBody(object_body.get());
      if (table_body) world->removeRigidBody(table_body.get());
    }
  };
  std::unique_ptr<World> w;

  // run state
  double time = 0;
  std::int64_t steps = 0;
  kinematics::ChainData fk;
  // arm command
  bool tracking = false;
  std::int64_t tracked_id = 0;        // the command being tracked (a refused one does not replace it)
  ArmState state;                     // status fields of the last command
  Eigen::VectorXd q_start;            // measured at acceptance
  std::vector<double> times;
  std::vector<Eigen::VectorXd> points;
  double accepted_at = 0;
  double quiet_since = 0;  // the arm and the gripper have been still since this time
  Eigen::VectorXd q_hold;             // target when not tracking
  double err_sum = 0;
  std::int64_t err_count = 0;
  std::uint64_t cmd_object_mask = 0, cmd_table_mask = 0;
  // gripper
  GripperState grip;
  double grip_force_limit = 0;
  double grip_slow_s = 0;
  double grip_deadline = 0;  // a gripper command ends by then (travel at speed_m_s + settle_timeout_s)
  bool gripping = false;
  // object / contacts
  bool fallen = false;
  std::uint64_t object_mask = 0, table_mask = 0;
  bool thumb_on = false, finger_on = false;
  // end stops (endStops): steps that put a joint back on a limit, the largest excess seen
  std::int64_t end_stops = 0;
  double max_limit_excess = 0;
  // camera
  std::int64_t frame = 0;
  ObjectObservation seen;

  Impl(const kinematics::Robot& r, const core::TableConfig& t, const core::ObjectSpec& o, const ArmWorldSettings& s,
       std::uint64_t sd)
      : robot(r), table(t), object(o), settings(s), seed(sd), fk(r.chain) {}

  int thumbLink() const { return n; }
  int fingerLink() const { return n + 1; }
  int baseSlot() const { return n + 2; }

  // -------------------------------------------------------------------------------------------
  void buildModel() {
    const kinematics::ChainModel& chain = robot.chain;
    n = chain.dof();
    if (n < 1 || n > 60) throw std::invalid_argument("arm world: the chain has " + std::to_string(n) + " moving joints (1..60)");
    dt = settings.engine.timestep_s;
    X_W_B = robot.X_W_B;
    lower = chain.lowerLimits();
    upper = chain.upperLimits();
    joint_names = chain.jointNames();
    vlimit = Eigen::VectorXd::Constant(n, settings.drive.max_speed_rad_s);
    elimit = Eigen::VectorXd::Zero(n);
    // the URDF again: inertias, effort and velocity limits
    const std::string text = readText(robot.urdf_file);
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
    if (!model) throw std::invalid_argument(robot.urdf_file.string() + ": the URDF does not parse");
    for (int j = 0; j < n; ++j) {
      const urdf::JointConstSharedPtr uj = model->getJoint(joint_names[static_cast<std::size_t>(j)]);
      if (!uj || !uj->limits)
        throw std::invalid_argument(robot.urdf_file.string() + ": joint " + joint_names[static_cast<std::size_t>(j)] +
                                    " has no <limit> (effort and velocity are needed)");
      if (uj->limits->velocity > 0) vlimit[j] = std::min(vlimit[j], uj->limits->velocity);
      elimit[j] = uj->limits->effort * settings.drive.effort_scale;
      if (!(elimit[j] > 0))
        throw std::invalid_argument(robot.urdf_file.string() + ": joint " + joint_names[static_cast<std::size_t>(j)] +
                                    " has effort limit " + std::to_string(uj->limits->effort) + " (must be > 0)");
    }
    std::vector<Inertial> in(static_cast<std::size_t>(n));
    for (const kinematics::LinkFrame& lf : chain.links) {
      if (lf.joint < 0) continue;
      const urdf::LinkConstSharedPtr ul = model->getLink(lf.name);
      if (!ul || !ul->inertial || !(ul->inertial->mass > 0)) continue;
      const urdf::Inertial& ui = *ul->inertial;
      Eigen::Isometry3d X_LI = Eigen::Isometry3d::Identity();
      double qx, qy, qz, qw;
      ui.origin.rotation.getQuaternion(qx, qy, qz, qw);
      X_LI.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
      X_LI.translation() = Eigen::Vector3d(ui.origin.position.x, ui.origin.position.y, ui.origin.position.z);
      const Eigen::Isometry3d X_JI = lf.X_joint_link * X_LI;
      Eigen::Matrix3d I;
      I << ui.ixx, ui.ixy, ui.ixz, ui.ixy, ui.iyy, ui.iyz, ui.ixz, ui.iyz, ui.izz;
      // add to the body: parallel axis theorem about the combined centre of mass
      Inertial& b = in[static_cast<std::size_t>(lf.joint)];
      const double m = ui.mass;
      const Eigen::Vector3d c = X_JI.translation();
      const Eigen::Matrix3d I_J = X_JI.linear() * I * X_JI.linear().transpose();
      const double M = b.mass + m;
      const Eigen::Vector3d com = (b.mass * b.com_J + m * c) / M;
      auto shift = [](double mass, const Eigen::Vector3d& r) {
        return Eigen::Matrix3d(mass * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
      };
      b.I_J = b.I_J + shift(b.mass, b.com_J - com) + I_J + shift(m, c - com);
      b.com_J = com;
      b.mass = M;
    }
    frames.clear();
    for (const Inertial& i : in) frames.push_back(principalFrame(i, settings.drive));
    // names: the URDF child link of each joint (the first chain link attached to it)
    link_names.assign(static_cast<std::size_t>(n + 3), "");
    for (const kinematics::LinkFrame& lf : chain.links) {
      const std::size_t slot = static_cast<std::size_t>(lf.joint < 0 ? baseSlot() : lf.joint);
      if (link_names[slot].empty()) link_names[slot] = lf.name;
    }
    link_names[static_cast<std::size_t>(thumbLink())] = kThumbPadLink;
    link_names[static_cast<std::size_t>(fingerLink())] = kFingerPadLink;
    shapes_of.assign(static_cast<std::size_t>(n + 3), {});
    const std::vector<bool> built = builtShapes(robot, settings.gripper);
    for (int li = 0; li < static_cast<int>(chain.links.size()); ++li) {
      const int j = chain.links[static_cast<std::size_t>(li)].joint;
      for (const kinematics::LinkShape* sh : robot.collision.shapesOf(li)) {
        const std::size_t si = static_cast<std::size_t>(sh - robot.collision.shapes.data());
        if (built[si]) shapes_of[static_cast<std::size_t>(j < 0 ? baseSlot() : j)].push_back(static_cast<int>(si));
      }
    }
    // tool frame in the last link's body frame: X_C_J * X_J_T * X_T_G
    X_Clast_G = frames.back().X_JC.inverse() * chain.X_last_tip * chain.X_tip_tool;
    const GripperSpec& g = settings.gripper;
    if (g.min_width_m >= g.max_width_m) throw std::invalid_argument("arm world: gripper min_width_m must be below max_width_m");
  }

  // a compound of the shapes attached to multibody slot `slot` (kinematics::CollisionModel::shapesOf
  // of its links, as the executor's collision checks see them), in body frame C (X_JC of the link)
  btCollisionShape* linkShape(World& wd, int slot, const Eigen::Isometry3d& X_CJ) {
    if (shapes_of[static_cast<std::size_t>(slot)].empty()) return nullptr;
    auto compound = std::make_unique<btCompoundShape>();
    const btScalar margin = btScalar(settings.engine.bullet_margin_m);
    for (int si : shapes_of[static_cast<std::size_t>(slot)]) {
      const kinematics::LinkShape& sh = robot.collision.shapes[static_cast<std::size_t>(si)];
      const kinematics::LinkFrame& lf = robot.chain.links[static_cast<std::size_t>(sh.link_index)];
      const Eigen::Isometry3d X_CS = X_CJ * lf.X_joint_link * sh.X_L_S;
      std::unique_ptr<btCollisionShape> child;
      switch (sh.kind) {
        case kinematics::ShapeKind::Box: {
          const Eigen::Vector3d half = 0.5 * sh.size;
          auto box = std::make_unique<btBoxShape>(bt(half));
          box->setMargin(std::min(margin, btScalar(0.5 * half.minCoeff())));
          child = std::move(box);
          break;
        }
        case kinematics::ShapeKind::Cylinder: {
          auto cyl = std::make_unique<btCylinderShapeZ>(btVector3(btScalar(sh.size.x()), btScalar(sh.size.x()), btScalar(0.5 * sh.size.y())));
          cyl->setMargin(std::min(margin, btScalar(0.5 * std::min(sh.size.x(), 0.5 * sh.size.y()))));
          child = std::move(cyl);
          break;
        }
        case kinematics::ShapeKind::Sphere:
          child = std::make_unique<btSphereShape>(btScalar(sh.size.x()));  // margin = radius: exact
          break;
        case kinematics::ShapeKind::Capsule:
          child = std::make_unique<btCapsuleShapeZ>(btScalar(sh.size.x()), btScalar(sh.size.y()));  // exact
          break;
        case kinematics::ShapeKind::Mesh: {
          // the mesh's convex hull, as the exact check (GJK on its vertices) sees it; a hull's
          // margin grows it outwards, so it is kept small
          auto hull = std::make_unique<btConvexHullShape>();
          for (const Eigen::Vector3d& v : sh.vertices_S) hull->addPoint(bt(v), false);
          hull->recalcLocalAabb();
          hull->optimizeConvexHull();
          hull->setMargin(std::min(margin, btScalar(0.001)));
          child = std::move(hull);
          break;
        }
      }
      compound->addChildShape(bt(X_CS), child.get());
      wd.shapes.push_back(std::move(child));
    }
    btCollisionShape* s = compound.get();
    wd.shapes.push_back(std::move(compound));
    return s;
  }

  btBoxShape* boxShape(World& wd, const Eigen::Vector3d& half) {
    auto box = std::make_unique<btBoxShape>(bt(half));
    box->setMargin(btScalar(std::min(settings.engine.bullet_margin_m, 0.5 * half.minCoeff())));
    btBoxShape* s = box.get();
    wd.shapes.push_back(std::move(box));
    return s;
  }

  // every link gets a collider, even one without shapes (then a point that collides with
  // nothing): Bullet's solver finds a joint motor through its link's collider (its island), and
  // skips motors of links without one
  void addCollider(World& wd, int link, btCollisionShape* shape, double friction) {
    const bool ghost = shape == nullptr;
    if (ghost) {
      auto point = std::make_unique<btSphereShape>(btScalar(1e-4));
      shape = point.get();
      wd.shapes.push_back(std::move(point));
    }
    auto col = std::make_unique<btMultiBodyLinkCollider>(wd.mb.get(), link);
    col->setCollisionShape(shape);
    col->setFriction(btScalar(friction));
    col->setRestitution(0);
    col->setUserIndex(link < 0 ? baseSlot() : link);
    col->setActivationState(DISABLE_DEACTIVATION);
    wd.world->addCollisionObject(col.get(), kGroupArm, ghost ? 0 : kGroupTable | kGroupObject);
    if (link < 0)
      wd.mb->setBaseCollider(col.get());
    else
      wd.mb->getLink(link).m_collider = col.get();
    wd.colliders.push_back(std::move(col));
  }

  void buildWorld(const core::ObjectPose& pose, const Eigen::VectorXd& q) {
    w.reset();
    w = std::make_unique<World>();
    World& wd = *w;
    wd.world = std::make_unique<btMultiBodyDynamicsWorld>(&wd.dispatcher, &wd.broadphase, &wd.solver, &wd.config);
    wd.world->setGravity(btVector3(0, 0, btScalar(-settings.engine.gravity_m_s2)));
    btContactSolverInfo& info = wd.world->getSolverInfo();
    info.m_numIterations = settings.engine.bullet_solver_iterations;
    info.m_erp = btScalar(settings.engine.bullet_erp);
    info.m_splitImpulse = settings.engine.bullet_split_impulse;
    info.m_restitution = 0;

    // the table top: the configured table, top at z = 0
    const Eigen::Vector3d table_half(0.5 * table.size_x_m, 0.5 * table.size_y_m, 0.5 * table.thickness_m);
    btBoxShape* table_shape = boxShape(wd, table_half);
    wd.table_motion = std::make_unique<btDefaultMotionState>(
        btTransform(btQuaternion::getIdentity(), btVector3(btScalar(table_half.x()), btScalar(table_half.y()), btScalar(-table_half.z()))));
    wd.table_body = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0, wd.table_motion.get(), table_shape));
    wd.table_body->setFriction(btScalar(settings.table_friction));
    wd.table_body->setRestitution(0);
    wd.world->addRigidBody(wd.table_body.get(), kGroupTable, kGroupObject | kGroupArm);

    // the object, at rest on the table
    const Eigen::Vector3d half = 0.5 * object.dims.vec();
    btBoxShape* object_shape = boxShape(wd, half);
    Eigen::Isometry3d X_WO = core::objectInWorld(pose, object.dims);
    X_WO.translation().z() += 1e-4;
    wd.object_motion = std::make_unique<btDefaultMotionState>(bt(X_WO));
    btVector3 inertia(0, 0, 0);
    object_shape->calculateLocalInertia(btScalar(object.mass_kg), inertia);
    wd.object_body = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(btScalar(object.mass_kg), wd.object_motion.get(), object_shape, inertia));
    wd.object_body->setFriction(btScalar(object.friction));
    wd.object_body->setRestitution(0);
    wd.object_body->setActivationState(DISABLE_DEACTIVATION);
    wd.world->addRigidBody(wd.object_body.get(), kGroupObject, kGroupTable | kGroupArm);

    // the arm: base fixed at X_W_B, one link per moving joint, then thumb and finger pads
    const kinematics::ChainModel& chain = robot.chain;
    wd.mb = std::make_unique<btMultiBody>(n + 2, btScalar(1), btVector3(1, 1, 1), true, false);
    wd.mb->setBaseWorldTransform(bt(X_W_B));
    for (int j = 0; j < n; ++j) {
      const kinematics::Joint& jt = chain.joints[static_cast<std::size_t>(j)];
      const BodyFrame& f = frames[static_cast<std::size_t>(j)];
      const Eigen::Isometry3d X_Pc_J =
          (j == 0 ? Eigen::Isometry3d::Identity() : frames[static_cast<std::size_t>(j - 1)].X_JC.inverse()) * jt.X_prev_joint;
      const Eigen::Matrix3d R_C_J = f.X_JC.linear().transpose();
      const Eigen::Matrix3d R_C_Pc = R_C_J * X_Pc_J.linear().transpose();
      const btVector3 axis = bt(Eigen::Vector3d(R_C_J * jt.axis));
      const btVector3 pivot = bt(Eigen::Vector3d(X_Pc_J.translation()));
      const btVector3 to_com = bt(Eigen::Vector3d(R_C_J * f.X_JC.translation()));
      if (jt.type == kinematics::JointType::Revolute)
        wd.mb->setupRevolute(j, btScalar(f.mass), bt(f.principal), j - 1, btq(R_C_Pc), axis, pivot, to_com, true);
      else
        wd.mb->setupPrismatic(j, btScalar(f.mass), bt(f.principal), j - 1, btq(R_C_Pc), axis, pivot, to_com, true);
    }
    const GripperSpec& g = settings.gripper;
    const Eigen::Vector3d pad_half(0.5 * g.pad_thickness_m, 0.5 * g.pad_length_m, 0.5 * g.pad_depth_m);
    const Eigen::Vector3d pad_inertia = boxInertia(g.pad_mass_kg, pad_half);
    const btQuaternion R_G_C = btq(X_Clast_G.linear().transpose());
    const btVector3 pivot_G = bt(Eigen::Vector3d(X_Clast_G.translation()));
    // thumb: inner face on x_G = 0, the pad on +x
    wd.mb->setupFixed(thumbLink(), btScalar(g.pad_mass_kg), bt(pad_inertia), n - 1, R_G_C, pivot_G,
                      btVector3(btScalar(pad_half.x()), btScalar(g.pad_offset_y_m), 0), true);
    // finger: slides along -x_G, joint coordinate = width between the inner faces
    wd.mb->setupPrismatic(fingerLink(), btScalar(g.pad_mass_kg), bt(pad_inertia), n - 1, R_G_C, btVector3(-1, 0, 0),
                          pivot_G, btVector3(btScalar(-pad_half.x()), btScalar(g.pad_offset_y_m), 0), true);
    wd.mb->finalizeMultiDof();
    wd.mb->setHasSelfCollision(false);
    wd.mb->setUseGyroTerm(true);
    wd.mb->setLinearDamping(0);
    wd.mb->setAngularDamping(0);
    wd.mb->setCanSleep(false);
    wd.mb->setMaxCoordinateVelocity(btScalar(100));
    for (int j = 0; j < n; ++j) wd.mb->setJointPos(j, btScalar(q[j]));
    wd.mb->setJointPos(fingerLink(), btScalar(g.max_width_m));
    wd.world->addMultiBody(wd.mb.get(), kGroupArm, kGroupTable | kGroupObject);

    // colliders: the collision shapes per link, the base's if any, the pads
    for (int j = 0; j < n; ++j)
      addCollider(wd, j, linkShape(wd, j, frames[static_cast<std::size_t>(j)].X_JC.inverse()), settings.arm_friction);
    if (btCollisionShape* s = linkShape(wd, baseSlot(), Eigen::Isometry3d::Identity()))
      addCollider(wd, -1, s, settings.arm_friction);
    addCollider(wd, thumbLink(), boxShape(wd, pad_half), g.pad_friction);
    addCollider(wd, fingerLink(), boxShape(wd, pad_half), g.pad_friction);

    // drives (the limits are end stops, endStops())
    for (int j = 0; j < n + 2; ++j) {
      if (j == thumbLink()) continue;
      const bool finger = j == fingerLink();
      const double effort = finger ? g.max_force_n : elimit[j];
      auto motor = std::make_unique<btMultiBodyJointMotor>(wd.mb.get(), j, btScalar(0), btScalar(effort * dt));
      motor->setRhsClamp(btScalar(finger ? g.speed_m_s : vlimit[j]));
      motor->finalizeMultiDof();  // allocates the applied-impulse rows read before the first step
      wd.motors.push_back(motor.get());
      wd.world->addMultiBodyConstraint(motor.get());
      wd.constraints.push_back(std::move(motor));
    }
    updateTransforms();
  }

  void updateTransforms() {
    btAlignedObjectArray<btQuaternion> rot;
    btAlignedObjectArray<btVector3> org;
    w->mb->forwardKinematics(rot, org);
    w->mb->updateCollisionObjectWorldTransforms(rot, org);
  }

  // -------------------------------------------------------------------------------------------
  Eigen::VectorXd measuredQ() const {
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j) q[j] = double(w->mb->getJointPos(j));
    return q;
  }
  Eigen::VectorXd measuredQdot() const {
    Eigen::VectorXd v(n);
    for (int j = 0; j < n; ++j) v[j] = double(w->mb->getJointVel(j));
    return v;
  }

  // commanded position and velocity at time tau since acceptance
  void desired(double tau, Eigen::VectorXd& q, Eigen::VectorXd& v) const {
    if (!tracking && times.empty()) {
      q = q_hold;
      v = Eigen::VectorXd::Zero(n);
      return;
    }
    double t0 = 0;
    const Eigen::VectorXd* a = &q_start;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double t1 = times[k];
      const Eigen::VectorXd& b = points[k];
      if (tau < t1) {
        const double span = t1 - t0;
        const double s = span > 0 ? (tau - t0) / span : 1.0;
        q = *a + s * (b - *a);
        v = span > 0 ? Eigen::VectorXd((b - *a) / span) : Eigen::VectorXd::Zero(n);
        return;
      }
      t0 = t1;
      a = &b;
    }
    q = points.back();
    v = Eigen::VectorXd::Zero(n);
  }

  Eigen::Isometry3d toolPose(const Eigen::VectorXd& q) {
    kinematics::forwardKinematics(robot.chain, fk, q);
    return X_W_B * fk.X_B_G;
  }

  CommandResult check(const ArmCommand& c) const {
    auto refuse = [](ArmRefusal r, std::string why) { return CommandResult{r, std::move(why)}; };
    const ArmDriveSettings& d = settings.drive;
    if (c.time_s.empty() || c.positions.empty()) return refuse(ArmRefusal::Empty, "the trajectory has no waypoints");
    if (static_cast<int>(c.time_s.size()) > d.max_points)
      return refuse(ArmRefusal::TooLarge, std::to_string(c.time_s.size()) + " waypoints (at most " + std::to_string(d.max_points) + ")");
    if (!c.robot.empty() && c.robot != robot.name)
      return refuse(ArmRefusal::WrongRobot, "the command is for robot '" + c.robot + "', this is '" + robot.name + "'");
    if (!c.joint_names.empty() && c.joint_names != joint_names) {
      std::string want;
      for (const std::string& s : joint_names) want += (want.empty() ? "" : ",") + s;
      return refuse(ArmRefusal::JointNames, "joint names differ from the chain's " + want);
    }
    if (c.positions.size() != c.time_s.size())
      return refuse(ArmRefusal::JointNames, std::to_string(c.positions.size()) + " waypoints for " + std::to_string(c.time_s.size()) + " times");
    for (std::size_t k = 0; k < c.positions.size(); ++k)
      if (c.positions[k].size() != n)
        return refuse(ArmRefusal::JointNames, "waypoint " + std::to_string(k) + " has " + std::to_string(c.positions[k].size()) +
                                                  " joints, the chain " + std::to_string(n));
    for (std::size_t k = 0; k < c.positions.size(); ++k) {
      if (!std::isfinite(c.time_s[k])) return refuse(ArmRefusal::NotFinite, "time " + std::to_string(k) + " is not finite");
      for (int j = 0; j < n; ++j)
        if (!std::isfinite(c.positions[k][j]))
          return refuse(ArmRefusal::NotFinite, "waypoint " + std::to_string(k) + ", joint " + joint_names[static_cast<std::size_t>(j)] + " is not finite");
    }
    double prev = -1;
    for (std::size_t k = 0; k < c.time_s.size(); ++k) {
      if (c.time_s[k] < 0) return refuse(ArmRefusal::Times, "time " + std::to_string(k) + " is negative");
      if (k > 0 && !(c.time_s[k] > prev)) return refuse(ArmRefusal::Times, "times do not increase at waypoint " + std::to_string(k));
      prev = c.time_s[k];
    }
    if (c.time_s.back() > d.max_duration_s)
      return refuse(ArmRefusal::Times, "lasts " + std::to_string(c.time_s.back()) + " s (at most " + std::to_string(d.max_duration_s) + ")");
    constexpr double kLimitSlack = 1e-9;
    for (std::size_t k = 0; k < c.positions.size(); ++k)
      for (int j = 0; j < n; ++j) {
        const double v = c.positions[k][j];
        if (v < lower[j] - kLimitSlack || v > upper[j] + kLimitSlack)
          return refuse(ArmRefusal::JointLimits, "waypoint " + std::to_string(k) + ": " + joint_names[static_cast<std::size_t>(j)] + " = " +
                                                     std::to_string(v) + " is outside [" + std::to_string(lower[j]) + ", " +
                                                     std::to_string(upper[j]) + "]");
      }
    const Eigen::VectorXd q = measuredQ();
    if (c.time_s.front() == 0) {
      for (int j = 0; j < n; ++j)
        if (std::abs(c.positions.front()[j] - q[j]) > d.start_tolerance_rad)
          return refuse(ArmRefusal::StartMismatch, "the first waypoint (time 0) has " + joint_names[static_cast<std::size_t>(j)] + " = " +
                                                       std::to_string(c.positions.front()[j]) + ", measured " + std::to_string(q[j]));
    }
    Eigen::VectorXd from = q;
    double t0 = 0;
    for (std::size_t k = 0; k < c.positions.size(); ++k) {
      const double span = c.time_s[k] - t0;
      if (span > 0)
        for (int j = 0; j < n; ++j) {
          const double speed = std::abs(c.positions[k][j] - from[j]) / span;
          if (speed > vlimit[j] * (1 + 1e-9))
            return refuse(ArmRefusal::VelocityLimits, "segment to waypoint " + std::to_string(k) + ": " + joint_names[static_cast<std::size_t>(j)] +
                                                          " at " + std::to_string(speed) + " rad/s (limit " + std::to_string(vlimit[j]) + ")");
        }
      from = c.positions[k];
      t0 = c.time_s[k];
    }
    return {};
  }

  // -------------------------------------------------------------------------------------------
  void reset(const core::ObjectSpec& obj, const core::ObjectPose& pose, const Eigen::VectorXd& q_in, std::uint64_t sd) {
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || pose.ori < 0 || pose.ori >= 72)
      throw std::invalid_argument("arm world reset: pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) + ", " +
                                  std::to_string(pose.ori) + ") is not a pose");
    if (pose.x < 0 || pose.y < 0 || pose.x > table.size_x_m || pose.y > table.size_y_m)
      throw std::invalid_argument("arm world reset: pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) +
                                  ") is off the table");
    Eigen::VectorXd q = q_in.size() == 0 ? homePosture() : q_in;
    if (q.size() != n)
      throw std::invalid_argument("arm world reset: posture of " + std::to_string(q.size()) + " joints, the chain has " + std::to_string(n));
    if (!q.allFinite()) throw std::invalid_argument("arm world reset: the posture is not finite");
    q = q.cwiseMax(lower).cwiseMin(upper);
    object = obj;
    seed = sd;
    time = 0;
    quiet_since = 0;
    steps = 0;
    tracking = false;
    tracked_id = 0;
    state = ArmState{};
    times.clear();
    points.clear();
    q_hold = q;
    q_start = q;
    err_sum = 0;
    err_count = 0;
    cmd_object_mask = cmd_table_mask = 0;
    grip = GripperState{};
    grip.width_m = grip.target_width_m = settings.gripper.max_width_m;
    grip_force_limit = settings.gripper.max_force_n;
    grip_slow_s = 0;
    gripping = false;
    fallen = false;
    end_stops = 0;
    max_limit_excess = 0;
    object_mask = table_mask = 0;
    thumb_on = finger_on = false;
    buildWorld(pose, q);
    applyTargets();
    frame = 0;
    takeFrame();
  }

  Eigen::VectorXd homePosture() const {
    if (!robot.home_seeds.empty() && robot.home_seeds.front().size() == n) return robot.home_seeds.front();
    return robot.chain.midLimits();
  }

  void applyTargets() {
    const double tau = time - accepted_at;
    Eigen::VectorXd qd, vd;
    desired(tau, qd, vd);
    for (int j = 0; j < n; ++j) {
      btMultiBodyJointMotor* m = w->motors[static_cast<std::size_t>(j)];
      m->setPositionTarget(btScalar(qd[j]), btScalar(settings.drive.kp));
      m->setVelocityTarget(btScalar(vd[j]), btScalar(settings.drive.kd));
    }
    btMultiBodyJointMotor* f = w->motors.back();
    f->setPositionTarget(btScalar(grip.target_width_m), btScalar(settings.drive.kp));
    f->setVelocityTarget(0, btScalar(settings.drive.kd));
    f->setMaxAppliedImpulse(btScalar(grip_force_limit * dt));
  }

  void takeFrame() {
    const Eigen::Isometry3d X = objectPose();
    std::mt19937_64 rng = trialRng(seed, static_cast<std::uint64_t>(frame));
    const CameraSettings& c = settings.camera;
    ObjectObservation o;
    o.time_s = time;
    o.frame = frame;
    const double nx = gauss(rng), ny = gauss(rng), nyaw = gauss(rng);
    o.position_W = X.translation() + Eigen::Vector3d(c.noise_position_m * nx, c.noise_position_m * ny, 0);
    o.q_WO = Eigen::Quaterniond(Eigen::AngleAxisd(c.noise_yaw_rad * nyaw, Eigen::Vector3d::UnitZ()) * X.rotation()).normalized();
    o.pose = {o.position_W.x(), o.position_W.y(), core::nearestOrientation(o.q_WO.toRotationMatrix())};
    o.on_table = onTable();
    seen = o;
  }

  Eigen::Isometry3d objectPose() const {
    btTransform T;
    w->object_body->getMotionState()->getWorldTransform(T);
    return eig(T);
  }

  bool onTable() const {
    const Eigen::Vector3d p = objectPose().translation();
    return !fallen && p.z() > -0.005 && p.x() >= 0 && p.y() >= 0 && p.x() <= table.size_x_m && p.y() <= table.size_y_m;
  }

  bool objectAtRest() const {
    if (fallen) return true;
    const btRigidBody& b = *w->object_body;
    return double(b.getLinearVelocity().length()) < settings.rest_linear_m_s &&
           double(b.getAngularVelocity().length()) < settings.rest_angular_rad_s;
  }

  void collectContacts() {
    thumb_on = finger_on = false;
    const int m = w->dispatcher.getNumManifolds();
    for (int i = 0; i < m; ++i) {
      btPersistentManifold* man = w->dispatcher.getManifoldByIndexInternal(i);
      bool touching = false;
      for (int k = 0; k < man->getNumContacts() && !touching; ++k) touching = man->getContactPoint(k).getDistance() <= btScalar(1e-4);
      if (!touching) continue;
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      const btCollisionObject* link = nullptr;
      const btCollisionObject* other = nullptr;
      if (btMultiBodyLinkCollider::upcast(a)) {
        link = a;
        other = b;
      } else if (btMultiBodyLinkCollider::upcast(b)) {
        link = b;
        other = a;
      }
      if (!link) continue;
      const int slot = link->getUserIndex();
      const std::uint64_t bit = std::uint64_t{1} << slot;
      if (other == w->object_body.get()) {
        object_mask |= bit;
        cmd_object_mask |= bit;
        if (slot == thumbLink()) thumb_on = true;
        if (slot == fingerLink()) finger_on = true;
      } else if (other == w->table_body.get()) {
        table_mask |= bit;
        cmd_table_mask |= bit;
      }
    }
  }

  ContactReport report(std::uint64_t obj, std::uint64_t tab) const {
    ContactReport r;
    for (int s = 0; s < n + 3; ++s) {
      if (obj >> s & 1u) r.object_links.push_back(link_names[static_cast<std::size_t>(s)]);
      if (tab >> s & 1u) r.table_links.push_back(link_names[static_cast<std::size_t>(s)]);
    }
    std::sort(r.object_links.begin(), r.object_links.end());
    r.object_links.erase(std::unique(r.object_links.begin(), r.object_links.end()), r.object_links.end());
    std::sort(r.table_links.begin(), r.table_links.end());
    r.table_links.erase(std::unique(r.table_links.begin(), r.table_links.end()), r.table_links.end());
    return r;
  }

  // the joints' end stops (the URDF's limits; the finger's width range): a joint past a limit
  // after a step is put back on it and its velocity past the limit removed, as a mechanical stop
  // would. Bullet's btMultiBodyJointLimitConstraint is not used: its two rows per joint cost 9 %
  // of a step, and with them the iterative solver still lost limits to the contacts when the arm
  // was driven into the table (iCub r_shoulder_yaw 1.3 rad past its limit with 10 solver
  // iterations, 15 mrad with 30). Returns the largest excess found.
  double endStops() {
    double worst = 0;
    bool moved = false;
    const GripperSpec& g = settings.gripper;
    for (int j = 0; j <= n + 1; ++j) {
      if (j == thumbLink()) continue;
      const bool finger = j == fingerLink();
      const double lo = finger ? g.min_width_m : lower[j], hi = finger ? g.max_width_m : upper[j];
      const double q = double(w->mb->getJointPos(j)), v = double(w->mb->getJointVel(j));
      const double over = std::max(lo - q, q - hi);
      if (over <= 0) continue;
      if (!finger) worst = std::max(worst, over);
      const bool below = q < lo;
      w->mb->setJointPos(j, btScalar(below ? lo : hi));
      if (below ? v < 0 : v > 0) w->mb->setJointVel(j, 0);
      moved = true;
      if (!finger) ++end_stops;
    }
    if (moved) updateTransforms();
    return worst;
  }

  void step() {
    applyTargets();
    w->world->stepSimulation(btScalar(dt), 0, btScalar(dt));
    ++steps;
    time = double(steps) * dt;
    max_limit_excess = std::max(max_limit_excess, endStops());
    collectContacts();
    // the object fell below the table top: take it out (it would fall for ever)
    if (!fallen && objectPose().translation().z() < -0.05) {
      fallen = true;
      w->world->removeRigidBody(w->object_body.get());
    }
    // arm: tracking error and completion
    const double tau = time - accepted_at;
    if (tracking) {
      Eigen::VectorXd qd, vd;
      desired(tau, qd, vd);
      const Eigen::VectorXd q = measuredQ();
      const double e = (toolPose(q).translation() - toolPose(qd).translation()).norm();
      state.tool_error_m = e;
      state.max_tool_error_m = std::max(state.max_tool_error_m, e);
      err_sum += e;
      ++err_count;
      state.mean_tool_error_m = err_sum / double(err_count);
      state.max_joint_error_rad = (q - qd).cwiseAbs().maxCoeff();
      const double end = times.back();
      int worst = 0;
      const double off = (q - points.back()).cwiseAbs().maxCoeff(&worst);
      if (tau >= end && (off <= settings.drive.goal_tolerance_rad || tau >= end + settings.drive.settle_timeout_s)) {
        tracking = false;
        if (state.command_id == tracked_id) {
          state.status = ArmStatus::Done;
          // done by the clock, not at the goal (the arm is blocked: the table, the object, a limit)
          if (off > settings.drive.goal_tolerance_rad)
            state.reason = "settle timeout: " + joint_names[static_cast<std::size_t>(worst)] + " " + std::to_string(off) +
                           " rad from the last waypoint " + std::to_string(settings.drive.settle_timeout_s) + " s after its time";
        }
        q_hold = points.back();
        times.clear();
        points.clear();
      }
    }
    // gripper
    const double width = double(w->mb->getJointPos(fingerLink()));
    const double speed = double(w->mb->getJointVel(fingerLink()));
    grip.time_s = time;
    grip.width_m = width;
    grip.velocity_m_s = speed;
    grip.force_n = -double(w->motors.back()->getAppliedImpulse(0)) / dt;
    grip.holding = thumb_on && finger_on;
    if (gripping) {
      const GripperSpec& g = settings.gripper;
      if (std::abs(width - grip.target_width_m) <= g.width_tolerance_m) {
        gripping = false;
        grip.status = GripperStatus::Done;
      } else {
        grip_slow_s = std::abs(speed) < g.hold_speed_m_s ? grip_slow_s + dt : 0;
        if (grip_slow_s >= g.hold_s) {  // blocked (by the object when closing): holds
          gripping = false;
          grip.status = GripperStatus::Done;
        } else if (time >= grip_deadline) {
          // blocked without coming to rest (a pad pressed on the table judders): ends as the arm's
          // trajectory does, settle_timeout_s after the time the travel takes
          gripping = false;
          grip.status = GripperStatus::Done;
          grip.reason = "stopped at width " + std::to_string(width) + " m, " + std::to_string(grip.target_width_m) +
                        " m not reached in time";
        }
      }
    }
    if (tracking || gripping) quiet_since = time;
    // camera
    const double period = 1.0 / settings.camera.rate_hz;
    if (time + 1e-12 >= double(frame + 1) * period) {
      frame = static_cast<std::int64_t>(std::floor((time + 1e-12) / period));
      takeFrame();
    }
  }

  CommandResult command(const ArmCommand& c) {
    CommandResult r = check(c);
    state.command_id = c.id;
    state.refusal = r.refusal;
    state.reason = r.reason;
    if (!r.accepted()) {
      state.status = ArmStatus::Refused;
      return r;
    }
    // start from the measured posture, now
    const Eigen::VectorXd q = measuredQ();
    q_start = q;
    times = c.time_s;
    points = c.positions;
    accepted_at = time;
    tracking = true;
    tracked_id = c.id;
    state.status = ArmStatus::Tracking;
    state.duration_s = times.back();
    state.tool_error_m = state.mean_tool_error_m = state.max_tool_error_m = state.max_joint_error_rad = 0;
    err_sum = 0;
    err_count = 0;
    cmd_object_mask = cmd_table_mask = 0;
    return r;
  }

  CommandResult gripper(const GripperCommand& c) {
    const GripperSpec& g = settings.gripper;
    grip.command_id = c.id;
    auto refuse = [&](std::string why) {
      grip.status = GripperStatus::Refused;
      grip.reason = why;
      return CommandResult{ArmRefusal::JointLimits, std::move(why)};
    };
    if (!std::isfinite(c.max_force_n) || c.max_force_n < 0)
      return refuse("max_force " + std::to_string(c.max_force_n) + " N is not a force");
    double target = g.max_width_m;
    if (c.mode == GripperMode::Close) target = g.min_width_m;
    if (c.mode == GripperMode::Width) {
      if (!std::isfinite(c.width_m) || c.width_m < g.min_width_m || c.width_m > g.max_width_m)
        return refuse("width " + std::to_string(c.width_m) + " m is outside [" + std::to_string(g.min_width_m) + ", " +
                      std::to_string(g.max_width_m) + "]");
      target = c.width_m;
    }
    grip.reason.clear();
    grip.target_width_m = target;
    grip.status = GripperStatus::Moving;
    grip_force_limit = c.max_force_n > 0 ? c.max_force_n : g.max_force_n;
    grip_slow_s = 0;
    grip_deadline = time + std::abs(double(w->mb->getJointPos(fingerLink())) - target) / g.speed_m_s +
                    settings.drive.settle_timeout_s;
    gripping = true;
    return {};
  }
};

// ---------------------------------------------------------------------------------------------

ArmWorld::ArmWorld(const kinematics::Robot& robot, const core::TableConfig& table, const core::ObjectSpec& object,
                   const ArmWorldSettings& settings, std::uint64_t seed, Engine engine)
    : impl_(std::make_unique<Impl>(robot, table, object, settings, seed)) {
  if (engine != Engine::Bullet)
    throw std::invalid_argument("arm world: engine " + engineName(engine) + " is not implemented (bullet only)");
  impl_->buildModel();
  const core::ObjectPose centre{0.5 * table.size_x_m, 0.5 * table.size_y_m, 0};
  impl_->reset(object, centre, Eigen::VectorXd(), seed);
}

ArmWorld::~ArmWorld() = default;

void ArmWorld::reset(const core::ObjectSpec& object, const core::ObjectPose& pose, const Eigen::VectorXd& q,
                     std::uint64_t seed) {
  impl_->reset(object, pose, q, seed);
}
void ArmWorld::reset(const core::ObjectPose& pose, const Eigen::VectorXd& q) {
  impl_->reset(impl_->object, pose, q, impl_->seed);
}
CommandResult ArmWorld::commandTrajectory(const ArmCommand& cmd) { return impl_->command(cmd); }
CommandResult ArmWorld::checkTrajectory(const ArmCommand& cmd) const { return impl_->check(cmd); }
CommandResult ArmWorld::commandGripper(const GripperCommand& cmd) { return impl_->gripper(cmd); }
void ArmWorld::step() { impl_->step(); }
void ArmWorld::advance(double seconds) {
  const auto k = static_cast<std::int64_t>(std::ceil(seconds / impl_->dt - 1e-9));
  for (std::int64_t i = 0; i < k; ++i) impl_->step();
}
bool ArmWorld::busy() const {
  const Impl& d = *impl_;
  if (d.tracking || d.gripping) return true;
  // the object still moves: for at most settle_limit_s after the arm and the gripper stopped
  return !d.objectAtRest() && d.time - d.quiet_since < d.settings.settle_limit_s;
}
double ArmWorld::runUntilIdle(double max_s) {
  const double t0 = impl_->time;
  while (busy() && impl_->time - t0 < max_s) impl_->step();
  return impl_->time - t0;
}
double ArmWorld::timestep() const { return impl_->dt; }
double ArmWorld::time_s() const { return impl_->time; }
const kinematics::Robot& ArmWorld::robot() const { return impl_->robot; }
int ArmWorld::dof() const { return impl_->n; }
Eigen::VectorXd ArmWorld::homePosture() const { return impl_->homePosture(); }
Eigen::VectorXd ArmWorld::lowerLimits() const { return impl_->lower; }
Eigen::VectorXd ArmWorld::upperLimits() const { return impl_->upper; }
Eigen::VectorXd ArmWorld::velocityLimits() const { return impl_->vlimit; }
Eigen::VectorXd ArmWorld::effortLimits() const { return impl_->elimit; }

ArmState ArmWorld::armState() const {
  Impl& d = *impl_;
  ArmState s = d.state;
  s.time_s = d.time;
  s.q = d.measuredQ();
  s.qdot = d.measuredQdot();
  s.effort.resize(d.n);
  for (int j = 0; j < d.n; ++j) s.effort[j] = double(d.w->motors[static_cast<std::size_t>(j)]->getAppliedImpulse(0)) / d.dt;
  s.time_from_start_s = s.command_id > 0 && s.status != ArmStatus::Refused ? d.time - d.accepted_at : 0;
  s.X_WG = d.toolPose(s.q);
  s.contacts = d.report(d.cmd_object_mask, d.cmd_table_mask);
  return s;
}
GripperState ArmWorld::gripperState() const {
  GripperState g = impl_->grip;
  g.time_s = impl_->time;
  return g;
}
Eigen::Isometry3d ArmWorld::objectPose() const { return impl_->objectPose(); }
bool ArmWorld::objectOnTable() const { return impl_->onTable(); }
ObjectObservation ArmWorld::observation() const { return impl_->seen; }
std::int64_t ArmWorld::endStopCount() const { return impl_->end_stops; }
double ArmWorld::maxLimitExcess() const { return impl_->max_limit_excess; }
ContactReport ArmWorld::contacts() const { return impl_->report(impl_->object_mask, impl_->table_mask); }
void ArmWorld::clearContacts() { impl_->object_mask = impl_->table_mask = 0; }
Eigen::Isometry3d ArmWorld::linkPose(int link) const {
  Impl& d = *impl_;
  if (link < 0 || link >= static_cast<int>(d.robot.chain.links.size()))
    throw std::invalid_argument("arm world: no link " + std::to_string(link));
  const kinematics::LinkFrame& lf = d.robot.chain.links[static_cast<std::size_t>(link)];
  if (lf.joint < 0) return d.X_W_B * lf.X_joint_link;
  d.updateTransforms();
  const btTransform T = d.w->mb->getLink(lf.joint).m_cachedWorldTransform;
  return eig(T) * d.frames[static_cast<std::size_t>(lf.joint)].X_JC.inverse() * lf.X_joint_link;
}
const ArmWorldSettings& ArmWorld::settings() const { return impl_->settings; }
const core::ObjectSpec& ArmWorld::object() const { return impl_->object; }

}  // namespace pushgrasp::physics
