// Figures through MathGL. MathGL is used as a 2D vector canvas with its own fonts and PNG writer:
// every panel layer is drawn in one full-canvas coordinate frame measured in pixels (so line widths,
// marker and font sizes are the same in every panel), clipped to the axes box here; only the heat map
// (Dens) and its contours (Cont) are drawn by MathGL in the panel's data frame.
//
// Two MathGL behaviours this relies on, measured on MathGL 8.0.1 (Debian 12):
//  - InPlot(x1, x2, y1, y2) shrinks the box about its centre by the plot factor 1.55; we widen the
//    request by the same factor, so the box lands on the pixels asked for.
//  - Text cap height is 0.0145 * font size * min(box width, box height) pixels; marker diameter is
//    0.022 * mark size * min(box w, h) pixels. Puts puts the baseline at the given point.
// Depth (z in [0.5, 1]) orders the layers; draw order alone does not in MathGL.
// The layout (where every panel, tick and legend goes) is plot_layout.cpp; this file draws it.
#include "reports/draw/plot.hpp"

#include <mgl2/mgl.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "control/common/input_error.hpp"
#include "reports/draw/clip.hpp"
#include "reports/draw/plot_layout.hpp"
#include "reports/draw/text_metrics.hpp"

namespace forcebot::reports {
namespace {

using namespace detail;  // the layout (plot_layout.hpp), clipping (clip.hpp) and text widths (text_metrics.hpp)

constexpr double kInPlotFactor = 1.55;
constexpr double kCapPerFontUnit = 0.0145;
constexpr double kCapPerEm = 0.72;       // Helvetica-like "heros": cap height / em
constexpr double kMarkPerUnit = 0.022;

// Depths of the layers (overlay frame).
constexpr double kZPolygon = 0.52, kZBand = 0.54, kZGrid = 0.56, kZLine = 0.60, kZArrow = 0.64,
                 kZPoint = 0.68, kZLimit = 0.72, kZMarker = 0.74, kZText = 0.80, kZFrame = 0.90,
                 kZLabel = 0.95;

// viridis, 9 stops (matplotlib's, sampled evenly).
constexpr std::array<Colour, 9> kViridis = {{{68, 1, 84},
                                             {71, 45, 123},
                                             {59, 82, 139},
                                             {44, 114, 142},
                                             {33, 145, 140},
                                             {39, 173, 129},
                                             {92, 200, 99},
                                             {170, 220, 50},
                                             {253, 231, 37}}};

// Plain text to MathGL markup: escape _ ^ # { } @ \ except "_{...}" and "^{...}" groups.
std::wstring MglText(const std::string& utf8) {
  const std::u32string s = DecodeUtf8(utf8);
  std::wstring out;
  int group_depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char32_t c = s[i];
    if (group_depth > 0) {
      if (c == U'{') ++group_depth;
      if (c == U'}') --group_depth;
      if (c == U'\\' || c == U'#' || c == U'@') out.push_back(L'\\');
      out.push_back(static_cast<wchar_t>(c));
      continue;
    }
    if ((c == U'_' || c == U'^') && i + 1 < s.size() && s[i + 1] == U'{') {
      out.push_back(static_cast<wchar_t>(c));
      out.push_back(L'{');
      ++i;
      group_depth = 1;
      continue;
    }
    if (c == U'_' || c == U'^' || c == U'#' || c == U'{' || c == U'}' || c == U'@' || c == U'\\') {
      out.push_back(L'\\');
    }
    out.push_back(static_cast<wchar_t>(c));
  }
  if (group_depth > 0) out.push_back(L'}');
  return out;
}

// ---------------------------------------------------------------- drawing

// One MathGL graph per thread, kept between figures: creating an mglGraph and loading its font costs
// ~150 ms, more than drawing a figure.
mglGraph& ThreadGraph(int w, int h) {
  thread_local std::unique_ptr<mglGraph> graph;
  if (!graph) {
    graph = std::make_unique<mglGraph>(0, w, h);
    graph->LoadFont("heros");
  } else {
    graph->SetSize(w, h);
  }
  graph->Clf(1.0, 1.0, 1.0);
  return *graph;
}

class Canvas {
 public:
  Canvas(int w, int h) : w_(w), h_(h), gr_(ThreadGraph(w, h)) { Overlay(); }
  mglGraph& gr() { return gr_; }

  // The whole canvas as a frame in pixels (y up inside MathGL; callers pass top-left pixel y).
  void Overlay() {
    InPlotPx(Rect{0, 0, static_cast<double>(w_), static_cast<double>(h_)});
    gr_.SetRanges(0, w_, 0, h_, 0, 1);
    gr_.SetCut(false);
  }
  mglPoint P(double x_px, double y_px, double z) const { return mglPoint(x_px, h_ - y_px, z); }

