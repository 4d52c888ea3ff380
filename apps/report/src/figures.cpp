#include "figures.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/render/canvas.hpp"
#include "pushgrasp/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace pushgrasp::report {

namespace {

using render::Color;
constexpr double kPi = 3.14159265358979323846;
const Color kInk = Color::rgb8(30, 30, 30);
const Color kWhite{1, 1, 1, 1};
constexpr float kArmAlpha = 0.45f;  // an arm drawn over a plan (report plan --arm, a run's measured postures)

std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string deg(double rad) {
  double d = rad * 180.0 / kPi;
  if (std::abs(d) < 0.05) d = 0;
  return fmt("%.0f°", d);
}

std::string statusText(planning::PlanStatus s) {
  switch (s) {
    case planning::PlanStatus::Solved: return "solved";
    case planning::PlanStatus::Approximate: return "approximate";
    case planning::PlanStatus::Failed: return "failed";
    case planning::PlanStatus::InvalidStart: return "invalid start";
    case planning::PlanStatus::InvalidGoal: return "invalid goal";
  }
  return "unknown";
}

std::string modeText(planning::PlanMode m) {
  switch (m) {
    case planning::PlanMode::Push: return "push";
    case planning::PlanMode::Grasp: return "grasp";
    case planning::PlanMode::Mixed: return "mixed";
  }
  return "unknown";
}

render::Box objectBox(const core::ObjectPose& pose, const core::ObjectDims& dims,
                      const Color& fill, double edge_px = 1.0) {
  render::Box b;
  b.X_WB = core::objectInWorld(pose, dims);
  b.size_m = dims.vec();
  b.fill = fill;
  b.edge_width_px = edge_px;
  return b;
}

/// Poses compare equal when they are the same discrete pose (to 0.1 mm).
bool samePose(const core::ObjectPose& a, const core::ObjectPose& b) {
  return a.ori == b.ori && std::abs(a.x - b.x) < 1e-4 && std::abs(a.y - b.y) < 1e-4;
}

void checkPose(const core::ObjectPose& p, const char* what) {
  if (p.ori < 0 || p.ori >= core::kNumOrientations || !std::isfinite(p.x) || !std::isfinite(p.y))
    throw std::invalid_argument(std::string("plan: ") + what + " pose has orientation " +
                                std::to_string(p.ori) + " at (" + std::to_string(p.x) + ", " +
                                std::to_string(p.y) + ")");
}

/// Nine distinct colours, one per local grid cell (tableau 10 without grey).
Color cellColor(int cell) {
  static const int k[9][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},
                              {214, 39, 40},  {148, 103, 189}, {140, 86, 75},
                              {227, 119, 194}, {188, 189, 34}, {23, 190, 207}};
  return Color::rgb8(k[cell][0], k[cell][1], k[cell][2]);
}

}  // namespace

std::string orientationText(int ori) {
  const core::FixedXYZ a = core::orientationAngles(ori);
  return std::to_string(ori) + " (" + deg(a.alpha) + ", " + deg(a.beta) + ", " + deg(a.gamma) +
         ")";
}

std::string poseText(const core::ObjectPose& p) {
  return "(" + fmt("%.1f", 100 * p.x) + ", " + fmt("%.1f", 100 * p.y) + ") cm, ori " +
         orientationText(p.ori);
}

// --- plans (fig. 9) ---------------------------------------------------------------------

