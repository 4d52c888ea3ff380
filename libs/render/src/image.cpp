#include "pushgrasp/render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace pushgrasp::render {

namespace {
std::uint8_t toByte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}
}  // namespace

Color Color::rgb8(int r, int g, int b, float a) {
  return {static_cast<float>(r) / 255.0f, static_cast<float>(g) / 255.0f,
          static_cast<float>(b) / 255.0f, a};
}

Color Color::mix(const Color& o, float t) const {
  return {r + (o.r - r) * t, g + (o.g - g) * t, b + (o.b - b) * t, a + (o.a - a) * t};
}

Image Image::filled(int width, int height, const Color& fill) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("image size must be positive, got " + std::to_string(width) +
                                "x" + std::to_string(height));
  Image im;
  im.width = width;
  im.height = height;
  im.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  const std::uint8_t px[4] = {toByte(fill.r), toByte(fill.g), toByte(fill.b), toByte(fill.a)};
  for (std::size_t i = 0; i < im.rgba.size(); i += 4) std::memcpy(&im.rgba[i], px, 4);
  return im;
}

std::array<std::uint8_t, 4> Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside a " + std::to_string(width) + "x" +
                            std::to_string(height) + " image");
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

namespace {
void writeToString(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void flushNothing(png_structp) {}
void pngError(png_structp png, png_const_charp msg) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  if (what) *what = msg;
  png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

struct ReadState {
  std::string_view bytes;
  std::size_t pos = 0;
};
void readFromView(png_structp png, png_bytep data, png_size_t n) {
  auto* st = static_cast<ReadState*>(png_get_io_ptr(png));
  if (st->pos + n > st->bytes.size()) png_error(png, "truncated PNG data");
  std::memcpy(data, st->bytes.data() + st->pos, n);
  st->pos += n;
}
}  // namespace

std::string encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw std::invalid_argument("encodePng: image of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " with " +
                                std::to_string(image.rgba.size()) + " bytes");
  std::string out, err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
  if (!png) throw std::runtime_error("encodePng: png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(image.height);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("encodePng: " + err);
  }
  png_set_write_fn(png, &out, writeToString, flushNothing);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(&image.rgba[static_cast<std::size_t>(y) * image.width * 4]);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

Image decodePng(std::string_view bytes, std::string_view name) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8))
    throw std::invalid_argument(std::string(name) + ": not a PNG file");
  std::string err;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
  if (!png) throw std::runtime_error("decodePng: png_create_read_struct failed");
  png_infop info = png_create_info_struct(png);
  ReadState st{bytes, 0};
  Image im;
  std::vector<png_bytep> rows;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::invalid_argument(std::string(name) + ": bad PNG: " + err);
  }
  png_set_read_fn(png, &st, readFromView);
  png_read_info(png, info);
  // normalize every colour type to 8-bit RGBA
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  im.width = static_cast<int>(png_get_image_width(png, info));
  im.height = static_cast<int>(png_get_image_height(png, info));
  im.rgba.resize(static_cast<std::size_t>(im.width) * im.height * 4);
  rows.resize(im.height);
  for (int y = 0; y < im.height; ++y)
    rows[y] = &im.rgba[static_cast<std::size_t>(y) * im.width * 4];
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return im;
}

void blit(Image& dst, const Image& src, int x, int y) {
  for (int j = 0; j < src.height; ++j) {
    const int dy = y + j;
    if (dy < 0 || dy >= dst.height) continue;
    for (int i = 0; i < src.width; ++i) {
      const int dx = x + i;
      if (dx < 0 || dx >= dst.width) continue;
      const std::uint8_t* s = &src.rgba[(static_cast<std::size_t>(j) * src.width + i) * 4];
      std::uint8_t* d = &dst.rgba[(static_cast<std::size_t>(dy) * dst.width + dx) * 4];
      const int a = s[3];
      if (a == 255) {
        std::memcpy(d, s, 4);
        continue;
      }
      // "over" with straight alpha, integer arithmetic (deterministic)
      const int da = d[3];
      const int oa = a + da * (255 - a) / 255;
      for (int c = 0; c < 3; ++c) {
        const int num = s[c] * a * 255 + d[c] * da * (255 - a);
        d[c] = oa ? static_cast<std::uint8_t>(num / (oa * 255)) : 0;
      }
      d[3] = static_cast<std::uint8_t>(oa);
    }
  }
}

}  // namespace pushgrasp::render
