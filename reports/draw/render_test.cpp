// Tests of the offscreen gantry renderer: a small reference image compared with a tolerance (the
// reference was rendered once by this test with FORCEBOT_UPDATE_REFERENCE=1 and committed), and checks
// that need no reference: not blank, the platform's pixels are where the camera puts the platform and
// move when x_m changes, strips are the size they say, bad scenes are InputErrors.
#include "reports/draw/render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "control/common/input_error.hpp"

namespace forcebot::reports {
namespace {

const std::string kReference = std::string(FORCEBOT_SOURCE_DIR) + "/reports/draw/testdata/gantry_reference_160x120.png";

GantryScene ReferenceScene() {
  GantryScene s;
  s.width_px = 160;
  s.height_px = 120;
  s.left.x_m = 0.2;
  s.left.z_m = 0.05;
  s.right.x_m = -0.25;
  s.right.z_m = 0.25;
  for (int k = 0; k <= 20; ++k) {
    const double t = k / 20.0;
    s.right.trace_x_m.push_back(-0.25 + 0.5 * t);
    s.right.trace_z_m.push_back(0.05 + 0.2 * std::sin(3.14159 * t));
  }
  return s;
}

// Lit platform top: clearly yellow-orange (the platform colour is (236, 186, 36) before lighting).
bool IsPlatform(const std::uint8_t* p) { return p[0] > 150 && p[1] > 110 && p[2] < 90 && p[0] > p[2] + 90; }

bool PlatformNear(const Image& img, double px, double py, int radius) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(std::lround(px)) + dx, y = static_cast<int>(std::lround(py)) + dy;
      if (x >= 0 && y >= 0 && x < img.width && y < img.height && IsPlatform(img.At(x, y))) return true;
    }
  }
  return false;
}

TEST(Render, MatchesTheReferenceImageWithinTolerance) {
  auto renderer = MakeOffscreenRenderer();
  const Image img = renderer->Render(ReferenceScene());
  ASSERT_EQ(img.width, 160);
  ASSERT_EQ(img.height, 120);
  if (std::getenv("FORCEBOT_UPDATE_REFERENCE") != nullptr) {
    WritePng(img, kReference);
    GTEST_SKIP() << "reference rewritten: " << kReference;
  }
  const PngHeader h = ReadPngHeader(kReference);
  ASSERT_TRUE(h.valid) << h.problem;
  const Image ref = ReadPng(kReference);
  ASSERT_EQ(ref.width, img.width);
  ASSERT_EQ(ref.height, img.height);
  // A pixel differs if any channel is off by more than 24 levels; allow 2% of pixels to differ
  // (rasterizer versions round edges differently).
  std::size_t differing = 0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(img.rgba[i + c] - ref.rgba[i + c]) > 24) {
        ++differing;
        break;
      }
    }
  }
  const double fraction = static_cast<double>(differing) / (img.rgba.size() / 4);
  EXPECT_LT(fraction, 0.02) << differing << " pixels differ from " << kReference;
}

TEST(Render, IsNotBlankAndNamesItsBackend) {
  auto renderer = MakeOffscreenRenderer();
  GantryScene s = ReferenceScene();
  s.width_px = 320;
  s.height_px = 200;
  const Image img = renderer->Render(s);
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 200);
  EXPECT_GT(LumaVariance(img), 300.0);
  EXPECT_NE(renderer->Name().find("OSMesa"), std::string::npos) << renderer->Name();
}

TEST(Render, PlatformPixelsAreWhereTheCameraPutsThemAndMoveWithX) {
  auto renderer = MakeOffscreenRenderer();
  GantryScene a;
  a.width_px = 480;
  a.height_px = 300;
  a.show_traces = false;
  // The right gantry's column stands nearer the camera; keep it at the other end of its travel so it
  // does not hide the left platform.
  a.left.x_m = -0.35;
  a.left.z_m = 0.3;
  a.right.x_m = 0.45;
  a.right.z_m = 0.0;
  GantryScene b = a;
  b.left.x_m = 0.35;
  b.right.x_m = -0.45;
  const Image ia = renderer->Render(a), ib = renderer->Render(b);
  const double y = LeftFootY(a.rig);
  double ax = 0, ay = 0, bx = 0, by = 0;
  ASSERT_TRUE(ProjectToPixel(a, -0.35, y, 0.3, ax, ay));
  ASSERT_TRUE(ProjectToPixel(b, 0.35, y, 0.3, bx, by));
  EXPECT_GT(std::hypot(bx - ax, by - ay), 60.0);  // a 0.7 m move is a long way on screen
  // The left platform top is at its projected centre in each image, and gone from its old place.
  EXPECT_TRUE(PlatformNear(ia, ax, ay, 3));
  EXPECT_TRUE(PlatformNear(ib, bx, by, 3));
  EXPECT_FALSE(PlatformNear(ib, ax, ay, 3));
  EXPECT_FALSE(PlatformNear(ia, bx, by, 3));
}