render::Scene planScene(const planning::Plan& plan, const PlanFigureOptions& o) {
  checkPose(plan.start, "start");
  checkPose(plan.goal, "goal");
  const PlanColors& c = o.colors;
  render::Scene s;
  render::TableDraw t;
  t.size_x_m = o.table.size_x_m;
  t.size_y_m = o.table.size_y_m;
  t.thickness_m = o.table.thickness_m;
  t.cell_size_m = o.table.cell_size_m;
  s.table = t;

  // poses drawn so far, so a pose is drawn once, in its most important role
  std::vector<core::ObjectPose> drawn;
  auto add = [&](const core::ObjectPose& p, const Color& fill, double edge_px = 1.0) {
    for (const auto& d : drawn)
      if (samePose(d, p)) return;
    drawn.push_back(p);
    render::Box b = objectBox(p, o.dims, fill, edge_px);
    if (fill.a < 1) b.edge = b.edge.withAlpha(0.45f);  // see-through boxes: fainter edges
    s.boxes.push_back(b);
  };
  const bool has_final = plan.status == planning::PlanStatus::Solved ||
                         plan.status == planning::PlanStatus::Approximate;
  add(plan.start, c.start, 1.5);
  if (has_final) {
    checkPose(plan.final_pose, "final");
    add(plan.final_pose, c.final_pose, 1.5);
  }
  for (int n : plan.path_nodes) {
    if (n < 0 || n >= static_cast<int>(plan.tree.size()))
      throw std::invalid_argument("plan: path node " + std::to_string(n) + " outside the tree of " +
                                  std::to_string(plan.tree.size()));
    checkPose(plan.tree[n].pose, "path node");
    add(plan.tree[n].pose, c.node);
  }
  for (const auto& a : plan.actions) {
    checkPose(a.expected, "expected");
    add(a.expected, c.transient);
  }
  // the RRT: its edges on the table top (node to parent, between box centres)
  if (o.draw_tree) {
    for (std::size_t i = 0; i < plan.tree.size(); ++i) {
      const auto& n = plan.tree[i];
      checkPose(n.pose, "tree node");
      if (n.parent < 0 || n.parent >= static_cast<int>(plan.tree.size())) continue;
      render::Polyline e;
      e.color = c.tree.withAlpha(0.9f);
      e.width_px = 1.5;
      const auto& q = plan.tree[n.parent].pose;
      e.points_W = {{q.x, q.y, 0.0015}, {n.pose.x, n.pose.y, 0.0015}};
      s.lines.push_back(e);
    }
  }
  // the goal is see-through with a bold outline; when the final pose sits in it (a solved plan)
  // only a faint fill, so the final pose shows blue inside the red outline
  render::Box goal = objectBox(plan.goal, o.dims, c.goal, 2.0);
  goal.edge = Color::rgb8(170, 0, 0);
  if (has_final && std::hypot(plan.final_pose.x - plan.goal.x, plan.final_pose.y - plan.goal.y) < 0.02) {
    goal.fill.a = 0.18f;
    goal.edge_width_px = 2.5;
  }
  s.boxes.push_back(goal);

  // push arrows: base at the pushed part, along the push, one push length
  for (const auto& a : plan.actions) {
    if (a.kind == planning::ActionKind::Push) {
      render::Arrow ar;
      const Eigen::Vector3d d = a.push_direction_W.norm() > 1e-9
                                    ? Eigen::Vector3d(a.push_direction_W.normalized())
                                    : Eigen::Vector3d::Zero();
      ar.from_W = a.gripper_position_W;
      ar.to_W = a.gripper_position_W + o.table.push_length_m * d;
      ar.shaft_radius_m = 0.0012;
      ar.color = c.push;
      s.arrows.push_back(ar);
    } else {
      render::Arrow ar;  // grasp / place: a marker coming down onto the part
      ar.from_W = a.gripper_position_W + Eigen::Vector3d(0, 0, 0.03);
      ar.to_W = a.gripper_position_W;
      ar.shaft_radius_m = 0.0012;
      ar.color = c.grasp;
      s.arrows.push_back(ar);
    }
  }
  // the object's path: start, then each expected state
  render::Polyline path;
  path.color = c.path;
  path.width_px = 2.5;
  path.on_top = true;
  auto centre = [&](const core::ObjectPose& p) {
    return Eigen::Vector3d(core::objectInWorld(p, o.dims).translation());
  };
  path.points_W.push_back(centre(plan.start));
  for (const auto& a : plan.actions) path.points_W.push_back(centre(a.expected));
  if (path.points_W.size() > 1) s.lines.push_back(path);

  // a captured run: what was observed after each action
  for (const auto& ob : o.observed) {
    checkPose(ob, "observed");
    render::Box b = objectBox(ob, o.dims, c.observed, 2.5);  // an outline: no tint on the plan
    b.edge = c.observed_path;
    s.boxes.push_back(b);
  }
  if (!o.observed.empty()) {
    render::Polyline obs;
    obs.color = c.observed_path;
    obs.width_px = 2.5;
    obs.on_top = true;
    obs.points_W.push_back(centre(plan.start));
    for (const auto& ob : o.observed) obs.points_W.push_back(centre(ob));
    s.lines.push_back(obs);
  }
  // the world frame W at the table corner (x red, y green, z blue)
  render::Triad w;
  w.length_m = 0.035;
  w.radius_m = 0.0012;
  w.on_top = false;
  s.triads.push_back(w);
  // the arm translucent: the plan, the boxes and the paths under its forearm stay readable
  for (const auto& arm : o.arm_at_action)
    for (render::Capsule cap : arm) {
      cap.color.a = std::min(cap.color.a, kArmAlpha);
      s.capsules.push_back(cap);
    }
  for (const auto& X : o.tool_frames_W) {
    render::Triad tr;
    tr.X_WF = X;
    tr.length_m = 0.04;
    s.triads.push_back(tr);
  }
  return s;
}

