#pragma once
// Off-screen OpenGL rendering with OSMesa (compatibility profile, fixed-function pipeline,
// 24-bit depth buffer). No window system and no libGL: libOSMesa provides the GL entry points.

#include "pushgrasp/render/camera.hpp"
#include "pushgrasp/render/image.hpp"
#include "pushgrasp/render/scene.hpp"

namespace pushgrasp::render {

struct RenderOptions {
  int width = 800;       // output pixels
  int height = 600;
  int supersample = 3;   // render at this factor and box-filter down (anti-aliasing), 1..4
};

/// Draws `scene` seen by `camera` into a new image. Solid geometry first, then transparent boxes
/// back to front, then `on_top` arrows, lines and triads. Deterministic: the same input gives
/// the same pixels. Throws std::invalid_argument for a bad size or factor and
/// std::runtime_error when OSMesa cannot make a context.
Image renderScene(const Scene& scene, const Camera& camera, const RenderOptions& options = {});

/// The colour fixed-function lighting gives a surface of colour `c` with outward normal
/// `normal_W` under `light` (ambient + diffuse, no specular): what a face shows in the image.
Color shade(const Color& c, const Eigen::Vector3d& normal_W, const Light& light);

/// The GL_RENDERER string of an OSMesa context (for `--version`-style diagnostics).
std::string rendererName();

}  // namespace pushgrasp::render
