#include "pushgrasp/render/canvas.hpp"

#include <cairo-ft.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace pushgrasp::render {

namespace {

constexpr const char* kFontDir = "/usr/share/fonts/truetype/dejavu/";

/// The two DejaVu faces, loaded once per process and kept for its lifetime.
struct Fonts {
  FT_Library lib = nullptr;
  cairo_font_face_t* regular = nullptr;
  cairo_font_face_t* bold = nullptr;
};

cairo_font_face_t* loadFace(FT_Library lib, const std::string& path) {
  FT_Face face = nullptr;
  if (FT_New_Face(lib, path.c_str(), 0, &face))
    throw std::runtime_error("cannot load font " + path + " (install fonts-dejavu-core)");
  return cairo_ft_font_face_create_for_ft_face(face, 0);
}

const Fonts& fonts() {
  static Fonts f;
  static std::once_flag once;
  std::call_once(once, [] {
    if (FT_Init_FreeType(&f.lib)) throw std::runtime_error("FreeType: init failed");
    f.regular = loadFace(f.lib, fontPath(false));
    f.bold = loadFace(f.lib, fontPath(true));
  });
  return f;
}

void setSource(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

}  // namespace

std::string fontPath(bool bold) {
  const std::string p = std::string(kFontDir) + (bold ? "DejaVuSans-Bold.ttf" : "DejaVuSans.ttf");
  if (!std::filesystem::exists(p))
    throw std::runtime_error("font " + p + " not found (install fonts-dejavu-core)");
  return p;
}

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  cairo_font_options_t* options = nullptr;

  void init(int w, int h) {
    if (w <= 0 || h <= 0)
      throw std::invalid_argument("canvas size must be positive, got " + std::to_string(w) +
                                  "x" + std::to_string(h));
    surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cr = cairo_create(surface);
    // fixed glyph rendering, independent of any desktop settings
    options = cairo_font_options_create();
    cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
    cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
    cairo_set_font_options(cr, options);
  }
  void font(double size, bool bold) const {
    const Fonts& f = fonts();
    cairo_set_font_face(cr, bold ? f.bold : f.regular);
    cairo_set_font_size(cr, size);
  }
  ~Impl() {
    if (options) cairo_font_options_destroy(options);
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }
};

Canvas::Canvas(int width, int height, const Color& background) : impl_(new Impl) {
  impl_->init(width, height);
  setSource(impl_->cr, background);
  cairo_set_operator(impl_->cr, CAIRO_OPERATOR_SOURCE);
  cairo_paint(impl_->cr);
  cairo_set_operator(impl_->cr, CAIRO_OPERATOR_OVER);
}

Canvas::Canvas(const Image& base) : impl_(new Impl) {
  impl_->init(base.width, base.height);
  drawImage(base, 0, 0);
}

Canvas::~Canvas() = default;

int Canvas::width() const { return cairo_image_surface_get_width(impl_->surface); }
int Canvas::height() const { return cairo_image_surface_get_height(impl_->surface); }

void Canvas::drawImage(const Image& image, int x, int y) {
  cairo_surface_flush(impl_->surface);
  unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  const int w = width(), h = height();
  for (int j = 0; j < image.height; ++j) {
    const int dy = y + j;
    if (dy < 0 || dy >= h) continue;
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(dy) * stride);
    for (int i = 0; i < image.width; ++i) {
      const int dx = x + i;
      if (dx < 0 || dx >= w) continue;
      const std::uint8_t* s = &image.rgba[(static_cast<std::size_t>(j) * image.width + i) * 4];
      const std::uint32_t a = s[3];
      // premultiplied ARGB32 "over" the existing pixel
      const std::uint32_t d = row[dx];
      const std::uint32_t da = d >> 24, dr = (d >> 16) & 255, dg = (d >> 8) & 255, db = d & 255;
      const std::uint32_t ra = a + da * (255 - a) / 255;
      const std::uint32_t rr = s[0] * a / 255 + dr * (255 - a) / 255;
      const std::uint32_t rg = s[1] * a / 255 + dg * (255 - a) / 255;
      const std::uint32_t rb = s[2] * a / 255 + db * (255 - a) / 255;
      row[dx] = (ra << 24) | (rr << 16) | (rg << 8) | rb;
    }
  }
  cairo_surface_mark_dirty(impl_->surface);
}

