#include "pushgrasp/render/charts.hpp"

#include "pushgrasp/render/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pushgrasp::render {

namespace {

const Color kInk = Color::rgb8(30, 30, 30);
const Color kGridInk = Color::rgb8(200, 200, 200);
const Color kWhite{1, 1, 1, 1};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// A value as short text: integers without decimals.
std::string shortNumber(double v) {
  if (std::abs(v - std::round(v)) < 1e-9) return fmt("%.0f", v);
  if (std::abs(v) >= 10) return fmt("%.1f", v);
  return fmt("%.2f", v);
}

/// Tick step of about `target` ticks over [0, range]: 1, 2 or 5 times a power of ten.
double niceStep(double range, int target) {
  const double raw = range / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

double luminance(const Color& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

struct PanelGeom {
  double left = 78, top = 44, bottom = 66, right_gap = 18, bar_w = 18, right = 80;
};

}  // namespace

Color heatColor(double t) {
  // viridis, sampled at nine points and interpolated linearly
  static const int k[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},
                              {44, 113, 142}, {33, 144, 141}, {39, 173, 129},
                              {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(static_cast<int>(std::floor(t)), 7);
  const float f = static_cast<float>(t - i);
  return Color::rgb8(k[i][0], k[i][1], k[i][2]).mix(Color::rgb8(k[i + 1][0], k[i + 1][1], k[i + 1][2]), f);
}

Eigen::Vector2d HeatMapLayout::cellCenter(int col, int row) const {
  const int r = y_up ? rows - 1 - row : row;
  return {x0 + (col + 0.5) * cell_px, y0 + (r + 0.5) * cell_px};
}

HeatMapFigure drawHeatMaps(const std::vector<HeatMap>& panels, const std::string& title,
                           int per_row) {
  if (panels.empty()) throw std::invalid_argument("drawHeatMaps: no panels");
  const PanelGeom g;
  // left margin: tick or row labels plus the vertical axis title
  Canvas probe(8, 8, kWhite);
  auto leftMargin = [&](const HeatMap& p) {
    double w = 0;
    for (const auto& l : p.row_labels) w = std::max(w, probe.textWidth(l, 12));
    return std::max(g.left, w + 52);
  };
  const double title_h = title.empty() ? 8 : 40;
  // sizes
  const std::size_t n_row = per_row > 0 ? static_cast<std::size_t>(per_row) : panels.size();
  std::vector<double> widths, heights;
  for (const auto& p : panels) {
    if (p.cols <= 0 || p.rows <= 0 || p.values.size() != static_cast<std::size_t>(p.cols) * p.rows)
      throw std::invalid_argument("heat map '" + p.title + "': " + std::to_string(p.values.size()) +
                                  " values for " + std::to_string(p.cols) + "x" +
                                  std::to_string(p.rows) + " cells");
    if (!(p.vmax > p.vmin))
      throw std::invalid_argument("heat map '" + p.title + "': empty colour range");
    if (!p.col_labels.empty() && p.col_labels.size() != static_cast<std::size_t>(p.cols))
      throw std::invalid_argument("heat map '" + p.title + "': col_labels size");
    if (!p.row_labels.empty() && p.row_labels.size() != static_cast<std::size_t>(p.rows))
      throw std::invalid_argument("heat map '" + p.title + "': row_labels size");
    const double w = leftMargin(p) + p.cols * p.cell_px + g.right_gap + g.bar_w + g.right;
    const double h = g.top + p.rows * p.cell_px + g.bottom;
    widths.push_back(w);
    heights.push_back(h);
  }
  // panel origins: rows of n_row panels
  std::vector<double> ox(panels.size()), oy(panels.size());
  double total_w = 0, y = title_h;
  for (std::size_t r0 = 0; r0 < panels.size(); r0 += n_row) {
    double x = 10, row_h = 0;
    for (std::size_t k = r0; k < std::min(panels.size(), r0 + n_row); ++k) {
      ox[k] = x;
      oy[k] = y;
      x += widths[k];
      row_h = std::max(row_h, heights[k]);
    }
    total_w = std::max(total_w, x - 10);
    y += row_h;
  }
  const int W = static_cast<int>(std::ceil(total_w + 20));
  const int H = static_cast<int>(std::ceil(y));
  Canvas c(W, H, kWhite);
  if (!title.empty()) c.text(W / 2.0, 24, title, 20, kInk, Align::Center, VAlign::Middle, true);

  HeatMapFigure fig;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const HeatMap& p = panels[k];
    const double px = ox[k];
    const bool metric = p.col_labels.empty() && p.row_labels.empty();
    HeatMapLayout L;
    L.x0 = px + leftMargin(p);
    L.y0 = oy[k] + g.top;
    L.cell_px = p.cell_px;
    L.cols = p.cols;
    L.rows = p.rows;
    L.y_up = metric;
    const double cw = p.cols * L.cell_px, ch = p.rows * L.cell_px;

    c.text(L.x0 + cw / 2, L.y0 - 16, p.title, 16, kInk, Align::Center, VAlign::Middle, true);
    // cells
    for (int row = 0; row < p.rows; ++row)
      for (int col = 0; col < p.cols; ++col) {
        const double v = p.values[col + p.cols * row];
        const Color fill = heatColor((v - p.vmin) / (p.vmax - p.vmin));
        const Eigen::Vector2d ctr = L.cellCenter(col, row);
        const double x = ctr.x() - L.cell_px / 2, y = ctr.y() - L.cell_px / 2;
        c.rect(x, y, L.cell_px, L.cell_px, fill, Color{0, 0, 0, 0});
        if (p.annotate) {
          const Color ink = luminance(fill) > 0.5 ? kInk : kWhite;
          c.text(ctr.x(), ctr.y(), shortNumber(v), std::min(13.0, L.cell_px * 0.36), ink,
                 Align::Center, VAlign::Middle);
        }
      }
    // thin cell borders and frame
    for (int col = 0; col <= p.cols; ++col)
      c.line(L.x0 + col * L.cell_px, L.y0, L.x0 + col * L.cell_px, L.y0 + ch,
             Color{1, 1, 1, 0.35f}, 1.0);
    for (int row = 0; row <= p.rows; ++row)
      c.line(L.x0, L.y0 + row * L.cell_px, L.x0 + cw, L.y0 + row * L.cell_px,
             Color{1, 1, 1, 0.35f}, 1.0);
    c.rect(L.x0, L.y0, cw, ch, Color{0, 0, 0, 0}, kInk, 1.2);
    for (const auto& [mc, mr] : p.marked) {
      if (mc < 0 || mr < 0 || mc >= p.cols || mr >= p.rows) continue;
      const Eigen::Vector2d ctr = L.cellCenter(mc, mr);
      c.rect(ctr.x() - L.cell_px / 2 + 1.5, ctr.y() - L.cell_px / 2 + 1.5, L.cell_px - 3,
             L.cell_px - 3, Color{0, 0, 0, 0}, Color::rgb8(230, 20, 20), 3.0);
    }

    // axes
    const double fs = 12;
    if (metric) {
      const int xstep = p.cols > 14 ? 2 : 1, ystep = p.rows > 14 ? 2 : 1;
      for (int col = 0; col <= p.cols; col += xstep) {
        const double x = L.x0 + col * L.cell_px;
        c.line(x, L.y0 + ch, x, L.y0 + ch + 5, kInk, 1.0);
        c.text(x, L.y0 + ch + 8, shortNumber(100 * (p.origin_W.x() + col * p.cell_size_m)), fs,
               kInk, Align::Center, VAlign::Top);
      }
      for (int row = 0; row <= p.rows; row += ystep) {
        const double y = L.y0 + ch - row * L.cell_px;
        c.line(L.x0 - 5, y, L.x0, y, kInk, 1.0);
        c.text(L.x0 - 8, y, shortNumber(100 * (p.origin_W.y() + row * p.cell_size_m)), fs, kInk,
               Align::Right, VAlign::Middle);
      }
    } else {
      for (int col = 0; col < p.cols && !p.col_labels.empty(); ++col)
        c.text(L.x0 + (col + 0.5) * L.cell_px, L.y0 + ch + 6, p.col_labels[col], fs, kInk,
               Align::Center, VAlign::Top);
      for (int row = 0; row < p.rows && !p.row_labels.empty(); ++row)
        c.text(L.x0 - 8, L.y0 + (row + 0.5) * L.cell_px, p.row_labels[row], fs, kInk,
               Align::Right, VAlign::Middle);
    }
    const std::string xl = !p.x_label.empty() ? p.x_label : (metric ? "x [cm]" : "");
    const std::string yl = !p.y_label.empty() ? p.y_label : (metric ? "y [cm]" : "");
    if (!xl.empty()) c.text(L.x0 + cw / 2, L.y0 + ch + 40, xl, 14, kInk, Align::Center, VAlign::Middle);
    if (!yl.empty()) c.textVertical(L.x0 - leftMargin(p) + 22, L.y0 + ch / 2, yl, 14, kInk);

    // colour bar
    const double bx = L.x0 + cw + g.right_gap;
    const int steps = static_cast<int>(ch);
    for (int i = 0; i < steps; ++i) {
      const double t = 1.0 - (i + 0.5) / steps;
      c.rect(bx, L.y0 + i, g.bar_w, 1.0, heatColor(t), Color{0, 0, 0, 0});
    }
    c.rect(bx, L.y0, g.bar_w, ch, Color{0, 0, 0, 0}, kInk, 1.0);
    const double range = p.vmax - p.vmin;
    const double step = niceStep(range, 4);
    double last = p.vmin - range;
    auto tick = [&](double v) {
      const double y = L.y0 + ch * (1 - (v - p.vmin) / range);
      c.line(bx + g.bar_w, y, bx + g.bar_w + 4, y, kInk, 1.0);
      c.text(bx + g.bar_w + 7, y, shortNumber(v), fs, kInk, Align::Left, VAlign::Middle);
      last = v;
    };
    for (double v = std::ceil(p.vmin / step) * step; v <= p.vmax + 1e-9; v += step) tick(v);
    if (p.vmax - last > 0.35 * step) tick(p.vmax);  // the top of the range, e.g. 72
    if (!p.value_label.empty()) c.textVertical(bx + g.bar_w + 62, L.y0 + ch / 2, p.value_label, 13, kInk);

    fig.panels.push_back(L);
  }
  fig.image = c.image();
  return fig;
}

Image drawBarChart(const BarChart& chart) {
  if (chart.bars.empty()) throw std::invalid_argument("bar chart '" + chart.title + "': no bars");
  double vmax = 0;
  for (const auto& b : chart.bars) {
    if (!(b.value >= 0) || !std::isfinite(b.value))
      throw std::invalid_argument("bar chart '" + chart.title + "': bar '" + b.label +
                                  "' has value " + std::to_string(b.value));
    vmax = std::max(vmax, b.value);
  }
  const double ymax = chart.ymax > 0 ? chart.ymax : (vmax > 0 ? vmax * 1.15 : 1.0);
  // x positions: 4 px between bars, 16 px more between groups
  std::vector<double> xs;
  double x = 0;
  for (std::size_t i = 0; i < chart.bars.size(); ++i) {
    if (i > 0) x += 4 + (chart.bars[i].group != chart.bars[i - 1].group ? 16 : 0);
    xs.push_back(x);
    x += chart.bar_px;
  }
  const double left = 86, top = 56, bottom = 96, right = 30;
  // wide enough for the bars, the title, the axis title and the notes box
  Canvas probe(8, 8, kWhite);
  double min_w = std::max(probe.textWidth(chart.title, 19, true) - 80, probe.textWidth(chart.x_label, 14) + 20);
  if (!chart.notes.empty()) min_w = std::max(min_w, probe.textBox(0, 0, chart.notes, 12, false).first + 40);
  const double plot_w = std::max({x + 12, 300.0, min_w}), plot_h = chart.height_px;
  const int W = static_cast<int>(std::ceil(left + plot_w + right));
  const int H = static_cast<int>(std::ceil(top + plot_h + bottom));
  Canvas c(W, H, kWhite);
  const double x0 = left, y0 = top, yb = top + plot_h;
  c.text(W / 2.0, 26, chart.title, 19, kInk, Align::Center, VAlign::Middle, true);

  // y axis with grid lines
  const double step = niceStep(ymax, 5);
  for (double v = 0; v <= ymax + 1e-12; v += step) {
    const double y = yb - plot_h * v / ymax;
    if (v > 0) c.line(x0, y, x0 + plot_w, y, kGridInk, 1.0, true);
    c.line(x0 - 5, y, x0, y, kInk, 1.0);
    c.text(x0 - 8, y, step < 0.1 ? fmt("%.2f", v) : (step < 1 ? fmt("%.1f", v) : fmt("%.0f", v)),
           12, kInk, Align::Right, VAlign::Middle);
  }
  c.line(x0, y0, x0, yb, kInk, 1.2);
  c.line(x0, yb, x0 + plot_w, yb, kInk, 1.2);
  c.textVertical(24, y0 + plot_h / 2, chart.y_label, 14, kInk);

  // bars
  for (std::size_t i = 0; i < chart.bars.size(); ++i) {
    const auto& b = chart.bars[i];
    const double h = plot_h * std::min(b.value, ymax) / ymax;
    const double bx = x0 + 6 + xs[i];
    c.rect(bx, yb - h, chart.bar_px, h, b.color, Color::rgb8(40, 40, 40), 0.8);
    if (chart.annotate && b.value > 0)
      c.text(bx + chart.bar_px / 2.0, yb - h - 4, fmt(b.value < 0.995 ? "%.2f" : "%.1f", b.value),
             10, kInk, Align::Center, VAlign::Bottom);
    c.text(bx + chart.bar_px / 2.0, yb + 6, b.label, 11, kInk, Align::Center, VAlign::Top);
  }
  // group bands
  std::size_t i = 0;
  while (i < chart.bars.size()) {
    std::size_t j = i;
    while (j + 1 < chart.bars.size() && chart.bars[j + 1].group == chart.bars[i].group) ++j;
    if (!chart.bars[i].group.empty()) {
      const double gx0 = x0 + 6 + xs[i], gx1 = x0 + 6 + xs[j] + chart.bar_px;
      c.line(gx0, yb + 26, gx1, yb + 26, kInk, 1.0);
      c.line(gx0, yb + 22, gx0, yb + 26, kInk, 1.0);
      c.line(gx1, yb + 22, gx1, yb + 26, kInk, 1.0);
      c.text((gx0 + gx1) / 2, yb + 30, chart.bars[i].group, 12, kInk, Align::Center, VAlign::Top,
             true);
    }
    i = j + 1;
  }
  if (!chart.x_label.empty())
    c.text(x0 + plot_w / 2, yb + 70, chart.x_label, 14, kInk, Align::Center, VAlign::Middle);
  if (!chart.notes.empty()) {
    const auto [bw, bh] = c.textBox(0, 0, chart.notes, 12, false);
    (void)bh;
    c.textBox(x0 + plot_w - bw - 4, y0 + 4, chart.notes, 12, true);
  }
  return c.image();
}

}  // namespace pushgrasp::render
