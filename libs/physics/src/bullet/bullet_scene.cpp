// Bullet backend of the learning scene.
//
// Settings (config/learner.yaml `learner.engines.bullet`, why):
// - Debian's default Bullet (what CMake's FindBullet finds) is single precision; the scene sits at
//   the origin and spans centimetres, so float is ample (1e-7 relative at 0.25 m).
// - Box collision margin 0.5 mm instead of the default 4 cm (larger than the object); the box keeps
//   its outer size (btBoxShape::setMargin shrinks the inner box), corners get 0.5 mm rounding.
// - Fixed step, stepSimulation(dt, 0, dt): one internal step per call, no interpolation.
// - Sequential impulse solver with 30 iterations and split impulse (penetration recovery without
//   adding momentum, so resting boxes do not creep); restitution 0, no deactivation.
// - A fresh dynamics world (dispatcher, btSimpleBroadphase, solver, bodies) at every reset; only
//   shapes and the collision configuration are reused. Removing and re-adding bodies is not
//   enough: Bullet keeps state (contact caches, solver bodies) that made a trial depend on the
//   one before (a test checks a trial after another equals it alone, bit for bit). The rebuild
//   is small against the ~1 ms of a trial.
// - Sphere-box contacts by Bullet's analytic btSphereBoxCollisionAlgorithm (closest point on the
//   box): the default GJK path for this pair loses the pusher contact for steps at a time at this
//   scale (the pusher then sinks millimetres into the box and kicks it). The sphere centre never
//   gets inside the box, the case that algorithm gets wrong.
// - Friction combines as a product in Bullet: the table has friction 1, the object its
//   object-table coefficient, helpers (pusher, pads) helper-object / object-table.

#include "../scene_factories.hpp"

#include <BulletCollision/CollisionDispatch/btSphereBoxCollisionAlgorithm.h>
#include <btBulletDynamicsCommon.h>

#include <array>
#include <stdexcept>
#include <vector>

namespace pushgrasp::physics {
namespace {

btVector3 bt(const Eigen::Vector3d& v) { return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())}; }
Eigen::Vector3d eig(const btVector3& v) { return {double(v.x()), double(v.y()), double(v.z())}; }

