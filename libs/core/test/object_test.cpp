// Table I classes, object parts (section II-B2), resting height and footprint.

#include "pushgrasp/core/object.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <stdexcept>

using namespace pushgrasp::core;
using namespace pushgrasp::core::test;

namespace {

// table I transcribed: class, example dims (m) inside the class's ranges, #parts
struct Table1Row {
  const char* name;
  double x, y, z;
  int parts;
};
const Table1Row kTable1[10] = {
    {"SSS", 0.02, 0.025, 0.03, 6},   {"SSM", 0.02, 0.03, 0.05, 10},
    {"SSL", 0.03, 0.03, 0.10, 14},   {"SMM", 0.02, 0.04, 0.06, 16},
    {"SML", 0.01, 0.05, 0.12, 22},   {"MMM", 0.04, 0.05, 0.06, 24},
    {"SLL", 0.025, 0.07, 0.09, 30},  {"MML", 0.04, 0.045, 0.15, 32},
    {"MLL", 0.06, 0.08, 0.10, 42},   {"LLL", 0.07, 0.08, 0.20, 54},
};

// the facets' "right" seen from outside, transcribed: right = (-normal) x up with up = +Z for
// side facets and +X for Z+/Z-
const Eigen::Vector3d kRight[6] = {
    {0, 1, 0},   // X+: looking along -X with Z up, right is +Y
    {-1, 0, 0},  // Y+: looking along -Y, right is -X
    {0, -1, 0},  // Z+: looking down with X up, right is -Y
    {0, -1, 0},  // X-: looking along +X, right is -Y
    {1, 0, 0},   // Y-: looking along +Y, right is +X
    {0, 1, 0},   // Z-: looking up with X up, right is +Y
};

}  // namespace

TEST_CASE("class names round trip and unknown names are rejected", "[object]") {
  for (int i = 0; i < kNumObjectClasses; ++i) {
    const ObjectClass c = static_cast<ObjectClass>(i);
    CHECK(className(c) == kTable1[i].name);
    CHECK(classFromName(className(c)) == c);
  }
  CHECK_THROWS_WITH(classFromName("XYZ"), Catch::Contains("'XYZ'"));
  CHECK_THROWS_AS(classFromName("ssl"), std::invalid_argument);
  CHECK_THROWS_AS(classFromName(""), std::invalid_argument);
}