  void Text(double x_px, double baseline_px, const std::string& s, double em_px, char align, Colour c,
            bool bold = false, double z = kZLabel) {
    if (s.empty()) return;
    gr_.SetFontSize(kCapPerEm * em_px / (kCapPerFontUnit * std::min(w_, h_)));
    // MathGL font spec: colours before ':', style and alignment after it.
    std::string font = Hex(c) + ":";
    if (bold) font += "b";
    font += align;
    const std::wstring t = MglText(s);
    gr_.Putsw(P(x_px, baseline_px, z), t.c_str(), font.c_str(), -1);
  }
  // Vertical text reading upward, centred on (x_px, y_px); the glyphs sit left of x_px.
  void TextUp(double x_px, double y_px, const std::string& s, double em_px, Colour c, double z = kZLabel) {
    if (s.empty()) return;
    gr_.SetFontSize(kCapPerEm * em_px / (kCapPerFontUnit * std::min(w_, h_)));
    const std::wstring t = MglText(s);
    const std::string font = Hex(c) + ":C";
    gr_.Putsw(P(x_px, y_px, z), P(x_px, y_px - 10, z), t.c_str(), font.c_str(), -1);
  }
  void Segment(Pt a, Pt b, Colour c, Dash d, double width_px, double z, bool arrow = false) {
    std::vector<Pt> v{a, b};
    Polyline(v, c, d, width_px, z, arrow);
  }
  void Polyline(const std::vector<Pt>& v, Colour c, Dash d, double width_px, double z, bool arrow = false) {
    if (v.size() < 2) return;
    mglData x(static_cast<long>(v.size())), y(static_cast<long>(v.size())), zz(static_cast<long>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      x.a[i] = v[i].x;
      y.a[i] = h_ - v[i].y;
      zz.a[i] = z;
    }
    std::string pen = Hex(c);
    pen += d == Dash::kSolid ? "-" : d == Dash::kDashed ? "|" : d == Dash::kDotted ? ":" : "j";
    pen += std::to_string(PenDigit(width_px));
    if (arrow) pen += "A";
    gr_.Plot(x, y, zz, pen.c_str());
  }
  void Fill(const std::vector<Pt>& poly, Colour c, double z) {
    for (const auto& t : Triangulate(poly)) {
      gr_.Face(P(t[0].x, t[0].y, z), P(t[1].x, t[1].y, z), P(t[2].x, t[2].y, z), P(t[2].x, t[2].y, z),
               Hex(c).c_str());
    }
  }
  void Rectangle(const Rect& r, Colour c, double z) {
    gr_.Face(P(r.l, r.t, z), P(r.r, r.t, z), P(r.l, r.b, z), P(r.r, r.b, z), Hex(c).c_str());
  }
  void Mark(Pt p, Marker m, double size_px, Colour c, bool filled, double z) {
    gr_.SetMarkSize(size_px / (kMarkPerUnit * std::min(w_, h_)));
    std::string style = Hex(c);
    if (filled && m != Marker::kCross && m != Marker::kPlus && m != Marker::kStar) style += "#";
    style += MarkChar(m);
    gr_.Mark(P(p.x, p.y, z), style.c_str());
  }
  void Marks(const std::vector<Pt>& pts, Marker m, double size_px, Colour c, bool filled, double z) {
    if (pts.empty()) return;
    gr_.SetMarkSize(size_px / (kMarkPerUnit * std::min(w_, h_)));
    mglData x(static_cast<long>(pts.size())), y(static_cast<long>(pts.size())), zz(static_cast<long>(pts.size()));
    for (std::size_t i = 0; i < pts.size(); ++i) {
      x.a[i] = pts[i].x;
      y.a[i] = h_ - pts[i].y;
      zz.a[i] = z;
    }
    std::string style = " ";
    style += Hex(c);
    if (filled && m != Marker::kCross && m != Marker::kPlus && m != Marker::kStar) style += "#";
    style += MarkChar(m);
    gr_.Plot(x, y, zz, style.c_str());
  }
  // Measured: arrow size 1 draws a head about 0.038 * min(w, h) px long.
  void SetArrowPx(double px) { gr_.SetArrowSize(px / (0.038 * std::min(w_, h_))); }

  int width() const { return w_; }
  int height() const { return h_; }

 private:
  void InPlotPx(const Rect& r) {
    const double cx = 0.5 * (r.l + r.r) / w_, hx = 0.5 * r.w() / w_ * kInPlotFactor;
    const double cy = 1.0 - 0.5 * (r.t + r.b) / h_, hy = 0.5 * r.h() / h_ * kInPlotFactor;
    gr_.InPlot(cx - hx, cx + hx, cy - hy, cy + hy, false);
  }
  int PenDigit(double width_px) const {
    // Measured: pen digit d draws 1 + (d - 1) * s px, s ~ 2 sqrt(min(w, h) / 1000 px).
    const double s = 2.0 * std::sqrt(std::min(w_, h_) / 1000.0);
    return static_cast<int>(std::clamp(1L + std::lround((width_px - 1.0) / s), 1L, 9L));
  }
  static char MarkChar(Marker m) {
    switch (m) {
      case Marker::kCircle: return 'o';
      case Marker::kSquare: return 's';
      case Marker::kTriangle: return '^';
      case Marker::kDiamond: return 'd';
      case Marker::kCross: return 'x';
      case Marker::kPlus: return '+';
      case Marker::kStar: return '*';
    }
    return 'o';
  }

