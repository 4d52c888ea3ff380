#include "pushgrasp/physics/trials.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pushgrasp::physics {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

const core::Part& partOf(const std::vector<core::Part>& parts, int part) {
  if (part < 0 || part >= int(parts.size()))
    throw std::invalid_argument("trial: part " + std::to_string(part) + " out of range 0.." +
                                std::to_string(int(parts.size()) - 1));
  return parts[std::size_t(part)];
}

// the object resting at the origin of W in orientation ori
Eigen::Isometry3d restingPose(const core::ObjectDims& dims, int ori) {
  return core::objectInWorld(core::ObjectPose{0, 0, ori}, dims);
}

}  // namespace

std::mt19937_64 trialRng(std::uint64_t seed, std::uint64_t index) {
  return std::mt19937_64(splitmix64(splitmix64(seed) ^ (index * 0xd1b54a32d192ed03ULL + 1)));
}

double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

PushTrial centredPushTrial(const core::Part& part, int ori) {
  PushTrial t;
  t.ori = ori;
  t.part = part.index;
  t.direction_O = -part.normal;
  return t;
}

PushTrial samplePushTrial(const core::Part& part, int ori, const PushSettings& s, std::mt19937_64& rng) {
  PushTrial t = centredPushTrial(part, ori);
  // offset: uniform in a square, kept 1 mm inside the part
  const double sx = std::min(s.offset_max_m, std::max(0.0, part.width / 2 - 0.001));
  const double sy = std::min(s.offset_max_m, std::max(0.0, part.height / 2 - 0.001));
  const double ux = uniform01(rng), uy = uniform01(rng);
  t.offset_m = Eigen::Vector2d((2 * ux - 1) * sx, (2 * uy - 1) * sy);
  // direction: uniform on the spherical cap of half-angle tilt_cone about -normal
  const double cone = s.tilt_cone_deg * kPi / 180;
  const double uc = uniform01(rng), up = uniform01(rng);
  const double cos_t = 1 - uc * (1 - std::cos(cone));
  const double sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
  const double phi = 2 * kPi * up;
  t.direction_O = (-part.normal * cos_t + sin_t * (std::cos(phi) * part.right + std::sin(phi) * part.up)).normalized();
  return t;
}

PushResult runPushTrial(Scene& scene, const core::ObjectDims& dims, const std::vector<core::Part>& parts,
                        const PushTrial& trial, const PushSettings& s, double push_length_m) {
  const core::Part& part = partOf(parts, trial.part);
  PushResult res;
  const Eigen::Isometry3d X_WO = restingPose(dims, trial.ori);
  res.X_WO_start = X_WO;
  scene.reset(X_WO);

  // pusher just off the contact point, then moved along the direction by gap + push length
  const Eigen::Matrix3d& R = X_WO.linear();
  const Eigen::Vector3d p_O = part.center + trial.offset_m.x() * part.right + trial.offset_m.y() * part.up;
  const Eigen::Vector3d p_W = X_WO * p_O;
  const Eigen::Vector3d n_W = R * part.normal;
  const Eigen::Vector3d d_W = (R * trial.direction_O).normalized();
  const double cos_t = std::max(0.2, -d_W.dot(n_W));
  const Eigen::Vector3d start = p_W + n_W * (s.pusher_radius_m + s.contact_gap_m);
  const double travel = s.contact_gap_m / cos_t + push_length_m;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() = start;
  scene.enable(Body::Pusher, X_WP);

  const double dt = scene.timestep();
  const double duration = travel / s.speed_m_s;
  const int push_steps = int(std::ceil(duration / dt));
  for (int k = 1; k <= push_steps; ++k) {
    // velocity drive that follows the straight path exactly (up to contact impulses in a step)
    const Eigen::Vector3d target = start + d_W * travel * std::min(1.0, k * dt / duration);
    const Eigen::Vector3d p = scene.state(Body::Pusher).X_WB.translation();
    scene.setVelocity(Body::Pusher, (target - p) / dt);
    scene.step();
  }
  scene.disable(Body::Pusher);
  res.steps = push_steps;

  // settle: at rest when slow for settle_steps consecutive steps
  const int max_steps = int(std::ceil(s.settle_max_s / dt));
  int calm = 0;
  bool settled = false;
  for (int k = 0; k < max_steps; ++k) {
    scene.step();
    ++res.steps;
    const BodyState st = scene.state(Body::Object);
    if (st.v_W.norm() < s.settle_linear_m_s && st.w_W.norm() < s.settle_angular_rad_s) {
      if (++calm >= s.settle_steps) {
        settled = true;
        break;
      }
    } else {
      calm = 0;
    }
  }

  // discretize the final pose relative to the start pose at the origin
  const BodyState fin = scene.state(Body::Object);
  res.X_WO_final = fin.X_WB;
  const Eigen::Vector3d c = fin.X_WB.translation();
  const Eigen::Matrix3d R_final = fin.X_WB.linear();
  const int ori = core::nearestOrientation(R_final);
  if (c.z() < 0) {
    res.status = PushStatus::FellOff;
  } else if (!settled ||
             core::rotationAngle(R_final, core::orientationRotation(ori)) > s.lean_tolerance_deg * kPi / 180) {
    res.status = PushStatus::Unsettled;
  }
  res.toppled = core::upAxis(ori) != core::upAxis(trial.ori);
  res.outcome = core::toLocalOutcome(core::ObjectPose{0, 0, trial.ori}, core::ObjectPose{c.x(), c.y(), ori},
                                     push_length_m);
  return res;
}

