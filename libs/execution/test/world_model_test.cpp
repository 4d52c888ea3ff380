// libs/execution: the push model learned with the executor's own pushes (world_model.hpp).
#include "pushgrasp/execution/point_world.hpp"
#include "pushgrasp/execution/world_model.hpp"
#include "pushgrasp/execution/worlds.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

using namespace pushgrasp;

namespace {

struct Setup {
  core::Config cfg = core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  execution::ExecSettings settings;
  core::ObjectSpec object = cfg.object(core::ObjectClass::SSL);
};

/// One push of `part`, then the plan ends.
class OnePush : public execution::PlanSource {
 public:
  explicit OnePush(int part) : part_(part) {}
  std::optional<planning::Plan> plan(const pushgrasp::plan_request_t& request, std::string&) override {
    planning::Plan p;
    p.request_id = request.request_id;
    p.status = planning::PlanStatus::Approximate;
    planning::PlanAction a;
    a.kind = planning::ActionKind::Push;
    a.part = part_;
    a.expected = messaging::fromMsg(request.goal);
    p.actions.push_back(a);
    return p;
  }

 private:
  int part_;
};

class ArmLikeWorld : public execution::PointWorld {
 public:
  using PointWorld::PointWorld;
  bool needsArmMotions() const override { return true; }
};

/// A world without arm motions that is not the point world (it cannot place a turned start).
class OtherWorld : public execution::World {
 public:
  std::string name() const override { return "other"; }
  std::string engine() const override { return ""; }
  execution::WorldStatus reset(const execution::TaskSpec&, std::string&) override { return execution::WorldStatus::Done; }
  execution::WorldStatus observe(execution::Observation&, std::string&) override { return execution::WorldStatus::Done; }
  Eigen::Isometry3d truePose() const override { return Eigen::Isometry3d::Identity(); }
  execution::ActionReport push(const execution::Observation&, const execution::PushCommand&) override { return {}; }
  execution::ActionReport graspAndPlace(const execution::Observation&, const execution::GraspCommand&) override {
    return {};
  }
};

/// The task of the world-model learner's trial `k` of orientation row `row`: the box at the
/// table's centre, the seed the learner gives that trial, one push, no replanning.
execution::TaskSpec rowTask(const Setup& s, int row, int k) {
  execution::TaskSpec t;
  t.task_id = 1;
  t.seed = 5 + 7919u * static_cast<std::uint64_t>(k);
  t.object = s.object;
  t.start = {0.5 * s.cfg.table.size_x_m, 0.5 * s.cfg.table.size_y_m, row};
  t.goal = {0.02, 0.02, row};
  t.replanning = false;
  t.engine = physics::Engine::Bullet;
  return t;
}

double yawOf(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d x = X.linear().col(0);
  return std::atan2(x.y(), x.x());
}

}  // namespace

TEST_CASE("a model learned with the executor's pushes holds what the executor reports, the same for a seed",
          "[execution]") {
  Setup s;
  execution::PointWorld world(s.cfg.table, s.learner, s.settings.noise);
  execution::WorldModelStats st;
  const learning::PushModel m = execution::learnPushModelInWorld(world, s.object, s.cfg.table, s.settings,
                                                                 physics::Engine::Bullet, 1, 0.0, 0.01, 5, {}, &st);
  CHECK(st.pushes == execution::worldModelPushCount(s.object, s.cfg.table, 1));
  CHECK(st.fell_off == 0);  // pushed from the table's centre
  CHECK(st.counted == st.pushes);
  // every pushable row holds its one push: the outcome the executor reports for the same push
  // (row k is trial k: the same start, the task seed 5 + 7919 k)
  execution::PointWorld exec_world(s.cfg.table, s.learner, s.settings.noise);
  int k = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < m.parts(); ++p) {
      if (!m.pushable(12 * c, p)) continue;
      CHECK(m.trials(12 * c, p) == 1.0);
      const execution::TaskSpec t = rowTask(s, 12 * c, k++);
      OnePush plans(p);
      std::vector<pushgrasp::action_outcome_t> outs;
      execution::ExecEvents ev;
      ev.outcome = [&](const pushgrasp::action_outcome_t& o) { outs.push_back(o); };
      execution::runTask(t, s.settings, exec_world, plans, ev);
      REQUIRE(outs.size() == 1);
      // added as learning::applyExperience adds an executed outcome
      CHECK(m.probability(outs[0].ori, p, outs[0].cell, outs[0].outcome_ori) == Approx((1 + 0.01) / (1 + 648 * 0.01)));
    }
  CHECK(k == st.pushes);

  execution::PointWorld again(s.cfg.table, s.learner, s.settings.noise);
  const learning::PushModel m2 = execution::learnPushModelInWorld(again, s.object, s.cfg.table, s.settings,
                                                                  physics::Engine::Bullet, 1, 0.0, 0.01, 5);
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < m.parts(); ++p)
      for (int o = 0; o < learning::kOutcomes; ++o) REQUIRE(m.count(c, p, o) == m2.count(c, p, o));
}

