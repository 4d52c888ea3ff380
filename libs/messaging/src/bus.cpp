#include "pushgrasp/messaging/bus.hpp"

#include "pushgrasp/heartbeat_t.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <unistd.h>

namespace pushgrasp::messaging {

std::string checkLcmUrl(const std::string& url) {
  if (url.rfind("memq://", 0) == 0 || url.rfind("file://", 0) == 0) return url;
  if (url.rfind("udpm://", 0) != 0)
    throw std::invalid_argument("LCM URL '" + url + "': use udpm://ADDR:PORT?ttl=0, memq:// or file://");
  // find "ttl=" as an option after '?' or '&'
  const std::size_t q = url.find('?');
  std::size_t at = std::string::npos;
  for (std::size_t i = q; i != std::string::npos && i < url.size(); i = url.find('&', i + 1))
    if (url.compare(i + 1, 4, "ttl=") == 0) at = i + 5;
  if (at == std::string::npos) return url + (q == std::string::npos ? "?ttl=0" : "&ttl=0");
  const std::string ttl = url.substr(at, url.find('&', at) - at);
  if (ttl != "0")
    throw std::invalid_argument("LCM URL '" + url + "': ttl=" + ttl + " would leave this host; pushgrasp only uses ttl=0");
  return url;
}

std::string defaultLcmUrl() {
  const char* env = std::getenv("PUSHGRASP_LCM_URL");
  return env && *env ? std::string(env) : std::string(kDefaultLcmUrl);
}

Bus::Bus(const std::string& url) : url_(checkLcmUrl(url)), lcm_(url_) {
  if (!lcm_.good())
    throw std::invalid_argument("cannot start LCM on '" + url_ +
                                "' (for udpm a multicast route is needed: ip route add 224.0.0.0/4 dev lo)");
}

void Bus::subscribeRaw(const std::string& channel, std::function<void(const void*, int)> handler) {
  subs_.push_back(Sub{this, channel, std::move(handler)});
  lcm_.subscribeFunction(channel, &Bus::dispatch, &subs_.back());
}

void Bus::dispatch(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Sub* sub) {
  try {
    sub->fn(rbuf->data, static_cast<int>(rbuf->data_size));
    ++sub->bus->handled_;
  } catch (const std::exception& e) {
    ++sub->bus->rejected_;
    spdlog::warn("ignored a message on {}: {}", channel, e.what());
  }
}

bool Bus::handle(int timeout_ms) { return lcm_.handleTimeout(timeout_ms) >= 0; }

Heartbeat::Heartbeat(Bus& bus, std::string process, std::chrono::milliseconds period)
    : bus_(bus), process_(std::move(process)), period_(period) {}

void Heartbeat::tick(const std::string& state, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && seq_ > 0 && now - last_ < period_) return;
  last_ = now;
  pushgrasp::heartbeat_t hb{};
  hb.utime = nowUtime();
  hb.process = process_;
  hb.pid = static_cast<int32_t>(::getpid());
  hb.seq = seq_++;
  hb.state = state;
  hb.handled = bus_.handled();
  hb.rejected = bus_.rejected();
  bus_.publish(kChannelHeartbeat, hb);
}

void logToStderr(const std::string& process) {
  if (spdlog::get(process)) return;
  spdlog::set_default_logger(spdlog::stderr_color_mt(process));
}

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void onStopSignal(int) {
  if (g_stop) std::_Exit(130);
  g_stop = 1;
}
}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool stopRequested() { return g_stop != 0; }
void resetStop() { g_stop = 0; }

}  // namespace pushgrasp::messaging
