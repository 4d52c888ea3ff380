#include "pushgrasp/execution/arm_motion.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace pushgrasp::execution {
namespace {


/// Uniform samples from the project's generator, so that a query repeats for the same seed
/// (OMPL's own generators are seeded once per process).
class SeededSampler : public ompl::base::StateSampler {
 public:
  SeededSampler(const ompl::base::StateSpace* space, std::uint64_t seed) : StateSampler(space), rng_(seed) {}
  void sampleUniform(ompl::base::State* state) override {
    const auto& b = space_->as<ompl::base::RealVectorStateSpace>()->getBounds();
    auto* v = state->as<ompl::base::RealVectorStateSpace::StateType>();
    for (std::size_t i = 0; i < b.low.size(); ++i) v->values[i] = b.low[i] + (b.high[i] - b.low[i]) * u();
  }
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near, double distance) override {
    const auto& b = space_->as<ompl::base::RealVectorStateSpace>()->getBounds();
    auto* v = state->as<ompl::base::RealVectorStateSpace::StateType>();
    const auto* n = near->as<ompl::base::RealVectorStateSpace::StateType>();
    for (std::size_t i = 0; i < b.low.size(); ++i)
      v->values[i] = std::clamp(n->values[i] + distance * (2 * u() - 1), b.low[i], b.high[i]);
  }
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean, double stdDev) override {
    sampleUniformNear(state, mean, 2 * stdDev);
  }

 private:
  double u() { return kinematics::uniform01(rng_); }
  std::mt19937_64 rng_;
};

/// Greedy shortcuts: from each kept point, the farthest later point reachable by a free line.
std::vector<Eigen::VectorXd> shortcut(const std::vector<Eigen::VectorXd>& path,
                                      const std::function<bool(const Eigen::VectorXd&, const Eigen::VectorXd&)>& free) {
  std::vector<Eigen::VectorXd> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !free(path[i], path[j])) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

Eigen::Isometry3d translated(const Eigen::Isometry3d& X, const Eigen::Vector3d& d_W) {
  Eigen::Isometry3d Y = X;
  Y.translation() += d_W;
  return Y;
}

/// A motion that only leaves the object (a push's retreat, a grasp's release): where IK misses
/// one of its waypoints it ends at the last one solved (when at least one was).
void keepSolvedPrefix(JointPath& p) {
  if (p.feasible || p.first_missed <= 1) return;
  p.q.resize(static_cast<std::size_t>(p.first_missed));
  p.time_s.resize(static_cast<std::size_t>(p.first_missed));
  p.feasible = true;
  p.why.clear();
}

}  // namespace

std::string transitMethodName(TransitMethod m) {
  switch (m) {
    case TransitMethod::Direct: return "direct";
    case TransitMethod::LiftTransferDescend: return "lift_transfer_descend";
    case TransitMethod::Rrt: return "rrt";
    case TransitMethod::None: return "none";
  }
  return "?";
}

ArmMotionPlanner::ArmMotionPlanner(kinematics::Robot robot, MotionSettings settings, std::uint64_t seed)
    : robot_(std::move(robot)), settings_(settings), data_(robot_.chain), rng_(seed), seed_(seed) {
  // the pads as capsules on the tip link, in the tool frame's X_G, along Y_G
  const int tip = robot_.chain.linkIndex(robot_.chain.tip_link);
  const Eigen::Isometry3d& X_TG = robot_.chain.X_tip_tool;
  const double r = 0.5 * std::max(settings_.pad_thickness_m, settings_.pad_depth_m);
  const double y0 = settings_.pad_offset_y_m - 0.5 * settings_.pad_length_m + r;
  const double y1 = settings_.pad_offset_y_m + 0.5 * settings_.pad_length_m - r;
  for (const double x : {0.5 * settings_.pad_thickness_m, -settings_.open_width_m - 0.5 * settings_.pad_thickness_m}) {
    kinematics::Capsule c;
    c.link = robot_.chain.tip_link;
    c.link_index = tip;
    c.from_L = X_TG * Eigen::Vector3d(x, std::min(y0, y1), 0);
    c.to_L = X_TG * Eigen::Vector3d(x, std::max(y0, y1), 0);
    c.radius_m = r;
    c.gripper = true;
    robot_.collision.capsules.push_back(c);
  }
  finger_pad_ = static_cast<int>(robot_.collision.capsules.size()) - 1;
}

