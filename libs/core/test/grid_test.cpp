// The local 3x3 grid (section II-B4), local <-> world outcomes and pose distance.

#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace pushgrasp::core;
using namespace pushgrasp::core::test;

TEST_CASE("local cell offsets: 3r + c, c -> x -1,0,+1, r -> y +1,0,-1", "[grid]") {
  const double s = 0.03;
  // transcribed from ARCHITECTURE.md, reading order seen from above
  const double expected[9][2] = {{-1, 1}, {0, 1}, {1, 1}, {-1, 0}, {0, 0},
                                 {1, 0},  {-1, -1}, {0, -1}, {1, -1}};
  for (int cell = 0; cell < 9; ++cell) {
    const Eigen::Vector2d o = localCellOffset(cell, s);
    CHECK(o.x() == Approx(expected[cell][0] * s).margin(1e-15));
    CHECK(o.y() == Approx(expected[cell][1] * s).margin(1e-15));
  }
  CHECK_THROWS_AS(localCellOffset(-1, s), std::invalid_argument);
  CHECK_THROWS_AS(localCellOffset(9, s), std::invalid_argument);
}

TEST_CASE("applyLocalOutcome turns the grid and the outcome by the current yaw", "[grid]") {
  const double s = 0.03;
  // yaw 90 deg: local +x (cell 5) is world +y; local +y (cell 1) is world -x
  ObjectPose p = applyLocalOutcome({0.1, 0.2, 3}, 5, 0, s);
  CHECK(p.x == Approx(0.1));
  CHECK(p.y == Approx(0.23));
  CHECK(p.ori == 3);
  p = applyLocalOutcome({0.1, 0.2, 3}, 1, 14, s);
  CHECK(p.x == Approx(0.07));
  CHECK(p.y == Approx(0.2));
  CHECK(p.ori == 17);
  // yaw 0: no turn
  p = applyLocalOutcome({0.1, 0.2, 24}, 0, 61, s);
  CHECK(p.x == Approx(0.07));
  CHECK(p.y == Approx(0.23));
  CHECK(p.ori == 61);
  CHECK_THROWS_AS(applyLocalOutcome({0, 0, 0}, 9, 0, s), std::invalid_argument);
  CHECK_THROWS_AS(applyLocalOutcome({0, 0, 72}, 4, 0, s), std::invalid_argument);
  CHECK_THROWS_AS(applyLocalOutcome({0, 0, 0}, 4, 72, s), std::invalid_argument);
  CHECK_THROWS_AS(applyLocalOutcome({0, 0, 0}, 4, 0, 0.0), std::invalid_argument);
}

TEST_CASE("local <-> world round trips at every yaw", "[grid]") {
  const double s = 0.03;
  for (int ori = 0; ori < kNumOrientations; ++ori) {
    const ObjectPose before{0.12, 0.17, ori};
    const double yaw = 30.0 * (ori % 12);
    for (int cell = 0; cell < 9; ++cell) {
      for (int out = 0; out < kNumOrientations; out += 5) {
        INFO("ori " << ori << " cell " << cell << " outcome " << out);
        const ObjectPose after = applyLocalOutcome(before, cell, out, s);
        // the world displacement is the local offset turned by the yaw (independent matrix)
        const Eigen::Vector3d off = rotZ(yaw) * Eigen::Vector3d(localCellOffset(cell, s).x(),
                                                                localCellOffset(cell, s).y(), 0);
        CHECK(after.x - before.x == Approx(off.x()).margin(1e-12));
        CHECK(after.y - before.y == Approx(off.y()).margin(1e-12));
        // the outcome orientation turned by the yaw, as a rotation
        CHECK(maxAbsDiff(orientationRotation(after.ori), rotZ(yaw) * orientationRotation(out)) < 1e-9);
        const LocalOutcome back = toLocalOutcome(before, after, s);
        CHECK(back.cell == cell);
        CHECK(back.ori == out);
      }
    }
  }
}

TEST_CASE("toLocalOutcome snaps to the nearest cell and clamps to the grid", "[grid]") {
  const double s = 0.03;
  // yaw 0: 1.2 cells in +x and 0.4 cells in -y -> cell 5; far away -> clamped corner
  CHECK(toLocalOutcome({0, 0, 0}, {0.036, -0.012, 0}, s).cell == 5);
  CHECK(toLocalOutcome({0, 0, 0}, {0.3, -0.3, 0}, s).cell == 8);
  CHECK(toLocalOutcome({0, 0, 0}, {-0.3, 0.3, 0}, s).cell == 0);
  CHECK(toLocalOutcome({0, 0, 0}, {0.001, 0.002, 5}, s).cell == 4);
  // yaw 90 deg (ori 3): world +x is local -y -> cell 7
  const LocalOutcome o = toLocalOutcome({0, 0, 3}, {0.03, 0.0, 5}, s);
  CHECK(o.cell == 7);
  CHECK(o.ori == 2);
  // outcome orientation turned back by the before yaw (wraps)
  CHECK(toLocalOutcome({0, 0, 11}, {0, 0, 12}, s).ori == 13);
}

TEST_CASE("pose distance: sqrt(|dp|^2 + (w theta)^2)", "[grid]") {
  CHECK(poseDistance({0, 0, 0}, {0.03, 0.04, 0}) == Approx(0.05));
  // 30 deg costs 3 cm by default
  CHECK(poseDistance({0, 0, 0}, {0, 0, 1}) == Approx(0.03));
  CHECK(poseDistance({0, 0, 0}, {0.04, 0, 1}) == Approx(0.05));
  CHECK(poseDistance({0, 0, 0}, {0, 0, 6}) == Approx(0.18));
  CHECK(poseDistance({0, 0, 0}, {0, 0, 1}, 0.0) == 0.0);
  CHECK(poseDistance({0, 0, 0}, {0, 0, 12}, 1.0) == Approx(kPi / 2));
  CHECK(poseDistance({0.1, 0.2, 7}, {0.3, 0.1, 40}) == poseDistance({0.3, 0.1, 40}, {0.1, 0.2, 7}));
  CHECK(kDefaultOrientationWeight == Approx(0.03 / (kPi / 6)));
}