btTransform bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  btMatrix3x3 m(btScalar(R(0, 0)), btScalar(R(0, 1)), btScalar(R(0, 2)), btScalar(R(1, 0)), btScalar(R(1, 1)),
                btScalar(R(1, 2)), btScalar(R(2, 0)), btScalar(R(2, 1)), btScalar(R(2, 2)));
  return btTransform(m, bt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d eig(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = T.getBasis();
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = double(m[i][j]);
  X.linear() = R;
  X.translation() = eig(T.getOrigin());
  return X;
}

constexpr int kGroupTable = 1, kGroupObject = 2, kGroupHelper = 4;

class BulletScene final : public Scene {
 public:
  BulletScene(const SceneSpec& spec, const EngineSettings& s) : spec_(spec), settings_(s), dt_(s.timestep_s) {
    const auto margin = btScalar(s.bullet_margin_m);
    auto box = [&](const Eigen::Vector3d& half) {
      auto shape = std::make_unique<btBoxShape>(bt(half));
      shape->setMargin(margin);
      btCollisionShape* raw = shape.get();
      shapes_.push_back(std::move(shape));
      return raw;
    };
    table_shape_ = box(Eigen::Vector3d(s.table_half_extent_m, s.table_half_extent_m, s.table_thickness_m / 2));
    shape_[0] = box(spec.dims.vec() / 2);
    auto sphere = std::make_unique<btSphereShape>(btScalar(spec.pusher_radius_m));
    shape_[1] = sphere.get();
    shapes_.push_back(std::move(sphere));
    shape_[2] = box(spec.thumb_half_extents_m);
    shape_[3] = box(spec.finger_half_extents_m);
    box_sphere_.m_swapped = true;
    reset(Eigen::Isometry3d::Identity());
  }

  ~BulletScene() override { world_.reset(); }

  Engine engine() const override { return Engine::Bullet; }

  void reset(const Eigen::Isometry3d& X_WO) override {
    // a fresh world per trial (~20 us): Bullet keeps state in bodies, manifolds, broadphase and
    // solver that removing and re-adding bodies does not clear
    world_.reset();
    world_ = std::make_unique<World>(spec_, settings_, table_shape_, shape_, &collision_config_, &sphere_box_, &box_sphere_);
    place(world_->body[0].get(), bt(X_WO));
    world_->world->addRigidBody(world_->table.get(), kGroupTable, kGroupObject);
    world_->world->addRigidBody(world_->body[0].get(), kGroupObject, kGroupTable | kGroupHelper);
  }

  void enable(Body b, const Eigen::Isometry3d& X_WB) override {
    btRigidBody* body = helper(b);
    if (body->isInWorld()) world_->world->removeRigidBody(body);
    place(body, bt(X_WB));
    world_->world->addRigidBody(body, kGroupHelper, kGroupObject);
  }

  void disable(Body b) override {
    btRigidBody* body = helper(b);
    if (body->isInWorld()) world_->world->removeRigidBody(body);
  }

  BodyState state(Body b) const override {
    const btRigidBody* body = world_->body[int(b)].get();
    BodyState st;
    st.X_WB = eig(body->getWorldTransform());
    st.v_W = eig(body->getLinearVelocity());
    st.w_W = eig(body->getAngularVelocity());
    return st;
  }

  void setVelocity(Body b, const Eigen::Vector3d& v_W) override {
    btRigidBody* body = helper(b);
    body->setLinearVelocity(bt(v_W));
    body->setAngularVelocity(btVector3(0, 0, 0));
  }

  void addForce(Body b, const Eigen::Vector3d& f_W) override {
    world_->body[int(b)]->applyCentralForce(bt(f_W));
  }

  void step() override { world_->world->stepSimulation(btScalar(dt_), 0, btScalar(dt_)); }
  double timestep() const override { return dt_; }

 private:
  static std::unique_ptr<btRigidBody> makeBody(btCollisionShape* shape, double mass, double friction) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(btScalar(mass), inertia);
    btRigidBody::btRigidBodyConstructionInfo ci(btScalar(mass), nullptr, shape, inertia);
    ci.m_friction = btScalar(friction);
    ci.m_restitution = 0;
    ci.m_rollingFriction = 0;
    ci.m_linearDamping = 0;
    ci.m_angularDamping = 0;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);
    return body;
  }

  // everything that holds simulation state
  struct World {
    World(const SceneSpec& spec, const EngineSettings& s, btCollisionShape* table_shape,
          const std::array<btCollisionShape*, 4>& shapes, btDefaultCollisionConfiguration* config,
          btCollisionAlgorithmCreateFunc* sphere_box, btCollisionAlgorithmCreateFunc* box_sphere)
        : dispatcher(config), broadphase(8) {
      dispatcher.registerCollisionCreateFunc(SPHERE_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE, sphere_box);
      dispatcher.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, SPHERE_SHAPE_PROXYTYPE, box_sphere);
      world = std::make_unique<btDiscreteDynamicsWorld>(&dispatcher, &broadphase, &solver, config);
      world->setGravity(btVector3(0, 0, btScalar(-s.gravity_m_s2)));
      auto& info = world->getSolverInfo();
      info.m_numIterations = s.bullet_solver_iterations;
      info.m_erp = btScalar(s.bullet_erp);
      info.m_splitImpulse = s.bullet_split_impulse ? 1 : 0;
      info.m_restitution = 0;
      const double mu = spec.friction;
      table = makeBody(table_shape, 0, 1.0);
      btTransform X_WT = btTransform::getIdentity();
      X_WT.setOrigin(btVector3(0, 0, btScalar(-s.table_thickness_m / 2)));
      table->setWorldTransform(X_WT);
      body[0] = makeBody(shapes[0], spec.mass_kg, mu);
      body[1] = makeBody(shapes[1], spec.pusher_mass_kg, mu > 0 ? spec.pusher_friction / mu : 0);
      body[2] = makeBody(shapes[2], spec.pad_mass_kg, mu > 0 ? spec.pad_friction / mu : 0);
      body[3] = makeBody(shapes[3], spec.pad_mass_kg, mu > 0 ? spec.pad_friction / mu : 0);
      for (int i = 1; i < 4; ++i) {
        body[i]->setFlags(body[i]->getFlags() | BT_DISABLE_WORLD_GRAVITY);
        body[i]->setGravity(btVector3(0, 0, 0));
        body[i]->setAngularFactor(0);  // helpers never rotate
      }
    }
    ~World() {
      for (int i = world->getNumCollisionObjects() - 1; i >= 0; --i)
        world->removeCollisionObject(world->getCollisionObjectArray()[i]);
    }
    btCollisionDispatcher dispatcher;
    btSimpleBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    std::unique_ptr<btDiscreteDynamicsWorld> world;
    std::unique_ptr<btRigidBody> table;
    std::array<std::unique_ptr<btRigidBody>, 4> body;
  };

  btRigidBody* helper(Body b) {
    if (b == Body::Object) throw std::invalid_argument("physics: the object is not a helper body");
    return world_->body[int(b)].get();
  }

  static void place(btRigidBody* body, const btTransform& X) {
    body->setWorldTransform(X);
    body->setInterpolationWorldTransform(X);
    body->setLinearVelocity(btVector3(0, 0, 0));
    body->setAngularVelocity(btVector3(0, 0, 0));
    body->setInterpolationLinearVelocity(btVector3(0, 0, 0));
    body->setInterpolationAngularVelocity(btVector3(0, 0, 0));
    body->clearForces();
  }

  SceneSpec spec_;
  EngineSettings settings_;
  double dt_;
  btDefaultCollisionConfiguration collision_config_;
  btSphereBoxCollisionAlgorithm::CreateFunc sphere_box_, box_sphere_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  btCollisionShape* table_shape_ = nullptr;
  std::array<btCollisionShape*, 4> shape_{};
  std::unique_ptr<World> world_;
};

}  // namespace

std::unique_ptr<Scene> makeBulletScene(const SceneSpec& spec, const EngineSettings& s) {
  return std::make_unique<BulletScene>(spec, s);
}

}  // namespace pushgrasp::physics
