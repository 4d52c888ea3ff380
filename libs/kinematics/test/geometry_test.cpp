// Unit tests of the URDF collision geometry: meshes, primitives, package:// resolution, fitted
// capsules enclosing their shapes, GJK against an independent distance, self-collision pairs,
// SRDF, and the refusals (missing or unreadable mesh, no geometry at all).
#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/kinematics/collision.hpp"
#include "pushgrasp/kinematics/geometry.hpp"
#include "pushgrasp/kinematics/ik.hpp"
#include "pushgrasp/kinematics/robot.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

using namespace pushgrasp;
using namespace pushgrasp::kinematics;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = PUSHGRASP_SOURCE_DIR;

const Robot& icub() {
  static const Robot r = loadRobot(kSource / "config/robot.yaml", core::TableConfig{});
  return r;
}

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// some capsule of `shape` holds the point p (link frame)
bool enclosed(const CollisionModel& cm, int shape, const Eigen::Vector3d& p_L) {
  const auto [first, last] = cm.shape_capsules[static_cast<std::size_t>(shape)];
  for (int k = first; k < last; ++k) {
    const Capsule& c = cm.capsules[static_cast<std::size_t>(k)];
    if (pointSegmentDistance(p_L, c.from_L, c.to_L) <= c.radius_m + 1e-9) return true;
  }
  return false;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) : path(fs::temp_directory_path() / ("pushgrasp_geom_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// a 4 x 2 x 1 cm box as a Wavefront OBJ, offset 1 cm along x
const char* kObj =
    "v 0.01 -0.01 -0.005\nv 0.05 -0.01 -0.005\nv 0.05 0.01 -0.005\nv 0.01 0.01 -0.005\n"
    "v 0.01 -0.01 0.005\nv 0.05 -0.01 0.005\nv 0.05 0.01 0.005\nv 0.01 0.01 0.005\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

// a two-link arm on a column: shoulder (y), elbow (y), a fixed hand below the tip; every kind
std::string foldArmUrdf(const std::string& mesh_uri) {
  return R"(<robot name="fold_arm">
  <link name="base"><collision><origin xyz="0 0 0.2"/><geometry><box size="0.1 0.1 0.4"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0.125 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.25"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0.1 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision></link>
  <link name="tool"/>
  <link name="palm"><collision><geometry><mesh filename=")" + mesh_uri + R"("/></geometry></collision>
                    <collision><origin xyz="0.05 0 0"/><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.25 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="fixed"><parent link="fore"/><child link="tool"/><origin xyz="0.2 0 0"/></joint>
  <joint name="palm_fixed" type="fixed"><parent link="tool"/><child link="palm"/><origin xyz="0 0 0"/></joint>
</robot>)";
}

std::string foldArmSection(const std::string& extra = "") {
  return "robot:\n  name: fold_arm\n  urdf: fold_arm.urdf\n  base_link: base\n  tip_link: tool\n"
         "  base_in_table: {xyz: [-1.0, -1.0, 0.0], rpy_deg: [0, 0, 0]}\n"
         "  tool: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}\n" +
         extra;
}

Robot foldArm(const TempDir& dir, const std::string& extra) {
  const core::ConfigReader top = core::ConfigReader::parse(foldArmSection(extra), (dir.path / "robot.yaml").string());
  return makeRobot(top.child("robot"), foldArmUrdf("package://fold_pkg/meshes/palm.obj"),
                   (dir.path / "fold_arm.urdf").string(), core::TableConfig{});
}

bool selfHit(const Robot& r, double shoulder, double elbow) {
  ChainData d(r.chain);
  Eigen::VectorXd q(2);
  q << shoulder, elbow;
  forwardKinematics(r.chain, d, q);
  return firstSelfCollision(r.chain, d, r.collision) >= 0;
}

}  // namespace

