#include "pushgrasp/planning/planner.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pushgrasp::planning {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// uniform double in [0, 1) from 53 bits of one draw
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}
// uniform integer in [0, n) from the high 32 bits of one draw
inline int uniformInt(std::mt19937_64& rng, int n) {
  return static_cast<int>(((rng() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
}

using Quad = std::array<Eigen::Vector2d, 4>;

// separating axis test for two convex quadrilaterals; touching is not overlapping
bool quadsOverlap(const Quad& a, const Quad& b) {
  auto separated = [](const Quad& p, const Quad& q) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = p[(i + 1) % 4] - p[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      double pmin = kInf, pmax = -kInf, qmin = kInf, qmax = -kInf;
      for (int k = 0; k < 4; ++k) {
        const double s = n.dot(p[k]), t = n.dot(q[k]);
        pmin = std::min(pmin, s), pmax = std::max(pmax, s);
        qmin = std::min(qmin, t), qmax = std::max(qmax, t);
      }
      const double tol = 1e-12 * std::max(1.0, n.norm());
      if (pmax <= qmin + tol || qmax <= pmin + tol) return true;
    }
    return false;
  };
  return !separated(a, b) && !separated(b, a);
}

// does segment a-b cross the obstacle's footprint (Liang-Barsky in the obstacle frame)?
bool segmentHitsObstacle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Obstacle& o) {
  const double c = std::cos(-o.yaw), s = std::sin(-o.yaw);
  auto local = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - o.center_W;
    return Eigen::Vector2d(c * d.x() - s * d.y(), s * d.x() + c * d.y());
  };
  const Eigen::Vector2d p = local(a), q = local(b), d = q - p;
  double t0 = 0, t1 = 1;
  const double pv[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double qv[4] = {p.x() + o.half_size.x(), o.half_size.x() - p.x(), p.y() + o.half_size.y(),
                        o.half_size.y() - p.y()};
  for (int i = 0; i < 4; ++i) {
    if (std::abs(pv[i]) < 1e-15) {
      if (qv[i] <= 0) return false;
      continue;
    }
    const double t = qv[i] / pv[i];
    if (pv[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 >= t1) return false;
  }
  return true;
}

double axisExtent(const core::ObjectDims& d, core::Axis a) {
  switch (static_cast<int>(a) % 3) {
    case 0: return d.x;
    case 1: return d.y;
    default: return d.z;
  }
}

}  // namespace

std::vector<Obstacle> loadObstacles(const core::ConfigReader& node) {
  std::vector<Obstacle> out;
  if (!node.has("obstacles")) return out;
  for (const auto& o : node.list("obstacles")) {
    Obstacle ob;
    const auto c = o.numbers("center_m", 2), h = o.numbers("half_size_m", 2);
    ob.center_W = {c[0], c[1]};
    ob.half_size = {h[0], h[1]};
    if (!(h[0] > 0 && h[1] > 0)) o.fail("half_size_m", "expected two positive numbers");
    ob.yaw = o.has("yaw_deg") ? o.number("yaw_deg", -360.0, 360.0) * kPi / 180.0 : 0.0;
    ob.height_m = o.has("height_m") ? o.positive("height_m") : 0.1;
    out.push_back(ob);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// construction: precomputed geometry

Planner::Planner(Problem problem, PlannerParams params)
    : problem_(std::move(problem)), params_(params) {
  params_.validate();
  if (!problem_.push_model) throw std::invalid_argument("planner: no push model");
  if (!problem_.map) throw std::invalid_argument("planner: no reach map");
  if (problem_.map->orientations != core::kNumOrientations ||
      problem_.map->push.size() != static_cast<std::size_t>(problem_.map->cells()) * 72 ||
      problem_.map->grasp.size() != problem_.map->push.size())
    throw std::invalid_argument("planner: reach map has inconsistent sizes");
  const auto& pm = *problem_.push_model;
  dims_ = pm.dims();
  const auto parts = core::objectParts(dims_, pm.D());
  parts_ = static_cast<int>(parts.size());
  if (parts_ != pm.parts())
    throw std::invalid_argument("planner: push model has " + std::to_string(pm.parts()) +
                                " parts, its object has " + std::to_string(parts_));
  if (problem_.grasp_model) {
    const auto& gd = problem_.grasp_model->dims();
    if (std::abs(gd.x - dims_.x) > 1e-9 || std::abs(gd.y - dims_.y) > 1e-9 ||
        std::abs(gd.z - dims_.z) > 1e-9 || problem_.grasp_model->parts() != parts_)
      throw std::invalid_argument("planner: grasp model and push model are of different objects");
  }
  L_ = problem_.table.push_length_m;
  if (!(L_ > 0)) throw std::invalid_argument("planner: table.push_length_m must be > 0");
  pm.prepare();

  // gripper poses of every (ori, part, roll), the object at (0, 0)
  geom_.resize(static_cast<std::size_t>(72) * parts_);
  for (int ori = 0; ori < 72; ++ori) {
    const Eigen::Matrix3d& R = core::orientationRotation(ori);
    for (int p = 0; p < parts_; ++p) {
      Geom& g = geom_[ori * parts_ + p];
      const auto& part = parts[p];
      const auto push = core::admissibleGripperOrientations(core::ActionType::Push, part.facet);
      const auto grasp = core::admissibleGripperOrientations(core::ActionType::Grasp, part.facet);
      for (int r = 0; r < 4; ++r) {
        const auto gp = core::gripperInWorld({0, 0, ori}, dims_, part, push[r]);
        if (r == 0) g.offset_W = gp.X_WG.translation();
        g.push_g[r] = push[r];
        g.push_world[r] = gp.world_ori;
        g.grasp_g[r] = grasp[r];
        g.grasp_world[r] = core::gripperInWorld({0, 0, ori}, dims_, part, grasp[r]).world_ori;
      }
      g.push_dir_W = R * (-part.normal);
      g.facet_side = pm.pushable(ori, p);
    }
  }
  // outcome displacements per yaw step and local cell (core::applyLocalOutcome without its
  // trigonometry: the same arithmetic, once)
  for (int yaw = 0; yaw < 12; ++yaw)
    for (int cell = 0; cell < core::kGridCells; ++cell) {
      const core::ObjectPose moved = core::applyLocalOutcome({0, 0, yaw}, cell, 0, L_);
      outcome_offset_[static_cast<std::size_t>(yaw * core::kGridCells + cell)] = Eigen::Vector2d(moved.x, moved.y);
    }
  // footprints, angles, candidates
  corners_.resize(72);
  for (int ori = 0; ori < 72; ++ori) {
    const auto fp = core::footprint(dims_, ori, 0, 0);
    for (int k = 0; k < 4; ++k) {
      corners_[ori][k] = fp[k];
      footprint_radius_ = std::max(footprint_radius_, fp[k].norm());
    }
  }
  for (int a = 0; a < 72; ++a)
    for (int b = 0; b < 72; ++b)
      angle_[a * 72 + b] = params_.orientation_weight * core::orientationAngle(a, b);
  candidates_.assign(72, {});
  for (int ori = 0; ori < 72; ++ori)
    for (int p = 0; p < parts_; ++p)
      if (geom(ori, p).facet_side && pm.trials(ori, p) > 0) candidates_[ori].push_back(p);
  // observed outcomes per canonical row (rules "progress" and "probability")
  support_.resize(static_cast<std::size_t>(learning::kCanonical) * parts_);
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < parts_; ++p) {
      Support& s = support_[c * parts_ + p];
      double total = 0;
      for (int o = 0; o < learning::kOutcomes; ++o) {
        const double n = pm.count(c, p, o);
        if (n <= 0) continue;
        s.cell.push_back(o / 72);
        s.ori.push_back(o % 72);
        s.p.push_back(n);
        total += n;
        if (s.mode < 0 || n > s.p[s.mode]) s.mode = static_cast<int>(s.p.size()) - 1;
      }
      if (s.mode >= 0)
        s.mode_p = pm.probability(c * 12, p, s.cell[s.mode], s.ori[s.mode]);
      if (pm.priorAlpha() > 0)
        s.prior_p = pm.priorAlpha() / (total + learning::kOutcomes * pm.priorAlpha());
      for (auto& v : s.p) v /= total;
    }
  // obstacles
  for (const auto& o : problem_.obstacles) {
    if (!(o.half_size.x() > 0 && o.half_size.y() > 0))
      throw std::invalid_argument("planner: obstacle half_size must be positive");
    const Eigen::Rotation2Dd R(o.yaw);
    Quad q;
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k)
      q[k] = o.center_W + R * Eigen::Vector2d(sx[k] * o.half_size.x(), sy[k] * o.half_size.y());
    obstacle_corners_.push_back(q);
  }
  // nearest-neighbour grid
  gcell_ = problem_.table.cell_size_m > 0 ? problem_.table.cell_size_m : 0.03;
  gx_ = std::max(1, static_cast<int>(std::ceil(problem_.table.size_x_m / gcell_ - 1e-9)));
  gy_ = std::max(1, static_cast<int>(std::ceil(problem_.table.size_y_m / gcell_ - 1e-9)));
  head_.assign(static_cast<std::size_t>(72) * gx_ * gy_, -1);
  bucket_count_.assign(72, 0);
  allowed_.assign(parts_, -1);
  nodes_.reserve(4096);
  actions_.reserve(4096 * 3);
}

// ---------------------------------------------------------------------------------------------
// states, pushes, grasps

core::ObjectPose Planner::outcomeState(const core::ObjectPose& cur, int cell, int ori) const {
  const int steps = core::yawStep(cur.ori);
  const Eigen::Vector2d& d = outcome_offset_[static_cast<std::size_t>(steps * core::kGridCells + cell)];
  return {cur.x + d.x(), cur.y + d.y(), core::rotateYaw(ori, steps)};
}

double Planner::distance(const core::ObjectPose& a, const core::ObjectPose& b) const {
  const double dx = a.x - b.x, dy = a.y - b.y, w = angle_[a.ori * 72 + b.ori];
  return std::sqrt(dx * dx + dy * dy + w * w);
}

StateCheck Planner::checkState(const core::ObjectPose& s, int* obstacle) const {
  if (s.ori < 0 || s.ori >= 72) return StateCheck::BadOrientation;
  if (!std::isfinite(s.x) || !std::isfinite(s.y)) return StateCheck::NotFinite;
  const double sx = problem_.table.size_x_m, sy = problem_.table.size_y_m, tol = 1e-9;
  Quad q;
  for (int k = 0; k < 4; ++k) {
    q[k] = corners_[s.ori][k] + Eigen::Vector2d(s.x, s.y);
    if (q[k].x() < -tol || q[k].x() > sx + tol || q[k].y() < -tol || q[k].y() > sy + tol)
      return StateCheck::OffTable;
  }
  for (std::size_t i = 0; i < obstacle_corners_.size(); ++i)
    if (quadsOverlap(q, obstacle_corners_[i])) {
      if (obstacle) *obstacle = static_cast<int>(i);
      return StateCheck::InObstacle;
    }
  return StateCheck::Valid;
}

std::string Planner::stateProblem(const core::ObjectPose& s) const {
  int obstacle = -1;
  switch (checkState(s, &obstacle)) {
    case StateCheck::Valid: return "";
    case StateCheck::BadOrientation: return "orientation " + std::to_string(s.ori) + " is not 0..71";
    case StateCheck::NotFinite: return "position is not finite";
    case StateCheck::OffTable: return "footprint off the table";
    case StateCheck::InObstacle: return "inside obstacle " + std::to_string(obstacle);
  }
  return "";
}

bool Planner::insideTable(const core::ObjectPose& s) const {
  if (s.ori < 0 || s.ori >= 72 || !std::isfinite(s.x) || !std::isfinite(s.y)) return false;
  const double sx = problem_.table.size_x_m, sy = problem_.table.size_y_m, tol = 1e-9;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d q = corners_[s.ori][k] + Eigen::Vector2d(s.x, s.y);
    if (q.x() < -tol || q.x() > sx + tol || q.y() < -tol || q.y() > sy + tol) return false;
  }
  return true;
}

