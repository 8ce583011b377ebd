// Tests of the RGBA image and PNG file helpers: libpng round trips, the header reader that checks the
// container without libpng, and the pixel helpers the renderer and the tests rely on.
#include "reports/draw/image.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "control/common/input_error.hpp"

namespace forcebot::reports {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "forcebot_reports_image_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Image Gradient(int w, int h, std::uint8_t alpha) {
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.At(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = static_cast<std::uint8_t>((x + y) % 256);
      p[3] = alpha;
    }
  }
  return img;
}

TEST(Png, OpaqueRoundTripIsExactAndWrittenAsRgb) {
  const Image img = Gradient(37, 23, 255);
  const std::string path = TempPath("opaque.png");
  WritePng(img, path);
  const PngHeader h = ReadPngHeader(path);
  ASSERT_TRUE(h.valid) << h.problem;
  EXPECT_EQ(h.width, 37);
  EXPECT_EQ(h.height, 23);
  EXPECT_EQ(h.bit_depth, 8);
  EXPECT_EQ(h.colour_type, 2);  // RGB: alpha dropped because every pixel is opaque
  const Image back = ReadPng(path);
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgba, img.rgba);
}

TEST(Png, TranslucentRoundTripKeepsAlpha) {
  Image img = Gradient(16, 9, 128);
  img.At(3, 4)[3] = 0;
  const std::string path = TempPath("alpha.png");
  WritePng(img, path);
  const PngHeader h = ReadPngHeader(path);
  ASSERT_TRUE(h.valid) << h.problem;
  EXPECT_EQ(h.colour_type, 6);  // RGBA
  const Image back = ReadPng(path);
  EXPECT_EQ(back.At(3, 4)[3], 0);
  EXPECT_EQ(back.At(5, 5)[3], 128);
  EXPECT_EQ(back.At(5, 5)[0], img.At(5, 5)[0]);
}

TEST(Png, HeaderRejectsWhatIsNotAPng) {
  const std::string text = TempPath("not.png");
  std::ofstream(text) << "this is a text file, long enough to hold a PNG header and then some";
  const PngHeader h = ReadPngHeader(text);
  EXPECT_FALSE(h.valid);
  EXPECT_NE(h.problem.find("signature"), std::string::npos) << h.problem;

  const std::string shortfile = TempPath("short.png");
  std::ofstream(shortfile, std::ios::binary) << "\x89PNG";
  EXPECT_FALSE(ReadPngHeader(shortfile).valid);
  EXPECT_FALSE(ReadPngHeader(TempPath("does_not_exist.png")).valid);
}

TEST(Png, ReadAndWriteErrorsNameThePath) {
  const std::string missing = TempPath("missing_dir/none.png");
  try {
    ReadPng(missing);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_THROW(WritePng(Gradient(4, 4, 255), TempPath("missing_dir/out.png")), InputError);
  EXPECT_THROW(WritePng(Image{}, TempPath("empty.png")), InputError);
  EXPECT_THROW(Image(0, 5), InputError);
}

TEST(ImageOps, DownsampleAveragesBlocks) {
  Image img(4, 2, 0, 0, 0, 255);
  img.At(0, 0)[0] = 255;  // one bright pixel in the left 2x2 block
  img.At(3, 1)[1] = 200;
  const Image d = Downsample(img, 2);
  ASSERT_EQ(d.width, 2);
  ASSERT_EQ(d.height, 1);
  EXPECT_EQ(d.At(0, 0)[0], 64);  // (255 + 0 + 0 + 0) / 4 rounded
  EXPECT_EQ(d.At(1, 0)[1], 50);
  EXPECT_EQ(d.At(1, 0)[3], 255);
}

TEST(ImageOps, BlitClipsAtTheEdges) {
  const Image src(3, 3, 10, 20, 30);
  Image dst(4, 4);
  Blit(src, dst, 2, -1);
  EXPECT_EQ(dst.At(2, 0)[0], 10);
  EXPECT_EQ(dst.At(3, 1)[2], 30);
  EXPECT_EQ(dst.At(1, 0)[0], 255);  // left of the blit: untouched
  EXPECT_EQ(dst.At(2, 2)[0], 255);  // below the clipped rows
}

TEST(ImageOps, LumaVarianceSeparatesBlankFromDrawn) {
  EXPECT_DOUBLE_EQ(LumaVariance(Image(8, 8)), 0.0);
  Image checker(8, 8);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      if ((x + y) % 2 == 0) {
        std::uint8_t* p = checker.At(x, y);
        p[0] = p[1] = p[2] = 0;
      }
    }
  }
  // Half the pixels at luma 0, half at 255: variance 127.5^2.
  EXPECT_NEAR(LumaVariance(checker), 127.5 * 127.5, 1.0);
}

}  // namespace
}  // namespace forcebot::reports