void ArmMotionPlanner::padsClosed(bool closed) { padsAt(closed ? 0.0 : settings_.open_width_m); }

void ArmMotionPlanner::padsAt(double width_m) {
  // the finger's pad: its inner face at x_G = -width_m (open_width_m: open, 0: against the thumb's)
  kinematics::Capsule& c = robot_.collision.capsules.at(static_cast<std::size_t>(finger_pad_));
  const Eigen::Isometry3d X_GT = robot_.chain.X_tip_tool.inverse();
  const double x = -width_m - 0.5 * settings_.pad_thickness_m;
  Eigen::Vector3d a = X_GT * c.from_L, b = X_GT * c.to_L;
  a.x() = x;
  b.x() = x;
  c.from_L = robot_.chain.X_tip_tool * a;
  c.to_L = robot_.chain.X_tip_tool * b;
}

double ArmMotionPlanner::transferHeight(const ObjectObstacle* object, double z) const {
  double top = -std::numeric_limits<double>::infinity();
  if (object)
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1 ? 1 : -1) * object->half_extents.x(), (c & 2 ? 1 : -1) * object->half_extents.y(),
                                   (c & 4 ? 1 : -1) * object->half_extents.z());
      top = std::max(top, (object->X_WO * corner).z());
    }
  return std::max({z, settings_.safe_height_m, top + settings_.above_object_m});
}

bool ArmMotionPlanner::escapeUp(const Eigen::VectorXd& q0, const ObjectObstacle& object, bool closed, bool closed_after,
                                std::vector<JointPath>& out, Eigen::VectorXd& q_end) {
  // the tool to the transfer height, the pads as they are (checked against the table and the arm
  // itself on the way: it starts at the object), clear of the object at the top with the pads as
  // the next motion has them
  const Eigen::Isometry3d X_0 = toolPose(q0);
  const double z_top = transferHeight(&object, X_0.translation().z());
  Eigen::Isometry3d X_up = X_0;
  X_up.translation().z() = z_top;
  // away from the object: the tool's horizontal offset from its centre (or, right above it, the
  // tool's +Y_G, the reverse of its tip), retreat_m of it
  Eigen::Vector3d away = X_0.translation() - object.X_WO.translation();
  away.z() = 0;
  if (away.norm() < 1e-3) away = Eigen::Vector3d(X_0.linear()(0, 1), X_0.linear()(1, 1), 0);
  const bool has_away = away.norm() > 1e-6;
  if (has_away) away = settings_.retreat_m * away.normalized();
  const Eigen::Isometry3d X_away = translated(X_0, away);
  const Eigen::Isometry3d X_away_up = translated(X_up, away);
  struct Way {
    std::vector<Eigen::Isometry3d> poses;
    double tolerance;
  };
  std::vector<Way> ways{{{X_up}, 0.0}, {{X_up}, settings_.escape_orientation_tolerance_rad}};
  if (has_away) ways.push_back({{X_away, X_away_up}, settings_.escape_orientation_tolerance_rad});
  for (const Way& way : ways) {
    if (!settings_.escape_cartesian) break;
    padsClosed(closed);
    JointPath up = cartesian(JointPath::Kind::Approach, q0, way.poses, closed, way.tolerance);
    bool ok = up.feasible;
    for (std::size_t i = 1; ok && i < up.q.size(); ++i) ok = segmentFree(up.q[i - 1], up.q[i], nullptr);
    if (!ok || !padsSwitchFree(up.q.back(), &object, closed, closed_after)) continue;
    q_end = up.q.back();
    out.push_back(std::move(up));
    return true;
  }
  // a posture pressed into joint limits (after a push at the arm's reach) finds no Cartesian way:
  // along the joint line to the rest posture, every point free of the table and the arm itself,
  // and of the object's own box (not grown) once it has left it; while it still touches the box
  // (the hand pressed against it) the tool only moves away from the box's centre. Up to the
  // first point free of the grown box.
  padsClosed(closed);
  const auto touches = [&](const Eigen::VectorXd& q) {
    kinematics::forwardKinematics(robot_.chain, data_, q);
    return kinematics::firstBoxCollision(robot_.chain, data_, robot_.collision, object.X_WO, object.half_extents) >= 0;
  };
  const auto fromCentre = [&](const Eigen::VectorXd& q) { return (toolPose(q).translation() - object.X_WO.translation()).norm(); };
  bool line_ok = true, inside = touches(q0);
  double d_last = fromCentre(q0);
  const Eigen::VectorXd q_rest = home();
  const double span = (q_rest - q0).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / settings_.check_step_rad)));
  std::vector<Eigen::VectorXd> line{q0};
  for (int k = 1; line_ok && k <= n; ++k) {
    const Eigen::VectorXd q = q0 + (q_rest - q0) * (static_cast<double>(k) / n);
    padsClosed(closed);
    if (!collisionFree(q, nullptr)) {
      line_ok = false;
      break;
    }
    const bool t = touches(q);
    if (t && !inside) {  // back into the box after leaving it
      line_ok = false;
      break;
    }
    if (t) {  // still against it: only away from its centre
      const double d = fromCentre(q);
      if (d < d_last) {
        line_ok = false;
        break;
      }
      d_last = d;
      continue;
    }
    inside = false;
    const bool clear = padsSwitchFree(q, &object, closed, closed_after);
    padsClosed(closed);
    if (clear) {
      line.push_back(q);
      break;
    }
    if (k == n) line_ok = false;
  }
  padsClosed(closed_after);
  if (!line_ok || line.size() < 2) return false;
  q_end = line.back();
  out.push_back(jointLine(JointPath::Kind::Approach, line, closed));
  return true;
}