TEST_CASE("the point world starts turned within its yaw bin, and the world model starts its pushes over the bin", "[execution]") {
  Setup s;
  execution::PointWorld world(s.cfg.table, s.learner, s.settings.noise);
  execution::TaskSpec t;
  t.seed = 3;
  t.object = s.object;
  t.start = {0.15, 0.15, 0};  // on its end, yaw 0
  t.engine = physics::Engine::Bullet;
  std::string why;
  REQUIRE(world.resetTurned(t, 0.2, why) == execution::WorldStatus::Done);
  CHECK(yawOf(world.truePose()) == Approx(0.2).margin(1e-3));
  REQUIRE(world.reset(t, why) == execution::WorldStatus::Done);
  CHECK(yawOf(world.truePose()) == Approx(0.0).margin(1e-3));

  // a spread of 15 deg: the one push per row starts off its row's yaw, each by another amount
  // within +-15 deg; the same for a seed; the counts differ from the unturned model's
  execution::PointWorld w1(s.cfg.table, s.learner, s.settings.noise), w2(s.cfg.table, s.learner, s.settings.noise);
  const double spread = M_PI / 12;
  const learning::PushModel a =
      execution::learnPushModelInWorld(w1, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 3, spread, 0.01, 5);
  const learning::PushModel b =
      execution::learnPushModelInWorld(w2, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 3, spread, 0.01, 5);
  const learning::PushModel flat =
      execution::learnPushModelInWorld(w1, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 3, 0.0, 0.01, 5);
  int differ = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < a.parts(); ++p)
      for (int o = 0; o < learning::kOutcomes; ++o) {
        REQUIRE(a.count(c, p, o) == b.count(c, p, o));
        differ += a.count(c, p, o) != flat.count(c, p, o) ? 1 : 0;
      }
  CHECK(differ > 0);
}

TEST_CASE("a grasp model learned with the executor's grasps: every row grasped, the same for a seed", "[execution]") {
  Setup s;
  execution::PointWorld w1(s.cfg.table, s.learner, s.settings.noise), w2(s.cfg.table, s.learner, s.settings.noise);
  long calls = 0;
  const learning::GraspModel a = execution::learnGraspModelInWorld(w1, s.object, s.cfg.table, physics::Engine::Bullet, 1,
                                                                   1, 1, 5, [&] { ++calls; });
  const learning::GraspModel b =
      execution::learnGraspModelInWorld(w2, s.object, s.cfg.table, physics::Engine::Bullet, 1, 1, 1, 5);
  CHECK(calls == execution::worldModelGraspCount(s.object, s.cfg.table, 1));
  double successes = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < a.parts(); ++p)
      for (int roll = 0; roll < 4; ++roll) {
        CHECK(a.trials(12 * c, p, roll) == 1.0);
        REQUIRE(a.successes(c, p, roll) == b.successes(c, p, roll));
        successes += a.successes(c, p, roll);
      }
  // the point world lifts the lying box by its side facets and not by the facet on the table
  CHECK(successes > 0);
  CHECK(successes < calls);
  ArmLikeWorld arm(s.cfg.table, s.learner, s.settings.noise);
  CHECK_THROWS_AS(execution::learnGraspModelInWorld(arm, s.object, s.cfg.table, physics::Engine::Bullet, 1, 1, 1, 1),
                  std::invalid_argument);
  OtherWorld other;
  CHECK_THROWS_AS(execution::learnGraspModelInWorld(other, s.object, s.cfg.table, physics::Engine::Bullet, 1, 1, 1, 1),
                  std::invalid_argument);
  CHECK_THROWS_AS(execution::learnGraspModelInWorld(w1, s.object, s.cfg.table, physics::Engine::Bullet, 0, 1, 1, 1),
                  std::invalid_argument);
}

TEST_CASE("a model in a world that needs arm motions, or with no trials, is refused", "[execution]") {
  Setup s;
  ArmLikeWorld arm(s.cfg.table, s.learner, s.settings.noise);
  CHECK_THROWS_AS(execution::learnPushModelInWorld(arm, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 1,
                                                   0.0, 0.01, 1),
                  std::invalid_argument);
  execution::PointWorld point(s.cfg.table, s.learner, s.settings.noise);
  CHECK_THROWS_AS(execution::learnPushModelInWorld(point, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 0,
                                                   0.0, 0.01, 1),
                  std::invalid_argument);
  // a start yaw spread beyond half a yaw step (or negative, or NaN), and a world that cannot place a turned start
  for (const double spread : {0.3, -0.1, std::nan("")})
    CHECK_THROWS_AS(execution::learnPushModelInWorld(point, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 1,
                                                     spread, 0.01, 1),
                    std::invalid_argument);
  OtherWorld other;
  CHECK_THROWS_AS(execution::learnPushModelInWorld(other, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 1,
                                                   0.0, 0.01, 1),
                  std::invalid_argument);
}