TEST_CASE("iCub: every link's URDF mesh is read, placed as the URDF says and enclosed by its capsules", "[kinematics][geometry]") {
  const Robot& r = icub();
  const CollisionModel& cm = r.collision;
  int meshes = 0, extras = 0;
  for (std::size_t i = 0; i < cm.shapes.size(); ++i) {
    const LinkShape& s = cm.shapes[i];
    if (s.source == ShapeSource::Extra) {
      ++extras;
      continue;
    }
    REQUIRE(s.kind == ShapeKind::Mesh);
    ++meshes;
    CHECK(fs::exists(s.mesh_file));
    CHECK(s.uri.rfind("package://iCub/", 0) == 0);
    REQUIRE(!s.vertices_S.empty());
    // every vertex and points inside every triangle are held by the shape's fitted capsules
    for (const auto& v : s.vertices_S) CHECK(enclosed(cm, static_cast<int>(i), s.X_L_S * v));
    for (const auto& t : s.triangles) {
      const Eigen::Vector3d c = (s.vertices_S[t[0]] + s.vertices_S[t[1]] + s.vertices_S[t[2]]) / 3.0;
      const Eigen::Vector3d m = 0.5 * (s.vertices_S[t[0]] + s.vertices_S[t[1]]);
      CHECK(enclosed(cm, static_cast<int>(i), s.X_L_S * c));
      CHECK(enclosed(cm, static_cast<int>(i), s.X_L_S * m));
    }
  }
  CHECK(meshes == 8);  // root_link, torso_1, chest, r_shoulder_1, r_shoulder_2, r_upper_arm, r_forearm, r_hand
  CHECK(extras == 2);  // the fingers
  // the palm mesh in T = r_hand_dh_frame, as measured by hand (libs/kinematics/README.md):
  // x_T -0.0625 .. 0.0065, y_T -0.012 .. 0.053, z_T -0.028 .. -0.004
  const int hand = r.chain.linkIndex("r_hand"), tip = r.chain.linkIndex("r_hand_dh_frame");
  ChainData d(r.chain);
  forwardKinematics(r.chain, d, r.chain.midLimits());
  const Eigen::Isometry3d X_T_L = linkPose(r.chain, d, tip).inverse() * linkPose(r.chain, d, hand);
  const auto shapes = cm.shapesOf(hand);
  REQUIRE(shapes.size() == 1);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : shapes[0]->vertices_S) {
    const Eigen::Vector3d p = X_T_L * shapes[0]->X_L_S * v;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  CHECK(lo.x() == Approx(-0.0625).margin(0.002));
  CHECK(hi.x() == Approx(0.0065).margin(0.002));
  CHECK(lo.y() == Approx(-0.012).margin(0.002));
  CHECK(hi.y() == Approx(0.053).margin(0.002));
  CHECK(lo.z() == Approx(-0.028).margin(0.002));
  CHECK(hi.z() == Approx(-0.004).margin(0.002));
  CHECK(shapes[0]->gripper);
}

TEST_CASE("fitted capsules enclose random point clouds, split capsules enclose their mesh's surface", "[kinematics][geometry]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 20; ++k) {
    std::vector<Eigen::Vector3d> pts;
    const Eigen::Vector3d scale(0.1 * (1 + k % 3), 0.03, 0.02 * (1 + k % 2));
    for (int i = 0; i < 60; ++i) pts.push_back(Eigen::Vector3d(n(rng), n(rng), n(rng)).cwiseProduct(scale));
    const CapsuleFit c = fitCapsule(pts);
    for (const auto& p : pts) CHECK(pointSegmentDistance(p, c.from, c.to) <= c.radius_m + 1e-9);
  }
  // a tapering box-like mesh split in three: every point of every triangle lies in some piece
  LinkShape s;
  s.kind = ShapeKind::Mesh;
  s.vertices_S = {{0, -0.04, -0.03}, {0, 0.04, -0.03}, {0, 0.04, 0.03}, {0, -0.04, 0.03},
                  {0.2, -0.015, -0.01}, {0.2, 0.015, -0.01}, {0.2, 0.015, 0.01}, {0.2, -0.015, 0.01}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 6, 5}, {4, 7, 6}, {0, 4, 5}, {0, 5, 1},
                 {1, 5, 6}, {1, 6, 2}, {2, 6, 7}, {2, 7, 3}, {3, 7, 4}, {3, 4, 0}};
  const auto pieces = enclosingCapsules(s, 3);
  CHECK(pieces.size() == 3);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& t : s.triangles)
    for (int i = 0; i < 50; ++i) {
      double a = u(rng), b = u(rng);
      if (a + b > 1) {
        a = 1 - a;
        b = 1 - b;
      }
      const Eigen::Vector3d p = s.vertices_S[t[0]] + a * (s.vertices_S[t[1]] - s.vertices_S[t[0]]) +
                                b * (s.vertices_S[t[2]] - s.vertices_S[t[0]]);
      bool in = false;
      for (const auto& c : pieces) in = in || pointSegmentDistance(p, c.from, c.to) <= c.radius_m + 1e-9;
      CHECK(in);
    }
  double split = 0, one = 0;
  for (const auto& c : pieces) split += c.radius_m * c.radius_m * ((c.to - c.from).norm() + 4.0 / 3 * c.radius_m);
  const CapsuleFit f = fitCapsule(s.vertices_S);
  one = f.radius_m * f.radius_m * ((f.to - f.from).norm() + 4.0 / 3 * f.radius_m);
  CHECK(split < one);
}

