// libs/execution: the push model learned with the executor's own pushes (world_model.hpp).
#include "pushgrasp/execution/point_world.hpp"
#include "pushgrasp/execution/world_model.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <catch2/catch.hpp>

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

}  // namespace

TEST_CASE("a model learned with the executor's pushes holds what the executor reports, the same for a seed",
          "[execution]") {
  Setup s;
  execution::PointWorld world(s.cfg.table, s.learner, s.settings.noise);
  execution::WorldModelStats st;
  const learning::PushModel m = execution::learnPushModelInWorld(world, s.object, s.cfg.table, s.settings,
                                                                 physics::Engine::Bullet, 1, 0.01, 5, {}, &st);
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
      execution::TaskSpec t;
      t.task_id = 1;
      t.seed = 5 + 7919u * static_cast<std::uint64_t>(k++);
      t.object = s.object;
      t.start = {0.5 * s.cfg.table.size_x_m, 0.5 * s.cfg.table.size_y_m, 12 * c};
      t.goal = {0.02, 0.02, 12 * c};
      t.replanning = false;
      t.engine = physics::Engine::Bullet;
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
                                                                  physics::Engine::Bullet, 1, 0.01, 5);
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < m.parts(); ++p)
      for (int o = 0; o < learning::kOutcomes; ++o) REQUIRE(m.count(c, p, o) == m2.count(c, p, o));
}

TEST_CASE("a model in a world that needs arm motions, or with no trials, is refused", "[execution]") {
  Setup s;
  ArmLikeWorld arm(s.cfg.table, s.learner, s.settings.noise);
  CHECK_THROWS_AS(execution::learnPushModelInWorld(arm, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 1,
                                                   0.01, 1),
                  std::invalid_argument);
  execution::PointWorld point(s.cfg.table, s.learner, s.settings.noise);
  CHECK_THROWS_AS(execution::learnPushModelInWorld(point, s.object, s.cfg.table, s.settings, physics::Engine::Bullet, 0,
                                                   0.01, 1),
                  std::invalid_argument);
}
