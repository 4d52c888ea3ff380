#pragma once
// Plain drawing structs: what the renderer draws. Everything is posed in the world frame W
// (a table corner, z up, table top at z = 0), metres.

#include "pushgrasp/render/image.hpp"

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <vector>

namespace pushgrasp::render {

/// The table top as a slab below z = 0 with its cell grid drawn on top.
struct TableDraw {
  double size_x_m = 0.30, size_y_m = 0.30;
  double thickness_m = 0.03;
  double cell_size_m = 0.03;  // grid lines every cell; <= 0: no grid
  Color top = Color::rgb8(232, 226, 214);
  Color side = Color::rgb8(170, 160, 145);
  Color grid = Color::rgb8(150, 145, 135);
  double grid_width_px = 1.0;
};

/// A box: pose of its centre frame B in W, full side lengths along B's x, y, z.
struct Box {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size_m{0.03, 0.03, 0.03};
  Color fill = Color::rgb8(60, 90, 200);  // alpha < 1 draws it transparent (after solids)
  bool edges = true;                      // outline the box edges
  Color edge = Color::rgb8(25, 25, 25);   // alpha < 1 draws fainter edges
  double edge_width_px = 1.0;
};

/// A 3D arrow from `from_W` to `to_W` (head included), e.g. a push.
struct Arrow {
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_W = Eigen::Vector3d::UnitX() * 0.03;
  double shaft_radius_m = 0.0015;
  Color color = Color::rgb8(250, 215, 20);
  bool on_top = true;  // drawn after everything without depth test, so boxes never hide it
};

/// A polyline in W with a width in output pixels.
struct Polyline {
  std::vector<Eigen::Vector3d> points_W;
  Color color = Color::rgb8(30, 60, 200);
  double width_px = 2.0;
  bool on_top = false;  // drawn without depth test
};

/// A capsule (cylinder with round caps) between two points, e.g. an arm link posed by FK.
struct Capsule {
  Eigen::Vector3d from_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_W = Eigen::Vector3d::UnitZ() * 0.1;
  double radius_m = 0.02;
  Color color = Color::rgb8(200, 200, 205);  // alpha < 1: its nearest surface blended over what is behind
};

/// A triangle mesh posed in W (e.g. a link's collision mesh): vertices in the mesh frame M, faces
/// as vertex index triples, flat shaded (one normal per face, both sides lit).
struct Mesh {
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> vertices_M;
  std::vector<std::array<int, 3>> triangles;
  Color color = Color::rgb8(200, 200, 205);
};

/// A coordinate frame: x red, y green, z blue axes of `length_m` (e.g. the gripper tool frame).
struct Triad {
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  double length_m = 0.04;
  double radius_m = 0.0015;
  bool on_top = true;
};

/// One directional light plus ambient light (fixed-function OpenGL lighting).
struct Light {
  Eigen::Vector3d towards_light_W{-0.35, -0.5, 1.0};  // direction from the scene to the light
  float ambient = 0.42f;
  float diffuse = 0.62f;
};

struct Scene {
  std::optional<TableDraw> table;
  std::vector<Box> boxes;
  std::vector<Arrow> arrows;
  std::vector<Polyline> lines;
  std::vector<Capsule> capsules;
  std::vector<Mesh> meshes;
  std::vector<Triad> triads;
  Light light;
  Color background = Color::rgb8(255, 255, 255);
};

}  // namespace pushgrasp::render
