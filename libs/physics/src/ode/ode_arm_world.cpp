// ODE backend of the arm world (arm_world.hpp, arm_backend.hpp): the chain as ODE bodies joined by
// hinge and slider joints (maximal coordinates), ODE 0.16 in double precision.
//
// Choices (and why):
// - One body per moving joint of the chain, at the link's centre of mass along its principal axes
//   (the model's BodyFrame, the same lumped URDF inertias as the Bullet multibody; ODE wants the
//   centre of mass at the body's origin). Joint j is a hinge (revolute) or a slider (prismatic)
//   between body j and body j - 1 (the static world for j = 0: the base link is fixed), anchored
//   at the joint frame's origin along the URDF's axis. The joints are set up with the chain at
//   q = 0, so ODE's hinge angle and slider position are the URDF's joint coordinates; then the
//   bodies are moved to the reset posture.
// - Position control by ODE's joint motors (dParamVel, dParamFMax): an implicit velocity
//   constraint like btMultiBodyJointMotor, target velocity kp (q_des - q) / dt + qdot + kd
//   (qdot_des - qdot), clamped to the velocity limit, force bounded by the URDF effort. End stops
//   at the URDF limits by ODE's joint stops (dParamLoStop / HiStop, constraint rows the LCP solves
//   exactly with the contacts); a joint the stops still leave more than 2 mrad out is put back
//   on its limit (every body moved to the clamped posture), as the Bullet world does.
//   ODE's hinge angle lives in (-pi, pi]: a revolute joint whose limits leave it is refused.
//   ODE solves a joint's stop and motor in one row: a joint past its stop that the motor drives
//   back gets the motor's force limit outside the solve for one step, times dParamFudgeFactor
//   (ode_stop_fudge_factor, sim.yaml: 0.1; ODE's default 1 spun the iCub's shoulder to 19 rad/s
//   when a trajectory ended on its limit).
// - dWorldStep (the exact LCP solver), as the learning scene: dWorldQuickStep reorders the rows
//   with ODE's global random generator, which would make a run depend on other threads.
// - Collision shapes: the robot's collision shapes (kinematics::CollisionModel::shapesOf, as the
//   executor's exact checks see them) as geoms on the link's body: dCreateBox, dCreateCylinder,
//   dCreateSphere, dCreateCapsule (exact), and a mesh as an ODE trimesh of its convex hull (the
//   hull by Bullet's btConvexHullComputer: the solid the exact checks test with GJK, the same as
//   the Bullet world's btConvexHullShape; ODE's trimesh collides with the boxes of the table, the
//   object and nothing else here). Not the reach maps' fitted capsules (fatter than the checks).
// - The gripper: the thumb pad a body fixed to the last link (dJointFixed), the finger pad a body
//   on a slider along -X_G whose position plus max_width_m is the width between the pads.
// - Contacts: dContactApprox1 (mu a coefficient), the friction pyramid along the sliding
//   direction (the learning scene's rule), at most ode_max_contacts per pair; friction combines
//   as a product (as in Bullet): table table_friction, the object its objects.yaml coefficient,
//   arm links arm_friction, pads pad_friction. No self-collision, no arm-arm contacts.
// - A fresh ODE world at every reset; geoms in a simple space in a fixed order: the same reset and
//   commands give the same run.

#include "../arm_backend.hpp"
#include "ode_common.hpp"