  int w_, h_;
  mglGraph& gr_;
};

Colour ViridisAt(double t, bool reverse) {
  t = std::clamp(t, 0.0, 1.0);
  if (reverse) t = 1.0 - t;
  const double s = t * (kViridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(kViridis.size() - 2, static_cast<std::size_t>(s));
  const double f = s - static_cast<double>(i);
  auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + (b - a) * f));
  };
  return {mix(kViridis[i].r, kViridis[i + 1].r), mix(kViridis[i].g, kViridis[i + 1].g),
          mix(kViridis[i].b, kViridis[i + 1].b)};
}

std::string ViridisScheme(bool reverse) {
  std::string s;
  for (std::size_t k = 0; k < kViridis.size(); ++k) s += Hex(kViridis[reverse ? kViridis.size() - 1 - k : k]);
  return s;
}

double ArrowHeadPx(double width_px) { return 5.0 + 2.5 * width_px; }

// Marching squares on cell (i, j) of the grid: appends the level crossing as segment end-point pairs.
void MarchSquare(const HeatMap& h, std::size_t i, std::size_t j, double level, std::vector<Pt>& segs) {
  const std::size_t nx = h.x.size();
  const double v[4] = {h.z[j * nx + i], h.z[j * nx + i + 1], h.z[(j + 1) * nx + i + 1], h.z[(j + 1) * nx + i]};
  const Pt c[4] = {{h.x[i], h.y[j]}, {h.x[i + 1], h.y[j]}, {h.x[i + 1], h.y[j + 1]}, {h.x[i], h.y[j + 1]}};
  for (double q : v) {
    if (!std::isfinite(q)) return;
  }
  int code = 0;
  for (int k = 0; k < 4; ++k) {
    if (v[k] > level) code |= 1 << k;
  }
  if (code == 0 || code == 15) return;
  auto edge = [&](int e) {  // edge e joins corner e and corner (e + 1) % 4
    const int a = e, b = (e + 1) % 4;
    const double t = (level - v[a]) / (v[b] - v[a]);
    return Pt{c[a].x + t * (c[b].x - c[a].x), c[a].y + t * (c[b].y - c[a].y)};
  };
  // Edges crossed: those whose two corners lie on different sides.
  std::vector<int> crossed;
  for (int e = 0; e < 4; ++e) {
    if (((code >> e) & 1) != ((code >> ((e + 1) % 4)) & 1)) crossed.push_back(e);
  }
  if (crossed.size() == 2) {
    segs.push_back(edge(crossed[0]));
    segs.push_back(edge(crossed[1]));
  } else if (crossed.size() == 4) {  // saddle: pair the edges by the centre value
    const bool centre_above = 0.25 * (v[0] + v[1] + v[2] + v[3]) > level;
    const bool corner0_above = (code & 1) != 0;
    if (centre_above == corner0_above) {
      segs.push_back(edge(0));
      segs.push_back(edge(1));
      segs.push_back(edge(2));
      segs.push_back(edge(3));
    } else {
      segs.push_back(edge(3));
      segs.push_back(edge(0));
      segs.push_back(edge(1));
      segs.push_back(edge(2));
    }
  }
}

// The panel's data-to-pixel map.
struct PanelPx {
  const Rect& box;
  const PanelLayout& L;
  Pt operator()(double x, double y) const {
    return Pt{box.l + (x - L.x_min) / (L.x_max - L.x_min) * box.w(), box.b - (y - L.y_min) / (L.y_max - L.y_min) * box.h()};
  }
};

const Colour kFrame{60, 60, 60};
const Colour kGridColour{225, 225, 225};

// A contour level's segments by marching squares, in pixels, clipped to the box (end-point pairs).
std::vector<Pt> ContourSegments(const HeatMap& h, double level, const PanelPx& to_px) {
  std::vector<Pt> segs;
  std::vector<Pt> raw;
  for (std::size_t j = 0; j + 1 < h.y.size(); ++j) {
    for (std::size_t i = 0; i + 1 < h.x.size(); ++i) MarchSquare(h, i, j, level, raw);
  }
  for (std::size_t k = 0; k + 1 < raw.size(); k += 2) {
    Pt a0 = to_px(raw[k].x, raw[k].y), b0 = to_px(raw[k + 1].x, raw[k + 1].y);
    if (ClipSegment(a0, b0, to_px.box)) {
      segs.push_back(a0);
      segs.push_back(b0);
    }
  }
  return segs;
}