bool Planner::stateValid(const core::ObjectPose& s) const {
  if (!insideTable(s)) return false;
  if (obstacle_corners_.empty()) return true;
  Quad q;
  for (int k = 0; k < 4; ++k) q[k] = corners_[s.ori][k] + Eigen::Vector2d(s.x, s.y);
  for (const auto& o : obstacle_corners_)
    if (quadsOverlap(q, o)) return false;
  return true;
}

int Planner::pushRoll(const core::ObjectPose& s, int part) const {
  const Geom& g = geom(s.ori, part);
  if (!g.facet_side) return -1;
  const Eigen::Vector3d p(s.x + g.offset_W.x(), s.y + g.offset_W.y(), g.offset_W.z());
  for (int r = 0; r < 4; ++r)
    if (problem_.map->pushable(p, g.push_world[r])) return r;
  return -1;
}

bool Planner::pushClear(const core::ObjectPose& before, int part,
                        const core::ObjectPose& after) const {
  if (obstacle_corners_.empty()) return true;
  const Geom& g = geom(before.ori, part);
  const Eigen::Vector2d p(before.x + g.offset_W.x(), before.y + g.offset_W.y());
  Eigen::Vector2d d(g.push_dir_W.x(), g.push_dir_W.y());
  if (d.norm() > 1e-9) d.normalize();
  const Eigen::Vector2d a = p - d * params_.approach_m, b = p + d * L_;
  const Eigen::Vector2d c0(before.x, before.y), c1(after.x, after.y);
  // the object's sweep: halfway, still in its old orientation
  const core::ObjectPose mid{0.5 * (before.x + after.x), 0.5 * (before.y + after.y), before.ori};
  Quad qm;
  for (int k = 0; k < 4; ++k) qm[k] = corners_[mid.ori][k] + Eigen::Vector2d(mid.x, mid.y);
  for (std::size_t i = 0; i < problem_.obstacles.size(); ++i) {
    const Obstacle& o = problem_.obstacles[i];
    if (o.height_m > g.offset_W.z() && segmentHitsObstacle(a, b, o)) return false;
    if (segmentHitsObstacle(c0, c1, o)) return false;
    if (quadsOverlap(qm, obstacle_corners_[i])) return false;
  }
  return true;
}