void ArmMotionPlanner::reset(std::uint64_t seed) {
  rng_.seed(seed);
  seed_ = seed;
}

Eigen::VectorXd ArmMotionPlanner::home() const {
  return robot_.home_seeds.empty() ? robot_.chain.midLimits() : robot_.home_seeds.front();
}

Eigen::Isometry3d ArmMotionPlanner::toolPose(const Eigen::VectorXd& q) {
  kinematics::forwardKinematics(robot_.chain, data_, q);
  return robot_.X_W_B * data_.X_B_G;
}

bool ArmMotionPlanner::collisionFree(const Eigen::VectorXd& q, const ObjectObstacle* object) {
  const kinematics::CollisionModel& cm = robot_.collision;
  kinematics::forwardKinematics(robot_.chain, data_, q);
  // the table and the arm itself (kinematics' self-collision pairs: non-adjacent links that can touch)
  if (kinematics::inCollision(robot_.chain, data_, cm)) return false;
  // the object (its box grown by the margin), by each shape's exact geometry
  if (object && kinematics::firstBoxCollision(robot_.chain, data_, cm, object->X_WO,
                                              object->half_extents + Eigen::Vector3d::Constant(settings_.object_margin_m)) >= 0)
    return false;
  return true;
}

bool ArmMotionPlanner::padsSwitchFree(const Eigen::VectorXd& q, const ObjectObstacle* object, bool closed_now,
                                      bool closed_next) {
  if (closed_now == closed_next) {
    padsClosed(closed_now);
    return collisionFree(q, object);
  }
  // the finger's pad sweeps the whole opening: checked every pad thickness of it
  const int n = std::max(1, static_cast<int>(std::ceil(settings_.open_width_m / settings_.pad_thickness_m)));
  bool free = true;
  for (int k = 0; free && k <= n; ++k) {
    padsAt(settings_.open_width_m * static_cast<double>(k) / n);
    free = collisionFree(q, object);
  }
  padsClosed(closed_next);
  return free;
}

bool ArmMotionPlanner::segmentFree(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const ObjectObstacle* object) {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / settings_.check_step_rad)));
  for (int k = 0; k <= n; ++k)
    if (!collisionFree(a + (b - a) * (static_cast<double>(k) / n), object)) return false;
  return true;
}

