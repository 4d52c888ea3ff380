// Off-screen rendering: a known scene shows its colours where the camera math says they are.
#include "pushgrasp/render/canvas.hpp"
#include "pushgrasp/render/renderer.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace pushgrasp::render;

namespace {

const Color kGreen = Color::rgb8(40, 180, 60);
const Color kRed = Color::rgb8(210, 35, 35);

Box boxAt(double x, double y, const Color& c, double yaw = 0) {
  Box b;
  b.size_m = {0.03, 0.06, 0.03};
  b.X_WB = Eigen::Translation3d(x, y, 0.015) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  b.fill = c;
  return b;
}

Scene knownScene() {
  Scene s;
  s.table = TableDraw{};
  s.boxes.push_back(boxAt(0.06, 0.06, kGreen, 0.5));
  s.boxes.push_back(boxAt(0.24, 0.20, kRed));
  return s;
}

enum class Hue { Green, Red, Table, Other };

Hue classify(const std::array<std::uint8_t, 4>& p) {
  const int r = p[0], g = p[1], b = p[2];
  if (g > 90 && g > r + 50 && g > b + 50) return Hue::Green;
  if (r > 110 && r > g + 70 && r > b + 70) return Hue::Red;
  // the table top: light warm grey
  if (r > 170 && g > 165 && b > 150 && r - b < 40 && r >= b) return Hue::Table;
  return Hue::Other;
}

/// The hue seen in a 5x5 block around a pixel position, if all agree.
Hue blockHue(const Image& im, const Eigen::Vector3d& px) {
  const int cx = static_cast<int>(std::floor(px.x())), cy = static_cast<int>(std::floor(px.y()));
  Hue h = classify(im.at(cx, cy));
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      if (classify(im.at(cx + dx, cy + dy)) != h) return Hue::Other;
  return h;
}

/// True when an image shows the table and both object colours: a blank or black image fails.
bool showsTableAndObjects(const Image& im) {
  bool table = false, green = false, red = false;
  for (int y = 0; y < im.height; y += 2)
    for (int x = 0; x < im.width; x += 2) {
      const Hue h = classify(im.at(x, y));
      table |= h == Hue::Table;
      green |= h == Hue::Green;
      red |= h == Hue::Red;
    }
  return table && green && red;
}

}  // namespace

TEST_CASE("render: perspective render shows start green and goal red where they project", "[render]") {
  const Camera cam = Camera::orbit({0.15, 0.15, 0.0}, 0.65, -110, 50);
  RenderOptions opt;
  opt.width = 400;
  opt.height = 300;
  const Image im = renderScene(knownScene(), cam, opt);
  REQUIRE(im.width == 400);
  REQUIRE(im.height == 300);
  // box top centres (z = 0.03) and a table point in a free cell centre
  CHECK(blockHue(im, projectToPixel(cam, 400, 300, {0.06, 0.06, 0.03})) == Hue::Green);
  CHECK(blockHue(im, projectToPixel(cam, 400, 300, {0.24, 0.20, 0.03})) == Hue::Red);
  CHECK(blockHue(im, projectToPixel(cam, 400, 300, {0.165, 0.255, 0.0})) == Hue::Table);
  CHECK(blockHue(im, projectToPixel(cam, 400, 300, {0.075, 0.225, 0.0})) == Hue::Table);
  CHECK(showsTableAndObjects(im));
}

TEST_CASE("render: top-down render puts W x right and W y up", "[render]") {
  const Camera cam = Camera::topDown(-0.02, 0.32, -0.02, 0.32);
  RenderOptions opt;
  opt.width = 340;
  opt.height = 340;
  const Image im = renderScene(knownScene(), cam, opt);
  const Eigen::Vector3d g = projectToPixel(cam, 340, 340, {0.06, 0.06, 0.03});
  const Eigen::Vector3d r = projectToPixel(cam, 340, 340, {0.24, 0.20, 0.03});
  // 1 px per mm: the start is lower-left of the goal in the image
  CHECK(g.x() == Approx(80).margin(0.6));
  CHECK(g.y() == Approx(340 - 80).margin(0.6));
  CHECK(r.x() < g.x() + 200);
  CHECK(r.y() < g.y());
  CHECK(blockHue(im, g) == Hue::Green);
  CHECK(blockHue(im, r) == Hue::Red);
  // off the box footprint the table shows
  CHECK(blockHue(im, projectToPixel(cam, 340, 340, {0.135, 0.285, 0})) == Hue::Table);
  // off the table the background (white) shows
  const auto bg = im.at(5, 5);
  CHECK(int(bg[0]) == 255);
  CHECK(int(bg[1]) == 255);
  CHECK(int(bg[2]) == 255);
}

