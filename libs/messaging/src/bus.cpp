#include "pushgrasp/messaging/bus.hpp"

#include "pushgrasp/heartbeat_t.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <set>
#include <cstdlib>
#include <stdexcept>
#include <unistd.h>

namespace pushgrasp::messaging {

// The one URL rule (tools/python/pushgrasp_client.py applies the same rule, and both are tested
// against tests/data/lcm_urls.txt): memq:// and file://... pass; udpm://ADDR:PORT takes options
// KEY=VALUE joined by '&', each key at most once, keys ttl (exactly "0") and recv_buf_size
// (decimal digits) only; a URL without ttl gets "ttl=0" appended.
std::string checkLcmUrl(const std::string& url) {
  const auto refuse = [&url](const std::string& why) -> std::string {
    throw std::invalid_argument("LCM URL '" + url + "': " + why);
  };
  if (url.rfind("memq://", 0) == 0 || url.rfind("file://", 0) == 0) return url;
  if (url.rfind("udpm://", 0) != 0) return refuse("use udpm://ADDR:PORT?ttl=0, memq:// or file://");
  const std::size_t q = url.find('?');
  const std::string where = url.substr(7, q == std::string::npos ? std::string::npos : q - 7);
  if (where.find_first_not_of("0123456789.:") != std::string::npos)
    return refuse("expected udpm://ADDR:PORT with a numeric address, got '" + where + "'");
  if (q == std::string::npos) return url + "?ttl=0";
  const std::string query = url.substr(q + 1);
  std::set<std::string> keys;
  std::size_t start = 0;
  bool has_ttl = false;
  for (;;) {
    const std::size_t amp = query.find('&', start);
    const std::string opt = query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
    const std::size_t eq = opt.find('=');
    if (eq == std::string::npos || eq == 0 || opt.find('=', eq + 1) != std::string::npos)
      return refuse("option '" + opt + "' is not KEY=VALUE");
    const std::string key = opt.substr(0, eq), value = opt.substr(eq + 1);
    if (!keys.insert(key).second) return refuse("option '" + key + "' given twice");
    const bool digits = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
    if (key == "ttl") {
      if (value != "0") return refuse("ttl=" + value + " would leave this host; pushgrasp only uses ttl=0");
      has_ttl = true;
    } else if (key == "recv_buf_size") {
      if (!digits || value.size() > 10) return refuse("recv_buf_size=" + value + " is not a byte count");
    } else {
      return refuse("unknown option '" + key + "' (ttl, recv_buf_size)");
    }
    if (amp == std::string::npos) break;
    start = amp + 1;
  }
  return has_ttl ? url : url + "&ttl=0";
}

std::string defaultLcmUrl() {
  const char* env = std::getenv("PUSHGRASP_LCM_URL");
  return env && *env ? std::string(env) : std::string(kDefaultLcmUrl);
}

namespace {

// what liblcm prints on stderr while `f` runs, one line (stderr is a temporary file meanwhile)
template <class F>
std::string capturingStderr(F&& f) {
  std::fflush(stderr);
  std::FILE* tmp = std::tmpfile();
  const int saved = tmp ? ::dup(STDERR_FILENO) : -1;
  if (saved < 0 || ::dup2(::fileno(tmp), STDERR_FILENO) < 0) {
    if (saved >= 0) ::close(saved);
    if (tmp) std::fclose(tmp);
    f();
    return "";
  }
  try {
    f();
  } catch (...) {
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
    std::fclose(tmp);
    throw;
  }
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::string text;
  std::rewind(tmp);
  char buf[512];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, tmp)) > 0 && text.size() < 4096) text.append(buf, n);
  std::fclose(tmp);
  for (char& ch : text)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

Bus::Bus(const std::string& url) : url_(checkLcmUrl(url)) {
  const std::string said = capturingStderr([&] { lcm_ = std::make_unique<lcm::LCM>(url_); });
  if (!lcm_->good())
    throw std::invalid_argument("cannot start LCM on '" + url_ + "'" + (said.empty() ? "" : ": liblcm says \"" + said + "\"") +
                                " (for udpm a multicast route is needed: ip route add 224.0.0.0/4 dev lo)");
  if (!said.empty()) spdlog::warn("LCM on {}: {}", url_, said);
}

void Bus::subscribeRaw(const std::string& channel, std::function<void(const void*, int)> handler,
                       int queue_capacity) {
  subs_.push_back(Sub{this, channel, std::move(handler)});
  lcm::Subscription* sub = lcm_->subscribeFunction(channel, &Bus::dispatch, &subs_.back());
  if (sub && queue_capacity != kDefaultQueueCapacity) sub->setQueueCapacity(std::max(1, queue_capacity));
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

bool Bus::handle(int timeout_ms) { return lcm_->handleTimeout(timeout_ms) >= 0; }

int Bus::drain(int timeout_ms, int max_messages) {
  int handled = 0;
  for (int r = lcm_->handleTimeout(timeout_ms); r != 0 && handled < max_messages; r = lcm_->handleTimeout(0)) {
    if (r < 0) return -1;
    ++handled;
  }
  return handled;
}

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
