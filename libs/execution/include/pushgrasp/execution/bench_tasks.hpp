#pragma once
// The executed benchmarks' tasks: table IV's two cases and random lying-box tasks (one rule
// for `bench` and `bench-learning`).

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/object.hpp"

#include <cstdint>
#include <vector>

namespace pushgrasp::execution {

struct BenchCase {
  core::ObjectPose start, goal;
};

/// Table IV's case 1 and case 2.
std::vector<BenchCase> table4Cases();

/// True when the footprint of a box of `dims` at `pose` lies on the table top (edges included).
bool footprintOnTable(const core::ObjectDims& dims, const core::TableConfig& table, const core::ObjectPose& pose);

/// `n` random tasks for `seed`: a lying box (one of the X and Y reference axes up or down) moved
/// to another place and yaw on the same face, start and goal centres within 5..25 cm of the table
/// corner, both footprints of a box of `dims` on the table top (`footprintOnTable`), and more than
/// 6 cm (pose distance) apart. Pushes topple a box that stands on its end and seldom turn one face
/// up exactly, so a random face change would mostly test luck.
std::vector<BenchCase> randomLyingBoxTasks(int n, std::uint64_t seed, const core::ObjectDims& dims,
                                           const core::TableConfig& table);

}  // namespace pushgrasp::execution