render::Camera planPerspectiveCamera(const core::TableConfig& t) {
  const double size = std::max(t.size_x_m, t.size_y_m);
  return render::Camera::orbit({0.52 * t.size_x_m, 0.42 * t.size_y_m, -0.01}, 1.75 * size, -112, 52,
                               38);
}

render::Camera planTopDownCamera(const core::TableConfig& t) {
  const double m = 0.01;
  return render::Camera::topDown(-m, t.size_x_m + m, -m, t.size_y_m + m);
}

std::vector<std::string> planNumbers(const planning::Plan& p, const PlanFigureOptions& o) {
  std::vector<std::string> l;
  l.push_back("status: " + statusText(p.status) + (p.reason.empty() ? "" : " (" + p.reason + ")"));
  l.push_back("mode: " + modeText(p.mode) + "    request " + std::to_string(p.request_id) +
              "    seed " + std::to_string(p.seed));
  if (!o.object_label.empty())
    l.push_back("object: " + o.object_label + "  " + fmt("%.1f", 100 * o.dims.x) + " x " +
                fmt("%.1f", 100 * o.dims.y) + " x " + fmt("%.1f", 100 * o.dims.z) + " cm");
  l.push_back("start: " + poseText(p.start));
  l.push_back("goal:  " + poseText(p.goal));
  if (p.status == planning::PlanStatus::Solved || p.status == planning::PlanStatus::Approximate) {
    l.push_back("final: " + poseText(p.final_pose));
    l.push_back("distance to goal: " + fmt("%.2f", 100 * p.distance) + " cm");
  }
  l.push_back("actions: " + std::to_string(p.actions.size()) + "    RRT nodes: " +
              std::to_string(p.tree.size()) + "    in path: " + std::to_string(p.path_nodes.size()) +
              "    targets: " + std::to_string(p.targets));
  l.push_back("cost: " + fmt("%.3f", p.cost) + "    success probability: " +
              fmt("%.3g", p.success_probability) + "    time: " + fmt("%.1f", p.time_ms) + " ms");
  if (p.mode == planning::PlanMode::Mixed)
    l.push_back("push-only cost: " + (p.push_only_cost < 0 ? std::string("none") : fmt("%.3f", p.push_only_cost)) +
                "    with grasp: " + (p.grasp_path_cost < 0 ? std::string("none") : fmt("%.3f", p.grasp_path_cost)));
  const std::size_t shown = std::min<std::size_t>(p.actions.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& a = p.actions[i];
    const char* kind = a.kind == planning::ActionKind::Push    ? "push"
                       : a.kind == planning::ActionKind::Grasp ? "grasp"
                                                               : "place";
    l.push_back(fmt("%2.0f. ", static_cast<double>(i + 1)) + kind + " part " + std::to_string(a.part) +
                ", gripper ori " + std::to_string(a.gripper_ori) + ", p = " + fmt("%.2f", a.probability) +
                " -> " + poseText(a.expected));
  }
  if (shown < p.actions.size())
    l.push_back("... " + std::to_string(p.actions.size() - shown) + " more actions");
  return l;
}

