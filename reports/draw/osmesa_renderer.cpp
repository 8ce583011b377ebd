// The OSMesa implementation of Renderer: a software GL context drawing into a malloc'd RGBA buffer
// (OSMesaCreateContextExt / OSMesaMakeCurrent), supersampled and box-filtered down. Report time only.
#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cstdlib>
#include <stdexcept>

#include "reports/draw/gl_scene.hpp"
#include "reports/draw/render.hpp"

namespace forcebot::reports {
namespace {

class OsmesaRenderer final : public Renderer {
 public:
  OsmesaRenderer() {
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesaCreateContextExt failed (no software GL?)");
  }
  ~OsmesaRenderer() override {
    if (context_ != nullptr) OSMesaDestroyContext(context_);
    std::free(buffer_);
  }
  OsmesaRenderer(const OsmesaRenderer&) = delete;
  OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;

  Image Render(const GantryScene& scene) override {
    CheckScene(scene);
    const int k = scene.supersample;
    const int w = scene.width_px * k, h = scene.height_px * k;
    const std::size_t bytes = static_cast<std::size_t>(w) * h * 4;
    if (bytes > capacity_) {
      void* grown = std::realloc(buffer_, bytes);
      if (grown == nullptr) throw std::runtime_error("OSMesa renderer: out of memory for a " + std::to_string(w) + "x" + std::to_string(h) + " buffer");
      buffer_ = grown;
      capacity_ = bytes;
    }
    if (OSMesaMakeCurrent(context_, buffer_, GL_UNSIGNED_BYTE, w, h) == GL_FALSE) {
      throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(w) + "x" + std::to_string(h));
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 is the top row, as in Image
    if (name_.empty()) {
      const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
      const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
      name_ = std::string("OSMesa, GL ") + (version ? version : "?") + " (" + (renderer ? renderer : "?") + ")";
    }
    detail::DrawGantryScene(scene, w, h, k);
    Image full;
    full.width = w;
    full.height = h;
    const auto* src = static_cast<const std::uint8_t*>(buffer_);
    full.rgba.assign(src, src + bytes);
    for (std::size_t i = 3; i < full.rgba.size(); i += 4) full.rgba[i] = 255;  // opaque
    return Downsample(full, k);
  }

  std::string Name() const override { return name_.empty() ? "OSMesa" : name_; }

 private:
  OSMesaContext context_ = nullptr;
  void* buffer_ = nullptr;
  std::size_t capacity_ = 0;
  std::string name_;
};

}  // namespace

std::unique_ptr<Renderer> MakeOsmesaRenderer() { return std::make_unique<OsmesaRenderer>(); }
std::unique_ptr<Renderer> MakeOffscreenRenderer() { return MakeOsmesaRenderer(); }

}  // namespace forcebot::reports
