// The gantry scene in fixed-function OpenGL 1.x (lit boxes with dark edges, floor grid, workspace
// outlines, trajectory traces) and the camera both the renderer and ProjectToPixel use.
// Report time only; lengths in metres, rig frame (x forward, y left, z up).
#include "reports/draw/gl_scene.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "control/common/input_error.hpp"

namespace forcebot::reports {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct V3 {
  double x, y, z;
};
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
V3 Cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 Normalize(V3 a) {
  const double n = std::sqrt(Dot(a, a));
  return n > 0 ? (1.0 / n) * a : a;
}

// Heights derived from the geometry (rig z).
struct Levels {
  double floor, x_rail_bottom, x_rail_top, column_top, x_lo, x_hi;
};
Levels LevelsOf(const GantryGeometry& g) {
  Levels l{};
  l.floor = g.z_min_m - g.floor_below_z_min_m;
  l.x_rail_bottom = l.floor + 0.10;
  l.x_rail_top = l.x_rail_bottom + 0.06;
  l.column_top = g.z_max_m + 0.20;
  const double reach = 0.5 * g.platform_length_m + g.frame_margin_m;
  l.x_lo = g.x_min_m - reach;
  l.x_hi = g.x_max_m + reach;
  return l;
}

// Axis-aligned bounds of everything drawn (frame, columns at both ends of travel, platforms).
void SceneBounds(const GantryGeometry& g, V3& lo, V3& hi) {
  const Levels l = LevelsOf(g);
  const double y_out = 0.5 * g.foot_spacing_m + g.outboard_offset_m + g.rail_section_m;
  lo = {l.x_lo, -y_out, l.floor};
  hi = {l.x_hi, y_out, l.column_top};
}

std::array<double, 16> Multiply(const std::array<double, 16>& a, const std::array<double, 16>& b) {
  std::array<double, 16> r{};
  for (int c = 0; c < 4; ++c) {
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = s;
    }
  }
  return r;
}

// Clip-space transform of p by column-major m; returns false if behind the camera.
bool ToNdc(const std::array<double, 16>& m, V3 p, double& nx, double& ny) {
  const double x = m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12];
  const double y = m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13];
  const double w = m[3] * p.x + m[7] * p.y + m[11] * p.z + m[15];
  if (w <= 1e-9) return false;
  nx = x / w;
  ny = y / w;
  return true;
}

std::array<double, 16> LookAt(V3 eye, V3 target) {
  const V3 f = Normalize(target - eye);
  const V3 s = Normalize(Cross(f, V3{0, 0, 1}));
  const V3 u = Cross(s, f);
  return {s.x, u.x, -f.x, 0, s.y, u.y, -f.y, 0, s.z, u.z, -f.z, 0, -Dot(s, eye), -Dot(u, eye), Dot(f, eye), 1};
}

std::array<double, 16> Perspective(double fov_y_deg, double aspect, double near_m, double far_m) {
  const double f = 1.0 / std::tan(0.5 * fov_y_deg * kPi / 180.0);
  return {f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far_m + near_m) / (near_m - far_m), -1,
          0, 0, 2 * far_m * near_m / (near_m - far_m), 0};
}

// ---------------------------------------------------------------- drawing helpers

struct Rgb {
  double r, g, b;
};
Rgb FromBytes(int r, int g, int b) { return {r / 255.0, g / 255.0, b / 255.0}; }

const Rgb kFrame = FromBytes(88, 94, 104);
const Rgb kRail = FromBytes(178, 184, 192);
const Rgb kCarriage = FromBytes(72, 92, 124);
const Rgb kArm = FromBytes(128, 134, 142);
const Rgb kSensor = FromBytes(36, 36, 40);
const Rgb kPlatform = FromBytes(236, 186, 36);
const Rgb kFloor = FromBytes(240, 240, 238);
const Rgb kFloorGrid = FromBytes(214, 214, 212);
const Rgb kWorkspace = FromBytes(150, 150, 150);
const Rgb kLeftTrace = FromBytes(0, 114, 178);
const Rgb kRightTrace = FromBytes(213, 94, 0);

void Colour(const Rgb& c, double scale = 1.0) {
  glColor3d(std::min(1.0, c.r * scale), std::min(1.0, c.g * scale), std::min(1.0, c.b * scale));
}

