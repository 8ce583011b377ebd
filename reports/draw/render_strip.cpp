// Captioned renders and strips of renders (heel strike, mid-stance, toe-off, mid-swing side by side),
// captions drawn with MathGL's fonts. Report time only.
#include <algorithm>

#include "control/common/input_error.hpp"
#include "reports/draw/plot.hpp"
#include "reports/draw/render.hpp"

namespace forcebot::reports {

Image RenderCaptioned(Renderer& renderer, const GantryScene& scene, int caption_px) {
  const Image body = renderer.Render(scene);
  if (scene.label.empty() || caption_px <= 0) return body;
  Image out(body.width, body.height + caption_px);
  Blit(body, out, 0, 0);
  Blit(TextBand(scene.label, body.width, caption_px, std::clamp(0.55 * caption_px, 9.0, 22.0)), out, 0, body.height);
  return out;
}

Image RenderStrip(Renderer& renderer, const std::vector<GantryScene>& scenes, int caption_px, int gap_px, int columns) {
  if (scenes.empty()) throw InputError("RenderStrip: no scenes");
  const int w = scenes.front().width_px, h = scenes.front().height_px;
  for (std::size_t i = 1; i < scenes.size(); ++i) {
    if (scenes[i].width_px != w || scenes[i].height_px != h) {
      throw InputError("RenderStrip: scene " + std::to_string(i) + " is " + std::to_string(scenes[i].width_px) + "x" +
                       std::to_string(scenes[i].height_px) + ", scene 0 is " + std::to_string(w) + "x" +
                       std::to_string(h) + "; a strip needs one size");
    }
  }
  gap_px = std::max(0, gap_px);
  caption_px = std::max(0, caption_px);
  const int n = static_cast<int>(scenes.size());
  const int cols = columns > 0 ? std::min(columns, n) : n;
  const int rows = (n + cols - 1) / cols;
  const int cell_h = h + caption_px;
  Image out(cols * w + (cols - 1) * gap_px, rows * cell_h + (rows - 1) * gap_px);
  for (int i = 0; i < n; ++i) {
    GantryScene s = scenes[static_cast<std::size_t>(i)];
    const std::string label = s.label;
    s.label.clear();
    const int x0 = (i % cols) * (w + gap_px), y0 = (i / cols) * (cell_h + gap_px);
    Blit(renderer.Render(s), out, x0, y0);
    if (caption_px > 0 && !label.empty()) {
      Blit(TextBand(label, w, caption_px, std::clamp(0.55 * caption_px, 9.0, 22.0)), out, x0, y0 + h);
    }
  }
  return out;
}

}  // namespace forcebot::reports
