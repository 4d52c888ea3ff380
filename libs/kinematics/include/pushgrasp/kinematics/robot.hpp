#pragma once
// The robot section of the configuration (config/robot.yaml): which URDF, which chain, the tool
// frame G1 of the paper (table III: thumb +X, arm continuation +Y, tip -Y) on the URDF's hand,
// the robot base pose in the table frame W, collision capsules, IK and path settings.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/chain.hpp"
#include "pushgrasp/kinematics/collision.hpp"
#include "pushgrasp/kinematics/geometry.hpp"
#include "pushgrasp/kinematics/ik.hpp"
#include "pushgrasp/kinematics/path.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pushgrasp::kinematics {

/// Settings of the reach map builder (section V-B), read from robot.yaml's `reach` section.
struct ReachSettings {
  double free_angle_rad = 30.0 * M_PI / 180.0;  // tolerance about the tool's push axis
  Eigen::Vector3d free_axis_G = -Eigen::Vector3d::UnitY();  // the tip direction of G1
  int restarts = 1;       // random IK restarts per (cell, orientation)
  int first_seeds = 2;    // neighbour seeds tried for the first solution (more for path retries)
  int probe_restarts = 20;  // restarts at the probe cells that provide the neighbour seeds
  int path_retries = 2;   // extra IK solutions tried when a path check fails
  int repair_rounds = 6;  // collision repair rounds of an IK solution that touches the table (0: off)
  int center_rounds = 3;  // null-space joint-limit avoidance rounds when a path check fails (0: off)
  bool orientation_pass = true;  // second pass per cell seeded by the yaw neighbours' solutions
  bool reverse_paths = true;  // a failed path is also searched from its far end back to the start
  int pass_restarts = 2;  // random restarts of that pass for an entry whose IK failed next to a solved one
  std::uint64_t seed = 1; // base seed of the per-cell random streams
  double push_length_m = 0.03;  // push path along the tip (table.push_length_m)
  double lift_height_m = 0.03;  // grasp check: lift path straight up along W z
};

/// Everything about the robot that the maps need; immutable after loadRobot, shared by threads.
struct Robot {
  std::string name;                    // e.g. "iCubLisboa01"
  std::filesystem::path config_file;   // robot.yaml
  std::filesystem::path urdf_file;     // resolved URDF
  std::filesystem::path srdf_file;     // robot.srdf when given (its disable_collisions pairs are honoured)
  std::string urdf_hash;               // core::hashHex of the URDF text
  std::string config_hash;             // hash of robot.yaml text and the table dimensions
  std::string fingerprint;             // robotFingerprint: the robot a map is for (maps record it; set by loadRobot)
  ChainModel chain;                    // includes the tool transform X_tip_tool
  CollisionModel collision;            // includes X_W_B and the table box
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();  // chain base in W
  IkOptions ik;
  PathOptions path;
  ReachSettings reach;
  std::vector<Eigen::VectorXd> home_seeds;  // IK seeds tried first (mid-limits + configured)
};

/// Resolves a URDF reference: "icub-models:<robot>" looks for share/iCub/robots/<robot>/model.urdf
/// (where pip puts icub-models' data) under $PUSHGRASP_VENV, $VIRTUAL_ENV, the .venv of each folder above
/// `config_dir` (config/../.venv, config/robots/../../.venv),
/// ~/.local, /usr/local and /usr; anything else is a path relative to `config_dir`. No path of
/// the build is compiled in and no process is started.
/// Throws std::invalid_argument naming the reference when nothing is found.
std::filesystem::path resolveUrdf(const std::string& reference, const std::filesystem::path& config_dir);

/// Loads robot.yaml (top-level key `robot`) and its URDF; the table (W frame, section II-A)
/// gives the collision box. Throws std::invalid_argument naming file, key and value.
Robot loadRobot(const std::filesystem::path& robot_file, const core::TableConfig& table);
/// As loadRobot, from an already parsed reader and URDF text (tests use inline URDFs).
Robot makeRobot(const core::ConfigReader& robot_section, const std::string& urdf_text,
                const std::string& urdf_source, const core::TableConfig& table);

/// The robot's fingerprint, hex: a hash of the URDF bytes, the robot section (its keys and values,
/// not its comments or layout; without `reach`, which says how a map is searched, not which
/// robot it is for) and the table (size, thickness, grid, push length). A reach map records its
/// robot's; pushgrasp-plan and pushgrasp-exec refuse a map whose fingerprint is not the
/// configured robot's (loadRobot sets Robot::fingerprint). From robot.yaml's text (its top-level
/// `robot` section is used) and the URDF's. Throws std::invalid_argument when the text is not YAML with a `robot` map.
std::string robotFingerprint(const std::string& robot_yaml, const std::string& urdf_text,
                             const core::TableConfig& table);

/// Rotation from "rpy_deg: [r, p, y]" (fixed XYZ, R = Rz(y) Ry(p) Rx(r)) and "xyz: [x, y, z]".
Eigen::Isometry3d readPose(const core::ConfigReader& r, const std::string& key);

}  // namespace pushgrasp::kinematics
