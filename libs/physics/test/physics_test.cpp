// Physics that must hold (issue 4): rest, centred / off-centre / high pushes, grasps, determinism.
// Counts are kept small so the whole file runs in seconds.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/physics/runner.hpp"
#include "pushgrasp/physics/scene.hpp"
#include "pushgrasp/physics/settings.hpp"
#include "pushgrasp/physics/trials.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

using namespace pushgrasp;
using physics::Engine;

namespace {

const std::filesystem::path kConfig = std::filesystem::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml";

struct Fixture {
  core::Config cfg = core::loadConfig(kConfig);
  physics::LearnerConfig learner = physics::loadLearnerConfig(cfg.learner_file);
  const core::ObjectSpec& ssl() const { return cfg.object(core::ObjectClass::SSL); }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

double yawChange(const Eigen::Isometry3d& before, const Eigen::Isometry3d& after) {
  // rotation about world z taking before to after (both resting on a face)
  const Eigen::Matrix3d D = after.linear() * before.linear().transpose();
  return std::atan2(D(1, 0), D(0, 0));
}

// the expected cell of a push straight along W -x (or any direction): via core's own grid
int cellAlong(int ori, const Eigen::Vector2d& d_W, double L) {
  return core::toLocalOutcome({0, 0, ori}, {L * d_W.x(), L * d_W.y(), ori}, L).cell;
}

int partOn(const std::vector<core::Part>& parts, core::Axis facet, int row) {
  for (const auto& p : parts)
    if (p.facet == facet && p.row == row) return p.index;
  FAIL("no such part");
  return -1;
}

}  // namespace

TEST_CASE("learner.yaml loads and rejects bad values", "[physics]") {
  const auto& f = fixture();
  CHECK(f.learner.push.pusher_radius_m == Approx(0.005));
  CHECK(f.learner.push.pusher_mass_ratio == Approx(10));
  CHECK(f.learner.engine_settings.bullet_margin_m < 0.003);
  CHECK_THROWS_AS(physics::parseLearnerConfig("learner:\n  push:\n    speed_m_s: -1\n", "bad.yaml"), std::invalid_argument);
  CHECK_THROWS_AS(physics::parseLearnerConfig("learner:\n  engine: havok\n", "bad.yaml"), std::invalid_argument);
  // no physical setting is unbounded: a huge speed or settle time would run a trial for ever
  for (const char* bad : {"learner:\n  push:\n    speed_m_s: 1.0e300\n", "learner:\n  push:\n    settle_max_s: 3.2e7\n",
                          "learner:\n  grasp:\n    close_s: 1.0e9\n", "learner:\n  engines:\n    table_half_extent_m: 1.0e6\n"}) {
    try {
      physics::parseLearnerConfig(bad, "big.yaml");
      FAIL("accepted: " << bad);
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("big.yaml") != std::string::npos);
      CHECK(std::string(e.what()).find("learner.") != std::string::npos);
    }
  }
  CHECK(physics::parseLearnerConfig("learner:\n  push:\n    speed_m_s: 0.5\n", "ok.yaml").push.speed_m_s == 0.5);
  CHECK_THROWS_AS(physics::engineFromName("havok"), std::invalid_argument);
}

TEST_CASE("an object at rest stays put for 5 s in both engines", "[physics]") {
  const auto& f = fixture();
  for (const Engine e : {Engine::Bullet, Engine::Ode}) {
    for (const auto& obj : f.cfg.objects) {
      auto scene = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), f.learner.engine_settings);
      // every orientation of the paper is a box on a face: all 72 for SSL, yaw 0 and 30 for the others
      for (int ori = 0; ori < core::kNumOrientations; ++ori) {
        if (obj.cls != core::ObjectClass::SSL && ori % 12 > 1) continue;
        const Eigen::Isometry3d X0 = core::objectInWorld({0, 0, ori}, obj.dims);
        scene->reset(X0);
        const int steps = int(std::round(5.0 / scene->timestep()));
        for (int k = 0; k < steps; ++k) scene->step();
        const auto X = scene->state(physics::Body::Object).X_WB;
        INFO(physics::engineName(e) << " " << obj.name << " ori " << ori);
        CHECK((X.translation() - X0.translation()).norm() < 0.001);
        CHECK(core::rotationAngle(X.linear(), X0.linear()) < 0.5 * 3.14159265 / 180);
      }
    }
  }
}

