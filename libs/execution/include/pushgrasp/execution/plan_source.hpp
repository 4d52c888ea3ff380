#pragma once
// Plan sources for the executor: the planner service over LCM (timeouts, retries, a watch on the
// planner's heartbeat) and an in-process planner for benchmarks and offline runs.

#include "pushgrasp/execution/executor.hpp"

#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/planning/service.hpp"

#include <chrono>
#include <map>
#include <memory>

namespace pushgrasp::execution {

class LcmPlanSource : public PlanSource {
 public:
  /// `notify` receives progress lines while waiting ("planner silent for 3 s", ...).
  LcmPlanSource(messaging::Bus& bus, messaging::Heartbeat& heartbeat, double timeout_s, int attempts,
                std::function<void(const std::string&)> notify);
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string& why) override;
  /// Seconds since the planner's last heartbeat (infinity when none was seen).
  double plannerSilence() const;

 private:
  messaging::Bus& bus_;
  messaging::Heartbeat& heartbeat_;
  double timeout_s_;
  int attempts_;
  std::function<void(const std::string&)> notify_;
  std::int64_t pending_ = -1;
  std::optional<planning::Plan> answer_;
  std::chrono::steady_clock::time_point last_beat_{};
  bool beat_seen_ = false;
};

/// Plans in this process through planning::PlanningService, as pushgrasp-plan serve does: the
/// parameters and obstacles of the config's planner.yaml, the request's rule, limits and obstacles.
class LocalPlanSource : public PlanSource {
 public:
  LocalPlanSource(const core::Config& config, const reachability::ReachMap& map,
                  std::map<core::ObjectClass, learning::PushModel> push,
                  std::map<core::ObjectClass, learning::GraspModel> grasp);
  /// As above with these parameters and obstacles instead of the config's planner.yaml.
  LocalPlanSource(const core::Config& config, const reachability::ReachMap& map,
                  std::map<core::ObjectClass, learning::PushModel> push,
                  std::map<core::ObjectClass, learning::GraspModel> grasp, planning::PlannerConfig planner);
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string& why) override;

 private:
  planning::PlanningService service_;
};

}  // namespace pushgrasp::execution
