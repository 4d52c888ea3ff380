#include "pushgrasp/kinematics/geometry.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::kinematics {
namespace fs = std::filesystem;
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

std::vector<fs::path> splitPathList(const char* text) {
  std::vector<fs::path> out;
  if (!text) return out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.emplace_back(item);
  return out;
}

// the 8 corners of a box of full extents e centred at the origin, and its 12 triangles
void boxMesh(const Eigen::Vector3d& e, std::vector<Eigen::Vector3d>& v, std::vector<std::array<int, 3>>& t) {
  v.clear();
  for (int i = 0; i < 8; ++i)
    v.emplace_back((i & 1 ? 0.5 : -0.5) * e.x(), (i & 2 ? 0.5 : -0.5) * e.y(), (i & 4 ? 0.5 : -0.5) * e.z());
  t = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
       {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
}

// the capsule along unit axis a enclosing the points: the circle of the points projected on the
// plane normal to a (Badoiu-Clarkson iterations towards the smallest enclosing circle), then the
// shortest segment whose end caps still hold every point
CapsuleFit capsuleAlong(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& a) {
  Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  std::vector<Eigen::Vector2d> q;
  q.reserve(pts.size());
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& p : pts) {
    q.emplace_back(u.dot(p), v.dot(p));
    lo = lo.cwiseMin(q.back());
    hi = hi.cwiseMax(q.back());
  }
  auto farthest = [&](const Eigen::Vector2d& c, double& r2) {
    std::size_t k = 0;
    r2 = -1;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (const double d = (q[i] - c).squaredNorm(); d > r2) {
        r2 = d;
        k = i;
      }
    return k;
  };
  Eigen::Vector2d c = 0.5 * (lo + hi), best = c;
  double best_r2 = 0;
  farthest(c, best_r2);
  for (int it = 1; it <= 200; ++it) {
    double r2 = 0;
    const std::size_t k = farthest(c, r2);
    if (r2 < best_r2) {
      best_r2 = r2;
      best = c;
    }
    c += (q[k] - c) / (it + 1.0);
  }
  const double r = std::sqrt(best_r2) * (1 + 1e-9) + 1e-9;
  // ends: every point within its cap, s0 <= t + sqrt(r^2 - d^2), s1 >= t - sqrt(r^2 - d^2)
  double s0 = 1e300, s1 = -1e300;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double t = a.dot(pts[i]);
    const double h = std::sqrt(std::max(0.0, r * r - (q[i] - best).squaredNorm()));
    s0 = std::min(s0, t + h);
    s1 = std::max(s1, t - h);
  }
  if (s0 > s1) s0 = s1 = 0.5 * (s0 + s1);
  const Eigen::Vector3d centre = best.x() * u + best.y() * v;
  return {centre + s0 * a, centre + s1 * a, r};
}

double capsuleVolume(const CapsuleFit& c) {
  return M_PI * c.radius_m * c.radius_m * ((c.to - c.from).norm() + 4.0 / 3.0 * c.radius_m);
}

// the polygon of triangle t clipped to the slab lo <= a.x <= hi (Sutherland-Hodgman, two planes)
void clipToSlab(std::vector<Eigen::Vector3d> poly, const Eigen::Vector3d& a, double lo, double hi,
                std::vector<Eigen::Vector3d>& out) {
  for (int side = 0; side < 2 && !poly.empty(); ++side) {
    auto inside = [&](const Eigen::Vector3d& p) { return side == 0 ? a.dot(p) >= lo : a.dot(p) <= hi; };
    const double plane = side == 0 ? lo : hi;
    std::vector<Eigen::Vector3d> next;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector3d& p = poly[i];
      const Eigen::Vector3d& n = poly[(i + 1) % poly.size()];
      const bool pin = inside(p), nin = inside(n);
      if (pin) next.push_back(p);
      if (pin != nin) {
        const double tp = a.dot(p), tn = a.dot(n);
        const double s = (plane - tp) / (tn - tp);
        next.push_back(p + s * (n - p));
      }
    }
    poly = std::move(next);
  }
  out.insert(out.end(), poly.begin(), poly.end());
}

}  // namespace

std::string shapeKindName(ShapeKind k) {
  switch (k) {
    case ShapeKind::Box: return "box";
    case ShapeKind::Cylinder: return "cylinder";
    case ShapeKind::Sphere: return "sphere";
    case ShapeKind::Mesh: return "mesh";
    case ShapeKind::Capsule: return "capsule";
  }
  return "unknown";
}

std::string shapeSourceName(ShapeSource s) {
  switch (s) {
    case ShapeSource::UrdfPrimitive: return "urdf_primitive";
    case ShapeSource::UrdfMesh: return "urdf_mesh";
    case ShapeSource::Extra: return "extra";
  }
  return "unknown";
}

