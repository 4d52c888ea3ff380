// Writes the seed corpus (tests/fuzz/corpus/<target>/) with the project's own writers: a small
// map, model and plan saved by libs/messaging, and every message a service handles, encoded by
// the generated LCM code from values the services really exchange. Run once after a format
// change:  cmake --build build --target fuzz_make_corpus && build/tests/fuzz_make_corpus tests/fuzz/corpus
// (config, URDF and pose seeds are copies of config/*.yaml, tests/data/test_arm.urdf and CLI examples).
#include "serve.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/action_outcome_t.hpp"
#include "pushgrasp/heartbeat_t.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/task_t.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace pushgrasp;

namespace {

template <class Msg>
void writeMsg(const fs::path& dir, const std::string& name, const Msg& m) {
  fs::create_directories(dir);
  std::string b(static_cast<std::size_t>(m.getEncodedSize()), '\0');
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  std::ofstream(dir / name, std::ios::binary) << b;
}

void writeText(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_corpus DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  const core::Config cfg = core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  planning::PlannerParams params = planning::loadPlannerParams(cfg.planner_file);
  params.time_limit_s = 0.2;
  params.max_targets = 50;
  const core::ObjectSpec& o = cfg.object(core::classFromName("SSL"));

  // map: small, ubiquitous, one shard
  reachability::ReachMap map = reachability::ReachMap::ubiquitous(10, 10, 6, 0.03, Eigen::Vector3d(0, 0, 0));  // the table's grid
  map.provenance.robot = "ubiquitous";
  messaging::saveReachMap(out / "pgmap" / "ubiquitous.pgmap", map);
  writeMsg(out / "msg_reach_map", "ubiquitous", messaging::toMsg(map));
  reachability::ReachMap tiny = reachability::ReachMap::empty(2, 2, 1, 0.03, Eigen::Vector3d(0.1, 0.1, 0));
  messaging::saveReachMap(out / "pgmap" / "tiny.pgmap", tiny);
  writeMsg(out / "msg_reach_map", "tiny", messaging::toMsg(tiny));

  // model: SSL with a few observations, push + grasp, and push only
  learning::PushModel push(o.dims, cfg.table.D_m, 1.0);
  learning::GraspModel grasp(o.dims, cfg.table.D_m, 1.0, 1.0);
  pushgrasp::action_outcome_t outcome{};
  outcome.task_id = 1;
  outcome.class_name = "SSL";
  outcome.dims[0] = o.dims.x;
  outcome.dims[1] = o.dims.y;
  outcome.dims[2] = o.dims.z;
  for (int part = 0; part < push.parts(); ++part)
    if (push.pushable(0, part)) {
      outcome.part = static_cast<std::int16_t>(part);
      break;
    }
  outcome.cell = 4;
  outcome.outcome_ori = 0;
  push.add(0, outcome.part, 4, 0, 1.0);
  push.add(0, outcome.part, 1, 12, 2.0);
  grasp.add(0, outcome.part, 1, true, 1.0);
  messaging::saveModels(out / "pgmodel" / "SSL.pgmodel", &push, &grasp);
  messaging::saveModels(out / "pgmodel" / "SSL-push.pgmodel", &push, nullptr);
  writeMsg(out / "msg_model", "SSL", messaging::toMsg(&push, &grasp));
  writeMsg(out / "msg_model", "SSL-grasp", messaging::toMsg(nullptr, &grasp));
  writeMsg(out / "msg_action_outcome", "push", outcome);
  outcome.kind = 1;
  outcome.gripper_roll = 2;
  outcome.success = true;
  writeMsg(out / "msg_action_outcome", "grasp", outcome);

  // a plan request and the plan the service answers
  plan::PlanService svc(cfg, params);
  svc.setMap(map);
  svc.setModels(push, grasp);
  pushgrasp::plan_request_t req{};
  req.request_id = 7;
  req.task_id = 3;
  req.seed = 1;
  req.object = messaging::toMsg(o);
  req.start = messaging::toMsg(core::ObjectPose{0.20, 0.10, 38});
  req.goal = messaging::toMsg(core::ObjectPose{0.15, 0.12, 38});
  req.mode = "push";
  req.rule = "paper";
  req.time_limit = 0.2;
  req.max_targets = 50;
  writeMsg(out / "msg_plan_request", "push", req);
  const pushgrasp::plan_t plan = svc.answer(req);
  writeMsg(out / "msg_plan", "push", plan);
  messaging::savePlan(out / "pgplan" / "push.pgplan", messaging::fromMsg(plan));
  req.mode = "mixed";
  req.rule = "ours";
  req.num_obstacles = 1;
  req.obstacles.resize(1);
  req.obstacles[0].center[0] = 0.3;
  req.obstacles[0].center[1] = 0.3;
  req.obstacles[0].half_size[0] = 0.02;
  req.obstacles[0].half_size[1] = 0.02;
  req.obstacles[0].height = 0.05;
  writeMsg(out / "msg_plan_request", "mixed-obstacle", req);
  const pushgrasp::plan_t failed = svc.answer(pushgrasp::plan_request_t{});
  writeMsg(out / "msg_plan", "failed", failed);
  messaging::savePlan(out / "pgplan" / "failed.pgplan", messaging::fromMsg(failed));

  // a task as clients send it
  pushgrasp::task_t task{};
  task.task_id = 11;
  task.seed = 1;
  task.object = req.object;
  task.start = req.start;
  task.goal = req.goal;
  task.mode = "push";
  task.rule = "paper";
  task.replanning = true;
  task.engine = "bullet";
  writeMsg(out / "msg_task", "push", task);
  task.mode = "grasp";
  task.engine = "ode";
  task.rule = "ours";
  writeMsg(out / "msg_task", "grasp-ode", task);

  pushgrasp::heartbeat_t beat{};
  beat.process = "pushgrasp-plan";
  beat.state = "idle";
  writeMsg(out / "msg_heartbeat", "plan", beat);

  // text inputs
  for (const char* f : {"pushgrasp.yaml", "table.yaml", "objects.yaml", "planner.yaml", "learner.yaml", "robot.yaml",
                        "executor.yaml"})
    fs::copy_file(fs::path(PUSHGRASP_SOURCE_DIR "/config") / f, (fs::create_directories(out / "config"), out / "config" / f),
                  fs::copy_options::overwrite_existing);
  fs::create_directories(out / "urdf");
  fs::copy_file(PUSHGRASP_SOURCE_DIR "/tests/data/test_arm.urdf", out / "urdf" / "test_arm.urdf",
                fs::copy_options::overwrite_existing);
  const char* poses[] = {"0.20,0.10,180:0:60", "0.10,0.20,0:-90:0", "0.2,0.1,38", "0/4", "3/8", "1,2,3.5", "-0.5e-3,1e2,71"};
  int i = 0;
  for (const char* p : poses) writeText(out / "pose", "p" + std::to_string(i++), p);
  std::printf("corpus written to %s\n", out.c_str());
  return 0;
}