GraspTrial sampleGraspTrial(const core::Part& part, int ori, int roll, const GraspSettings& s,
                            std::mt19937_64& rng) {
  GraspTrial t;
  t.ori = ori;
  t.part = part.index;
  t.roll = roll;
  const double sx = std::min(s.offset_max_m, std::max(0.0, part.width / 2 - 0.001));
  const double sy = std::min(s.offset_max_m, std::max(0.0, part.height / 2 - 0.001));
  const double ux = uniform01(rng), uy = uniform01(rng);
  t.offset_m = Eigen::Vector2d((2 * ux - 1) * sx, (2 * uy - 1) * sy);
  return t;
}

GraspResult runGraspTrial(Scene& scene, const core::ObjectDims& dims, const std::vector<core::Part>& parts,
                          const GraspTrial& trial, const GraspSettings& s) {
  const core::Part& part = partOf(parts, trial.part);
  if (trial.roll < 0 || trial.roll > 3) throw std::invalid_argument("grasp trial: roll must be 0..3");
  GraspResult res;
  const Eigen::Isometry3d X_WO = restingPose(dims, trial.ori);
  const Eigen::Matrix3d& R = X_WO.linear();

  // gripper frame: thumb (+X) on the part, finger on the opposite facet, tip along -Y
  const int g = core::admissibleGripperOrientations(core::ActionType::Grasp, part.facet)[std::size_t(trial.roll)];
  const Eigen::Matrix3d R_WG = R * core::gripperRotation(g);
  const Eigen::Vector3d n_W = R * part.normal;
  const Eigen::Vector3d tip_W = -R_WG.col(1);
  const double extent = std::abs(dims.vec().dot(part.normal));  // object width between the pads
  if (extent > s.max_opening_m) return res;  // Infeasible

  const Eigen::Vector3d p_O = part.center + trial.offset_m.x() * part.right + trial.offset_m.y() * part.up;
  const Eigen::Vector3d p_W = X_WO * p_O;
  const double standoff = s.pad_thickness_m / 2 + 0.001;
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity(), X_WF = Eigen::Isometry3d::Identity();
  X_WT.linear() = R_WG;
  X_WF.linear() = R_WG;
  X_WT.translation() = p_W + n_W * standoff;
  X_WF.translation() = p_W - n_W * (extent + standoff) + tip_W * s.finger_tip_offset_m;

  // pads that would start in the table: the grasp cannot be made
  const Eigen::Vector3d th(s.pad_thickness_m / 2, s.thumb_pad_m / 2, s.thumb_pad_m / 2);
  const Eigen::Vector3d fh(s.pad_thickness_m / 2, s.finger_pad_length_m / 2, s.finger_pad_width_m / 2);
  auto lowest = [&](const Eigen::Isometry3d& X, const Eigen::Vector3d& h) {
    return X.translation().z() - (R_WG.cwiseAbs() * h).z();
  };
  if (lowest(X_WT, th) < s.table_clearance_m || lowest(X_WF, fh) < s.table_clearance_m) return res;

  scene.reset(X_WO);
  scene.enable(Body::Thumb, X_WT);
  scene.enable(Body::Finger, X_WF);
  const double dt = scene.timestep();

  // closing: a velocity servo along the closing axis limited to close_force; the other axes hold
  // their targets with a stiff spring-damper (the gripper's position control)
  const double kc = 0.5 * s.pad_mass_kg / dt;       // stable damping gain for the step
  const double v_close = 1.5 * s.close_force_n / kc;  // saturates at the limit once in contact
  Eigen::Vector3d target_T = X_WT.translation(), target_F = X_WF.translation();
  auto drive = [&](Body b, const Eigen::Vector3d& target, const Eigen::Vector3d& closing) {
    const BodyState st = scene.state(b);
    const Eigen::Vector3d e = target - st.X_WB.translation();
    const Eigen::Vector3d e_perp = e - closing * closing.dot(e);
    const Eigen::Vector3d v_perp = st.v_W - closing * closing.dot(st.v_W);
    const double f_close = std::clamp(kc * (v_close - closing.dot(st.v_W)), -s.close_force_n, s.close_force_n);
    scene.addForce(b, s.stiffness_n_m * e_perp - s.damping_n_s_m * v_perp + f_close * closing);
  };
  auto stepAll = [&] {
    drive(Body::Thumb, target_T, -n_W);
    drive(Body::Finger, target_F, n_W);
    scene.step();
    ++res.steps;
  };
  const int close_steps = int(std::ceil(s.close_s / dt));
  for (int k = 0; k < close_steps; ++k) stepAll();

  const double z0 = scene.state(Body::Object).X_WB.translation().z();
  const Eigen::Matrix3d R0 = R;
  const int lift_steps = int(std::ceil(s.lift_height_m / s.lift_speed_m_s / dt));
  const Eigen::Vector3d up(0, 0, s.lift_height_m / lift_steps);
  for (int k = 0; k < lift_steps; ++k) {
    target_T += up;
    target_F += up;
    stepAll();
  }
  const int hold_steps = int(std::ceil(s.hold_s / dt));
  for (int k = 0; k < hold_steps; ++k) stepAll();

  const BodyState fin = scene.state(Body::Object);
  res.lifted_m = fin.X_WB.translation().z() - z0;
  res.turned_rad = core::rotationAngle(fin.X_WB.linear(), R0);
  if (res.lifted_m < s.lifted_fraction * s.lift_height_m) res.status = GraspStatus::Dropped;
  else if (res.turned_rad > s.tolerance_deg * kPi / 180) res.status = GraspStatus::Turned;
  else res.status = GraspStatus::Success;
  return res;
}

}  // namespace pushgrasp::physics
