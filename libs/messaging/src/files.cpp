#include "pushgrasp/messaging/files.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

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
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  // lcm::LogFile writes by path, so write the temporary log and rename it into place
  fs::path tmp = file;
  tmp += ".tmp" + std::to_string(::getpid());
  {
    lcm::LogFile log(tmp.string(), "w");
    if (!log.good()) throw std::runtime_error("cannot write " + tmp.string());
    lcm::LogEvent ev{};
    ev.eventnum = 0;
    ev.timestamp = core::creationUtime();
    ev.channel = channel;
    ev.datalen = static_cast<int32_t>(encoded.size());
    ev.data = const_cast<char*>(encoded.data());
    if (log.writeEvent(&ev) != 0) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string());
    }
    std::fflush(log.getFilePtr());
    ::fsync(fileno(log.getFilePtr()));
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + file.string() + ": " + ec.message());
  }
}

std::string readMessageFile(const fs::path& file, std::string* channel) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw std::invalid_argument(file.string() + ": no such file");
  lcm::LogFile log(file.string(), "r");
  if (!log.good()) throw std::invalid_argument(file.string() + ": cannot open");
  const lcm::LogEvent* ev = log.readNextEvent();
  if (!ev || ev->datalen < 0 || !ev->data)
    throw std::invalid_argument(file.string() + ": not an LCM log with a message (empty, truncated or corrupt)");
  if (channel) *channel = ev->channel;
  return std::string(static_cast<const char*>(ev->data), static_cast<std::size_t>(ev->datalen));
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

}  // namespace pushgrasp::messaging
