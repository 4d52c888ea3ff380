#pragma once
// The LCM bus as services use it: typed publish/subscribe where an undecodable or meaningless
// message is logged and counted, never fatal; heartbeats; clean stop on SIGINT/SIGTERM.

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <string>

namespace pushgrasp::messaging {

/// Checks an LCM URL: udpm must stay on this host (ttl=0; added when the URL names no ttl, any
/// other ttl is refused); memq:// and file:// pass. Returns the URL to use. Throws
/// std::invalid_argument otherwise.
std::string checkLcmUrl(const std::string& url);
/// $PUSHGRASP_LCM_URL if set, else the project default (udpm, port 7667, ttl=0).
std::string defaultLcmUrl();

class Bus {
 public:
  /// Opens LCM on `url` (checked by checkLcmUrl). Throws std::invalid_argument when LCM
  /// cannot start there; what liblcm printed meanwhile is part of that message (or, when LCM
  /// starts, logged as a warning), never a stray line on stderr.
  explicit Bus(const std::string& url);

  template <class Msg>
  void publish(const std::string& channel, const Msg& msg) {
    lcm_->publish(channel, &msg);
  }
  void publishRaw(const std::string& channel, const void* data, int size) {
    lcm_->publish(channel, data, static_cast<unsigned int>(size));
  }

  /// Calls `handler` with each decoded message on `channel`. A message that does not decode,
  /// or whose handler throws, is logged as a warning and counted in rejected().
  template <class Msg>
  void subscribe(const std::string& channel, std::function<void(const Msg&)> handler) {
    subscribeRaw(channel, [handler, channel](const void* data, int size) {
      Msg msg;
      if (msg.decode(data, 0, size) != size) throw std::invalid_argument("cannot decode a " + std::string(Msg::getTypeName()) + " message (" + std::to_string(size) + " bytes) on " + channel);
      handler(msg);
    });
  }
  /// Raw subscription; exceptions from the handler count as rejections. `queue_capacity`: how
  /// many received messages may wait for handle() before liblcm drops new ones (its default is
  /// 30; a reader that is busy between handle() calls, such as one that renders, needs more).
  void subscribeRaw(const std::string& channel, std::function<void(const void*, int)> handler,
                    int queue_capacity = kDefaultQueueCapacity);
  static constexpr int kDefaultQueueCapacity = 30;

  /// Handles at most one message, waiting for up to timeout_ms. Returns false on an LCM error.
  bool handle(int timeout_ms);
  /// Waits up to timeout_ms for a message, then handles the messages already queued, at most
  /// `max_messages` (a flood does not hold the caller). Returns how many were handled, or -1 on
  /// an LCM error.
  int drain(int timeout_ms, int max_messages = 1000);

  std::int64_t handled() const { return handled_; }
  std::int64_t rejected() const { return rejected_; }
  const std::string& url() const { return url_; }
  lcm::LCM& raw() { return *lcm_; }

 private:
  struct Sub {
    Bus* bus;
    std::string channel;
    std::function<void(const void*, int)> fn;
  };
  static void dispatch(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Sub* sub);
  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::list<Sub> subs_;
  std::int64_t handled_ = 0, rejected_ = 0;
};

/// Publishes heartbeat_t on PUSHGRASP_HEARTBEAT at most once per period.
class Heartbeat {
 public:
  Heartbeat(Bus& bus, std::string process, std::chrono::milliseconds period = std::chrono::milliseconds(1000));
  /// Publishes now if the period has passed (or `force`).
  void tick(const std::string& state, bool force = false);

 private:
  Bus& bus_;
  std::string process_;
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point last_{};
  std::int64_t seq_ = 0;
};

/// Services log to stderr (stdout stays for results): makes spdlog's default logger a stderr one
/// named after the process.
void logToStderr(const std::string& process);

/// SIGINT/SIGTERM set a flag that serve loops poll (the second signal exits at once).
void installStopHandlers();
bool stopRequested();
/// For tests: clear the flag.
void resetStop();

}  // namespace pushgrasp::messaging