TEST_CASE("GJK agrees with the segment-box distance for capsules against the table", "[kinematics][geometry]") {
  Box table;
  table.min_W = {0, 0, -0.03};
  table.max_W = {0.3, 0.3, 0};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.4), ur(0.005, 0.05);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng) * 0.3), b(u(rng), u(rng), u(rng) * 0.3);
    const double r = ur(rng);
    const double dist = segmentBoxDistance(a, b, table);
    if (std::abs(dist - r) < 1e-6) continue;  // touching: either answer
    const bool gjk = convexIntersect(
        [&](const Eigen::Vector3d& d) { return Eigen::Vector3d((d.dot(b - a) > 0 ? b : a) + r * d.normalized()); },
        [&](const Eigen::Vector3d& d) {
          return Eigen::Vector3d(d.x() >= 0 ? 0.3 : 0, d.y() >= 0 ? 0.3 : 0, d.z() >= 0 ? 0 : -0.03);
        });
    CHECK(gjk == (dist < r));
    hits += gjk;
  }
  CHECK(hits > 200);
  CHECK(hits < 1800);
}

TEST_CASE("package:// resolution: robot.package_paths, ROS_PACKAGE_PATH, the folders above the URDF", "[kinematics][geometry]") {
  TempDir dir("pkg");
  write(dir.path / "share/fold_pkg/meshes/palm.obj", kObj);
  write(dir.path / "ros/other_pkg/meshes/palm.obj", kObj);
  write(dir.path / "share/fold_pkg/urdf/arm.urdf", "<robot/>");
  GeometryOptions o;
  o.use_ros_package_path = false;
  o.package_paths = {dir.path / "share"};
  CHECK(resolveMeshUri("package://fold_pkg/meshes/palm.obj", o) == dir.path / "share/fold_pkg/meshes/palm.obj");
  // a folder that is the package itself
  o.package_paths = {dir.path / "share/fold_pkg"};
  CHECK(resolveMeshUri("package://fold_pkg/meshes/palm.obj", o) == dir.path / "share/fold_pkg/meshes/palm.obj");
  // $ROS_PACKAGE_PATH
  o.package_paths.clear();
  o.use_ros_package_path = true;
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (dir.path / "ros").string()).c_str(), 1);
  CHECK(resolveMeshUri("package://other_pkg/meshes/palm.obj", o) == dir.path / "ros/other_pkg/meshes/palm.obj");
  ::unsetenv("ROS_PACKAGE_PATH");
  // the URDF inside its package (as icub-models' share/iCub)
  o.urdf_file = dir.path / "share/fold_pkg/urdf/arm.urdf";
  CHECK(resolveMeshUri("package://fold_pkg/meshes/palm.obj", o) == dir.path / "share/fold_pkg/meshes/palm.obj");
  // relative and file:// paths are relative to the URDF's folder
  CHECK(resolveMeshUri("../meshes/palm.obj", o) == dir.path / "share/fold_pkg/meshes/palm.obj");
  CHECK(resolveMeshUri("file://" + (dir.path / "ros/other_pkg/meshes/palm.obj").string(), o) ==
        dir.path / "ros/other_pkg/meshes/palm.obj");
  // an unknown package names the URI
  try {
    resolveMeshUri("package://nope_pkg/meshes/palm.obj", o);
    FAIL("no throw");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("package://nope_pkg/meshes/palm.obj") != std::string::npos);
  }
  CHECK_THROWS_AS(resolveMeshUri("package://fold_pkg", o), std::invalid_argument);
}

