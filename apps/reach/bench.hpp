#pragma once
// Benchmarks of pushgrasp-reach (speed lives here, never in tests).

#include "pushgrasp/kinematics/robot.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::reach_app {

struct SolverStats {
  std::string name;  // "pushgrasp", "kdl_lma", "kdl_nr_jl"
  int solved = 0;
  int samples = 0;
  double mean_ms = 0, median_ms = 0;
  double success_rate() const { return samples ? static_cast<double>(solved) / samples : 0; }
};

/// Random joint vectors within limits -> FK -> targets; each solver starts from the mid-limits
/// seed with tolerance 1e-5 (position m, orientation rad) and a timeout of timeout_s. A solve
/// counts as a success only when our FK check passes, the joints are within limits and it
/// finished within the timeout.
std::vector<SolverStats> benchIk(const kinematics::Robot& robot, int samples, std::uint64_t seed,
                                 double timeout_s, bool with_kdl);

}  // namespace pushgrasp::reach_app
