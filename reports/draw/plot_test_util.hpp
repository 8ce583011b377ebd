// Test helpers for figures (plot_test and the pages' panel tests): a temporary path, whether a pixel near a
// point has a colour, and a PNG's size and non-blankness.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "reports/draw/image.hpp"
#include "reports/draw/plot.hpp"

namespace forcebot::reports::testing {

inline std::string TempPath(const std::string& folder, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

inline int ColourDistance(const std::uint8_t* p, Colour c) {
  return std::abs(p[0] - c.r) + std::abs(p[1] - c.g) + std::abs(p[2] - c.b);
}

// Whether a pixel within radius of (x, y) has colour c (sum of channel differences <= tol).
inline bool ColourNear(const Image& img, int x, int y, Colour c, int radius = 2, int tol = 40) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= img.width || yy >= img.height) continue;
      if (ColourDistance(img.At(xx, yy), c) <= tol) return true;
    }
  }
  return false;
}

inline void ExpectValidPng(const std::string& path, int w, int h) {
  const PngHeader hd = ReadPngHeader(path);
  ASSERT_TRUE(hd.valid) << hd.problem;
  EXPECT_EQ(hd.width, w);
  EXPECT_EQ(hd.height, h);
  const Image img = ReadPng(path);
  EXPECT_EQ(img.width, w);
  EXPECT_EQ(img.height, h);
  EXPECT_GT(LumaVariance(img), 200.0) << path << " looks blank";
}

}  // namespace forcebot::reports::testing
