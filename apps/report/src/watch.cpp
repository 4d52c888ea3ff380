#include "watch.hpp"

#include "run_report.hpp"

#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <set>

namespace pushgrasp::report {

namespace fs = std::filesystem;

namespace {
// A page takes a while to render, and a task's statuses come in bursts (29 in 0.4 s for case 1
// in the point world): liblcm's default queue of 30 messages per channel dropped a task's last
// status while a page was drawn, and the watch never saw the task end.
constexpr int kWatchQueue = 100000;
}  // namespace

WatchResult watchRun(const core::Config& cfg, const core::ObjectSpec& fallback, const fs::path& out,
                     const std::string& lcm_url, int tasks, double timeout_s, int width, int height,
                     bool quiet) {
  messaging::logToStderr("pushgrasp-report");
  if (quiet) spdlog::set_level(spdlog::level::warn);
  messaging::Bus bus(lcm_url);
  RunReportWriter writer(cfg, fallback, out, "live on " + bus.url(), width, height);
  messaging::Heartbeat heartbeat(bus, "pushgrasp-report");
  messaging::installStopHandlers();

  RunLogBuilder builder;
  WatchResult result;
  std::set<std::int64_t> dirty;  // tasks whose pages must be rendered again
  for (const char* ch : {messaging::kChannelTask, messaging::kChannelPlanRequest, messaging::kChannelPlan,
                         messaging::kChannelObjectState, messaging::kChannelExecStatus,
                         messaging::kChannelArmCommand, messaging::kChannelArmState}) {
    const std::string channel = ch;
    bus.subscribeRaw(channel, [&, channel](const void* data, int size) {
      ++builder.log().events;
      const int bad_before = builder.log().undecodable;
      std::int64_t id = 0;
      const RunLogChange c = builder.add(channel, data, size, &id);
      if (builder.log().undecodable != bad_before)
        spdlog::warn("a {}-byte message on {} does not decode: skipped", size, channel);
      if (c == RunLogChange::NewPlan || c == RunLogChange::TaskEnded) dirty.insert(id);
      if (c == RunLogChange::TaskEnded) ++result.tasks_ended;
    }, kWatchQueue);
  }
  const auto record = [&](const fs::path& f) {
    if (std::find(result.files.begin(), result.files.end(), f) == result.files.end()) result.files.push_back(f);
  };
  const auto flush = [&] {
    if (dirty.empty()) return;
    for (const LoggedTask& t : builder.log().tasks) {
      if (!dirty.count(t.task_id)) continue;
      const auto files = writer.renderTask(t);
      for (const auto& f : files) record(f);
      spdlog::info("task {}: {} page(s) written ({})", t.task_id, files.size(),
                   t.last_status ? t.last_status->state : "no status");
    }
    dirty.clear();
    record(writer.writeIndex(builder.log()));
  };

  spdlog::info("pushgrasp-report watching {} -> {}", bus.url(), out.string());
  const auto start = std::chrono::steady_clock::now();
  const auto timed_out = [&] {
    return timeout_s > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= timeout_s;
  };
  while (!messaging::stopRequested() && !(tasks > 0 && result.tasks_ended >= tasks) && !timed_out()) {
    heartbeat.tick("watching");
    bus.drain(100);  // everything queued first: pages drawn once per burst, not once per plan
    flush();
  }
  bus.drain(0);
  flush();
  record(writer.writeIndex(builder.log()));
  heartbeat.tick("stopping", true);
  if (tasks > 0 && result.tasks_ended < tasks)
    spdlog::warn("{} of {} task(s) ended before the watch stopped", result.tasks_ended, tasks);
  return result;
}

}  // namespace pushgrasp::report