#include "pushgrasp/kinematics/robot.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace pushgrasp::physics::detail {
namespace {

constexpr unsigned kCatTable = 1, kCatObject = 2, kCatArm = 4;
constexpr double kEndStopSlack = 0.002;  // past this the stops' soft rows are helped (rad or m)

Eigen::Isometry3d poseOf(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* R = dBodyGetRotation(b);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = R[i * 4 + j];
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

void place(dBodyID b, const Eigen::Isometry3d& X) {
  dMatrix3 m;
  toOde(X.linear(), m);
  dBodySetPosition(b, X.translation().x(), X.translation().y(), X.translation().z());
  dBodySetRotation(b, m);
}

void setOffset(dGeomID g, const Eigen::Isometry3d& X_CS) {
  dMatrix3 m;
  toOde(X_CS.linear(), m);
  dGeomSetOffsetPosition(g, X_CS.translation().x(), X_CS.translation().y(), X_CS.translation().z());
  dGeomSetOffsetRotation(g, m);
}

void placeStatic(dGeomID g, const Eigen::Isometry3d& X) {
  dMatrix3 m;
  toOde(X.linear(), m);
  dGeomSetPosition(g, X.translation().x(), X.translation().y(), X.translation().z());
  dGeomSetRotation(g, m);
}

// a geom's role: the slot it belongs to (arm links, pads, base), the table or the object
constexpr std::intptr_t kTableTag = -1, kObjectTag = -2;
std::intptr_t tagOf(dGeomID g) { return reinterpret_cast<std::intptr_t>(dGeomGetData(g)); }
void setTag(dGeomID g, std::intptr_t t) { dGeomSetData(g, reinterpret_cast<void*>(t)); }

// the convex hull of a mesh's vertices as triangles, outward facing
struct HullMesh {
  std::vector<dReal> vertices;  // x, y, z per vertex
  std::vector<dTriIndex> indices;
};

HullMesh convexHull(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> flat;
  flat.reserve(3 * points.size());
  for (const Eigen::Vector3d& p : points) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer hc;
  hc.compute(flat.data(), int(3 * sizeof(double)), int(points.size()), 0, 0);
  HullMesh h;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int i = 0; i < hc.vertices.size(); ++i) {
    const btVector3& v = hc.vertices[i];
    h.vertices.insert(h.vertices.end(), {dReal(v.x()), dReal(v.y()), dReal(v.z())});
    centre += Eigen::Vector3d(double(v.x()), double(v.y()), double(v.z()));
  }
  if (hc.vertices.size() > 0) centre /= double(hc.vertices.size());
  auto vertex = [&](int i) { return Eigen::Vector3d(h.vertices[3 * i], h.vertices[3 * i + 1], h.vertices[3 * i + 2]); };
  for (int f = 0; f < hc.faces.size(); ++f) {
    std::vector<int> loop;
    const btConvexHullComputer::Edge* start = &hc.edges[hc.faces[f]];
    const btConvexHullComputer::Edge* e = start;
    do {
      loop.push_back(e->getSourceVertex());
      e = e->getNextEdgeOfFace();
    } while (e != start && loop.size() < 1000);
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      int a = loop[0], b = loop[k], c = loop[k + 1];
      const Eigen::Vector3d nrm = (vertex(b) - vertex(a)).cross(vertex(c) - vertex(a));
      if (nrm.dot(vertex(a) - centre) < 0) std::swap(b, c);  // ODE wants counter-clockwise seen from outside
      h.indices.insert(h.indices.end(), {dTriIndex(a), dTriIndex(b), dTriIndex(c)});
    }
  }
  return h;
}

class OdeArmBackend final : public ArmBackend {
 public:
  explicit OdeArmBackend(const ArmModel& model) : m_(model) {
    initOdeForThread();
    const kinematics::ChainModel& chain = m_.robot.chain;
    for (int j = 0; j < m_.n; ++j) {
      const kinematics::Joint& jt = chain.joints[static_cast<std::size_t>(j)];
      if (jt.type == kinematics::JointType::Revolute && (m_.lower[j] < -M_PI || m_.upper[j] > M_PI))
        throw std::invalid_argument("arm world (ode): joint " + m_.joint_names[static_cast<std::size_t>(j)] + " has limits [" +
                                    std::to_string(m_.lower[j]) + ", " + std::to_string(m_.upper[j]) +
                                    "] beyond ODE's hinge angle range [-pi, pi]");
    }
    // the first chain link of every joint: its pose gives the joint frame
    first_link_.assign(static_cast<std::size_t>(m_.n), -1);
    for (int l = 0; l < static_cast<int>(chain.links.size()); ++l) {
      const int j = chain.links[static_cast<std::size_t>(l)].joint;
      if (j >= 0 && first_link_[static_cast<std::size_t>(j)] < 0) first_link_[static_cast<std::size_t>(j)] = l;
    }
    for (int j = 0; j < m_.n; ++j)
      if (first_link_[static_cast<std::size_t>(j)] < 0)
        throw std::invalid_argument("arm world (ode): joint " + m_.joint_names[static_cast<std::size_t>(j)] + " moves no link");
    // the meshes' hulls, once
    hulls_.resize(m_.robot.collision.shapes.size());
    for (std::size_t i = 0; i < hulls_.size(); ++i)
      if (m_.robot.collision.shapes[i].kind == kinematics::ShapeKind::Mesh) hulls_[i] = convexHull(m_.robot.collision.shapes[i].vertices_S);
  }