// A contour's label where it is far from the labels already placed and from the edges, nearest the centre.
void LabelContour(Canvas& cv, const FigurePlan& fp, const Rect& box, const std::vector<Pt>& segs,
                  const std::string& text, std::vector<Pt>& placed) {
  const double em = fp.em;
  const double tw = TextWidthPx(text, fp.tick_em) + 0.5 * em, th = kCapPerEm * fp.tick_em + 0.5 * em;
  double best = -1e18;
  Pt at{0, 0};
  bool found = false;
  const Pt centre{0.5 * (box.l + box.r), 0.5 * (box.t + box.b)};
  for (std::size_t k = 0; k + 1 < segs.size(); k += 2) {
    const Pt m{0.5 * (segs[k].x + segs[k + 1].x), 0.5 * (segs[k].y + segs[k + 1].y)};
    if (m.x - tw < box.l + 2 || m.x + tw > box.r - 2 || m.y - th < box.t + 2 || m.y + th > box.b - 2) continue;
    double nearest = 6 * em;
    for (const Pt& q : placed) nearest = std::min(nearest, std::hypot(q.x - m.x, q.y - m.y));
    const double score = nearest - 0.05 * std::hypot(m.x - centre.x, m.y - centre.y);
    if (score > best) {
      best = score;
      at = m;
      found = true;
    }
  }
  if (!found) return;
  placed.push_back(at);
  cv.Rectangle(Rect{at.x - 0.5 * tw, at.y - 0.5 * th, at.x + 0.5 * tw, at.y + 0.5 * th}, Colour{255, 255, 255},
               kZText - 0.01);
  cv.Text(at.x, at.y + 0.5 * kCapPerEm * fp.tick_em, text, fp.tick_em, 'C', Colour{40, 40, 40}, false, kZText);
}

// Heat map: Dens in the overlay frame too (grid nodes placed at their pixel positions, clamped to the box), at
// depth 0 under every other layer; contours by marching squares (thin white, labelled; bold black), so their
// widths and labels match the rest of the figure.
void DrawHeatMap(Canvas& cv, const FigurePlan& fp, const HeatMap& h, const PanelPlan& pp, const PanelPx& to_px) {
  const Rect& box = pp.box;
  mglGraph& gr = cv.gr();
  gr.SetRange('c', pp.z_min, pp.z_max);
  const long nx = static_cast<long>(h.x.size()), ny = static_cast<long>(h.y.size());
  mglData x(nx), y(ny), z(nx, ny);
  for (long i = 0; i < nx; ++i) {
    x.a[i] = std::clamp(to_px(h.x[static_cast<std::size_t>(i)], 0).x, box.l, box.r);
  }
  for (long j = 0; j < ny; ++j) {
    y.a[j] = cv.height() - std::clamp(to_px(0, h.y[static_cast<std::size_t>(j)]).y, box.t, box.b);
  }
  for (std::size_t k = 0; k < h.z.size(); ++k) {
    z.a[k] = std::isfinite(h.z[k]) ? h.z[k] : std::numeric_limits<double>::quiet_NaN();
  }
  gr.Dens(x, y, z, ViridisScheme(h.reverse).c_str());
  std::vector<Pt> placed;
  const Ticks level_fmt = NiceTicks(pp.z_min, pp.z_max, 8);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(level_fmt.step) + 1e-9)));
  for (double level : h.contour_levels) {
    const std::vector<Pt> segs = ContourSegments(h, level, to_px);
    for (std::size_t k = 0; k + 1 < segs.size(); k += 2) {
      cv.Segment(segs[k], segs[k + 1], Colour{255, 255, 255}, Dash::kSolid, 1, kZPolygon);
    }
    LabelContour(cv, fp, box, segs, FormatNumber(level, decimals), placed);
  }
  for (double level : h.bold_levels) {
    const std::vector<Pt> segs = ContourSegments(h, level, to_px);
    for (std::size_t k = 0; k + 1 < segs.size(); k += 2) {
      cv.Segment(segs[k], segs[k + 1], Colour{0, 0, 0}, Dash::kSolid, 3, kZPolygon + 0.01);
    }
  }
}

// Polygons (filled, clipped; the edge clipped segment by segment) and bands.
void DrawFills(Canvas& cv, const Panel& p, const PanelPlan& pp, const PanelPx& to_px) {
  const Rect& box = pp.box;
  for (const auto& g : p.polygons) {
    std::vector<Pt> poly;
    for (std::size_t k = 0; k < g.x.size(); ++k) poly.push_back(to_px(g.x[k], g.y[k]));
    const std::vector<Pt> clipped = ClipPolygon(poly, box);
    cv.Fill(clipped, g.fill, kZPolygon);
    if (g.edge && !clipped.empty()) {
      std::vector<Pt> ring = poly;
      ring.push_back(poly.front());
      for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
        Pt a = ring[k], b = ring[k + 1];
        if (ClipSegment(a, b, box)) cv.Segment(a, b, *g.edge, Dash::kSolid, g.edge_width_px, kZPolygon + 0.005);
      }
    }
  }
  for (const auto& b : p.bands) {
    const double x0 = std::max(std::min(b.x0, b.x1), pp.layout.x_min), x1 = std::min(std::max(b.x0, b.x1), pp.layout.x_max);
    if (x1 <= x0) continue;
    cv.Rectangle(Rect{to_px(x0, 0).x, box.t, to_px(x1, 0).x, box.b}, b.fill, kZBand);
  }
}

