#include "planner_internal.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

// The mixed planners (section IV-A3): the paper's staged one and ours by probability.

namespace pushgrasp::planning {

using detail::graspAction;
using detail::kInf;
using detail::kPi;
using detail::uniform01;
using detail::uniformInt;

// ---------------------------------------------------------------------------------------------
// mixed (section IV-A3)

Plan Planner::solveMixed(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) const {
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
  std::optional<GraspChoice> grasp = bestGrasp(start, s.p.rule, &s.w);
  double pre_cost = 0;
  if (!grasp) {
    double best = kInf;
    for (int i = 0; i < s.p.mixed_samples && !s.stop.stop(); ++i) {
      const int ori = uniform01(rng) < 0.5 ? start.ori : uniformInt(rng, 72);
      const core::ObjectPose c = around(start, ori);
      if (!stateValid(c) || !bestGrasp(c, s.p.rule, &s.w)) continue;
      Plan p = solvePush(s, start, c, s.p.mixed_targets);
      targets += p.targets;
      if (p.status != PlanStatus::Solved) continue;
      const auto g = bestGrasp(p.final_pose, s.p.rule, &s.w);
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

Plan Planner::solveMixedByProbability(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) const {
  // Beyond the paper (rules other than its own): the most probable of the push-only path, the
  // staged paths push -> grasp -> carry -> place -> push and the mixed RRT. Staged holding poses
  // are the start, the push tree's most probable node from which a grasp can be placed at the
  // goal, and poses near the start reached by pushes (some in the goal's face family, so a
  // topple can come before the carry); every graspable grasp of a hold counts, not only the most
  // probable one, since the carry keeps it and the place must accept it.
  std::mt19937_64& rng = s.rng;
  int targets = 0;
  PushTree tree;  // the push-only tree, as a value: its nodes are holds too
  Plan push = solvePush(s, start, goal, s.p.max_targets, &tree);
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
          if (g && g->observed && !refusedAt(s.w, n.pose, ActionKind::Grasp, part) && placeable(goal, part, roll)) {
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
      appendPath(tree.nodes, tree.actions, best_node, pre);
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
    if (!stateValid(c) || !bestGrasp(c, s.p.rule, &s.w)) continue;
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
        if (!g || !g->observed || refusedAt(s.w, h.pose, ActionKind::Grasp, part) || !(h.p * g->probability > best_p) ||
            !placeable(goal, part, roll))
          continue;
        best_p = h.p * g->probability, best_hold = &h, best_grasp = *g, best_place = goal, best_post.reset();
      }
  }
  // the places near the goal: one sample set per face family, drawn when the first hold of that
  // family needs it and shared by every later one (the push path from a place to the goal does
  // not depend on the hold), each place's RRT solved at most once
  struct Place {
    core::ObjectPose q;
    int post = -1;  // its push path to the goal in posts, -1 while not solved
  };
  std::vector<Plan> posts;
  auto drawPlaces = [&](int family, std::vector<Place>& set) {
    for (int i = 0; i < s.p.mixed_samples && !s.stop.stop(); ++i) {
      const int yaw = family == goal_family && uniform01(rng) < 0.5 ? core::yawStep(goal.ori) : uniformInt(rng, 12);
      const double r = s.p.mixed_radius_m * std::sqrt(uniform01(rng));
      const double a = 2 * kPi * uniform01(rng);
      set.push_back({{goal.x + r * std::cos(a), goal.y + r * std::sin(a), family + yaw}});
    }
  };
  auto tryPlaces = [&](const Hold& h, const GraspChoice& g, std::vector<Place>& set) {
    for (Place& pl : set) {
      if (s.stop.stop() || !(h.p * g.probability > best_p)) break;
      if (!placeable(pl.q, g.part, g.roll)) continue;
      if (pl.post < 0) {
        posts.push_back(solvePush(s, pl.q, goal, s.p.mixed_targets));
        pl.post = static_cast<int>(posts.size()) - 1;
        targets += posts.back().targets;
      }
      const Plan& p = posts[static_cast<std::size_t>(pl.post)];
      const double score = h.p * g.probability * p.success_probability;
      if (p.status != PlanStatus::Solved || !(score > best_p)) continue;
      best_p = score, best_hold = &h, best_grasp = g, best_place = pl.q, best_post = p;
    }
  };
  std::map<int, std::vector<Place>> places;
  for (const Hold& h : holds) {
    const auto g = bestGrasp(h.pose, s.p.rule, &s.w);
    if (!g || !(h.p * g->probability > best_p)) continue;  // cannot beat the best so far
    auto [it, fresh] = places.try_emplace(core::canonicalOf(h.pose.ori));
    if (fresh) drawPlaces(it->first, it->second);
    tryPlaces(h, *g, it->second);
  }
  // the mixed RRT: grasp-and-place as one more action of the tree (chains such as grasp, place,
  // topple, grasp, place that the staged path above cannot express)
  const Search with_grasps{s.p, s.stop, s.rng, s.seed, withGraspPlace(s.select), s.w};
  Plan tree_plan = solvePush(with_grasps, start, goal, s.p.max_targets);
  targets += tree_plan.targets;
  const double tree_p = tree_plan.status == PlanStatus::Solved ? tree_plan.success_probability : 0;
  // nothing found at all (a hard start or goal): every hold draws places of its own, as many
  // as each did before the places were shared, for more chances
  if (!best_hold && !(push_p > 0) && !(tree_p > 0))
    for (const Hold& h : holds) {
      const auto g = bestGrasp(h.pose, s.p.rule, &s.w);
      if (!g || !(h.p * g->probability > best_p)) continue;
      std::vector<Place> own;
      drawPlaces(core::canonicalOf(h.pose.ori), own);
      tryPlaces(h, *g, own);
    }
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

}  // namespace pushgrasp::planning