  ~OdeArmBackend() override { destroy(); }
  OdeArmBackend(const OdeArmBackend&) = delete;
  OdeArmBackend& operator=(const OdeArmBackend&) = delete;

  void build(const core::ObjectSpec& object, const Eigen::Isometry3d& X_WO, const Eigen::VectorXd& q) override {
    destroy();
    initOdeForThread();  // the thread that builds the world steps it (ODE's collision data is per thread)
    const EngineSettings& e = m_.settings.engine;
    world_ = detail::createOdeWorld(e, threading_);
    space_ = dSimpleSpaceCreate(nullptr);
    dSpaceSetCleanup(space_, 1);
    contacts_ = dJointGroupCreate(0);
    contact_buf_.resize(static_cast<std::size_t>(std::max(1, e.ode_max_contacts)));
    object_friction_ = object.friction;

    // the table top: the configured table, top at z = 0
    const core::TableConfig& t = m_.table;
    table_ = dCreateBox(space_, t.size_x_m, t.size_y_m, t.thickness_m);
    dGeomSetPosition(table_, 0.5 * t.size_x_m, 0.5 * t.size_y_m, -0.5 * t.thickness_m);
    dGeomSetCategoryBits(table_, kCatTable);
    dGeomSetCollideBits(table_, kCatObject | kCatArm);
    setTag(table_, kTableTag);

    // the object, at rest
    object_body_ = dBodyCreate(world_);
    dMass mo;
    dMassSetBoxTotal(&mo, object.mass_kg, object.dims.x, object.dims.y, object.dims.z);
    dBodySetMass(object_body_, &mo);
    object_geom_ = dCreateBox(space_, object.dims.x, object.dims.y, object.dims.z);
    dGeomSetBody(object_geom_, object_body_);
    dGeomSetCategoryBits(object_geom_, kCatObject);
    dGeomSetCollideBits(object_geom_, kCatTable | kCatArm);
    setTag(object_geom_, kObjectTag);
    place(object_body_, X_WO);

    // the arm: a body per moving joint at its centre of mass, placed at q = 0 to set the joints up
    const int n = m_.n;
    const kinematics::ChainModel& chain = m_.robot.chain;
    bodies_.assign(static_cast<std::size_t>(n), nullptr);
    joints_.assign(static_cast<std::size_t>(n), nullptr);
    feedback_.assign(static_cast<std::size_t>(n + 1), dJointFeedback{});
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const std::vector<Eigen::Isometry3d> X0 = bodyPoses(zero);
    for (int j = 0; j < n; ++j) {
      const BodyFrame& f = m_.frames[static_cast<std::size_t>(j)];
      dBodyID b = dBodyCreate(world_);
      dMass mb;
      dMassSetParameters(&mb, f.mass, 0, 0, 0, f.principal.x(), f.principal.y(), f.principal.z(), 0, 0, 0);
      dBodySetMass(b, &mb);
      dBodySetGyroscopicMode(b, 1);
      place(b, X0[static_cast<std::size_t>(j)]);
      bodies_[static_cast<std::size_t>(j)] = b;
    }
    const GripperSpec& g = m_.settings.gripper;
    const Eigen::Vector3d pad_half(0.5 * g.pad_thickness_m, 0.5 * g.pad_length_m, 0.5 * g.pad_depth_m);
    const Eigen::Vector3d pad_inertia = boxInertia(g.pad_mass_kg, pad_half);
    auto padBody = [&]() {
      dBodyID b = dBodyCreate(world_);
      dMass mp;
      dMassSetParameters(&mp, g.pad_mass_kg, 0, 0, 0, pad_inertia.x(), pad_inertia.y(), pad_inertia.z(), 0, 0, 0);
      dBodySetMass(b, &mp);
      return b;
    };
    thumb_ = padBody();
    finger_ = padBody();
    place(thumb_, X0[static_cast<std::size_t>(n)]);
    place(finger_, X0[static_cast<std::size_t>(n + 1)]);

    // joints at the joint frames of q = 0
    kinematics::ChainData data(chain);
    kinematics::forwardKinematics(chain, data, zero);
    for (int j = 0; j < n; ++j) {
      const kinematics::Joint& jt = chain.joints[static_cast<std::size_t>(j)];
      const Eigen::Isometry3d X_WJ = jointFrame(data, j);
      const Eigen::Vector3d p = X_WJ.translation(), a = X_WJ.linear() * jt.axis;
      dBodyID child = bodies_[static_cast<std::size_t>(j)];
      dBodyID parent = j == 0 ? nullptr : bodies_[static_cast<std::size_t>(j - 1)];
      dJointID jj;
      if (jt.type == kinematics::JointType::Revolute) {
        jj = dJointCreateHinge(world_, nullptr);
        dJointAttach(jj, child, parent);
        dJointSetHingeAnchor(jj, p.x(), p.y(), p.z());
        dJointSetHingeAxis(jj, a.x(), a.y(), a.z());
        dJointSetHingeParam(jj, dParamLoStop, m_.lower[j]);
        dJointSetHingeParam(jj, dParamHiStop, m_.upper[j]);
        dJointSetHingeParam(jj, dParamFMax, m_.elimit[j]);
        dJointSetHingeParam(jj, dParamFudgeFactor, m_.settings.ode_stop_fudge_factor);
      } else {
        jj = dJointCreateSlider(world_, nullptr);
        dJointAttach(jj, child, parent);
        dJointSetSliderAxis(jj, a.x(), a.y(), a.z());
        dJointSetSliderParam(jj, dParamLoStop, m_.lower[j]);
        dJointSetSliderParam(jj, dParamHiStop, m_.upper[j]);
        dJointSetSliderParam(jj, dParamFMax, m_.elimit[j]);
        dJointSetSliderParam(jj, dParamFudgeFactor, m_.settings.ode_stop_fudge_factor);
      }
      dJointSetFeedback(jj, &feedback_[static_cast<std::size_t>(j)]);
      joints_[static_cast<std::size_t>(j)] = jj;
    }
    dBodyID hand = bodies_.back();
    thumb_joint_ = dJointCreateFixed(world_, nullptr);
    dJointAttach(thumb_joint_, thumb_, hand);
    dJointSetFixed(thumb_joint_);
    const Eigen::Vector3d x_G = X0[static_cast<std::size_t>(n)].linear().col(0);  // the pads share G's axes
    finger_joint_ = dJointCreateSlider(world_, nullptr);
    dJointAttach(finger_joint_, finger_, hand);
    dJointSetSliderAxis(finger_joint_, -x_G.x(), -x_G.y(), -x_G.z());  // position 0 at max_width_m
    dJointSetSliderParam(finger_joint_, dParamLoStop, g.min_width_m - g.max_width_m);
    dJointSetSliderParam(finger_joint_, dParamHiStop, 0);
    dJointSetSliderParam(finger_joint_, dParamFMax, g.max_force_n);
    dJointSetSliderParam(finger_joint_, dParamFudgeFactor, m_.settings.ode_stop_fudge_factor);
    dJointSetFeedback(finger_joint_, &feedback_[static_cast<std::size_t>(n)]);

    // geoms: the collision shapes per link, the base's (static), the pads
    for (int j = 0; j < n; ++j)
      addLinkGeoms(j, bodies_[static_cast<std::size_t>(j)], m_.frames[static_cast<std::size_t>(j)].X_JC.inverse());
    addLinkGeoms(m_.baseSlot(), nullptr, Eigen::Isometry3d::Identity());
    addPad(m_.thumbSlot(), thumb_, pad_half);
    addPad(m_.fingerSlot(), finger_, pad_half);

    // the reset posture
    placeArm(q, g.max_width_m);
  }

