#include "planner_internal.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

// The push RRT (algorithms 1-5): nearest neighbour, the local push planner, solvePush.

namespace pushgrasp::planning {

using detail::graspAction;
using detail::kInf;
using detail::kPi;
using detail::uniform01;
using detail::uniformInt;

// ---------------------------------------------------------------------------------------------
// nearest neighbour (algorithm 3, exact): per orientation a grid of table cells; buckets whose
// orientation term alone exceeds the best distance are skipped, rings of cells stop as soon as
// their lower bound exceeds it; a bucket of a few nodes is scanned node by node instead.

void Planner::indexClear(Scratch& w) const {
  for (int h : w.touched) w.head[h] = -1;
  w.touched.clear();
  for (int o = 0; o < 72; ++o)
    if (w.bucket_count[o] > 0) w.ori_nodes[o].clear();
  std::fill(w.bucket_count.begin(), w.bucket_count.end(), 0);
}

void Planner::indexAdd(Scratch& w, int node) const {
  Node& n = w.nodes[node];
  const int ix = std::clamp(static_cast<int>(n.pose.x / gcell_), 0, gx_ - 1);
  const int iy = std::clamp(static_cast<int>(n.pose.y / gcell_), 0, gy_ - 1);
  const int h = (n.pose.ori * gy_ + iy) * gx_ + ix;
  if (w.head[h] < 0) w.touched.push_back(h);
  n.next_in_cell = w.head[h];
  w.head[h] = node;
  ++w.bucket_count[n.pose.ori];
  w.ori_nodes[n.pose.ori].push_back(node);
}

int Planner::nearest(const Scratch& w, const core::ObjectPose& t, bool skip_goal_tried) const {
  int best = -1;
  double best2 = kInf;
  const int tx = std::clamp(static_cast<int>(t.x / gcell_), 0, gx_ - 1);
  const int ty = std::clamp(static_cast<int>(t.y / gcell_), 0, gy_ - 1);
  const int rmax = std::max(gx_, gy_);
  auto scanBucket = [&](int o) {
    const double wo = angle_[t.ori * 72 + o], w2 = wo * wo;
    if (w2 >= best2) return;
    if (w.bucket_count[o] <= kLinearBucket) {  // a few nodes: every one, no empty cells visited
      for (int k : w.ori_nodes[o]) {
        if (skip_goal_tried && w.nodes[k].goal_tried) continue;
        const double dx = w.nodes[k].pose.x - t.x, dy = w.nodes[k].pose.y - t.y;
        const double d2 = dx * dx + dy * dy + w2;
        if (d2 < best2 || (d2 == best2 && k < best)) best2 = d2, best = k;
      }
      return;
    }
    for (int r = 0; r <= rmax; ++r) {
      const double lb = std::max(0, r - 1) * gcell_;
      if (w2 + lb * lb >= best2) break;
      for (int iy = ty - r; iy <= ty + r; ++iy) {
        if (iy < 0 || iy >= gy_) continue;
        const bool edge_row = (iy == ty - r || iy == ty + r);
        for (int ix = tx - r; ix <= tx + r; ix += (edge_row || r == 0) ? 1 : 2 * r) {
          if (ix < 0 || ix >= gx_) continue;
          for (int k = w.head[(o * gy_ + iy) * gx_ + ix]; k >= 0; k = w.nodes[k].next_in_cell) {
            if (skip_goal_tried && w.nodes[k].goal_tried) continue;
            const double dx = w.nodes[k].pose.x - t.x, dy = w.nodes[k].pose.y - t.y;
            const double d2 = dx * dx + dy * dy + w2;
            if (d2 < best2 || (d2 == best2 && k < best)) best2 = d2, best = k;
          }
        }
      }
    }
  };
  if (w.bucket_count[t.ori] > 0) scanBucket(t.ori);
  for (int o = 0; o < 72; ++o)
    if (o != t.ori && w.bucket_count[o] > 0) scanBucket(o);
  return best;  // -1 only when every node was skipped
}

int Planner::nearestIn(const std::vector<TreeNode>& tree, const core::ObjectPose& target) const {
  Scratch w(gx_ * gy_, parts_);
  for (const TreeNode& n : tree) {
    Node node;
    node.pose = n.pose;
    node.parent = n.parent;
    w.nodes.push_back(node);
    indexAdd(w, static_cast<int>(w.nodes.size()) - 1);
  }
  return nearest(w, target);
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

ActionSelector actionSelector(ActionRule rule) {
  return rule == ActionRule::Paper ? ActionSelector::Sampled : ActionSelector::Scored;
}

ActionSelector withGraspPlace(ActionSelector base) {
  return base == ActionSelector::Scored ? ActionSelector::ScoredGraspPlace : base;
}

void Planner::selectSampled(const Search& s, const core::ObjectPose& cur, const core::ObjectPose& target, double best,
                            Step& step) const {
  // algorithm 5: N random pushes, each outcome sampled from the model; keep the closest
  const auto& model = *problem_.push_model;
  const auto& cand = candidates_[cur.ori];
  const int nc = static_cast<int>(cand.size());
  for (int i = 0; i < s.p.pushes_per_step; ++i) {
    if ((i & 1023) == 1023 && s.stop.stop()) break;  // N up to 10^6: a long step
    const int p = cand[uniformInt(s.rng, nc)];
    if (s.w.allowed[p] < 0) continue;  // not pushable in the map
    const auto out = model.sample(cur.ori, p, s.rng);
    if (out.probability <= 0) continue;
    const core::ObjectPose s2 = outcomeState(cur, out.cell, out.ori);
    const double d = distance(s2, target);
    if (d >= best) continue;
    if (!stateValid(s2) || !pushClear(cur, p, s2)) continue;
    best = d, step.part = p, step.state = s2, step.p = out.probability, step.d = d;
  }
}

bool Planner::nearEdge(const core::ObjectPose& s) const {
  // an outcome moves the centre by at most 1.5 L per axis: farther from the edges, none
  // puts the footprint off the table top (nor any of its cell beyond the edge)
  const double margin = 1.5 * L_ + std::max(footprint_radius_, 0.5 * L_);
  return s.x < margin || s.y < margin || s.x > problem_.table.size_x_m - margin || s.y > problem_.table.size_y_m - margin;
}

double Planner::outcomeOffTable(const core::ObjectPose& o, bool fall) const {
  if (!fall) return insideTable(o) ? 0 : 1;
  // the executed push leaves the centre anywhere in the outcome's cell (side L, taken along
  // the table's axes): the share of that square beyond the table's edges, where the box falls
  const double h = 0.5 * L_;
  const auto inside = [h](double c, double size) {
    return std::clamp((std::min(c + h, size) - std::max(c - h, 0.0)) / (2 * h), 0.0, 1.0);
  };
  return 1 - inside(o.x, problem_.table.size_x_m) * inside(o.y, problem_.table.size_y_m);
}

double Planner::edgeRisk(const core::ObjectPose& s, const Support& sup, bool fall) const {
  double off = 0;
  for (std::size_t k = 0; k < sup.p.size(); ++k) off += sup.p[k] * outcomeOffTable(outcomeState(s, sup.cell[k], sup.ori[k]), fall);
  return off;
}

void Planner::selectScored(const Search& s, const core::ObjectPose& cur, const core::ObjectPose& target, double best,
                           bool unobserved, Step& step) const {
  // ours: every observed outcome of every pushable part is a candidate, scored by
  // expected progress p * (bestDist - d) ("progress") or by its probability ("probability").
  // Observed outcomes alone may never reach the goal (a sparse model on a map that allows
  // few pushes: on the iCub map no observed push carries the object into the goal region,
  // the paper's rule gets there only through outcomes sampled from their prior mass). So
  // when `unobserved` (towards the goal, after the search stalled) and no observed outcome
  // gets closer, the unobserved outcomes are candidates too, scored the same way by their
  // posterior probability: an improbable push is taken only where no likely one helps.
  const auto& model = *problem_.push_model;
  const auto& cand = candidates_[cur.ori];
  const int c = core::canonicalOf(cur.ori) / 12;
  auto consider = [&](int p, int cell, int ori, double q) {
    const core::ObjectPose s2 = outcomeState(cur, cell, ori);
    const double d = distance(s2, target);
    if (d >= best) return;
    const double score = s.p.rule == ActionRule::Progress ? q * (best - d) : q;
    if (score < step.score - 1e-12 || (std::abs(score - step.score) <= 1e-12 && d >= step.d)) return;
    if (!stateValid(s2) || !pushClear(cur, p, s2)) return;
    step.score = score, step.d = d, step.part = p, step.state = s2;
    step.p = model.probability(cur.ori, p, cell, ori);
  };
  // a push whose observed outcomes are off the table with more than max_edge_risk
  // probability is not taken: the executed push may land on any of them
  // (an outcome moves the centre by at most 1.5 L per axis: far from the edges, none can)
  // (a dead-end start's rescue sets the start's own limit; every other state keeps max_edge_risk).
  // What of an outcome counts as off the table: with edge_fall_risk the share of its cell beyond
  // the edges (the executed push leaves the centre anywhere in the cell; the box falls when its
  // centre leaves the table top), else the whole outcome when its footprint reaches over an edge.
  const bool near_edge = nearEdge(cur);
  const bool at_start = cur.x == s.w.start.x && cur.y == s.w.start.y && cur.ori == s.w.start.ori;
  const bool rescue = at_start && s.w.start_edge_limit >= 0;
  const double limit = rescue ? s.w.start_edge_limit : s.p.max_edge_risk;
  for (int p : cand) {
    if (s.w.allowed[p] < 0) continue;
    const Support& sup = support_[c * parts_ + p];
    const double off = near_edge ? edgeRisk(cur, sup, s.p.edge_fall_risk) : 0;
    // even a rescue never takes a push whose observed outcomes leave the table more often
    // than rescue_max_edge_risk: the executed push would most likely end the task there
    if (rescue && off > s.p.rescue_max_edge_risk + 1e-12) {
      s.w.allowed[p] = -1;
      continue;
    }
    if (off > limit + 1e-12) {
      s.w.allowed[p] = -1;
      if (at_start) {
        s.w.edge_refused_at_start = true;
        s.w.start_min_edge_risk = std::min(s.w.start_min_edge_risk, off);
      }
      continue;
    }
    for (std::size_t k = 0; k < sup.p.size(); ++k) consider(p, sup.cell[k], sup.ori[k], sup.p[k]);
  }
  if (step.part < 0 && unobserved && model.priorAlpha() > 0) {
    for (int p : cand) {
      if (s.w.allowed[p] < 0) continue;
      const Support& sup = support_[c * parts_ + p];
      if (sup.p.empty()) continue;  // an unobserved row: nothing is known of this push
      const double q = sup.prior_p;
      for (int o = 0; o < learning::kOutcomes; ++o)
        if (model.count(c, p, o) <= 0) consider(p, o / 72, o % 72, q);
    }
  }
}

void Planner::selectGraspPlace(const Search& s, const core::ObjectPose& cur, const core::ObjectPose& target,
                               double best, Step& step) const {
  // the mixed RRT (our rules): a grasp, carry and place towards the target competes with the
  // step the pushes offer, scored the same way; the carry keeps the face, the place takes the
  // yaw closest to the target's
  const int fam = core::canonicalOf(cur.ori);
  int yaw = 0;
  for (int k = 1; k < core::kYawSteps; ++k)
    if (angle_[(fam + k) * 72 + target.ori] < angle_[(fam + yaw) * 72 + target.ori]) yaw = k;
  const core::ObjectPose q{target.x, target.y, fam + yaw};
  const double d = distance(q, target);
  if (!(d < best) || !stateValid(q)) return;
  for (int part = 0; part < parts_; ++part)
    for (int roll = 0; roll < 4; ++roll) {
      const auto g = graspAt(cur, part, roll);
      if (!g || !g->observed || refusedAt(s.w, cur, ActionKind::Grasp, part)) continue;
      const double score = s.p.rule == ActionRule::Progress ? g->probability * (best - d) : g->probability;
      if (score <= step.score + 1e-12 || !placeable(q, part, roll)) continue;
      step.score = score, step.d = d, step.part = part, step.state = q, step.p = g->probability, step.grasp = g;
    }
}

bool Planner::localPushPlanner(const Search& s, int near, const core::ObjectPose& target,
                               const core::ObjectPose& goal, bool unobserved) const {
  core::ObjectPose cur = s.w.nodes[near].pose;
  double best = distance(cur, target);
  double new_dist = best;
  int n_iter = 0, n_fail = 0;
  const int begin = static_cast<int>(s.w.actions.size());
  double cost = s.w.nodes[near].cost;
  bool reached = false;
  // the search's termination is checked at every step, so that no MaxIter / MaxFail / N makes
  // one extension outlast the request's time limit
  while (new_dist > s.p.eps_m && n_iter < s.p.max_iter && n_fail < s.p.max_fail && !s.stop.stop()) {
    const auto& cand = candidates_[cur.ori];
    if (cand.empty()) break;  // nothing pushable in this orientation
    for (int p : cand) s.w.allowed[p] = refusedAt(s.w, cur, ActionKind::Push, p) ? -1 : pushRoll(cur, p);
    Step step;
    switch (s.select) {
      case ActionSelector::Sampled: selectSampled(s, cur, target, best, step); break;
      case ActionSelector::Scored: selectScored(s, cur, target, best, unobserved, step); break;
      case ActionSelector::ScoredGraspPlace:
        selectScored(s, cur, target, best, false, step);
        selectGraspPlace(s, cur, target, best, step);
        break;
    }
    if (step.part >= 0) best = step.d;
    if (step.part < 0) {
      // the scored selectors draw nothing at random: from the same state towards the same
      // target they fail again, so only the paper's sampled pushes try again (MaxFail)
      if (s.select != ActionSelector::Sampled) break;
      ++n_fail;
      continue;
    }
    if (step.grasp) {
      s.w.actions.push_back(graspAction(*step.grasp, cur));
      s.w.actions.push_back(placeAction(*step.grasp, cur, step.state));
    } else {
      s.w.actions.push_back(pushAction(cur, step.part, s.w.allowed[step.part], step.state, step.p));
    }
    cost += 1.0 - step.p;
    cur = step.state;
    ++n_iter;
    new_dist = best;
    if (distance(cur, goal) <= s.p.goal_threshold_m) {
      reached = true;
      break;
    }
  }
  const int end = static_cast<int>(s.w.actions.size());
  if (end == begin) return false;  // no push found: the tree does not grow
  Node n;
  n.pose = cur;
  n.parent = near;
  n.action_begin = begin;
  n.action_end = end;
  n.cost = cost;
  s.w.nodes.push_back(n);
  indexAdd(s.w, static_cast<int>(s.w.nodes.size()) - 1);
  return reached;
}

Planner::RrtResult Planner::rrt(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal,
                                const Termination& stop) const {
  s.w.nodes.clear();
  s.w.actions.clear();
  indexClear(s.w);
  Node root;
  root.pose = start;
  s.w.nodes.push_back(root);
  indexAdd(s.w, 0);
  RrtResult res;
  double best_d = distance(start, goal);
  int last_progress = 0;  // target count when the closest node to the goal last improved
  if (best_d <= s.p.goal_threshold_m) {
    res.solved = true;
    return res;
  }
  const Search sub{s.p, stop, s.rng, s.seed, s.select, s.w};  // the local planner stops with this RRT
  while (true) {
    res.stop = stop.check();
    if (res.stop != StopReason::None) break;
    // algorithm 2: the goal with probability p, else a random state
    const bool to_goal = uniform01(s.rng) < s.p.goal_bias;
    const core::ObjectPose target = to_goal ? goal : randomState(s.rng);
    ++res.targets;
    int near = to_goal && s.p.goal_once ? nearest(s.w, target, true) : -1;
    if (near < 0) near = nearest(s.w, target);
    if (to_goal) s.w.nodes[near].goal_tried = true;
    const std::size_t before = s.w.nodes.size();
    const bool unobserved =
        to_goal && res.targets - last_progress > s.p.unobserved_after;
    const bool reached = localPushPlanner(sub, near, target, goal, unobserved);
    stop.countTarget();  // after the extension: its last target is extended like the others
    if (s.w.nodes.size() > before) {
      const int k = static_cast<int>(s.w.nodes.size()) - 1;
      const double d = distance(s.w.nodes[k].pose, goal);
      if (d < best_d) best_d = d, res.best = k, last_progress = res.targets;
    }
    if (reached) {
      res.solved = true;
      res.stop = StopReason::None;
      res.best = static_cast<int>(s.w.nodes.size()) - 1;
      break;
    }
  }
  return res;
}

void Planner::appendPath(const std::vector<Node>& nodes, const std::vector<PlanAction>& actions, int node,
                         Plan& plan) const {
  const int offset = static_cast<int>(plan.tree.size());
  plan.tree.reserve(plan.tree.size() + nodes.size());
  for (const auto& n : nodes)
    plan.tree.push_back({n.pose, n.parent < 0 ? -1 : n.parent + offset});
  std::vector<int> chain;
  for (int k = node; k >= 0; k = nodes[static_cast<std::size_t>(k)].parent) chain.push_back(k);
  std::reverse(chain.begin(), chain.end());
  for (int k : chain) {
    plan.path_nodes.push_back(k + offset);
    for (int a = nodes[static_cast<std::size_t>(k)].action_begin; a < nodes[static_cast<std::size_t>(k)].action_end; ++a)
      plan.actions.push_back(actions[static_cast<std::size_t>(a)]);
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
                        int max_targets, PushTree* tree) const {
  Plan plan;
  plan.seed = s.seed;
  plan.mode = PlanMode::Push;
  plan.start = start;
  plan.goal = goal;
  const RrtResult res = rrt(s, start, goal, s.stop || Termination::targets(max_targets));
  plan.targets = res.targets;
  appendPath(s.w.nodes, s.w.actions, res.best, plan);
  finishPlan(plan);
  if (tree) tree->nodes = s.w.nodes, tree->actions = s.w.actions;
  if (res.solved) {
    plan.status = PlanStatus::Solved;
  } else {
    plan.reason = stopText(s, res.stop, res.targets);
    plan.status = plan.distance < distance(start, goal) - 1e-12 ? PlanStatus::Approximate
                                                                 : PlanStatus::Failed;
  }
  return plan;
}

}  // namespace pushgrasp::planning
