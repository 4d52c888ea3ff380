// Report figures drawn from structs built here: a known plan shows its colours where the camera
// math puts the poses; heat maps follow the map counts; bar charts follow the model row.
#include "figures.hpp"
#include "policy_page.hpp"

#include "pushgrasp/core/transforms.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/render/renderer.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace pushgrasp;
using render::Color;

namespace {

const core::ObjectDims kSSL{0.03, 0.03, 0.10};

/// The canonical orientation with object +X up (the SSL lies on its side, 3 cm tall).
int lyingOri(int yaw_steps) {
  for (int i = 0; i < core::kNumOrientations; ++i)
    if (core::upAxis(i) == core::Axis::XPos && core::yawStep(i) == 0)
      return core::rotateYaw(i, yaw_steps);
  FAIL("no X-up orientation");
  return 0;
}

planning::PlanAction push(const core::ObjectPose& before, const core::ObjectPose& after,
                          const Eigen::Vector3d& dir) {
  planning::PlanAction a;
  a.kind = planning::ActionKind::Push;
  a.before = before;
  a.expected = after;
  a.push_direction_W = dir;
  a.gripper_position_W = core::objectInWorld(before, kSSL).translation() - 0.015 * dir;
  a.probability = 0.5;
  return a;
}

/// Start at (6, 6) cm, three pushes to (19, 12) cm; goal at (24, 22) cm (an approximate plan).
planning::Plan knownPlan() {
  planning::Plan p;
  p.request_id = 7;
  p.status = planning::PlanStatus::Approximate;
  p.start = {0.06, 0.06, lyingOri(0)};
  p.goal = {0.24, 0.23, lyingOri(3)};
  const core::ObjectPose n1{0.10, 0.07, lyingOri(0)};
  const core::ObjectPose mid{0.14, 0.09, lyingOri(1)};
  p.final_pose = {0.19, 0.12, lyingOri(1)};
  p.actions = {push(p.start, n1, {1, 0, 0}), push(n1, mid, {1, 0.3, 0}),
               push(mid, p.final_pose, {1, 0.6, 0})};
  p.tree = {{p.start, -1}, {n1, 0}, {p.final_pose, 1}, {{0.05, 0.24, lyingOri(2)}, 0}};
  p.path_nodes = {0, 1, 2};
  p.distance = core::poseDistance(p.final_pose, p.goal);
  p.targets = 12;
  p.cost = 1.5;
  p.success_probability = 0.125;
  return p;
}

report::PlanFigureOptions options() {
  report::PlanFigureOptions o;
  o.dims = kSSL;
  o.object_label = "SSL glue_stick";
  o.view_width = 480;
  o.view_height = 380;
  o.supersample = 2;
  return o;
}

int maxDiff(const std::array<std::uint8_t, 4>& p, const Color& c) {
  const int e[3] = {int(std::lround(c.r * 255)), int(std::lround(c.g * 255)), int(std::lround(c.b * 255))};
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(p[k]) - e[k]));
  return d;
}

/// The colour of a box's lit top face, blended over the lit table when transparent.
Color topColor(const Color& fill) {
  const render::Light light;
  const Color top = render::shade(fill, Eigen::Vector3d::UnitZ(), light);
  const Color table = render::shade(render::TableDraw{}.top, Eigen::Vector3d::UnitZ(), light);
  return fill.a >= 1 ? top : table.mix(top, fill.a);
}

/// Pixel on the top face of a pose (its centre moved by `offset_W` in x, y), seen by `cam`.
std::array<std::uint8_t, 4> topPixel(const render::Image& im, const render::Camera& cam,
                                     const core::ObjectPose& pose, Eigen::Vector2d offset_W = {0, 0}) {
  const Eigen::Isometry3d X = core::objectInWorld(pose, kSSL);
  const Eigen::Vector3d top = X.translation() + Eigen::Vector3d(offset_W.x(), offset_W.y(),
                                                                core::restingHeight(kSSL, pose.ori));
  const Eigen::Vector3d px = render::projectToPixel(cam, im.width, im.height, top);
  return im.at(int(px.x()), int(px.y()));
}

bool hasColor(const render::Image& im, const Color& c, int tol) {
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (maxDiff(im.at(x, y), c) <= tol) return true;
  return false;
}

}  // namespace