TEST_CASE("render: a blank, black or table-only image fails the content check", "[render]") {
  CHECK_FALSE(showsTableAndObjects(Image::filled(100, 100, Color{1, 1, 1, 1})));
  CHECK_FALSE(showsTableAndObjects(Image::filled(100, 100, Color{0, 0, 0, 1})));
  Scene table_only;
  table_only.table = TableDraw{};
  const Image im = renderScene(table_only, Camera::topDown(0, 0.3, 0, 0.3), {200, 200, 2});
  CHECK_FALSE(showsTableAndObjects(im));
  CHECK(showsTableAndObjects(renderScene(knownScene(), Camera::topDown(0, 0.3, 0, 0.3), {200, 200, 2})));
}

TEST_CASE("render: transparent boxes blend with what is behind them", "[render]") {
  Scene s;
  s.table = TableDraw{};
  Box b = boxAt(0.15, 0.15, Color::rgb8(30, 60, 230, 0.3f));
  b.edges = false;
  s.boxes.push_back(b);
  const Camera cam = Camera::topDown(0, 0.3, 0, 0.3);
  const Image im = renderScene(s, cam, {300, 300, 1});
  const Eigen::Vector3d c = projectToPixel(cam, 300, 300, {0.15, 0.15, 0.03});
  const auto p = im.at(int(c.x()), int(c.y()));
  const auto t = im.at(20, 280);  // bare table
  // bluish but brighter than the solid colour: the table shows through
  CHECK(int(p[2]) > int(p[0]) + 20);
  CHECK(int(p[0]) > 60);
  CHECK(int(p[0]) < int(t[0]));
}

TEST_CASE("render: arrows on top stay visible inside a solid box, capsules and lines draw", "[render]") {
  Scene s;
  s.table = TableDraw{};
  s.boxes.push_back(boxAt(0.15, 0.15, kRed));
  Arrow a;
  a.from_W = {0.10, 0.15, 0.02};
  a.to_W = {0.20, 0.15, 0.02};
  a.shaft_radius_m = 0.003;
  s.arrows.push_back(a);
  Capsule cap;
  cap.from_W = {0.05, 0.25, 0.02};
  cap.to_W = {0.25, 0.25, 0.02};
  cap.radius_m = 0.01;
  cap.color = Color::rgb8(40, 180, 60);
  s.capsules.push_back(cap);
  const Camera cam = Camera::topDown(0, 0.3, 0, 0.3);
  const Image im = renderScene(s, cam, {300, 300, 2});
  const auto p = im.at(150, 150);  // the arrow crosses the box centre
  CHECK(int(p[0]) > 180);
  CHECK(int(p[1]) > 150);  // yellow, not red
  CHECK(blockHue(im, projectToPixel(cam, 300, 300, {0.15, 0.25, 0.03})) == Hue::Green);
}

