#include "pushgrasp/planning/service.hpp"

#include <cmath>
#include <stdexcept>

namespace pushgrasp::planning {

PlannerConfig loadPlannerConfig(const core::ConfigReader& root) {
  PlannerConfig c;
  c.params = loadPlannerParams(root);
  if (root.has("planner")) c.obstacles = loadObstacles(root.child("planner"));
  return c;
}

PlannerConfig loadPlannerConfig(const std::filesystem::path& file) {
  const core::ConfigReader root = core::ConfigReader::load(file);
  PlannerConfig c = loadPlannerConfig(root);
  root.checkAllRead();  // a top-level key no loader read is refused with its path
  return c;
}

PlanningService::PlanningService(core::TableConfig table, PlannerConfig config)
    : table_(table), config_(std::move(config)) {
  config_.params.validate();
}

void PlanningService::setMap(std::shared_ptr<const reachability::ReachMap> map) {
  if (map) {
    if (const std::string bad = reachability::gridMismatch(*map, table_); !bad.empty())
      throw std::invalid_argument(bad);  // the old map is kept
  }
  map_ = std::move(map);
  planners_.clear();
}

void PlanningService::setModels(learning::PushModel push, std::optional<learning::GraspModel> grasp) {
  const core::ObjectClass cls = push.objectClass();
  push.prepare();
  planners_.erase(cls);  // before the models it points to change
  push_.insert_or_assign(cls, std::move(push));
  if (grasp) grasp_.insert_or_assign(cls, std::move(*grasp));
  else grasp_.erase(cls);
}

const learning::PushModel* PlanningService::pushModel(core::ObjectClass cls) const {
  const auto it = push_.find(cls);
  return it == push_.end() ? nullptr : &it->second;
}

Problem PlanningService::problemFor(core::ObjectClass cls) const {
  if (!map_) throw std::invalid_argument("the planner has no reach map yet");
  const auto pm = push_.find(cls);
  if (pm == push_.end()) throw std::invalid_argument("no model for class " + core::className(cls));
  Problem problem;
  problem.table = table_;
  problem.obstacles = config_.obstacles;
  problem.push_model = &pm->second;
  const auto gm = grasp_.find(cls);
  problem.grasp_model = gm == grasp_.end() ? nullptr : &gm->second;
  problem.map = map_.get();
  return problem;
}

Planner& PlanningService::plannerFor(core::ObjectClass cls) {
  auto it = planners_.find(cls);
  if (it == planners_.end()) it = planners_.emplace(cls, std::make_unique<Planner>(problemFor(cls), config_.params)).first;
  return *it->second;
}

const Planner& PlanningService::planner(core::ObjectClass cls) { return plannerFor(cls); }

Plan PlanningService::plan(const PlanRequest& request, const Termination& stop) {
  const PlannerParams search =
      paramsForRequest(config_.params, request.rule, request.time_limit_s, request.max_targets);
  if (request.obstacles.size() > 1000)
    throw std::invalid_argument(std::to_string(request.obstacles.size()) + " obstacles: at most 1000");
  for (const Obstacle& o : request.obstacles) {
    for (double v : {o.center_W.x(), o.center_W.y(), o.half_size.x(), o.half_size.y(), o.yaw, o.height_m})
      if (!std::isfinite(v)) throw std::invalid_argument("an obstacle has a non-finite field");
    if (!(o.half_size.x() > 0 && o.half_size.y() > 0)) throw std::invalid_argument("an obstacle has no size");
  }
  Planner& cached = plannerFor(request.object);
  std::unique_ptr<Planner> own;
  if (!request.obstacles.empty()) {
    // a request's own obstacles: a planner for this request only, the configured ones kept
    Problem problem = cached.problem();
    problem.obstacles.insert(problem.obstacles.end(), request.obstacles.begin(), request.obstacles.end());
    own = std::make_unique<Planner>(std::move(problem), config_.params);
  }
  Planner& planner = own ? *own : cached;
  Plan plan = planner.solve(request.start, request.goal, request.mode, request.seed, search, request.refused, stop);
  plan.request_id = request.request_id;
  return plan;
}

}  // namespace pushgrasp::planning
