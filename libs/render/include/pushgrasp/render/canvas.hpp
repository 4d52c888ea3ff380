#pragma once
// 2D drawing on top of rendered images with Cairo: text in DejaVu Sans (FreeType, loaded from
// the Debian font file so the glyphs do not depend on fontconfig), legends, axes, rectangles.

#include "pushgrasp/render/image.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pushgrasp::render {

enum class Align { Left, Center, Right };
enum class VAlign { Top, Middle, Baseline, Bottom };

/// One legend row: a swatch and its label.
struct LegendEntry {
  enum class Swatch { Box, Line, Arrow, OutlinedBox };
  std::string label;
  Color color;
  Swatch swatch = Swatch::Box;
};

/// The Debian font files used for text (fonts-dejavu-core). Throws std::runtime_error if absent.
std::string fontPath(bool bold);

/// A Cairo image surface with helpers. Coordinates in pixels, (0, 0) the top-left corner.
class Canvas {
 public:
  /// A blank canvas.
  Canvas(int width, int height, const Color& background);
  /// A canvas that starts as a copy of `base`.
  explicit Canvas(const Image& base);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const;
  int height() const;

  /// Draws `image` with its top-left corner at (x, y) (integer pixels, no resampling).
  void drawImage(const Image& image, int x, int y);
  /// Text at (x, y) aligned as asked; size in pixels (em height).
  void text(double x, double y, std::string_view s, double size_px, const Color& color,
            Align align = Align::Left, VAlign valign = VAlign::Baseline, bool bold = false);
  /// Text turned 90 degrees counter-clockwise (for a vertical axis label), centred on (x, y).
  void textVertical(double x, double y, std::string_view s, double size_px, const Color& color);
  /// Width of `s` in pixels.
  double textWidth(std::string_view s, double size_px, bool bold = false) const;
  /// Filled and/or stroked rectangle (alpha 0 skips fill or stroke).
  void rect(double x, double y, double w, double h, const Color& fill, const Color& stroke,
            double line_width = 1.0);
  void line(double x0, double y0, double x1, double y1, const Color& color, double width = 1.0,
            bool dashed = false);
  /// A 2D arrow with a filled head.
  void arrow(double x0, double y0, double x1, double y1, const Color& color, double width = 2.0);
  /// A framed legend with its top-left corner at (x, y); returns its size (w, h).
  std::pair<double, double> legend(double x, double y, const std::vector<LegendEntry>& entries,
                                   double size_px = 14);
  /// Size a legend would take.
  std::pair<double, double> legendSize(const std::vector<LegendEntry>& entries,
                                       double size_px = 14) const;
  /// Lines of text in a framed box (e.g. a plan's numbers); returns its size.
  std::pair<double, double> textBox(double x, double y, const std::vector<std::string>& lines,
                                    double size_px = 13, bool draw = true);

  /// The current pixels as an RGBA image.
  Image image() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Lays images out in a row with `gap` pixels between them on a `background`, tops aligned.
Image hconcat(const std::vector<Image>& images, int gap, const Color& background);
/// Lays images out in a column, left aligned.
Image vconcat(const std::vector<Image>& images, int gap, const Color& background);
/// Adds a title strip above an image.
Image withTitle(const Image& image, std::string_view title, double size_px = 20);

}  // namespace pushgrasp::render