fs::path resolveMeshUri(const std::string& uri, const GeometryOptions& o) {
  const fs::path urdf_dir = o.urdf_file.empty() ? fs::current_path() : o.urdf_file.parent_path();
  const std::string pkg = "package://", file = "file://";
  if (uri.rfind(pkg, 0) == 0) {
    const std::string rest = uri.substr(pkg.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 >= rest.size())
      throw std::invalid_argument("mesh '" + uri + "': expected package://NAME/path");
    const std::string name = rest.substr(0, slash);
    const fs::path inside = rest.substr(slash + 1);
    if (name.find("..") != std::string::npos || inside.is_absolute())
      throw std::invalid_argument("mesh '" + uri + "': bad package name or path");
    std::vector<fs::path> dirs = o.package_paths;
    if (o.use_ros_package_path)
      for (const auto& d : splitPathList(std::getenv("ROS_PACKAGE_PATH"))) dirs.push_back(d);
    std::vector<fs::path> tried;
    std::error_code ec;
    for (const auto& d : dirs) {
      for (const fs::path& cand : {d / name / inside, d.filename() == name ? d / inside : fs::path()}) {
        if (cand.empty()) continue;
        tried.push_back(cand);
        if (fs::is_regular_file(cand, ec)) return cand.lexically_normal();
      }
    }
    // the URDF inside its own package: a folder above it named NAME
    for (fs::path d = fs::absolute(urdf_dir); !d.empty(); d = d.parent_path()) {
      if (d.filename() == name) {
        tried.push_back(d / inside);
        if (fs::is_regular_file(d / inside, ec)) return (d / inside).lexically_normal();
      }
      if (d.parent_path() == d) break;
    }
    std::string msg = "mesh '" + uri + "': package '" + name +
                      "' not found (robot.package_paths, $ROS_PACKAGE_PATH and the folders above the URDF searched";
    if (!tried.empty()) msg.append("; tried");
    for (const auto& t : tried) msg.append(" ").append(t.string());
    msg.append(")");
    throw std::invalid_argument(msg);
  }
  fs::path p = uri.rfind(file, 0) == 0 ? fs::path(uri.substr(file.size())) : fs::path(uri);
  if (p.is_relative()) p = urdf_dir / p;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) throw std::invalid_argument("mesh '" + uri + "': no such file " + p.string());
  return p.lexically_normal();
}

void loadMesh(const fs::path& file, std::vector<Eigen::Vector3d>& vertices,
              std::vector<std::array<int, 3>>& triangles) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw std::invalid_argument("mesh " + file.string() + ": no such file");
  Assimp::Importer importer;
  // ROS convention: the mesh's own axes, not COLLADA's up axis turned into assimp's Y up
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mRootNode)
    throw std::invalid_argument("mesh " + file.string() + ": cannot be read (" + importer.GetErrorString() + ")");
  vertices.clear();
  triangles.clear();
  std::map<std::array<double, 3>, int> index;  // one vertex per position across the file's meshes
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 X = parent * node->mTransformation;
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
      std::vector<int> local(mesh->mNumVertices);
      for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
        const aiVector3D p = X * mesh->mVertices[i];
        const std::array<double, 3> key{p.x, p.y, p.z};
        if (!std::isfinite(key[0]) || !std::isfinite(key[1]) || !std::isfinite(key[2]))
          throw std::invalid_argument("mesh " + file.string() + ": a vertex is not finite");
        auto [it, added] = index.emplace(key, static_cast<int>(vertices.size()));
        if (added) vertices.emplace_back(p.x, p.y, p.z);
        local[i] = it->second;
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines carry no volume
        triangles.push_back({local[face.mIndices[0]], local[face.mIndices[1]], local[face.mIndices[2]]});
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], X);
  };
  walk(scene->mRootNode, aiMatrix4x4());
  if (triangles.empty()) throw std::invalid_argument("mesh " + file.string() + ": has no triangles");
}

