// The arm world (arm_world.hpp) without its engine: the model built from the URDF, command
// checks, trajectory interpolation, tracking, the gripper's state machine, the camera and the
// contact report. The engines are backends (arm_backend.hpp): bullet/bullet_arm_world.cpp
// (btMultiBody) and ode/ode_arm_world.cpp (ODE bodies and joints).

#include "arm_backend.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/trials.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::physics {
namespace detail {
namespace {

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

}  // namespace

Eigen::Vector3d boxInertia(double m, const Eigen::Vector3d& half) {
  const Eigen::Vector3d s = 2 * half;
  return {m / 12 * (s.y() * s.y() + s.z() * s.z()), m / 12 * (s.x() * s.x() + s.z() * s.z()),
          m / 12 * (s.x() * s.x() + s.y() * s.y())};
}

ArmModel buildArmModel(const kinematics::Robot& robot, const core::TableConfig& table, const ArmWorldSettings& settings) {
  ArmModel a;
  a.robot = robot;
  a.table = table;
  a.settings = settings;
  int& n = a.n;
  Eigen::VectorXd &lower = a.lower, &upper = a.upper, &vlimit = a.vlimit, &elimit = a.elimit;
  std::vector<std::string>& joint_names = a.joint_names;
  std::vector<BodyFrame>& frames = a.frames;
  std::vector<std::string>& link_names = a.link_names;
  std::vector<std::vector<int>>& shapes_of = a.shapes_of;
  const kinematics::ChainModel& chain = robot.chain;
  n = chain.dof();
  if (n < 1 || n > 60) throw std::invalid_argument("arm world: the chain has " + std::to_string(n) + " moving joints (1..60)");
  a.dt = settings.engine.timestep_s;
  a.X_W_B = robot.X_W_B;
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
    const std::size_t slot = static_cast<std::size_t>(lf.joint < 0 ? a.baseSlot() : lf.joint);
    if (link_names[slot].empty()) link_names[slot] = lf.name;
  }
  link_names[static_cast<std::size_t>(a.thumbSlot())] = kThumbPadLink;
  link_names[static_cast<std::size_t>(a.fingerSlot())] = kFingerPadLink;
  shapes_of.assign(static_cast<std::size_t>(n + 3), {});
  const std::vector<bool> built = builtShapes(robot, settings.gripper);
  for (int li = 0; li < static_cast<int>(chain.links.size()); ++li) {
    const int j = chain.links[static_cast<std::size_t>(li)].joint;
    for (const kinematics::LinkShape* sh : robot.collision.shapesOf(li)) {
      const std::size_t si = static_cast<std::size_t>(sh - robot.collision.shapes.data());
      if (built[si]) shapes_of[static_cast<std::size_t>(j < 0 ? a.baseSlot() : j)].push_back(static_cast<int>(si));
    }
  }
  // tool frame in the last link's body frame: X_C_J * X_J_T * X_T_G
  a.X_Clast_G = frames.back().X_JC.inverse() * chain.X_last_tip * chain.X_tip_tool;
  const GripperSpec& g = settings.gripper;
  if (g.min_width_m >= g.max_width_m) throw std::invalid_argument("arm world: gripper min_width_m must be below max_width_m");
  return a;
}


}  // namespace detail

namespace {

constexpr double kHalfYawBinRad = M_PI / 12 + 1e-12;  // half of a 30 deg yaw step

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
  detail::ArmModel m;
  kinematics::Robot& robot = m.robot;
  core::TableConfig& table = m.table;
  ArmWorldSettings& settings = m.settings;
  const int& n = m.n;
  const Eigen::VectorXd &lower = m.lower, &upper = m.upper, &vlimit = m.vlimit, &elimit = m.elimit;
  const std::vector<std::string>& joint_names = m.joint_names;
  const std::vector<std::string>& link_names = m.link_names;
  const Eigen::Isometry3d& X_W_B = m.X_W_B;
  const double& dt = m.dt;
  core::ObjectSpec object;
  std::uint64_t seed = 1;
  Engine engine = Engine::Bullet;
  std::unique_ptr<detail::ArmBackend> w;  // the engine (rebuilt at every reset)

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
  // end stops: steps that put a joint back on a limit, the largest excess seen
  std::int64_t end_stops = 0;
  double max_limit_excess = 0;
  std::int64_t contact_steps = 0;  // steps with an arm link or pad in contact
  // camera
  std::int64_t frame = 0;
  ObjectObservation seen;

  Impl(const kinematics::Robot& r, const core::TableConfig& t, const core::ObjectSpec& o, const ArmWorldSettings& s,
       std::uint64_t sd, Engine e)
      : m(detail::buildArmModel(r, t, s)), object(o), seed(sd), engine(e), fk(m.robot.chain) {
    if (engine == Engine::Bullet)
      w = detail::makeBulletArmBackend(m);
    else
      w = detail::makeOdeArmBackend(m);
  }

  int thumbLink() const { return m.thumbSlot(); }
  int fingerLink() const { return m.fingerSlot(); }