void Canvas::text(double x, double y, std::string_view s, double size_px, const Color& color,
                  Align align, VAlign valign, bool bold) {
  cairo_t* cr = impl_->cr;
  impl_->font(size_px, bold);
  const std::string str(s);
  cairo_text_extents_t te;
  cairo_text_extents(cr, str.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  double ox = x, oy = y;
  if (align == Align::Center) ox -= te.x_advance / 2;
  if (align == Align::Right) ox -= te.x_advance;
  if (valign == VAlign::Top) oy += fe.ascent;
  if (valign == VAlign::Middle) oy += (fe.ascent - fe.descent) / 2;
  if (valign == VAlign::Bottom) oy -= fe.descent;
  setSource(cr, color);
  cairo_move_to(cr, ox, oy);
  cairo_show_text(cr, str.c_str());
  cairo_new_path(cr);
}

void Canvas::textVertical(double x, double y, std::string_view s, double size_px,
                          const Color& color) {
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  text(0, 0, s, size_px, color, Align::Center, VAlign::Middle);
  cairo_restore(cr);
}

double Canvas::textWidth(std::string_view s, double size_px, bool bold) const {
  impl_->font(size_px, bold);
  const std::string str(s);
  cairo_text_extents_t te;
  cairo_text_extents(impl_->cr, str.c_str(), &te);
  return te.x_advance;
}

void Canvas::rect(double x, double y, double w, double h, const Color& fill, const Color& stroke,
                  double line_width) {
  cairo_t* cr = impl_->cr;
  cairo_rectangle(cr, x, y, w, h);
  if (fill.a > 0) {
    setSource(cr, fill);
    cairo_fill_preserve(cr);
  }
  if (stroke.a > 0 && line_width > 0) {
    setSource(cr, stroke);
    cairo_set_line_width(cr, line_width);
    cairo_stroke_preserve(cr);
  }
  cairo_new_path(cr);
}

void Canvas::line(double x0, double y0, double x1, double y1, const Color& color, double width,
                  bool dashed) {
  cairo_t* cr = impl_->cr;
  if (dashed) {
    const double d[2] = {4 * width, 3 * width};
    cairo_set_dash(cr, d, 2, 0);
  }
  setSource(cr, color);
  cairo_set_line_width(cr, width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
}

void Canvas::arrow(double x0, double y0, double x1, double y1, const Color& color, double width) {
  const double dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (len < 1e-9) return;
  const double ux = dx / len, uy = dy / len, head = std::min(0.45 * len, 4.0 * width + 4);
  const double bx = x1 - ux * head, by = y1 - uy * head;
  line(x0, y0, bx, by, color, width);
  cairo_t* cr = impl_->cr;
  const double hw = 0.5 * head;
  setSource(cr, color);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, bx - uy * hw, by + ux * hw);
  cairo_line_to(cr, bx + uy * hw, by - ux * hw);
  cairo_close_path(cr);
  cairo_fill(cr);
}

std::pair<double, double> Canvas::legendSize(const std::vector<LegendEntry>& entries,
                                             double size_px) const {
  double w = 0;
  for (const auto& e : entries) w = std::max(w, textWidth(e.label, size_px));
  const double row = 1.6 * size_px, swatch = 2.2 * size_px, pad = 0.7 * size_px;
  return {pad + swatch + 0.6 * size_px + w + pad, 2 * pad + row * entries.size() - 0.6 * size_px};
}

std::pair<double, double> Canvas::legend(double x, double y,
                                         const std::vector<LegendEntry>& entries,
                                         double size_px) {
  const auto [w, h] = legendSize(entries, size_px);
  rect(x, y, w, h, Color{1, 1, 1, 0.92f}, Color::rgb8(120, 120, 120), 1.0);
  const double row = 1.6 * size_px, swatch = 2.2 * size_px, pad = 0.7 * size_px;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double cy = y + pad + row * i + 0.5 * size_px;
    const double sx = x + pad;
    const Color dark = Color::rgb8(40, 40, 40);
    switch (e.swatch) {
      case LegendEntry::Swatch::Box:
        rect(sx, cy - 0.45 * size_px, swatch, 0.9 * size_px, e.color, dark, 1.0);
        break;
      case LegendEntry::Swatch::OutlinedBox:
        rect(sx, cy - 0.45 * size_px, swatch, 0.9 * size_px, e.color, e.color.withAlpha(1), 1.5);
        break;
      case LegendEntry::Swatch::Line:
        line(sx, cy, sx + swatch, cy, e.color, 3.0);
        break;
      case LegendEntry::Swatch::Arrow:
        arrow(sx, cy, sx + swatch, cy, e.color, 3.0);
        break;
    }
    text(sx + swatch + 0.6 * size_px, cy, e.label, size_px, dark, Align::Left, VAlign::Middle);
  }
  return {w, h};
}