// Grippable (algorithm 6's objectPartGrippable), decided here as:
//  - the thumb lies on a side facet (not the one on the table, not the top one);
//  - the object's thickness along the thumb axis (the distance between the thumb's facet and the
//    opposite one) is at most the gripper opening;
//  - the fingers do not point up (that would put the palm under the object, in the table);
//  - the part lies within finger length of the object's side the fingers enter from: along the
//    tip direction t, (part centre . t) + extent_t / 2 <= finger length.
bool Planner::grippable(int ori, int part, int roll) const {
  if (ori < 0 || ori >= 72 || part < 0 || part >= parts_ || roll < 0 || roll > 3) return false;
  const Geom& g = geom(ori, part);
  if (!g.facet_side) return false;
  const core::Axis facet = problem_.push_model->facet(part);
  if (axisExtent(dims_, facet) > params_.gripper_opening_m) return false;
  const core::Axis tip = core::gripperTipDirection(g.grasp_g[roll]);
  const Eigen::Vector3d t = core::axisVector(tip);
  if ((core::orientationRotation(ori) * t).z() > 0.5) return false;
  // part centre in the object frame: undo the world rotation of the offset (height excluded)
  const Eigen::Vector3d centre =
      core::orientationRotation(ori).transpose() *
      (g.offset_W - Eigen::Vector3d(0, 0, core::restingHeight(dims_, ori)));
  const double depth = centre.dot(t) + 0.5 * axisExtent(dims_, tip);
  return depth <= params_.finger_length_m + 1e-9;
}

std::optional<GraspChoice> Planner::graspAt(const core::ObjectPose& s, int part, int roll) const {
  if (!problem_.grasp_model || !grippable(s.ori, part, roll)) return std::nullopt;
  const Geom& g = geom(s.ori, part);
  const Eigen::Vector3d p(s.x + g.offset_W.x(), s.y + g.offset_W.y(), g.offset_W.z());
  if (!problem_.map->graspable(p, g.grasp_world[roll])) return std::nullopt;
  GraspChoice c;
  c.part = part;
  c.roll = roll;
  c.g = g.grasp_g[roll];
  c.world_ori = g.grasp_world[roll];
  c.position_W = p;
  c.probability = problem_.grasp_model->probability(s.ori, part, roll);
  c.observed = problem_.grasp_model->successes(core::canonicalOf(s.ori) / core::kYawSteps, part, roll) > 0;
  return c;
}

std::optional<GraspChoice> Planner::bestGrasp(const core::ObjectPose& s) const { return bestGrasp(s, params_.rule); }

std::optional<GraspChoice> Planner::bestGrasp(const core::ObjectPose& s, ActionRule rule) const {
  std::optional<GraspChoice> best;
  if (s.ori < 0 || s.ori >= 72) return best;
  double best_p = 0;  // algorithm 6: bestGraspSuccess starts at 0
  for (int p = 0; p < parts_; ++p)
    for (int r = 0; r < 4; ++r) {
      const auto c = graspAt(s, p, r);
      // beyond the paper: its rule takes a grasp that never lifted the object in the trials
      // (the prior's mass) when nothing better is graspable; the other rules never do
      if (c && (c->observed || rule == ActionRule::Paper) && c->probability > best_p)
        best_p = c->probability, best = c;
    }
  return best;
}

bool Planner::placeable(const core::ObjectPose& s, int part, int roll) const {
  return stateValid(s) && graspAt(s, part, roll).has_value();
}

namespace {
PlanAction graspAction(const GraspChoice& g, const core::ObjectPose& at) {
  PlanAction a;
  a.kind = ActionKind::Grasp;
  a.part = g.part;
  a.gripper_roll = g.roll;
  a.gripper_ori = g.g;
  a.gripper_world_ori = g.world_ori;
  a.gripper_position_W = g.position_W;
  a.before = at;
  a.expected = at;  // held where it was grasped, then carried
  a.probability = g.probability;
  return a;
}
}  // namespace

PlanAction Planner::placeAction(const GraspChoice& g, const core::ObjectPose& hold, const core::ObjectPose& place) const {
  PlanAction a = graspAction(g, hold);
  a.kind = ActionKind::Place;
  const auto at = graspAt(place, g.part, g.roll);
  a.gripper_world_ori = at->world_ori;
  a.gripper_position_W = at->position_W;
  a.expected = place;
  a.probability = 1.0;  // placing a held object is taken as certain
  return a;
}

PlanAction Planner::pushAction(const core::ObjectPose& before, int part, int roll,
                               const core::ObjectPose& after, double probability) const {
  const Geom& g = geom(before.ori, part);
  PlanAction a;
  a.kind = ActionKind::Push;
  a.part = part;
  a.gripper_roll = roll;
  a.gripper_ori = g.push_g[roll];
  a.gripper_world_ori = g.push_world[roll];
  a.gripper_position_W = Eigen::Vector3d(before.x, before.y, 0) + g.offset_W;
  a.push_direction_W = g.push_dir_W;
  a.before = before;
  a.expected = after;
  a.probability = probability;
  return a;
}

// ---------------------------------------------------------------------------------------------
// nearest neighbour (algorithm 3, exact): per orientation a grid of table cells; buckets whose
// orientation term alone exceeds the best distance are skipped, rings of cells stop as soon as
// their lower bound exceeds it.

