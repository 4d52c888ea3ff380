#include "pushgrasp/execution/plan_source.hpp"

#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/heartbeat_t.hpp"
#include "pushgrasp/plan_t.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>

namespace pushgrasp::execution {

LcmPlanSource::LcmPlanSource(messaging::Bus& bus, messaging::Heartbeat& heartbeat, double timeout_s, int attempts,
                             std::function<void(const std::string&)> notify)
    : bus_(bus), heartbeat_(heartbeat), timeout_s_(timeout_s), attempts_(attempts), notify_(std::move(notify)) {
  bus_.subscribe<pushgrasp::plan_t>(messaging::kChannelPlan, [this](const pushgrasp::plan_t& m) {
    if (m.request_id != pending_ || answer_) return;
    answer_ = messaging::fromMsg(m);
  });
  bus_.subscribe<pushgrasp::heartbeat_t>(messaging::kChannelHeartbeat, [this](const pushgrasp::heartbeat_t& h) {
    if (h.process == "pushgrasp-plan") {
      last_beat_ = std::chrono::steady_clock::now();
      beat_seen_ = true;
    }
  });
}

double LcmPlanSource::plannerSilence() const {
  if (!beat_seen_) return std::numeric_limits<double>::infinity();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_beat_).count();
}

std::optional<planning::Plan> LcmPlanSource::plan(const pushgrasp::plan_request_t& request, std::string& why) {
  using Clock = std::chrono::steady_clock;
  pending_ = request.request_id;
  answer_.reset();
  const Clock::time_point started = Clock::now();
  bool warned = false;
  for (int attempt = 1; attempt <= attempts_; ++attempt) {
    bus_.publish(messaging::kChannelPlanRequest, request);
    const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                          std::chrono::duration<double>(timeout_s_));
    while (Clock::now() < deadline) {
      bus_.handle(20);
      heartbeat_.tick("busy");
      if (answer_) {
        pending_ = -1;
        return std::move(answer_);
      }
      if (messaging::stopRequested()) {
        why = "stopped while waiting for the planner";
        return std::nullopt;
      }
      const double waited = std::chrono::duration<double>(Clock::now() - started).count();
      if (!warned && waited > 3.0 && plannerSilence() > 3.0) {
        warned = true;
        const std::string msg = beat_seen_ ? "the planner has been silent for " +
                                                 std::to_string(static_cast<int>(plannerSilence())) + " s"
                                           : "no planner heartbeat seen: is pushgrasp-plan serve running?";
        spdlog::warn("{}", msg);
        if (notify_) notify_(msg);
      }
    }
    if (attempt < attempts_) {
      spdlog::warn("no plan for request {} after {:.1f} s, sending it again ({}/{})", request.request_id,
                   timeout_s_, attempt + 1, attempts_);
      if (notify_) notify_("no answer from the planner, retrying (" + std::to_string(attempt + 1) + "/" +
                           std::to_string(attempts_) + ")");
    }
  }
  pending_ = -1;
  why = "no plan after " + std::to_string(attempts_) + " requests of " + std::to_string(timeout_s_) + " s" +
        (plannerSilence() > timeout_s_ ? " (the planner is silent: no heartbeat)" : "");
  return std::nullopt;
}

LocalPlanSource::LocalPlanSource(const core::Config& config, const reachability::ReachMap& map,
                                 std::map<core::ObjectClass, learning::PushModel> push,
                                 std::map<core::ObjectClass, learning::GraspModel> grasp)
    : LocalPlanSource(config, map, std::move(push), std::move(grasp), planning::loadPlannerConfig(config.planner_file)) {}

LocalPlanSource::LocalPlanSource(const core::Config& config, const reachability::ReachMap& map,
                                 std::map<core::ObjectClass, learning::PushModel> push,
                                 std::map<core::ObjectClass, learning::GraspModel> grasp, planning::PlannerConfig planner)
    : service_(config.table, std::move(planner)) {
  service_.setMap(std::make_shared<const reachability::ReachMap>(map));
  for (auto& [cls, model] : push) {
    auto g = grasp.find(cls);
    std::optional<learning::GraspModel> gm;
    if (g != grasp.end()) gm = std::move(g->second);
    service_.setModels(std::move(model), std::move(gm));
  }
}

std::optional<planning::Plan> LocalPlanSource::plan(const pushgrasp::plan_request_t& request, std::string& why) {
  try {
    return service_.plan(messaging::fromMsg(request));
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace pushgrasp::execution