// A lit box with darker edges.
void Box(double x0, double x1, double y0, double y1, double z0, double z1, const Rgb& c, double line_scale) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  if (z0 > z1) std::swap(z0, z1);
  glEnable(GL_LIGHTING);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  Colour(c);
  glBegin(GL_QUADS);
  glNormal3d(1, 0, 0);
  glVertex3d(x1, y0, z0); glVertex3d(x1, y1, z0); glVertex3d(x1, y1, z1); glVertex3d(x1, y0, z1);
  glNormal3d(-1, 0, 0);
  glVertex3d(x0, y0, z0); glVertex3d(x0, y0, z1); glVertex3d(x0, y1, z1); glVertex3d(x0, y1, z0);
  glNormal3d(0, 1, 0);
  glVertex3d(x0, y1, z0); glVertex3d(x0, y1, z1); glVertex3d(x1, y1, z1); glVertex3d(x1, y1, z0);
  glNormal3d(0, -1, 0);
  glVertex3d(x0, y0, z0); glVertex3d(x1, y0, z0); glVertex3d(x1, y0, z1); glVertex3d(x0, y0, z1);
  glNormal3d(0, 0, 1);
  glVertex3d(x0, y0, z1); glVertex3d(x1, y0, z1); glVertex3d(x1, y1, z1); glVertex3d(x0, y1, z1);
  glNormal3d(0, 0, -1);
  glVertex3d(x0, y0, z0); glVertex3d(x0, y1, z0); glVertex3d(x1, y1, z0); glVertex3d(x1, y0, z0);
  glEnd();
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_LIGHTING);
  Colour(c, 0.45);
  glLineWidth(static_cast<float>(1.0 * line_scale));
  glBegin(GL_LINES);
  const double xs[2] = {x0, x1}, ys[2] = {y0, y1}, zs[2] = {z0, z1};
  for (double y : ys) {
    for (double z : zs) {
      glVertex3d(x0, y, z);
      glVertex3d(x1, y, z);
    }
  }
  for (double x : xs) {
    for (double z : zs) {
      glVertex3d(x, y0, z);
      glVertex3d(x, y1, z);
    }
  }
  for (double x : xs) {
    for (double y : ys) {
      glVertex3d(x, y, z0);
      glVertex3d(x, y, z1);
    }
  }
  glEnd();
}

void DrawGantry(const GantryGeometry& g, const FootPose& foot, double side, double line_scale) {
  const Levels l = LevelsOf(g);
  const double rs = g.rail_section_m;
  const double y_c = side * 0.5 * g.foot_spacing_m;
  const double y_r = y_c + side * g.outboard_offset_m;
  // Frame: base rails on the floor under the X rail and under the platform line, cross members at
  // the ends, uprights carrying the X rail.
  Box(l.x_lo, l.x_hi, y_r - 0.5 * rs, y_r + 0.5 * rs, l.floor, l.floor + 0.04, kFrame, line_scale);
  Box(l.x_lo, l.x_hi, y_c - 0.5 * rs, y_c + 0.5 * rs, l.floor, l.floor + 0.04, kFrame, line_scale);
  for (double x : {l.x_lo, l.x_hi - rs}) {
    Box(x, x + rs, y_c, y_r, l.floor, l.floor + 0.04, kFrame, line_scale);
    Box(x, x + rs, y_r - 0.5 * rs, y_r + 0.5 * rs, l.floor + 0.04, l.x_rail_bottom, kFrame, line_scale);
  }
  // X rail and carriage.
  Box(l.x_lo, l.x_hi, y_r - 0.5 * rs, y_r + 0.5 * rs, l.x_rail_bottom, l.x_rail_top, kRail, line_scale);
  const double cx = foot.x_m;
  const double carriage_top = l.x_rail_top + 0.05;
  Box(cx - 0.10, cx + 0.10, y_r - 0.5 * rs - 0.02, y_r + 0.5 * rs + 0.02, l.x_rail_top, carriage_top, kCarriage,
      line_scale);
  // Z rail (column) on the X carriage, Z carriage on its inboard face.
  Box(cx - 0.5 * rs, cx + 0.5 * rs, y_r - 0.5 * rs, y_r + 0.5 * rs, carriage_top, l.column_top, kRail, line_scale);
  const double sensor_top = foot.z_m - g.platform_thickness_m;
  const double sensor_bottom = sensor_top - g.sensor_height_m;
  const double arm_top = sensor_bottom, arm_bottom = arm_top - 0.035;
  const double zc = 0.5 * (arm_top + arm_bottom);
  const double inboard_face = y_r - side * 0.5 * rs;
  const double carriage_inner = inboard_face - side * 0.05;
  Box(cx - 0.07, cx + 0.07, inboard_face, carriage_inner, zc - 0.07, zc + 0.07, kCarriage, line_scale);
  // Arm from the Z carriage to under the platform centre, sensor, platform.
  Box(cx - 0.035, cx + 0.035, carriage_inner, y_c - side * 0.02, arm_bottom, arm_top, kArm, line_scale);
  const double s = 0.5 * g.sensor_size_m;
  Box(cx - s, cx + s, y_c - s, y_c + s, sensor_bottom, sensor_top, kSensor, line_scale);
  Box(cx - 0.5 * g.platform_length_m, cx + 0.5 * g.platform_length_m, y_c - 0.5 * g.platform_width_m,
      y_c + 0.5 * g.platform_width_m, sensor_top, foot.z_m, kPlatform, line_scale);
}