void Planner::indexClear() {
  for (int h : touched_) head_[h] = -1;
  touched_.clear();
  std::fill(bucket_count_.begin(), bucket_count_.end(), 0);
}

void Planner::indexAdd(int node) {
  Node& n = nodes_[node];
  const int ix = std::clamp(static_cast<int>(n.pose.x / gcell_), 0, gx_ - 1);
  const int iy = std::clamp(static_cast<int>(n.pose.y / gcell_), 0, gy_ - 1);
  const int h = (n.pose.ori * gy_ + iy) * gx_ + ix;
  if (head_[h] < 0) touched_.push_back(h);
  n.next_in_cell = head_[h];
  head_[h] = node;
  ++bucket_count_[n.pose.ori];
}

int Planner::nearest(const core::ObjectPose& t, bool skip_goal_tried) const {
  int best = -1;
  double best2 = kInf;
  const int tx = std::clamp(static_cast<int>(t.x / gcell_), 0, gx_ - 1);
  const int ty = std::clamp(static_cast<int>(t.y / gcell_), 0, gy_ - 1);
  const int rmax = std::max(gx_, gy_);
  auto scanBucket = [&](int o) {
    const double w = angle_[t.ori * 72 + o], w2 = w * w;
    if (w2 >= best2) return;
    for (int r = 0; r <= rmax; ++r) {
      const double lb = std::max(0, r - 1) * gcell_;
      if (w2 + lb * lb >= best2) break;
      for (int iy = ty - r; iy <= ty + r; ++iy) {
        if (iy < 0 || iy >= gy_) continue;
        const bool edge_row = (iy == ty - r || iy == ty + r);
        for (int ix = tx - r; ix <= tx + r; ix += (edge_row || r == 0) ? 1 : 2 * r) {
          if (ix < 0 || ix >= gx_) continue;
          for (int k = head_[(o * gy_ + iy) * gx_ + ix]; k >= 0; k = nodes_[k].next_in_cell) {
            if (skip_goal_tried && nodes_[k].goal_tried) continue;
            const double dx = nodes_[k].pose.x - t.x, dy = nodes_[k].pose.y - t.y;
            const double d2 = dx * dx + dy * dy + w2;
            if (d2 < best2 || (d2 == best2 && k < best)) best2 = d2, best = k;
          }
        }
      }
    }
  };
  if (bucket_count_[t.ori] > 0) scanBucket(t.ori);
  for (int o = 0; o < 72; ++o)
    if (o != t.ori && bucket_count_[o] > 0) scanBucket(o);
  return best;  // -1 only when every node was skipped
}

