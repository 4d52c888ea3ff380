#include "run_log.hpp"

#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include "pushgrasp/exec_status_t.hpp"
#include "pushgrasp/object_state_t.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/plan_t.hpp"
#include "pushgrasp/task_t.hpp"

#include <lcm/lcm-cpp.hpp>

#include <fstream>
#include <stdexcept>

namespace pushgrasp::report {

namespace {

template <class Msg>
bool decode(const lcm::LogEvent& ev, Msg& m) {
  return m.decode(ev.data, 0, ev.datalen) >= 0;
}

LoggedTask& taskFor(RunLog& log, std::int64_t id) {
  for (auto& t : log.tasks)
    if (t.task_id == id) return t;
  log.tasks.push_back({});
  log.tasks.back().task_id = id;
  return log.tasks.back();
}

}  // namespace

RunLog readRunLog(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::invalid_argument("cannot read " + file.string() + ": no such file");
  {
    // an LCM log starts with the sync word 0xEDA1DA01
    std::ifstream f(file, std::ios::binary);
    unsigned char magic[4] = {0, 0, 0, 0};
    f.read(reinterpret_cast<char*>(magic), 4);
    if (!f || magic[0] != 0xED || magic[1] != 0xA1 || magic[2] != 0xDA || magic[3] != 0x01)
      throw std::invalid_argument(file.string() + ": not an LCM log");
  }
  lcm::LogFile lf(file.string(), "r");
  if (!lf.good()) throw std::invalid_argument(file.string() + ": cannot open");
  RunLog log;
  using namespace messaging;
  for (const lcm::LogEvent* ev = lf.readNextEvent(); ev; ev = lf.readNextEvent()) {
    ++log.events;
    if (!ev->data || ev->datalen < 0) continue;
    const std::string& ch = ev->channel;
    try {
      if (ch == kChannelTask) {
        pushgrasp::task_t m;
        if (!decode(*ev, m)) throw std::invalid_argument("task");
        LoggedTask& t = taskFor(log, m.task_id);
        t.has_task = true;
        t.object = fromMsg(m.object);
        t.has_object = true;
        t.start = fromMsg(m.start);
        t.goal = fromMsg(m.goal);
        t.mode = m.mode;
        t.engine = m.engine;
      } else if (ch == kChannelPlanRequest) {
        pushgrasp::plan_request_t m;
        if (!decode(*ev, m)) throw std::invalid_argument("request");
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
        }
      } else if (ch == kChannelPlan) {
        pushgrasp::plan_t m;
        if (!decode(*ev, m)) throw std::invalid_argument("plan");
        planning::Plan p = fromMsg(m);
        log.plans.push_back(p);
        if (m.task_id != 0) taskFor(log, m.task_id).plans.push_back(p);
      } else if (ch == kChannelObjectState) {
        pushgrasp::object_state_t m;
        if (!decode(*ev, m)) throw std::invalid_argument("state");
        taskFor(log, m.task_id).observed.push_back(fromMsg(m.pose));
      } else if (ch == kChannelExecStatus) {
        pushgrasp::exec_status_t m;
        if (!decode(*ev, m)) throw std::invalid_argument("status");
        LoggedStatus s;
        s.state = m.state;
        s.message = m.message;
        s.actions_done = m.actions_done;
        s.actions_planned = m.actions_planned;
        s.replans = m.replans;
        s.pose = fromMsg(m.pose);
        s.distance_m = m.distance;
        s.planned_probability = m.planned_probability;
        taskFor(log, m.task_id).last_status = s;
      }
    } catch (const std::invalid_argument&) {
      ++log.undecodable;  // a message that does not decode or convert: skipped
    }
  }
  return log;
}

}  // namespace pushgrasp::report
