#pragma once
// One executor per task id on a bus. An executor that receives a task claims it (an exec_status
// "claimed" carrying its id), waits kClaimWindow while it listens, and runs the task only if it
// heard no earlier claim; the earliest claim (utime, then executor id) wins everywhere, so two
// executors agree on the winner. The other one reports "taken" with "taken by ID". An executor
// that holds a task re-asserts its claim when it hears a later one (an executor that started
// late, a client that resent the task).

#include "pushgrasp/exec_status_t.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

namespace pushgrasp::messaging {

inline constexpr std::chrono::milliseconds kClaimWindow{250};

/// "pushgrasp-exec PID@HOST/NONCE": unique per process.
std::string executorId();

class TaskClaims {
 public:
  struct Claim {
    std::int64_t utime = 0;
    std::string by;
    bool before(const Claim& o) const { return utime != o.utime ? utime < o.utime : by < o.by; }
  };
  explicit TaskClaims(std::string me) : me_(std::move(me)) {}

  enum class OnTask { Claim, Taken, Repeat };
  /// A task arrived. Claim: new here and nobody's (publish claimMsg, then wait kClaimWindow);
  /// Taken: another executor holds it (publish takenMsg); Repeat: this executor holds it.
  OnTask task(std::int64_t task_id, std::int64_t now_utime);

  enum class OnClaim { Nothing, Lost, Reassert };
  /// Another executor's claim was heard. Lost: it is earlier than this executor's own claim
  /// (drop the task if it has not started, publish takenMsg); Reassert: this executor's claim is
  /// earlier (publish claimMsg again); Nothing: not a task of this executor (remembered).
  OnClaim heard(std::int64_t task_id, const Claim& other);

  /// True while this executor's claim of the task stands.
  bool mine(std::int64_t task_id) const;
  const std::string& me() const { return me_; }
  /// Who holds the task as far as this executor knows ("" if nobody).
  std::string holder(std::int64_t task_id) const;

  pushgrasp::exec_status_t claimMsg(std::int64_t task_id) const;
  pushgrasp::exec_status_t takenMsg(std::int64_t task_id) const;

 private:
  std::string me_;
  std::map<std::int64_t, Claim> best_;  // the earliest claim heard (or made) per task id
};

}  // namespace pushgrasp::messaging
