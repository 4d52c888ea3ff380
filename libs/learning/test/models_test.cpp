#include "pushgrasp/learning/models.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <stdexcept>

using namespace pushgrasp;
using learning::GraspModel;
using learning::PushModel;

namespace {
core::ObjectDims ssl() { return {0.03, 0.03, 0.10}; }
}  // namespace

TEST_CASE("push model posterior is (n + alpha) / (L + 648 alpha) and rows sum to 1", "[learning]") {
  PushModel m(ssl(), 0.03, 0.5);
  REQUIRE(m.parts() == 14);
  REQUIRE(m.objectClass() == core::ObjectClass::SSL);
  m.add(36, 0, 1, 36, 3.0);
  m.add(36, 0, 4, 36, 1.0);
  CHECK(m.trials(36, 0) == Approx(4.0));
  CHECK(m.probability(36, 0, 1, 36) == Approx((3.0 + 0.5) / (4.0 + 0.5 * 648)));
  CHECK(m.probability(36, 0, 2, 36) == Approx(0.5 / (4.0 + 0.5 * 648)));
  double sum = 0;
  for (int cell = 0; cell < 9; ++cell)
    for (int o = 0; o < 72; ++o) sum += m.probability(36, 0, cell, o);
  CHECK(sum == Approx(1.0));
  CHECK(m.count(3, 0, learning::outcomeIndex(1, 36)) == Approx(3.0));
  // other rows untouched
  CHECK(m.trials(0, 0) == 0);
  CHECK(m.trials(36, 1) == 0);
}

TEST_CASE("rotated rows derive from the canonical row by the query's yaw", "[learning]") {
  PushModel m(ssl(), 0.03, 0.0);
  // canonical row 36 (Z down), part 0: lands in local cell 1, orientation 37 (turned 30 deg)
  m.add(36, 0, 1, 37, 4.0);
  m.add(36, 0, 4, 36, 1.0);
  for (int k = 0; k < 12; ++k) {
    const int ori = 36 + k;
    CHECK(m.trials(ori, 0) == Approx(5.0));
    // local cell and canonical-frame outcome: the same numbers at every yaw
    CHECK(m.probability(ori, 0, 1, 37) == Approx(0.8));
    // in W the outcome orientation is turned by the query's yaw
    CHECK(m.probabilityWorld(ori, 0, 1, core::rotateYaw(37, k)) == Approx(0.8));
    CHECK(m.probabilityWorld(ori, 0, 4, core::rotateYaw(36, k)) == Approx(0.2));
    CHECK(m.probabilityWorld(ori, 0, 1, 37) == Approx(k == 0 ? 0.8 : 0.0));
    const auto best = m.mostLikely(ori, 0);
    CHECK(best.cell == 1);
    CHECK(best.ori == 37);
    CHECK(best.world_ori == core::rotateYaw(37, k));
    CHECK(best.probability == Approx(0.8));
  }
  // an observation at yaw 90 deg lands in the same canonical row
  m.add(39, 0, 1, 37, 5.0);
  CHECK(m.trials(36, 0) == Approx(10.0));
  CHECK(m.probability(36, 0, 1, 37) == Approx(0.9));
  CHECK(learning::outcomeFromWorld(39, learning::outcomeToWorld(39, 37)) == 37);
}

TEST_CASE("alias sampling follows the row's probabilities and is reproducible", "[learning]") {
  PushModel m(ssl(), 0.03, 0.0);
  m.add(0, 0, 5, 0, 6.0);
  m.add(0, 0, 2, 1, 3.0);
  m.add(0, 0, 8, 13, 1.0);
  std::mt19937_64 rng(42);
  std::map<std::pair<int, int>, int> hits;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const auto o = m.sample(3, 0, rng);  // yaw 90 deg: same canonical row
    REQUIRE(o.probability > 0);
    CHECK(o.world_ori == core::rotateYaw(o.ori, 3));
    CHECK(o.probability == Approx(m.probability(3, 0, o.cell, o.ori)));
    ++hits[{o.cell, o.ori}];
  }
  REQUIRE(hits.size() == 3);
  CHECK(hits[{5, 0}] / double(n) == Approx(0.6).margin(0.006));
  CHECK(hits[{2, 1}] / double(n) == Approx(0.3).margin(0.006));
  CHECK(hits[{8, 13}] / double(n) == Approx(0.1).margin(0.006));

  std::mt19937_64 a(7), b(7);
  for (int i = 0; i < 100; ++i) {
    const auto x = m.sample(0, 0, a), y = m.sample(0, 0, b);
    CHECK(x.cell == y.cell);
    CHECK(x.ori == y.ori);
  }
}

TEST_CASE("sampling with a prior covers all 648 outcomes in proportion", "[learning]") {
  PushModel m(ssl(), 0.03, 1.0);
  m.add(12, 3, 4, 12, 648.0);  // half the mass on one outcome
  m.prepare();
  std::mt19937_64 rng(1);
  int centre = 0, other = 0;
  for (int i = 0; i < 100000; ++i) {
    const auto o = m.sample(12, 3, rng);
    (o.cell == 4 && o.ori == 12 ? centre : other)++;
  }
  // P(centre) = (648 + 1) / (648 + 648)
  CHECK(centre / 100000.0 == Approx(649.0 / 1296.0).margin(0.01));
  CHECK(other > 0);
}

TEST_CASE("an unobserved row is never sampled", "[learning]") {
  PushModel m(ssl(), 0.03, 1.0);
  m.add(0, 0, 5, 0);
  std::mt19937_64 rng(3);
  const auto o = m.sample(0, 1, rng);  // part 1 never observed
  CHECK(o.probability == 0);
  CHECK(m.mostLikely(24, 0).probability == 0);
  CHECK(m.entropy(24, 0) == Approx(std::log(648.0)));
  CHECK(m.sample(0, 0, rng).probability > 0);
}

