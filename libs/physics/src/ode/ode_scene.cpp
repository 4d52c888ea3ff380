// ODE backend of the learning scene (ODE 0.16, double precision).
//
// Settings (config/learner.yaml `learner.engines.ode`, why):
// - dWorldStep (the exact LCP solver), not dWorldQuickStep: the scene has at most ~10 contacts,
//   so the direct solve is cheap, and QuickStep reorders constraints with ODE's global random
//   generator, which would make results depend on other threads.
// - dContactApprox1 for every contact: Coulomb friction with mu as a coefficient (without it mu
//   is a force limit in newtons); the first friction direction follows the sliding direction (or
//   the object) instead of the world axes, so results do not depend on the object's yaw.
// - ERP 0.2, CFM 1e-5, at most 4 contacts per pair (a face on a face): stiff contacts for boxes
//   of tens of grams; surface layer 0.2 mm lets resting contacts stay in touch instead of
//   chattering; corrections capped at 0.1 m/s so overlaps are
//   removed without kicking the object.
// - A simple space with geoms in a fixed order, no auto-disable, contacts rebuilt every step (ODE
//   keeps no warm start), helpers disabled instead of destroyed: a trial does not depend on
//   earlier trials.
// - Helpers never rotate: their orientation and angular velocity are put back after every step.
// - Every pair is collided as (other geom, object): ODE 0.16's box-box test misses the table
//   contact for some lying boxes away from the table's centre when called the other way round.

#include "../scene_factories.hpp"
#include "ode_common.hpp"

#include <ode/ode.h>

#include <array>
#include <stdexcept>
#include <vector>

namespace pushgrasp::physics {
namespace {

using detail::frictionDirection;
using detail::initOdeForThread;
using detail::toOde;


constexpr unsigned kCatTable = 1, kCatObject = 2, kCatHelper = 4;

class OdeScene final : public Scene {
 public:
  OdeScene(const SceneSpec& spec, const EngineSettings& s) : spec_(spec), dt_(s.timestep_s), max_contacts_(s.ode_max_contacts) {
    initOdeForThread();
    world_ = detail::createOdeWorld(s, threading_);
    space_ = dSimpleSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
    contact_buf_.resize(std::size_t(max_contacts_));

    table_ = dCreateBox(space_, 2 * s.table_half_extent_m, 2 * s.table_half_extent_m, s.table_thickness_m);
    dGeomSetPosition(table_, 0, 0, -s.table_thickness_m / 2);
    dGeomSetCategoryBits(table_, kCatTable);
    dGeomSetCollideBits(table_, kCatObject);

    const auto d = spec.dims;
    geoms_[0] = dCreateBox(space_, d.x, d.y, d.z);
    geoms_[1] = dCreateSphere(space_, spec.pusher_radius_m);
    const auto& th = spec.thumb_half_extents_m;
    const auto& fh = spec.finger_half_extents_m;
    geoms_[2] = dCreateBox(space_, 2 * th.x(), 2 * th.y(), 2 * th.z());
    geoms_[3] = dCreateBox(space_, 2 * fh.x(), 2 * fh.y(), 2 * fh.z());
    for (int i = 0; i < 4; ++i) {
      bodies_[i] = dBodyCreate(world_);
      dMass m;
      if (i == 0) dMassSetBoxTotal(&m, spec.mass_kg, d.x, d.y, d.z);
      else if (i == 1) dMassSetSphereTotal(&m, spec.pusher_mass_kg, spec.pusher_radius_m);
      else {
        const auto& h = i == 2 ? th : fh;
        dMassSetBoxTotal(&m, spec.pad_mass_kg, 2 * h.x(), 2 * h.y(), 2 * h.z());
      }
      dBodySetMass(bodies_[i], &m);
      dGeomSetBody(geoms_[i], bodies_[i]);
      dGeomSetCategoryBits(geoms_[i], i == 0 ? kCatObject : kCatHelper);
      dGeomSetCollideBits(geoms_[i], i == 0 ? (kCatTable | kCatHelper) : kCatObject);
      if (i > 0) dBodySetGravityMode(bodies_[i], 0);
    }
    reset(Eigen::Isometry3d::Identity());
  }

  ~OdeScene() override {
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);  // destroys the geoms
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dWorldDestroy(world_);  // and the bodies
    dThreadingFreeImplementation(threading_);
  }

  Engine engine() const override { return Engine::Ode; }

  void reset(const Eigen::Isometry3d& X_WO) override {
    dJointGroupEmpty(contacts_);
    for (int i = 1; i < 4; ++i) disable(Body(i));
    place(0, X_WO);
    dBodyEnable(bodies_[0]);
    dGeomEnable(geoms_[0]);
  }

  void enable(Body b, const Eigen::Isometry3d& X_WB) override {
    const int i = helper(b);
    place(i, X_WB);
    helper_R_[i] = X_WB.linear();
    dBodyEnable(bodies_[i]);
    dGeomEnable(geoms_[i]);
  }