core::ObjectPose Planner::randomState(std::mt19937_64& rng) const {
  core::ObjectPose s;
  for (int tries = 0; tries < 100; ++tries) {
    s.x = uniform01(rng) * problem_.table.size_x_m;
    s.y = uniform01(rng) * problem_.table.size_y_m;
    s.ori = uniformInt(rng, 72);
    if (stateValid(s)) break;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// RRT (algorithms 1-5)

bool Planner::localPushPlanner(const Search& s, int near, const core::ObjectPose& target,
                               const core::ObjectPose& goal, bool unobserved, bool grasps) {
  const auto& model = *problem_.push_model;
  core::ObjectPose cur = nodes_[near].pose;
  double best = distance(cur, target);
  double new_dist = best;
  int n_iter = 0, n_fail = 0;
  const int begin = static_cast<int>(actions_.size());
  double cost = nodes_[near].cost;
  bool reached = false;
  // the search's termination is checked at every step, so that no MaxIter / MaxFail / N makes
  // one extension outlast the request's time limit
  while (new_dist > s.p.eps_m && n_iter < s.p.max_iter && n_fail < s.p.max_fail && !s.stop.stop()) {
    const auto& cand = candidates_[cur.ori];
    if (cand.empty()) break;  // nothing pushable in this orientation
    for (int p : cand) allowed_[p] = pushRoll(cur, p);
    int sel_part = -1;
    core::ObjectPose sel_state;
    double sel_p = 0;
    std::optional<GraspChoice> sel_grasp;  // mixed RRT: a grasp, carry and place instead of a push
    if (s.p.rule == ActionRule::Paper) {
      // algorithm 5: N random pushes, each outcome sampled from the model; keep the closest
      const int nc = static_cast<int>(cand.size());
      for (int i = 0; i < s.p.pushes_per_step; ++i) {
        if ((i & 1023) == 1023 && s.stop.stop()) break;  // N up to 10^6: a long step
        const int p = cand[uniformInt(s.rng, nc)];
        if (allowed_[p] < 0) continue;  // not pushable in the map
        const auto out = model.sample(cur.ori, p, s.rng);
        if (out.probability <= 0) continue;
        const core::ObjectPose s2 = outcomeState(cur, out.cell, out.ori);
        const double d = distance(s2, target);
        if (d >= best) continue;
        if (!stateValid(s2) || !pushClear(cur, p, s2)) continue;
        best = d, sel_part = p, sel_state = s2, sel_p = out.probability;
      }
    } else {
      // ours: every observed outcome of every pushable part is a candidate, scored by
      // expected progress p * (bestDist - d) ("progress") or by its probability ("probability").
      // Observed outcomes alone may never reach the goal (a sparse model on a map that allows
      // few pushes: on the iCub map no observed push carries the object into the goal region,
      // the paper's rule gets there only through outcomes sampled from their prior mass). So
      // when `unobserved` (towards the goal, after the search stalled) and no observed outcome
      // gets closer, the unobserved outcomes are candidates too, scored the same way by their
      // posterior probability: an improbable push is taken only where no likely one helps.
      const int c = core::canonicalOf(cur.ori) / 12;
      double sel_score = -kInf, sel_d = kInf;
      auto consider = [&](int p, int cell, int ori, double q) {
        const core::ObjectPose s2 = outcomeState(cur, cell, ori);
        const double d = distance(s2, target);
        if (d >= best) return;
        const double score = s.p.rule == ActionRule::Progress ? q * (best - d) : q;
        if (score < sel_score - 1e-12 || (std::abs(score - sel_score) <= 1e-12 && d >= sel_d))
          return;
        if (!stateValid(s2) || !pushClear(cur, p, s2)) return;
        sel_score = score, sel_d = d, sel_part = p, sel_state = s2;
        sel_p = model.probability(cur.ori, p, cell, ori);
      };
      // a push whose observed outcomes put the footprint off the table top with more than
      // max_edge_risk probability is not taken: the executed push may land on any of them
      // (an outcome moves the centre by at most 1.5 L per axis: far from the edges, none can)
      const double margin = 1.5 * L_ + footprint_radius_;
      const bool near_edge = cur.x < margin || cur.y < margin || cur.x > problem_.table.size_x_m - margin ||
                             cur.y > problem_.table.size_y_m - margin;
      for (int p : cand) {
        if (allowed_[p] < 0) continue;
        const Support& sup = support_[c * parts_ + p];
        double off = 0;
        for (std::size_t k = 0; near_edge && k < sup.p.size(); ++k)
          if (!insideTable(outcomeState(cur, sup.cell[k], sup.ori[k]))) off += sup.p[k];
        if (off > s.p.max_edge_risk) {
          allowed_[p] = -1;
          continue;
        }
        for (std::size_t k = 0; k < sup.p.size(); ++k)
          consider(p, sup.cell[k], sup.ori[k], sup.p[k]);
      }
      if (grasps) {
        // the mixed RRT (our rules): a grasp, carry and place towards the target competes with
        // the pushes, scored the same way; the carry keeps the face, the place takes the yaw
        // closest to the target's
        const int fam = core::canonicalOf(cur.ori);
        int yaw = 0;
        for (int k = 1; k < core::kYawSteps; ++k)
          if (angle_[(fam + k) * 72 + target.ori] < angle_[(fam + yaw) * 72 + target.ori]) yaw = k;
        const core::ObjectPose q{target.x, target.y, fam + yaw};
        const double d = distance(q, target);
        if (d < best && stateValid(q)) {
          for (int part = 0; part < parts_; ++part)
            for (int roll = 0; roll < 4; ++roll) {
              const auto g = graspAt(cur, part, roll);
              if (!g || !g->observed) continue;
              const double score = s.p.rule == ActionRule::Progress ? g->probability * (best - d) : g->probability;
              if (score <= sel_score + 1e-12 || !placeable(q, part, roll)) continue;
              sel_score = score, sel_d = d, sel_part = part, sel_state = q, sel_p = g->probability, sel_grasp = g;
            }
        }
      }
      if (sel_part < 0 && unobserved && !grasps && model.priorAlpha() > 0) {
        for (int p : cand) {
          if (allowed_[p] < 0) continue;
          const Support& sup = support_[c * parts_ + p];
          if (sup.p.empty()) continue;  // an unobserved row: nothing is known of this push
          const double q = sup.prior_p;
          for (int o = 0; o < learning::kOutcomes; ++o)
            if (model.count(c, p, o) <= 0) consider(p, o / 72, o % 72, q);
        }
      }
      if (sel_part >= 0) best = sel_d;
    }
    if (sel_part < 0) {
      ++n_fail;
      continue;
    }
    if (sel_grasp) {
      actions_.push_back(graspAction(*sel_grasp, cur));
      actions_.push_back(placeAction(*sel_grasp, cur, sel_state));
    } else {
      actions_.push_back(pushAction(cur, sel_part, allowed_[sel_part], sel_state, sel_p));
    }
    cost += 1.0 - sel_p;
    cur = sel_state;
    ++n_iter;
    new_dist = best;
    if (distance(cur, goal) <= s.p.goal_threshold_m) {
      reached = true;
      break;
    }
  }
  const int end = static_cast<int>(actions_.size());
  if (end == begin) return false;  // no push found: the tree does not grow
  Node n;
  n.pose = cur;
  n.parent = near;
  n.action_begin = begin;
  n.action_end = end;
  n.cost = cost;
  nodes_.push_back(n);
  indexAdd(static_cast<int>(nodes_.size()) - 1);
  return reached;
}

Planner::RrtResult Planner::rrt(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal,
                                const Termination& stop, bool grasps) {
  nodes_.clear();
  actions_.clear();
  indexClear();
  Node root;
  root.pose = start;
  nodes_.push_back(root);
  indexAdd(0);
  RrtResult res;
  double best_d = distance(start, goal);
  int last_progress = 0;  // target count when the closest node to the goal last improved
  if (best_d <= s.p.goal_threshold_m) {
    res.solved = true;
    return res;
  }
  const Search sub{s.p, stop, s.rng, s.seed};  // the local planner stops with this RRT
  while (true) {
    res.stop = stop.check();
    if (res.stop != StopReason::None) break;
    // algorithm 2: the goal with probability p, else a random state
    const bool to_goal = uniform01(s.rng) < s.p.goal_bias;
    const core::ObjectPose target = to_goal ? goal : randomState(s.rng);
    ++res.targets;
    int near = to_goal && s.p.goal_once ? nearest(target, true) : -1;
    if (near < 0) near = nearest(target);
    if (to_goal) nodes_[near].goal_tried = true;
    const std::size_t before = nodes_.size();
    const bool unobserved =
        to_goal && res.targets - last_progress > s.p.unobserved_after;
    const bool reached = localPushPlanner(sub, near, target, goal, unobserved, grasps);
    stop.countTarget();  // after the extension: its last target is extended like the others
    if (nodes_.size() > before) {
      const int k = static_cast<int>(nodes_.size()) - 1;
      const double d = distance(nodes_[k].pose, goal);
      if (d < best_d) best_d = d, res.best = k, last_progress = res.targets;
    }
    if (reached) {
      res.solved = true;
      res.stop = StopReason::None;
      res.best = static_cast<int>(nodes_.size()) - 1;
      break;
    }
  }
  return res;
}

void Planner::appendPath(int node, Plan& plan) const {
  appendPath(PushTree{nodes_, actions_}, node, plan);
}

void Planner::appendPath(const PushTree& tree, int node, Plan& plan) const {
  const int offset = static_cast<int>(plan.tree.size());
  plan.tree.reserve(plan.tree.size() + tree.nodes.size());
  for (const auto& n : tree.nodes)
    plan.tree.push_back({n.pose, n.parent < 0 ? -1 : n.parent + offset});
  std::vector<int> chain;
  for (int k = node; k >= 0; k = tree.nodes[static_cast<std::size_t>(k)].parent) chain.push_back(k);
  std::reverse(chain.begin(), chain.end());
  for (int k : chain) {
    plan.path_nodes.push_back(k + offset);
    for (int a = tree.nodes[static_cast<std::size_t>(k)].action_begin; a < tree.nodes[static_cast<std::size_t>(k)].action_end; ++a)
      plan.actions.push_back(tree.actions[static_cast<std::size_t>(a)]);
  }
}

void Planner::finishPlan(Plan& plan) const {
  plan.cost = 0;
  plan.success_probability = 1;
  for (const auto& a : plan.actions) {
    plan.cost += 1.0 - a.probability;
    plan.success_probability *= a.probability;
  }
  plan.final_pose = plan.actions.empty() ? plan.start : plan.actions.back().expected;
  plan.distance = distance(plan.final_pose, plan.goal);
}

std::string Planner::stopText(const Search& s, StopReason why, int targets) const {
  const std::string after = " after " + std::to_string(targets) + " targets";
  switch (why) {
    case StopReason::Time: return "time limit of " + std::to_string(s.p.time_limit_s) + " s reached" + after;
    case StopReason::Cancelled: return "cancelled" + after;
    case StopReason::Targets:
    case StopReason::None: break;
  }
  return "no path within " + std::to_string(s.p.goal_threshold_m) + " m of the goal" + after;
}

Plan Planner::solvePush(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal,
                        int max_targets, bool grasps, PushTree* tree) {
  Plan plan;
  plan.seed = s.seed;
  plan.mode = PlanMode::Push;
  plan.start = start;
  plan.goal = goal;
  const RrtResult res = rrt(s, start, goal, s.stop || Termination::targets(max_targets), grasps);
  plan.targets = res.targets;
  appendPath(res.best, plan);
  finishPlan(plan);
  if (tree) tree->nodes = nodes_, tree->actions = actions_;
  if (res.solved) {
    plan.status = PlanStatus::Solved;
  } else {
    plan.reason = stopText(s, res.stop, res.targets);
    plan.status = plan.distance < distance(start, goal) - 1e-12 ? PlanStatus::Approximate
                                                                 : PlanStatus::Failed;
  }
  return plan;
}

// ---------------------------------------------------------------------------------------------
// grasp (algorithm 6) + carry + place


Plan Planner::solveGrasp(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) {
  Plan plan;
  plan.mode = PlanMode::Grasp;
  plan.start = start;
  plan.goal = goal;
  plan.tree.push_back({start, -1});
  plan.path_nodes.push_back(0);
  const auto g = bestGrasp(start, s.p.rule);
  if (!g) {
    plan.status = PlanStatus::Failed;
    plan.reason = "no graspable, grippable grasp at the start";
    finishPlan(plan);
    return plan;
  }
  plan.actions.push_back(graspAction(*g, start));
  // carry keeps the grasp: only the yaw of the object can change; place where graspable
  const int family = core::canonicalOf(start.ori);
  core::ObjectPose place;
  bool found = false;
  StopReason stopped = StopReason::None;
  if (core::canonicalOf(goal.ori) == family && placeable(goal, g->part, g->roll)) {
    place = goal, found = true;
  } else {
    // the place scan: a grid of place_step_m, all 12 yaws; the termination is checked once
    // per grid row, so a fine step ends with the best place found by the time limit
    double best = kInf;
    const double step = s.p.place_step_m;
    const long long nx = static_cast<long long>(problem_.table.size_x_m / step) + 1;
    const long long ny = static_cast<long long>(problem_.table.size_y_m / step) + 1;
    for (int k = 0; k < 12 && stopped == StopReason::None; ++k)
      for (long long ix = 0; ix < nx; ++ix) {
        if ((stopped = s.stop.check()) != StopReason::None) break;
        for (long long iy = 0; iy < ny; ++iy) {
          const core::ObjectPose q{static_cast<double>(ix) * step, static_cast<double>(iy) * step, family + k};
          const double d = distance(q, goal);
          if (d < best && placeable(q, g->part, g->roll)) best = d, place = q, found = true;
        }
      }
  }
  const std::string cut = stopped == StopReason::Time ? " (time limit of " + std::to_string(s.p.time_limit_s) +
                                                            " s reached in the place search)"
                          : stopped == StopReason::None ? std::string()
                                                        : " (" + stopReasonName(stopped) + " in the place search)";
  if (!found) {
    plan.status = PlanStatus::Failed;
    plan.reason = "the grasp cannot be placed anywhere on the table" + cut;
    finishPlan(plan);
    return plan;
  }
  plan.actions.push_back(placeAction(*g, start, place));
  plan.tree.push_back({place, 0});
  plan.path_nodes.push_back(1);
  finishPlan(plan);
  plan.status = plan.distance <= s.p.goal_threshold_m ? PlanStatus::Solved
                                                           : PlanStatus::Approximate;
  if (plan.status != PlanStatus::Solved)
    plan.reason = "the goal cannot be reached by grasp and place; placed at the nearest pose" +
                  (stopped == StopReason::None ? std::string() : " found" + cut);
  return plan;
}

// ---------------------------------------------------------------------------------------------
// mixed (section IV-A3)

Plan Planner::solveMixed(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) {
  // every stage shares the search's termination: a stage that starts after the time limit
  // returns at once, and the answer is the best of what was found by then
  std::mt19937_64& rng = s.rng;
  int targets = 0;
  // the push-only path
  Plan push = solvePush(s, start, goal, s.p.max_targets);
  targets += push.targets;
  const double push_cost = push.status == PlanStatus::Solved ? push.cost : -1;

  auto around = [&](const core::ObjectPose& c, int ori) {
    const double r = s.p.mixed_radius_m * std::sqrt(uniform01(rng));
    const double a = 2 * kPi * uniform01(rng);
    return core::ObjectPose{c.x + r * std::cos(a), c.y + r * std::sin(a), ori};
  };

  // stage 1: grasp at the start, or push to a nearby pose where a grasp is possible
  Plan pre;
  bool have_pre = false;
  core::ObjectPose hold = start;
  std::optional<GraspChoice> grasp = bestGrasp(start, s.p.rule);
  double pre_cost = 0;
  if (!grasp) {
    double best = kInf;
    for (int i = 0; i < s.p.mixed_samples && !s.stop.stop(); ++i) {
      const int ori = uniform01(rng) < 0.5 ? start.ori : uniformInt(rng, 72);
      const core::ObjectPose c = around(start, ori);
      if (!stateValid(c) || !bestGrasp(c, s.p.rule)) continue;
      Plan p = solvePush(s, start, c, s.p.mixed_targets);
      targets += p.targets;
      if (p.status != PlanStatus::Solved) continue;
      const auto g = bestGrasp(p.final_pose, s.p.rule);
      if (!g) continue;
      const double cost = p.cost + (1.0 - g->probability);
      if (cost < best) best = cost, pre = std::move(p), grasp = g, have_pre = true;
    }
    if (have_pre) hold = pre.final_pose, pre_cost = pre.cost;
  }
  // stage 2: place at the goal, or place nearby and push to the goal
  Plan post;
  bool have_post = false, placed = false;
  core::ObjectPose place;
  double post_cost = 0;
  if (grasp) {
    const int family = core::canonicalOf(hold.ori);
    if (core::canonicalOf(goal.ori) == family && placeable(goal, grasp->part, grasp->roll)) {
      place = goal, placed = true;
    } else {
      double best = kInf;
      for (int i = 0; i < s.p.mixed_samples && !s.stop.stop(); ++i) {
        // prefer the goal's yaw when the goal is in the held object's family
        const int yaw = core::canonicalOf(goal.ori) == family && uniform01(rng) < 0.5
                            ? core::yawStep(goal.ori)
                            : uniformInt(rng, 12);
        const core::ObjectPose q = around(goal, family + yaw);
        if (!placeable(q, grasp->part, grasp->roll)) continue;
        Plan p = solvePush(s, q, goal, s.p.mixed_targets);
        targets += p.targets;
        if (p.status != PlanStatus::Solved) continue;
        if (p.cost < best) best = p.cost, post = std::move(p), place = q, have_post = true;
      }
      placed = have_post;
      post_cost = have_post ? post.cost : 0;
    }
  }
  const bool grasp_ok = grasp.has_value() && placed;
  const double grasp_cost = grasp_ok ? pre_cost + (1.0 - grasp->probability) + post_cost : -1;
  const bool take_grasp = grasp_ok && (push_cost < 0 || grasp_cost < push_cost);
  if (!take_grasp) return pushOnly(std::move(push), push_cost, grasp_cost, targets);
  return assembleMixed(s, start, goal, have_pre ? &pre : nullptr, hold, *grasp, place,
                       have_post ? &post : nullptr, push_cost, grasp_cost, targets);
}

Plan Planner::pushOnly(Plan push, double push_cost, double grasp_cost, int targets) const {
  push.mode = PlanMode::Mixed;
  push.push_only_cost = push_cost;
  push.grasp_path_cost = grasp_cost;
  push.targets = targets;
  if (push.status != PlanStatus::Solved && push.reason.empty())
    push.reason = "neither a push path nor a grasp path was found";
  else if (push.status != PlanStatus::Solved)
    push.reason += "; no grasp path either";
  return push;
}

Plan Planner::assembleMixed(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal,
                            const Plan* pre, const core::ObjectPose& hold, const GraspChoice& grasp,
                            const core::ObjectPose& place, const Plan* post, double push_cost,
                            double grasp_cost, int targets) const {
  // push -> grasp -> carry -> place -> push
  Plan plan;
  plan.seed = s.seed;
  plan.mode = PlanMode::Mixed;
  plan.start = start;
  plan.goal = goal;
  plan.push_only_cost = push_cost;
  plan.grasp_path_cost = grasp_cost;
  auto append = [&](const Plan& p) {
    const int offset = static_cast<int>(plan.tree.size());
    for (const auto& n : p.tree) plan.tree.push_back({n.pose, n.parent < 0 ? -1 : n.parent + offset});
    for (int k : p.path_nodes) plan.path_nodes.push_back(k + offset);
    for (const auto& a : p.actions) plan.actions.push_back(a);
  };
  if (pre) append(*pre);
  else {
    plan.tree.push_back({start, -1});
    plan.path_nodes.push_back(0);
  }
  plan.actions.push_back(graspAction(grasp, hold));
  plan.actions.push_back(placeAction(grasp, hold, place));
  if (post) append(*post);
  else {
    plan.tree.push_back({place, -1});
    plan.path_nodes.push_back(static_cast<int>(plan.tree.size()) - 1);
  }
  plan.targets = targets;
  finishPlan(plan);
  plan.status = plan.distance <= s.p.goal_threshold_m ? PlanStatus::Solved
                                                           : PlanStatus::Approximate;
  return plan;
}

Plan Planner::solveMixedByProbability(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) {
  // Beyond the paper (rules other than its own): the most probable of the push-only path, the
  // staged paths push -> grasp -> carry -> place -> push and the mixed RRT. Staged holding poses
  // are the start, the push tree's most probable node from which a grasp can be placed at the
  // goal, and poses near the start reached by pushes (some in the goal's face family, so a
  // topple can come before the carry); every graspable grasp of a hold counts, not only the most
  // probable one, since the carry keeps it and the place must accept it.
  std::mt19937_64& rng = s.rng;
  int targets = 0;
  PushTree tree;  // the push-only tree, as a value: its nodes are holds too
  Plan push = solvePush(s, start, goal, s.p.max_targets, false, &tree);
  targets += push.targets;
  const double push_cost = push.status == PlanStatus::Solved ? push.cost : -1;
  const double push_p = push.status == PlanStatus::Solved ? push.success_probability : 0;
  const int goal_family = core::canonicalOf(goal.ori);

  struct Hold {
    std::optional<Plan> pre;
    core::ObjectPose pose;
    double p = 1;
  };
  std::vector<Hold> holds{{std::nullopt, start, 1.0}};
  {
    // every node of the push-only tree is a pose the pushes reach: the most probable one where
    // a grasp can be placed at the goal directly is a hold
    std::vector<double> node_p(tree.nodes.size(), 1.0);
    int best_node = -1;
    double best_node_p = 0;
    for (std::size_t k = 1; k < tree.nodes.size(); ++k) {
      const Node& n = tree.nodes[k];
      double pk = node_p[static_cast<std::size_t>(n.parent)];
      for (int a = n.action_begin; a < n.action_end; ++a) pk *= tree.actions[static_cast<std::size_t>(a)].probability;
      node_p[k] = pk;
      if (!(pk > best_node_p) || core::canonicalOf(n.pose.ori) != goal_family) continue;
      for (int part = 0; part < parts_ && best_node != static_cast<int>(k); ++part)
        for (int roll = 0; roll < 4; ++roll) {
          const auto g = graspAt(n.pose, part, roll);
          if (g && g->observed && placeable(goal, part, roll)) {
            best_node = static_cast<int>(k), best_node_p = pk;
            break;
          }
        }
    }
    if (best_node > 0) {
      Plan pre;
      pre.mode = PlanMode::Push;
      pre.start = start;
      pre.goal = tree.nodes[static_cast<std::size_t>(best_node)].pose;
      appendPath(tree, best_node, pre);
      finishPlan(pre);
      pre.status = PlanStatus::Solved;
      const core::ObjectPose at = pre.final_pose;
      holds.push_back({std::move(pre), at, best_node_p});
    }
  }
  for (int i = 0; i < s.p.mixed_samples && !s.stop.stop(); ++i) {
    const double u = uniform01(rng);
    const int ori = u < 1.0 / 3 ? start.ori
                    : u < 2.0 / 3 ? goal_family + (uniform01(rng) < 0.5 ? core::yawStep(goal.ori) : uniformInt(rng, 12))
                                  : uniformInt(rng, 72);
    const double r = s.p.mixed_radius_m * std::sqrt(uniform01(rng));
    const double a = 2 * kPi * uniform01(rng);
    const core::ObjectPose c{start.x + r * std::cos(a), start.y + r * std::sin(a), ori};
    if (!stateValid(c) || !bestGrasp(c, s.p.rule)) continue;
    Plan p = solvePush(s, start, c, s.p.mixed_targets);
    targets += p.targets;
    if (p.status != PlanStatus::Solved || !(p.success_probability > 0)) continue;
    const core::ObjectPose at = p.final_pose;
    const double pp = p.success_probability;
    holds.push_back({std::move(p), at, pp});
  }

  // best grasp path: a direct place at the goal, or a place near it and a push path
  double best_p = 0;
  const Hold* best_hold = nullptr;
  GraspChoice best_grasp;
  core::ObjectPose best_place;
  std::optional<Plan> best_post;
  for (const Hold& h : holds) {
    if (core::canonicalOf(h.pose.ori) != goal_family) continue;
    for (int part = 0; part < parts_; ++part)
      for (int roll = 0; roll < 4; ++roll) {
        const auto g = graspAt(h.pose, part, roll);
        if (!g || !g->observed || !(h.p * g->probability > best_p) || !placeable(goal, part, roll)) continue;
        best_p = h.p * g->probability, best_hold = &h, best_grasp = *g, best_place = goal, best_post.reset();
      }
  }
  for (const Hold& h : holds) {
    const auto g = bestGrasp(h.pose, s.p.rule);
    if (!g || !(h.p * g->probability > best_p)) continue;  // cannot beat the best so far
    const int family = core::canonicalOf(h.pose.ori);
    for (int i = 0; i < s.p.mixed_samples && !s.stop.stop(); ++i) {
      const int yaw = family == goal_family && uniform01(rng) < 0.5 ? core::yawStep(goal.ori) : uniformInt(rng, 12);
      const double r = s.p.mixed_radius_m * std::sqrt(uniform01(rng));
      const double a = 2 * kPi * uniform01(rng);
      const core::ObjectPose q{goal.x + r * std::cos(a), goal.y + r * std::sin(a), family + yaw};
      if (!placeable(q, g->part, g->roll)) continue;
      Plan p = solvePush(s, q, goal, s.p.mixed_targets);
      targets += p.targets;
      const double score = h.p * g->probability * p.success_probability;
      if (p.status != PlanStatus::Solved || !(score > best_p)) continue;
      best_p = score, best_hold = &h, best_grasp = *g, best_place = q, best_post = std::move(p);
    }
  }
  // the mixed RRT: grasp-and-place as one more action of the tree (chains such as grasp, place,
  // topple, grasp, place that the staged path above cannot express)
  Plan tree_plan = solvePush(s, start, goal, s.p.max_targets, /*grasps=*/true);
  targets += tree_plan.targets;
  const double tree_p = tree_plan.status == PlanStatus::Solved ? tree_plan.success_probability : 0;
  if (tree_p > best_p && tree_p > push_p) {
    tree_plan.mode = PlanMode::Mixed;
    tree_plan.push_only_cost = push_cost;
    tree_plan.grasp_path_cost = tree_plan.cost;
    tree_plan.targets = targets;
    return tree_plan;
  }
  if (!best_hold || !(best_p > push_p)) return pushOnly(std::move(push), push_cost, best_hold ? 1.0 - best_p : -1, targets);
  Plan plan = assembleMixed(s, start, goal, best_hold->pre ? &*best_hold->pre : nullptr, best_hold->pose,
                            best_grasp, best_place, best_post ? &*best_post : nullptr, push_cost, 0, targets);
  plan.grasp_path_cost = plan.cost;
  return plan;
}

// ---------------------------------------------------------------------------------------------

Plan Planner::solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
                    std::uint64_t seed, const Termination& stop) {
  return solve(start, goal, mode, seed, params_, stop);
}

Plan Planner::solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
                    std::uint64_t seed, const PlannerParams& search, const Termination& stop) {
  const auto t0 = Termination::Clock::now();
  if (&search != &params_) {
    search.validate();
    const std::string differs = modelParameterDifference(params_, search);
    if (!differs.empty())
      throw std::invalid_argument("planner: " + differs + " is a model parameter, fixed when the planner is built");
  }
  // one termination for the whole call: the time limit from now, and the caller's
  const Termination until = stop || Termination::after(search.time_limit_s);
  std::mt19937_64 rng(seed);
  const Search s{search, until, rng, seed};
  Plan plan;
  plan.start = start;
  plan.goal = goal;
  plan.seed = seed;
  plan.mode = mode;
  // the start is where the object is: a footprint that overhangs the table edge (after a push
  // near it) is still a start; only a centre off the table or an obstacle overlap is not
  int start_obstacle = -1, goal_obstacle = -1;
  StateCheck bad_start = checkState(start, &start_obstacle);
  if (bad_start == StateCheck::OffTable && start.x >= 0 && start.y >= 0 && start.x <= problem_.table.size_x_m &&
      start.y <= problem_.table.size_y_m)
    bad_start = StateCheck::Valid;
  const StateCheck bad_goal = checkState(goal, &goal_obstacle);
  if (bad_start != StateCheck::Valid || bad_goal != StateCheck::Valid) {
    const bool start_bad = bad_start != StateCheck::Valid;
    plan.status = start_bad ? PlanStatus::InvalidStart : PlanStatus::InvalidGoal;
    plan.reason = start_bad ? "invalid start: " + stateProblem(start) : "invalid goal: " + stateProblem(goal);
    plan.final_pose = start;
    if (start.ori >= 0 && start.ori < 72 && goal.ori >= 0 && goal.ori < 72)
      plan.distance = distance(start, goal);
    plan.tree.push_back({start, -1});
    plan.path_nodes.push_back(0);
    return plan;
  }
  if (mode != PlanMode::Push && !problem_.grasp_model)
    throw std::invalid_argument("planner: grasp and mixed modes need a grasp model");
  switch (mode) {
    case PlanMode::Push: plan = solvePush(s, start, goal, search.max_targets); break;
    case PlanMode::Grasp: plan = solveGrasp(s, start, goal); break;
    case PlanMode::Mixed:
      plan = search.rule == ActionRule::Paper ? solveMixed(s, start, goal) : solveMixedByProbability(s, start, goal);
      break;
  }
  plan.seed = seed;
  plan.time_ms = std::chrono::duration<double, std::milli>(Termination::Clock::now() - t0).count();
  return plan;
}

}  // namespace pushgrasp::planning