TEST_CASE("entropy of the posterior mean", "[learning]") {
  PushModel m(ssl(), 0.03, 0.0);
  m.add(0, 2, 5, 0, 2.0);
  CHECK(m.entropy(0, 2) == Approx(0.0).margin(1e-12));
  m.add(0, 2, 3, 0, 2.0);
  CHECK(m.entropy(0, 2) == Approx(std::log(2.0)));
  m.add(0, 2, 1, 0, 4.0);
  CHECK(m.entropy(7, 2) == Approx(-(0.25 * std::log(0.25) * 2 + 0.5 * std::log(0.5))));
}

TEST_CASE("merge adds counts and refuses another object", "[learning]") {
  PushModel a(ssl(), 0.03, 0.1), b(ssl(), 0.03, 0.1);
  a.add(0, 0, 5, 0, 2.0);
  b.add(0, 0, 5, 0, 1.0);
  b.add(0, 0, 3, 1, 1.0);
  std::mt19937_64 rng(0);
  a.sample(0, 0, rng);  // builds the alias table, which merge must invalidate
  a.merge(b);
  CHECK(a.trials(0, 0) == Approx(4.0));
  CHECK(a.count(0, 0, learning::outcomeIndex(5, 0)) == Approx(3.0));
  CHECK(a.count(0, 0, learning::outcomeIndex(3, 1)) == Approx(1.0));
  int seen31 = 0;
  for (int i = 0; i < 2000; ++i) {
    const auto o = a.sample(0, 0, rng);
    if (o.cell == 3 && o.ori == 1) ++seen31;
  }
  CHECK(seen31 > 0);
  PushModel other({0.03, 0.03, 0.03}, 0.03, 0.1);
  CHECK_THROWS_AS(a.merge(other), std::invalid_argument);
}

TEST_CASE("pushable parts: not on the table facet nor the top facet", "[learning]") {
  PushModel m(ssl(), 0.03, 0.0);
  auto countPushable = [&](int ori) {
    int n = 0;
    for (int p = 0; p < m.parts(); ++p) n += m.pushable(ori, p);
    return n;
  };
  // SSL parts: X+ 3, Y+ 3, Z+ 1, X- 3, Y- 3, Z- 1
  CHECK(countPushable(0) == 12);   // Z up: side facets X and Y
  CHECK(countPushable(5) == 12);   // yaw does not change which facets touch the table
  CHECK(countPushable(12) == 8);   // Y up: X and Z facets
  CHECK(countPushable(24) == 8);   // X up: Y and Z facets
  CHECK(countPushable(36) == 12);
  for (int p = 0; p < m.parts(); ++p) {
    const auto f = m.facet(p);
    const bool z = f == core::Axis::ZPos || f == core::Axis::ZNeg;
    CHECK(m.pushable(0, p) == !z);
    CHECK(m.pushable(60, p) == (f != core::Axis::XPos && f != core::Axis::XNeg));
  }
}

TEST_CASE("push model rejects bad input", "[learning]") {
  CHECK_THROWS_AS(PushModel({0.1, 0.03, 0.03}, 0.03, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(PushModel(ssl(), 0.03, -1.0), std::invalid_argument);
  PushModel m(ssl(), 0.03, 0.0);
  CHECK_THROWS_AS(m.add(72, 0, 4, 0), std::invalid_argument);
  CHECK_THROWS_AS(m.add(0, 14, 4, 0), std::invalid_argument);
  CHECK_THROWS_AS(m.add(0, 0, 9, 0), std::invalid_argument);
  CHECK_THROWS_AS(m.add(0, 0, 4, -1), std::invalid_argument);
  CHECK_THROWS_AS(m.add(0, 0, 4, 0, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(m.probability(0, 0, 4, 72), std::invalid_argument);
  CHECK_THROWS_AS(m.count(6, 0, 0), std::invalid_argument);
}

TEST_CASE("grasp model: Beta posterior per canonical row, part and roll", "[learning]") {
  GraspModel g(ssl(), 0.03, 1.0, 1.0);
  REQUIRE(g.parts() == 14);
  CHECK(g.probability(0, 0, 0) == Approx(0.5));
  g.add(0, 0, 0, true, 3.0);
  g.add(5, 0, 0, false, 1.0);  // yaw 150 deg: same canonical row
  CHECK(g.trials(11, 0, 0) == Approx(4.0));
  CHECK(g.successes(0, 0, 0) == Approx(3.0));
  CHECK(g.probability(7, 0, 0) == Approx(4.0 / 6.0));
  CHECK(g.probability(0, 0, 1) == Approx(0.5));
  CHECK(g.probability(12, 0, 0) == Approx(0.5));
  GraspModel h(ssl(), 0.03, 1.0, 1.0);
  h.add(0, 0, 0, false, 2.0);
  g.merge(h);
  CHECK(g.probability(0, 0, 0) == Approx(4.0 / 8.0));
  CHECK_THROWS_AS(g.add(0, 0, 4, true), std::invalid_argument);
  CHECK_THROWS_AS(g.add(0, 14, 0, true), std::invalid_argument);
  CHECK_THROWS_AS(GraspModel(ssl(), 0.03, 0.0, 1.0), std::invalid_argument);
  GraspModel other({0.03, 0.03, 0.03}, 0.03, 1.0, 1.0);
  CHECK_THROWS_AS(g.merge(other), std::invalid_argument);
}
