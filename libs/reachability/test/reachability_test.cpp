// Unit tests of libs/reachability: the map layout, the builder on a small test arm (shards merged
// equal a one-shot build, same seed -> same map), merge errors and statistics; the iCub map with
// the URDF's geometry against the hand-measured capsules (a sample of cells).
#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/reachability/builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace pushgrasp;
using namespace pushgrasp::reachability;

namespace {

const std::filesystem::path kSource = PUSHGRASP_SOURCE_DIR;


core::TableConfig smallTable() {
  core::TableConfig t;
  t.size_x_m = 0.09;
  t.size_y_m = 0.09;
  t.max_height_m = 0.06;
  return t;
}

kinematics::Robot testRobot(const core::TableConfig& table) {
  const auto reader = core::ConfigReader::load(kSource / "tests/data/test_arm_robot.yaml");
  return kinematics::makeRobot(reader.child("robot"), core::readFile(kSource / "tests/data/test_arm.urdf"),
                               "test_arm.urdf", table);
}

}  // namespace

TEST_CASE("reach map layout: cells, centres, world points, off the table", "[reachability]") {
  ReachMap m = ReachMap::empty(10, 10, 6, 0.03, Eigen::Vector3d::Zero());
  CHECK(m.cells() == 600);
  CHECK(m.push.size() == 600u * 72u);
  CHECK(m.cellIndex(1, 2, 3) == 1 + 10 * (2 + 10 * 3));
  for (int c = 0; c < m.cells(); ++c) CHECK(m.cellOf(m.cellCenter(c)) == c);
  CHECK(m.cellCenter(0).isApprox(Eigen::Vector3d(0.015, 0.015, 0.015)));
  CHECK(m.cellOf({-0.001, 0.1, 0.01}) == -1);
  CHECK(m.cellOf({0.1, 0.31, 0.01}) == -1);
  CHECK(m.cellOf({0.1, 0.1, 0.181}) == -1);
  CHECK(m.cellOf({0.1, 0.1, -0.001}) == -1);
  m.push[m.entry(m.cellOf({0.1, 0.1, 0.01}), 5)] = 1;
  CHECK(m.pushable({0.1, 0.1, 0.01}, 5));
  CHECK_FALSE(m.pushable({0.1, 0.1, 0.01}, 6));
  CHECK_FALSE(m.pushable({0.5, 0.1, 0.01}, 5));
  CHECK_FALSE(m.graspable({0.1, 0.1, 0.01}, 5));
  CHECK(m.pushCount(m.cellOf({0.1, 0.1, 0.01})) == 1);
  const ReachMap u = ReachMap::ubiquitous(10, 10, 6, 0.03, Eigen::Vector3d::Zero());
  CHECK(u.pushCount(17) == 72);
  CHECK(u.graspCount(599) == 72);
  CHECK(u.graspable({0.29, 0.29, 0.17}, 71));
  CHECK(u.provenance.robot == "ubiquitous");
}

TEST_CASE("emptyMapFor follows the table grid (600 cells for section V-B)", "[reachability]") {
  const ReachMap m = emptyMapFor(core::TableConfig{});
  CHECK(m.nx == 10);
  CHECK(m.ny == 10);
  CHECK(m.nz == 6);
  CHECK(m.cells() == 600);
}

