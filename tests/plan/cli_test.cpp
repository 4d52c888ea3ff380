// Runs the pushgrasp-plan binary the way a user does and checks what it prints and returns.
#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

Result run(const std::string& args) {
  static int n = 0;
  const auto dir = std::filesystem::temp_directory_path() / ("pushgrasp_plan_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto out = dir / ("out" + std::to_string(n) + ".txt");
  const auto err = dir / ("err" + std::to_string(n++) + ".txt");
  const std::string cmd = std::string(PUSHGRASP_BIN_DIR) + "/pushgrasp-plan " + args + " >" +
                          out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

const std::string kBuiltIn = " --ubiquitous --kinematic-model ";

}  // namespace

TEST_CASE("plan solve --json prints the plan with the documented keys", "[plan][cli]") {
  const auto r = run("solve" + kBuiltIn +
                     "--start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --seed 4 --mode push --rule paper --json");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"status", "actions", "final", "distance", "targets", "tree_nodes",
                        "path_nodes", "cost", "success_probability", "time_ms"})
    CHECK(j.contains(k));
  CHECK(j["status"] == "solved");
  CHECK(j["distance"].get<double>() <= 0.03);
  REQUIRE(!j["actions"].empty());
  for (const auto& a : j["actions"]) {
    for (const char* k : {"type", "part", "gripper_roll", "gripper_world_ori", "expected",
                          "probability"})
      CHECK(a.contains(k));
    CHECK(a["type"] == "push");
    CHECK(a["expected"].contains("x"));
    CHECK(a["expected"].contains("ori"));
  }
  CHECK(j["final"] == j["actions"].back()["expected"]);
  // same seed, same output (apart from the time)
  const auto again = run("solve" + kBuiltIn +
                         "--start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --seed 4 --mode push --rule paper --json");
  auto a = nlohmann::json::parse(again.out), b = j;
  a.erase("time_ms"), b.erase("time_ms");
  CHECK(a == b);
}

TEST_CASE("plan solve: mixed mode reports both alternatives", "[plan][cli]") {
  const auto r = run("solve" + kBuiltIn +
                     "--start 0.05,0.05,0 --goal 0.25,0.25,0 --mode mixed --json");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "solved");
  CHECK(j.contains("push_only_cost"));
  CHECK(j.contains("grasp_path_cost"));
}

TEST_CASE("plan solve: invalid goal or start exits 2 (bad input) with status invalid_goal/start", "[plan][cli]") {
  const auto r = run("solve" + kBuiltIn + "--start 0.1,0.1,0 --goal 0.5,0.1,0 --json");
  CHECK(r.code == 2);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "invalid_goal");
  CHECK(j["reason"].get<std::string>().find("goal") != std::string::npos);
  CHECK(r.err.rfind("error: --goal '0.5,0.1,0': ", 0) == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  const auto s = run("solve" + kBuiltIn + "--start 0.1,-0.2,0 --goal 0.1,0.1,0");
  CHECK(s.code == 2);
  CHECK(s.err.rfind("error: --start '0.1,-0.2,0': ", 0) == 0);
}

TEST_CASE("plan solve: the default is mixed mode with our rule, --rule as the executor reads a task's rule",
          "[plan][cli]") {
  const std::string task = "--start 0.20,0.10,180:0:60 --goal 0.10,0.20,0:-90:0 --seed 2 --json";
  const auto strip = [](const std::string& out) {
    auto j = nlohmann::json::parse(out);
    j.erase("time_ms");
    return j;
  };
  const auto d = run("solve" + kBuiltIn + task);
  INFO(d.err);
  REQUIRE(d.code == 0);
  const auto e = run("solve" + kBuiltIn + task + " --mode mixed --rule ours");
  CHECK(strip(d.out) == strip(e.out));
  CHECK(strip(d.out).contains("push_only_cost"));  // a mixed plan
  // ours = planner.yaml's rule unless it is the paper's (then progress), with goal_once on
  const auto o = run("solve" + kBuiltIn + task + " --mode mixed --rule progress --set goal_once=true");
  CHECK(strip(d.out) == strip(o.out));
  const auto p = run("solve" + kBuiltIn + task + " --rule paper");
  CHECK(strip(d.out) != strip(p.out));
  const auto bad = run("solve" + kBuiltIn + task + " --rule best");
  CHECK(bad.code == 2);
  CHECK(bad.err.find("best") != std::string::npos);
}

TEST_CASE("plan solve: a missing map or model is an error that names the command", "[plan][cli]") {
  const auto m = run("solve --map /nonexistent/x.pgmap --kinematic-model --start 0.1,0.1,0 "
                     "--goal 0.2,0.2,0");
  CHECK(m.code == 2);
  CHECK(m.err.rfind("error: no map at /nonexistent/x.pgmap", 0) == 0);
  CHECK(m.err.find("pushgrasp-reach build") != std::string::npos);
  const auto d = run("solve --ubiquitous --model /nonexistent/SSL.pgmodel --start 0.1,0.1,0 "
                     "--goal 0.2,0.2,0");
  CHECK(d.code == 2);
  CHECK(d.err.rfind("error: no model at /nonexistent/SSL.pgmodel", 0) == 0);
  CHECK(d.err.find("pushgrasp-learn") != std::string::npos);
  const auto bad = run("solve" + kBuiltIn + "--start 0.1,0.1,99 --goal 0.2,0.2,0");
  CHECK(bad.code == 2);
  CHECK(bad.err.rfind("error:", 0) == 0);
  const auto usage = run("solve --start 0.1,0.1,0");
  CHECK(usage.code == 2);
  CHECK(usage.err.rfind("error:", 0) == 0);
  const auto help = run("--help");
  CHECK(help.code == 0);
  CHECK(help.out.find("Examples") != std::string::npos);
}

TEST_CASE("plan bench --json has one row per case, planner, rule and map", "[plan][cli]") {
  const auto r = run("bench" + kBuiltIn + "--maps ubiquitous --runs 5 --json");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.contains("results"));
  int rows = 0;
  for (const auto& row : j["results"]) {
    ++rows;
    for (const char* k : {"case", "planner", "rule", "map", "runs", "successes", "targets",
                          "tree_nodes", "path_nodes", "time_ms"})
      CHECK(row.contains(k));
    CHECK((row["case"] == "case1" || row["case"] == "case2"));
    CHECK((row["planner"] == "pushgrasp" || row["planner"] == "ompl_rrt"));
    CHECK((row["rule"] == "paper" || row["rule"] == "ours"));
    CHECK(row["map"] == "ubiquitous");
    CHECK(row["runs"] == 5);
    CHECK(row["time_ms"].contains("median"));
    CHECK(row["targets"].contains("median"));
    if (row["planner"] == "pushgrasp") {
      // the optimal policy's probability beside the plans': no plan is likelier than the optimum
      // (the kinematic model has no prior mass on unobserved outcomes)
      REQUIRE(row.contains("optimum"));
      CHECK(row["optimum"].get<double>() > 0);
      CHECK(row["optimum"].get<double>() <= 1);
      REQUIRE(row.contains("probability_over_optimum"));
      if (!row["probability_over_optimum"].is_null()) {
        CHECK(row["probability_over_optimum"].get<double>() > 0);
        CHECK(row["probability_over_optimum"].get<double>() <= 1 + 1e-6);
      }
    } else {
      CHECK_FALSE(row.contains("optimum"));
    }
  }
  CHECK(rows == 6);  // 2 cases x (paper, ours, OMPL)
}