std::vector<LinkShape> readCollisionShapes(const std::string& urdf_xml, const ChainModel& chain,
                                           const GeometryOptions& options, const std::string& source) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE); });
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf) throw std::invalid_argument(source + ": not a valid URDF (urdfdom could not parse it)");
  std::set<std::string> in_chain;
  for (const auto& l : chain.links) in_chain.insert(l.name);
  std::vector<LinkShape> out;
  for (std::size_t li = 0; li < chain.links.size(); ++li) {
    const std::string& name = chain.links[li].name;
    // the link and every link fixed below it that is not itself a chain link
    std::vector<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> todo{{urdf->getLink(name), Eigen::Isometry3d::Identity()}};
    for (std::size_t k = 0; k < todo.size(); ++k) {
      const auto [ul, X_L_U] = todo[k];
      if (!ul) continue;
      for (const auto& j : ul->child_joints)
        if (j->type == urdf::Joint::FIXED && !in_chain.count(j->child_link_name))
          todo.emplace_back(urdf->getLink(j->child_link_name), X_L_U * toIsometry(j->parent_to_joint_origin_transform));
      for (std::size_t ci = 0; ci < ul->collision_array.size(); ++ci) {
        const auto& col = ul->collision_array[ci];
        if (!col || !col->geometry) continue;
        LinkShape s;
        s.link = name;
        s.link_index = static_cast<int>(li);
        s.urdf_link = ul->name;
        s.X_L_S = X_L_U * toIsometry(col->origin);
        const std::string where = source + ": link '" + ul->name + "' collision " + std::to_string(ci + 1);
        switch (col->geometry->type) {
          case urdf::Geometry::BOX: {
            const auto& b = static_cast<const urdf::Box&>(*col->geometry);
            s.kind = ShapeKind::Box;
            s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
            if (!(s.size.minCoeff() >= 0) || !s.size.allFinite()) throw std::invalid_argument(where + ": bad box size");
            boxMesh(s.size, s.vertices_S, s.triangles);
            break;
          }
          case urdf::Geometry::CYLINDER: {
            const auto& c = static_cast<const urdf::Cylinder&>(*col->geometry);
            s.kind = ShapeKind::Cylinder;
            s.size = Eigen::Vector3d(c.radius, c.length, 0);
            if (!(c.radius >= 0 && c.length >= 0) || !s.size.allFinite()) throw std::invalid_argument(where + ": bad cylinder");
            break;
          }
          case urdf::Geometry::SPHERE: {
            const auto& sp = static_cast<const urdf::Sphere&>(*col->geometry);
            s.kind = ShapeKind::Sphere;
            s.size = Eigen::Vector3d(sp.radius, 0, 0);
            if (!(sp.radius >= 0) || !std::isfinite(sp.radius)) throw std::invalid_argument(where + ": bad sphere");
            break;
          }
          case urdf::Geometry::MESH: {
            const auto& m = static_cast<const urdf::Mesh&>(*col->geometry);
            s.kind = ShapeKind::Mesh;
            s.source = ShapeSource::UrdfMesh;
            s.uri = m.filename;
            s.size = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
            if (!s.size.allFinite()) throw std::invalid_argument(where + ": bad mesh scale");
            try {
              s.mesh_file = resolveMeshUri(m.filename, options).string();
              loadMesh(s.mesh_file, s.vertices_S, s.triangles);
            } catch (const std::invalid_argument& e) {
              throw std::invalid_argument(where + ": " + e.what());
            }
            for (auto& v : s.vertices_S) v = v.cwiseProduct(s.size);
            break;
          }
        }
        out.push_back(std::move(s));
      }
    }
  }
  return out;
}

CapsuleFit fitCapsule(const std::vector<Eigen::Vector3d>& pts) {
  if (pts.empty()) throw std::invalid_argument("fitCapsule: no points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) C += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  CapsuleFit best;
  double best_volume = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const CapsuleFit c = capsuleAlong(pts, eig.eigenvectors().col(k).normalized());
    if (const double v = capsuleVolume(c); v < best_volume) {
      best_volume = v;
      best = c;
    }
  }
  return best;
}

std::vector<CapsuleFit> fitCapsules(const std::vector<Eigen::Vector3d>& vertices,
                                    const std::vector<std::array<int, 3>>& triangles, int pieces) {
  const CapsuleFit one = fitCapsule(vertices);
  const double length = (one.to - one.from).norm();
  if (pieces <= 1 || triangles.empty() || length < 1e-9) return {one};
  const Eigen::Vector3d a = (one.to - one.from) / length;
  double lo = 1e300, hi = -1e300;
  for (const auto& v : vertices) {
    lo = std::min(lo, a.dot(v));
    hi = std::max(hi, a.dot(v));
  }
  std::vector<CapsuleFit> out;
  for (int k = 0; k < pieces; ++k) {
    const double s0 = lo + (hi - lo) * k / pieces, s1 = lo + (hi - lo) * (k + 1) / pieces;
    std::vector<Eigen::Vector3d> pts;
    for (const auto& t : triangles)
      clipToSlab({vertices[static_cast<std::size_t>(t[0])], vertices[static_cast<std::size_t>(t[1])],
                  vertices[static_cast<std::size_t>(t[2])]},
                 a, s0 - 1e-12, s1 + 1e-12, pts);
    if (!pts.empty()) out.push_back(fitCapsule(pts));
  }
  // a split that does not save volume is not worth its extra checks
  double total = 0;
  for (const auto& c : out) total += capsuleVolume(c);
  if (out.empty() || total >= capsuleVolume(one)) return {one};
  return out;
}

std::vector<CapsuleFit> enclosingCapsules(const LinkShape& s, int pieces) {
  std::vector<CapsuleFit> local;
  switch (s.kind) {
    case ShapeKind::Box:
    case ShapeKind::Mesh: local = fitCapsules(s.vertices_S, s.triangles, pieces); break;
    case ShapeKind::Cylinder:
      local = {{Eigen::Vector3d(0, 0, -0.5 * s.size.y()), Eigen::Vector3d(0, 0, 0.5 * s.size.y()), s.size.x()}};
      break;
    case ShapeKind::Sphere: local = {{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), s.size.x()}}; break;
    case ShapeKind::Capsule:
      local = {{Eigen::Vector3d(0, 0, -0.5 * s.size.y()), Eigen::Vector3d(0, 0, 0.5 * s.size.y()), s.size.x()}};
      break;
  }
  for (auto& c : local) {
    c.from = s.X_L_S * c.from;
    c.to = s.X_L_S * c.to;
  }
  return local;
}

}  // namespace pushgrasp::kinematics
