// RGBA images and PNG files through libpng's simplified API (png_image_*), which reports errors by
// return value instead of longjmp, so it is safe to call from C++.
#include "reports/draw/image.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>

#include "control/common/input_error.hpp"

namespace forcebot::reports {

Image::Image(int width_px, int height_px, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a)
    : width(width_px), height(height_px) {
  if (width_px <= 0 || height_px <= 0) {
    throw InputError("Image: size must be positive, got " + std::to_string(width_px) + "x" +
                     std::to_string(height_px));
  }
  rgba.resize(static_cast<std::size_t>(width_px) * height_px * 4);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = r;
    rgba[i + 1] = g;
    rgba[i + 2] = b;
    rgba[i + 3] = a;
  }
}

void WritePng(const Image& image, const std::string& path) {
  if (image.Empty() || image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw InputError("WritePng " + path + ": image is empty or its buffer does not match " +
                     std::to_string(image.width) + "x" + std::to_string(image.height) + " RGBA");
  }
  // An opaque image is written as RGB: a third smaller and quicker to compress.
  bool opaque = true;
  for (std::size_t i = 3; i < image.rgba.size() && opaque; i += 4) opaque = image.rgba[i] == 255;
  std::vector<std::uint8_t> rgb;
  if (opaque) {
    rgb.resize(image.rgba.size() / 4 * 3);
    for (std::size_t i = 0, j = 0; i < image.rgba.size(); i += 4, j += 3) {
      rgb[j] = image.rgba[i];
      rgb[j + 1] = image.rgba[i + 1];
      rgb[j + 2] = image.rgba[i + 2];
    }
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = opaque ? PNG_FORMAT_RGB : PNG_FORMAT_RGBA;
  const void* pixels = opaque ? static_cast<const void*>(rgb.data()) : static_cast<const void*>(image.rgba.data());
  if (png_image_write_to_file(&png, path.c_str(), 0, pixels, 0, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    throw InputError("WritePng " + path + ": " + why);
  }
}

Image ReadPng(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    throw InputError("ReadPng " + path + ": " + why);
  }
  png.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(png.width);
  out.height = static_cast<int>(png.height);
  out.rgba.resize(PNG_IMAGE_SIZE(png));
  if (png_image_finish_read(&png, nullptr, out.rgba.data(), 0, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    throw InputError("ReadPng " + path + ": " + why);
  }
  return out;
}

PngHeader ReadPngHeader(const std::string& path) {
  PngHeader h;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    h.problem = "cannot open " + path;
    return h;
  }
  std::array<unsigned char, 33> b{};
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (in.gcount() != static_cast<std::streamsize>(b.size())) {
    h.problem = path + ": shorter than a PNG signature + IHDR (33 bytes)";
    return h;
  }
  static constexpr std::array<unsigned char, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(kSignature.begin(), kSignature.end(), b.begin())) {
    h.problem = path + ": no PNG signature";
    return h;
  }
  auto be32 = [&](int at) {
    return (static_cast<std::uint32_t>(b[at]) << 24) | (static_cast<std::uint32_t>(b[at + 1]) << 16) |
           (static_cast<std::uint32_t>(b[at + 2]) << 8) | static_cast<std::uint32_t>(b[at + 3]);
  };
  if (be32(8) != 13 || b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') {
    h.problem = path + ": first chunk is not a 13-byte IHDR";
    return h;
  }
  h.width = static_cast<int>(be32(16));
  h.height = static_cast<int>(be32(20));
  h.bit_depth = b[24];
  h.colour_type = b[25];
  h.valid = h.width > 0 && h.height > 0;
  if (!h.valid) h.problem = path + ": IHDR has a zero size";
  return h;
}

void Blit(const Image& src, Image& dst, int x0, int y0) {
  for (int y = 0; y < src.height; ++y) {
    const int yd = y0 + y;
    if (yd < 0 || yd >= dst.height) continue;
    for (int x = 0; x < src.width; ++x) {
      const int xd = x0 + x;
      if (xd < 0 || xd >= dst.width) continue;
      std::copy_n(src.At(x, y), 4, dst.At(xd, yd));
    }
  }
}

Image Downsample(const Image& src, int factor) {
  if (factor <= 1) return src;
  Image out(src.width / factor, src.height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      std::array<int, 4> sum{};
      for (int dy = 0; dy < factor; ++dy) {
        for (int dx = 0; dx < factor; ++dx) {
          const std::uint8_t* p = src.At(x * factor + dx, y * factor + dy);
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
        }
      }
      std::uint8_t* q = out.At(x, y);
      for (int c = 0; c < 4; ++c) q[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

double LumaVariance(const Image& image) {
  if (image.Empty()) return 0.0;
  double sum = 0.0, sum2 = 0.0;
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &image.rgba[i * 4];
    const double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    sum += l;
    sum2 += l * l;
  }
  const double mean = sum / static_cast<double>(n);
  return std::max(0.0, sum2 / static_cast<double>(n) - mean * mean);
}

}  // namespace forcebot::reports