  StepReport step(const ArmTargets& t) override {
    const ArmDriveSettings& d = m_.settings.drive;
    const double dt = m_.dt;
    for (int j = 0; j < m_.n; ++j) {
      const double q = jointPos(j), v = jointVel(j);
      const double target = std::clamp(d.kp * (t.q[j] - q) / dt + v + d.kd * (t.v[j] - v), -m_.vlimit[j], m_.vlimit[j]);
      setParam(joints_[static_cast<std::size_t>(j)], dParamVel, target);
    }
    {
      const GripperSpec& g = m_.settings.gripper;
      const double w = jointPos(m_.fingerSlot()), v = jointVel(m_.fingerSlot());
      const double target = std::clamp(d.kp * (t.finger_width_m - w) / dt + v + d.kd * (0 - v), -g.speed_m_s, g.speed_m_s);
      dJointSetSliderParam(finger_joint_, dParamVel, target);
      dJointSetSliderParam(finger_joint_, dParamFMax, t.finger_force_n);
    }
    report_ = StepReport{};
    dSpaceCollide(space_, this, &OdeArmBackend::nearCallback);
    dWorldStep(world_, dt);
    dJointGroupEmpty(contacts_);
    endStops(report_);
    return report_;
  }

  double jointPos(int j) const override {
    if (j == m_.fingerSlot()) return m_.settings.gripper.max_width_m + dJointGetSliderPosition(finger_joint_);
    dJointID jj = joints_[static_cast<std::size_t>(j)];
    return dJointGetType(jj) == dJointTypeHinge ? dJointGetHingeAngle(jj) : dJointGetSliderPosition(jj);
  }
  double jointVel(int j) const override {
    if (j == m_.fingerSlot()) return dJointGetSliderPositionRate(finger_joint_);
    dJointID jj = joints_[static_cast<std::size_t>(j)];
    return dJointGetType(jj) == dJointTypeHinge ? dJointGetHingeAngleRate(jj) : dJointGetSliderPositionRate(jj);
  }
  // the joint's force on the child along its axis (the drive's and the stops'): ODE's feedback
  // gives the constraint force and torque on the child at its centre of mass; about the anchor the
  // hinge's point rows add nothing along the axis
  double jointEffort(int j) const override {
    const bool finger = j == m_.fingerSlot();
    dJointID jj = finger ? finger_joint_ : joints_[static_cast<std::size_t>(j)];
    const dJointFeedback& fb = feedback_[static_cast<std::size_t>(finger ? m_.n : j)];
    const Eigen::Vector3d f(fb.f1[0], fb.f1[1], fb.f1[2]), tq(fb.t1[0], fb.t1[1], fb.t1[2]);
    dVector3 a;
    if (dJointGetType(jj) == dJointTypeHinge) {
      dJointGetHingeAxis(jj, a);
      dVector3 anchor;
      dJointGetHingeAnchor(jj, anchor);
      const dReal* c = dBodyGetPosition(dJointGetBody(jj, 0));
      const Eigen::Vector3d r(c[0] - anchor[0], c[1] - anchor[1], c[2] - anchor[2]);
      return Eigen::Vector3d(a[0], a[1], a[2]).dot(tq + r.cross(f));
    }
    dJointGetSliderAxis(jj, a);
    return Eigen::Vector3d(a[0], a[1], a[2]).dot(f);
  }
  Eigen::Isometry3d objectPose() const override { return poseOf(object_body_); }
  Eigen::Vector3d objectLinearVelocity() const override {
    const dReal* v = dBodyGetLinearVel(object_body_);
    return {v[0], v[1], v[2]};
  }
  Eigen::Vector3d objectAngularVelocity() const override {
    const dReal* v = dBodyGetAngularVel(object_body_);
    return {v[0], v[1], v[2]};
  }
  void removeObject() override {
    dBodyDisable(object_body_);
    dGeomDisable(object_geom_);
  }
  Eigen::Isometry3d bodyPose(int j) override { return poseOf(bodies_[static_cast<std::size_t>(j)]); }

