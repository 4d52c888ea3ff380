#pragma once
// 2D charts for the reports: heat maps over the table grid (paper fig. 8 and 10) or over any
// labelled matrix, and bar charts (fig. 6). Drawn with Cairo, axes in cm.

#include "pushgrasp/render/image.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pushgrasp::render {

/// The heat colour map (viridis-like, dark purple -> yellow) at t in [0, 1] (clamped).
Color heatColor(double t);

/// A matrix of values drawn as coloured cells. Either a table grid (metric axes: cell (ix, iy)
/// spans origin + cell_size * [ix, ix+1) x [iy, iy+1) in W, y up, axes labelled in cm) or, when
/// col_labels/row_labels are given, a labelled matrix (row 0 at the top).
struct HeatMap {
  std::string title;
  int cols = 0, rows = 0;       // nx, ny for a table grid
  std::vector<double> values;   // cols * rows, column index fastest: values[col + cols * row]
  double vmin = 0, vmax = 1;    // colour range (vmax > vmin)
  std::string value_label;      // colour bar label, e.g. "pushable orientations"
  bool annotate = true;         // print each value in its cell
  // table grid
  double cell_size_m = 0.03;
  Eigen::Vector2d origin_W = Eigen::Vector2d::Zero();  // lower corner of cell (0, 0), m
  // labelled matrix
  std::vector<std::string> col_labels, row_labels;
  std::string x_label, y_label;  // axis titles (table grid defaults: "x [cm]", "y [cm]")
  int cell_px = 44;              // side of one cell in pixels
  std::vector<std::pair<int, int>> marked;  // (col, row) cells outlined in red
};

/// Pixel layout of a drawn heat map panel, so callers and tests can find a cell.
struct HeatMapLayout {
  double x0 = 0, y0 = 0;  // top-left corner of the cell area in the figure, px
  double cell_px = 0;
  int cols = 0, rows = 0;
  bool y_up = true;       // table grid: row 0 at the bottom
  /// Centre of cell (col, row) in figure pixels.
  Eigen::Vector2d cellCenter(int col, int row) const;
};

struct HeatMapFigure {
  Image image;
  std::vector<HeatMapLayout> panels;
};

/// Draws the panels side by side, each with its own axes and colour bar, under `title`;
/// `per_row` > 0 wraps them into rows of that many panels. Throws std::invalid_argument for
/// inconsistent sizes or an empty colour range.
HeatMapFigure drawHeatMaps(const std::vector<HeatMap>& panels, const std::string& title,
                           int per_row = 0);

/// A bar chart: one bar per entry, grouped (a gap and a group label between groups).
struct BarChart {
  struct Bar {
    std::string label;  // under the bar
    double value = 0;
    Color color = Color::rgb8(60, 110, 190);
    std::string group;  // consecutive bars with the same group share a label band
  };
  std::string title;
  std::string y_label = "probability";
  std::string x_label;
  std::vector<Bar> bars;
  double ymax = 0;          // 0: from the data
  bool annotate = true;     // print values above bars
  int bar_px = 22;
  int height_px = 420;      // plot area height
  std::vector<std::string> notes;  // lines printed in a box at the top right
};

/// Draws a bar chart. Throws std::invalid_argument for no bars or a negative value.
Image drawBarChart(const BarChart& chart);

}  // namespace pushgrasp::render
