// CLI tests of pushgrasp-reach (issue 3): fk/ik by hand, build/shard/merge/info on a small test
// arm, the ubiquitous map, JSON keys of the benchmarks and verify, and every error path
// (bad URDF, URDF without the chain, corrupt/truncated/missing map files) giving "error:" + exit 2.
// GCC 12 reports a false -Wrestrict inside libstdc++ for "literal" + std::string (GCC bug 105329)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include "map_io.hpp"

#include "pushgrasp/core/util.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace pushgrasp;

namespace {

const fs::path kSource = PUSHGRASP_SOURCE_DIR;
const fs::path kBin = PUSHGRASP_BIN_DIR;
const fs::path kTmp = fs::path(PUSHGRASP_BINARY_DIR) / "tests" / "reach_tmp";

struct Run {
  int code = -1;
  std::string out, err;
};

// runs pushgrasp-<app> with `args` (a shell fragment), capturing stdout and stderr
Run runApp(const std::string& app, const std::string& args, const std::string& tag) {
  fs::create_directories(kTmp);
  const fs::path err = kTmp / (tag + ".stderr");
  const std::string cmd = "'" + (kBin / ("pushgrasp-" + app)).string() + "' " + args + " 2>'" + err.string() + "'";
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = core::readFile(err);
  return r;
}

Run reach(const std::string& args, const std::string& tag) { return runApp("reach", args, tag); }

void writeText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// replaces the value of `key:` (up to a comment or the end of the line) in YAML text
std::string setValue(std::string text, const std::string& key, const std::string& value) {
  const std::size_t k = text.find(key + ":");
  REQUIRE(k != std::string::npos);
  const std::size_t start = k + key.size() + 1;
  const std::size_t end = text.find_first_of("#\n", start);
  text.replace(start, end - start, " " + value + " ");
  return text;
}

// a config folder: the project's config with a small table and the test arm as the robot
fs::path testConfig(const std::string& name, const std::string& urdf, const std::string& tip = "tool") {
  const fs::path dir = kTmp / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(kSource / "config"))
    if (e.path().extension() == ".yaml") fs::copy_file(e.path(), dir / e.path().filename());
  std::string top = core::readFile(dir / "pushgrasp.yaml");
  top = setValue(top, "data_dir", (dir / "data").string());
  writeText(dir / "pushgrasp.yaml", top);
  std::string table = core::readFile(dir / "table.yaml");
  table = setValue(table, "size_x_m", "0.09");
  table = setValue(table, "size_y_m", "0.09");
  table = setValue(table, "max_height_m", "0.06");
  writeText(dir / "table.yaml", table);
  std::string robot = core::readFile(kSource / "tests/data/test_arm_robot.yaml");
  robot = setValue(robot, "urdf", urdf);
  robot = setValue(robot, "tip_link", tip);
  writeText(dir / "robot.yaml", robot);
  return dir / "pushgrasp.yaml";
}