TEST_CASE("build: shards merged equal a one-shot build, and the same seed gives the same map", "[reachability]") {
  const core::TableConfig table = smallTable();
  const kinematics::Robot robot = testRobot(table);
  BuildOptions opt;
  opt.threads = 2;
  opt.progress = false;
  opt.created_utime = 1;
  const ReachMap one = buildReachMap(robot, table, opt);
  CHECK(one.cells() == 18);
  long push = 0, grasp = 0;
  for (auto b : one.push) push += b;
  for (auto b : one.grasp) grasp += b;
  CHECK(push > 0);   // the arm reaches the small table...
  CHECK(grasp > 0);
  CHECK(push < static_cast<long>(one.push.size()));  // ...but not in every orientation
  for (auto d : one.done) CHECK(d == 1);

  opt.threads = 1;
  const ReachMap again = buildReachMap(robot, table, opt);
  CHECK(again.push == one.push);
  CHECK(again.grasp == one.grasp);

  std::vector<ReachMap> shards;
  for (int k = 0; k < 3; ++k) {
    BuildOptions s = opt;
    s.shard_k = k;
    s.shard_n = 3;
    shards.push_back(buildReachMap(robot, table, s));
    for (int c = 0; c < shards.back().cells(); ++c) CHECK(shards.back().done[c] == (c % 3 == k ? 1 : 0));
  }
  const ReachMap merged = mergeMaps({shards[2], shards[0], shards[1]});
  CHECK(merged.push == one.push);
  CHECK(merged.grasp == one.grasp);
  CHECK(merged.done == one.done);
  CHECK(merged.provenance.shard_n == 1);
  CHECK(merged.provenance.urdf_hash == one.provenance.urdf_hash);

  // merge refuses overlaps, gaps and foreign shards
  CHECK_THROWS_AS(mergeMaps({shards[0], shards[0], shards[1], shards[2]}), std::invalid_argument);
  CHECK_THROWS_AS(mergeMaps({shards[0], shards[1]}), std::invalid_argument);
  ReachMap foreign = shards[2];
  foreign.provenance.urdf_hash = "0000000000000000";
  CHECK_THROWS_AS(mergeMaps({shards[0], shards[1], foreign}), std::invalid_argument);
  CHECK_THROWS_AS(mergeMaps({}), std::invalid_argument);

  // every pushable entry really has an IK solution at the cell centre (independent check by FK)
  kinematics::ChainData d(robot.chain);
  std::mt19937_64 rng(3);
  kinematics::IkOptions ik = robot.ik;
  ik.free_angle_rad = robot.reach.free_angle_rad;
  ik.free_axis_G = robot.reach.free_axis_G;
  ik.restarts = 30;
  int checked = 0;
  for (int c = 0; c < one.cells() && checked < 20; ++c)
    for (int o = 0; o < 72 && checked < 20; ++o) {
      if (!one.push[one.entry(c, o)]) continue;
      Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
      X_WG.linear() = core::orientationRotation(o);
      X_WG.translation() = one.cellCenter(c);
      const auto r = kinematics::solveIk(robot.chain, d, robot.X_W_B.inverse() * X_WG, robot.home_seeds, ik, rng);
      CHECK(r.status == kinematics::IkStatus::Solved);
      ++checked;
    }
  CHECK(checked > 0);
}

TEST_CASE("level and orientation statistics, validation", "[reachability]") {
  ReachMap m = ReachMap::empty(2, 2, 2, 0.03, Eigen::Vector3d::Zero());
  std::fill(m.done.begin(), m.done.end(), 1);
  m.push[m.entry(m.cellIndex(1, 1, 1), 3)] = 1;
  m.push[m.entry(m.cellIndex(0, 1, 1), 3)] = 1;
  m.grasp[m.entry(m.cellIndex(0, 0, 0), 70)] = 1;
  const auto levels = levelStats(m);
  REQUIRE(levels.size() == 2);
  CHECK(levels[0].push == 0);
  CHECK(levels[0].grasp == 1);
  CHECK(levels[1].push == 2);
  CHECK(levels[1].push_cells == 2);
  CHECK(levels[1].z_m == Approx(0.045));
  CHECK(orientationPushCounts(m)[3] == 2);
  CHECK(orientationGraspCounts(m)[70] == 1);
  CHECK_NOTHROW(validateMap(m, "m"));
  m.push[0] = 2;
  CHECK_THROWS_AS(validateMap(m, "m"), std::invalid_argument);
  m.push[0] = 0;
  m.grasp.pop_back();
  CHECK_THROWS_AS(validateMap(m, "m"), std::invalid_argument);
}