// Grid lines at the ticks (not over a heat map: they would read as contours).
void DrawGrid(Canvas& cv, const Panel& p, const PanelPlan& pp, const PanelPx& to_px) {
  if (!p.grid || p.heat_map) return;
  const Rect& box = pp.box;
  for (double v : pp.x_ticks.values) {
    const double x = to_px(v, 0).x;
    cv.Segment({x, box.t}, {x, box.b}, kGridColour, Dash::kSolid, 1, kZGrid);
  }
  for (double v : pp.y_ticks.values) {
    const double y = to_px(0, v).y;
    cv.Segment({box.l, y}, {box.r, y}, kGridColour, Dash::kSolid, 1, kZGrid);
  }
}

// One line, clipped to the box; NaN breaks it, and so does leaving the box.
void DrawLine(Canvas& cv, const LineSeries& l, double z, const Rect& box, const PanelPx& to_px) {
  std::vector<Pt> run;
  auto flush = [&] {
    if (run.size() >= 2) cv.Polyline(run, l.colour, l.dash, l.width_px, z);
    run.clear();
  };
  for (std::size_t k = 0; k + 1 < l.x.size(); ++k) {
    if (!std::isfinite(l.x[k]) || !std::isfinite(l.y[k]) || !std::isfinite(l.x[k + 1]) || !std::isfinite(l.y[k + 1])) {
      flush();
      continue;
    }
    Pt a = to_px(l.x[k], l.y[k]), b = to_px(l.x[k + 1], l.y[k + 1]);
    const Pt a0 = a;
    if (!ClipSegment(a, b, box)) {
      flush();
      continue;
    }
    const bool continues = !run.empty() && a.x == a0.x && a.y == a0.y && std::fabs(run.back().x - a.x) < 1e-9 &&
                           std::fabs(run.back().y - a.y) < 1e-9;
    if (!continues) {
      flush();
      run.push_back(a);
    }
    run.push_back(b);
  }
  flush();
}

// Lines, arrows (those starting inside the box and at least a pixel long) and points (inside the box).
void DrawSeries(Canvas& cv, const Panel& p, const PanelPlan& pp, const PanelPx& to_px) {
  const Rect& box = pp.box;
  for (std::size_t li = 0; li < p.lines.size(); ++li)
    DrawLine(cv, p.lines[li], kZLine + 0.001 * static_cast<double>(li), box, to_px);
  for (const auto& a : p.arrows) {
    cv.SetArrowPx(ArrowHeadPx(a.width_px));
    const std::size_t stride = std::max<std::size_t>(1, a.stride);
    for (std::size_t k = 0; k < a.x.size(); k += stride) {
      if (!std::isfinite(a.x[k]) || !std::isfinite(a.y[k]) || !std::isfinite(a.u[k]) || !std::isfinite(a.v[k])) continue;
      const Pt p0 = to_px(a.x[k], a.y[k]);
      const Pt p1 = to_px(a.x[k] + a.u[k] * a.length_per_unit, a.y[k] + a.v[k] * a.length_per_unit);
      if (p0.x < box.l || p0.x > box.r || p0.y < box.t || p0.y > box.b) continue;
      if (std::hypot(p1.x - p0.x, p1.y - p0.y) < 1.0) continue;
      cv.Segment(p0, p1, a.colour, Dash::kSolid, a.width_px, kZArrow, true);
    }
  }
  for (std::size_t si = 0; si < p.points.size(); ++si) {
    const auto& s = p.points[si];
    std::vector<Pt> pts;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      const Pt q = to_px(s.x[k], s.y[k]);
      if (q.x < box.l - 0.5 || q.x > box.r + 0.5 || q.y < box.t - 0.5 || q.y > box.b + 0.5) continue;
      pts.push_back(q);
    }
    cv.Marks(pts, s.marker, s.size_px, s.colour, s.filled, kZPoint + 0.001 * static_cast<double>(si));
  }
}