bool ArmMotionPlanner::carryFree(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::Isometry3d& X_GO,
                                 const Eigen::Vector3d& half_extents) {
  const double span = (b - a).cwiseAbs().maxCoeff();
  const int n = std::max(1, static_cast<int>(std::ceil(span / settings_.check_step_rad)));
  for (int k = 0; k <= n; ++k) {
    const Eigen::VectorXd q = a + (b - a) * (static_cast<double>(k) / n);
    if (!collisionFree(q, nullptr)) return false;  // the arm: the table and itself
    // the held box: its lowest corner at least the object margin above the table top
    const Eigen::Isometry3d X_WO = toolPose(q) * X_GO;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1 ? 1 : -1) * half_extents.x(), (c & 2 ? 1 : -1) * half_extents.y(),
                                   (c & 4 ? 1 : -1) * half_extents.z());
      if ((X_WO * corner).z() < settings_.object_margin_m) return false;
    }
  }
  return true;
}

bool ArmMotionPlanner::solve(const Eigen::Isometry3d& X_WG, const Eigen::VectorXd& seed, const ObjectObstacle* object,
                             Eigen::VectorXd& q) {
  kinematics::IkOptions options = robot_.ik;
  options.free_axis_G = robot_.reach.free_axis_G;
  options.free_angle_rad = robot_.reach.free_angle_rad;
  const Eigen::Isometry3d X_BG = robot_.X_W_B.inverse() * X_WG;
  std::vector<Eigen::VectorXd> seeds{seed};
  for (const Eigen::VectorXd& s : robot_.home_seeds) seeds.push_back(s);
  // the seeds first, then random restarts; the first solution that is collision-free wins
  for (int round = 0; round < 4; ++round) {
    kinematics::IkOptions o = options;
    if (round > 0) seeds.clear();
    o.restarts = round == 0 ? 0 : options.restarts;
    if (seeds.empty()) seeds.push_back(kinematics::randomConfiguration(robot_.chain, rng_));
    const kinematics::IkResult r = kinematics::solveIk(robot_.chain, data_, X_BG, seeds, o, rng_);
    if (r.status != kinematics::IkStatus::Solved) continue;
    if (!object || collisionFree(r.q, object)) {
      q = r.q;
      return true;
    }
    // keep the pose, move the arm off the table in the null space (kinematics::repairCollision)
    const kinematics::IkResult fixed = kinematics::repairCollision(robot_.chain, data_, robot_.collision, X_BG, r, o);
    if (fixed.status == kinematics::IkStatus::Solved && collisionFree(fixed.q, object)) {
      q = fixed.q;
      return true;
    }
  }
  return false;
}

JointPath ArmMotionPlanner::jointLine(JointPath::Kind kind, const std::vector<Eigen::VectorXd>& points, bool closed) const {
  JointPath p;
  p.kind = kind;
  p.gripper_closed = closed;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double dt = i == 0 ? 0.0 : (points[i] - points[i - 1]).cwiseAbs().maxCoeff() / settings_.joint_speed_rad_s;
    p.time_s.push_back(i == 0 ? 0.0 : p.time_s.back() + std::max(dt, 1e-3));
    p.q.push_back(points[i]);
  }
  return p;
}

