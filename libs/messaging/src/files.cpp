#include "pushgrasp/messaging/files.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/log_file.hpp"


#include <stdexcept>

namespace pushgrasp::messaging {
namespace fs = std::filesystem;
namespace {

template <class Msg>
std::string encode(const Msg& m) {
  std::string bytes(static_cast<std::size_t>(m.getEncodedSize()), '\0');
  if (m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) < 0)
    throw std::runtime_error(std::string("cannot encode a ") + Msg::getTypeName());
  return bytes;
}

template <class Msg>
Msg decodeFile(const fs::path& file) {
  const std::string bytes = readMessageFile(file);
  Msg m;
  int n = -1;
  try {
    n = m.decode(bytes.data(), 0, static_cast<int>(bytes.size()));
  } catch (const std::exception&) {
    n = -1;  // absurd array sizes make the generated code throw (bad_alloc, length_error)
  }
  if (n != static_cast<int>(bytes.size()))
    throw std::invalid_argument(file.string() + ": not a " + Msg::getTypeName() +
                                " message (wrong type, truncated or corrupt)");
  return m;
}

template <class T, class Msg>
T convertFile(const fs::path& file, const Msg& m) {
  try {
    return fromMsg(m);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
}

}  // namespace

void writeMessageFile(const fs::path& file, const std::string& channel, const std::string& encoded) {
  LogEvent ev;
  ev.timestamp = core::creationUtime();
  ev.channel = channel;
  ev.data = encoded;
  core::writeFileAtomic(file, encodeLogEvent(ev));
}

std::string readMessageFile(const fs::path& file, std::string* channel) {
  LogReader log(file);
  LogEvent ev;
  if (log.next(ev, false) != LogReader::Next::Event)
    throw std::invalid_argument(file.string() + ": not an LCM log with a message (empty, truncated or corrupt)");
  if (channel) *channel = ev.channel;
  return std::move(ev.data);
}

void saveReachMap(const fs::path& file, const reachability::ReachMap& map) {
  writeMessageFile(file, kChannelReachMap, encode(toMsg(map)));
}

reachability::ReachMap loadReachMap(const fs::path& file) {
  return convertFile<reachability::ReachMap>(file, decodeFile<pushgrasp::reach_map_t>(file));
}

void saveModels(const fs::path& file, const learning::PushModel* push, const learning::GraspModel* grasp) {
  writeMessageFile(file, kChannelModel, encode(toMsg(push, grasp)));
}
void savePushModel(const fs::path& file, const learning::PushModel& model) { saveModels(file, &model, nullptr); }
void saveGraspModel(const fs::path& file, const learning::GraspModel& model) { saveModels(file, nullptr, &model); }

learning::PushModel loadPushModel(const fs::path& file) {
  Models m = convertFile<Models>(file, decodeFile<pushgrasp::transition_model_t>(file));
  if (!m.push) throw std::invalid_argument(file.string() + ": holds no push model");
  return std::move(*m.push);
}

learning::GraspModel loadGraspModel(const fs::path& file) {
  Models m = convertFile<Models>(file, decodeFile<pushgrasp::transition_model_t>(file));
  if (!m.grasp) throw std::invalid_argument(file.string() + ": holds no grasp model");
  return std::move(*m.grasp);
}

ModelSections modelSections(const fs::path& file) {
  const pushgrasp::transition_model_t m = decodeFile<pushgrasp::transition_model_t>(file);
  return {m.has_push != 0, m.has_grasp != 0};
}

void savePlan(const fs::path& file, const planning::Plan& plan) {
  writeMessageFile(file, kChannelPlan, encode(toMsg(plan)));
}

planning::Plan loadPlan(const fs::path& file) {
  return convertFile<planning::Plan>(file, decodeFile<pushgrasp::plan_t>(file));
}

void savePolicy(const fs::path& file, const planning::Policy& policy) {
  writeMessageFile(file, kChannelPolicy, encode(toMsg(policy)));
}

planning::Policy loadPolicy(const fs::path& file) {
  return convertFile<planning::Policy>(file, decodeFile<pushgrasp::policy_t>(file));
}

}  // namespace pushgrasp::messaging