PlanFigure drawPlan(const planning::Plan& plan, const PlanFigureOptions& o) {
  const render::Scene scene = planScene(plan, o);
  const render::RenderOptions ropt{o.view_width, o.view_height, o.supersample};
  PlanFigure f;
  f.perspective = render::renderScene(scene, planPerspectiveCamera(o.table), ropt);

  // top-down: square view, then axes in cm around it
  const int side = o.view_height;
  const render::Camera top = planTopDownCamera(o.table);
  const render::Image top_img = render::renderScene(scene, top, {side, side, o.supersample});
  const int ml = 62, mb = 52, mt = 10, mr = 16;
  render::Canvas tc(side + ml + mr, side + mt + mb, kWhite);
  tc.drawImage(top_img, ml, mt);
  f.top_down_x0 = ml;
  f.top_down_y0 = mt;
  const double cell = o.table.cell_size_m;
  const int nx = static_cast<int>(std::lround(o.table.size_x_m / cell));
  const int ny = static_cast<int>(std::lround(o.table.size_y_m / cell));
  const int step = std::max(nx, ny) > 14 ? 2 : 1;
  const double yb = mt + side, xl = ml;
  tc.line(xl, yb, xl + side, yb, kInk, 1.0);
  tc.line(xl, mt, xl, yb, kInk, 1.0);
  for (int i = 0; i <= nx; i += step) {
    const Eigen::Vector3d p = render::projectToPixel(top, side, side, {i * cell, 0, 0});
    tc.line(ml + p.x(), yb, ml + p.x(), yb + 5, kInk, 1.0);
    tc.text(ml + p.x(), yb + 8, fmt("%.0f", 100 * i * cell), 12, kInk, render::Align::Center,
            render::VAlign::Top);
  }
  for (int j = 0; j <= ny; j += step) {
    const Eigen::Vector3d p = render::projectToPixel(top, side, side, {0, j * cell, 0});
    tc.line(xl - 5, mt + p.y(), xl, mt + p.y(), kInk, 1.0);
    tc.text(xl - 8, mt + p.y(), fmt("%.0f", 100 * j * cell), 12, kInk, render::Align::Right,
            render::VAlign::Middle);
  }
  tc.text(ml + side / 2.0, yb + 38, "x [cm]", 14, kInk, render::Align::Center,
          render::VAlign::Middle);
  tc.textVertical(18, mt + side / 2.0, "y [cm]", 14, kInk);
  f.top_down = tc.image();

  // legend swatches in the colours the lit top faces show
  const render::Light light;
  auto lit = [&](const Color& col) { return render::shade(col, Eigen::Vector3d::UnitZ(), light); };
  const PlanColors& c = o.colors;
  using LE = render::LegendEntry;
  std::vector<LE> legend = {{"start pose", lit(c.start), LE::Swatch::Box},
                            {"goal pose", c.goal, LE::Swatch::OutlinedBox},
                            {"RRT node on the path", lit(c.node), LE::Swatch::Box},
                            {"RRT edges (node to parent)", c.tree.withAlpha(0.9f), LE::Swatch::Line},
                            {"transient state", c.transient, LE::Swatch::OutlinedBox},
                            {"final pose", lit(c.final_pose), LE::Swatch::Box},
                            {"push (part, direction, length)", c.push, LE::Swatch::Arrow},
                            {"object path", c.path, LE::Swatch::Line},
                            {"world frame W at the table corner: x, y, z", Color::rgb8(220, 30, 30), LE::Swatch::Line}};
  bool any_grasp = false;
  for (const auto& a : plan.actions) any_grasp |= a.kind != planning::ActionKind::Push;
  if (any_grasp) legend.push_back({"grasp / place", c.grasp, LE::Swatch::Arrow});
  if (!o.observed.empty()) {
    legend.push_back({"observed state after each action", c.observed, LE::Swatch::OutlinedBox});
    legend.push_back({"observed path", c.observed_path, LE::Swatch::Line});
  }

  // page: title, the two views, then legend and numbers
  std::vector<std::string> numbers = planNumbers(plan, o);
  numbers.insert(numbers.end(), o.extra_lines.begin(), o.extra_lines.end());
  const int gap = 16, title_h = 66;
  render::Canvas probe(10, 10, kWhite);
  const auto [lw, lh] = probe.legendSize(legend, 14);
  const auto [nw, nh] = probe.textBox(0, 0, numbers, 13, false);
  const int views_w = f.perspective.width + gap + f.top_down.width;
  const int W = std::max<int>(views_w, static_cast<int>(lw + gap + nw)) + 2 * gap;
  const int views_h = std::max(f.perspective.height, f.top_down.height);
  const int H = title_h + views_h + gap + static_cast<int>(std::max(lh, nh)) + gap;
  render::Canvas page(W, H, kWhite);
  const std::string title = !o.title.empty() ? o.title
                            : "Push plan (request " + std::to_string(plan.request_id) + "): " +
                                  statusText(plan.status) + ", " + std::to_string(plan.actions.size()) +
                                  " actions";
  page.text(W / 2.0, 22, title, 20, kInk, render::Align::Center, render::VAlign::Middle, true);
  page.drawImage(f.perspective, gap, title_h);
  page.text(gap + f.perspective.width / 2.0, title_h - 6, "(a) perspective view", 15, kInk,
            render::Align::Center, render::VAlign::Bottom, true);
  page.drawImage(f.top_down, gap + f.perspective.width + gap, title_h);
  page.text(gap + f.perspective.width + gap + f.top_down_x0 + side / 2.0, title_h - 6,
            "(b) top view", 15, kInk, render::Align::Center, render::VAlign::Bottom, true);
  const double fy = title_h + views_h + gap;
  page.legend(gap, fy, legend, 14);
  page.textBox(gap + lw + gap, fy, numbers, 13, true);
  f.page = page.image();
  return f;
}

