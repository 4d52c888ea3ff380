#include "pushgrasp/execution/bench_tasks.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/core/util.hpp"

#include <random>

namespace pushgrasp::execution {

std::vector<BenchCase> table4Cases() {
  return {{{0.20, 0.10, core::parseOrientation("180:0:60")}, {0.10, 0.20, core::parseOrientation("0:-90:0")}},
          {{0.25, 0.12, core::parseOrientation("90:0:210")}, {0.10, 0.20, core::parseOrientation("90:0:0")}}};
}

bool footprintOnTable(const core::ObjectDims& dims, const core::TableConfig& table, const core::ObjectPose& pose) {
  for (const Eigen::Vector2d& c : core::footprint(dims, pose.ori, pose.x, pose.y))
    if (!(c.x() >= 0 && c.x() <= table.size_x_m && c.y() >= 0 && c.y() <= table.size_y_m)) return false;
  return true;
}

std::vector<BenchCase> randomLyingBoxTasks(int n, std::uint64_t seed, const core::ObjectDims& dims,
                                           const core::TableConfig& table) {
  std::vector<BenchCase> out;
  std::mt19937_64 rng(seed);
  const auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  while (static_cast<int>(out.size()) < n) {
    static const int groups[4] = {1, 2, 4, 5};
    const int g = 12 * groups[rng() % 4];
    BenchCase k{{0.05 + 0.20 * u(), 0.05 + 0.20 * u(), g + static_cast<int>(rng() % 12)},
                {0.05 + 0.20 * u(), 0.05 + 0.20 * u(), g + static_cast<int>(rng() % 12)}};
    // a pose whose footprint reaches over the edge is no task: the planner refuses such a goal
    if (core::poseDistance(k.start, k.goal) > 0.06 && footprintOnTable(dims, table, k.start) &&
        footprintOnTable(dims, table, k.goal))
      out.push_back(k);
  }
  return out;
}

}  // namespace pushgrasp::execution