JointPath ArmMotionPlanner::cartesian(JointPath::Kind kind, const Eigen::VectorXd& q_start,
                                      const std::vector<Eigen::Isometry3d>& poses_W, bool closed,
                                      double orientation_tolerance_rad) {
  JointPath p;
  p.kind = kind;
  p.gripper_closed = closed;
  p.q.push_back(q_start);
  p.time_s.push_back(0.0);
  kinematics::IkOptions options = robot_.ik;
  options.free_axis_G = robot_.reach.free_axis_G;
  options.free_angle_rad = robot_.reach.free_angle_rad;
  options.restarts = 0;
  options.max_iterations = robot_.path.max_iterations;
  if (orientation_tolerance_rad > 0) options.orientation_tolerance_rad = orientation_tolerance_rad;
  Eigen::Isometry3d from = toolPose(q_start);
  Eigen::VectorXd last = q_start;
  for (const Eigen::Isometry3d& to : poses_W) {
    const Eigen::Vector3d d = to.translation() - from.translation();
    const Eigen::Quaterniond qa(from.rotation()), qb(to.rotation());
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / settings_.step_m)));
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = qa.slerp(s, qb).toRotationMatrix();
      X.translation() = from.translation() + s * d;
      const std::vector<Eigen::VectorXd> seeds{last};
      const kinematics::IkResult r =
          kinematics::solveIk(robot_.chain, data_, robot_.X_W_B.inverse() * X, seeds, options, rng_);
      if (r.status != kinematics::IkStatus::Solved && p.feasible) {
        p.feasible = false;
        p.why = "IK missed a waypoint";
        p.first_missed = static_cast<int>(p.q.size());
      }
      if (r.q.size() == robot_.chain.dof()) {
        if ((r.q - last).cwiseAbs().maxCoeff() > settings_.max_joint_step_rad && p.feasible) {
          p.feasible = false;
          p.why = "a joint jumps between waypoints";
          p.first_missed = static_cast<int>(p.q.size());
        }
        last = r.q;
      }
      // the tool's speed, unless a joint would move faster than joint_speed_rad_s
      const double dq = (last - p.q.back()).cwiseAbs().maxCoeff();
      p.time_s.push_back(p.time_s.back() + std::max({d.norm() / n / settings_.tool_speed_m_s,
                                                     dq / settings_.joint_speed_rad_s, 1e-3}));
      p.q.push_back(last);
    }
    from = to;
  }
  return p;
}

bool ArmMotionPlanner::rrt(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const ObjectObstacle* object,
                           std::vector<Eigen::VectorXd>& path) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const int n = robot_.chain.dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i) {
    bounds.setLow(static_cast<unsigned>(i), robot_.chain.joints[static_cast<std::size_t>(i)].lower);
    bounds.setHigh(static_cast<unsigned>(i), robot_.chain.joints[static_cast<std::size_t>(i)].upper);
  }
  space->setBounds(bounds);
  const std::uint64_t sampler_seed = rng_();
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* sp) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(sp, sampler_seed);
  });
  og::SimpleSetup ss(space);
  const auto toEigen = [n](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = v->values[i];
    return q;
  };
  ss.setStateValidityChecker([&](const ob::State* s) { return collisionFree(toEigen(s), object); });
  // motion checks every check_step_rad along the largest joint change
  const double extent = space->getMaximumExtent();
  ss.getSpaceInformation()->setStateValidityCheckingResolution(
      std::clamp(settings_.check_step_rad / std::max(extent, 1e-9), 1e-4, 0.05));
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < n; ++i) {
    start[static_cast<unsigned>(i)] = a[i];
    goal[static_cast<unsigned>(i)] = b[i];
  }
  ss.setStartAndGoalStates(start, goal);
  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ss.setup();
  int iterations = 0;
  const ob::PlannerTerminationCondition ptc([&] { return ++iterations > settings_.rrt_iterations; });
  if (ss.solve(ptc) != ob::PlannerStatus::EXACT_SOLUTION) return false;
  og::PathGeometric& p = ss.getSolutionPath();
  path.clear();
  for (std::size_t i = 0; i < p.getStateCount(); ++i) path.push_back(toEigen(p.getState(i)));
  path = shortcut(path, [&](const Eigen::VectorXd& x, const Eigen::VectorXd& y) { return segmentFree(x, y, object); });
  // densify so that consecutive points differ by at most check_step_rad (the worlds interpolate
  // linearly between points; the checks above hold for those lines)
  std::vector<Eigen::VectorXd> dense{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int k = std::max(1, static_cast<int>(std::ceil((path[i] - path[i - 1]).cwiseAbs().maxCoeff() / 0.1)));
    for (int j = 1; j <= k; ++j) dense.push_back(path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(j) / k));
  }
  path = std::move(dense);
  return true;
}