// Limit lines with their labels right of the box, pushed apart when they would collide.
void DrawLimits(Canvas& cv, const FigurePlan& fp, const Panel& p, const PanelPlan& pp, const PanelPx& to_px) {
  struct Lab {
    double y;
    std::string text;
    Colour c;
  };
  const Rect& box = pp.box;
  std::vector<Lab> labs;
  for (const auto& l : p.limits) {
    if (l.y < pp.layout.y_min || l.y > pp.layout.y_max) continue;
    const double y = to_px(0, l.y).y;
    cv.Segment({box.l, y}, {box.r, y}, l.colour, l.dash, l.width_px, kZLimit);
    if (!l.label.empty()) labs.push_back({y, l.label, l.colour});
  }
  std::sort(labs.begin(), labs.end(), [](const Lab& a, const Lab& b) { return a.y < b.y; });
  const double gap = 1.15 * fp.tick_em;
  for (std::size_t k = 1; k < labs.size(); ++k) labs[k].y = std::max(labs[k].y, labs[k - 1].y + gap);
  for (auto& lab : labs) {
    cv.Text(pp.limit_label_x, lab.y + 0.5 * kCapPerEm * fp.tick_em, lab.text, fp.tick_em, 'L',
            Colour{static_cast<std::uint8_t>(lab.c.r * 0.8), static_cast<std::uint8_t>(lab.c.g * 0.8),
                   static_cast<std::uint8_t>(lab.c.b * 0.8)});
  }
}

// Marker lines with labels at the top inside the box (right of the line unless that would leave the box), and
// free texts.
void DrawMarkersAndTexts(Canvas& cv, const FigurePlan& fp, const Panel& p, const PanelPlan& pp, const PanelPx& to_px) {
  const Rect& box = pp.box;
  const double em = fp.em;
  for (const auto& m : p.markers) {
    if (m.x < pp.layout.x_min || m.x > pp.layout.x_max) continue;
    const double x = to_px(m.x, 0).x;
    cv.Segment({x, box.t}, {x, box.b}, m.colour, m.dash, m.width_px, kZMarker);
    const bool flip = x + 0.3 * em + TextWidthPx(m.label, 0.85 * em) > box.r;
    cv.Text(flip ? x - 0.3 * em : x + 0.3 * em, box.t + 0.3 * em + kCapPerEm * 0.85 * em, m.label, 0.85 * em,
            flip ? 'R' : 'L', Colour{80, 80, 80}, false, kZMarker + 0.01);
  }
  for (const auto& t : p.texts) {
    const Pt q = to_px(t.x, t.y);
    cv.Text(q.x, q.y + 0.5 * kCapPerEm * em, t.text, 0.9 * em, 'L', t.colour, false, kZText);
  }
}

// Frame, ticks, tick labels, axis titles, panel title.
void DrawFrame(Canvas& cv, const FigurePlan& fp, const Panel& p, const PanelPlan& pp, const PanelPx& to_px) {
  const Rect& box = pp.box;
  const double em = fp.em;
  const double tick = 0.35 * em;
  cv.Polyline({{box.l, box.t}, {box.r, box.t}, {box.r, box.b}, {box.l, box.b}, {box.l, box.t}}, kFrame,
              Dash::kSolid, 1, kZFrame);
  for (std::size_t k = 0; k < pp.x_ticks.values.size(); ++k) {
    const double x = to_px(pp.x_ticks.values[k], 0).x;
    cv.Segment({x, box.b}, {x, box.b - tick}, kFrame, Dash::kSolid, 1, kZFrame);
    cv.Text(x, box.b + 0.4 * em + kCapPerEm * fp.tick_em, pp.x_ticks.labels[k], fp.tick_em, 'C', kFrame);
  }
  double widest_y_tick = 0;
  for (std::size_t k = 0; k < pp.y_ticks.values.size(); ++k) {
    const double y = to_px(0, pp.y_ticks.values[k]).y;
    cv.Segment({box.l, y}, {box.l + tick, y}, kFrame, Dash::kSolid, 1, kZFrame);
    cv.Text(box.l - 0.4 * em, y + 0.5 * kCapPerEm * fp.tick_em, pp.y_ticks.labels[k], fp.tick_em, 'R', kFrame);
    widest_y_tick = std::max(widest_y_tick, TextWidthPx(pp.y_ticks.labels[k], fp.tick_em));
  }
  cv.Text(0.5 * (box.l + box.r), box.b + 0.4 * em + 1.2 * fp.tick_em + 0.4 * em + kCapPerEm * em, AxisTitle(p.x),
          em, 'C', Colour{0, 0, 0});
  cv.TextUp(box.l - 0.4 * em - widest_y_tick - 0.5 * em, 0.5 * (box.t + box.b), AxisTitle(p.y), em, Colour{0, 0, 0});
  if (!p.title.empty()) {
    cv.Text(0.5 * (box.l + box.r), box.t - 0.6 * fp.title_em, p.title, fp.title_em, 'C', Colour{0, 0, 0}, true);
  }
}

