#include "pushgrasp/render/renderer.hpp"

// libOSMesa exports the GL 1.x entry points itself: the fixed-function pipeline below needs no
// GetProcAddress and no libGL (linking libGL first makes the image silently black).
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
// Mesa allocates a few hundred bytes once per process (driver screen setup) that it never
// frees; tell LeakSanitizer so sanitizer builds of every program that renders stay clean.
// Weak: a program with its own suppression list keeps it.
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}
extern "C" __attribute__((weak)) const char* __lsan_default_options() {
  return "print_suppressions=0";
}
#endif

namespace pushgrasp::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRoundSegments = 32;  // facets around cylinders, cones and spheres

/// An OSMesa RGBA context with a 24-bit depth buffer, one per thread, made once and kept for the
/// thread's life (Mesa keeps a framebuffer per MakeCurrent that DestroyContext does not free, so
/// a context per image would leak). Each render binds its own colour buffer.
OSMesaContext threadContext() {
  thread_local OSMesaContext ctx = [] {
    const int attribs[] = {OSMESA_FORMAT,       OSMESA_RGBA,           OSMESA_DEPTH_BITS, 24,
                           OSMESA_STENCIL_BITS, 0,                     OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE,      OSMESA_COMPAT_PROFILE, 0};
    return OSMesaCreateContextAttribs(attribs, nullptr);
  }();
  if (!ctx) throw std::runtime_error("OSMesa: cannot create an RGBA context with depth");
  return ctx;
}

/// Binds a fresh width x height RGBA buffer (rows top to bottom) to the thread's context.
class OffscreenContext {
 public:
  OffscreenContext(int width, int height) {
    OSMesaContext ctx = threadContext();
    buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
    if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesa: cannot make a " + std::to_string(width) + "x" +
                               std::to_string(height) + " buffer current");
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top row
    GLint depth_bits = 0;
    glGetIntegerv(GL_DEPTH_BITS, &depth_bits);
    if (depth_bits < 16)
      throw std::runtime_error("OSMesa: no depth buffer (" + std::to_string(depth_bits) + " bits)");
    resetState();
  }
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;
  const std::vector<std::uint8_t>& pixels() const { return buffer_; }

 private:
  /// The fixed-function state a previous render on this thread may have changed.
  static void resetState() {
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_LIGHTING);
    glDisable(GL_COLOR_MATERIAL);
    glDepthMask(GL_TRUE);
    glLineWidth(1.0f);
    glPointSize(1.0f);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
  }
  std::vector<std::uint8_t> buffer_;
};

void color(const Color& c) { glColor4f(c.r, c.g, c.b, c.a); }
void vertex(const Eigen::Vector3d& p) { glVertex3d(p.x(), p.y(), p.z()); }
void normal(const Eigen::Vector3d& n) { glNormal3d(n.x(), n.y(), n.z()); }

/// Two unit vectors orthogonal to `axis` (and to each other).
std::pair<Eigen::Vector3d, Eigen::Vector3d> basisAround(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d helper =
      std::abs(a.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d u = a.cross(helper).normalized();
  return {u, a.cross(u)};
}

/// The eight corners of a box, index bits (x, y, z) = (i & 1, i & 2, i & 4).
std::array<Eigen::Vector3d, 8> boxCorners(const Box& b) {
  std::array<Eigen::Vector3d, 8> c;
  const Eigen::Vector3d h = 0.5 * b.size_m;
  for (int i = 0; i < 8; ++i)
    c[i] = b.X_WB * Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                    (i & 4) ? h.z() : -h.z());
  return c;
}

// box faces as corner quads (counter-clockwise seen from outside): +x, -x, +y, -y, +z, -z
constexpr int kFaces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                              {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};

