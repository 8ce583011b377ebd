// Internal to reports/draw/: the gantry scene drawn with fixed-function OpenGL 1.x into whatever context is
// current (OSMesa today, EGL later), and the camera matrices the renderer and ProjectToPixel share.
#pragma once

#include <array>

#include "reports/draw/render.hpp"

namespace forcebot::reports::detail {

// Column-major 4x4 matrices (OpenGL order).
struct CameraMatrices {
  std::array<double, 16> projection{};
  std::array<double, 16> view{};
};
CameraMatrices MakeCameraMatrices(const GantryScene& scene);

// Draws the scene into the current GL context's framebuffer of width x height pixels;
// line_scale multiplies line widths (the supersampling factor).
void DrawGantryScene(const GantryScene& scene, int width, int height, double line_scale);

}  // namespace forcebot::reports::detail