  // -------------------------------------------------------------------------------------------
  Eigen::VectorXd measuredQ() const {
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j) q[j] = w->jointPos(j);
    return q;
  }
  Eigen::VectorXd measuredQdot() const {
    Eigen::VectorXd v(n);
    for (int j = 0; j < n; ++j) v[j] = w->jointVel(j);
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
  void reset(const core::ObjectSpec& obj, const core::ObjectPose& pose, const Eigen::VectorXd& q_in, std::uint64_t sd,
             double yaw_offset_rad) {
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || pose.ori < 0 || pose.ori >= 72)
      throw std::invalid_argument("arm world reset: pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) + ", " +
                                  std::to_string(pose.ori) + ") is not a pose");
    if (pose.x < 0 || pose.y < 0 || pose.x > table.size_x_m || pose.y > table.size_y_m)
      throw std::invalid_argument("arm world reset: pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) +
                                  ") is off the table");
    if (!(std::abs(yaw_offset_rad) <= kHalfYawBinRad))
      throw std::invalid_argument("arm world reset: yaw offset " + std::to_string(yaw_offset_rad) +
                                  " rad is not within +-15 deg of the orientation's yaw");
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
    contact_steps = 0;
    object_mask = table_mask = 0;
    thumb_on = finger_on = false;
    Eigen::Isometry3d X_WO = core::objectInWorld(pose, object.dims);
    if (yaw_offset_rad != 0) X_WO.linear() = Eigen::AngleAxisd(yaw_offset_rad, Eigen::Vector3d::UnitZ()) * X_WO.linear();
    X_WO.translation().z() += 1e-4;
    w->build(object, X_WO, q);
    frame = 0;
    takeFrame();
  }

  Eigen::VectorXd homePosture() const {
    if (!robot.home_seeds.empty() && robot.home_seeds.front().size() == n) return robot.home_seeds.front();
    return robot.chain.midLimits();
  }

  detail::ArmTargets targets() const {
    detail::ArmTargets t;
    desired(time - accepted_at, t.q, t.v);
    t.finger_width_m = grip.target_width_m;
    t.finger_force_n = grip_force_limit;
    return t;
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

  Eigen::Isometry3d objectPose() const { return w->objectPose(); }

  bool onTable() const {
    const Eigen::Vector3d p = objectPose().translation();
    return !fallen && p.z() > -0.005 && p.x() >= 0 && p.y() >= 0 && p.x() <= table.size_x_m && p.y() <= table.size_y_m;
  }

  bool objectAtRest() const {
    if (fallen) return true;
    return w->objectLinearVelocity().norm() < settings.rest_linear_m_s &&
           w->objectAngularVelocity().norm() < settings.rest_angular_rad_s;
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

  void step() {
    const detail::StepReport r = w->step(targets());
    ++steps;
    time = double(steps) * dt;
    max_limit_excess = std::max(max_limit_excess, r.limit_excess);
    end_stops += r.end_stops;
    if (r.arm_contact || r.object_mask != 0 || r.table_mask != 0) ++contact_steps;
    object_mask |= r.object_mask;
    cmd_object_mask |= r.object_mask;
    table_mask |= r.table_mask;
    cmd_table_mask |= r.table_mask;
    thumb_on = (r.object_mask >> thumbLink() & 1u) != 0;
    finger_on = (r.object_mask >> fingerLink() & 1u) != 0;
    // the object fell below the table top: take it out (it would fall for ever)
    if (!fallen && objectPose().translation().z() < -0.05) {
      fallen = true;
      w->removeObject();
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
    const double width = w->jointPos(fingerLink());
    const double speed = w->jointVel(fingerLink());
    grip.time_s = time;
    grip.width_m = width;
    grip.velocity_m_s = speed;
    grip.force_n = -w->jointEffort(fingerLink());  // closing positive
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
    grip_deadline = time + std::abs(w->jointPos(fingerLink()) - target) / g.speed_m_s +
                    settings.drive.settle_timeout_s;
    gripping = true;
    return {};
  }
};

// ---------------------------------------------------------------------------------------------

ArmWorld::ArmWorld(const kinematics::Robot& robot, const core::TableConfig& table, const core::ObjectSpec& object,
                   const ArmWorldSettings& settings, std::uint64_t seed, Engine engine)
    : impl_(std::make_unique<Impl>(robot, table, object, settings, seed, engine)) {
  const core::ObjectPose centre{0.5 * table.size_x_m, 0.5 * table.size_y_m, 0};
  impl_->reset(object, centre, Eigen::VectorXd(), seed, 0.0);
}

ArmWorld::~ArmWorld() = default;

void ArmWorld::reset(const core::ObjectSpec& object, const core::ObjectPose& pose, const Eigen::VectorXd& q,
                     std::uint64_t seed, double yaw_offset_rad) {
  impl_->reset(object, pose, q, seed, yaw_offset_rad);
}
void ArmWorld::reset(const core::ObjectPose& pose, const Eigen::VectorXd& q) {
  impl_->reset(impl_->object, pose, q, impl_->seed, 0.0);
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
  s.engine = engineName(d.engine);
  s.time_s = d.time;
  s.q = d.measuredQ();
  s.qdot = d.measuredQdot();
  s.effort.resize(d.n);
  for (int j = 0; j < d.n; ++j) s.effort[j] = d.w->jointEffort(j);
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
std::int64_t ArmWorld::contactSteps() const { return impl_->contact_steps; }
ContactReport ArmWorld::contacts() const { return impl_->report(impl_->object_mask, impl_->table_mask); }
void ArmWorld::clearContacts() { impl_->object_mask = impl_->table_mask = 0; }
Eigen::Isometry3d ArmWorld::linkPose(int link) const {
  Impl& d = *impl_;
  if (link < 0 || link >= static_cast<int>(d.robot.chain.links.size()))
    throw std::invalid_argument("arm world: no link " + std::to_string(link));
  const kinematics::LinkFrame& lf = d.robot.chain.links[static_cast<std::size_t>(link)];
  if (lf.joint < 0) return d.X_W_B * lf.X_joint_link;
  return d.w->bodyPose(lf.joint) * d.m.frames[static_cast<std::size_t>(lf.joint)].X_JC.inverse() * lf.X_joint_link;
}
const ArmWorldSettings& ArmWorld::settings() const { return impl_->settings; }
const core::ObjectSpec& ArmWorld::object() const { return impl_->object; }

}  // namespace pushgrasp::physics