/// Which faces of a box turn towards the camera.
template <class ToCamera>
std::array<bool, 6> facingFaces(const Box& b, const ToCamera& to_camera) {
  const auto c = boxCorners(b);
  const Eigen::Matrix3d R = b.X_WB.rotation();
  const Eigen::Vector3d normals[6] = {R.col(0), -R.col(0), R.col(1), -R.col(1), R.col(2), -R.col(2)};
  std::array<bool, 6> out{};
  for (int f = 0; f < 6; ++f) {
    const Eigen::Vector3d centre =
        0.25 * (c[kFaces[f][0]] + c[kFaces[f][1]] + c[kFaces[f][2]] + c[kFaces[f][3]]);
    out[f] = normals[f].dot(to_camera(centre)) > 0;
  }
  return out;
}

/// Draws the faces of a box; with `to_camera` set, only the faces turned towards the camera
/// (transparent boxes: the back faces would darken them twice). `to_camera(p)` gives the
/// direction from a point to the eye.
template <class ToCamera>
void drawBoxFacesIf(const Box& b, const ToCamera& to_camera, bool cull) {
  const auto c = boxCorners(b);
  const Eigen::Matrix3d R = b.X_WB.rotation();
  const Eigen::Vector3d normals[6] = {R.col(0), -R.col(0), R.col(1),
                                      -R.col(1), R.col(2), -R.col(2)};
  const std::array<bool, 6> facing = facingFaces(b, to_camera);
  color(b.fill);
  glBegin(GL_QUADS);
  for (int f = 0; f < 6; ++f) {
    if (cull && !facing[f]) continue;
    normal(normals[f]);
    for (int k = 0; k < 4; ++k) vertex(c[kFaces[f][k]]);
  }
  glEnd();
}

void drawBoxFaces(const Box& b) {
  drawBoxFacesIf(b, [](const Eigen::Vector3d&) { return Eigen::Vector3d::Zero(); }, false);
}

/// Draws the box edges; with `only` set, just the edges of the faces it marks.
void drawBoxEdges(const Box& b, int ss, const std::array<bool, 6>* only = nullptr) {
  if (!b.edges) return;
  const auto c = boxCorners(b);
  static constexpr int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                       {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  glDisable(GL_LIGHTING);
  glLineWidth(static_cast<GLfloat>(b.edge_width_px * ss));
  color(b.edge);
  glBegin(GL_LINES);
  auto onFace = [](int f, int corner) {
    for (int k = 0; k < 4; ++k)
      if (kFaces[f][k] == corner) return true;
    return false;
  };
  for (const auto& ed : edges) {
    if (only) {
      bool shown = false;
      for (int f = 0; f < 6; ++f) shown |= (*only)[f] && onFace(f, ed[0]) && onFace(f, ed[1]);
      if (!shown) continue;
    }
    vertex(c[ed[0]]);
    vertex(c[ed[1]]);
  }
  glEnd();
  glEnable(GL_LIGHTING);
}

/// A (possibly tapered) tube from a to b with radii ra, rb, plus an end disc at b if rb > 0 and
/// `cap_b`, and one at a if `cap_a`.
void drawFrustum(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb,
                 bool cap_a, bool cap_b) {
  const Eigen::Vector3d axis = b - a;
  const double len = axis.norm();
  if (len < 1e-12) return;
  const auto [u, v] = basisAround(axis);
  const Eigen::Vector3d dir = axis / len;
  const double slope = (ra - rb) / len;  // normal tilt of a cone
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kRoundSegments; ++i) {
    const double t = 2 * kPi * (i % kRoundSegments) / kRoundSegments;
    const Eigen::Vector3d radial = std::cos(t) * u + std::sin(t) * v;
    normal((radial + slope * dir).normalized());
    vertex(a + ra * radial);
    vertex(b + rb * radial);
  }
  glEnd();
  auto disc = [&](const Eigen::Vector3d& c, double r, const Eigen::Vector3d& n) {
    if (r <= 0) return;
    glBegin(GL_TRIANGLE_FAN);
    normal(n);
    vertex(c);
    for (int i = 0; i <= kRoundSegments; ++i) {
      const int k = n.dot(dir) > 0 ? i : kRoundSegments - i;
      const double t = 2 * kPi * (k % kRoundSegments) / kRoundSegments;
      vertex(c + r * (std::cos(t) * u + std::sin(t) * v));
    }
    glEnd();
  };
  if (cap_a) disc(a, ra, -dir);
  if (cap_b) disc(b, rb, dir);
}

