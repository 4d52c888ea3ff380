// Learning from experience: an executed outcome adds its weight to its row; outcomes that
// cannot belong to the model are refused (and counted) with the model unchanged.
#include "pushgrasp/learning/compare.hpp"
#include "pushgrasp/learning/experience.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace pushgrasp;
using learning::Experience;
using learning::ExperienceStatus;

namespace {
core::ObjectDims ssl() { return {0.03, 0.03, 0.10}; }

Experience pushAt(int ori, int part, int cell, int outcome_ori) {
  Experience e;
  e.kind = Experience::Kind::Push;
  e.dims = {0.10, 0.03, 0.03};  // any order on the wire
  e.ori = ori;
  e.part = part;
  e.cell = cell;
  e.outcome_ori = outcome_ori;
  return e;
}

int pushablePart(const learning::PushModel& m, int ori, bool pushable) {
  for (int p = 0; p < m.parts(); ++p)
    if (m.pushable(ori, p) == pushable) return p;
  FAIL("no such part");
  return -1;
}
}  // namespace

TEST_CASE("an executed push adds push_weight trials to its row, a grasp grasp_weight", "[learning]") {
  learning::PushModel push(ssl(), 0.03, 0.01);
  learning::GraspModel grasp(ssl(), 0.03, 1, 1);
  const int part = pushablePart(push, 12, true);
  const learning::ExperienceSettings weights{8.0, 3.0};
  // a row turned by the yaw (orientation 15 is canonical 12 at 90 deg) is the same canonical row
  REQUIRE(learning::applyExperience(push, &grasp, pushAt(15, part, 1, 12), weights).learned());
  CHECK(push.trials(12, part) == Approx(8.0));
  CHECK(push.count(1, part, learning::outcomeIndex(1, 12)) == Approx(8.0));
  Experience g = pushAt(12, part, 4, 0);
  g.kind = Experience::Kind::Grasp;
  g.roll = 2;
  g.success = true;
  REQUIRE(learning::applyExperience(push, &grasp, g, weights).learned());
  CHECK(grasp.trials(12, part, 2) == Approx(3.0));
  CHECK(grasp.successes(1, part, 2) == Approx(3.0));
  CHECK(grasp.probability(12, part, 2) == Approx((3.0 + 1) / (3.0 + 2)));
  // the default weight is one trial, as the models' add()
  learning::PushModel one(ssl(), 0.03, 0.01);
  REQUIRE(learning::applyExperience(one, nullptr, pushAt(12, part, 1, 12), {}).learned());
  CHECK(one.trials(12, part) == Approx(1.0));
}

TEST_CASE("outcomes for another object, row or index are refused and counted, the models unchanged", "[learning]") {
  learning::PushModel push(ssl(), 0.03, 0.01);
  learning::GraspModel grasp(ssl(), 0.03, 1, 1);
  const int part = pushablePart(push, 12, true);
  const learning::ExperienceSettings w{10, 10};
  learning::ExperienceCounts counts;
  const auto expect = [&](const Experience& e, learning::GraspModel* g, ExperienceStatus s) {
    const auto r = learning::applyExperience(push, g, e, w);
    counts.add(r);
    INFO(r.reason);
    CHECK(r.status == s);
    CHECK(!r.reason.empty());
  };
  Experience other = pushAt(12, part, 1, 12);
  other.dims = {0.05, 0.05, 0.05};
  expect(other, &grasp, ExperienceStatus::OtherObject);
  Experience nan = pushAt(12, part, 1, 12);
  nan.dims.x = std::nan("");
  expect(nan, &grasp, ExperienceStatus::OtherObject);
  expect(pushAt(72, part, 1, 12), &grasp, ExperienceStatus::BadIndex);
  expect(pushAt(12, push.parts(), 1, 12), &grasp, ExperienceStatus::BadIndex);
  expect(pushAt(12, part, 9, 12), &grasp, ExperienceStatus::BadIndex);
  expect(pushAt(12, part, 1, -1), &grasp, ExperienceStatus::BadIndex);
  expect(pushAt(12, pushablePart(push, 12, false), 1, 12), &grasp, ExperienceStatus::NotPushable);
  Experience g = pushAt(12, part, 4, 0);
  g.kind = Experience::Kind::Grasp;
  g.roll = 4;
  expect(g, &grasp, ExperienceStatus::BadIndex);
  g.roll = 0;
  expect(g, nullptr, ExperienceStatus::NoGraspModel);
  CHECK(counts.refused == 9);
  CHECK(counts.learned == 0);
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < push.parts(); ++p) {
      CHECK(push.trials(12 * c, p) == 0);
      for (int r = 0; r < 4; ++r) CHECK(grasp.trials(12 * c, p, r) == 0);
    }
}

TEST_CASE("a prior of another object is refused by name, rows' total variation", "[learning]") {
  learning::PushModel push(ssl(), 0.03, 0.01);
  CHECK_NOTHROW(learning::checkModelObject(push, {0.10, 0.03, 0.03}, "--prior"));
  try {
    learning::checkModelObject(learning::PushModel({0.05, 0.05, 0.05}, 0.03, 0.01), ssl(), "--prior x.pgmodel");
    FAIL("a model of another class was taken");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("--prior x.pgmodel: a model of MMM") == 0);
  }
  learning::PushModel a(ssl(), 0.03, 0), b(ssl(), 0.03, 0);
  const int part = pushablePart(a, 0, true);
  a.add(0, part, 1, 0, 3);
  a.add(0, part, 4, 0, 1);
  b.add(0, part, 1, 0, 1);
  b.add(0, part, 2, 0, 1);
  // a: 0.75 / 0.25 on cells 1, 4; b: 0.5 / 0.5 on cells 1, 2 -> 0.5 * (0.25 + 0.25 + 0.5)
  CHECK(learning::rowTotalVariation(a, b, 0, part) == Approx(0.5));
  CHECK(learning::rowTotalVariation(a, a, 0, part) == Approx(0.0));
  CHECK(learning::rowTotalVariation(a, b, 1, part) == Approx(1.0));  // unobserved
}