// --- reach maps (fig. 8, fig. 10) ------------------------------------------------------------

namespace {
void checkMap(const reachability::ReachMap& m) {
  if (m.nx <= 0 || m.ny <= 0 || m.nz <= 0 || m.orientations <= 0)
    throw std::invalid_argument("reach map: bad grid " + std::to_string(m.nx) + "x" +
                                std::to_string(m.ny) + "x" + std::to_string(m.nz) + " with " +
                                std::to_string(m.orientations) + " orientations");
  const std::size_t n = static_cast<std::size_t>(m.cells()) * m.orientations;
  if (m.push.size() != n || m.grasp.size() != n)
    throw std::invalid_argument("reach map: " + std::to_string(m.push.size()) + " push and " +
                                std::to_string(m.grasp.size()) + " grasp entries, expected " +
                                std::to_string(n));
}
int countAt(const reachability::ReachMap& m, int cell, bool grasp) {
  const auto& bits = grasp ? m.grasp : m.push;
  int n = 0;
  for (int o = 0; o < m.orientations; ++o) n += bits[m.entry(cell, o)] != 0;
  return n;
}
}  // namespace

render::HeatMap reachCountHeatMap(const reachability::ReachMap& map, int iz, bool grasp,
                                  const std::string& title) {
  checkMap(map);
  if (iz < 0 || iz >= map.nz)
    throw std::invalid_argument("reach map: level " + std::to_string(iz) + " outside 0.." +
                                std::to_string(map.nz - 1));
  render::HeatMap h;
  h.title = title;
  h.cols = map.nx;
  h.rows = map.ny;
  h.vmin = 0;
  h.vmax = map.orientations;
  h.cell_size_m = map.cell_size_m;
  h.origin_W = map.origin_W.head<2>();
  h.value_label = grasp ? "graspable orientations" : "pushable orientations";
  h.cell_px = std::clamp(440 / std::max(map.nx, map.ny), 14, 48);
  h.annotate = h.cell_px >= 26;
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix) h.values.push_back(countAt(map, map.cellIndex(ix, iy, iz), grasp));
  return h;
}