// The heat map's colour bar: the scale in 64 steps, framed, with ticks, the bold levels and the value's title.
void DrawColourBar(Canvas& cv, const FigurePlan& fp, const HeatMap& h, const PanelPlan& pp) {
  const double em = fp.em;
  const double tick = 0.35 * em;
  const Rect& cb = pp.colour_bar;
  const int n = 64;
  for (int k = 0; k < n; ++k) {
    const double t0 = static_cast<double>(k) / n, t1 = static_cast<double>(k + 1) / n;
    cv.Rectangle(Rect{cb.l, cb.b - t1 * cb.h() - 0.5, cb.r, cb.b - t0 * cb.h()}, ViridisAt(0.5 * (t0 + t1), h.reverse),
                 kZFrame - 0.01);
  }
  cv.Polyline({{cb.l, cb.t}, {cb.r, cb.t}, {cb.r, cb.b}, {cb.l, cb.b}, {cb.l, cb.t}}, kFrame, Dash::kSolid, 1, kZFrame);
  for (std::size_t k = 0; k < pp.colour_ticks.values.size(); ++k) {
    const double v = pp.colour_ticks.values[k];
    if (v < pp.z_min || v > pp.z_max) continue;
    const double y = cb.b - (v - pp.z_min) / (pp.z_max - pp.z_min) * cb.h();
    cv.Segment({cb.r - tick, y}, {cb.r, y}, kFrame, Dash::kSolid, 1, kZFrame + 0.01);
    cv.Text(pp.colour_bar_ticks_x, y + 0.5 * kCapPerEm * fp.tick_em, pp.colour_ticks.labels[k], fp.tick_em, 'L', kFrame);
  }
  for (double v : h.bold_levels) {
    if (v < pp.z_min || v > pp.z_max) continue;
    const double y = cb.b - (v - pp.z_min) / (pp.z_max - pp.z_min) * cb.h();
    cv.Segment({cb.l, y}, {cb.r, y}, Colour{0, 0, 0}, Dash::kSolid, 3, kZFrame + 0.02);
  }
  const std::string title = h.value_unit == "-" ? h.value_name : h.value_name + " [" + h.value_unit + "]";
  cv.TextUp(pp.colour_bar_title_x, 0.5 * (cb.t + cb.b), title, em, Colour{0, 0, 0});
}

// One legend entry's sample at (x0, cy); returns the sample's width.
double DrawLegendSample(Canvas& cv, const LegendEntry& e, double x0, double cy, double em) {
  switch (e.kind) {
    case LegendEntry::kLine:
      cv.Segment({x0, cy}, {x0 + 28, cy}, e.colour, e.dash, e.width_px, kZLabel);
      break;
    case LegendEntry::kMarker:
      cv.Mark({x0 + 14, cy}, e.marker, e.size_px, e.colour, e.filled, kZLabel);
      break;
    case LegendEntry::kFill:
      cv.Rectangle(Rect{x0, cy - 0.45 * em, x0 + 28, cy + 0.45 * em}, e.colour, kZLabel - 0.01);
      if (e.edge) {
        cv.Polyline({{x0, cy - 0.45 * em}, {x0 + 28, cy - 0.45 * em}, {x0 + 28, cy + 0.45 * em},
                     {x0, cy + 0.45 * em}, {x0, cy - 0.45 * em}},
                    *e.edge, Dash::kSolid, 1, kZLabel);
      }
      break;
    case LegendEntry::kArrow:
      cv.SetArrowPx(ArrowHeadPx(e.width_px));
      cv.Segment({x0, cy}, {x0 + std::max(4.0, e.arrow_px), cy}, e.colour, Dash::kSolid, e.width_px, kZLabel, true);
      return std::max(28.0, e.arrow_px);
  }
  return 28;
}

// Legend: framed inside a free corner, a column right of the axes, or rows below them.
void DrawLegend(Canvas& cv, const FigurePlan& fp, const PanelPlan& pp) {
  if (pp.place == PanelPlan::kNoLegend) return;
  const double em = fp.em;
  const double row = pp.legend_row;
  if (pp.place == PanelPlan::kInside) {
    const Rect& r = pp.legend_rect;
    cv.Rectangle(r, Colour{255, 255, 255}, kZLabel - 0.03);
    cv.Polyline({{r.l, r.t}, {r.r, r.t}, {r.r, r.b}, {r.l, r.b}, {r.l, r.t}}, Colour{190, 190, 190}, Dash::kSolid, 1,
                kZLabel - 0.02);
  }
  double x0 = pp.legend_rect.l + (pp.place == PanelPlan::kInside ? 0.4 * em : 0.0);
  double y = pp.legend_rect.t + (pp.place == PanelPlan::kInside ? 0.2 * em : 0.0);
  for (const auto& e : pp.legend) {
    const double entry_w = LegendEntryWidth(e, em);
    if (pp.place == PanelPlan::kBelow && x0 > pp.legend_rect.l && x0 + entry_w > pp.legend_rect.r) {
      x0 = pp.legend_rect.l;
      y += row;
    }
    const double cy = y + 0.5 * row;
    const double sample_w = DrawLegendSample(cv, e, x0, cy, em);
    cv.Text(x0 + sample_w + 0.5 * em, cy + 0.5 * kCapPerEm * em, e.label, em, 'L', Colour{0, 0, 0});
    if (pp.place == PanelPlan::kBelow) {
      x0 += entry_w + 1.2 * em;
    } else {
      y += row;
    }
  }
}