TEST_CASE("an object rests anywhere on the table in both engines (the executor's scene)", "[physics]") {
  // the executor's table is the real 30 x 30 cm top centred in the scene; ODE 0.16 used to let a
  // box lying at yaw 30/150/210/330 deg fall through it away from the centre (table IV's case 2)
  const auto& f = fixture();
  physics::EngineSettings es = f.learner.engine_settings;
  es.table_half_extent_m = 0.5 * f.cfg.table.size_x_m;
  const core::ObjectSpec& obj = f.ssl();
  for (const Engine e : {Engine::Bullet, Engine::Ode}) {
    auto scene = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), es);
    int sunk = 0, n = 0;
    for (int ori = 0; ori < core::kNumOrientations; ++ori) {
      for (const double x : {-0.09, 0.0, 0.09}) {
        for (const double y : {-0.09, 0.0, 0.09}) {
          Eigen::Isometry3d X0 = core::objectInWorld({x, y, ori}, obj.dims);
          X0.translation().z() += 1e-4;  // as the executor places it
          scene->reset(X0);
          for (int k = 0; k < 100; ++k) scene->step();
          const double dz = scene->state(physics::Body::Object).X_WB.translation().z() - X0.translation().z();
          ++n;
          if (std::abs(dz) > 0.001) {
            ++sunk;
            UNSCOPED_INFO(physics::engineName(e) << " ori " << ori << " at (" << x << ", " << y << "): dz " << dz);
          }
        }
      }
    }
    INFO(physics::engineName(e) << ": " << sunk << " of " << n << " placements left their resting height");
    CHECK(sunk == 0);
  }
}

TEST_CASE("a scene reset forgets earlier trials (bit for bit)", "[physics]") {
  const auto& f = fixture();
  const auto& obj = f.ssl();
  const auto parts = core::objectParts(obj.dims, f.cfg.table.D_m);
  for (const Engine e : {Engine::Bullet, Engine::Ode}) {
    auto rng_a = physics::trialRng(7, 1), rng_b = physics::trialRng(7, 2);
    const auto a = physics::samplePushTrial(parts[0], 0, f.learner.push, rng_a);   // topples
    const auto b = physics::samplePushTrial(parts[1], 12, f.learner.push, rng_b);  // slides
    auto fresh = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), f.learner.engine_settings);
    const auto rb = physics::runPushTrial(*fresh, obj.dims, parts, b, f.learner.push, 0.03);
    auto used = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), f.learner.engine_settings);
    physics::runPushTrial(*used, obj.dims, parts, a, f.learner.push, 0.03);
    const auto rb2 = physics::runPushTrial(*used, obj.dims, parts, b, f.learner.push, 0.03);
    INFO(physics::engineName(e));
    CHECK(rb.X_WO_final.matrix() == rb2.X_WO_final.matrix());
    CHECK(rb.steps == rb2.steps);
  }
}