render::HeatMap cellOrientationMatrix(const reachability::ReachMap& map, int cell, bool grasp,
                                      const std::string& title) {
  checkMap(map);
  if (map.orientations != core::kNumOrientations)
    throw std::invalid_argument("reach map: " + std::to_string(map.orientations) +
                                " orientations, the matrix needs 72");
  if (cell < 0 || cell >= map.cells())
    throw std::invalid_argument("reach map: cell " + std::to_string(cell) + " outside the grid");
  render::HeatMap h;
  h.title = title;
  h.cols = core::kYawSteps;
  h.rows = core::kNumOrientations / core::kYawSteps;
  h.vmin = 0;
  h.vmax = 1;
  h.annotate = false;
  h.cell_px = 30;
  h.value_label = grasp ? "graspable" : "pushable";
  for (int r = 0; r < h.rows; ++r) {
    h.row_labels.push_back(core::axisName(core::upAxis(r * core::kYawSteps)) + " up");
    for (int k = 0; k < h.cols; ++k)
      h.values.push_back((grasp ? map.grasp : map.push)[map.entry(cell, r * core::kYawSteps + k)] ? 1 : 0);
  }
  for (int k = 0; k < h.cols; ++k) h.col_labels.push_back(std::to_string(30 * k));
  h.x_label = "yaw γ [deg]";
  h.y_label = "object axis up";
  return h;
}

MapFigure drawMap(const reachability::ReachMap& map, const reachability::ReachMap* compare,
                  const MapFigureOptions& o) {
  MapFigure f;
  const std::string lvl = "z level " + std::to_string(o.level);
  std::vector<render::HeatMap> panels;
  std::vector<std::pair<int, int>> marked;
  if (o.cell) {
    if (o.cell->first < 0 || o.cell->first >= map.nx || o.cell->second < 0 || o.cell->second >= map.ny)
      throw std::invalid_argument("--cell " + std::to_string(o.cell->first) + "," +
                                  std::to_string(o.cell->second) + " outside the " +
                                  std::to_string(map.nx) + "x" + std::to_string(map.ny) + " grid");
    marked.push_back(*o.cell);
  }
  auto add = [&](const reachability::ReachMap& m, const std::string& label) {
    for (bool grasp : {false, true}) {
      render::HeatMap h = reachCountHeatMap(m, o.level, grasp,
                                            label + (grasp ? ": graspability" : ": pushability"));
      h.marked = marked;
      panels.push_back(h);
    }
  };
  add(map, o.label);
  if (compare) add(*compare, o.compare_label);
  f.counts = render::drawHeatMaps(panels, "Reachability of the table cells, " + lvl + " (" +
                                              fmt("%.0f", 100 * map.cell_size_m) + " cm cells)", 2);
  if (o.cell) {
    const int cell = map.cellIndex(o.cell->first, o.cell->second, o.level);
    std::vector<render::HeatMap> detail;
    auto addCell = [&](const reachability::ReachMap& m, const std::string& label) {
      detail.push_back(cellOrientationMatrix(m, cell, false, label + ": pushable"));
      detail.push_back(cellOrientationMatrix(m, cell, true, label + ": graspable"));
    };
    addCell(map, o.label);
    if (compare) {
      checkMap(*compare);
      if (cell >= compare->cells())
        throw std::invalid_argument("--cell outside the compared map's grid");
      addCell(*compare, o.compare_label);
    }
    const Eigen::Vector3d c = map.origin_W + map.cell_size_m * Eigen::Vector3d(o.cell->first + 0.5, o.cell->second + 0.5, o.level + 0.5);
    f.cell_detail = render::drawHeatMaps(
        detail, "Orientations at cell (" + std::to_string(o.cell->first) + ", " +
                    std::to_string(o.cell->second) + ", " + std::to_string(o.level) + "), centre (" +
                    fmt("%.1f", 100 * c.x()) + ", " + fmt("%.1f", 100 * c.y()) + ", " +
                    fmt("%.1f", 100 * c.z()) + ") cm", 2);
  }
  return f;
}

// --- push model rows (fig. 6) ----------------------------------------------------------------