 private:
  // pose in W of the moving joint frame of joint j (FK data of some q)
  Eigen::Isometry3d jointFrame(const kinematics::ChainData& data, int j) const {
    const int l = first_link_[static_cast<std::size_t>(j)];
    const kinematics::LinkFrame& lf = m_.robot.chain.links[static_cast<std::size_t>(l)];
    return m_.X_W_B * kinematics::linkPose(m_.robot.chain, data, l) * lf.X_joint_link.inverse();
  }

  // the bodies' poses at posture q: the n links' body frames, then the thumb and finger pads
  // (the finger at width max_width_m)
  std::vector<Eigen::Isometry3d> bodyPoses(const Eigen::VectorXd& q, double width = -1) const {
    const GripperSpec& g = m_.settings.gripper;
    if (width < 0) width = g.max_width_m;
    kinematics::ChainData data(m_.robot.chain);
    kinematics::forwardKinematics(m_.robot.chain, data, q);
    std::vector<Eigen::Isometry3d> X(static_cast<std::size_t>(m_.n + 2));
    for (int j = 0; j < m_.n; ++j) X[static_cast<std::size_t>(j)] = jointFrame(data, j) * m_.frames[static_cast<std::size_t>(j)].X_JC;
    const Eigen::Isometry3d X_WG = X[static_cast<std::size_t>(m_.n - 1)] * m_.X_Clast_G;
    Eigen::Isometry3d X_GT = Eigen::Isometry3d::Identity(), X_GF = Eigen::Isometry3d::Identity();
    X_GT.translation() = Eigen::Vector3d(0.5 * g.pad_thickness_m, g.pad_offset_y_m, 0);
    X_GF.translation() = Eigen::Vector3d(-width - 0.5 * g.pad_thickness_m, g.pad_offset_y_m, 0);
    X[static_cast<std::size_t>(m_.n)] = X_WG * X_GT;
    X[static_cast<std::size_t>(m_.n + 1)] = X_WG * X_GF;
    return X;
  }

