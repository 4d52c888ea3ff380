#pragma once
// Translation of the project's data into drawings: a plan into a 3D scene and a page (paper
// fig. 9), a reach map into heat maps (fig. 8, fig. 10), a push-model row into a bar chart
// (fig. 6). Kept apart from the CLI so tests can draw from structs they build.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/reachability/reach_map.hpp"
#include "pushgrasp/render/camera.hpp"
#include "pushgrasp/render/charts.hpp"
#include "pushgrasp/render/scene.hpp"

#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::report {

/// The colours of fig. 9.
struct PlanColors {
  render::Color start = render::Color::rgb8(40, 180, 60);         // start pose
  render::Color goal = render::Color::rgb8(215, 35, 35, 0.75f);   // target pose
  render::Color node = render::Color::rgb8(46, 139, 87);          // RRT nodes on the path
  render::Color tree = render::Color::rgb8(46, 139, 87, 0.22f);   // RRT edges
  render::Color transient = render::Color::rgb8(40, 80, 235, 0.28f);  // states between nodes
  render::Color final_pose = render::Color::rgb8(30, 60, 210);    // final pose reached
  render::Color push = render::Color::rgb8(250, 210, 0);          // push arrows
  render::Color grasp = render::Color::rgb8(200, 40, 200);        // grasp markers
  render::Color path = render::Color::rgb8(10, 30, 150);          // the object's path
  render::Color observed = render::Color::rgb8(255, 140, 0, 0.12f);  // executed: observed states
  render::Color observed_path = render::Color::rgb8(230, 110, 0);   // executed: observed path
};

struct PlanFigureOptions {
  core::ObjectDims dims;          // the planned object's box (a plan does not carry it)
  std::string object_label;       // e.g. "SSL glue_stick"
  core::TableConfig table;
  int view_width = 760, view_height = 600;  // each view, px
  int supersample = 3;
  bool draw_tree = true;          // draw the RRT's edges on the table
  /// Optional arm drawing: link capsules (posed by FK) for each action, and the tool frame.
  std::vector<std::vector<render::Capsule>> arm_at_action;
  std::vector<Eigen::Isometry3d> tool_frames_W;
  PlanColors colors;
  /// A captured run: the poses observed after each executed action (drawn orange, with their
  /// path from the start), extra lines for the numbers box, and a page title.
  std::vector<core::ObjectPose> observed;
  std::vector<std::string> extra_lines;
  std::string title;  // empty: "Push plan (request N): status, K actions"
};

/// The 3D scene of a plan: table, start, goal, RRT nodes on the path, the tree's edges, transient
/// states, final pose, push arrows from the pushed part along the push (push length long), the
/// object's path as a line.
render::Scene planScene(const planning::Plan& plan, const PlanFigureOptions& options);
/// The perspective camera of the plan views (looking at the table from the front-left).
render::Camera planPerspectiveCamera(const core::TableConfig& table);
/// The top-down camera of the plan views (the table with a small margin).
render::Camera planTopDownCamera(const core::TableConfig& table);
/// The plan's numbers as lines of text (status, poses, distance, table IV statistics, actions).
std::vector<std::string> planNumbers(const planning::Plan& plan, const PlanFigureOptions& options);

struct PlanFigure {
  render::Image perspective;  // the bare perspective view (options.view_width x view_height)
  render::Image top_down;     // the top-down view with axes in cm
  render::Image page;         // both views, legend and numbers
  /// Where the top-down view's image (without axes) sits in `top_down`, px.
  int top_down_x0 = 0, top_down_y0 = 0;
};
/// Renders both views and lays out the page.
PlanFigure drawPlan(const planning::Plan& plan, const PlanFigureOptions& options);

/// Pushable (grasp = false) or graspable orientation counts of the cells of level `iz`, as a
/// heat map over the table grid with colour range 0..orientations. Cells a shard did not compute
/// show 0. Throws std::invalid_argument for a bad level or an inconsistent map.
render::HeatMap reachCountHeatMap(const reachability::ReachMap& map, int iz, bool grasp,
                                  const std::string& title);
/// The push (grasp) bits of one cell as a 6 x 12 matrix: rows the table II reference axes
/// (orientation / 12), columns the yaw 0..330 deg.
render::HeatMap cellOrientationMatrix(const reachability::ReachMap& map, int cell, bool grasp,
                                      const std::string& title);

struct MapFigureOptions {
  int level = 0;                          // iz
  std::string label = "map";              // panel titles
  std::string compare_label = "compare";
  std::optional<std::pair<int, int>> cell;  // (ix, iy) whose orientations are drawn
};
struct MapFigure {
  render::HeatMapFigure counts;   // push (and grasp) counts, one or two maps
  std::optional<render::HeatMapFigure> cell_detail;
};
/// Fig. 8 (one map) or fig. 10 style comparison (two maps side by side).
MapFigure drawMap(const reachability::ReachMap& map, const reachability::ReachMap* compare,
                  const MapFigureOptions& options);

/// Bars for the observed outcomes of push-model row (ori, part) (fig. 6): one bar per
/// (cell, orientation) above the prior level, grouped by local grid cell, at most `max_bars`
/// (the most likely). Throws std::invalid_argument for a bad ori or part, a part that cannot be
/// pushed in ori, or a row without observations.
render::BarChart pushRowChart(const learning::PushModel& model, int ori, int part,
                              int max_bars = 48);
/// The row's probability per local grid cell as a 3 x 3 matrix in reading order (fig. 1).
render::HeatMap pushRowCellMatrix(const learning::PushModel& model, int ori, int part);
/// The page: bar chart with the 3 x 3 cell marginals beside it.
render::Image drawPushRow(const learning::PushModel& model, int ori, int part);

/// "26 (0°, 90°, 60°)": an orientation index with its table II angles.
std::string orientationText(int ori);
/// "(5.0, 5.0) cm, ori 26 (0°, 90°, 60°)".
std::string poseText(const core::ObjectPose& p);

}  // namespace pushgrasp::report
