#include "pushgrasp/execution/policy_source.hpp"

#include "pushgrasp/messaging/convert.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pushgrasp::execution {

PlannerKind parsePlannerKind(const std::string& name) {
  if (name == "rrt") return PlannerKind::Rrt;
  if (name == "policy") return PlannerKind::Policy;
  throw std::invalid_argument("--planner: expected rrt or policy, got '" + name + "'");
}

std::string plannerKindName(PlannerKind kind) { return kind == PlannerKind::Policy ? "policy" : "rrt"; }

std::vector<PlannerKind> parsePlannerList(const std::string& list) {
  std::vector<PlannerKind> out;
  for (std::size_t b = 0; b <= list.size();) {
    const std::size_t e = std::min(list.find(',', b), list.size());
    const PlannerKind k = parsePlannerKind(list.substr(b, e - b));
    if (std::find(out.begin(), out.end(), k) != out.end())
      throw std::invalid_argument("--planner: '" + plannerKindName(k) + "' is given twice");
    out.push_back(k);
    b = e + 1;
  }
  return out;
}

PolicyPlanSource::PolicyPlanSource(const core::Config& config, const reachability::ReachMap& map,
                                   std::map<core::ObjectClass, learning::PushModel> push,
                                   std::map<core::ObjectClass, learning::GraspModel> grasp,
                                   planning::PlannerConfig planner, planning::PolicyParams policy_params,
                                   std::function<void()> tick)
    : config_(config), map_(map), push_(std::move(push)), grasp_(std::move(grasp)), planner_config_(std::move(planner)),
      policy_params_(policy_params), tick_(std::move(tick)) {
  policy_params_.validate();
}

planning::Planner& PolicyPlanSource::planner(core::ObjectClass cls) {
  auto it = planners_.find(cls);
  if (it != planners_.end()) return *it->second;
  auto pm = push_.find(cls);
  if (pm == push_.end()) throw std::invalid_argument("no push model for class " + core::className(cls));
  planning::Problem problem;
  problem.table = config_.table;
  problem.push_model = &pm->second;
  auto gm = grasp_.find(cls);
  problem.grasp_model = gm == grasp_.end() ? nullptr : &gm->second;
  problem.map = &map_;
  problem.obstacles = planner_config_.obstacles;  // the policy goes round them as the RRT does
  return *planners_.emplace(cls, std::make_unique<planning::Planner>(problem, planner_config_.params)).first->second;
}

void PolicyPlanSource::usePolicy(planning::Policy policy) {
  policy.validate();
  if (std::abs(policy.table_x_m - config_.table.size_x_m) > 1e-9 ||
      std::abs(policy.table_y_m - config_.table.size_y_m) > 1e-9)
    throw std::invalid_argument("the policy was solved for a " + std::to_string(policy.table_x_m) + " x " +
                                std::to_string(policy.table_y_m) + " m table, this one is " +
                                std::to_string(config_.table.size_x_m) + " x " +
                                std::to_string(config_.table.size_y_m) + " m");
  const core::ObjectClass cls = core::classFromName(policy.object_class);
  const auto pm = push_.find(cls);
  if (pm == push_.end())
    throw std::invalid_argument("the policy is for class " + policy.object_class + ", which has no model here");
  if (policy.parts != pm->second.parts())
    throw std::invalid_argument("the policy is for an object of " + std::to_string(policy.parts) +
                                " parts, the model of " + policy.object_class + " has " +
                                std::to_string(pm->second.parts()));
  const Key k{static_cast<int>(cls), policy.goal.x, policy.goal.y, policy.goal.ori, static_cast<int>(policy.mode)};
  loaded_.insert_or_assign(k, std::move(policy));
}

const planning::Policy& PolicyPlanSource::policyFor(core::ObjectClass cls, const core::ObjectPose& goal,
                                                    planning::PlanMode mode) {
  const Key k{static_cast<int>(cls), goal.x, goal.y, goal.ori, static_cast<int>(mode)};
  if (const auto it = loaded_.find(k); it != loaded_.end()) return it->second;
  for (const auto& [key, pol] : recent_)
    if (key == k) return pol;
  planning::Planner& pl = planner(cls);
  planning::PolicyProgress progress;
  if (tick_) progress = [this](int, double) { tick_(); };
  planning::Policy pol = planning::solvePolicy(pl, goal, mode, policy_params_, progress);
  ++solved_;
  if (recent_.size() >= kKept) recent_.pop_front();
  recent_.emplace_back(k, std::move(pol));
  return recent_.back().second;
}

std::optional<planning::Plan> PolicyPlanSource::plan(const pushgrasp::plan_request_t& request, std::string& why) {
  try {
    const core::ObjectSpec object = messaging::fromMsg(request.object);
    const core::ObjectPose start = messaging::fromMsg(request.start), goal = messaging::fromMsg(request.goal);
    const planning::PlanMode mode = planning::parseMode(request.mode);
    const int before = solved_;
    const planning::Policy& pol = policyFor(object.cls, goal, mode);
    planning::Planner& pl = planner(object.cls);
    // the greedy chain shows the expected way; the executor takes its first action only
    planning::Plan plan = planning::greedyPlan(pl, pol, start);
    plan.request_id = request.request_id;
    plan.seed = static_cast<std::uint64_t>(request.seed);
    plan.success_probability = pol.valueAt(start);  // the optimum from here, every way counted
    plan.time_ms = solved_ > before ? pol.time_ms : 0;  // solving happens once per goal
    if (plan.actions.empty()) {
      plan.status = planning::PlanStatus::Failed;
      if (plan.reason.empty()) plan.reason = "the policy has no action here";
    } else if (plan.status == planning::PlanStatus::Failed) {
      plan.status = planning::PlanStatus::Approximate;  // an action to take, its most likely chain falls short
    }
    return plan;
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace pushgrasp::execution
