#pragma once
// Benchmarks of pushgrasp-reach (speed lives here, never in tests).

#include "pushgrasp/kinematics/robot.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::reach_app {

struct SolverStats {
  std::string name;  // "pushgrasp", "kdl_lma", "kdl_nr_jl"
  std::string protocol;  // how the solver was run and judged (README's benchmark table says it)
  int solved = 0;        // successes by the solver's own protocol
  int fk_checked = 0;    // of those, the ones that also pass our FK check (1e-5 m / rad, limits)
  int samples = 0;
  double mean_ms = 0, median_ms = 0;
  double success_rate() const { return samples ? static_cast<double>(solved) / samples : 0; }
};

/// Random joint vectors within limits -> FK -> targets; tolerance 1e-5 (position m, orientation
/// rad), a budget of timeout_s per target. Each solver gets its own best protocol: the mid-limits
/// seed, then random restarts until it succeeds by its own convergence test (ours: the FK check;
/// KDL: CartToJnt's return code, joints within limits) or the budget is spent. `fk_checked`
/// counts the successes that also pass our FK check.
std::vector<SolverStats> benchIk(const kinematics::Robot& robot, int samples, std::uint64_t seed,
                                 double timeout_s, bool with_kdl);

}  // namespace pushgrasp::reach_app