TEST_CASE("a push model learned in the arm world: the arm's own pushes, as the executor makes and reports them", "[execution][arm]") {
  Setup s;
  const execution::ExecSettings settings = execution::execSettingsOf(s.cfg);
  execution::WorldSetup ws = execution::makeWorld(execution::WorldKind::Arm, s.cfg, s.learner, settings);
  execution::WorldModelStats st;
  long calls = 0;
  const learning::PushModel m =
      execution::learnPushModelInWorld(*ws.world, s.object, s.cfg.table, settings, physics::Engine::Bullet, 1, 0.0, 0.01,
                                       5, [&] { ++calls; }, &st, ws.motions.get());
  CHECK(st.pushes == execution::worldModelPushCount(s.object, s.cfg.table, 1));
  CHECK(calls == st.pushes);
  CHECK(st.counted + st.fell_off + st.refused + st.world_refused == st.pushes);
  CHECK(st.counted >= st.pushes / 2);  // from the table's centre the arm reaches most rows
  CHECK(st.sim_time_s > 0);
  CHECK(m.provenance.engine == "bullet+arm");
  double total = 0;
  int first_row = -1, first_part = -1, k = 0, first_k = -1;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < m.parts(); ++p) {
      if (!m.pushable(12 * c, p)) continue;
      CHECK(m.trials(12 * c, p) <= 1.0);
      total += m.trials(12 * c, p);
      if (first_row < 0 && m.trials(12 * c, p) == 1.0) first_row = c, first_part = p, first_k = k;
      ++k;
    }
  CHECK(total == st.counted);
  REQUIRE(first_row >= 0);
  // the executor's own push of that row in the arm world (trial k: the same start and seed)
  // reports the outcome the model holds
  const execution::TaskSpec t = rowTask(s, 12 * first_row, first_k);
  OnePush plans(first_part);
  std::vector<pushgrasp::action_outcome_t> outs;
  execution::ExecEvents ev;
  ev.outcome = [&](const pushgrasp::action_outcome_t& o) { outs.push_back(o); };
  execution::runTask(t, settings, *ws.world, plans, ev, nullptr, ws.motions.get());
  REQUIRE(outs.size() == 1);
  CHECK(m.probability(outs[0].ori, first_part, outs[0].cell, outs[0].outcome_ori) == Approx((1 + 0.01) / (1 + 648 * 0.01)));

  // the arm world places the object turned within its yaw bin, as the point world, and refuses
  // an offset beyond it
  execution::TaskSpec turned = rowTask(s, 0, 0);
  std::string why;
  REQUIRE(ws.world->resetTurned(turned, 0.2, why) == execution::WorldStatus::Done);
  CHECK(yawOf(ws.world->truePose()) == Approx(0.2).margin(1e-3));
  REQUIRE(ws.world->reset(turned, why) == execution::WorldStatus::Done);
  CHECK(yawOf(ws.world->truePose()) == Approx(0.0).margin(1e-3));
  CHECK(ws.world->resetTurned(turned, 0.3, why) == execution::WorldStatus::Failed);
  CHECK(why.find("15 deg") != std::string::npos);
  // it needs the arm's motion planner
  CHECK_THROWS_AS(execution::learnPushModelInWorld(*ws.world, s.object, s.cfg.table, settings, physics::Engine::Bullet, 1,
                                                   0.0, 0.01, 5),
                  std::invalid_argument);
}

TEST_CASE("the lcm world refuses a turned start before it sends anything: SIM_CONTROL has no yaw offset", "[execution]") {
  Setup s;
  const execution::ExecSettings settings = execution::execSettingsOf(s.cfg);
  messaging::Bus bus("memq://");
  int resets = 0;
  bus.subscribeRaw(messaging::kChannelSimControl, [&](const void*, int) { ++resets; });
  execution::WorldSetup ws = execution::makeWorld(execution::WorldKind::Lcm, s.cfg, s.learner, settings, &bus);
  std::string why;
  CHECK(ws.world->resetTurned(rowTask(s, 0, 0), 0.1, why) == execution::WorldStatus::Failed);
  CHECK(why.find("SIM_CONTROL has no yaw offset") != std::string::npos);
  bus.drain(50);
  CHECK(resets == 0);
}