void drawSphere(const Eigen::Vector3d& c, double r) {
  const int stacks = kRoundSegments / 2;
  for (int i = 0; i < stacks; ++i) {
    const double p0 = kPi * i / stacks - kPi / 2, p1 = kPi * (i + 1) / stacks - kPi / 2;
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= kRoundSegments; ++j) {
      const double t = 2 * kPi * (j % kRoundSegments) / kRoundSegments;
      const Eigen::Vector3d n1(std::cos(p1) * std::cos(t), std::cos(p1) * std::sin(t),
                               std::sin(p1));
      const Eigen::Vector3d n0(std::cos(p0) * std::cos(t), std::cos(p0) * std::sin(t),
                               std::sin(p0));
      normal(n1);
      vertex(c + r * n1);
      normal(n0);
      vertex(c + r * n0);
    }
    glEnd();
  }
}

void drawCapsule(const Capsule& c) {
  color(c.color);
  drawFrustum(c.from_W, c.to_W, c.radius_m, c.radius_m, false, false);
  drawSphere(c.from_W, c.radius_m);
  drawSphere(c.to_W, c.radius_m);
}

void drawMesh(const Mesh& m) {
  color(m.color);
  const int n = static_cast<int>(m.vertices_M.size());
  glBegin(GL_TRIANGLES);
  for (const auto& t : m.triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= n || t[1] >= n || t[2] >= n) continue;
    const Eigen::Vector3d a = m.X_WM * m.vertices_M[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d b = m.X_WM * m.vertices_M[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d c = m.X_WM * m.vertices_M[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d nrm = (b - a).cross(c - a);
    if (nrm.norm() < 1e-15) continue;
    normal(nrm.normalized());
    vertex(a);
    vertex(b);
    vertex(c);
  }
  glEnd();
}

void drawArrow(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double r,
               const Color& col) {
  const Eigen::Vector3d d = to - from;
  const double len = d.norm();
  if (len < 1e-9) return;
  const double head = std::min(0.4 * len, 7.0 * r);
  const Eigen::Vector3d neck = to - d / len * head;
  color(col);
  drawFrustum(from, neck, r, r, true, false);
  drawFrustum(neck, to, 2.6 * r, 0.0, true, false);
}

void drawTable(const TableDraw& t, int ss) {
  const double x1 = t.size_x_m, y1 = t.size_y_m, zb = -t.thickness_m;
  // top (pushed back in depth so the grid lines drawn on it win)
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  color(t.top);
  glBegin(GL_QUADS);
  normal({0, 0, 1});
  vertex({0, 0, 0});
  vertex({x1, 0, 0});
  vertex({x1, y1, 0});
  vertex({0, y1, 0});
  glEnd();
  glDisable(GL_POLYGON_OFFSET_FILL);
  // sides and bottom
  color(t.side);
  glBegin(GL_QUADS);
  normal({0, -1, 0});
  vertex({0, 0, zb}), vertex({x1, 0, zb}), vertex({x1, 0, 0}), vertex({0, 0, 0});
  normal({1, 0, 0});
  vertex({x1, 0, zb}), vertex({x1, y1, zb}), vertex({x1, y1, 0}), vertex({x1, 0, 0});
  normal({0, 1, 0});
  vertex({x1, y1, zb}), vertex({0, y1, zb}), vertex({0, y1, 0}), vertex({x1, y1, 0});
  normal({-1, 0, 0});
  vertex({0, y1, zb}), vertex({0, 0, zb}), vertex({0, 0, 0}), vertex({0, y1, 0});
  normal({0, 0, -1});
  vertex({0, 0, zb}), vertex({0, y1, zb}), vertex({x1, y1, zb}), vertex({x1, 0, zb});
  glEnd();
  if (t.cell_size_m <= 0) return;
  // grid lines on the top
  glDisable(GL_LIGHTING);
  glLineWidth(static_cast<GLfloat>(t.grid_width_px * ss));
  color(t.grid);
  glBegin(GL_LINES);
  const int nx = static_cast<int>(std::lround(x1 / t.cell_size_m));
  const int ny = static_cast<int>(std::lround(y1 / t.cell_size_m));
  for (int i = 0; i <= nx; ++i) {
    const double x = std::min(i * t.cell_size_m, x1);
    vertex({x, 0, 0});
    vertex({x, y1, 0});
  }
  for (int j = 0; j <= ny; ++j) {
    const double y = std::min(j * t.cell_size_m, y1);
    vertex({0, y, 0});
    vertex({x1, y, 0});
  }
  glEnd();
  glEnable(GL_LIGHTING);
}

void drawPolyline(const Polyline& l, int ss) {
  if (l.points_W.size() < 2) return;
  glDisable(GL_LIGHTING);
  glLineWidth(static_cast<GLfloat>(l.width_px * ss));
  color(l.color);
  glBegin(GL_LINE_STRIP);
  for (const auto& p : l.points_W) vertex(p);
  glEnd();
  // round joints
  glPointSize(static_cast<GLfloat>(l.width_px * ss));
  glBegin(GL_POINTS);
  for (const auto& p : l.points_W) vertex(p);
  glEnd();
  glEnable(GL_LIGHTING);
}

void drawTriad(const Triad& t) {
  const Eigen::Vector3d o = t.X_WF.translation();
  const Eigen::Matrix3d R = t.X_WF.rotation();
  const Color cols[3] = {Color::rgb8(220, 30, 30), Color::rgb8(30, 170, 30),
                         Color::rgb8(30, 60, 230)};
  for (int k = 0; k < 3; ++k) drawArrow(o, o + t.length_m * R.col(k), t.radius_m, cols[k]);
}

void setupLight(const Light& light) {
  const Eigen::Vector3d d = light.towards_light_W.normalized();
  const GLfloat pos[4] = {static_cast<GLfloat>(d.x()), static_cast<GLfloat>(d.y()),
                          static_cast<GLfloat>(d.z()), 0.0f};
  const GLfloat amb[4] = {light.ambient, light.ambient, light.ambient, 1};
  const GLfloat dif[4] = {light.diffuse, light.diffuse, light.diffuse, 1};
  const GLfloat zero[4] = {0, 0, 0, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, zero);
  glLightfv(GL_LIGHT0, GL_POSITION, pos);  // transformed by the current (view) matrix
  glLightfv(GL_LIGHT0, GL_AMBIENT, amb);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, dif);
  glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHTING);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, zero);
}

}  // namespace