TEST(Render, TraceIsDrawnOnlyWhenAsked) {
  auto renderer = MakeOffscreenRenderer();
  GantryScene s = ReferenceScene();
  s.width_px = 320;
  s.height_px = 240;
  const Image with = renderer->Render(s);
  s.show_traces = false;
  const Image without = renderer->Render(s);
  // The right trace (vermillion) passes mid-way along its arc, above any platform.
  double px = 0, py = 0;
  ASSERT_TRUE(ProjectToPixel(s, 0.0, RightFootY(s.rig), 0.25 + 0.002, px, py));
  auto vermillion = [](const std::uint8_t* p) { return p[0] > 170 && p[1] < 130 && p[2] < 70; };
  bool found_with = false, found_without = false;
  for (int dy = -3; dy <= 3; ++dy) {
    for (int dx = -3; dx <= 3; ++dx) {
      const int x = static_cast<int>(px) + dx, y = static_cast<int>(py) + dy;
      found_with = found_with || vermillion(with.At(x, y));
      found_without = found_without || vermillion(without.At(x, y));
    }
  }
  EXPECT_TRUE(found_with);
  EXPECT_FALSE(found_without);
}

TEST(Render, StripIsScenesSideBySideWithCaptions) {
  auto renderer = MakeOffscreenRenderer();
  std::vector<GantryScene> scenes(4, ReferenceScene());
  const char* labels[4] = {"heel strike", "mid-stance", "toe-off", "mid-swing"};
  for (int i = 0; i < 4; ++i) {
    scenes[static_cast<std::size_t>(i)].label = labels[i];
    scenes[static_cast<std::size_t>(i)].left.x_m = -0.3 + 0.2 * i;
  }
  const Image strip = RenderStrip(*renderer, scenes, 24, 6);
  EXPECT_EQ(strip.width, 4 * 160 + 3 * 6);
  EXPECT_EQ(strip.height, 120 + 24);
  // The caption band under each image has dark text pixels.
  int dark = 0;
  for (int y = 120; y < strip.height; ++y) {
    for (int x = 0; x < 160; ++x) dark += strip.At(x, y)[0] < 100 ? 1 : 0;
  }
  EXPECT_GT(dark, 20);
  const Image captioned = RenderCaptioned(*renderer, scenes[0], 24);
  EXPECT_EQ(captioned.height, 144);
  scenes[2].width_px = 200;
  EXPECT_THROW(RenderStrip(*renderer, scenes), InputError);
}

TEST(Render, FramesAreAPngSequenceAndTheMp4IsOptional) {
  auto renderer = MakeOffscreenRenderer();
  std::vector<GantryScene> scenes(3, ReferenceScene());
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    scenes[i].right.x_m = -0.3 + 0.3 * static_cast<double>(i);
    scenes[i].label = "t = " + std::to_string(i) + " ms";
  }
  const std::string dir = (std::filesystem::temp_directory_path() / "forcebot_reports_frames").string();
  std::filesystem::remove_all(dir);
  int calls = 0;
  const auto paths = WriteFrames(*renderer, scenes, dir, "replay", [&calls] { ++calls; });
  ASSERT_EQ(paths.size(), 3u);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(std::filesystem::path(paths[2]).filename().string(), "replay_00002.png");
  for (const auto& p : paths) {
    const PngHeader h = ReadPngHeader(p);
    ASSERT_TRUE(h.valid) << h.problem;
    EXPECT_EQ(h.width, 160);
    EXPECT_EQ(h.height, 120 + 30);  // caption band
  }
  std::string why;
  const bool made = EncodeMp4(dir, "replay", 25, dir + "/replay.mp4", why);
  if (FfmpegAvailable()) {
    EXPECT_TRUE(made) << why;
    EXPECT_TRUE(std::filesystem::exists(dir + "/replay.mp4"));
  } else {
    EXPECT_FALSE(made);
    EXPECT_NE(why.find("ffmpeg"), std::string::npos) << why;
  }
  EXPECT_FALSE(EncodeMp4(dir, "replay", 0, dir + "/x.mp4", why));
  EXPECT_THROW(WriteFrames(*renderer, scenes, dir, "a/b"), InputError);
}

TEST(Render, BadScenesAreInputErrors) {
  auto renderer = MakeOffscreenRenderer();
  GantryScene s = ReferenceScene();
  s.width_px = 4;
  EXPECT_THROW(renderer->Render(s), InputError);
  s = ReferenceScene();
  s.left.trace_x_m = {0.0, 0.1};
  s.left.trace_z_m = {0.0};
  EXPECT_THROW(renderer->Render(s), InputError);
  s = ReferenceScene();
  s.rig.x_max_m = s.rig.x_min_m;
  EXPECT_THROW(renderer->Render(s), InputError);
  s = ReferenceScene();
  s.left.x_m = std::nan("");
  EXPECT_THROW(renderer->Render(s), InputError);
}

}  // namespace
}  // namespace forcebot::reports
