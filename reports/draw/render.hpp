// Offscreen renders of the two gantries (frame, rails, carriages, arm, sensor, platform) and the foot
// trajectory traces, for report strips (heel strike, mid-stance, toe-off, mid-swing) and replay frames.
// Report time only. All lengths in metres in the rig frame: x forward, z up, y to the user's left
// (right-handed); the left gantry sits at +y, the right one at -y.
//
// Renderer is the seam: the OSMesa implementation (MakeOsmesaRenderer) draws with fixed-function
// OpenGL 1.x into a malloc'd RGBA buffer. OSMesa is gone from upstream Mesa 25.1; an EGL surfaceless
// implementation can take its place behind the same interface (the GL drawing code is shared).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "reports/draw/image.hpp"

namespace forcebot::reports {

// What the render needs to know about the rig. Defaults follow the paper (workspace 1.0 m x 0.5 m);
// the component sizes are drawing sizes, not a mechanical design.
struct GantryGeometry {
  double x_min_m = -0.5, x_max_m = 0.5;   // platform travel, rig x (workspace 1.0 m)
  double z_min_m = 0.0, z_max_m = 0.5;    // platform travel, rig z of the platform top (0.5 m)
  double floor_below_z_min_m = 0.30;      // floor lies this far below the lowest platform top
  double foot_spacing_m = 0.30;           // y distance between the two platforms' centre lines
  double outboard_offset_m = 0.26;        // y distance from a platform's centre line to its gantry's rails
  double platform_length_m = 0.32, platform_width_m = 0.14, platform_thickness_m = 0.025;
  double sensor_size_m = 0.08, sensor_height_m = 0.04;
  double rail_section_m = 0.07;           // cross-section of rails and columns
  double frame_margin_m = 0.12;           // frame extends this far beyond the platform's reach in x
};

// Where one platform is now and where it has been (the trace is drawn as a line through the centres
// of the platform's top face, oldest first).
struct FootPose {
  double x_m = 0, z_m = 0;
  std::vector<double> trace_x_m, trace_z_m;
};

// A camera orbiting a target. azimuth: angle about +z from +x to the camera (−66° views from the
// front right, a 3/4 view); elevation above the floor plane. distance_m <= 0 fits the whole rig.
struct Camera {
  double azimuth_deg = -66;
  double elevation_deg = 22;
  double distance_m = 0;
  double fov_y_deg = 30;
};

struct GantryScene {
  int width_px = 640, height_px = 400;
  GantryGeometry rig;
  FootPose left, right;
  Camera camera;
  std::string label;          // caption under the image in strips and RenderCaptioned
  bool show_traces = true;
  int supersample = 2;        // render at k times the size and box-filter down (anti-aliasing), 1..4
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  // An opaque width_px x height_px image of the scene. Throws InputError on a bad scene
  // (size, geometry, trace lengths) and std::runtime_error when the GL context fails.
  virtual Image Render(const GantryScene& scene) = 0;
  virtual std::string Name() const = 0;  // "OSMesa 22.3.6 (llvmpipe)" etc., for the report's provenance
};

// The OSMesa renderer. One per thread (a GL context is current on one thread).
std::unique_ptr<Renderer> MakeOsmesaRenderer();
// The default offscreen renderer (today OSMesa).
std::unique_ptr<Renderer> MakeOffscreenRenderer();

// Checks the scene; throws InputError naming the field.
void CheckScene(const GantryScene& scene);

// Pixel (top-left origin) where the rig-frame point (x, y, z) lands in the rendered image, using the
// same camera as the renderer. false if the point is behind the camera.
bool ProjectToPixel(const GantryScene& scene, double x_m, double y_m, double z_m, double& px, double& py);
// Rig y of the left / right platform centre line.
double LeftFootY(const GantryGeometry& rig);
double RightFootY(const GantryGeometry& rig);

// The render with the scene's label written under it (caption band caption_px tall, MathGL fonts).
Image RenderCaptioned(Renderer& renderer, const GantryScene& scene, int caption_px = 30);
// The scenes rendered side by side (all the same size), each with its label under it, on white with
// gap_px between them; columns > 0 wraps them into rows of that many. The usual strip is heel strike,
// mid-stance, toe-off, mid-swing.
Image RenderStrip(Renderer& renderer, const std::vector<GantryScene>& scenes, int caption_px = 30, int gap_px = 8,
                  int columns = 0);

// A replay as a PNG sequence: dir/<stem>_00000.png, _00001.png, ... one per scene (dir is created).
// on_frame (optional) is called after each frame, e.g. to advance a Progress. Returns the paths.
std::vector<std::string> WriteFrames(Renderer& renderer, const std::vector<GantryScene>& scenes, const std::string& dir,
                                     const std::string& stem = "frame", const std::function<void()>& on_frame = {});
// Whether an ffmpeg executable is on PATH.
bool FfmpegAvailable();
// Encodes dir/<stem>_%05d.png at fps into an H.264 MP4 (yuv420p, sizes padded to even) with ffmpeg.
// Returns false and says why (ffmpeg not on PATH, or its exit status) instead of throwing: the MP4 is
// optional, the PNG sequence is the product.
bool EncodeMp4(const std::string& dir, const std::string& stem, double fps, const std::string& mp4_path, std::string& why);

}  // namespace forcebot::reports
