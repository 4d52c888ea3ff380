#include "pushgrasp/kinematics/robot.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace pushgrasp::kinematics {
namespace fs = std::filesystem;
namespace {

constexpr double kDeg = M_PI / 180.0;

bool safeName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return s.find("..") == std::string::npos;
}

Eigen::Vector3d vec3(const core::ConfigReader& r, const std::string& key) {
  const auto v = r.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace

fs::path resolveUrdf(const std::string& reference, const fs::path& config_dir) {
  const std::string prefix = "icub-models:";
  if (reference.rfind(prefix, 0) != 0) {
    fs::path p(reference);
    if (p.is_relative()) p = config_dir / p;
    if (!fs::exists(p)) throw std::invalid_argument("URDF '" + reference + "' not found (looked for " + p.string() + ")");
    return fs::absolute(p).lexically_normal();
  }
  const std::string robot = reference.substr(prefix.size());
  if (!safeName(robot)) throw std::invalid_argument("URDF reference '" + reference + "': bad robot name");
  const fs::path rel = fs::path("share") / "iCub" / "robots" / robot / "model.urdf";
  // where Python packages put their data files: the environments named by the environment, the
  // project's .venv beside the config folder or a folder above it (a source checkout: config/ or
  // config/robots/), then the usual prefixes
  std::vector<fs::path> prefixes;
  for (const char* var : {"PUSHGRASP_VENV", "VIRTUAL_ENV"})
    if (const char* env = std::getenv(var); env && *env) prefixes.emplace_back(env);
  const fs::path dir = fs::absolute(config_dir).lexically_normal();
  for (fs::path up = dir.parent_path(); !up.empty(); up = up.parent_path()) {
    prefixes.push_back(up / ".venv");
    if (up == up.root_path()) break;
  }
  if (const char* home = std::getenv("HOME"); home && *home) prefixes.push_back(fs::path(home) / ".local");
  prefixes.emplace_back("/usr/local");
  prefixes.emplace_back("/usr");
  std::string where;
  for (const auto& v : prefixes) {
    std::error_code ec;
    if (fs::is_regular_file(v / rel, ec)) return fs::absolute(v / rel).lexically_normal();
    where.push_back(' ');
    where.append((v / rel).lexically_normal().string());
  }
  throw std::invalid_argument("URDF '" + reference + "': robot '" + robot +
                              "' not found in the icub-models package (looked in" + where +
                              "); run tools/bootstrap, or set PUSHGRASP_VENV to the environment holding icub-models");
}

Eigen::Isometry3d readPose(const core::ConfigReader& r, const std::string& key) {
  const core::ConfigReader p = r.child(key);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = vec3(p, "xyz");
  const auto rpy = p.numbers("rpy_deg", 3);
  X.linear() = core::fixedXYZ({rpy[0] * kDeg, rpy[1] * kDeg, rpy[2] * kDeg});
  return X;
}

namespace {
// optional settings: the documented default when the key is absent
double numberOr(const core::ConfigReader& r, const std::string& key, double def, double lo, double hi) {
  return r.has(key) ? r.number(key, lo, hi) : def;
}
int integerOr(const core::ConfigReader& r, const std::string& key, int def, int lo, int hi) {
  return r.has(key) ? r.integer(key, lo, hi) : def;
}
bool booleanOr(const core::ConfigReader& r, const std::string& key, bool def) {
  return r.has(key) ? r.boolean(key) : def;
}
std::string tableText(const core::TableConfig& table) {
  std::ostringstream tab;
  tab.precision(17);
  tab << table.size_x_m << ' ' << table.size_y_m << ' ' << table.thickness_m << ' ' << table.max_height_m
      << ' ' << table.cell_size_m << ' ' << table.push_length_m;
  return tab.str();
}
core::ConfigReader childOrEmpty(const core::ConfigReader& r, const std::string& key) {
  if (r.has(key)) return r.child(key);
  return core::ConfigReader::parse("{}", r.file().string() + " (" + (r.prefix().empty() ? key : r.prefix() + "." + key) + ")");
}
}  // namespace

Robot makeRobot(const core::ConfigReader& r, const std::string& urdf_text, const std::string& urdf_source,
                const core::TableConfig& table) {
  Robot robot;
  robot.name = r.string("name");
  robot.config_file = r.file();
  robot.urdf_hash = core::hashHex(urdf_text);

  // chain, with the torso locked when asked
  std::map<std::string, double> locked;
  if (r.has("torso") && booleanOr(r, "lock_torso", false)) {
    for (const auto& j : r.list("torso")) locked[j.string("joint")] = j.number("locked_deg") * kDeg;
  } else if (r.has("lock_torso")) {
    r.boolean("lock_torso");
  }
  robot.chain = parseChain(urdf_text, r.string("base_link"), r.string("tip_link"), locked, urdf_source);
  robot.chain.X_tip_tool = readPose(r, "tool");
  // the reach bound ends at the tool origin, not at the tip link: a tool point off the tip link
  // (the fingertip pads) is farther from the last joint
  robot.chain.reach_bound_m += (robot.chain.X_last_tip * robot.chain.X_tip_tool).translation().norm() -
                               robot.chain.X_last_tip.translation().norm();

  // base pose in W and the table top box
  robot.X_W_B = readPose(r, "base_in_table");
  robot.collision.X_W_B = robot.X_W_B;
  robot.collision.table.min_W = Eigen::Vector3d(0, 0, -table.thickness_m);
  robot.collision.table.max_W = Eigen::Vector3d(table.size_x_m, table.size_y_m, 0);

  // collision geometry: the URDF's <collision> elements, then config's extra capsules
  const core::ConfigReader col = childOrEmpty(r, "collision");
  robot.collision.contact_tolerance_m = numberOr(col, "contact_tolerance_m", 0.003, 0, 0.1);
  robot.collision.clearance_m = numberOr(col, "clearance_m", 0.0, 0, 0.1);
  const bool none = booleanOr(col, "none", false);
  const bool from_urdf = booleanOr(col, "urdf", true);
  const int pieces = integerOr(col, "fit_pieces", 2, 1, 8);
  // gripper links: may press into the table by contact_tolerance_m (default: the links rigidly
  // attached to the last moving joint, the hand)
  std::set<int> gripper;
  if (col.has("gripper_links")) {
    for (const auto& name : col.strings("gripper_links")) {
      const int li = robot.chain.linkIndex(name);
      if (li < 0) col.fail("gripper_links", "'" + name + "' is not a link of the chain " + robot.chain.base_link + " -> " + robot.chain.tip_link);
      gripper.insert(li);
    }
  } else {
    for (std::size_t i = 0; i < robot.chain.links.size(); ++i)
      if (robot.chain.links[i].joint == robot.chain.dof() - 1) gripper.insert(static_cast<int>(i));
  }
  GeometryOptions geo;
  geo.urdf_file = urdf_source;
  if (r.has("package_paths"))
    for (const auto& d : r.strings("package_paths")) {
      fs::path p(d);
      geo.package_paths.push_back(p.is_relative() ? r.file().parent_path() / p : p);
    }
  if (from_urdf && !none) {
    robot.collision.shapes = readCollisionShapes(urdf_text, robot.chain, geo, urdf_source);
    for (auto& s : robot.collision.shapes) s.gripper = gripper.count(s.link_index) > 0;
  }
  if (col.has("extra")) {
    const auto extra = col.list("extra");
    for (std::size_t i = 0; i < extra.size(); ++i) {
      const auto& c = extra[i];
      LinkShape s;
      s.kind = ShapeKind::Capsule;
      s.source = ShapeSource::Extra;
      s.link = c.string("link");
      s.link_index = robot.chain.linkIndex(s.link);
      if (s.link_index < 0)
        c.fail("link", "'" + s.link + "' is not a link of the chain " + robot.chain.base_link + " -> " + robot.chain.tip_link);
      s.urdf_link = s.link;
      const double radius = c.number("radius_m", 1e-4, 0.5);
      const Eigen::Vector3d a = vec3(c, "from"), b = vec3(c, "to");
      // the capsule's own frame: origin at the segment's middle, z along it
      const double length = (b - a).norm();
      s.size = Eigen::Vector3d(radius, length, 0);
      s.X_L_S.translation() = 0.5 * (a + b);
      if (length > 1e-12)
        s.X_L_S.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a) / length).toRotationMatrix();
      s.gripper = c.has("gripper") ? c.boolean("gripper") : gripper.count(s.link_index) > 0;
      robot.collision.shapes.push_back(s);
    }
  }
  if (robot.collision.shapes.empty() && !none)
    col.fail("extra", "the chain " + robot.chain.base_link + " -> " + robot.chain.tip_link + " of " + urdf_source +
                          " has no collision geometry (no <collision> in its links" +
                          (from_urdf ? std::string() : std::string(", collision.urdf is false")) +
                          " and no collision.extra): the map would ignore the table; say collision.none: true to build it anyway");
  buildBroadPhase(robot.collision, pieces);

  // self-collision: non-adjacent link pairs that touch in some but not all postures of a sample
  robot.collision.self_collision = booleanOr(col, "self_collision", true);
  const int samples = integerOr(col, "self_samples", 2000, 0, 1000000);
  std::vector<std::pair<std::string, std::string>> srdf_pairs;
  if (r.has("srdf")) {
    robot.srdf_file = r.path("srdf");
    srdf_pairs = readSrdfDisabledPairs(robot.srdf_file);
  }
  computeSelfCollisionPairs(robot.chain, robot.collision, robot.collision.self_collision ? samples : 0, 1, srdf_pairs);

  // IK, path and builder settings (every key optional: the defaults below are documented in
  // config/robot.yaml and libs/kinematics/README.md)
  const core::ConfigReader ik = childOrEmpty(r, "ik");
  robot.ik.position_tolerance_m = numberOr(ik, "position_tolerance_m", 1e-5, 1e-9, 0.01);
  robot.ik.orientation_tolerance_rad = numberOr(ik, "orientation_tolerance_rad", 1e-5, 1e-9, 0.1);
  robot.ik.orientation_weight_m = numberOr(ik, "orientation_weight_m", 0.2, 1e-3, 10);
  robot.ik.max_iterations = integerOr(ik, "max_iterations", 60, 1, 100000);
  robot.ik.restarts = integerOr(ik, "restarts", 20, 0, 100000);
  robot.ik.nlopt_max_evaluations = integerOr(ik, "nlopt_max_evaluations", 150, 1, 100000);
  const std::string method = ik.has("method") ? ik.string("method") : "dls+nlopt";
  if (method == "dls") robot.ik.method = IkMethod::Dls;
  else if (method == "nlopt") robot.ik.method = IkMethod::Nlopt;
  else if (method == "dls+nlopt") robot.ik.method = IkMethod::DlsThenNlopt;
  else ik.fail("method", "expected dls, nlopt or dls+nlopt, got '" + method + "'");

  const core::ConfigReader path = childOrEmpty(r, "path");
  robot.path.step_m = numberOr(path, "step_m", 0.005, 1e-4, 0.1);
  robot.path.max_joint_step_rad = numberOr(path, "max_joint_step_deg", 10, 0.01, 180) * kDeg;
  robot.path.max_iterations = integerOr(path, "max_iterations", 30, 1, 10000);
  robot.path.nlopt_max_evaluations = integerOr(path, "nlopt_max_evaluations", 40, 0, 100000);

  const core::ConfigReader reach = childOrEmpty(r, "reach");
  robot.reach.free_angle_rad = numberOr(reach, "free_angle_deg", 30, 0, 180) * kDeg;
  if (reach.has("free_axis")) {
    robot.reach.free_axis_G = vec3(reach, "free_axis");
    if (robot.reach.free_axis_G.norm() < 1e-9) reach.fail("free_axis", "must not be zero");
    robot.reach.free_axis_G.normalize();
  }
  robot.reach.restarts = integerOr(reach, "restarts", 1, 0, 10000);
  robot.reach.first_seeds = integerOr(reach, "first_seeds", 2, 1, 1000);
  robot.reach.probe_restarts = integerOr(reach, "probe_restarts", 20, 0, 10000);
  robot.reach.path_retries = integerOr(reach, "path_retries", 12, 0, 1000);
  robot.reach.repair_rounds = integerOr(reach, "repair_rounds", 6, 0, 1000);
  robot.reach.center_rounds = integerOr(reach, "center_rounds", 3, 0, 1000);
  robot.reach.pass_restarts = integerOr(reach, "pass_restarts", 2, 0, 1000);
  robot.reach.reverse_paths = booleanOr(reach, "reverse_paths", true);
  robot.reach.orientation_pass = booleanOr(reach, "orientation_pass", true);
  robot.reach.seed = reach.has("seed") ? reach.seed("seed") : 1;
  robot.reach.lift_height_m = numberOr(reach, "lift_height_m", 0.03, 1e-3, 1.0);
  robot.reach.push_length_m = table.push_length_m;
  robot.path.length_m = table.push_length_m;

  // IK seeds: mid-limits, then any configured postures
  robot.home_seeds.push_back(robot.chain.midLimits());
  if (r.has("seeds")) {
    const auto names = robot.chain.jointNames();
    for (const auto& s : r.list("seeds")) {
      const auto deg = s.numbers("joints_deg", names.size());
      Eigen::VectorXd q(names.size());
      for (std::size_t i = 0; i < names.size(); ++i) q[i] = deg[i] * kDeg;
      q = q.cwiseMax(robot.chain.lowerLimits()).cwiseMin(robot.chain.upperLimits());
      robot.home_seeds.push_back(q);
    }
  }

  robot.config_hash = core::hashHex(robot.urdf_hash + "\n" + tableText(table));
  return robot;
}

