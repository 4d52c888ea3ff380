#include "robot_view.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

namespace pushgrasp::report {
namespace {

constexpr double kDeg = M_PI / 180.0;

// a closed cylinder of radius r and length l along M z, centred, as triangles
void cylinderMesh(double r, double l, render::Mesh& m) {
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.vertices_M.emplace_back(r * std::cos(a), r * std::sin(a), -0.5 * l);
    m.vertices_M.emplace_back(r * std::cos(a), r * std::sin(a), 0.5 * l);
  }
  const int bottom = static_cast<int>(m.vertices_M.size());
  m.vertices_M.emplace_back(0, 0, -0.5 * l);
  m.vertices_M.emplace_back(0, 0, 0.5 * l);
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({bottom, b0, a0});
    m.triangles.push_back({bottom + 1, a1, b1});
  }
}

render::Color shapeColor(const kinematics::LinkShape& s, bool touching) {
  if (touching) return render::Color::rgb8(220, 40, 40);
  if (s.source == kinematics::ShapeSource::Extra) return render::Color::rgb8(235, 150, 50);
  if (s.gripper) return render::Color::rgb8(150, 150, 165);
  return s.source == kinematics::ShapeSource::UrdfMesh ? render::Color::rgb8(205, 205, 214)
                                                       : render::Color::rgb8(150, 175, 210);
}

}  // namespace

Eigen::VectorXd robotPosture(const kinematics::Robot& robot, const std::vector<double>& joints_deg,
                             const std::optional<std::array<double, 4>>& at, std::uint64_t seed) {
  const kinematics::ChainModel& chain = robot.chain;
  const auto names = chain.jointNames();
  if (!joints_deg.empty()) {
    if (joints_deg.size() != names.size())
      throw std::invalid_argument("--joints: the chain " + chain.base_link + " -> " + chain.tip_link + " has " +
                                  std::to_string(names.size()) + " joints, got " + std::to_string(joints_deg.size()) +
                                  " values (pushgrasp-reach robot lists them)");
    Eigen::VectorXd q(static_cast<Eigen::Index>(names.size()));
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double v = joints_deg[i] * kDeg;
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      if (!std::isfinite(v) || v < chain.lowerLimits()[k] - 1e-9 || v > chain.upperLimits()[k] + 1e-9) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "--joints: %s = %g deg is outside its limits [%.1f, %.1f] deg", names[i].c_str(),
                      joints_deg[i], chain.lowerLimits()[k] / kDeg, chain.upperLimits()[k] / kDeg);
        throw std::invalid_argument(buf);
      }
      q[k] = v;
    }
    return q;
  }
  if (!at) return robot.home_seeds.empty() ? chain.midLimits() : robot.home_seeds.front();
  const auto& a = *at;
  for (double v : a)
    if (!std::isfinite(v)) throw std::invalid_argument("--at: expected finite numbers X,Y,Z,ORI");
  const int ori = static_cast<int>(std::lround(a[3]));
  if (ori < 0 || ori >= core::kNumOrientations || std::abs(a[3] - ori) > 1e-9)
    throw std::invalid_argument("--at: orientation " + std::to_string(a[3]) + " is not a table II index 0..71");
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = core::orientationRotation(ori);
  X_WG.translation() = Eigen::Vector3d(a[0], a[1], a[2]);
  kinematics::ChainData data(chain);
  kinematics::IkOptions ik = robot.ik;
  ik.free_axis_G = robot.reach.free_axis_G;
  ik.free_angle_rad = robot.reach.free_angle_rad;
  std::mt19937_64 rng(seed);
  const kinematics::IkResult r = kinematics::solveIk(chain, data, robot.X_W_B.inverse() * X_WG, robot.home_seeds, ik, rng);
  if (r.status != kinematics::IkStatus::Solved) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "--at %g,%g,%g,%d: no IK solution for the tool there (try another orientation or --joints)",
                  a[0], a[1], a[2], ori);
    throw std::invalid_argument(buf);
  }
  return r.q;
}

