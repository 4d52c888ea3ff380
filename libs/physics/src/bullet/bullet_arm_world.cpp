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
// - Solver iterations by contact (ContactIterationsWorld): a step in which no arm link or pad has
//   a contact point and the object is at rest (settings' rest thresholds) solves the joint
//   motors' rows and the resting object, with bullet_free_solver_iterations (sim.yaml: 10) and
//   the motors warm-started from the step before (SOLVER_USE_ARTICULATED_WARMSTARTING: the
//   drives' impulses change little from step to step); any other step keeps
//   bullet_solver_iterations (30) without that warm start (warm-started contact rows left a box
//   squeezed by the pads jittering: test "a gripper command that never comes to rest"). A box
//   still sliding after a push gets the learning scene's 30 iterations: with 10 there the
//   executor's arm bench reached 5 random tasks fewer of 50. perf put 84 % of a step in the
//   multibody solver, about 1 us per iteration and 40 us fixed; the free arm tracks better this
//   way than with 30 cold iterations (iCub test trajectory: mean tool error 0.17 mm, before 0.25).

#include "../arm_backend.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pushgrasp::physics::detail {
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

// the multibody world whose solver iterations depend on the step (after the collision pass,
// before the solve): `full` cold iterations where a manifold between an arm collider and anything
// holds contact points or the object moves, `free` warm-started ones otherwise
class ContactIterationsWorld final : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  int full = 30, free = 30;
  const btRigidBody* object = nullptr;
  double rest_linear_m_s = 0, rest_angular_rad_s = 0;
  bool arm_contact = false;  // in the last step
  void solveConstraints(btContactSolverInfo& info) override {
    arm_contact = false;
    btDispatcher* d = getDispatcher();
    for (int i = 0, m = d->getNumManifolds(); i < m && !arm_contact; ++i) {
      const btPersistentManifold* man = d->getManifoldByIndexInternal(i);
      arm_contact = man->getNumContacts() > 0 &&
                    (btMultiBodyLinkCollider::upcast(man->getBody0()) || btMultiBodyLinkCollider::upcast(man->getBody1()));
    }
    const bool object_moves = object && object->isInWorld() &&
                              (double(object->getLinearVelocity().length()) >= rest_linear_m_s ||
                               double(object->getAngularVelocity().length()) >= rest_angular_rad_s);
    const bool all = arm_contact || object_moves;
    info.m_numIterations = all ? full : free;
    if (all)
      info.m_solverMode &= ~SOLVER_USE_ARTICULATED_WARMSTARTING;
    else
      info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    btMultiBodyDynamicsWorld::solveConstraints(info);
  }
};

class BulletArmBackend final : public ArmBackend {
 public:
  explicit BulletArmBackend(const ArmModel& model) : m_(model) {}

  void build(const core::ObjectSpec& object, const Eigen::Isometry3d& X_WO_in, const Eigen::VectorXd& q) override {
    w.reset();
    w = std::make_unique<World>();
    World& wd = *w;
    wd.world = std::make_unique<ContactIterationsWorld>(&wd.dispatcher, &wd.broadphase, &wd.solver, &wd.config);
    wd.world->full = settings.engine.bullet_solver_iterations;
    wd.world->free = settings.engine.bullet_free_solver_iterations > 0 ? settings.engine.bullet_free_solver_iterations
                                                                       : settings.engine.bullet_solver_iterations;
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
    const Eigen::Isometry3d& X_WO = X_WO_in;
    wd.object_motion = std::make_unique<btDefaultMotionState>(bt(X_WO));
    btVector3 inertia(0, 0, 0);
    object_shape->calculateLocalInertia(btScalar(object.mass_kg), inertia);
    wd.object_body = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(btScalar(object.mass_kg), wd.object_motion.get(), object_shape, inertia));
    wd.object_body->setFriction(btScalar(object.friction));
    wd.object_body->setRestitution(0);
    wd.object_body->setActivationState(DISABLE_DEACTIVATION);
    wd.world->addRigidBody(wd.object_body.get(), kGroupObject, kGroupTable | kGroupArm);
    wd.world->object = wd.object_body.get();
    wd.world->rest_linear_m_s = settings.rest_linear_m_s;
    wd.world->rest_angular_rad_s = settings.rest_angular_rad_s;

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