void DrawFloor(const GantryGeometry& g, double line_scale) {
  V3 lo{}, hi{};
  SceneBounds(g, lo, hi);
  const double pad = 0.25;
  const double z = lo.z;
  glDisable(GL_LIGHTING);
  Colour(kFloor);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 2.0f);
  glBegin(GL_QUADS);
  glVertex3d(lo.x - pad, lo.y - pad, z);
  glVertex3d(hi.x + pad, lo.y - pad, z);
  glVertex3d(hi.x + pad, hi.y + pad, z);
  glVertex3d(lo.x - pad, hi.y + pad, z);
  glEnd();
  glDisable(GL_POLYGON_OFFSET_FILL);
  Colour(kFloorGrid);
  glLineWidth(static_cast<float>(line_scale));
  glBegin(GL_LINES);
  const double step = 0.25;
  for (double x = std::ceil((lo.x - pad) / step) * step; x <= hi.x + pad; x += step) {
    glVertex3d(x, lo.y - pad, z);
    glVertex3d(x, hi.y + pad, z);
  }
  for (double y = std::ceil((lo.y - pad) / step) * step; y <= hi.y + pad; y += step) {
    glVertex3d(lo.x - pad, y, z);
    glVertex3d(hi.x + pad, y, z);
  }
  glEnd();
  // "Forward" arrow on the floor in front of the rig (+x, the walking direction).
  glColor3d(0.55, 0.55, 0.55);
  const double x0 = hi.x + 0.02, x1 = hi.x + 0.14, x2 = hi.x + 0.22, w = 0.025, hw = 0.06;
  const double zf = z + 0.001;
  glBegin(GL_QUADS);
  glVertex3d(x0, -w, zf);
  glVertex3d(x1, -w, zf);
  glVertex3d(x1, w, zf);
  glVertex3d(x0, w, zf);
  glEnd();
  glBegin(GL_TRIANGLES);
  glVertex3d(x1, -hw, zf);
  glVertex3d(x2, 0, zf);
  glVertex3d(x1, hw, zf);
  glEnd();
}

// The platform-top workspace (x and z travel) as a thin rectangle in each foot's plane.
void DrawWorkspace(const GantryGeometry& g, double y, double line_scale) {
  glDisable(GL_LIGHTING);
  Colour(kWorkspace);
  glLineWidth(static_cast<float>(line_scale));
  glEnable(GL_LINE_STIPPLE);
  glLineStipple(static_cast<GLint>(std::max(1.0, 2 * line_scale)), 0x5555);
  glBegin(GL_LINE_LOOP);
  glVertex3d(g.x_min_m, y, g.z_min_m);
  glVertex3d(g.x_max_m, y, g.z_min_m);
  glVertex3d(g.x_max_m, y, g.z_max_m);
  glVertex3d(g.x_min_m, y, g.z_max_m);
  glEnd();
  glDisable(GL_LINE_STIPPLE);
}