namespace {
void checkRow(const learning::PushModel& m, int ori, int part) {
  if (ori < 0 || ori >= core::kNumOrientations)
    throw std::invalid_argument("--row: orientation " + std::to_string(ori) + " outside 0..71");
  if (part < 0 || part >= m.parts())
    throw std::invalid_argument("--row: part " + std::to_string(part) + " outside 0.." +
                                std::to_string(m.parts() - 1) + " of class " +
                                core::className(m.objectClass()));
  if (!m.pushable(ori, part))
    throw std::invalid_argument("--row: part " + std::to_string(part) +
                                " cannot be pushed in orientation " + std::to_string(ori) +
                                " (it faces the table or up)");
  if (!(m.trials(ori, part) > 0))
    throw std::invalid_argument("--row " + std::to_string(ori) + "," + std::to_string(part) +
                                ": the row has no observations");
}
}  // namespace

render::BarChart pushRowChart(const learning::PushModel& m, int ori, int part, int max_bars) {
  checkRow(m, ori, part);
  const double L = m.trials(ori, part);
  const double prior_p = m.priorAlpha() / (L + learning::kOutcomes * m.priorAlpha());
  struct Item {
    int cell, o;
    double p;
  };
  std::vector<Item> items;
  double shown = 0;
  for (int cell = 0; cell < core::kGridCells; ++cell)
    for (int o = 0; o < core::kNumOrientations; ++o) {
      const double p = m.probability(ori, part, cell, o);
      if (p > prior_p * (1 + 1e-9) + 1e-12) items.push_back({cell, o, p});
    }
  // keep the most likely, then order by cell and orientation
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.p > b.p; });
  if (static_cast<int>(items.size()) > max_bars) items.resize(max_bars);
  std::sort(items.begin(), items.end(),
            [](const Item& a, const Item& b) { return a.cell != b.cell ? a.cell < b.cell : a.o < b.o; });
  render::BarChart c;
  c.title = "Push transition model, " + core::className(m.objectClass()) + ": orientation " +
            orientationText(ori) + ", part " + std::to_string(part);
  c.y_label = "P(cell, orientation | ori, part)";
  c.x_label = "outcome orientation (table II index), grouped by local grid cell";
  for (const auto& it : items) {
    c.bars.push_back({std::to_string(it.o), it.p, cellColor(it.cell), "cell " + std::to_string(it.cell)});
    shown += it.p;
  }
  const learning::PushOutcome best = m.mostLikely(ori, part);
  const auto parts = core::objectParts(m.dims());
  const core::Part& pt = parts.at(part);
  c.notes = {"trials L_P = " + fmt("%.0f", L) + ",  prior alpha = " + fmt("%.3g", m.priorAlpha()),
             "part " + std::to_string(part) + " on facet " + core::axisName(pt.facet) + " (row " +
                 std::to_string(pt.row) + ", col " + std::to_string(pt.col) + ")",
             "most likely: cell " + std::to_string(best.cell) + ", ori " + std::to_string(best.ori) +
                 ", p = " + fmt("%.3f", best.probability),
             "entropy " + fmt("%.2f", m.entropy(ori, part)) + " nats,  mass shown " + fmt("%.3f", shown)};
  return c;
}

render::HeatMap pushRowCellMatrix(const learning::PushModel& m, int ori, int part) {
  checkRow(m, ori, part);
  render::HeatMap h;
  h.title = "P(cell)";
  h.cols = 3;
  h.rows = 3;
  h.vmin = 0;
  h.vmax = 1;
  h.cell_px = 62;
  h.values.assign(9, 0.0);
  for (int cell = 0; cell < core::kGridCells; ++cell) {
    double s = 0;
    for (int o = 0; o < core::kNumOrientations; ++o) s += m.probability(ori, part, cell, o);
    h.values[cell] = s;  // index 3r + c: row 0 (y +1 cell) at the top
  }
  h.col_labels = {"x -1", "x 0", "x +1"};
  h.row_labels = {"y +1", "y 0", "y -1"};
  h.x_label = "local grid (object yaw frame)";
  h.value_label = "probability";
  return h;
}

render::Image drawPushRow(const learning::PushModel& m, int ori, int part) {
  const render::Image bars = render::drawBarChart(pushRowChart(m, ori, part));
  const render::HeatMapFigure cells = render::drawHeatMaps({pushRowCellMatrix(m, ori, part)}, "");
  render::Image right = cells.image;
  return render::hconcat({bars, right}, 10, kWhite);
}

}  // namespace pushgrasp::report
