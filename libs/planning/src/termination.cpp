#include "pushgrasp/planning/termination.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pushgrasp::planning {

std::string stopReasonName(StopReason r) {
  switch (r) {
    case StopReason::None: return "none";
    case StopReason::Time: return "time";
    case StopReason::Targets: return "targets";
    case StopReason::Cancelled: return "cancelled";
  }
  return "none";
}

Termination Termination::at(Clock::time_point deadline) {
  Termination t;
  t.deadline_ = deadline;
  return t;
}

Termination Termination::after(double seconds) {
  if (!(seconds >= 0))
    throw std::invalid_argument("termination: a time limit must be >= 0 s, got " + std::to_string(seconds));
  // beyond a year is no limit (and would overflow the clock's representation)
  if (seconds > 3.2e7) return Termination();
  return at(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
}

Termination Termination::targets(long long budget) {
  if (budget < 0) throw std::invalid_argument("termination: a target budget must be >= 0, got " + std::to_string(budget));
  Termination t;
  t.budgets_.push_back({std::make_shared<long long>(0), budget});
  return t;
}

Termination Termination::cancelledBy(const std::atomic<bool>& flag) {
  Termination t;
  t.cancel_.push_back(&flag);
  return t;
}

Termination operator||(const Termination& a, const Termination& b) {
  Termination t = a;
  t.deadline_ = std::min(a.deadline_, b.deadline_);
  t.budgets_.insert(t.budgets_.end(), b.budgets_.begin(), b.budgets_.end());
  t.cancel_.insert(t.cancel_.end(), b.cancel_.begin(), b.cancel_.end());
  return t;
}

StopReason Termination::check() const {
  for (const auto* c : cancel_)
    if (c->load(std::memory_order_relaxed)) return StopReason::Cancelled;
  for (const Budget& b : budgets_)
    if (*b.used >= b.limit) return StopReason::Targets;
  if (deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) return StopReason::Time;
  return StopReason::None;
}

void Termination::countTarget() const {
  for (const Budget& b : budgets_) ++*b.used;
}

long long Termination::targetsLeft() const {
  long long left = std::numeric_limits<long long>::max();
  for (const Budget& b : budgets_) left = std::min(left, std::max(0LL, b.limit - *b.used));
  return left;
}

}  // namespace pushgrasp::planning