JointPath ArmMotionPlanner::approach(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to,
                                     const ObjectObstacle* object, TransitMethod& method) {
  // 1. the straight joint-space line
  if (segmentFree(q_from, q_to, object)) {
    method = TransitMethod::Direct;
    ++transit_counts_[static_cast<std::size_t>(method)];
    return jointLine(JointPath::Kind::Approach, {q_from, q_to}, false);
  }
  // 2. retreat-lift-transfer-descend: up to the safe height, across above the target, down; where
  // the object stands taller than that, also at above_object_m over its top
  const Eigen::Isometry3d X_from = toolPose(q_from), X_to = toolPose(q_to);
  std::vector<double> heights{settings_.safe_height_m};
  if (const double h = transferHeight(object, 0); h > heights.front()) heights.push_back(h);
  for (const double h : heights) {
    if (!settings_.lift_transfer_descend) break;
    Eigen::Isometry3d X_up = X_from, X_over = X_to;
    X_up.translation().z() = std::max(h, X_from.translation().z());
    X_over.translation().z() = std::max(h, X_to.translation().z());
    Eigen::VectorXd q_up, q_over;
    if (solve(X_up, q_from, object, q_up) && solve(X_over, q_to, object, q_over) && segmentFree(q_from, q_up, object) &&
        segmentFree(q_up, q_over, object) && segmentFree(q_over, q_to, object)) {
      method = TransitMethod::LiftTransferDescend;
      ++transit_counts_[static_cast<std::size_t>(method)];
      return jointLine(JointPath::Kind::Approach, {q_from, q_up, q_over, q_to}, false);
    }
  }
  // 3. RRTConnect over the joints
  std::vector<Eigen::VectorXd> path;
  if (collisionFree(q_from, object) && collisionFree(q_to, object) && rrt(q_from, q_to, object, path)) {
    method = TransitMethod::Rrt;
    ++transit_counts_[static_cast<std::size_t>(method)];
    return jointLine(JointPath::Kind::Approach, path, false);
  }
  method = TransitMethod::None;
  ++transit_counts_[static_cast<std::size_t>(method)];
  JointPath p = jointLine(JointPath::Kind::Approach, {q_from, q_to}, false);
  p.feasible = false;
  p.why = !collisionFree(q_from, nullptr) ? "the start posture touches the table or the arm itself"
          : !collisionFree(q_from, object) ? "the start posture touches the object"
          : !collisionFree(q_to, object)   ? "the pre-contact posture is not collision-free"
                                           : "no collision-free path (direct, lift-transfer-descend, RRTConnect)";
  return p;
}

std::vector<JointPath> ArmMotionPlanner::push(const Eigen::VectorXd& q_now, bool pads_closed_now, const Observation& seen,
                                              const core::ObjectSpec& object, const PushCommand& cmd) {
  ObjectObstacle obstacle;
  obstacle.X_WO = Eigen::Isometry3d::Identity();
  obstacle.X_WO.linear() = seen.q_WO.toRotationMatrix();
  obstacle.X_WO.translation() = seen.position_W;
  obstacle.half_extents = 0.5 * Eigen::Vector3d(object.dims.x, object.dims.y, object.dims.z);
  const Eigen::VectorXd q0 = q_now.size() == robot_.chain.dof() ? q_now : home();

  // the tool at the contact point, tip (-Y_G) into the facet
  const Eigen::Isometry3d& X_contact = cmd.X_WG;
  const Eigen::Isometry3d X_pre = translated(X_contact, -settings_.standoff_m * cmd.direction_W);
  std::vector<JointPath> out;
  Eigen::VectorXd q_start = q0;
  // touching the object where the last action left the hand, or the pads would close on it (open
  // around it after a grasp's release): up out of it first with the pads as they are
  bool start_ok = padsSwitchFree(q0, &obstacle, pads_closed_now, settings_.push_closed) ||
                  escapeUp(q0, obstacle, pads_closed_now, settings_.push_closed, out, q_start);
  // open pads beside the object with no way out that closes them (a release at the arm's reach:
  // no Cartesian way up, the joint line sweeps a pad into it): the approach travels with them
  // open, free of the object, and they close at the pre-contact pose where their sweep is free
  padsClosed(false);
  const bool travel_open = !start_ok && !pads_closed_now && settings_.push_closed && collisionFree(q0, &obstacle);
  if (travel_open) start_ok = true;
  padsClosed(settings_.push_closed);  // checked as they push
  Eigen::VectorXd q_pre;
  const bool reached = solve(X_pre, q_start, &obstacle, q_pre);
  if (!reached && !solve(X_pre, q_start, nullptr, q_pre)) q_pre = q_start;
  TransitMethod method = TransitMethod::None;
  if (travel_open) {
    padsClosed(false);
    out.push_back(approach(q_start, q_pre, &obstacle, method));
    out.back().gripper_closed = false;
    if (out.back().feasible && !padsSwitchFree(q_pre, &obstacle, false, settings_.push_closed)) {
      out.back().feasible = false;
      out.back().why = "the pads, open beside the object, would close on it at the pre-contact pose";
    }
    padsClosed(settings_.push_closed);
  } else {
    out.push_back(approach(q_start, q_pre, &obstacle, method));
    out.back().gripper_closed = settings_.push_closed;
  }
  if (!reached) {
    out.back().feasible = false;
    out.back().why = "no collision-free IK at the pre-contact pose";
  }
  if (!start_ok) {
    out.back().feasible = false;
    out.back().why = "the start posture touches the object, or its pads would close on it, and no way out is free";
  }
  // contact: the standoff and the push length along the push direction
  const Eigen::Isometry3d X_end = translated(X_contact, cmd.length_m * cmd.direction_W);
  out.push_back(cartesian(JointPath::Kind::Contact, q_pre, {X_end}, settings_.push_closed));
  // retreat: back and up
  const Eigen::Isometry3d X_back =
      translated(X_end, -settings_.retreat_m * cmd.direction_W + Eigen::Vector3d(0, 0, settings_.retreat_m));
  out.push_back(cartesian(JointPath::Kind::Retreat, out.back().q.back(), {X_back}, settings_.push_closed));
  keepSolvedPrefix(out.back());
  return out;
}