TEST_CASE("canonical dims sort the sides and reject bad ones", "[object]") {
  const ObjectDims d = canonicalDims(0.10, 0.03, 0.05);
  CHECK(d.x == 0.03);
  CHECK(d.y == 0.05);
  CHECK(d.z == 0.10);
  CHECK_THROWS_AS(canonicalDims(0.1, 0.0, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(canonicalDims(0.1, -0.02, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(canonicalDims(0.1, std::nan(""), 0.05), std::invalid_argument);
  CHECK_THROWS_AS(canonicalDims(0.1, INFINITY, 0.05), std::invalid_argument);
}

TEST_CASE("table I: class and part count of all ten classes", "[object][table1]") {
  for (int i = 0; i < kNumObjectClasses; ++i) {
    const Table1Row& row = kTable1[i];
    INFO(row.name);
    const ObjectDims d = canonicalDims(row.z, row.x, row.y);  // any order in
    CHECK(className(classify(d)) == row.name);
    CHECK(static_cast<int>(objectParts(d).size()) == row.parts);
  }
}

TEST_CASE("table I: boundary dimensions 3.0, 3.01, 6.0 and 6.01 cm", "[object][table1]") {
  CHECK(splitCount(0.03) == 1);
  CHECK(splitCount(0.0301) == 2);
  CHECK(splitCount(0.06) == 2);
  CHECK(splitCount(0.0601) == 3);
  CHECK(splitCount(6 * 0.01) == 2);  // 0.060000000000000005 in floating point
  CHECK(splitCount(3.0 / 100) == 1);
  CHECK(className(classify({0.03, 0.03, 0.03})) == "SSS");
  CHECK(className(classify({0.03, 0.03, 0.0301})) == "SSM");
  CHECK(className(classify({0.03, 0.03, 0.06})) == "SSM");
  CHECK(className(classify({0.03, 0.03, 0.0601})) == "SSL");
  CHECK(className(classify({0.0301, 0.0301, 0.0301})) == "MMM");
  CHECK(className(classify({0.06, 0.06, 0.06})) == "MMM");
  CHECK(className(classify({0.0601, 0.0601, 0.0601})) == "LLL");
  CHECK(className(classify({0.03, 0.06, 0.0601})) == "SML");
  CHECK(className(classify({0.03, 0.0601, 0.0601})) == "SLL");
  CHECK(className(classify({0.06, 0.0601, 0.0601})) == "MLL");
  CHECK(className(classify({0.06, 0.06, 0.0601})) == "MML");
  CHECK(className(classify({0.03, 0.0301, 0.06})) == "SMM");
  // the paper's SSL: 3 x 3 x 10 cm
  CHECK(className(classify(canonicalDims(0.03, 0.10, 0.03))) == "SSL");
  // D is a parameter
  CHECK(className(classify({0.03, 0.03, 0.03}, 0.01)) == "LLL");
}

TEST_CASE("parts: facet order, reading order, on their facets and tiling them", "[object][parts]") {
  for (const Table1Row& row : kTable1) {
    INFO(row.name);
    const ObjectDims d{row.x, row.y, row.z};
    const std::vector<Part> parts = objectParts(d);
    const Eigen::Vector3d half = d.vec() / 2;
    std::map<int, double> area;
    int last_facet = -1;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const Part& p = parts[k];
      INFO("part " << k << " facet " << axisName(p.facet));
      CHECK(p.index == static_cast<int>(k));
      // facets in the order X+, Y+, Z+, X-, Y-, Z-
      CHECK(static_cast<int>(p.facet) >= last_facet);
      last_facet = static_cast<int>(p.facet);
      const int f = static_cast<int>(p.facet);
      const Eigen::Vector3d n = axisVector(p.facet);
      const Eigen::Vector3d up = (f == 2 || f == 5) ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
      CHECK(maxAbsDiff(p.normal, n) == 0.0);
      CHECK(maxAbsDiff(p.up, up) == 0.0);
      CHECK(maxAbsDiff(p.right, kRight[f]) == 0.0);
      // the centre lies on the facet plane and inside the facet
      CHECK(p.center.dot(n) == Approx(half.dot(n.cwiseAbs())));
      CHECK(std::abs(p.center.dot(up)) + p.height / 2 <= half.dot(up) + 1e-12);
      CHECK(std::abs(p.center.dot(kRight[f])) + p.width / 2 <= half.dot(kRight[f].cwiseAbs()) + 1e-12);
      area[f] += p.width * p.height;
    }
    // reading order: rows top to bottom, columns left to right; no two parts overlap
    for (std::size_t a = 0; a < parts.size(); ++a) {
      for (std::size_t b = a + 1; b < parts.size(); ++b) {
        const Part& p = parts[a];
        const Part& q = parts[b];
        if (p.facet != q.facet) continue;
        const double du = p.center.dot(p.up) - q.center.dot(p.up);
        const double dr = q.center.dot(p.right) - p.center.dot(p.right);
        if (p.row == q.row) {
          CHECK(q.col > p.col);
          CHECK(dr > 0);
          CHECK(du == Approx(0).margin(1e-12));
        } else {
          CHECK(q.row > p.row);
          CHECK(du > 0);
        }
        const double overlap_u = std::max(0.0, (p.height + q.height) / 2 - std::abs(du));
        const double overlap_r = std::max(0.0, (p.width + q.width) / 2 - std::abs(dr));
        CHECK(overlap_u * overlap_r < 1e-15);
      }
    }
    // the parts' areas sum to each facet's area
    CHECK(area[0] == Approx(d.y * d.z));
    CHECK(area[1] == Approx(d.x * d.z));
    CHECK(area[2] == Approx(d.x * d.y));
    CHECK(area[3] == Approx(d.y * d.z));
    CHECK(area[4] == Approx(d.x * d.z));
    CHECK(area[5] == Approx(d.x * d.y));
  }
}

TEST_CASE("parts of the paper's SSL: 14 parts, 3 per side facet", "[object][parts]") {
  const ObjectDims d{0.03, 0.03, 0.10};
  const std::vector<Part> parts = objectParts(d);
  REQUIRE(parts.size() == 14);
  // X+ facet: 3 rows of 1, top first
  CHECK(parts[0].facet == Axis::XPos);
  CHECK(parts[0].row == 0);
  CHECK(parts[0].center.isApprox(Eigen::Vector3d(0.015, 0, 0.10 / 3)));
  CHECK(parts[1].center.isApprox(Eigen::Vector3d(0.015, 0, 0), 1e-12) );
  CHECK(parts[2].center.isApprox(Eigen::Vector3d(0.015, 0, -0.10 / 3)));
  CHECK(parts[6].facet == Axis::ZPos);
  CHECK(parts[6].center.isApprox(Eigen::Vector3d(0, 0, 0.05)));
  CHECK(parts[13].facet == Axis::ZNeg);
  CHECK(parts[13].center.isApprox(Eigen::Vector3d(0, 0, -0.05)));
  // an MMM top facet 2 x 2: up = +X, right = -Y; part 0 is top-left = (+x, +y)
  const std::vector<Part> m = objectParts({0.04, 0.05, 0.06});
  const Part& top0 = m[8];  // X+ 2x2 = 4, Y+ 2x2 = 4, then Z+
  CHECK(top0.facet == Axis::ZPos);
  CHECK(top0.center.isApprox(Eigen::Vector3d(0.01, 0.0125, 0.03)));
  CHECK(m[9].center.isApprox(Eigen::Vector3d(0.01, -0.0125, 0.03)));
  CHECK(m[10].center.isApprox(Eigen::Vector3d(-0.01, 0.0125, 0.03)));
}

TEST_CASE("resting height follows the up axis", "[object]") {
  const ObjectDims d{0.02, 0.04, 0.10};
  for (int i = 0; i < kNumOrientations; ++i) {
    const double expected = std::abs((orientationRotation(i) * d.vec()).z()) / 2;
    CHECK(restingHeight(d, i) == Approx(expected));
  }
  CHECK(restingHeight(d, 0) == Approx(0.05));
  CHECK(restingHeight(d, 12) == Approx(0.02));
  CHECK(restingHeight(d, 24) == Approx(0.01));
}

TEST_CASE("footprint is the box's projection, turned by the yaw", "[object]") {
  const ObjectDims d{0.02, 0.04, 0.10};
  for (int i = 0; i < kNumOrientations; ++i) {
    INFO("orientation " << i);
    const auto fp = footprint(d, i, 0.1, 0.2);
    REQUIRE(fp.size() == 4);
    // the eight box corners projected: the footprint corners are exactly the projections
    const Eigen::Matrix3d& R = orientationRotation(i);
    for (const Eigen::Vector2d& c : fp) {
      double best = 1e9;
      for (int sx : {-1, 1}) {
        for (int sy : {-1, 1}) {
          for (int sz : {-1, 1}) {
            const Eigen::Vector3d corner = R * Eigen::Vector3d(sx * d.x, sy * d.y, sz * d.z) / 2;
            best = std::min(best, (corner.head<2>() + Eigen::Vector2d(0.1, 0.2) - c).norm());
          }
        }
      }
      CHECK(best < 1e-12);
    }
    // a rectangle (counter-clockwise) whose area is the product of the two flat sides and whose
    // first edge is turned by the yaw
    const Eigen::Vector2d e1 = fp[1] - fp[0], e2 = fp[2] - fp[1];
    CHECK(e1.dot(e2) == Approx(0).margin(1e-12));
    CHECK(e1.x() * e2.y() - e1.y() * e2.x() > 0);
    const double flat = d.x * d.y * d.z / (2 * restingHeight(d, i));
    CHECK(e1.norm() * e2.norm() == Approx(flat));
    const double edge_yaw = std::atan2(e1.y(), e1.x());
    const double rel = std::remainder(edge_yaw - yawOf(i), kPi / 2);
    CHECK(rel == Approx(0).margin(1e-9));
  }
}