TEST_CASE("render: a translucent capsule lets the box under it show, an opaque one hides it", "[render]") {
  auto scene = [](float alpha) {
    Scene s;
    s.table = TableDraw{};
    Box b = boxAt(0.15, 0.15, kRed);
    b.edges = false;
    s.boxes.push_back(b);
    Capsule cap;  // across the box, above it, and over bare table
    cap.from_W = {0.05, 0.15, 0.05};
    cap.to_W = {0.25, 0.15, 0.05};
    cap.radius_m = 0.01;
    cap.color = Color::rgb8(40, 60, 220, alpha);
    s.capsules.push_back(cap);
    return s;
  };
  const Camera cam = Camera::topDown(0, 0.3, 0, 0.3);
  const Image opaque = renderScene(scene(1.0f), cam, {300, 300, 1});
  const Image glass = renderScene(scene(0.45f), cam, {300, 300, 1});
  const Eigen::Vector3d over_box = projectToPixel(cam, 300, 300, {0.15, 0.15, 0.06});
  const Eigen::Vector3d over_table = projectToPixel(cam, 300, 300, {0.07, 0.15, 0.06});
  const auto o = opaque.at(int(over_box.x()), int(over_box.y()));
  const auto g = glass.at(int(over_box.x()), int(over_box.y()));
  CHECK(int(o[2]) > int(o[0]) + 60);  // blue: the opaque capsule hides the red box
  CHECK(int(g[0]) > int(o[0]) + 50);  // the red box shows through the translucent one
  CHECK(int(g[2]) > 60);              // still tinted by the capsule
  const auto gt = glass.at(int(over_table.x()), int(over_table.y()));
  const auto ot = opaque.at(int(over_table.x()), int(over_table.y()));
  CHECK(int(gt[0]) > int(ot[0]) + 40);  // over the table: the table shows through
  // the nearest surface only, blended once: where a second translucent capsule crosses under the
  // first (over bare table), the pixel is the first's alone, not two layers of tint
  Scene crossed = scene(0.45f);
  Capsule under = crossed.capsules.front();
  under.from_W = {0.07, 0.05, 0.02};
  under.to_W = {0.07, 0.25, 0.02};
  crossed.capsules.push_back(under);
  const Image two = renderScene(crossed, cam, {300, 300, 1});
  const auto gx = two.at(int(over_table.x()), int(over_table.y()));
  for (int c = 0; c < 3; ++c) CHECK(std::abs(int(gx[c]) - int(gt[c])) <= 2);
  // off the capsule nothing changed
  const auto a = opaque.at(150, 40), b = glass.at(150, 40);
  for (int c = 0; c < 3; ++c) CHECK(int(a[c]) == int(b[c]));
}

TEST_CASE("render: the same scene renders to byte-identical PNGs", "[render]") {
  const Camera cam = Camera::orbit({0.15, 0.15, 0.0}, 0.6, -120, 45);
  const std::string a = encodePng(renderScene(knownScene(), cam, {320, 240, 2}));
  const std::string b = encodePng(renderScene(knownScene(), cam, {320, 240, 2}));
  REQUIRE(a.size() > 1000);
  CHECK(a == b);
  // and a different scene gives different bytes
  Scene other = knownScene();
  other.boxes[0].fill = kRed;
  CHECK(encodePng(renderScene(other, cam, {320, 240, 2})) != a);
}

TEST_CASE("render: PNG encode and decode round trip, bad bytes are rejected", "[render]") {
  Image im = Image::filled(7, 5, Color::rgb8(10, 20, 30));
  im.rgba[4 * 8 + 1] = 200;
  const std::string png = encodePng(im);
  CHECK(png.substr(1, 3) == "PNG");
  CHECK(decodePng(png) == im);
  CHECK_THROWS_AS(decodePng("not a png at all"), std::invalid_argument);
  CHECK_THROWS_AS(decodePng(png.substr(0, 40)), std::invalid_argument);
}

TEST_CASE("render: bad render sizes throw std::invalid_argument", "[render]") {
  CHECK_THROWS_AS(renderScene(knownScene(), Camera{}, {0, 100, 1}), std::invalid_argument);
  CHECK_THROWS_AS(renderScene(knownScene(), Camera{}, {100, 100, 9}), std::invalid_argument);
  CHECK_THROWS_AS(Camera::topDown(1, 0, 0, 1), std::invalid_argument);
}

TEST_CASE("render: text is drawn with a real font and changes pixels", "[render][canvas]") {
  Canvas c(200, 60, Color{1, 1, 1, 1});
  c.text(10, 40, "push 3 cm", 24, Color{0, 0, 0, 1});
  const Image im = c.image();
  int dark = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) dark += im.at(x, y)[0] < 100;
  CHECK(dark > 150);
  CHECK(c.textWidth("push 3 cm", 24) > 80);
  CHECK(c.textWidth("push 3 cm", 24) < 160);
  CHECK(rendererName().size() > 0);
}
