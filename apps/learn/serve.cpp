// pushgrasp-learn serve: learning from experience (paper section III-B) as a service.
#include "serve.hpp"

#include "pushgrasp/action_outcome_t.hpp"
#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/messaging/log_file.hpp"
#include "pushgrasp/transition_model_t.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <map>

namespace pushgrasp::learn {
namespace fs = std::filesystem;

namespace {

/// One PUSHGRASP_ACTION_OUTCOME event decoded; false for another channel or data that does not decode.
bool decodeOutcome(const messaging::LogEvent& ev, pushgrasp::action_outcome_t& m) {
  if (ev.channel != messaging::kChannelActionOutcome) return false;
  try {  // lcm-gen's decoders throw std::length_error for a corrupt string length
    return m.decode(ev.data.data(), 0, static_cast<int>(ev.data.size())) == static_cast<int>(ev.data.size());
  } catch (const std::exception&) {
    return false;
  }
}

struct ClassModel {
  fs::path in, out;
  learning::PushModel push;
  std::optional<learning::GraspModel> grasp;
  bool dirty = false;  // learned since it was last saved and published
};

}  // namespace

void applyOutcome(learning::PushModel& push, learning::GraspModel* grasp, const pushgrasp::action_outcome_t& m,
                  const learning::ExperienceSettings& settings) {
  const learning::ExperienceResult r = learning::applyExperience(push, grasp, messaging::fromMsg(m), settings);
  if (!r.learned()) throw std::invalid_argument("action_outcome_t." + r.reason);
}

int serveModels(const std::vector<fs::path>& models, const fs::path& out_dir, const std::string& lcm_url,
                const learning::ExperienceSettings& settings) {
  std::map<core::ObjectClass, ClassModel> by_class;
  for (const fs::path& f : models) {
    ClassModel cm{f, out_dir.empty() ? f : out_dir / f.filename(), messaging::loadPushModel(f), std::nullopt};
    try {
      cm.grasp = messaging::loadGraspModel(f);
    } catch (const std::invalid_argument&) {
    }
    const core::ObjectClass cls = cm.push.objectClass();
    by_class.emplace(cls, std::move(cm));
  }
  if (by_class.empty()) throw std::invalid_argument("no model to serve (give --model FILE)");
  messaging::logToStderr("pushgrasp-learn");
  messaging::Bus bus(lcm_url);
  messaging::Heartbeat heartbeat(bus, "pushgrasp-learn");
  messaging::installStopHandlers();
  const auto publish = [&](const ClassModel& cm) {
    pushgrasp::transition_model_t msg = messaging::toMsg(&cm.push, cm.grasp ? &*cm.grasp : nullptr);
    msg.utime = messaging::nowUtime();
    bus.publish(messaging::kChannelModel, msg);
  };
  bus.subscribe<pushgrasp::action_outcome_t>(messaging::kChannelActionOutcome, [&](const pushgrasp::action_outcome_t& m) {
    const core::ObjectClass cls = core::classFromName(m.class_name);
    auto it = by_class.find(cls);
    if (it == by_class.end()) throw std::invalid_argument("no model of class " + m.class_name + " is served here");
    ClassModel& cm = it->second;
    applyOutcome(cm.push, cm.grasp ? &*cm.grasp : nullptr, m, settings);
    cm.dirty = true;
    spdlog::info("learned from task {} action {} ({} part {} ori {}): L_P now {}", m.task_id, m.action_index,
                 m.kind == 0 ? "push" : "grasp", m.part, m.ori, cm.push.trials(m.ori, m.part));
  });
  // Saving (fsync) takes tens of milliseconds and a simulated robot sends an outcome every few,
  // among plans and models on the same socket: every outcome is learned as it comes, and at most
  // every 0.2 s each changed model is saved and then published (saving after each outcome kept
  // the socket unread long enough to drop outcomes). A model that cannot be saved is not
  // published; it stays changed and the next flush tries again.
  auto last_flush = std::chrono::steady_clock::now();
  const auto flush = [&](bool now) {
    const auto t = std::chrono::steady_clock::now();
    if (!now && t - last_flush < std::chrono::milliseconds(200)) return;
    last_flush = t;
    for (auto& [cls, cm] : by_class) {
      if (!cm.dirty) continue;
      cm.push.provenance.created_utime = messaging::nowUtime();
      try {
        messaging::saveModels(cm.out, &cm.push, cm.grasp ? &*cm.grasp : nullptr);
      } catch (const std::exception& e) {
        spdlog::warn("cannot save the learned model, not published: {}", e.what());
        continue;
      }
      publish(cm);
      cm.dirty = false;
    }
  };
  spdlog::info("pushgrasp-learn serving {} model(s) on {} (an executed push weighs {} trials, a grasp {})",
               by_class.size(), bus.url(), settings.push_weight, settings.grasp_weight);
  for (auto& [cls, cm] : by_class) publish(cm);  // a planner that starts first gets them too
  while (!messaging::stopRequested()) {
    heartbeat.tick("idle");
    bus.handle(20);
    flush(false);
  }
  flush(true);
  heartbeat.tick("stopping", true);
  return 0;
}

int rebuildFromExperience(const fs::path& experience, const fs::path& base_model, const fs::path& out,
                          const learning::ExperienceSettings& settings) {
  learning::PushModel push = messaging::loadPushModel(base_model);
  std::optional<learning::GraspModel> grasp;
  try {
    grasp = messaging::loadGraspModel(base_model);
  } catch (const std::invalid_argument&) {
  }
  messaging::LogReader log(experience);  // a regular file; every length checked before it is used
  int used = 0, skipped = 0;
  messaging::LogEvent ev;
  while (log.next(ev) == messaging::LogReader::Next::Event) {
    pushgrasp::action_outcome_t m;
    bool ok = decodeOutcome(ev, m);
    if (ok) {
      try {
        applyOutcome(push, grasp ? &*grasp : nullptr, m, settings);
        ++used;
      } catch (const std::invalid_argument& e) {
        ok = false;
      }
    }
    if (!ok) ++skipped;
  }
  // damaged stretches (resynchronized at the next sync word) and a cut-short last entry count too
  skipped += log.damaged() + (log.truncated() ? 1 : 0);
  push.provenance.engine += "+experience";
  messaging::saveModels(out, &push, grasp ? &*grasp : nullptr);
  std::printf("%d outcomes learned, %d skipped -> %s\n", used, skipped, out.c_str());
  if (log.damaged() > 0 || log.truncated())
    std::printf("the experience file is damaged: %d corrupt stretch(es), %llu bytes skipped%s\n", log.damaged(),
                static_cast<unsigned long long>(log.skippedBytes()), log.truncated() ? ", the last entry cut short" : "");
  return 0;
}

std::vector<learning::Experience> readExperienceLog(const fs::path& file) {
  messaging::LogReader log(file);  // a regular file; every length checked before it is used
  std::vector<learning::Experience> out;
  messaging::LogEvent ev;
  // the first damage throws ("FILE: corrupt LCM log at byte N: reason")
  while (log.next(ev, false) == messaging::LogReader::Next::Event) {
    if (ev.channel != messaging::kChannelActionOutcome) continue;
    pushgrasp::action_outcome_t m;
    if (!decodeOutcome(ev, m))
      throw std::invalid_argument(file.string() + ": event " + std::to_string(log.events()) + " on " +
                                  messaging::kChannelActionOutcome + " is not an action_outcome_t (corrupt)");
    try {
      out.push_back(messaging::fromMsg(m));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(file.string() + ": event " + std::to_string(log.events()) + ": " + e.what());
    }
  }
  if (log.truncated()) throw std::invalid_argument(file.string() + ": corrupt LCM log: the last event is cut short");
  return out;
}

bool isModelFile(const fs::path& file) {
  messaging::LogReader log(file);
  messaging::LogEvent ev;
  return log.next(ev, false) == messaging::LogReader::Next::Event && ev.channel == messaging::kChannelModel;
}

}  // namespace pushgrasp::learn