TEST_CASE("report: plan views show start green and goal red where the poses project", "[report][plan]") {
  const planning::Plan plan = knownPlan();
  const auto o = options();
  const report::PlanFigure f = report::drawPlan(plan, o);
  REQUIRE(f.perspective.width == 480);
  const render::Camera persp = report::planPerspectiveCamera(o.table);
  // points on the top faces (the path line and the arrows start at the box centres, so the
  // start and final are sampled 2-3 cm from the centre along the box): lit colours
  const Eigen::Vector2d off_start(-0.03, -0.005), off_final(0.017, 0.01);
  CHECK(maxDiff(topPixel(f.perspective, persp, plan.start, off_start), topColor(o.colors.start)) <= 12);
  CHECK(maxDiff(topPixel(f.perspective, persp, plan.final_pose, off_final), topColor(o.colors.final_pose)) <= 12);
  {
    const auto g = topPixel(f.perspective, persp, plan.goal);
    const Color e = topColor(o.colors.goal);
    INFO("goal pixel " << int(g[0]) << "," << int(g[1]) << "," << int(g[2]) << " expected " << e.r * 255 << "," << e.g * 255 << "," << e.b * 255);
    CHECK(maxDiff(g, e) <= 14);
  }
  // the top view: crop the axes margin and use the top-down camera
  const render::Camera top = report::planTopDownCamera(o.table);
  render::Image view = render::Image::filled(o.view_height, o.view_height, Color{1, 1, 1, 1});
  for (int y = 0; y < view.height; ++y)
    for (int x = 0; x < view.width; ++x) {
      const auto p = f.top_down.at(x + f.top_down_x0, y + f.top_down_y0);
      std::copy(p.begin(), p.end(), view.rgba.begin() + (y * view.width + x) * 4);
    }
  CHECK(maxDiff(topPixel(view, top, plan.start, off_start), topColor(o.colors.start)) <= 12);
  CHECK(maxDiff(topPixel(view, top, plan.goal), topColor(o.colors.goal)) <= 14);
  CHECK(maxDiff(topPixel(view, top, plan.final_pose, off_final), topColor(o.colors.final_pose)) <= 12);
  // and the start colour is not where the goal is (and vice versa)
  CHECK(maxDiff(topPixel(view, top, plan.goal), topColor(o.colors.start)) > 40);
  CHECK(maxDiff(topPixel(view, top, plan.start, off_start), topColor(o.colors.goal)) > 40);
  // a free table cell shows the table
  CHECK(maxDiff(view.at(int(render::projectToPixel(top, view.width, view.height, {0.285, 0.045, 0}).x()),
                        int(render::projectToPixel(top, view.width, view.height, {0.285, 0.045, 0}).y())),
                topColor(render::TableDraw{}.top)) <= 6);
}

TEST_CASE("report: the plan page is neither blank nor black: table and object colours are there", "[report][plan]") {
  const auto o = options();
  const report::PlanFigure f = report::drawPlan(knownPlan(), o);
  CHECK(f.page.width > f.perspective.width + f.top_down.width);
  CHECK(hasColor(f.page, topColor(render::TableDraw{}.top), 4));
  CHECK(hasColor(f.page, topColor(o.colors.start), 6));
  CHECK(hasColor(f.page, topColor(o.colors.final_pose), 6));
  CHECK(hasColor(f.page, topColor(o.colors.node), 6));
  CHECK(hasColor(f.page, o.colors.push, 30));
  // and a black or blank image would not pass the same checks
  const render::Image black = render::Image::filled(50, 50, Color{0, 0, 0, 1});
  CHECK_FALSE(hasColor(black, topColor(render::TableDraw{}.top), 4));
  CHECK_FALSE(hasColor(render::Image::filled(50, 50, Color{1, 1, 1, 1}), topColor(o.colors.start), 6));
}

TEST_CASE("report: plan scene: one box per distinct pose, push arrows from the part along the push", "[report][plan]") {
  const planning::Plan plan = knownPlan();
  const auto o = options();
  const render::Scene s = report::planScene(plan, o);
  // start, final, n1 (path), mid (transient), goal; the off-path node shows as a tree edge
  CHECK(s.boxes.size() == 5);
  REQUIRE(s.arrows.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK((s.arrows[i].from_W - plan.actions[i].gripper_position_W).norm() < 1e-12);
    const Eigen::Vector3d d = s.arrows[i].to_W - s.arrows[i].from_W;
    CHECK(d.norm() == Approx(o.table.push_length_m));
    CHECK(d.normalized().dot(plan.actions[i].push_direction_W.normalized()) == Approx(1.0));
  }
  // three tree edges (node to parent) on the table and the object's path through the states
  REQUIRE(s.lines.size() == 4);
  for (int i = 0; i < 3; ++i) CHECK(s.lines[i].points_W.size() == 2);
  CHECK((s.lines[2].points_W[1].head<2>() - Eigen::Vector2d(0.05, 0.24)).norm() < 1e-12);
  CHECK(s.lines[3].points_W.size() == 4);
  CHECK(s.lines[3].on_top);
  const auto lines = report::planNumbers(plan, o);
  CHECK(lines.front().find("approximate") != std::string::npos);
  planning::Plan bad = plan;
  bad.path_nodes.push_back(99);
  CHECK_THROWS_AS(report::planScene(bad, o), std::invalid_argument);
  bad = plan;
  bad.goal.ori = 72;
  CHECK_THROWS_AS(report::planScene(bad, o), std::invalid_argument);
}