// The panel's layers, bottom to top (depth orders them in MathGL; the order here matches it).
void DrawPanel(Canvas& cv, const FigurePlan& fp, const Panel& p, const PanelPlan& pp) {
  const PanelPx to_px{pp.box, pp.layout};
  if (p.heat_map) DrawHeatMap(cv, fp, *p.heat_map, pp, to_px);
  DrawFills(cv, p, pp, to_px);
  DrawGrid(cv, p, pp, to_px);
  DrawSeries(cv, p, pp, to_px);
  DrawLimits(cv, fp, p, pp, to_px);
  DrawMarkersAndTexts(cv, fp, p, pp, to_px);
  DrawFrame(cv, fp, p, pp, to_px);
  if (p.heat_map) DrawColourBar(cv, fp, *p.heat_map, pp);
  DrawLegend(cv, fp, pp);
}

}  // namespace

Colour SeriesColour(std::size_t i) {
  static constexpr std::array<Colour, 8> kOrder = {colours::kBlue,   colours::kVermillion, colours::kGreen,
                                                   colours::kOrange, colours::kPurple,     colours::kSkyBlue,
                                                   colours::kBlack,  colours::kYellow};
  return kOrder[i % kOrder.size()];
}

int PanelLayout::PixelX(double x) const {
  return static_cast<int>(std::lround(left_px + (x - x_min) / (x_max - x_min) * (right_px - left_px)));
}
int PanelLayout::PixelY(double y) const {
  return static_cast<int>(std::lround(bottom_px - (y - y_min) / (y_max - y_min) * (bottom_px - top_px)));
}

std::vector<PanelLayout> Layout(const Figure& figure) {
  std::vector<PanelLayout> out;
  for (const auto& p : Plan(figure).panels) out.push_back(p.layout);
  return out;
}

namespace {
void Draw(Canvas& cv, const Figure& figure) {
  const FigurePlan plan = Plan(figure);
  for (std::size_t i = 0; i < figure.panels.size(); ++i) DrawPanel(cv, plan, figure.panels[i], plan.panels[i]);
  cv.Overlay();
  if (!figure.title.empty()) {
    cv.Text(0.5 * figure.width_px, 1.5 * plan.title_em, figure.title, 1.2 * plan.title_em, 'C', Colour{0, 0, 0}, true);
  }
}

Image ToImage(mglGraph& gr) {
  Image img;
  img.width = gr.GetWidth();
  img.height = gr.GetHeight();
  const unsigned char* src = gr.GetRGBA();
  img.rgba.assign(src, src + static_cast<std::size_t>(img.width) * img.height * 4);
  return img;
}
}  // namespace

namespace {
// MathGL rasterizes with OpenMP; on a shared 2-core machine one thread is 2-3x faster than a contended
// team. Limits this thread's parallel regions to one thread while drawing and restores the setting.
class OneOmpThread {
 public:
  OneOmpThread() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneOmpThread() { omp_set_num_threads(saved_); }
  OneOmpThread(const OneOmpThread&) = delete;
  OneOmpThread& operator=(const OneOmpThread&) = delete;

 private:
  int saved_;
};
}  // namespace

Image Render(const Figure& figure) {
  Plan(figure);  // validate before allocating the canvas
  const OneOmpThread one_thread;
  Canvas cv(figure.width_px, figure.height_px);
  Draw(cv, figure);
  return ToImage(cv.gr());
}

void SavePng(const Figure& figure, const std::string& path) { WritePng(Render(figure), path); }

std::vector<Band> BandsWhere(const std::vector<double>& t, const std::vector<bool>& flag, const std::string& label,
                             Colour fill) {
  Require(t.size() == flag.size(), "BandsWhere: " + std::to_string(t.size()) + " times but " +
                                       std::to_string(flag.size()) + " flags");
  std::vector<Band> out;
  std::size_t k = 0;
  while (k < t.size()) {
    if (!flag[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e + 1 < t.size() && flag[e + 1]) ++e;
    // Extend each span half a sample either side so adjacent spans meet the unflagged samples.
    const double x0 = k > 0 ? 0.5 * (t[k - 1] + t[k]) : t[k];
    const double x1 = e + 1 < t.size() ? 0.5 * (t[e] + t[e + 1]) : t[e];
    out.push_back(Band{x0, x1, label, fill});
    k = e + 1;
  }
  return out;
}

Image TextBand(const std::string& text, int width_px, int height_px, double font_px) {
  Require(width_px >= 16 && height_px >= 8, "TextBand: size too small");
  const OneOmpThread one_thread;
  Canvas cv(width_px, height_px);
  cv.Text(0.5 * width_px, 0.5 * height_px + 0.5 * kCapPerEm * font_px, text, font_px, 'C', Colour{0, 0, 0});
  return ToImage(cv.gr());
}

}  // namespace forcebot::reports
