#pragma once
// `pushgrasp-report robot`: the robot's collision model (kinematics::CollisionModel, the shapes
// the maps check) posed at one posture over the table, as a 3D scene: URDF meshes as their
// triangles, boxes, cylinders and spheres as themselves, config extra capsules, the tool frame G1.
// Shapes that touch the table or a checked link pair at that posture are drawn red.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/render/camera.hpp"
#include "pushgrasp/render/scene.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::report {

struct RobotDrawing {
  render::Scene scene;
  render::Camera camera;              // perspective from the front-left, robot and table in view
  Eigen::VectorXd q;                  // the posture drawn, rad, chain joint order
  std::vector<std::string> touching;  // "link: table" / "link_a - link_b" at that posture
  int shapes = 0;                     // collision shapes drawn
};

/// The posture: `joints_deg` (one per chain joint, degrees) when given; else IK of the tool at
/// `at` = (x, y, z in W, m; table II orientation 0..71) from the robot's home seeds and `seed`;
/// else the first home seed. Throws std::invalid_argument for a wrong joint count, a value
/// outside the joint's limits, an orientation outside 0..71, or a pose IK cannot reach.
Eigen::VectorXd robotPosture(const kinematics::Robot& robot, const std::vector<double>& joints_deg,
                             const std::optional<std::array<double, 4>>& at, std::uint64_t seed);

/// The collision model at posture `q` over `table`.
RobotDrawing drawRobot(const kinematics::Robot& robot, const Eigen::VectorXd& q, const core::TableConfig& table);

}  // namespace pushgrasp::report
