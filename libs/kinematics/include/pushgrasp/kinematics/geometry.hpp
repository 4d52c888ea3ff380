#pragma once
// Collision geometry of the chain from the URDF (section V-B: the arm and the table are collision
// objects): every <collision> element of the chain's links and of the links fixed below them
// (box, cylinder, sphere, meshes read with assimp), `package://` URIs resolved, and the capsules
// fitted to each shape that the table and self-collision checks use.
//
// Frames: L a chain link (ChainModel::links), S a shape's own frame (the URDF <origin> of the
// <collision>, composed with the fixed joints from L down to the URDF link holding it).

#include "pushgrasp/kinematics/chain.hpp"

#include <Eigen/Geometry>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace pushgrasp::kinematics {

enum class ShapeKind { Box, Cylinder, Sphere, Mesh, Capsule };
/// Where a shape came from: a URDF primitive, a URDF mesh file, or config's collision.extra.
enum class ShapeSource { UrdfPrimitive, UrdfMesh, Extra };
std::string shapeKindName(ShapeKind k);      // "box", "cylinder", "sphere", "mesh", "capsule"
std::string shapeSourceName(ShapeSource s);  // "urdf_primitive", "urdf_mesh", "extra"

/// One collision shape of a chain link: what a physics engine needs to build the same body
/// (Bullet: btBoxShape(size/2), btCylinderShapeZ, btSphereShape, btConvexHullShape or a
/// triangle mesh from vertices_S/triangles, btCapsuleShapeZ), posed by X_L_S on link `link`.
struct LinkShape {
  std::string link;       // chain link it moves with
  int link_index = -1;    // index into ChainModel::links
  std::string urdf_link;  // the URDF link whose <collision> it is (a link fixed below `link`, or `link`)
  ShapeKind kind = ShapeKind::Box;
  ShapeSource source = ShapeSource::UrdfPrimitive;
  /// m. Box: full extents along S x, y, z. Cylinder: radius, length (along S z), 0. Sphere: radius,
  /// 0, 0. Capsule: radius, segment length (along S z, centred), 0. Mesh: the URDF scale (x, y, z).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_L_S = Eigen::Isometry3d::Identity();  // shape frame in the link frame
  std::string uri;        // Mesh: the filename as the URDF writes it
  std::string mesh_file;  // Mesh: the resolved file
  std::vector<Eigen::Vector3d> vertices_S;       // Mesh: unique vertices, scaled, in S; Box: the 8 corners
  std::vector<std::array<int, 3>> triangles;     // Mesh: faces (indices into vertices_S)
  bool gripper = false;   // part of the hand: may press into the table by contact_tolerance_m
};

/// Settings of reading the URDF's geometry.
struct GeometryOptions {
  std::filesystem::path urdf_file;                  // folder of relative mesh paths, start of the package search
  std::vector<std::filesystem::path> package_paths; // folders holding packages (robot.package_paths)
  bool use_ros_package_path = true;                 // also search $ROS_PACKAGE_PATH
};

/// Resolves a URDF mesh filename: `package://NAME/rest` is looked up as DIR/NAME/rest (or
/// DIR/rest when DIR itself is named NAME) for DIR in package_paths, then $ROS_PACKAGE_PATH, then
/// the folders above the URDF file (so a URDF inside its package, as icub-models' share/iCub,
/// finds its own meshes); `file://` and plain paths are relative to the URDF's folder.
/// Throws std::invalid_argument naming the URI and the folders searched.
std::filesystem::path resolveMeshUri(const std::string& uri, const GeometryOptions& options);

/// Reads a mesh file with assimp (.dae, .stl, .obj, ...): unique vertices (m, the file's frame,
/// COLLADA's up axis not applied, as ROS tools do) and triangles. Throws std::invalid_argument
/// naming the file when it is missing, unreadable or has no triangles.
void loadMesh(const std::filesystem::path& file, std::vector<Eigen::Vector3d>& vertices,
              std::vector<std::array<int, 3>>& triangles);

/// Every <collision> of the chain's links and of the URDF links attached to them by fixed joints
/// (a hand, fingers), in chain link order; meshes loaded and scaled. Locked joints are not followed.
/// Throws std::invalid_argument (URDF name `source`) for an unreadable mesh, naming the file.
std::vector<LinkShape> readCollisionShapes(const std::string& urdf_xml, const ChainModel& chain,
                                           const GeometryOptions& options, const std::string& source);

/// A capsule: segment [from, to] and radius, in some frame.
struct CapsuleFit {
  Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
  double radius_m = 0;
};
/// A capsule enclosing every point (tight along each of the points' three principal axes; the
/// smallest volume of the three), for points in any frame. Throws std::invalid_argument when empty.
CapsuleFit fitCapsule(const std::vector<Eigen::Vector3d>& points);
/// `pieces` capsules whose union encloses the triangle mesh (its triangles clipped into equal slabs
/// along the principal axis of the fit, each slab's clipped polygons enclosed by one capsule), so
/// a tapering link is not enclosed by its widest section. pieces = 1: fitCapsule of the vertices.
std::vector<CapsuleFit> fitCapsules(const std::vector<Eigen::Vector3d>& vertices,
                                    const std::vector<std::array<int, 3>>& triangles, int pieces);
/// Capsules enclosing a shape, in the link frame L (a mesh or box by fitCapsules, a cylinder by one
/// capsule of its radius over its length, a sphere by a zero-length capsule, a capsule exactly).
std::vector<CapsuleFit> enclosingCapsules(const LinkShape& shape, int pieces);

}  // namespace pushgrasp::kinematics