  // every arm body to posture q and the finger to `width`, at rest
  void placeArm(const Eigen::VectorXd& q, double width) {
    const std::vector<Eigen::Isometry3d> X = bodyPoses(q, width);
    for (int j = 0; j < m_.n + 2; ++j) {
      dBodyID b = j < m_.n ? bodies_[static_cast<std::size_t>(j)] : (j == m_.n ? thumb_ : finger_);
      place(b, X[static_cast<std::size_t>(j)]);
      dBodySetLinearVel(b, 0, 0, 0);
      dBodySetAngularVel(b, 0, 0, 0);
    }
  }

  void setParam(dJointID j, int param, double v) {
    if (dJointGetType(j) == dJointTypeHinge)
      dJointSetHingeParam(j, param, v);
    else
      dJointSetSliderParam(j, param, v);
  }

  void tagArmGeom(dGeomID g, int slot) {
    dGeomSetCategoryBits(g, kCatArm);
    dGeomSetCollideBits(g, kCatTable | kCatObject);
    setTag(g, slot);
  }

  // the collision shapes of slot `slot` on body b (null: static, the base at X_W_B), in body frame
  // C (X_CJ: the joint frame in C)
  void addLinkGeoms(int slot, dBodyID b, const Eigen::Isometry3d& X_CJ) {
    for (int si : m_.shapes_of[static_cast<std::size_t>(slot)]) {
      const kinematics::LinkShape& sh = m_.robot.collision.shapes[static_cast<std::size_t>(si)];
      const kinematics::LinkFrame& lf = m_.robot.chain.links[static_cast<std::size_t>(sh.link_index)];
      const Eigen::Isometry3d X_CS = X_CJ * lf.X_joint_link * sh.X_L_S;
      dGeomID g = nullptr;
      switch (sh.kind) {
        case kinematics::ShapeKind::Box:
          g = dCreateBox(space_, sh.size.x(), sh.size.y(), sh.size.z());
          break;
        case kinematics::ShapeKind::Cylinder:
          g = dCreateCylinder(space_, sh.size.x(), sh.size.y());
          break;
        case kinematics::ShapeKind::Sphere:
          g = dCreateSphere(space_, sh.size.x());
          break;
        case kinematics::ShapeKind::Capsule:
          g = dCreateCapsule(space_, sh.size.x(), sh.size.y());
          break;
        case kinematics::ShapeKind::Mesh: {
          const HullMesh& h = hulls_[static_cast<std::size_t>(si)];
          if (h.indices.empty()) continue;
          dTriMeshDataID data = dGeomTriMeshDataCreate();
          dGeomTriMeshDataBuildDouble(data, h.vertices.data(), 3 * sizeof(dReal), int(h.vertices.size() / 3), h.indices.data(),
                                      int(h.indices.size()), 3 * sizeof(dTriIndex));
          mesh_data_.push_back(data);
          g = dCreateTriMesh(space_, data, nullptr, nullptr, nullptr);
          break;
        }
      }
      tagArmGeom(g, slot);
      if (b) {
        dGeomSetBody(g, b);
        setOffset(g, X_CS);
      } else {
        placeStatic(g, m_.X_W_B * X_CS);
      }
    }
  }

  void addPad(int slot, dBodyID b, const Eigen::Vector3d& half) {
    dGeomID g = dCreateBox(space_, 2 * half.x(), 2 * half.y(), 2 * half.z());
    tagArmGeom(g, slot);
    dGeomSetBody(g, b);
  }