namespace {
// one line per node, independent of the file's layout (block or flow style, comments, quoting)
void canonical(const YAML::Node& n, std::string& out, const char* skip) {
  if (n.IsMap()) {
    out += '{';
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (skip && k == skip) continue;
      out += std::to_string(k.size()) + ':' + k + '=';
      canonical(kv.second, out, nullptr);
      out += ';';
    }
    out += '}';
  } else if (n.IsSequence()) {
    out += '[';
    for (const auto& e : n) {
      canonical(e, out, nullptr);
      out += ';';
    }
    out += ']';
  } else if (n.IsScalar()) {
    out += std::to_string(n.Scalar().size()) + '"' + n.Scalar();
  } else {
    out += '~';
  }
}
}  // namespace

std::string robotFingerprint(const std::string& robot_yaml, const std::string& urdf_text, const core::TableConfig& table) {
  YAML::Node robot;
  try {
    robot = YAML::Load(robot_yaml)["robot"];
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("robot.yaml: not YAML (") + e.what() + ")");
  }
  if (!robot.IsMap()) throw std::invalid_argument("robot.yaml: no `robot` map");
  std::string section;
  canonical(robot, section, "reach");  // reach: how a map is searched, not which robot it is for
  return core::hashHex("urdf " + core::hashHex(urdf_text) + "\nrobot " + section + "\ntable " + tableText(table));
}

Robot loadRobot(const fs::path& robot_file, const core::TableConfig& table) {
  const core::ConfigReader top = core::ConfigReader::load(robot_file);
  const core::ConfigReader r = top.child("robot");
  const fs::path urdf = resolveUrdf(r.string("urdf"), robot_file.parent_path());
  const std::string urdf_text = core::readFile(urdf);
  Robot robot = makeRobot(r, urdf_text, urdf.string(), table);
  robot.urdf_file = urdf;
  const std::string yaml = core::readFile(robot_file);
  robot.config_hash = core::hashHex(yaml + "\n" + robot.config_hash);
  robot.fingerprint = robotFingerprint(yaml, urdf_text, table);
  top.checkAllRead();  // a key no loader read (a typo such as restrats:) is refused with its path
  return robot;
}

}  // namespace pushgrasp::kinematics