  StepReport step(const ArmTargets& t) override {
    applyTargets(t);
    w->world->stepSimulation(btScalar(dt), 0, btScalar(dt));
    StepReport r;
    r.limit_excess = endStops(r);
    r.arm_contact = w->world->arm_contact;
    collectContacts(r);
    return r;
  }

  double jointPos(int j) const override { return double(w->mb->getJointPos(j)); }
  double jointVel(int j) const override { return double(w->mb->getJointVel(j)); }
  double jointEffort(int j) const override {
    const std::size_t k = static_cast<std::size_t>(j == m_.fingerSlot() ? m_.n : j);
    return double(w->motors[k]->getAppliedImpulse(0)) / dt;
  }
  Eigen::Isometry3d objectPose() const override {
    btTransform T;
    w->object_body->getMotionState()->getWorldTransform(T);
    return eig(T);
  }
  Eigen::Vector3d objectLinearVelocity() const override { return eig(w->object_body->getLinearVelocity()); }
  Eigen::Vector3d objectAngularVelocity() const override { return eig(w->object_body->getAngularVelocity()); }
  void removeObject() override { w->world->removeRigidBody(w->object_body.get()); }
  Eigen::Isometry3d bodyPose(int j) override {
    updateTransforms();
    return eig(w->mb->getLink(j).m_cachedWorldTransform);
  }

 private:
  const ArmModel& m_;
  const kinematics::Robot& robot = m_.robot;
  const core::TableConfig& table = m_.table;
  const ArmWorldSettings& settings = m_.settings;
  const int& n = m_.n;
  const Eigen::VectorXd &lower = m_.lower, &upper = m_.upper, &vlimit = m_.vlimit, &elimit = m_.elimit;
  const std::vector<BodyFrame>& frames = m_.frames;
  const std::vector<std::vector<int>>& shapes_of = m_.shapes_of;
  const Eigen::Isometry3d &X_W_B = m_.X_W_B, &X_Clast_G = m_.X_Clast_G;
  const double& dt = m_.dt;
  // bullet state (rebuilt at every reset)
  struct World {
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btMultiBodyConstraintSolver solver;
    std::unique_ptr<ContactIterationsWorld> world;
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


  int thumbLink() const { return m_.thumbSlot(); }
  int fingerLink() const { return m_.fingerSlot(); }
  int baseSlot() const { return m_.baseSlot(); }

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

  void updateTransforms() {
    btAlignedObjectArray<btQuaternion> rot;
    btAlignedObjectArray<btVector3> org;
    w->mb->forwardKinematics(rot, org);
    w->mb->updateCollisionObjectWorldTransforms(rot, org);
  }

  void applyTargets(const ArmTargets& t) {
    const Eigen::VectorXd& qd = t.q;
    const Eigen::VectorXd& vd = t.v;
    for (int j = 0; j < n; ++j) {
      btMultiBodyJointMotor* m = w->motors[static_cast<std::size_t>(j)];
      m->setPositionTarget(btScalar(qd[j]), btScalar(settings.drive.kp));
      m->setVelocityTarget(btScalar(vd[j]), btScalar(settings.drive.kd));
    }
    btMultiBodyJointMotor* f = w->motors.back();
    f->setPositionTarget(btScalar(t.finger_width_m), btScalar(settings.drive.kp));
    f->setVelocityTarget(0, btScalar(settings.drive.kd));
    f->setMaxAppliedImpulse(btScalar(t.finger_force_n * dt));
  }

  void collectContacts(StepReport& r) {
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
      if (other == w->object_body.get())
        r.object_mask |= bit;
      else if (other == w->table_body.get())
        r.table_mask |= bit;
    }
  }

  // the joints' end stops (the URDF's limits; the finger's width range): a joint past a limit
  // after a step is put back on it and its velocity past the limit removed, as a mechanical stop
  // would. Bullet's btMultiBodyJointLimitConstraint is not used: its two rows per joint cost 9 %
  // of a step, and with them the iterative solver still lost limits to the contacts when the arm
  // was driven into the table (iCub r_shoulder_yaw 1.3 rad past its limit with 10 solver
  // iterations, 15 mrad with 30). Returns the largest excess found.
  double endStops(StepReport& r) {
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
      if (!finger) ++r.end_stops;
    }
    if (moved) updateTransforms();
    return worst;
  }

};

}  // namespace

std::unique_ptr<ArmBackend> makeBulletArmBackend(const ArmModel& model) { return std::make_unique<BulletArmBackend>(model); }

}  // namespace pushgrasp::physics::detail
