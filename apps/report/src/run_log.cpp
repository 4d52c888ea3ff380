#include "run_log.hpp"

#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/log_file.hpp"

#include "pushgrasp/arm_command_t.hpp"
#include "pushgrasp/arm_state_t.hpp"
#include "pushgrasp/exec_status_t.hpp"
#include "pushgrasp/object_state_t.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/plan_t.hpp"
#include "pushgrasp/task_t.hpp"

#include <stdexcept>

namespace pushgrasp::report {

namespace {

constexpr std::size_t kMaxArmCommands = 1'000'000;  // a log of garbage ids cannot grow the map further

template <class Msg>
bool decode(const void* data, int size, Msg& m) {
  return m.decode(data, 0, size) == size;
}

LoggedTask& taskFor(RunLog& log, std::int64_t id) {
  for (auto& t : log.tasks)
    if (t.task_id == id) return t;
  log.tasks.push_back({});
  log.tasks.back().task_id = id;
  return log.tasks.back();
}

}  // namespace

RunLogChange RunLogBuilder::add(const std::string& ch, const void* data, int size, std::int64_t* task_id) {
  using namespace messaging;
  RunLog& log = log_;
  std::int64_t id = 0;
  RunLogChange change = RunLogChange::None;
  try {
    if (ch == kChannelTask) {
      pushgrasp::task_t m;
      if (!decode(data, size, m)) throw std::invalid_argument("task");
      LoggedTask& t = taskFor(log, m.task_id);
      t.has_task = true;
      t.object = fromMsg(m.object);
      t.has_object = true;
      t.start = fromMsg(m.start);
      t.goal = fromMsg(m.goal);
      t.mode = m.mode;
      t.engine = m.engine;
      id = m.task_id;
      change = RunLogChange::Task;
    } else if (ch == kChannelPlanRequest) {
      pushgrasp::plan_request_t m;
      if (!decode(data, size, m)) throw std::invalid_argument("request");
      const core::ObjectSpec spec = fromMsg(m.object);
      log.request_objects[m.request_id] = spec;
      if (m.task_id != 0) {
        LoggedTask& t = taskFor(log, m.task_id);
        if (!t.has_object) {
          t.object = spec;
          t.has_object = true;
          t.start = fromMsg(m.start);
          t.goal = fromMsg(m.goal);
          t.mode = m.mode;
        }
        id = m.task_id;
      }
      change = RunLogChange::Task;
    } else if (ch == kChannelPlan) {
      pushgrasp::plan_t m;
      if (!decode(data, size, m)) throw std::invalid_argument("plan");
      planning::Plan p = fromMsg(m);
      log.plans.push_back(p);
      if (m.task_id != 0) {
        LoggedTask& t = taskFor(log, m.task_id);
        t.plans.push_back(p);
        t.arm_postures.emplace_back();
        id = m.task_id;
        change = RunLogChange::NewPlan;
      }
    } else if (ch == kChannelArmCommand) {
      pushgrasp::arm_command_t m;
      if (!decode(data, size, m)) throw std::invalid_argument("arm command");
      if (m.command_id > 0 && m.task_id != 0 && log.arm_commands.size() < kMaxArmCommands)
        log.arm_commands[m.command_id] = {m.task_id, m.action_index, m.motion, false};
    } else if (ch == kChannelArmState) {
      pushgrasp::arm_state_t m;
      if (!decode(data, size, m)) throw std::invalid_argument("arm state");
      const auto it = log.arm_commands.find(m.command_id);
      if (m.status == pushgrasp::arm_state_t::DONE && it != log.arm_commands.end() && !it->second.done &&
          it->second.motion == "contact" && it->second.action >= 0 &&
          m.joint_names.size() == m.position.size()) {
        it->second.done = true;
        LoggedTask& t = taskFor(log, it->second.task_id);
        if (!t.arm_postures.empty()) {  // the motion executes an action of the task's last plan
          t.arm_postures.back().push_back({it->second.action, m.robot, m.joint_names, m.position});
          id = t.task_id;
          change = RunLogChange::Task;
        }
      }
    } else if (ch == kChannelObjectState) {
      pushgrasp::object_state_t m;
      if (!decode(data, size, m)) throw std::invalid_argument("state");
      taskFor(log, m.task_id).observed.push_back(fromMsg(m.pose));
      id = m.task_id;
      change = RunLogChange::Task;
    } else if (ch == kChannelExecStatus) {
      pushgrasp::exec_status_t m;
      if (!decode(data, size, m)) throw std::invalid_argument("status");
      LoggedStatus s;
      s.state = m.state;
      s.message = m.message;
      s.actions_done = m.actions_done;
      s.actions_planned = m.actions_planned;
      s.replans = m.replans;
      s.pose = fromMsg(m.pose);
      s.distance_m = m.distance;
      s.planned_probability = m.planned_probability;
      LoggedTask& t = taskFor(log, m.task_id);
      const bool ended_before = t.last_status && (t.last_status->state == "reached" || t.last_status->state == "failed");
      t.last_status = s;
      id = m.task_id;
      change = !ended_before && (s.state == "reached" || s.state == "failed") ? RunLogChange::TaskEnded
                                                                              : RunLogChange::Task;
    }
  } catch (const std::exception&) {  // lcm-gen throws std::length_error for a corrupt string
    ++log.undecodable;  // a message that does not decode or convert: skipped
    return RunLogChange::None;
  }
  if (task_id) *task_id = id;
  return change;
}

RunLog readRunLog(const std::filesystem::path& file) {
  constexpr std::uint64_t kMaxLogBytes = 4ull << 30;
  {
    // an LCM log starts with the sync word 0xEDA1DA01
    unsigned char magic[4] = {0, 0, 0, 0};
    const core::ReadableFile f(file, kMaxLogBytes);  // a regular file of known size
    if (f.readAt(0, reinterpret_cast<char*>(magic), 4) != 4 || magic[0] != 0xED || magic[1] != 0xA1 ||
        magic[2] != 0xDA || magic[3] != 0x01)
      throw std::invalid_argument(file.string() + ": not an LCM log");
  }
  messaging::LogReader lf(file, kMaxLogBytes);  // every claimed length checked before it is used
  RunLogBuilder builder;
  messaging::LogEvent ev;
  while (lf.next(ev) == messaging::LogReader::Next::Event) {
    ++builder.log().events;
    builder.add(ev.channel, ev.data.data(), static_cast<int>(ev.data.size()));
  }
  RunLog log = std::move(builder.log());
  log.undecodable += lf.damaged() + (lf.truncated() ? 1 : 0);  // damaged stretches, a cut-short tail
  return log;
}

}  // namespace pushgrasp::report