Image renderScene(const Scene& scene, const Camera& camera, const RenderOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.width > 4096 ||
      options.height > 4096)
    throw std::invalid_argument("renderScene: size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " outside 1..4096");
  if (options.supersample < 1 || options.supersample > 4)
    throw std::invalid_argument("renderScene: supersample " +
                                std::to_string(options.supersample) + " outside 1..4");
  const int ss = options.supersample;
  const int W = options.width * ss, H = options.height * ss;
  OffscreenContext ctx(W, H);

  // camera: the same matrices as projectToPixel
  glViewport(0, 0, W, H);
  glMatrixMode(GL_PROJECTION);
  const Eigen::Matrix4d P = camera.projection(static_cast<double>(W) / H);
  glLoadMatrixd(P.data());
  glMatrixMode(GL_MODELVIEW);
  const Eigen::Matrix4d V = camera.view();
  glLoadMatrixd(V.data());

  const Color& bg = scene.background;
  glClearColor(bg.r, bg.g, bg.b, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  setupLight(scene.light);

  // solid geometry
  if (scene.table) drawTable(*scene.table, ss);
  for (const auto& c : scene.capsules)
    if (c.color.a >= 1.0f) drawCapsule(c);
  if (!scene.meshes.empty()) {
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);  // mesh windings vary between files
    for (const auto& m : scene.meshes) drawMesh(m);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  }
  for (const auto& l : scene.lines)
    if (!l.on_top) drawPolyline(l, ss);
  for (const auto& a : scene.arrows)
    if (!a.on_top) drawArrow(a.from_W, a.to_W, a.shaft_radius_m, a.color);
  for (const auto& t : scene.triads)
    if (!t.on_top) drawTriad(t);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  for (const auto& b : scene.boxes)
    if (b.fill.a >= 1.0f) drawBoxFaces(b);
  glDisable(GL_POLYGON_OFFSET_FILL);
  for (const auto& b : scene.boxes)
    if (b.fill.a >= 1.0f) drawBoxEdges(b, ss);

  // transparent boxes, farthest first (stable: ties keep the input order)
  std::vector<std::size_t> order;
  std::vector<double> depth(scene.boxes.size(), 0.0);
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    if (scene.boxes[i].fill.a >= 1.0f) continue;
    order.push_back(i);
    const Eigen::Vector3d p = scene.boxes[i].X_WB.translation();
    depth[i] = (V * Eigen::Vector4d(p.x(), p.y(), p.z(), 1)).z();  // more negative = farther
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
  const bool ortho = camera.kind == Camera::Kind::TopDown;
  const Eigen::Vector3d eye = camera.eye_W;
  const Eigen::Vector3d up_view = Eigen::Vector3d::UnitZ();  // top-down: towards the camera
  auto to_camera = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return ortho ? up_view : Eigen::Vector3d(eye - p);
  };
  glDepthMask(GL_FALSE);
  for (std::size_t i : order) {
    // only the faces and edges turned to the camera: a see-through box, no clutter behind
    drawBoxFacesIf(scene.boxes[i], to_camera, true);
    const std::array<bool, 6> facing = facingFaces(scene.boxes[i], to_camera);
    drawBoxEdges(scene.boxes[i], ss, &facing);
  }
  glDepthMask(GL_TRUE);

  // translucent capsules (an arm drawn over a plan): their nearest surface only, blended once over
  // whatever is behind it: a depth-only pass, then the colour where the depth is the capsules' own
  bool translucent = false;
  for (const auto& c : scene.capsules) translucent |= c.color.a < 1.0f;
  if (translucent) {
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    for (const auto& c : scene.capsules)
      if (c.color.a < 1.0f) drawCapsule(c);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_EQUAL);
    for (const auto& c : scene.capsules)
      if (c.color.a < 1.0f) drawCapsule(c);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
  }

  // overlays: a fresh depth buffer, so they hide each other but nothing else hides them
  glClear(GL_DEPTH_BUFFER_BIT);
  for (const auto& l : scene.lines)
    if (l.on_top) drawPolyline(l, ss);
  for (const auto& a : scene.arrows)
    if (a.on_top) drawArrow(a.from_W, a.to_W, a.shaft_radius_m, a.color);
  for (const auto& t : scene.triads)
    if (t.on_top) drawTriad(t);
  glFinish();

  // box filter down to the output size (integer arithmetic: deterministic)
  const auto& px = ctx.pixels();
  Image out;
  out.width = options.width;
  out.height = options.height;
  out.rgba.resize(static_cast<std::size_t>(out.width) * out.height * 4);
  const int n = ss * ss;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) {
          const std::size_t k = (static_cast<std::size_t>(y * ss + j) * W + (x * ss + i)) * 4;
          for (int c = 0; c < 3; ++c) sum[c] += px[k + c];
        }
      std::uint8_t* o = &out.rgba[(static_cast<std::size_t>(y) * out.width + x) * 4];
      for (int c = 0; c < 3; ++c) o[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
      o[3] = 255;
    }
  return out;
}

Color shade(const Color& c, const Eigen::Vector3d& normal_W, const Light& light) {
  const double nl = std::max(0.0, normal_W.normalized().dot(light.towards_light_W.normalized()));
  const float k = std::min(1.0f, light.ambient + light.diffuse * static_cast<float>(nl));
  return {std::min(1.0f, c.r * k), std::min(1.0f, c.g * k), std::min(1.0f, c.b * k), c.a};
}

std::string rendererName() {
  OffscreenContext ctx(4, 4);
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "unknown";
}

}  // namespace pushgrasp::render