void DrawTrace(const FootPose& foot, double y, const Rgb& c, double line_scale) {
  if (foot.trace_x_m.size() < 2) return;
  glDisable(GL_LIGHTING);
  Colour(c);
  glLineWidth(static_cast<float>(2.5 * line_scale));
  glBegin(GL_LINE_STRIP);
  for (std::size_t k = 0; k < foot.trace_x_m.size(); ++k) {
    if (!std::isfinite(foot.trace_x_m[k]) || !std::isfinite(foot.trace_z_m[k])) continue;
    glVertex3d(foot.trace_x_m[k], y, foot.trace_z_m[k] + 0.002);
  }
  glEnd();
}

}  // namespace

double LeftFootY(const GantryGeometry& rig) { return 0.5 * rig.foot_spacing_m; }
double RightFootY(const GantryGeometry& rig) { return -0.5 * rig.foot_spacing_m; }

void CheckScene(const GantryScene& s) {
  auto bad = [](const std::string& what) { throw InputError("gantry scene: " + what); };
  if (s.width_px < 16 || s.height_px < 16 || s.width_px > 4096 || s.height_px > 4096) {
    bad("size " + std::to_string(s.width_px) + "x" + std::to_string(s.height_px) + " outside 16..4096 px");
  }
  if (s.supersample < 1 || s.supersample > 4) bad("supersample must be 1..4");
  const GantryGeometry& g = s.rig;
  if (!(g.x_max_m > g.x_min_m) || !(g.z_max_m > g.z_min_m)) bad("rig travel: need x_max_m > x_min_m and z_max_m > z_min_m");
  if (!(g.foot_spacing_m > g.platform_width_m)) bad("rig.foot_spacing_m must exceed platform_width_m");
  if (!(g.outboard_offset_m > 0.5 * g.platform_width_m + g.rail_section_m)) {
    bad("rig.outboard_offset_m must clear half the platform width plus a rail section");
  }
  if (!(g.platform_length_m > 0 && g.platform_thickness_m > 0 && g.sensor_height_m > 0 && g.rail_section_m > 0 &&
        g.floor_below_z_min_m > 0.2)) {
    bad("rig component sizes must be positive (floor_below_z_min_m > 0.2 m)");
  }
  for (const auto* foot : {&s.left, &s.right}) {
    const char* name = foot == &s.left ? "left" : "right";
    if (!std::isfinite(foot->x_m) || !std::isfinite(foot->z_m)) bad(std::string(name) + " platform position is not finite");
    if (foot->trace_x_m.size() != foot->trace_z_m.size()) {
      bad(std::string(name) + " trace has " + std::to_string(foot->trace_x_m.size()) + " x but " +
          std::to_string(foot->trace_z_m.size()) + " z values");
    }
  }
  if (!(s.camera.fov_y_deg > 5 && s.camera.fov_y_deg < 120)) bad("camera.fov_y_deg must be within 5..120");
}

