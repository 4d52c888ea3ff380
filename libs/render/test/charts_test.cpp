// Charts: heat map cell colours follow the values; bar heights follow the values.
#include "pushgrasp/render/charts.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace pushgrasp::render;

namespace {
int channelDiff(const std::array<std::uint8_t, 4>& p, const Color& c) {
  const int e[3] = {int(std::lround(c.r * 255)), int(std::lround(c.g * 255)),
                    int(std::lround(c.b * 255))};
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(p[k]) - e[k]));
  return d;
}
/// The pixel near a cell's upper-left corner (clear of the number printed in the middle).
std::array<std::uint8_t, 4> cellPixel(const HeatMapFigure& f, int panel, int col, int row) {
  const auto& L = f.panels[panel];
  const Eigen::Vector2d c = L.cellCenter(col, row);
  return f.image.at(int(c.x() - 0.3 * L.cell_px), int(c.y() - 0.3 * L.cell_px));
}
}  // namespace

TEST_CASE("render: heat colour map runs dark to bright and clamps", "[charts]") {
  const Color lo = heatColor(0), hi = heatColor(1);
  CHECK(lo.r + lo.g + lo.b < hi.r + hi.g + hi.b);
  CHECK(heatColor(-3) == lo);
  CHECK(heatColor(7) == hi);
  // monotonic brightness (viridis luminance increases)
  double last = -1;
  for (int i = 0; i <= 20; ++i) {
    const Color c = heatColor(i / 20.0);
    const double lum = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    CHECK(lum > last);
    last = lum;
  }
}

TEST_CASE("render: heat map cell colours follow the counts", "[charts]") {
  HeatMap m;
  m.title = "pushability";
  m.cols = 10;
  m.rows = 10;
  m.vmin = 0;
  m.vmax = 72;
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 10; ++ix) m.values.push_back((ix * 7 + iy * 3) % 73);
  HeatMap n = m;
  for (auto& v : n.values) v = 72 - v;
  const HeatMapFigure f = drawHeatMaps({m, n}, "two maps");
  REQUIRE(f.panels.size() == 2);
  for (int p = 0; p < 2; ++p) {
    const HeatMap& h = p == 0 ? m : n;
    for (int iy = 0; iy < 10; ++iy)
      for (int ix = 0; ix < 10; ++ix) {
        const double v = h.values[ix + 10 * iy];
        INFO("panel " << p << " cell " << ix << "," << iy << " value " << v);
        CHECK(channelDiff(cellPixel(f, p, ix, iy), heatColor(v / 72.0)) <= 2);
      }
  }
  // y is up: cell (0, 0) is drawn below cell (0, 9)
  CHECK(f.panels[0].cellCenter(0, 0).y() > f.panels[0].cellCenter(0, 9).y());
  // the two panels differ where the counts differ
  CHECK(cellPixel(f, 0, 3, 3) != cellPixel(f, 1, 3, 3));
}

TEST_CASE("render: labelled matrices put row 0 at the top", "[charts]") {
  HeatMap m;
  m.cols = 3;
  m.rows = 2;
  m.values = {0, 0, 0, 1, 1, 1};
  m.col_labels = {"a", "b", "c"};
  m.row_labels = {"r0", "r1"};
  const HeatMapFigure f = drawHeatMaps({m}, "");
  CHECK(f.panels[0].cellCenter(0, 0).y() < f.panels[0].cellCenter(0, 1).y());
  CHECK(channelDiff(cellPixel(f, 0, 1, 0), heatColor(0)) <= 2);
  CHECK(channelDiff(cellPixel(f, 0, 1, 1), heatColor(1)) <= 2);
}

TEST_CASE("render: heat maps reject inconsistent input", "[charts]") {
  HeatMap m;
  m.cols = 2;
  m.rows = 2;
  m.values = {1, 2, 3};
  CHECK_THROWS_AS(drawHeatMaps({m}, "x"), std::invalid_argument);
  m.values = {1, 2, 3, 4};
  m.vmax = m.vmin;
  CHECK_THROWS_AS(drawHeatMaps({m}, "x"), std::invalid_argument);
  CHECK_THROWS_AS(drawHeatMaps({}, "x"), std::invalid_argument);
}

TEST_CASE("render: bar heights follow the values", "[charts]") {
  BarChart c;
  c.title = "outcomes";
  const Color col = Color::rgb8(200, 30, 30);
  for (double v : {0.1, 0.5, 0.25}) c.bars.push_back({"o", v, col, "cell 4"});
  c.annotate = false;
  const Image im = drawBarChart(c);
  // count red pixels per column; the three bars' maxima keep the value order
  std::vector<int> heights;
  int run = 0, best = 0;
  for (int x = 0; x < im.width; ++x) {
    int n = 0;
    for (int y = 0; y < im.height; ++y) {
      const auto p = im.at(x, y);
      n += p[0] > 180 && p[1] < 60 && p[2] < 60;
    }
    if (n > 0) {
      best = std::max(best, n);
      ++run;
    } else if (run > 0) {
      heights.push_back(best);
      run = best = 0;
    }
  }
  REQUIRE(heights.size() == 3);
  CHECK(heights[1] > heights[2]);
  CHECK(heights[2] > heights[0]);
  CHECK(double(heights[1]) / heights[0] == Approx(5.0).epsilon(0.05));
  c.bars[0].value = -1;
  CHECK_THROWS_AS(drawBarChart(c), std::invalid_argument);
  c.bars.clear();
  CHECK_THROWS_AS(drawBarChart(c), std::invalid_argument);
}