RobotDrawing drawRobot(const kinematics::Robot& robot, const Eigen::VectorXd& q, const core::TableConfig& table) {
  const kinematics::ChainModel& chain = robot.chain;
  const kinematics::CollisionModel& cm = robot.collision;
  kinematics::ChainData data(chain);
  kinematics::forwardKinematics(chain, data, q);
  RobotDrawing out;
  out.q = q;

  // what touches at this posture: shapes against the table, checked link pairs against each other
  std::set<int> red;
  for (std::size_t s = 0; s < cm.shapes.size(); ++s)
    if (kinematics::shapeHitsTable(chain, data, cm, static_cast<int>(s))) {
      red.insert(static_cast<int>(s));
      out.touching.push_back(cm.shapes[s].link + ": table");
    }
  if (cm.self_collision) {
    std::set<std::pair<int, int>> links;
    for (const auto& [a, b] : cm.checked_shape_pairs)
      if (kinematics::shapesIntersect(chain, data, cm, a, b)) {
        red.insert(a);
        red.insert(b);
        const auto& la = cm.shapes[static_cast<std::size_t>(a)].link;
        const auto& lb = cm.shapes[static_cast<std::size_t>(b)].link;
        const int ia = cm.shapes[static_cast<std::size_t>(a)].link_index, ib = cm.shapes[static_cast<std::size_t>(b)].link_index;
        if (links.insert({std::min(ia, ib), std::max(ia, ib)}).second) out.touching.push_back(la + " - " + lb);
      }
  }

  render::Scene& sc = out.scene;
  render::TableDraw t;
  t.size_x_m = table.size_x_m;
  t.size_y_m = table.size_y_m;
  t.thickness_m = table.thickness_m;
  t.cell_size_m = table.cell_size_m;
  sc.table = t;
  Eigen::AlignedBox3d bounds;
  bounds.extend(Eigen::Vector3d(0, 0, 0));
  bounds.extend(Eigen::Vector3d(table.size_x_m, table.size_y_m, 0));
  for (std::size_t i = 0; i < cm.shapes.size(); ++i) {
    const kinematics::LinkShape& s = cm.shapes[i];
    if (s.link_index < 0) continue;
    const Eigen::Isometry3d X_WS = robot.X_W_B * kinematics::linkPose(chain, data, s.link_index) * s.X_L_S;
    const render::Color col = shapeColor(s, red.count(static_cast<int>(i)) > 0);
    bounds.extend(X_WS.translation());
    ++out.shapes;
    switch (s.kind) {
      case kinematics::ShapeKind::Mesh: {
        render::Mesh m;
        m.X_WM = X_WS;
        m.vertices_M = s.vertices_S;
        m.triangles = s.triangles;
        m.color = col;
        sc.meshes.push_back(std::move(m));
        break;
      }
      case kinematics::ShapeKind::Box: {
        render::Box b;
        b.X_WB = X_WS;
        b.size_m = s.size;
        b.fill = col;
        sc.boxes.push_back(b);
        break;
      }
      case kinematics::ShapeKind::Cylinder: {
        render::Mesh m;
        m.X_WM = X_WS;
        cylinderMesh(s.size.x(), s.size.y(), m);
        m.color = col;
        sc.meshes.push_back(std::move(m));
        break;
      }
      case kinematics::ShapeKind::Sphere:
      case kinematics::ShapeKind::Capsule: {
        render::Capsule c;
        const double half = s.kind == kinematics::ShapeKind::Capsule ? 0.5 * s.size.y() : 0.0;
        c.from_W = X_WS * Eigen::Vector3d(0, 0, -half);
        c.to_W = X_WS * Eigen::Vector3d(0, 0, half);
        c.radius_m = s.size.x();
        c.color = col;
        sc.capsules.push_back(c);
        break;
      }
    }
  }
  render::Triad tool;
  tool.X_WF = robot.X_W_B * data.X_B_G;
  tool.length_m = 0.05;
  sc.triads.push_back(tool);
  bounds.extend(tool.X_WF.translation());
  bounds.extend(robot.X_W_B.translation());

  // looking at the middle of table and arm from the front-left, far enough for both
  const Eigen::Vector3d centre = bounds.center();
  const double size = std::max(0.2, bounds.diagonal().norm());
  out.camera = render::Camera::orbit(centre, 1.7 * size, -112, 35, 40);
  return out;
}

}  // namespace pushgrasp::report
