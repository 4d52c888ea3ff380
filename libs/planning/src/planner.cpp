#include "pushgrasp/planning/planner.hpp"
#include "planner_internal.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace pushgrasp::planning {

using detail::graspAction;
using detail::kInf;
using detail::kPi;
using detail::uniform01;
using detail::uniformInt;

namespace {

using Quad = std::array<Eigen::Vector2d, 4>;

// a probability in a plan's reason: two decimals
std::string riskText(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", p);
  return buf;
}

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
    // bounds: an obstacle within the reach of a table top (core::kMaxTableSizeM)
    if (std::abs(c[0]) > 100 || std::abs(c[1]) > 100) o.fail("center_m", "expected coordinates within 100 m");
    if (h[0] > 100 || h[1] > 100) o.fail("half_size_m", "expected half sizes of at most 100 m");
    ob.yaw = o.has("yaw_deg") ? o.number("yaw_deg", -360.0, 360.0) * kPi / 180.0 : 0.0;
    ob.height_m = o.has("height_m") ? o.number("height_m", 1e-6, 100.0) : 0.1;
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
  // the map's layer of cells at each part point's height (-1: off the grid)
  {
    const reachability::ReachMap& map = *problem_.map;
    for (Geom& g : geom_) {
      const double iz = map.cell_size_m > 0 && std::isfinite(g.offset_W.z())
                            ? std::floor((g.offset_W.z() - map.origin_W.z()) / map.cell_size_m)
                            : -1;
      g.map_iz = iz >= 0 && iz < map.nz ? static_cast<int>(iz) : -1;
    }
  }
  // grippability of every (ori, part, roll): geometry and parameters only, fixed from here on
  for (int ori = 0; ori < 72; ++ori)
    for (int p = 0; p < parts_; ++p)
      for (int r = 0; r < 4; ++r) geom_[ori * parts_ + p].grippable[static_cast<std::size_t>(r)] = computeGrippable(ori, p, r);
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
}

Planner::Scratch::Scratch(int cells, int parts)
    : head(static_cast<std::size_t>(72) * cells, -1), bucket_count(72, 0), ori_nodes(72), allowed(parts, -1) {
  nodes.reserve(1024);
  actions.reserve(1024 * 3);
}

// ---------------------------------------------------------------------------------------------
// states, pushes, grasps

core::ObjectPose Planner::outcomeState(const core::ObjectPose& cur, int cell, int ori) const {
  const int steps = core::yawStep(cur.ori);
  const Eigen::Vector2d& d = outcome_offset_[static_cast<std::size_t>(steps * core::kGridCells + cell)];
  // core::rotateYaw for a valid orientation and a step of 0..11, without its checks
  const int yaw = ori % core::kYawSteps + steps;
  return {cur.x + d.x(), cur.y + d.y(), ori - ori % core::kYawSteps + (yaw < core::kYawSteps ? yaw : yaw - core::kYawSteps)};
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
  // the map cell of the part point (ReachMap::cellOf's arithmetic; its height, and so its layer
  // of cells, is fixed per orientation and part), one cell for the four rolls
  if (g.map_iz < 0 || !std::isfinite(s.x) || !std::isfinite(s.y)) return -1;
  const reachability::ReachMap& map = *problem_.map;
  const double ix = std::floor((s.x + g.offset_W.x() - map.origin_W.x()) / map.cell_size_m);
  const double iy = std::floor((s.y + g.offset_W.y() - map.origin_W.y()) / map.cell_size_m);
  if (ix < 0 || iy < 0 || ix >= map.nx || iy >= map.ny) return -1;
  const std::size_t base = map.entry(map.cellIndex(static_cast<int>(ix), static_cast<int>(iy), g.map_iz), 0);
  for (int r = 0; r < 4; ++r)
    if (map.push[base + static_cast<std::size_t>(g.push_world[r])] != 0) return r;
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
  return geom(ori, part).grippable[static_cast<std::size_t>(roll)];
}

