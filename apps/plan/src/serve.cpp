#include "serve.hpp"

#include "pushgrasp/heartbeat_t.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/reach_map_t.hpp"
#include "pushgrasp/transition_model_t.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <deque>

namespace pushgrasp::plan {
namespace fs = std::filesystem;

constexpr std::size_t kMaxQueue = 1000;  // requests waiting; more are refused with a reason

PlanService::PlanService(const core::Config& config, planning::PlannerParams params,
                         std::vector<planning::Obstacle> obstacles, bool allow_map_mismatch)
    : service_(config.table, planning::PlannerConfig{params, std::move(obstacles)}),
      robot_file_(config.robot_file),
      table_(config.table),
      allow_map_mismatch_(allow_map_mismatch) {}

void PlanService::setMap(reachability::ReachMap map) {
  if (map.provenance.robot != "ubiquitous" && fingerprint_.empty()) {
    // the configured robot, loaded once the first robot map arrives (a ubiquitous map needs no
    // robot); loading it also refuses a typo in robot.yaml
    const kinematics::Robot robot = kinematics::loadRobot(robot_file_, table_);
    robot_name_ = robot.name;
    fingerprint_ = robot.fingerprint;
  }
  if (const std::string bad = reachability::robotMismatch(map, robot_name_, fingerprint_); !bad.empty()) {
    if (!allow_map_mismatch_) {
      refused_ = bad;
      throw std::invalid_argument(bad);  // the old map is kept
    }
    spdlog::warn("{} (used anyway: --allow-map-mismatch)", bad);
  }
  service_.setMap(std::make_shared<const reachability::ReachMap>(std::move(map)));
  refused_.clear();
}

void PlanService::setModels(learning::PushModel push, std::optional<learning::GraspModel> grasp) {
  service_.setModels(std::move(push), std::move(grasp));
  ++model_updates_;
}

pushgrasp::plan_t failedPlan(const pushgrasp::plan_request_t& request, const std::string& reason) {
  pushgrasp::plan_t failed{};
  failed.utime = messaging::nowUtime();
  failed.request_id = request.request_id;
  failed.task_id = request.task_id;
  failed.seed = request.seed;
  failed.status = pushgrasp::plan_t::FAILED;
  failed.reason = reason;
  failed.mode = request.mode == "grasp" || request.mode == "mixed" ? request.mode : "push";
  failed.start = request.start;
  failed.goal = request.goal;
  failed.final_pose = request.start;
  failed.push_only_cost = failed.grasp_path_cost = -1;
  return failed;
}

pushgrasp::plan_t PlanService::answer(const pushgrasp::plan_request_t& request) {
  if (!service_.hasMap() && !refused_.empty()) return failedPlan(request, "no reach map: the one received was refused: " + refused_);
  try {
    const planning::PlanRequest req = messaging::fromMsg(request);
    pushgrasp::plan_t msg = messaging::toMsg(service_.plan(req));
    msg.task_id = request.task_id;
    const learning::PushModel& model = *service_.pushModel(req.object);
    for (int c = 0; c < learning::kCanonical; ++c)
      for (int p = 0; p < model.parts(); ++p) msg.model_trials += model.trials(12 * c, p);
    return msg;
  } catch (const std::exception& e) {
    return failedPlan(request, e.what());
  }
}

int servePlans(const core::Config& config, const planning::PlannerParams& params,
               const std::vector<planning::Obstacle>& obstacles, const fs::path& map_file,
               const std::vector<fs::path>& model_files, const std::string& lcm_url, bool allow_map_mismatch) {
  PlanService service(config, params, obstacles, allow_map_mismatch);
  // files first (LCM has no latched topics), updates over LCM later replace them
  if (!map_file.empty()) {
    if (!fs::exists(map_file))
      throw std::invalid_argument(core::missingMapMessage(map_file));
    reachability::ReachMap map = messaging::loadReachMap(map_file);
    try {
      service.setMap(std::move(map));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(map_file.string() + ": " + e.what());
    }
  }
  for (const fs::path& f : model_files) {
    std::optional<learning::GraspModel> grasp;
    try {
      grasp = messaging::loadGraspModel(f);
    } catch (const std::invalid_argument&) {
    }
    service.setModels(messaging::loadPushModel(f), std::move(grasp));
  }
  messaging::logToStderr("pushgrasp-plan");
  messaging::Bus bus(lcm_url);
  messaging::Heartbeat heartbeat(bus, "pushgrasp-plan");
  messaging::installStopHandlers();
  std::deque<pushgrasp::plan_request_t> queue;
  bus.subscribe<pushgrasp::plan_request_t>(messaging::kChannelPlanRequest,
                                           [&](const pushgrasp::plan_request_t& m) {
                                             if (queue.size() >= kMaxQueue) {
                                               // refused with a reason, at once, so the sender need not wait
                                               bus.publish(messaging::kChannelPlan,
                                                           failedPlan(m, "planner busy: " + std::to_string(kMaxQueue) +
                                                                             " requests are waiting"));
                                               throw std::invalid_argument("request " + std::to_string(m.request_id) +
                                                                           " refused: queue full");
                                             }
                                             queue.push_back(m);
                                           });
  bus.subscribe<pushgrasp::reach_map_t>(messaging::kChannelReachMap, [&](const pushgrasp::reach_map_t& m) {
    service.setMap(messaging::fromMsg(m));
    spdlog::info("reach map swapped in ({} x {} x {} cells, robot {})", m.nx, m.ny, m.nz, m.robot);
  });
  bus.subscribe<pushgrasp::transition_model_t>(messaging::kChannelModel, [&](const pushgrasp::transition_model_t& m) {
    messaging::Models models = messaging::fromMsg(m);
    if (!models.push) throw std::invalid_argument("a model without a push section");
    service.setModels(std::move(*models.push), std::move(models.grasp));
    spdlog::info("model of class {} swapped in (engine {})", m.class_name, m.engine);
  });
  spdlog::info("pushgrasp-plan serving on {}", bus.url());
  while (!messaging::stopRequested()) {
    heartbeat.tick(queue.empty() ? "idle" : "busy");
    bus.handle(queue.empty() ? 100 : 0);
    // take in everything that has arrived (one message per handle call), so that this queue,
    // not LCM's receive buffer, decides what waits and what is refused with a reason
    for (std::size_t i = 0; i < 2 * kMaxQueue && bus.raw().handleTimeout(0) > 0; ++i) {
    }
    if (queue.empty()) continue;
    const pushgrasp::plan_request_t req = queue.front();
    queue.pop_front();
    const pushgrasp::plan_t plan = service.answer(req);
    bus.publish(messaging::kChannelPlan, plan);
    spdlog::info("request {}: {} ({} actions, {:.1f} ms){}", req.request_id, planning::statusName(static_cast<planning::PlanStatus>(plan.status)), plan.num_actions,
                 plan.time_ms, plan.reason.empty() ? "" : " - " + plan.reason);
  }
  heartbeat.tick("stopping", true);
  return 0;
}

}  // namespace pushgrasp::plan
