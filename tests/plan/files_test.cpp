// pushgrasp-plan reads maps and models from files and writes plans (libs/messaging formats).
#include "pushgrasp/learning/kinematic.hpp"
#include "pushgrasp/messaging/files.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace pushgrasp;

TEST_CASE("plan solve with --map, --model and --out files", "[plan][cli]") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("pushgrasp_plan_files_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // a map that allows pushes only for even gripper world orientations, and the kinematic model
  auto map = reachability::ReachMap::ubiquitous(10, 10, 6, 0.03, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < map.push.size(); ++i) map.push[i] = (i % 72) % 2 == 0;
  messaging::saveReachMap(dir / "half.pgmap", map);
  const auto model = learning::kinematicPushModel({0.03, 0.03, 0.10}, 0.03);
  messaging::savePushModel(dir / "SSL.pgmodel", model);
  const std::string out = (dir / "stdout.json").string(), plan_file = (dir / "p.pgplan").string();
  const std::string cmd = std::string(PUSHGRASP_BIN_DIR) + "/pushgrasp-plan solve --map " +
                          (dir / "half.pgmap").string() + " --model " +
                          (dir / "SSL.pgmodel").string() +
                          " --start 0.20,0.10,38 --goal 0.10,0.20,24 --mode push --rule paper --seed 2 --json --out " +
                          plan_file + " >" + out;
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  std::ifstream f(out);
  const auto j = nlohmann::json::parse(f);
  CHECK(j["status"] == "solved");
  for (const auto& a : j["actions"]) CHECK(a["gripper_world_ori"].get<int>() % 2 == 0);
  // the plan file holds the same plan
  const auto plan = messaging::loadPlan(plan_file);
  CHECK(planning::statusName(plan.status) == "solved");
  REQUIRE(plan.actions.size() == j["actions"].size());
  CHECK(plan.final_pose.ori == j["final"]["ori"].get<int>());
  std::filesystem::remove_all(dir);
}
