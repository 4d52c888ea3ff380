#pragma once
// Images and PNG files for the reports: an 8-bit RGBA raster, rows top to bottom.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pushgrasp::render {

/// A colour with straight (not premultiplied) alpha, components in [0, 1].
struct Color {
  float r = 0, g = 0, b = 0, a = 1;
  /// From 8-bit components, e.g. Color::rgb8(46, 139, 87) for sea green.
  static Color rgb8(int r, int g, int b, float a = 1.0f);
  /// The same colour with another alpha.
  Color withAlpha(float alpha) const { return {r, g, b, alpha}; }
  /// Linear blend: t = 0 gives *this, t = 1 gives `o`.
  Color mix(const Color& o, float t) const;
  bool operator==(const Color&) const = default;
};

/// An RGBA raster: `rgba` holds width * height * 4 bytes, row 0 is the top row.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  /// A width x height image filled with `fill`. Throws std::invalid_argument for sizes <= 0.
  static Image filled(int width, int height, const Color& fill);
  /// The pixel at column x, row y (0,0 = top left). Throws std::out_of_range outside.
  std::array<std::uint8_t, 4> at(int x, int y) const;
  bool operator==(const Image&) const = default;
};

/// Encodes an image as PNG (8-bit RGBA, no time or text chunks, fixed compression), so the same
/// image always gives the same bytes.
std::string encodePng(const Image& image);
/// Decodes a PNG (any colour type libpng reads) to RGBA. Throws std::invalid_argument naming
/// `name` when the bytes are not a PNG.
Image decodePng(std::string_view bytes, std::string_view name = "png");

/// Pastes `src` into `dst` with its top-left corner at (x, y), alpha-blended, clipped to `dst`.
void blit(Image& dst, const Image& src, int x, int y);

}  // namespace pushgrasp::render