TEST_CASE("report: the same plan gives byte-identical PNGs", "[report][plan]") {
  const auto o = options();
  const std::string a = render::encodePng(report::drawPlan(knownPlan(), o).page);
  const std::string b = render::encodePng(report::drawPlan(knownPlan(), o).page);
  CHECK(a == b);
  // kept for a person to look at
  core::writeFileAtomic(std::string(PUSHGRASP_BINARY_DIR) + "/report-examples/test_plan.png", a);
  planning::Plan moved = knownPlan();
  moved.start.x += 0.03;
  CHECK(render::encodePng(report::drawPlan(moved, o).page) != a);
}

namespace {
reachability::ReachMap testMap(int (*count)(int, int)) {
  reachability::ReachMap m;
  m.nx = 10;
  m.ny = 10;
  m.nz = 2;
  m.push.assign(m.cells() * 72, 0);
  m.grasp.assign(m.cells() * 72, 0);
  m.done.assign(m.cells(), 1);
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 10; ++ix) {
      const int n = count(ix, iy);
      for (int o = 0; o < n; ++o) m.push[m.entry(m.cellIndex(ix, iy, 0), (o * 5) % 72)] = 1;
      for (int o = 0; o < 72 - n; ++o) m.grasp[m.entry(m.cellIndex(ix, iy, 0), o)] = 1;
      for (int o = 0; o < 72; ++o) m.push[m.entry(m.cellIndex(ix, iy, 1), o)] = 1;  // level 1: all
    }
  return m;
}
int ramp(int ix, int iy) { return (7 * ix + 3 * iy) % 73; }
int all(int, int) { return 72; }

std::array<std::uint8_t, 4> cellPixel(const render::HeatMapFigure& f, int panel, int col, int row) {
  const auto& L = f.panels[panel];
  const Eigen::Vector2d c = L.cellCenter(col, row);
  return f.image.at(int(c.x() - 0.3 * L.cell_px), int(c.y() - 0.3 * L.cell_px));
}
}  // namespace

TEST_CASE("report: map heat map cell colours follow the pushable and graspable counts", "[report][map]") {
  const reachability::ReachMap icub = testMap(ramp), ubi = testMap(all);
  report::MapFigureOptions o;
  o.label = "iCub";
  o.compare_label = "ubiquitous";
  const report::MapFigure f = report::drawMap(icub, &ubi, o);
  REQUIRE(f.counts.panels.size() == 4);
  core::writeFileAtomic(std::string(PUSHGRASP_BINARY_DIR) + "/report-examples/test_map.png", render::encodePng(f.counts.image));  // iCub push, iCub grasp, ubiquitous push, grasp
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 10; ++ix) {
      INFO("cell " << ix << "," << iy);
      CHECK(maxDiff(cellPixel(f.counts, 0, ix, iy), render::heatColor(ramp(ix, iy) / 72.0)) <= 2);
      CHECK(maxDiff(cellPixel(f.counts, 1, ix, iy), render::heatColor((72 - ramp(ix, iy)) / 72.0)) <= 2);
      CHECK(maxDiff(cellPixel(f.counts, 2, ix, iy), render::heatColor(1.0)) <= 2);
    }
  // level 1 is all pushable
  o.level = 1;
  const report::MapFigure f1 = report::drawMap(icub, nullptr, o);
  CHECK(maxDiff(cellPixel(f1.counts, 0, 2, 2), render::heatColor(1.0)) <= 2);
  o.level = 2;
  CHECK_THROWS_AS(report::drawMap(icub, nullptr, o), std::invalid_argument);
}

TEST_CASE("report: a cell's orientation matrix shows its push bits", "[report][map]") {
  const reachability::ReachMap m = testMap(ramp);
  report::MapFigureOptions o;
  o.cell = std::make_pair(3, 4);
  const report::MapFigure f = report::drawMap(m, nullptr, o);
  REQUIRE(f.cell_detail);
  const int cell = m.cellIndex(3, 4, 0);
  for (int ori = 0; ori < 72; ++ori) {
    const bool bit = m.push[m.entry(cell, ori)];
    CHECK(maxDiff(cellPixel(*f.cell_detail, 0, ori % 12, ori / 12), render::heatColor(bit ? 1 : 0)) <= 2);
  }
  o.cell = std::make_pair(10, 0);
  CHECK_THROWS_AS(report::drawMap(m, nullptr, o), std::invalid_argument);
}

