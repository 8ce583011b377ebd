// An RGBA image in memory and its PNG file form (libpng). Used by the plots (read back for checks),
// the offscreen renderer (its output) and the tests (decode, compare). Not rate-bound: report time only.
// Pixels are row-major, top row first, 4 bytes per pixel (r, g, b, a), 8 bits per channel.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace forcebot::reports {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes

  Image() = default;
  // A width x height image filled with one colour (opaque white by default).
  Image(int width_px, int height_px, std::uint8_t r = 255, std::uint8_t g = 255, std::uint8_t b = 255,
        std::uint8_t a = 255);
  bool Empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* At(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  const std::uint8_t* At(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

// Writes an 8-bit RGBA PNG. Throws forcebot::InputError naming the path if it cannot.
void WritePng(const Image& image, const std::string& path);
// Reads any PNG libpng understands, converted to 8-bit RGBA. Throws InputError (path and reason).
Image ReadPng(const std::string& path);

// What the PNG signature and IHDR chunk say, read from the file's first 33 bytes without libpng,
// so a test can check the container independently of the decoder.
struct PngHeader {
  bool valid = false;         // signature matches and the first chunk is a 13-byte IHDR
  int width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;
  std::string problem;        // why not valid
};
PngHeader ReadPngHeader(const std::string& path);

// Copies src into dst with its top-left corner at (x0, y0), clipped to dst; alpha is ignored (opaque copy).
void Blit(const Image& src, Image& dst, int x0, int y0);
// Box-filter downscale by an integer factor (supersampled renders -> anti-aliased output).
Image Downsample(const Image& src, int factor);

// Simple statistics for "is this image blank" checks: the variance of the luma over all pixels
// (0 for a flat image; a plot with lines and text is in the hundreds or more).
double LumaVariance(const Image& image);

}  // namespace forcebot::reports