std::vector<JointPath> ArmMotionPlanner::graspAndPlace(const Eigen::VectorXd& q_now, bool pads_closed_now,
                                                       const Observation& seen,
                                                       const core::ObjectSpec& object, const GraspCommand& cmd) {
  ObjectObstacle obstacle;
  obstacle.X_WO = Eigen::Isometry3d::Identity();
  obstacle.X_WO.linear() = seen.q_WO.toRotationMatrix();
  obstacle.X_WO.translation() = seen.position_W;
  obstacle.half_extents = 0.5 * Eigen::Vector3d(object.dims.x, object.dims.y, object.dims.z);
  const Eigen::VectorXd q0 = q_now.size() == robot_.chain.dof() ? q_now : home();

  // the grasp pose: the tool at the part, as the map checked it
  const Eigen::Isometry3d& X_grasp = cmd.X_WG;
  // tip first: back along +Y_G, the thumb grasp_clearance_m outside the facet
  const Eigen::Vector3d x_W = X_grasp.linear().col(0), y_W = X_grasp.linear().col(1);
  const Eigen::Isometry3d X_in = translated(X_grasp, settings_.grasp_clearance_m * x_W);
  const Eigen::Isometry3d X_pre = translated(X_in, settings_.standoff_m * y_W);
  std::vector<JointPath> out;
  Eigen::VectorXd q_start = q0;
  // touching the object where the last action left the hand, or the pads (closed from a push)
  // would open into it: up with them as they are, open where they are clear
  const bool start_ok =
      padsSwitchFree(q0, &obstacle, pads_closed_now, false) || escapeUp(q0, obstacle, pads_closed_now, false, out, q_start);
  padsClosed(false);  // the pads open for the approach
  Eigen::VectorXd q_pre;
  const bool reached = solve(X_pre, q_start, &obstacle, q_pre);
  if (!reached && !solve(X_pre, q_start, nullptr, q_pre)) q_pre = q_start;
  TransitMethod method = TransitMethod::None;
  out.push_back(approach(q_start, q_pre, &obstacle, method));
  if (!reached) {
    out.back().feasible = false;
    out.back().why = "no collision-free IK at the pre-grasp pose";
  }
  if (!start_ok) {
    out.back().feasible = false;
    out.back().why = "the start posture touches the object, or its pads would open into it, and no way out is free";
  }
  if (!out.back().feasible && settings_.push_closed) {
    // travelling open failed (the open finger's pad reaches open_width_m beside the hand): with
    // the pads closed, as a push has them, to a pose behind the object along the tip's reverse
    // (+Y_G: the pads' front past the object's far end), open there, then in along -Y_G to the
    // pre-grasp pose with the pads open, every waypoint free of the object
    std::vector<JointPath> alt;
    Eigen::VectorXd a_start = q0;
    const bool escaped = padsSwitchFree(q0, &obstacle, pads_closed_now, true) ||
                         escapeUp(q0, obstacle, pads_closed_now, true, alt, a_start);
    padsClosed(true);
    double back = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1 ? 1 : -1) * obstacle.half_extents.x(), (k & 2 ? 1 : -1) * obstacle.half_extents.y(),
                                   (k & 4 ? 1 : -1) * obstacle.half_extents.z());
      back = std::max(back, (obstacle.X_WO * corner - X_in.translation()).dot(y_W));
    }
    const Eigen::Isometry3d X_open =
        translated(X_in, std::max(settings_.standoff_m, back + 2 * settings_.object_margin_m) * y_W);
    padsClosed(false);
    Eigen::VectorXd q_open;
    bool ok = escaped && solve(X_open, a_start, &obstacle, q_open);
    padsClosed(true);
    if (ok) {
      TransitMethod m = TransitMethod::None;
      alt.push_back(approach(a_start, q_open, &obstacle, m));
      alt.back().gripper_closed = true;
      ok = alt.back().feasible;
    }
    padsClosed(false);
    if (ok) {
      JointPath in = cartesian(JointPath::Kind::Approach, q_open, {X_pre}, false);
      ok = in.feasible;
      for (std::size_t i = 1; ok && i < in.q.size(); ++i) ok = segmentFree(in.q[i - 1], in.q[i], &obstacle);
      if (ok) {
        q_pre = in.q.back();
        alt.push_back(std::move(in));  // the world opens the pads before it, at q_open
        out = std::move(alt);
      }
    }
  }
  out.push_back(cartesian(JointPath::Kind::Contact, q_pre, {X_in}, false));
  // closed from here: lift, carry (the tool keeps its pose on the object), place
  const Eigen::Vector3d up(0, 0, settings_.lift_m);
  out.push_back(cartesian(JointPath::Kind::Lift, out.back().q.back(), {translated(X_grasp, up)}, true));
  const Eigen::Isometry3d X_WO_place = core::objectInWorld(cmd.place, object.dims);
  const Eigen::Isometry3d X_place = X_WO_place * obstacle.X_WO.inverse() * X_grasp;
  const Eigen::VectorXd q_lifted = out.back().q.back();
  out.push_back(cartesian(JointPath::Kind::Carry, q_lifted, {translated(X_place, up)}, true));
  if (!out.back().feasible && out[out.size() - 2].feasible) {
    // the straight tool line leaves the arm's reach or flips a joint: a joint-space carry to the
    // lifted place pose instead, the arm free of the table and itself, the held box above the table
    // the box as held: closing the finger moved it against the thumb (grasp_clearance_m along X_G)
    Eigen::VectorXd q_over;
    const Eigen::Isometry3d X_GO =
        toolPose(out[out.size() - 3].q.back()).inverse() * translated(obstacle.X_WO, settings_.grasp_clearance_m * x_W);
    if (solve(translated(X_place, up), q_lifted, nullptr, q_over) && carryFree(q_lifted, q_over, X_GO, obstacle.half_extents))
      out.back() = jointLine(JointPath::Kind::Carry, {q_lifted, q_over}, true);
  }
  out.push_back(cartesian(JointPath::Kind::Place, out.back().q.back(), {X_place}, true));
  // open, the thumb off the facet (grasp_clearance_m along +X_G, as it came in: at the arm's reach
  // the way back and up is often not solved, and the thumb would stay against the object), back
  // and up (it only leaves the object, as a push's retreat)
  const Eigen::Isometry3d X_off = translated(X_place, settings_.grasp_clearance_m * X_place.linear().col(0));
  out.push_back(cartesian(JointPath::Kind::Release, out.back().q.back(),
                          {X_off, translated(X_off, settings_.retreat_m * X_place.linear().col(1) + up)}, false));
  keepSolvedPrefix(out.back());
  return out;
}

}  // namespace pushgrasp::execution