bool Planner::computeGrippable(int ori, int part, int roll) const {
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

bool Planner::refusedAt(const Scratch& w, const core::ObjectPose& at, ActionKind kind, int part) const {
  if (w.refused.empty() || at.x != w.start.x || at.y != w.start.y || at.ori != w.start.ori) return false;
  return std::find(w.refused.begin(), w.refused.end(), RefusedAction{kind, part}) != w.refused.end();
}

std::optional<GraspChoice> Planner::bestGrasp(const core::ObjectPose& s, ActionRule rule, const Scratch* w) const {
  std::optional<GraspChoice> best;
  if (s.ori < 0 || s.ori >= 72) return best;
  double best_p = 0;  // algorithm 6: bestGraspSuccess starts at 0
  for (int p = 0; p < parts_; ++p)
    for (int r = 0; r < 4; ++r) {
      if (w && refusedAt(*w, s, ActionKind::Grasp, p)) break;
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

PlanAction detail::graspAction(const GraspChoice& g, const core::ObjectPose& at) {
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

Plan Planner::solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
                    std::uint64_t seed, const Termination& stop) const {
  return solve(start, goal, mode, seed, params_, stop);
}

Plan Planner::solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
                    std::uint64_t seed, const PlannerParams& search, const Termination& stop) const {
  return solve(start, goal, mode, seed, search, {}, stop);
}

Plan Planner::solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
                    std::uint64_t seed, const PlannerParams& search, const std::vector<RefusedAction>& refused,
                    const Termination& stop) const {
  const auto t0 = Termination::Clock::now();
  if (refused.size() > static_cast<std::size_t>(kMaxRefusedActions))
    throw std::invalid_argument("planner: " + std::to_string(refused.size()) + " refused actions: at most " +
                                std::to_string(kMaxRefusedActions));
  for (const RefusedAction& r : refused)
    if ((r.kind != ActionKind::Push && r.kind != ActionKind::Grasp) || r.part < 0 || r.part >= parts_)
      throw std::invalid_argument("planner: a refused action must be a push or grasp on a part 0.." +
                                  std::to_string(parts_ - 1) + " (part " + std::to_string(r.part) + ")");
  if (&search != &params_) {
    search.validate();
    const std::string differs = modelParameterDifference(params_, search);
    if (!differs.empty())
      throw std::invalid_argument("planner: " + differs + " is a model parameter, fixed when the planner is built");
  }
  // one termination for the whole call: the time limit from now, and the caller's
  const Termination until = stop || Termination::after(search.time_limit_s);
  std::mt19937_64 rng(seed);
  Scratch w(gx_ * gy_, parts_);
  w.start = start;
  w.refused = refused;
  const Search s{search, until, rng, seed, actionSelector(search.rule), w};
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
  const auto run = [&](const Search& with) {
    switch (mode) {
      case PlanMode::Push: return solvePush(with, start, goal, with.p.max_targets);
      case PlanMode::Grasp: return solveGrasp(with, start, goal);
      case PlanMode::Mixed:
        return with.p.rule == ActionRule::Paper ? solveMixed(with, start, goal) : solveMixedByProbability(with, start, goal);
    }
    return Plan{};
  };
  plan = run(s);
  // a start where every push was left out for the edge risk and nothing else leads on (a box
  // pushed close to an edge, where no grasp reaches it) is a dead end under that limit: the
  // object stays there and the task fails. A push that risks the edge is then the only way on.
  // The rescue takes as little risk as it can: first only the start's least risky pushes, then
  // any push from the start, every later state keeping the limit (a plan made without the limit
  // everywhere walked the box along the edge, push after risky push: 8 of the 11 tasks of the
  // learning bench's seed 1 that were not reached fell off that way); only when neither finds a
  // plan, the search runs without the limit. The plan's probability counts the risk (each step's
  // probability is its outcome's). The time limit is the same, shared by every search.
  if (plan.status == PlanStatus::Failed && plan.actions.empty() && w.edge_refused_at_start && search.max_edge_risk < 1) {
    const double least = w.start_min_edge_risk;
    const std::string limit = "every push from the start risked the table edge beyond max_edge_risk " + std::to_string(search.max_edge_risk);
    struct Rescue {
      double start_limit;  // the limit of the pushes from the start
      bool everywhere;     // the limit lifted at every state
      std::string reason;
    };
    const Rescue rescues[] = {
        {least, false, limit + ": planned with the least risky push from the start (risk " + riskText(least) + "), the limit kept after it"},
        {1, false, limit + ": planned with any push from the start, the limit kept after it"},
        {1, true, limit + ": planned without that limit"}};
    for (const Rescue& r : rescues) {
      if (r.start_limit < least) continue;
      PlannerParams lifted = search;
      if (r.everywhere) lifted.max_edge_risk = 1;
      Scratch w2(gx_ * gy_, parts_);
      w2.start = start;
      w2.refused = refused;
      w2.start_edge_limit = r.start_limit;
      Plan again = run(Search{lifted, until, rng, seed, actionSelector(lifted.rule), w2});
      if (!again.actions.empty()) {
        again.targets += plan.targets;
        again.reason = r.reason;
        plan = std::move(again);
        break;
      }
      plan.targets += again.targets;
      if (until.stop()) break;
    }
  }
  plan.seed = seed;
  plan.time_ms = std::chrono::duration<double, std::milli>(Termination::Clock::now() - t0).count();
  return plan;
}

}  // namespace pushgrasp::planning
