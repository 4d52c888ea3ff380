#pragma once
// The executed benchmarks' tasks: table IV's two cases and random lying-box tasks (one rule
// for `bench` and `bench-learning`).

#include "pushgrasp/core/grid.hpp"

#include <cstdint>
#include <vector>

namespace pushgrasp::execution {

struct BenchCase {
  core::ObjectPose start, goal;
};

/// Table IV's case 1 and case 2.
std::vector<BenchCase> table4Cases();

/// `n` random tasks for `seed`: a lying box (one of the X and Y reference axes up or down) moved
/// to another place and yaw on the same face, start and goal within 5..25 cm of the table corner
/// and more than 6 cm (pose distance) apart. Pushes topple a box that stands on its end and
/// seldom turn one face up exactly, so a random face change would mostly test luck.
std::vector<BenchCase> randomLyingBoxTasks(int n, std::uint64_t seed);

}  // namespace pushgrasp::execution