TEST_CASE("a centred push on a side face moves the SSL box one cell along the push, not turning", "[physics]") {
  const auto& f = fixture();
  const auto& obj = f.ssl();
  const auto parts = core::objectParts(obj.dims, f.cfg.table.D_m);
  const int ori = 12;  // lying: object Y up, its long Z axis along W -y
  const int part = partOn(parts, core::Axis::XPos, 1);  // middle of the long side facing W +x
  const Eigen::Vector2d d_W = -(core::orientationRotation(ori) * parts[std::size_t(part)].normal).head<2>().normalized();
  const int cell = cellAlong(ori, d_W, 0.03);
  for (const Engine e : {Engine::Bullet, Engine::Ode}) {
    auto scene = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), f.learner.engine_settings);
    int hits = 0;
    const int n = 10;
    for (int i = 0; i < n; ++i) {
      auto rng = physics::trialRng(3, std::uint64_t(i));
      const auto t = i == 0 ? physics::centredPushTrial(parts[std::size_t(part)], ori)
                            : physics::samplePushTrial(parts[std::size_t(part)], ori, f.learner.push, rng);
      const auto r = physics::runPushTrial(*scene, obj.dims, parts, t, f.learner.push, 0.03);
      INFO(physics::engineName(e) << " trial " << i << " cell " << r.outcome.cell << " ori " << r.outcome.ori);
      REQUIRE(r.status == physics::PushStatus::Ok);
      if (r.outcome.cell == cell && r.outcome.ori == ori) ++hits;
      const double moved = (r.X_WO_final.translation() - r.X_WO_start.translation()).head<2>().dot(d_W);
      if (i == 0) {  // the straight centred push itself: ~3 cm along, turned < 5 degrees
        CHECK(moved > 0.02);
        CHECK(moved < 0.045);
        CHECK(std::abs(yawChange(r.X_WO_start, r.X_WO_final)) < 5 * 3.14159265 / 180);
      }
    }
    INFO(physics::engineName(e) << ": " << hits << " of " << n << " in cell " << cell);
    CHECK(hits >= 8);
  }
}

TEST_CASE("an off-centre push turns the box in the sense of Mason's voting rule", "[physics]") {
  const auto& f = fixture();
  const auto& obj = f.ssl();
  const auto parts = core::objectParts(obj.dims, f.cfg.table.D_m);
  const int ori = 12;
  for (const int row : {0, 2}) {  // both ends of the long facet
    const auto& part = parts[std::size_t(partOn(parts, core::Axis::XPos, row))];
    const Eigen::Matrix3d R = core::orientationRotation(ori);
    const Eigen::Vector2d r = (R * part.center).head<2>();  // contact point from the centre (W xy)
    const Eigen::Vector2d n = -(R * part.normal).head<2>();  // pushing direction = into the facet
    // votes: the push direction and the two edges of the pusher's friction cone
    const double a = std::atan(f.learner.push.pusher_friction);
    auto cross = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p.x() * q.y() - p.y() * q.x(); };
    auto turned = [&](double ang) {
      const Eigen::Vector2d l(std::cos(ang) * n.x() - std::sin(ang) * n.y(), std::sin(ang) * n.x() + std::cos(ang) * n.y());
      return cross(r, l) > 0 ? 1 : -1;
    };
    const int sense = (turned(0) + turned(a) + turned(-a)) > 0 ? 1 : -1;
    for (const Engine e : {Engine::Bullet, Engine::Ode}) {
      auto scene = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), f.learner.engine_settings);
      int agree = 0;
      const int trials = 6;
      for (int i = 0; i < trials; ++i) {
        auto rng = physics::trialRng(5, std::uint64_t(i));
        const auto t = i == 0 ? physics::centredPushTrial(part, ori) : physics::samplePushTrial(part, ori, f.learner.push, rng);
        const auto res = physics::runPushTrial(*scene, obj.dims, parts, t, f.learner.push, 0.03);
        const double yaw = yawChange(res.X_WO_start, res.X_WO_final);
        INFO(physics::engineName(e) << " row " << row << " trial " << i << " yaw " << yaw << " sense " << sense);
        if (i == 0) CHECK(yaw * sense > 5 * 3.14159265 / 180);
        if (yaw * sense > 0) ++agree;
      }
      CHECK(agree >= trials - 1);
    }
  }
}