namespace detail {

CameraMatrices MakeCameraMatrices(const GantryScene& scene) {
  V3 lo{}, hi{};
  SceneBounds(scene.rig, lo, hi);
  const V3 target = 0.5 * (lo + hi);
  const double az = scene.camera.azimuth_deg * kPi / 180.0, el = scene.camera.elevation_deg * kPi / 180.0;
  const V3 dir{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const double aspect = static_cast<double>(scene.width_px) / scene.height_px;
  const V3 half = 0.5 * (hi - lo);
  const double radius = std::sqrt(Dot(half, half));
  // shift_x/y: the image-plane offset (NDC) that centres the fitted rig in the view.
  double shift_x = 0, shift_y = 0;
  auto build = [&](double d) {
    CameraMatrices m;
    const double near_m = std::max(0.05, d - 2 * radius), far_m = d + 2 * radius;
    m.projection = Perspective(scene.camera.fov_y_deg, aspect, near_m, far_m);
    // NDC translation folded in: x_ndc becomes x_ndc - shift_x (column 2 is multiplied by z_eye = -w).
    m.projection[8] = shift_x;
    m.projection[9] = shift_y;
    m.view = LookAt(target + d * dir, target);
    return m;
  };
  if (scene.camera.distance_m > 0) return build(scene.camera.distance_m);
  // Fit: the nearest distance at which every corner of the frame, and of the columns and platforms over
  // their whole travel, lands inside 95% of the view (the same for every pose, so frames of a replay
  // do not zoom).
  const GantryGeometry& g = scene.rig;
  const Levels lv = LevelsOf(g);
  std::vector<V3> fit_points;
  for (int k = 0; k < 8; ++k) {
    fit_points.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? lv.x_rail_top + 0.05 : lo.z});
  }
  const double col_y = 0.5 * g.foot_spacing_m + g.outboard_offset_m + 0.5 * g.rail_section_m;
  for (double x : {g.x_min_m - 0.5 * g.platform_length_m, g.x_max_m + 0.5 * g.platform_length_m}) {
    for (double y : {-col_y, col_y}) {
      fit_points.push_back({x, y, lv.column_top});
      fit_points.push_back({x, y * 0.3, g.z_max_m});
    }
  }
  auto fits = [&](double d) {
    const CameraMatrices m = build(d);
    const auto pv = Multiply(m.projection, m.view);
    for (const V3& c : fit_points) {
      double nx = 0, ny = 0;
      if (!ToNdc(pv, c, nx, ny) || std::fabs(nx) > 0.95 || std::fabs(ny) > 0.95) return false;
    }
    return true;
  };
  const double fov_min = std::min(scene.camera.fov_y_deg * kPi / 180.0,
                                  2 * std::atan(std::tan(0.5 * scene.camera.fov_y_deg * kPi / 180.0) * aspect));
  double d = radius / std::sin(0.5 * fov_min) * 1.2;
  for (int pass = 0; pass < 3; ++pass) {
    double far_d = radius / std::sin(0.5 * fov_min) * 1.6, near_d = radius * 1.05;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (near_d + far_d);
      (fits(mid) ? far_d : near_d) = mid;
    }
    d = far_d;
    // Centre the fit points' projected bounds, then fit again.
    const CameraMatrices m = build(d);
    const auto pv = Multiply(m.projection, m.view);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const V3& c : fit_points) {
      double nx = 0, ny = 0;
      if (!ToNdc(pv, c, nx, ny)) continue;
      x0 = std::min(x0, nx);
      x1 = std::max(x1, nx);
      y0 = std::min(y0, ny);
      y1 = std::max(y1, ny);
    }
    shift_x += 0.5 * (x0 + x1);
    shift_y += 0.5 * (y0 + y1);
  }
  return build(d);
}

void DrawGantryScene(const GantryScene& scene, int width, int height, double line_scale) {
  const CameraMatrices m = MakeCameraMatrices(scene);
  glViewport(0, 0, width, height);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_FLAT);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  const GLfloat ambient[4] = {0.42f, 0.42f, 0.42f, 1.0f};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(m.projection.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(m.view.data());
  // Light from above, in front and to the camera's side (world coordinates: set after the view).
  const GLfloat light_dir[4] = {0.5f, -0.35f, 1.0f, 0.0f};
  const GLfloat diffuse[4] = {0.62f, 0.62f, 0.62f, 1.0f};
  const GLfloat zero[4] = {0, 0, 0, 1};
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_AMBIENT, zero);
  glLightfv(GL_LIGHT0, GL_SPECULAR, zero);
  glEnable(GL_LINE_SMOOTH);

  const GantryGeometry& g = scene.rig;
  DrawFloor(g, line_scale);
  DrawWorkspace(g, LeftFootY(g), line_scale);
  DrawWorkspace(g, RightFootY(g), line_scale);
  DrawGantry(g, scene.left, +1.0, line_scale);
  DrawGantry(g, scene.right, -1.0, line_scale);
  if (scene.show_traces) {
    DrawTrace(scene.left, LeftFootY(g), kLeftTrace, line_scale);
    DrawTrace(scene.right, RightFootY(g), kRightTrace, line_scale);
  }
  glFinish();
}

}  // namespace detail

bool ProjectToPixel(const GantryScene& scene, double x_m, double y_m, double z_m, double& px, double& py) {
  const detail::CameraMatrices m = detail::MakeCameraMatrices(scene);
  double nx = 0, ny = 0;
  if (!ToNdc(Multiply(m.projection, m.view), V3{x_m, y_m, z_m}, nx, ny)) return false;
  px = 0.5 * (nx + 1.0) * scene.width_px;
  py = (1.0 - 0.5 * (ny + 1.0)) * scene.height_px;
  return true;
}

}  // namespace forcebot::reports