TEST_CASE("fold arm: box, cylinder, sphere and a package:// mesh below the tip, self-collision of a folded posture", "[kinematics][geometry][self]") {
  TempDir dir("fold");
  write(dir.path / "pkgs/fold_pkg/meshes/palm.obj", kObj);
  const Robot r = foldArm(dir, "  package_paths: [pkgs]\n  collision: {self_samples: 2000}\n");
  const CollisionModel& cm = r.collision;
  REQUIRE(cm.shapes.size() == 5);
  CHECK(cm.shapes[0].kind == ShapeKind::Box);
  CHECK(cm.shapes[0].source == ShapeSource::UrdfPrimitive);
  CHECK(cm.shapes[1].kind == ShapeKind::Cylinder);
  CHECK(cm.shapes[3].kind == ShapeKind::Mesh);
  CHECK(cm.shapes[3].source == ShapeSource::UrdfMesh);
  CHECK(cm.shapes[3].link == "tool");  // palm is fixed below the tip: it moves with the tip link
  CHECK(cm.shapes[3].urdf_link == "palm");
  CHECK(cm.shapes[3].vertices_S.size() == 8);
  CHECK(cm.shapes[3].gripper);  // after the last moving joint: the hand
  CHECK(cm.shapes[4].kind == ShapeKind::Sphere);
  CHECK(!cm.shapes[0].gripper);
  for (std::size_t i = 0; i < cm.shapes.size(); ++i)
    for (const auto& v : cm.shapes[i].vertices_S) CHECK(enclosed(cm, static_cast<int>(i), cm.shapes[i].X_L_S * v));
  // pairs: base-upper adjacent, upper-fore adjacent, fore-tool adjacent (same body), base-fore and
  // base-tool checked (the hand folds back into the column), upper-tool checked or never
  auto reason = [&](const std::string& a, const std::string& b) {
    for (const auto& p : cm.pairs)
      if (r.chain.links[p.a].name == a && r.chain.links[p.b].name == b) return p.reason;
    FAIL("no pair " << a << " " << b);
    return PairReason::Checked;
  };
  CHECK(reason("base", "upper") == PairReason::Adjacent);
  CHECK(reason("upper", "fore") == PairReason::Adjacent);
  CHECK(reason("base", "tool") == PairReason::Checked);
  // folded: upper level, elbow folded back 2.5 rad, the hand's sphere in the column; 2.0 rad: free
  CHECK(selfHit(r, 0.0, 2.5));
  CHECK(!selfHit(r, 0.0, 2.0));
  CHECK(!selfHit(r, 0.0, 0.0));
  ChainData d(r.chain);
  forwardKinematics(r.chain, d, Eigen::Vector2d(0.0, 2.5));
  CHECK(inCollision(r.chain, d, cm));
  CHECK(firstCollision(r.chain, d, cm) == -1);  // not the table: the table is far away
  // an SRDF that disables the pair: honoured and reported
  write(dir.path / "fold_arm.srdf",
        "<robot name='fold_arm'><disable_collisions link1='tool' link2='base' reason='User'/></robot>");
  const Robot s = foldArm(dir, "  package_paths: [pkgs]\n  srdf: fold_arm.srdf\n");
  CHECK(!selfHit(s, 0.0, 2.5));
  bool srdf = false;
  for (const auto& p : s.collision.pairs) srdf = srdf || p.reason == PairReason::Srdf;
  CHECK(srdf);
  // self_collision: false turns the check off
  CHECK(!selfHit(foldArm(dir, "  package_paths: [pkgs]\n  collision: {self_collision: false}\n"), 0.0, 2.5));
}