TEST_CASE("a high push topples the SSL box standing on its end", "[physics]") {
  const auto& f = fixture();
  const auto& obj = f.ssl();
  const auto parts = core::objectParts(obj.dims, f.cfg.table.D_m);
  const int ori = 0;  // Z up: 3 x 3 cm footprint, 10 cm tall
  const auto& top = parts[std::size_t(partOn(parts, core::Axis::XPos, 0))];
  REQUIRE(top.center.z() > 0.03);
  for (const Engine e : {Engine::Bullet, Engine::Ode}) {
    auto scene = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), f.learner.engine_settings);
    int toppled = 0;
    for (int i = 0; i < 6; ++i) {
      auto rng = physics::trialRng(9, std::uint64_t(i));
      const auto t = physics::samplePushTrial(top, ori, f.learner.push, rng);
      const auto r = physics::runPushTrial(*scene, obj.dims, parts, t, f.learner.push, 0.03);
      INFO(physics::engineName(e) << " trial " << i << " ori " << r.outcome.ori << " status " << int(r.status) << " toppled " << r.toppled);
      CHECK(r.toppled);
      if (r.status == physics::PushStatus::Ok && r.toppled) ++toppled;
      // falls away from the pusher: the pushed facet X+ ends up facing up
      if (r.toppled) CHECK(core::upAxis(r.outcome.ori) == core::Axis::XPos);
    }
    CHECK(toppled >= 5);
  }
}

TEST_CASE("grasps: a firm grasp lifts the box, a weak one drops it, pads in the table are infeasible", "[physics]") {
  const auto& f = fixture();
  const auto& obj = f.ssl();
  const auto parts = core::objectParts(obj.dims, f.cfg.table.D_m);
  const int ori = 12;  // lying; thumb on the middle of the long side: across the 3 cm width
  const int part = partOn(parts, core::Axis::XPos, 1);
  for (const Engine e : {Engine::Bullet, Engine::Ode}) {
    auto scene = physics::makeScene(e, physics::makeSceneSpec(obj, f.learner), f.learner.engine_settings);
    physics::GraspTrial t;
    t.ori = ori;
    t.part = part;
    INFO(physics::engineName(e));
    int successes = 0;
    for (int roll = 0; roll < 4; ++roll) {
      t.roll = roll;
      const auto r = physics::runGraspTrial(*scene, obj.dims, parts, t, f.learner.grasp);
      INFO("roll " << roll << " status " << int(r.status) << " lifted " << r.lifted_m << " turned " << r.turned_rad);
      if (r.status != physics::GraspStatus::Infeasible) {
        CHECK(r.lifted_m > 0.02);
        if (r.success()) ++successes;
      }
    }
    CHECK(successes >= 2);
    // friction 0.8 x 2 pads x 0.05 N cannot hold 0.04 kg
    auto weak = f.learner.grasp;
    weak.close_force_n = 0.05;
    for (int roll = 0; roll < 4; ++roll) {
      t.roll = roll;
      const auto r = physics::runGraspTrial(*scene, obj.dims, parts, t, weak);
      CHECK_FALSE(r.success());
    }
  }
}

TEST_CASE("the runner's counts do not depend on threads, and shards merge to the whole", "[physics]") {
  const auto& f = fixture();
  const auto& obj = f.cfg.object(core::ObjectClass::SSS);
  for (const Engine e : {Engine::Bullet, Engine::Ode}) {
    physics::RunOptions one;
    one.seed = 11;
    one.trials = 3;
    auto two = one;
    two.threads = 2;
    const auto m1 = physics::learnPushModel(obj, f.cfg.table, f.learner, e, one);
    const auto m2 = physics::learnPushModel(obj, f.cfg.table, f.learner, e, two);
    auto s0 = one, s1 = one;
    s0.shard = {0, 2};
    s1.shard = {1, 2};
    auto merged = physics::learnPushModel(obj, f.cfg.table, f.learner, e, s0);
    merged.merge(physics::learnPushModel(obj, f.cfg.table, f.learner, e, s1));
    double total = 0;
    for (int c = 0; c < 6; ++c)
      for (int p = 0; p < m1.parts(); ++p) {
        total += m1.trials(12 * c, p);
        for (int o = 0; o < learning::kOutcomes; ++o) {
          REQUIRE(m1.count(c, p, o) == m2.count(c, p, o));
          REQUIRE(m1.count(c, p, o) == merged.count(c, p, o));
        }
      }
    CHECK(total > 0);
  }
}