TEST_CASE("iCub: the map with the URDF's geometry stays within a few percent of the hand-measured capsules' map", "[reachability][icub]") {
  // one cell in 11 of the 600 (shard 0/11: spread over x, y and z) with config/robot.yaml (the
  // URDF's meshes, the finger extras, self-collision) and with config/robots/icub_hand_capsules.yaml
  // (the first version's capsules, no self-collision): the same arm, so the maps must agree within
  // a few percent (measured: -2.9 % push, -3.0 % grasp, as over the whole map)
  const core::Config config = core::loadConfig(kSource / "config/pushgrasp.yaml");
  const kinematics::Robot urdf = kinematics::loadRobot(config.robot_file, config.table);
  const kinematics::Robot capsules = kinematics::loadRobot(kSource / "config/robots/icub_hand_capsules.yaml", config.table);
  REQUIRE(urdf.collision.shapes.size() > capsules.collision.shapes.size());
  BuildOptions opt;
  opt.threads = 2;
  opt.progress = false;
  opt.created_utime = 1;
  opt.shard_n = 11;
  const auto count = [](const std::vector<std::uint8_t>& bits) {
    long n = 0;
    for (auto b : bits) n += b;
    return n;
  };
  const ReachMap a = buildReachMap(urdf, config.table, opt), b = buildReachMap(capsules, config.table, opt);
  const double push_a = double(count(a.push)), push_b = double(count(b.push));
  const double grasp_a = double(count(a.grasp)), grasp_b = double(count(b.grasp));
  INFO("push " << push_a << " / " << push_b << ", grasp " << grasp_a << " / " << grasp_b << " (URDF / capsules)");
  REQUIRE(push_b > 500);
  REQUIRE(grasp_b > 500);
  CHECK(std::abs(push_a / push_b - 1) < 0.05);
  CHECK(std::abs(grasp_a / grasp_b - 1) < 0.05);
}

TEST_CASE("a map records its robot's fingerprint: URDF bytes, robot section, table", "[reachability][fingerprint]") {
  const core::TableConfig table = smallTable();
  const std::string urdf = core::readFile(kSource / "tests/data/test_arm.urdf");
  const std::string yaml = core::readFile(kSource / "tests/data/test_arm_robot.yaml");
  auto fingerprint = [&](const std::string& y, const std::string& u, const core::TableConfig& t) {
    return kinematics::robotFingerprint(y, u, t);
  };
  const std::string base = fingerprint(yaml, urdf, table);
  CHECK(base.size() == 16);
  CHECK(base == kinematics::loadRobot(kSource / "tests/data/test_arm_robot.yaml", table).fingerprint);
  // comments, layout and the reach settings (how a map is searched) do not change the robot
  CHECK(fingerprint("# a comment\n" + yaml + "\n# another\n", urdf, table) == base);
  {
    std::string y = yaml;
    const auto at = y.find("probe_restarts: 10");
    REQUIRE(at != std::string::npos);
    y.replace(at, 18, "probe_restarts: 11");
    CHECK(fingerprint(y, urdf, table) == base);
  }
  // the URDF's bytes, a key of the robot section and the table do
  CHECK(fingerprint(yaml, urdf + "\n<!-- edited -->\n", table) != base);
  {
    std::string y = yaml;
    const auto at = y.find("name: test_arm");
    REQUIRE(at != std::string::npos);
    y.insert(at + 14, "_2");
    CHECK(fingerprint(y, urdf, table) != base);
  }
  core::TableConfig wider = table;
  wider.size_x_m = 0.12;
  CHECK(fingerprint(yaml, urdf, wider) != base);

  // robotMismatch: a map of the configured robot fits, another robot's is named, ubiquitous fits all
  ReachMap map = emptyMapFor(table);
  map.provenance.robot = "test_arm";
  map.provenance.fingerprint = base;
  CHECK(robotMismatch(map, "test_arm", base).empty());
  map.provenance.fingerprint = fingerprint(yaml, urdf, wider);
  const std::string why = robotMismatch(map, "test_arm", base);
  CHECK(why.find("--allow-map-mismatch") != std::string::npos);
  CHECK(why.find(base) != std::string::npos);
  map.provenance.fingerprint.clear();
  CHECK_FALSE(robotMismatch(map, "test_arm", base).empty());
  const ReachMap all = ReachMap::ubiquitous(table.nx(), table.ny(), table.nz(), table.cell_size_m, Eigen::Vector3d::Zero());
  CHECK(robotMismatch(all, "test_arm", base).empty());
}
