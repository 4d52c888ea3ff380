#pragma once
// When a search stops, after OMPL's PlannerTerminationCondition: a deadline, target budgets and
// a cancel flag, composed with `||` (OMPL's plannerOrTerminationCondition). A request makes one
// Termination and hands it down to every sub-search (push RRT, local push planner, grasp place
// scan, mixed stages); a sub-search adds its own target budget (`parent || targets(n)`) and
// never gets a deadline of its own, so a request's time limit bounds the whole answer.

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace pushgrasp::planning {

/// Why a Termination says stop.
enum class StopReason { None = 0, Time = 1, Targets = 2, Cancelled = 3 };
/// "none", "time", "targets", "cancelled".
std::string stopReasonName(StopReason r);

class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops.
  Termination() = default;
  /// Stops at `deadline`.
  static Termination at(Clock::time_point deadline);
  /// Stops `seconds` from now. Throws std::invalid_argument for a negative or NaN value.
  static Termination after(double seconds);
  /// Stops once `budget` targets were counted through it (or through anything composed from it).
  /// Throws std::invalid_argument for a negative budget.
  static Termination targets(long long budget);
  /// Stops once `flag` is true (the flag must outlive every copy).
  static Termination cancelledBy(const std::atomic<bool>& flag);

  /// Stops when either does. Budgets are shared, not copied: a target counted through the
  /// result counts against the budgets of both.
  friend Termination operator||(const Termination& a, const Termination& b);

  /// Why to stop now (None: go on); reads the clock when there is a deadline.
  StopReason check() const;
  bool stop() const { return check() != StopReason::None; }
  /// Counts one target against every budget.
  void countTarget() const;
  /// Targets that may still be counted before a budget is used up (a large number when none).
  long long targetsLeft() const;
  /// The earliest deadline (Clock::time_point::max() when none).
  Clock::time_point deadline() const { return deadline_; }

 private:
  struct Budget {
    std::shared_ptr<long long> used;
    long long limit = 0;
  };
  Clock::time_point deadline_ = Clock::time_point::max();
  std::vector<Budget> budgets_;
  std::vector<const std::atomic<bool>*> cancel_;
};

}  // namespace pushgrasp::planning
