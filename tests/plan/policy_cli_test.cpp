// pushgrasp-plan policy: JSON keys, the .pgpolicy file it writes, refusals of bad input.
#include "pushgrasp/messaging/files.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace pushgrasp;

namespace {

struct Run {
  int code = -1;
  std::string out, err;
};

Run run(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = std::string(PUSHGRASP_BIN_DIR) + "/pushgrasp-plan policy " + args + " >" + out.string() +
                          " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream o(out), e(err);
  r.out.assign(std::istreambuf_iterator<char>(o), {});
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("pushgrasp_policy_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("plan policy: JSON keys, greedy plan and the .pgpolicy file", "[plan][cli][policy]") {
  const fs::path dir = tempDir();
  const fs::path file = dir / "p.pgpolicy";
  const Run r = run("--ubiquitous --kinematic-model --cell 0.03 --goal 0.10,0.20,24 --start 0.20,0.10,24 --mode push "
                    "--json --out " + file.string(), dir);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"success_probability", "time_ms", "iterations", "states", "actions", "greedy",
                          "mean_success_probability", "converged", "peak_rss_mb"})
    CHECK(j.contains(key));
  CHECK(j["converged"] == true);
  CHECK(j["success_probability"].get<double>() > 0);
  CHECK(j["success_probability"].get<double>() <= 1);
  CHECK(j["states"].get<int>() == 11 * 11 * 72 + 1);
  CHECK(j["greedy"]["actions"].size() > 0);
  // the file holds the same policy
  const planning::Policy p = messaging::loadPolicy(file);
  CHECK(p.iterations == j["iterations"].get<int>());
  CHECK(p.goal.ori == 24);
  CHECK(p.mode == planning::PlanMode::Push);
  CHECK(p.map_name == "ubiquitous");
  CHECK(p.valueAt({0.20, 0.10, 24}) == Approx(j["success_probability"].get<double>()).epsilon(1e-6));
  CHECK(p.valueAt({0.10, 0.20, 24}) == 1.0);
  // a truncated file is refused by name
  {
    std::ifstream in(file, std::ios::binary);
    std::string bytes(std::istreambuf_iterator<char>(in), {});
    std::ofstream cut(dir / "cut.pgpolicy", std::ios::binary);
    cut << bytes.substr(0, bytes.size() / 2);
  }
  CHECK_THROWS_AS(messaging::loadPolicy(dir / "cut.pgpolicy"), std::invalid_argument);
  CHECK_THROWS_AS(messaging::loadPolicy(dir / "missing.pgpolicy"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST_CASE("plan policy: a goal off the table, NaN or a bad option is refused", "[plan][cli][policy]") {
  const fs::path dir = tempDir();
  for (const std::string args : {"--goal 0.40,0.20,24", "--goal nan,0.2,24", "--goal 0.1,0.2,80",
                                 "--goal 0.1,0.2,24 --start -0.1,0.2,24", "--goal 0.1,0.2,24 --cell 0.5",
                                 "--goal 0.1,0.2,24 --mode sideways", "--goal 0.1,0.2,24 --unobserved maybe"}) {
    INFO(args);
    const Run r = run("--ubiquitous --kinematic-model " + args, dir);
    CHECK(r.code == 2);
    CHECK(r.err.rfind("error: ", 0) == 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  // the optimum 0 from a start is a failed task: exit 1
  const Run none = run("--ubiquitous --kinematic-model --cell 0.03 --goal 0.10,0.20,24 --start 0.20,0.10,24 "
                       "--mode grasp", dir);
  CHECK(none.code == 1);
  fs::remove_all(dir);
}