TEST_CASE("report: a push-model row becomes bars of its observed outcomes", "[report][model]") {
  learning::PushModel model(kSSL, core::kDefaultD, 0.01);
  const int ori = 36;
  int part = -1;
  for (int k = 0; k < model.parts() && part < 0; ++k)
    if (model.pushable(ori, k)) part = k;
  REQUIRE(part >= 0);
  model.add(ori, part, 2, 36, 6);
  model.add(ori, part, 2, 37, 2);
  model.add(ori, part, 5, 40, 2);
  const render::BarChart c = report::pushRowChart(model, ori, part);
  REQUIRE(c.bars.size() == 3);
  CHECK(c.bars[0].group == "cell 2");
  CHECK(c.bars[0].label == "36");
  CHECK(c.bars[0].value == Approx(model.probability(ori, part, 2, 36)));
  CHECK(c.bars[2].group == "cell 5");
  CHECK(c.bars[0].value > c.bars[1].value);
  const render::HeatMap cells = report::pushRowCellMatrix(model, ori, part);
  CHECK(cells.values[2] > cells.values[5]);
  CHECK(cells.values[5] > cells.values[4]);
  const render::Image im = report::drawPushRow(model, ori, part);
  core::writeFileAtomic(std::string(PUSHGRASP_BINARY_DIR) + "/report-examples/test_model.png", render::encodePng(im));
  CHECK(render::encodePng(im) == render::encodePng(report::drawPushRow(model, ori, part)));
  CHECK_THROWS_AS(report::pushRowChart(model, 72, part), std::invalid_argument);
  CHECK_THROWS_AS(report::pushRowChart(model, ori, model.parts()), std::invalid_argument);
  CHECK_THROWS_AS(report::pushRowChart(model, 0, part), std::invalid_argument);  // no data
}

TEST_CASE("report: the policy's heat maps show the mean and best yaw of each start class", "[report][policy]") {
  planning::Policy pol;
  pol.cell_m = 0.1;
  pol.table_x_m = 0.3;
  pol.table_y_m = 0.2;
  pol.nx = 4;
  pol.ny = 3;
  pol.parts = 10;
  pol.object_class = "SSL";
  pol.goal = {0.1, 0.1, 27};
  pol.value.assign(static_cast<std::size_t>(pol.states()), 0.0f);
  pol.action.assign(static_cast<std::size_t>(pol.states()), {});
  // class c: value (i + 4 j) / 11 * (c + 1) / 6 at yaw 5, half of it at the other yaws
  const auto base = [](int i, int j, int c) { return (i + 4 * j) / 11.0 * (c + 1) / 6.0; };
  for (int ori = 0; ori < 72; ++ori)
    for (int j = 0; j < pol.ny; ++j)
      for (int i = 0; i < pol.nx; ++i)
        pol.value[static_cast<std::size_t>(pol.index(i, j, ori))] =
            static_cast<float>(base(i, j, ori / 12) * (ori % 12 == 5 ? 1.0 : 0.5));
  const auto mean = report::policyHeatMaps(pol, report::YawSummary::Mean);
  const auto best = report::policyHeatMaps(pol, report::YawSummary::Best);
  for (int c = 0; c < 6; ++c) {
    INFO("class " << c);
    const auto& m = mean[static_cast<std::size_t>(c)];
    REQUIRE(m.cols == 4);
    REQUIRE(m.rows == 3);
    CHECK(m.cell_size_m == 0.1);
    CHECK(m.origin_W.x() == Approx(-0.05));  // lattice points at the cell centres
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        CHECK(m.values[static_cast<std::size_t>(i + 4 * j)] == Approx(base(i, j, c) * (11 * 0.5 + 1) / 12).epsilon(1e-6));
        CHECK(best[static_cast<std::size_t>(c)].values[static_cast<std::size_t>(i + 4 * j)] ==
              Approx(base(i, j, c)).epsilon(1e-6));
      }
    // the goal (ori 27: class 2) is outlined in its own class's panel only
    CHECK(m.marked == (c == 2 ? std::vector<std::pair<int, int>>{{1, 1}} : std::vector<std::pair<int, int>>{}));
  }
  const render::HeatMapFigure f = report::drawPolicy(pol, report::YawSummary::Best);
  REQUIRE(f.panels.size() == 6);
  core::writeFileAtomic(std::string(PUSHGRASP_BINARY_DIR) + "/report-examples/test_policy.png", render::encodePng(f.image));
  CHECK(maxDiff(cellPixel(f, 5, 3, 2), render::heatColor(1.0)) <= 2);
  CHECK(maxDiff(cellPixel(f, 0, 0, 0), render::heatColor(0.0)) <= 2);
  CHECK(maxDiff(cellPixel(f, 3, 3, 2), render::heatColor(4.0 / 6.0)) <= 2);
  pol.value.pop_back();
  CHECK_THROWS_AS(report::policyHeatMaps(pol, report::YawSummary::Mean), std::invalid_argument);
}
