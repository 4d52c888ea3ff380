// One executor per task id: claims over PUSHGRASP_EXEC_STATUS, the earliest wins.
#include "pushgrasp/messaging/task_claims.hpp"

#include "pushgrasp/messaging/convert.hpp"

#include <unistd.h>

#include <cstdio>
#include <random>

namespace pushgrasp::messaging {

std::string executorId() {
  char host[256] = {0};
  if (::gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "localhost");
  std::random_device rd;
  char nonce[16];
  std::snprintf(nonce, sizeof nonce, "%08x", static_cast<unsigned>(rd()));
  return "pushgrasp-exec " + std::to_string(::getpid()) + "@" + host + "/" + nonce;
}

TaskClaims::OnTask TaskClaims::task(std::int64_t task_id, std::int64_t now_utime) {
  auto it = best_.find(task_id);
  if (it != best_.end()) return it->second.by == me_ ? OnTask::Repeat : OnTask::Taken;
  best_[task_id] = Claim{now_utime, me_};
  return OnTask::Claim;
}

TaskClaims::OnClaim TaskClaims::heard(std::int64_t task_id, const Claim& other) {
  if (other.by == me_) return OnClaim::Nothing;  // our own claim, looped back
  auto it = best_.find(task_id);
  if (it == best_.end()) {
    best_[task_id] = other;
    return OnClaim::Nothing;
  }
  const bool was_mine = it->second.by == me_;
  if (other.before(it->second)) {
    it->second = other;
    return was_mine ? OnClaim::Lost : OnClaim::Nothing;
  }
  return was_mine ? OnClaim::Reassert : OnClaim::Nothing;
}

bool TaskClaims::mine(std::int64_t task_id) const {
  auto it = best_.find(task_id);
  return it != best_.end() && it->second.by == me_;
}

std::string TaskClaims::holder(std::int64_t task_id) const {
  auto it = best_.find(task_id);
  return it == best_.end() ? std::string() : it->second.by;
}

pushgrasp::exec_status_t TaskClaims::claimMsg(std::int64_t task_id) const {
  pushgrasp::exec_status_t s{};
  auto it = best_.find(task_id);
  s.utime = it != best_.end() && it->second.by == me_ ? it->second.utime : nowUtime();
  s.task_id = task_id;
  s.state = "claimed";
  s.message = "claimed by " + me_;
  s.executor = me_;
  return s;
}

pushgrasp::exec_status_t TaskClaims::takenMsg(std::int64_t task_id) const {
  pushgrasp::exec_status_t s{};
  s.utime = nowUtime();
  s.task_id = task_id;
  s.state = "taken";
  s.message = "taken by " + holder(task_id);
  s.executor = me_;
  return s;
}

}  // namespace pushgrasp::messaging