std::pair<double, double> Canvas::textBox(double x, double y,
                                          const std::vector<std::string>& lines, double size_px,
                                          bool draw) {
  double w = 0;
  for (const auto& l : lines) w = std::max(w, textWidth(l, size_px));
  const double pad = 0.7 * size_px, row = 1.45 * size_px;
  const double bw = w + 2 * pad, bh = 2 * pad + row * lines.size() - 0.45 * size_px;
  if (!draw) return {bw, bh};
  rect(x, y, bw, bh, Color{1, 1, 1, 0.92f}, Color::rgb8(120, 120, 120), 1.0);
  for (std::size_t i = 0; i < lines.size(); ++i)
    text(x + pad, y + pad + row * i, lines[i], size_px, Color::rgb8(30, 30, 30), Align::Left,
         VAlign::Top);
  return {bw, bh};
}

Image Canvas::image() const {
  cairo_surface_flush(impl_->surface);
  const unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  Image im;
  im.width = width();
  im.height = height();
  im.rgba.resize(static_cast<std::size_t>(im.width) * im.height * 4);
  for (int y = 0; y < im.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < im.width; ++x) {
      const std::uint32_t p = row[x];
      const std::uint32_t a = p >> 24;
      std::uint8_t* o = &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4];
      const std::uint32_t c[3] = {(p >> 16) & 255, (p >> 8) & 255, p & 255};
      for (int k = 0; k < 3; ++k)
        o[k] = a ? static_cast<std::uint8_t>(std::min<std::uint32_t>(255, (c[k] * 255 + a / 2) / a))
                 : 0;
      o[3] = static_cast<std::uint8_t>(a);
    }
  }
  return im;
}

Image hconcat(const std::vector<Image>& images, int gap, const Color& background) {
  int w = 0, h = 0;
  for (const auto& im : images) {
    w += im.width;
    h = std::max(h, im.height);
  }
  w += gap * (images.empty() ? 0 : static_cast<int>(images.size()) - 1);
  Image out = Image::filled(std::max(w, 1), std::max(h, 1), background);
  int x = 0;
  for (const auto& im : images) {
    blit(out, im, x, 0);
    x += im.width + gap;
  }
  return out;
}

Image vconcat(const std::vector<Image>& images, int gap, const Color& background) {
  int w = 0, h = 0;
  for (const auto& im : images) {
    h += im.height;
    w = std::max(w, im.width);
  }
  h += gap * (images.empty() ? 0 : static_cast<int>(images.size()) - 1);
  Image out = Image::filled(std::max(w, 1), std::max(h, 1), background);
  int y = 0;
  for (const auto& im : images) {
    blit(out, im, 0, y);
    y += im.height + gap;
  }
  return out;
}

Image withTitle(const Image& image, std::string_view title, double size_px) {
  const int strip = static_cast<int>(std::ceil(size_px * 2.0));
  Canvas c(image.width, image.height + strip, Color{1, 1, 1, 1});
  c.drawImage(image, 0, strip);
  c.text(image.width / 2.0, strip / 2.0, title, size_px, Color::rgb8(20, 20, 20), Align::Center,
         VAlign::Middle, true);
  return c.image();
}

}  // namespace pushgrasp::render