TEST_CASE("refusals: a missing or unreadable mesh names the file, no geometry unless collision.none", "[kinematics][geometry][errors]") {
  TempDir dir("refuse");
  auto message = [&](const std::string& extra, const std::string& urdf) {
    try {
      const core::ConfigReader top = core::ConfigReader::parse(foldArmSection(extra), (dir.path / "robot.yaml").string());
      makeRobot(top.child("robot"), urdf, (dir.path / "fold_arm.urdf").string(), core::TableConfig{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // the package exists, the mesh file does not
  fs::create_directories(dir.path / "pkgs/fold_pkg/meshes");
  std::string m = message("  package_paths: [pkgs]\n", foldArmUrdf("package://fold_pkg/meshes/palm.obj"));
  CHECK(m.find("palm.obj") != std::string::npos);
  CHECK(m.find("palm") != std::string::npos);
  // a file that is not a mesh
  write(dir.path / "pkgs/fold_pkg/meshes/palm.stl", "solid garbage\nthis is not a mesh\n");
  m = message("  package_paths: [pkgs]\n", foldArmUrdf("package://fold_pkg/meshes/palm.stl"));
  CHECK(m.find((dir.path / "pkgs/fold_pkg/meshes/palm.stl").string()) != std::string::npos);
  // no <collision> at all and no extra: refused, unless collision.none: true
  const std::string bare = core::readFile(kSource / "tests/data/test_arm.urdf");
  const std::string section = "robot:\n  name: t\n  urdf: x.urdf\n  base_link: base\n  tip_link: tool\n"
                              "  base_in_table: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}\n  tool: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}\n";
  auto make = [&](const std::string& extra) {
    const core::ConfigReader top = core::ConfigReader::parse(section + extra, "robot.yaml");
    return makeRobot(top.child("robot"), bare, "test_arm.urdf", core::TableConfig{});
  };
  try {
    make("");
    FAIL("a chain without collision geometry was accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("no collision geometry") != std::string::npos);
    CHECK(std::string(e.what()).find("collision.none") != std::string::npos);
  }
  const Robot none = make("  collision: {none: true}\n");
  CHECK(none.collision.shapes.empty());
  // the defaults: a robot section of the six required keys has every setting
  CHECK(none.ik.restarts == 20);
  CHECK(none.reach.path_retries == 12);
  CHECK(none.collision.contact_tolerance_m == Approx(0.003));
}

TEST_CASE("keepShapes: the kept shapes keep their capsules, pairs and spheres, renumbered", "[kinematics][geometry]") {
  CollisionModel cm = icub().collision;
  const std::size_t n = cm.shapes.size();
  REQUIRE(n > 3);
  REQUIRE(!cm.checked_shape_pairs.empty());
  // a capsule without a shape (as the executor adds the gripper's pads) stays
  Capsule pad = cm.capsules.front();
  pad.shape = -1;
  cm.capsules.push_back(pad);
  const CollisionModel before = cm;
  std::vector<bool> keep(n, true);
  const auto [drop_a, drop_b] = before.checked_shape_pairs.front();
  keep[static_cast<std::size_t>(drop_a)] = false;  // a shape of a checked pair goes
  keepShapes(cm, keep);
  REQUIRE(cm.shapes.size() == n - 1);
  REQUIRE(cm.shape_capsules.size() == n - 1);
  REQUIRE(cm.shape_sphere_L.size() == n - 1);
  const auto [a0, a1] = before.shape_capsules[static_cast<std::size_t>(drop_a)];
  CHECK(cm.capsules.size() == before.capsules.size() - static_cast<std::size_t>(a1 - a0));
  CHECK(cm.capsules.back().shape == -1);
  std::size_t pairs_left = 0;
  for (const auto& [a, b] : before.checked_shape_pairs) pairs_left += a != drop_a && b != drop_a;
  CHECK(cm.checked_shape_pairs.size() == pairs_left);
  for (std::size_t i = 0, j = 0; i < n; ++i) {
    if (!keep[i]) continue;
    CHECK(cm.shapes[j].urdf_link == before.shapes[i].urdf_link);
    CHECK(cm.shape_sphere_L[j] == before.shape_sphere_L[i]);
    const auto [f, l] = cm.shape_capsules[j];
    const auto [bf, bl] = before.shape_capsules[i];
    REQUIRE(l - f == bl - bf);
    for (int k = 0; k < l - f; ++k) {
      CHECK(cm.capsules[static_cast<std::size_t>(f + k)].shape == static_cast<int>(j));
      CHECK(cm.capsules[static_cast<std::size_t>(f + k)].to_L == before.capsules[static_cast<std::size_t>(bf + k)].to_L);
    }
    ++j;
  }
  (void)drop_b;
  CHECK_THROWS_AS(keepShapes(cm, std::vector<bool>(1, true)), std::invalid_argument);
}