fs::path armConfig(const std::string& name) {
  return testConfig(name, (kSource / "tests/data/test_arm.urdf").string());
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

void requireError(const Run& r, const std::string& needle) {
  CHECK(r.code == 2);
  CHECK(r.err.rfind("error: ", 0) == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one line
  CHECK(r.err.find(needle) != std::string::npos);
  CHECK(r.out.empty());
}

}  // namespace

TEST_CASE("reach --help teaches with examples, bad usage is exit 2", "[reach][cli]") {
  const Run h = reach("--help", "help");
  CHECK(h.code == 0);
  CHECK(h.out.find("Examples:") != std::string::npos);
  CHECK(h.out.find("bench-ik") != std::string::npos);
  const Run b = reach("build --help", "help_build");
  CHECK(b.code == 0);
  CHECK(b.out.find("--shard") != std::string::npos);
  const Run none = reach("", "none");
  CHECK(none.code == 2);
  CHECK(none.err.rfind("error: ", 0) == 0);
  requireError(reach("build --shard 3/2 --config " + q(armConfig("badshard")), "badshard"), "3/2");
}

TEST_CASE("reach fk and ik on the iCub: JSON keys, round trip, unreachable", "[reach][cli]") {
  const Run fk = reach("fk --joints 0.1,0.05,-0.1,-0.6,0.6,0.3,1.0,0.2,-0.3,0.1 --json", "fk");
  REQUIRE(fk.code == 0);
  const json j = json::parse(fk.out);
  CHECK(j["frame"] == "tool");
  REQUIRE(j["position"].size() == 3);
  REQUIRE(j["quaternion"].size() == 4);
  double n2 = 0;
  for (const auto& v : j["quaternion"]) n2 += v.get<double>() * v.get<double>();
  CHECK(n2 == Approx(1.0));

  const Run elbow = reach("fk --joints 0,0,0,-30,30,0,60,0,0,0 --deg --frame r_elbow_1 --json", "fk_elbow");
  REQUIRE(elbow.code == 0);
  CHECK(json::parse(elbow.out)["frame"] == "r_elbow_1");
  requireError(reach("fk --joints 0,0,0,0,0,0,0,0,0,0 --frame l_hand --json", "fk_badframe"), "l_hand");
  requireError(reach("fk --joints 1,2,3 --json", "fk_count"), "--joints");

  // ik of the fk pose: back to a pose within 1e-5
  const auto p = j["position"], qt = j["quaternion"];
  const Eigen::Quaterniond quat(qt[0].get<double>(), qt[1].get<double>(), qt[2].get<double>(), qt[3].get<double>());
  const Eigen::Vector3d e = quat.toRotationMatrix().eulerAngles(2, 1, 0);  // yaw, pitch, roll
  std::ostringstream args;
  args.precision(17);
  args << "ik --position " << p[0].get<double>() << "," << p[1].get<double>() << "," << p[2].get<double>()
       << " --rpy " << e[2] << "," << e[1] << "," << e[0] << " --json";
  const Run ik = reach(args.str(), "ik");
  REQUIRE(ik.code == 0);
  const json r = json::parse(ik.out);
  CHECK(r["status"] == "solved");
  CHECK(r["joints"].size() == 10);
  CHECK(r["position_error_m"].get<double>() < 1e-5);
  CHECK(r["orientation_error_rad"].get<double>() < 1e-5);

  const Run far = reach("ik --position 3,0,0 --rpy 0,0,0 --json", "ik_far");
  CHECK(far.code == 1);
  CHECK(json::parse(far.out)["status"] == "unreachable");
}

TEST_CASE("reach build, shards + merge equal a one-shot build, info", "[reach][cli]") {
  const fs::path cfg = armConfig("build");
  const fs::path dir = cfg.parent_path();
  const Run one = reach("build --quiet --threads 2 --json --config " + q(cfg) + " --out " + q(dir / "one.pgmap"), "build_one");
  REQUIRE(one.code == 0);
  const json b = json::parse(one.out);
  CHECK(b["cells"] == 18);
  CHECK(b["push"].get<long>() > 0);
  for (int k = 0; k < 2; ++k) {
    const Run s = reach("build --quiet --threads 1 --shard " + std::to_string(k) + "/2 --config " + q(cfg) +
                            " --out " + q(dir / "part.pgmap"),
                        "build_shard");
    REQUIRE(s.code == 0);
    CHECK(fs::exists(dir / ("part.shard" + std::to_string(k) + "of2.pgmap")));
  }
  const Run m = reach("merge --json --out " + q(dir / "merged.pgmap") + " " + q(dir / "part.shard1of2.pgmap") + " " +
                          q(dir / "part.shard0of2.pgmap") + " --config " + q(cfg),
                      "merge");
  REQUIRE(m.code == 0);
  const reachability::ReachMap a = reach_app::loadReachMap(dir / "one.pgmap");
  const reachability::ReachMap c = reach_app::loadReachMap(dir / "merged.pgmap");
  CHECK(a.push == c.push);
  CHECK(a.grasp == c.grasp);
  CHECK(a.done == c.done);
  CHECK(a.provenance.robot == "test_arm");
  CHECK(c.provenance.urdf_hash == a.provenance.urdf_hash);

  // a shard alone does not merge into a whole map
  const Run gap = reach("merge --out " + q(dir / "gap.pgmap") + " " + q(dir / "part.shard0of2.pgmap") + " --config " + q(cfg), "merge_gap");
  requireError(gap, "cells are in no shard");

  const Run info = reach("info --json " + q(dir / "merged.pgmap") + " --config " + q(cfg), "info");
  REQUIRE(info.code == 0);
  const json i = json::parse(info.out);
  CHECK(i["grid"] == json({3, 3, 2}));
  CHECK(i["provenance"]["robot"] == "test_arm");
  REQUIRE(i["levels"].size() == 2);
  CHECK(i["levels"][0]["push"].get<long>() + i["levels"][1]["push"].get<long>() == b["push"].get<long>());
  CHECK(i["orientation_push"].size() == 72);
  const Run text = reach("info " + q(dir / "merged.pgmap") + " --config " + q(cfg), "info_text");
  CHECK(text.code == 0);
  CHECK(text.out.find("level") != std::string::npos);
}

TEST_CASE("reach build --ubiquitous writes the all-true map", "[reach][cli]") {
  const fs::path cfg = armConfig("ubiq");
  const fs::path out = cfg.parent_path() / "all.pgmap";
  const Run r = reach("build --ubiquitous --config " + q(cfg) + " --out " + q(out), "ubiq");
  REQUIRE(r.code == 0);
  const reachability::ReachMap m = reach_app::loadReachMap(out);
  CHECK(m.cells() == 18);
  CHECK(std::all_of(m.push.begin(), m.push.end(), [](auto v) { return v == 1; }));
  CHECK(std::all_of(m.grasp.begin(), m.grasp.end(), [](auto v) { return v == 1; }));
  CHECK(m.provenance.robot == "ubiquitous");

  // --publish sends it on PUSHGRASP_REACH_MAP (in-process memq: no listener needed)
  const Run pub = reach("build --ubiquitous --publish --lcm-url memq:// --config " + q(cfg) + " --out " + q(out), "ubiq_pub");
#if PUSHGRASP_HAVE_MESSAGING
  CHECK(pub.code == 0);
#else
  requireError(pub, "--publish");
#endif
}

TEST_CASE("reach: corrupt, truncated, foreign and missing map files are errors", "[reach][cli][errors]") {
  const fs::path cfg = armConfig("corrupt");
  const fs::path dir = cfg.parent_path();
  REQUIRE(reach("build --quiet --config " + q(cfg) + " --out " + q(dir / "good.pgmap"), "corrupt_build").code == 0);
  const std::string bytes = core::readFile(dir / "good.pgmap");
  // corrupt headers: the first byte (magic / LCM sync word) and the bytes of the message type.
  // (A flipped bit inside the bit arrays of an LCM .pgmap is not detectable: it has no checksum.)
  std::string flipped = bytes, garbled = bytes;
  flipped[0] = static_cast<char>(flipped[0] ^ 0x40);
  writeText(dir / "flipped.pgmap", flipped);
  // bytes 47..54: the message fingerprint after the LCM event header and channel name
  for (std::size_t i = 47; i < 55 && i < garbled.size(); ++i) garbled[i] = static_cast<char>(garbled[i] ^ 0x5a);
  writeText(dir / "garbled.pgmap", garbled);
  writeText(dir / "truncated.pgmap", bytes.substr(0, bytes.size() * 2 / 3));
  writeText(dir / "text.pgmap", "hello, I am not a map\n");
  writeText(dir / "empty.pgmap", "");
  for (const std::string f : {"flipped", "garbled", "truncated", "text", "empty", "missing"}) {
    const fs::path p = dir / (f + ".pgmap");
    requireError(reach("info " + q(p) + " --config " + q(cfg), "corrupt_" + f), p.string());
  }
  requireError(reach("merge --out " + q(dir / "m.pgmap") + " " + q(dir / "truncated.pgmap") + " --config " + q(cfg), "corrupt_merge"),
               "truncated.pgmap");
  requireError(reach("verify " + q(dir / "flipped.pgmap") + " --config " + q(cfg), "corrupt_verify"), "flipped.pgmap");
}

TEST_CASE("reach: a bad URDF and a URDF without the chain are errors", "[reach][cli][errors]") {
  const fs::path bad = kTmp / "bad.urdf";
  writeText(bad, "<robot name='broken'><link name='a'/><joint name='j' type='revolute'>");
  const fs::path cfg = testConfig("badurdf", bad.string());
  requireError(reach("build --quiet --config " + q(cfg), "badurdf"), "bad.urdf");
  requireError(reach("fk --joints 0 --config " + q(cfg), "badurdf_fk"), "bad.urdf");
  const fs::path cfg2 = testConfig("nochain", (kSource / "tests/data/test_arm.urdf").string(), "r_hand_dh_frame");
  requireError(reach("build --quiet --config " + q(cfg2), "nochain"), "r_hand_dh_frame");
  const fs::path cfg3 = testConfig("nofile", (kTmp / "no_such.urdf").string());
  requireError(reach("bench-ik --samples 10 --config " + q(cfg3), "nofile"), "no_such.urdf");
}

TEST_CASE("reach bench-ik, bench-build and verify print the JSON keys scripts use", "[reach][cli]") {
  const fs::path cfg = armConfig("bench");
  const Run bi = reach("bench-ik --samples 50 --json --config " + q(cfg), "bench_ik");
  REQUIRE(bi.code == 0);
  const json j = json::parse(bi.out);
  CHECK(j["samples"] == 50);
  REQUIRE(j["solvers"].size() == 3);
  std::vector<std::string> names;
  for (const auto& s : j["solvers"]) {
    names.push_back(s["name"]);
    CHECK(s["success_rate"].get<double>() >= 0);
    CHECK(s["success_rate"].get<double>() <= 1);
    CHECK(s.contains("mean_ms"));
    CHECK(s.contains("median_ms"));
  }
  CHECK(names == std::vector<std::string>{"pushgrasp", "kdl_lma", "kdl_nr_jl"});

  const Run bb = reach("bench-build --json --threads 2 --config " + q(cfg), "bench_build");
  REQUIRE(bb.code == 0);
  const json b = json::parse(bb.out);
  CHECK(b["cells"] == 18);
  CHECK(b["orientations"] == 72);
  CHECK(b["paper_seconds"] == Approx(18420));
  CHECK(b["speedup"].get<double>() == Approx(18420 / b["seconds"].get<double>()));
  CHECK(b["cells_done"] == 18);
  // one shard: a third of the cells, timed against the same part of the paper's time
  const Run bs = reach("bench-build --json --threads 1 --shard 1/3 --config " + q(cfg), "bench_build_shard");
  REQUIRE(bs.code == 0);
  const json s = json::parse(bs.out);
  CHECK(s["cells"] == 18);
  CHECK(s["cells_done"] == 6);
  CHECK(s["shard"] == "1/3");
  CHECK(s["paper_seconds"] == Approx(18420.0 * 6 / 18));
  CHECK(s["speedup"].get<double>() == Approx(s["paper_seconds"].get<double>() / s["seconds"].get<double>()));
  CHECK(s["push"].get<long>() <= b["push"].get<long>());
  requireError(reach("bench-build --shard 3/3 --config " + q(cfg), "bench_build_badshard"), "--shard '3/3'");

  const fs::path map = cfg.parent_path() / "v.pgmap";
  REQUIRE(reach("build --quiet --config " + q(cfg) + " --out " + q(map), "bench_map").code == 0);
  const Run v = reach("verify " + q(map) + " --samples 200 --restarts 20 --json --config " + q(cfg), "verify");
  CHECK((v.code == 0 || v.code == 1));
  const json vj = json::parse(v.out);
  CHECK(vj["checked"] == 200);
  CHECK(vj["agreement"].get<double>() >= 0.9);
  CHECK(v.code == (vj["agreement"].get<double>() >= 0.995 ? 0 : 1));
}

TEST_CASE("a map built for another robot is refused by exec unless --allow-map-mismatch", "[reach][cli][errors][fingerprint]") {
  const fs::path cfg = armConfig("fingerprint_a");
  const fs::path map = kTmp / "fingerprint_a" / "arm.pgmap";
  REQUIRE(reach("build --config " + q(cfg) + " --no-progress --threads 2 --out " + q(map), "fp_build").code == 0);
  const json info = json::parse(reach("info --config " + q(cfg) + " " + q(map) + " --json", "fp_info").out);
  const std::string recorded = info["provenance"]["fingerprint"];
  CHECK(recorded.size() == 16);
  // the same robot: the map passes (the run stops later, at the missing model)
  const std::string task = " run --local --map " + q(map) + " --start 0.03,0.03,0 --goal 0.06,0.06,0";
  const Run same = runApp("exec", "--config " + q(cfg) + task, "fp_same");
  requireError(same, "no model at");
  // another robot (its base moved by 1 cm) on the same table: refused, named, the way out told
  const fs::path other = armConfig("fingerprint_b");
  const fs::path robot_file = other.parent_path() / "robot.yaml";
  std::string robot = core::readFile(robot_file);
  const auto at = robot.find("xyz: [0.045, -0.25, -0.30]");
  REQUIRE(at != std::string::npos);
  robot.replace(at, 26, "xyz: [0.045, -0.26, -0.30]");
  writeText(robot_file, robot);
  const Run refused = runApp("exec", "--config " + q(other) + task, "fp_other");
  requireError(refused, "was built for robot 'test_arm' (fingerprint " + recorded + ")");
  CHECK(refused.err.find("--allow-map-mismatch") != std::string::npos);
  const Run allowed = runApp("exec", "--config " + q(other) + task + " --allow-map-mismatch", "fp_allowed");
  CHECK(allowed.code == 2);
  CHECK(allowed.err.find("warning: ") != std::string::npos);
  CHECK(allowed.err.find("no model at") != std::string::npos);
  // pushgrasp-plan solve the same (the kinematic model: the plan itself runs)
  const std::string solve = " solve --map " + q(map) + " --kinematic-model --start 0.03,0.03,0 --goal 0.06,0.06,0";
  CHECK(runApp("plan", "--config " + q(cfg) + solve, "fp_plan_same").code != 2);
  const Run plan_refused = runApp("plan", solve + " --config " + q(other), "fp_plan_other");
  requireError(plan_refused, "was built for robot 'test_arm' (fingerprint " + recorded + ")");
  const Run plan_allowed = runApp("plan", solve + " --config " + q(other) + " --allow-map-mismatch", "fp_plan_allowed");
  CHECK(plan_allowed.code != 2);
  CHECK(plan_allowed.err.find("warning: ") != std::string::npos);
  // a typo in robot.yaml (reach settings do not change the fingerprint) is refused by plan too
  const fs::path typo = armConfig("fingerprint_c");
  std::string typo_robot = core::readFile(typo.parent_path() / "robot.yaml");
  const auto r_at = typo_robot.find("restarts: 2,");
  REQUIRE(r_at != std::string::npos);
  typo_robot.replace(r_at, 8, "restrats");
  writeText(typo.parent_path() / "robot.yaml", typo_robot);
  requireError(runApp("plan", solve + " --config " + q(typo), "fp_plan_typo"), "robot.reach.restrats: unknown key");
}