  double frictionOf(std::intptr_t tag) const {
    if (tag == kTableTag) return m_.settings.table_friction;
    if (tag == kObjectTag) return object_friction_;
    if (tag == m_.thumbSlot() || tag == m_.fingerSlot()) return m_.settings.gripper.pad_friction;
    return m_.settings.arm_friction;
  }

  static void nearCallback(void* self, dGeomID a, dGeomID b) { static_cast<OdeArmBackend*>(self)->collide(a, b); }

  void collide(dGeomID a, dGeomID b) {
    if (!dGeomGetBody(a) && !dGeomGetBody(b)) return;  // the base's shapes and the table: both static
    std::intptr_t ta = tagOf(a), tb = tagOf(b);
    // the object second (ODE 0.16's box-box test misses some table contacts the other way round,
    // ode_scene.cpp), else the table second
    if (ta == kObjectTag || (ta == kTableTag && tb != kObjectTag)) {
      std::swap(a, b);
      std::swap(ta, tb);
    }
    const int count = dCollide(a, b, int(contact_buf_.size()), &contact_buf_[0].geom, sizeof(dContact));
    if (count <= 0) return;
    if (ta >= 0) {
      const std::uint64_t bit = std::uint64_t{1} << ta;
      if (tb == kObjectTag) report_.object_mask |= bit;
      if (tb == kTableTag) report_.table_mask |= bit;
    }
    const double mu = frictionOf(ta) * frictionOf(tb);
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    for (int k = 0; k < count; ++k) {
      dContact& c = contact_buf_[static_cast<std::size_t>(k)];
      c.surface.mode = dContactApprox1 | dContactFDir1;
      c.surface.mu = mu;
      c.surface.bounce = 0;
      frictionDirection(ba, bb, object_body_, c.geom, c.fdir1);
      dJointID j = dJointCreateContact(world_, contacts_, &c);
      dJointAttach(j, ba, bb);
    }
  }

  // a joint the stops left more than kEndStopSlack out is put back on its limit: every body to
  // the clamped posture, keeping their velocities but the offending joints' (the finger: its
  // width range)
  void endStops(StepReport& r) {
    Eigen::VectorXd q(m_.n);
    bool out = false;
    for (int j = 0; j < m_.n; ++j) {
      q[j] = jointPos(j);
      const double over = std::max(m_.lo(j) - q[j], q[j] - m_.hi(j));
      r.limit_excess = std::max(r.limit_excess, over);
      if (over > kEndStopSlack) {
        q[j] = std::clamp(q[j], m_.lo(j), m_.hi(j));
        ++r.end_stops;
        out = true;
      }
    }
    const int f = m_.fingerSlot();
    const double width = jointPos(f);
    const double wc = std::clamp(width, m_.lo(f), m_.hi(f));
    if (std::abs(wc - width) > kEndStopSlack) out = true;
    if (!out) return;
    const std::vector<Eigen::Isometry3d> X = bodyPoses(q, wc);
    for (int j = 0; j < m_.n + 2; ++j) {
      dBodyID b = j < m_.n ? bodies_[static_cast<std::size_t>(j)] : (j == m_.n ? thumb_ : finger_);
      place(b, X[static_cast<std::size_t>(j)]);
    }
  }

  void destroy() {
    if (!world_) return;
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);  // and its geoms
    for (dTriMeshDataID d : mesh_data_) dGeomTriMeshDataDestroy(d);
    mesh_data_.clear();
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dWorldDestroy(world_);  // and the bodies and joints
    dThreadingFreeImplementation(threading_);
    world_ = nullptr;
  }

  const ArmModel& m_;
  std::vector<int> first_link_;
  std::vector<HullMesh> hulls_;
  double object_friction_ = 0.5;
  dWorldID world_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID table_ = nullptr, object_geom_ = nullptr;
  dBodyID object_body_ = nullptr, thumb_ = nullptr, finger_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<dJointID> joints_;
  dJointID thumb_joint_ = nullptr, finger_joint_ = nullptr;
  std::vector<dJointFeedback> feedback_;
  std::vector<dTriMeshDataID> mesh_data_;
  std::vector<dContact> contact_buf_;
  StepReport report_;
};

}  // namespace

std::unique_ptr<ArmBackend> makeOdeArmBackend(const ArmModel& model) { return std::make_unique<OdeArmBackend>(model); }

}  // namespace pushgrasp::physics::detail