  void disable(Body b) override {
    const int i = helper(b);
    dBodyDisable(bodies_[i]);
    dGeomDisable(geoms_[i]);
  }

  BodyState state(Body b) const override {
    dBodyID body = bodies_[int(b)];
    BodyState st;
    const dReal* p = dBodyGetPosition(body);
    const dReal* R = dBodyGetRotation(body);
    const dReal* v = dBodyGetLinearVel(body);
    const dReal* w = dBodyGetAngularVel(body);
    Eigen::Matrix3d M;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M(i, j) = R[i * 4 + j];
    st.X_WB.linear() = M;
    st.X_WB.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    st.v_W = Eigen::Vector3d(v[0], v[1], v[2]);
    st.w_W = Eigen::Vector3d(w[0], w[1], w[2]);
    return st;
  }

  void setVelocity(Body b, const Eigen::Vector3d& v_W) override {
    const int i = helper(b);
    dBodySetLinearVel(bodies_[i], v_W.x(), v_W.y(), v_W.z());
    dBodySetAngularVel(bodies_[i], 0, 0, 0);
  }

  void addForce(Body b, const Eigen::Vector3d& f_W) override {
    dBodyAddForce(bodies_[int(b)], f_W.x(), f_W.y(), f_W.z());
  }

  void step() override {
    dSpaceCollide(space_, this, &OdeScene::nearCallback);
    dWorldStep(world_, dt_);
    dJointGroupEmpty(contacts_);
    // helpers do not rotate
    for (int i = 1; i < 4; ++i) {
      if (!dBodyIsEnabled(bodies_[i])) continue;
      dMatrix3 m;
      toOde(helper_R_[i], m);
      dBodySetRotation(bodies_[i], m);
      dBodySetAngularVel(bodies_[i], 0, 0, 0);
    }
  }

  double timestep() const override { return dt_; }

 private:
  int helper(Body b) const {
    if (b == Body::Object) throw std::invalid_argument("physics: the object is not a helper body");
    return int(b);
  }

  void place(int i, const Eigen::Isometry3d& X) {
    dMatrix3 m;
    toOde(X.linear(), m);
    dBodySetPosition(bodies_[i], X.translation().x(), X.translation().y(), X.translation().z());
    dBodySetRotation(bodies_[i], m);
    dBodySetLinearVel(bodies_[i], 0, 0, 0);
    dBodySetAngularVel(bodies_[i], 0, 0, 0);
    dBodySetForce(bodies_[i], 0, 0, 0);
    dBodySetTorque(bodies_[i], 0, 0, 0);
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    static_cast<OdeScene*>(data)->collide(a, b);
  }

  void collide(dGeomID a, dGeomID b) {
    // the object is always one of the two (category bits); mu by the other one
    const dGeomID other = a == geoms_[0] ? b : a;
    double mu = spec_.friction;
    if (other == geoms_[1]) mu = spec_.pusher_friction;
    else if (other == geoms_[2] || other == geoms_[3]) mu = spec_.pad_friction;
    // always (other, object), whatever order the space hands the pair in: ODE 0.16's box-box
    // test called as (object, table) finds no contact for a box lying at yaw 30/150/210/330 deg
    // more than ~6 cm from the table's centre once a step has renormalized its rotation (an
    // entry of 1 + 2e-16), and the box falls through the table; as (table, object) it never
    // misses (physics_test: "an object rests anywhere on the table")
    const dGeomID g1 = other, g2 = geoms_[0];
    const int n = dCollide(g1, g2, max_contacts_, &contact_buf_[0].geom, sizeof(dContact));
    dBodyID ba = dGeomGetBody(g1), bb = dGeomGetBody(g2);
    for (int k = 0; k < n; ++k) {
      dContact& c = contact_buf_[std::size_t(k)];
      c.surface.mode = dContactApprox1 | dContactFDir1;
      c.surface.mu = mu;
      c.surface.bounce = 0;
      frictionDirection(ba, bb, bodies_[0], c.geom, c.fdir1);
      dJointID j = dJointCreateContact(world_, contacts_, &c);
      dJointAttach(j, ba, bb);
    }
  }

  SceneSpec spec_;
  double dt_;
  int max_contacts_;
  dWorldID world_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID table_ = nullptr;
  std::array<dGeomID, 4> geoms_{};
  std::array<dBodyID, 4> bodies_{};
  std::array<Eigen::Matrix3d, 4> helper_R_{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
                                           Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()};
  std::vector<dContact> contact_buf_;
};

}  // namespace

std::unique_ptr<Scene> makeOdeScene(const SceneSpec& spec, const EngineSettings& s) {
  return std::make_unique<OdeScene>(spec, s);
}

}  // namespace pushgrasp::physics
