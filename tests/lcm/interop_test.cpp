// A message encoded by C++ decodes in Python (PyPI lcm + lcm-gen's Python types), and the other
// way round: one schema on the wire for every language.
#include "pushgrasp/plan_t.hpp"
#include "pushgrasp/task_t.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

TEST_CASE("C++ and Python read each other's LCM messages", "[lcm][python]") {
  const fs::path dir = fs::temp_directory_path() / ("pushgrasp-interop-" + std::to_string(::getpid()));
  fs::create_directories(dir);

  pushgrasp::plan_t plan{};
  plan.request_id = 123456789012;
  plan.status = pushgrasp::plan_t::SOLVED;
  plan.reason = "r\xc3\xa9sum\xc3\xa9";
  plan.mode = "push";
  plan.actions.resize(2);
  plan.actions[0].gripper_position[2] = 0.015;
  plan.actions[1].part = 13;
  plan.actions[1].expected.ori = 60;
  plan.num_actions = 2;
  plan.tree.resize(3);
  plan.tree[0].parent = -1;
  plan.tree[1].parent = 0;
  plan.tree[2].parent = 1;
  plan.num_nodes = 3;
  plan.path_nodes = {0, 1, 2};
  plan.num_path_nodes = 3;
  std::string bytes(static_cast<std::size_t>(plan.getEncodedSize()), '\0');
  REQUIRE(plan.encode(bytes.data(), 0, static_cast<int>(bytes.size())) == static_cast<int>(bytes.size()));
  std::ofstream(dir / "plan.bin", std::ios::binary) << bytes;

  const std::string cmd = std::string("PYTHONPATH=") + PUSHGRASP_PYTHON_TYPES + " " + PUSHGRASP_PYTHON +
                          " " + PUSHGRASP_INTEROP_SCRIPT + " " + (dir / "plan.bin").string() + " " +
                          (dir / "task.bin").string();
  REQUIRE(std::system(cmd.c_str()) == 0);

  std::ifstream in(dir / "task.bin", std::ios::binary);
  const std::string tb((std::istreambuf_iterator<char>(in)), {});
  pushgrasp::task_t task;
  REQUIRE(task.decode(tb.data(), 0, static_cast<int>(tb.size())) == static_cast<int>(tb.size()));
  CHECK(task.task_id == 77);
  CHECK(task.seed == (int64_t{1} << 40) + 3);
  CHECK(task.object.class_name == "SSL");
  CHECK(task.object.dims[2] == Approx(0.10));
  CHECK(task.start.ori == 38);
  CHECK(task.goal.x == Approx(0.10));
  CHECK(task.replanning);
  CHECK(task.engine == "bullet");
  fs::remove_all(dir);
}
