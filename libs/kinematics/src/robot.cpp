#include "pushgrasp/kinematics/robot.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>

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
  // project's .venv beside the config folder (a source checkout), then the usual prefixes
  std::vector<fs::path> prefixes;
  for (const char* var : {"PUSHGRASP_VENV", "VIRTUAL_ENV"})
    if (const char* env = std::getenv(var); env && *env) prefixes.emplace_back(env);
  prefixes.push_back(config_dir / ".." / ".venv");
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

Robot makeRobot(const core::ConfigReader& r, const std::string& urdf_text, const std::string& urdf_source,
                const core::TableConfig& table) {
  Robot robot;
  robot.name = r.string("name");
  robot.config_file = r.file();
  robot.urdf_hash = core::hashHex(urdf_text);

  // chain, with the torso locked when asked
  std::map<std::string, double> locked;
  const bool has_torso = r.has("torso");
  const bool lock_torso = (has_torso || r.has("lock_torso")) && r.boolean("lock_torso");
  if (has_torso && lock_torso) {
    for (const auto& j : r.list("torso")) locked[j.string("joint")] = j.number("locked_deg") * kDeg;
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
  const core::ConfigReader col = r.child("collision");
  robot.collision.contact_tolerance_m = col.number("contact_tolerance_m", 0, 0.1);
  robot.collision.clearance_m = col.number("clearance_m", 0, 0.1);
  for (const auto& c : col.list("capsules")) {
    Capsule cap;
    cap.link = c.string("link");
    cap.radius_m = c.number("radius_m", 1e-4, 0.5);
    cap.from_L = vec3(c, "from");
    cap.to_L = vec3(c, "to");
    cap.gripper = c.has("gripper") && c.boolean("gripper");
    robot.collision.capsules.push_back(cap);
  }
  bindCapsules(robot.chain, robot.collision.capsules, r.file().string());

  // IK, path and builder settings
  const core::ConfigReader ik = r.child("ik");
  robot.ik.position_tolerance_m = ik.number("position_tolerance_m", 1e-9, 0.01);
  robot.ik.orientation_tolerance_rad = ik.number("orientation_tolerance_rad", 1e-9, 0.1);
  robot.ik.orientation_weight_m = ik.number("orientation_weight_m", 1e-3, 10);
  robot.ik.max_iterations = ik.integer("max_iterations", 1, 100000);
  robot.ik.restarts = ik.integer("restarts", 0, 100000);
  robot.ik.nlopt_max_evaluations = ik.integer("nlopt_max_evaluations", 1, 100000);
  const std::string method = ik.string("method");
  if (method == "dls") robot.ik.method = IkMethod::Dls;
  else if (method == "nlopt") robot.ik.method = IkMethod::Nlopt;
  else if (method == "dls+nlopt") robot.ik.method = IkMethod::DlsThenNlopt;
  else ik.fail("method", "expected dls, nlopt or dls+nlopt, got '" + method + "'");

  const core::ConfigReader path = r.child("path");
  robot.path.step_m = path.number("step_m", 1e-4, 0.1);
  robot.path.max_joint_step_rad = path.number("max_joint_step_deg", 0.01, 180) * kDeg;
  robot.path.max_iterations = path.integer("max_iterations", 1, 10000);
  if (path.has("nlopt_max_evaluations"))
    robot.path.nlopt_max_evaluations = path.integer("nlopt_max_evaluations", 0, 100000);

  const core::ConfigReader reach = r.child("reach");
  robot.reach.free_angle_rad = reach.number("free_angle_deg", 0, 180) * kDeg;
  robot.reach.free_axis_G = vec3(reach, "free_axis");
  if (robot.reach.free_axis_G.norm() < 1e-9) reach.fail("free_axis", "must not be zero");
  robot.reach.free_axis_G.normalize();
  robot.reach.restarts = reach.integer("restarts", 0, 10000);
  robot.reach.first_seeds = reach.integer("first_seeds", 1, 1000);
  robot.reach.probe_restarts = reach.integer("probe_restarts", 0, 10000);
  robot.reach.path_retries = reach.integer("path_retries", 0, 1000);
  if (reach.has("repair_rounds")) robot.reach.repair_rounds = reach.integer("repair_rounds", 0, 1000);
  if (reach.has("center_rounds")) robot.reach.center_rounds = reach.integer("center_rounds", 0, 1000);
  if (reach.has("pass_restarts")) robot.reach.pass_restarts = reach.integer("pass_restarts", 0, 1000);
  if (reach.has("reverse_paths")) robot.reach.reverse_paths = reach.boolean("reverse_paths");
  if (reach.has("orientation_pass")) robot.reach.orientation_pass = reach.boolean("orientation_pass");
  robot.reach.seed = static_cast<std::uint64_t>(reach.integer("seed", 0, 2147483647));
  robot.reach.lift_height_m = reach.number("lift_height_m", 1e-3, 1.0);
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

  std::ostringstream tab;
  tab.precision(17);
  tab << table.size_x_m << ' ' << table.size_y_m << ' ' << table.thickness_m << ' ' << table.max_height_m
      << ' ' << table.cell_size_m << ' ' << table.push_length_m;
  robot.config_hash = core::hashHex(robot.urdf_hash + "\n" + tab.str());
  return robot;
}

Robot loadRobot(const fs::path& robot_file, const core::TableConfig& table) {
  const core::ConfigReader top = core::ConfigReader::load(robot_file);
  const core::ConfigReader r = top.child("robot");
  const fs::path urdf = resolveUrdf(r.string("urdf"), robot_file.parent_path());
  Robot robot = makeRobot(r, core::readFile(urdf), urdf.string(), table);
  robot.urdf_file = urdf;
  robot.config_hash = core::hashHex(core::readFile(robot_file) + "\n" + robot.config_hash);
  top.checkAllRead();  // a key no loader read (a typo such as restrats:) is refused with its path
  return robot;
}

}  // namespace pushgrasp::kinematics
