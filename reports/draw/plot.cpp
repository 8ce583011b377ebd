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

namespace forcebot::reports {
namespace {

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

// ---------------------------------------------------------------- text

std::u32string DecodeUtf8(const std::string& s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int n = 0;
    char32_t cp = 0;
    if (c < 0x80) {
      cp = c;
    } else if ((c >> 5) == 0x6) {
      cp = c & 0x1f;
      n = 1;
    } else if ((c >> 4) == 0xe) {
      cp = c & 0x0f;
      n = 2;
    } else if ((c >> 3) == 0x1e) {
      cp = c & 0x07;
      n = 3;
    } else {
      cp = 0xfffd;  // stray continuation byte
    }
    ++i;
    for (int k = 0; k < n; ++k, ++i) {
      if (i >= s.size() || (static_cast<unsigned char>(s[i]) >> 6) != 0x2) {
        cp = 0xfffd;
        break;
      }
      cp = (cp << 6) | (static_cast<unsigned char>(s[i]) & 0x3f);
    }
    out.push_back(cp);
  }
  return out;
}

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

// Rough advance width of a text in a Helvetica-like font, in pixels (layout only; errs wide).
double TextWidthPx(const std::string& utf8, double em_px) {
  double w = 0.0;
  for (char32_t c : DecodeUtf8(utf8)) {
    if (c == U'{' || c == U'}') continue;
    if (c == U' ' || c == U'.' || c == U',' || c == U':' || c == U';' || c == U'|' || c == U'!' ||
        c == U'\'' || c == U'i' || c == U'l' || c == U'j' || c == U'(' || c == U')' || c == U'[' ||
        c == U']' || c == U'/' || c == U'·' || c == U'f' || c == U't' || c == U'r') {
      w += 0.32;
    } else if (c >= U'A' && c <= U'Z') {
      w += (c == U'M' || c == U'W') ? 0.86 : 0.70;
    } else if (c == U'm' || c == U'w' || c == U'%') {
      w += 0.86;
    } else {
      w += 0.57;
    }
  }
  return w * em_px;
}

std::string Hex(Colour c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "{x%02X%02X%02X}", c.r, c.g, c.b);
  return buf;
}

// ---------------------------------------------------------------- ticks

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  double step = 1;
};

std::string FormatNumber(double v, int decimals) {
  char buf[64];
  if (std::fabs(v) < 1e-12) v = 0.0;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(v));
  std::string s = buf;
  if (v < 0) s = "\u2212" + s;  // a real minus sign
  return s;
}

Ticks NiceTicks(double lo, double hi, int target) {
  Ticks t;
  target = std::max(2, target);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double nice = r < 1.5 ? 1.0 : r < 3.0 ? 2.0 : r < 7.0 ? 5.0 : 10.0;
  t.step = nice * mag;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(t.step) + 1e-9)));
  for (double k = std::ceil(lo / t.step - 1e-9); k * t.step <= hi + 1e-9 * t.step; k += 1.0) {
    const double v = k * t.step;
    t.values.push_back(v);
    t.labels.push_back(FormatNumber(v, decimals));
  }
  return t;
}

// ---------------------------------------------------------------- geometry

struct Rect {
  double l = 0, t = 0, r = 0, b = 0;  // pixels, top-left origin
  double w() const { return r - l; }
  double h() const { return b - t; }
};

struct Pt {
  double x, y;
};

// Cohen-Sutherland clip of segment a-b to rect (pixel space). false: fully outside.
bool ClipSegment(Pt& a, Pt& b, const Rect& r) {
  auto code = [&](const Pt& p) {
    int c = 0;
    if (p.x < r.l) c |= 1;
    if (p.x > r.r) c |= 2;
    if (p.y < r.t) c |= 4;
    if (p.y > r.b) c |= 8;
    return c;
  };
  int ca = code(a), cb = code(b);
  for (int iter = 0; iter < 8; ++iter) {
    if ((ca | cb) == 0) return true;
    if ((ca & cb) != 0) return false;
    const int c = ca ? ca : cb;
    Pt p{};
    if (c & 8) {
      p = {a.x + (b.x - a.x) * (r.b - a.y) / (b.y - a.y), r.b};
    } else if (c & 4) {
      p = {a.x + (b.x - a.x) * (r.t - a.y) / (b.y - a.y), r.t};
    } else if (c & 2) {
      p = {r.r, a.y + (b.y - a.y) * (r.r - a.x) / (b.x - a.x)};
    } else {
      p = {r.l, a.y + (b.y - a.y) * (r.l - a.x) / (b.x - a.x)};
    }
    if (c == ca) {
      a = p;
      ca = code(a);
    } else {
      b = p;
      cb = code(b);
    }
  }
  return false;
}

// Sutherland-Hodgman clip of a polygon to rect.
std::vector<Pt> ClipPolygon(std::vector<Pt> poly, const Rect& r) {
  auto clip_edge = [](const std::vector<Pt>& in, auto inside, auto intersect) {
    std::vector<Pt> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Pt& cur = in[i];
      const Pt& prev = in[(i + in.size() - 1) % in.size()];
      const bool ci = inside(cur), pi = inside(prev);
      if (ci) {
        if (!pi) out.push_back(intersect(prev, cur));
        out.push_back(cur);
      } else if (pi) {
        out.push_back(intersect(prev, cur));
      }
    }
    return out;
  };
  auto at_x = [](double x) {
    return [x](const Pt& a, const Pt& b) { return Pt{x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)}; };
  };
  auto at_y = [](double y) {
    return [y](const Pt& a, const Pt& b) { return Pt{a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y}; };
  };
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.x >= r.l; }, at_x(r.l));
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.x <= r.r; }, at_x(r.r));
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.y >= r.t; }, at_y(r.t));
  if (poly.size() < 3) return {};
  poly = clip_edge(poly, [&](const Pt& p) { return p.y <= r.b; }, at_y(r.b));
  return poly.size() < 3 ? std::vector<Pt>{} : poly;
}

// Ear-clipping triangulation of a simple polygon (either winding).
std::vector<std::array<Pt, 3>> Triangulate(std::vector<Pt> p) {
  std::vector<std::array<Pt, 3>> tris;
  double area = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Pt& a = p[i];
    const Pt& b = p[(i + 1) % p.size()];
    area += a.x * b.y - b.x * a.y;
  }
  if (area < 0) std::reverse(p.begin(), p.end());
  auto cross = [](const Pt& o, const Pt& a, const Pt& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::size_t guard = 0;
  while (p.size() > 3 && guard++ < 10000) {
    bool clipped = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Pt& a = p[(i + p.size() - 1) % p.size()];
      const Pt& b = p[i];
      const Pt& c = p[(i + 1) % p.size()];
      if (cross(a, b, c) <= 1e-12) continue;  // reflex or degenerate
      bool contains = false;
      for (std::size_t j = 0; j < p.size() && !contains; ++j) {
        const Pt& q = p[j];
        if (&q == &a || &q == &b || &q == &c) continue;
        contains = cross(a, b, q) > 0 && cross(b, c, q) > 0 && cross(c, a, q) > 0;
      }
      if (contains) continue;
      tris.push_back({a, b, c});
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // not simple: stop rather than loop
  }
  if (p.size() == 3) tris.push_back({p[0], p[1], p[2]});
  return tris;
}

// ---------------------------------------------------------------- layout

struct LegendEntry {
  enum Kind { kLine, kMarker, kFill, kArrow } kind = kLine;
  std::string label;
  Colour colour;
  Dash dash = Dash::kSolid;
  double width_px = 2;
  Marker marker = Marker::kCircle;
  bool filled = true;
  double size_px = 7;
  std::optional<Colour> edge;
  double arrow_px = 0;  // key arrow length
};

struct PanelPlan {
  PanelLayout layout;
  Rect box;
  Ticks x_ticks, y_ticks;
  std::vector<LegendEntry> legend;
  enum Place { kNoLegend, kInside, kRight, kBelow } place = kNoLegend;
  Rect legend_rect;              // inside: the framed box; right/below: where entries start and end
  double legend_row = 0;         // row height
  double limit_label_x = 0;      // left edge of the limit-line labels
  Rect colour_bar;               // empty when no heat map
  double colour_bar_ticks_x = 0;
  double colour_bar_title_x = 0;
  Ticks colour_ticks;
  double z_min = 0, z_max = 1;
};

struct FigurePlan {
  double em = 15, tick_em = 13.5, title_em = 17;
  std::vector<PanelPlan> panels;
};

void Require(bool ok, const std::string& what) {
  if (!ok) throw InputError("plot: " + what);
}

void CheckPanel(const Panel& p, std::size_t index) {
  const std::string where = "panel " + std::to_string(index) + (p.title.empty() ? "" : " \"" + p.title + "\"");
  Require(!p.x.unit.empty(), where + ": x axis \"" + p.x.name + "\" has no unit (use \"-\" if dimensionless)");
  Require(!p.y.unit.empty(), where + ": y axis \"" + p.y.name + "\" has no unit (use \"-\" if dimensionless)");
  for (const auto& l : p.lines) {
    Require(l.x.size() == l.y.size(), where + ": line \"" + l.label + "\" has " + std::to_string(l.x.size()) +
                                          " x values but " + std::to_string(l.y.size()) + " y values");
  }
  for (const auto& s : p.points) {
    Require(s.x.size() == s.y.size(), where + ": points \"" + s.label + "\" x/y lengths differ");
  }
  for (const auto& a : p.arrows) {
    Require(a.x.size() == a.y.size() && a.x.size() == a.u.size() && a.x.size() == a.v.size(),
            where + ": arrows \"" + a.label + "\" x/y/u/v lengths differ");
    Require(std::isfinite(a.length_per_unit) && a.length_per_unit > 0,
            where + ": arrows \"" + a.label + "\" need length_per_unit > 0");
  }
  for (const auto& g : p.polygons) {
    Require(g.x.size() == g.y.size() && g.x.size() >= 3, where + ": polygon \"" + g.label + "\" needs >= 3 x/y vertices");
  }
  if (p.heat_map) {
    const HeatMap& h = *p.heat_map;
    Require(h.x.size() >= 2 && h.y.size() >= 2, where + ": heat map needs at least 2x2 grid points");
    Require(h.z.size() == h.x.size() * h.y.size(),
            where + ": heat map z has " + std::to_string(h.z.size()) + " values, grid is " +
                std::to_string(h.x.size()) + "x" + std::to_string(h.y.size()));
    Require(std::is_sorted(h.x.begin(), h.x.end()) && std::is_sorted(h.y.begin(), h.y.end()),
            where + ": heat map x and y must ascend");
    Require(!h.value_unit.empty(), where + ": heat map value \"" + h.value_name + "\" has no unit");
  }
}

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
};

void ResolveRange(const AxisSpec& spec, Extent e, double pad, double& lo, double& hi) {
  if (!e.Valid()) {
    e.lo = 0;
    e.hi = 1;
  }
  if (e.hi - e.lo <= 1e-12 * std::max(1.0, std::fabs(e.hi))) {
    const double d = std::max(1e-9, std::fabs(e.hi) * 0.1);
    e.lo -= d;
    e.hi += d;
  }
  const double span = e.hi - e.lo;
  lo = std::isnan(spec.min) ? e.lo - pad * span : spec.min;
  hi = std::isnan(spec.max) ? e.hi + pad * span : spec.max;
  if (!(hi > lo)) hi = lo + 1;
}

std::string AxisTitle(const AxisSpec& a) {
  if (a.unit == "-") return a.name;
  return a.name.empty() ? "[" + a.unit + "]" : a.name + " [" + a.unit + "]";
}

std::vector<LegendEntry> CollectLegend(const Panel& p, double arrow_px_per_unit_x) {
  std::vector<LegendEntry> out;
  std::set<std::string> seen;
  auto add = [&](LegendEntry e) {
    if (e.label.empty()) return;
    const std::string key = e.label + Hex(e.colour);
    if (!seen.insert(key).second) return;
    out.push_back(std::move(e));
  };
  for (const auto& l : p.lines) {
    LegendEntry e;
    e.kind = LegendEntry::kLine;
    e.label = l.label;
    e.colour = l.colour;
    e.dash = l.dash;
    e.width_px = l.width_px;
    add(e);
  }
  for (const auto& s : p.points) {
    LegendEntry e;
    e.kind = LegendEntry::kMarker;
    e.label = s.label;
    e.colour = s.colour;
    e.marker = s.marker;
    e.filled = s.filled;
    e.size_px = std::max(6.0, s.size_px);
    add(e);
  }
  for (const auto& g : p.polygons) {
    LegendEntry e;
    e.kind = LegendEntry::kFill;
    e.label = g.label;
    e.colour = g.fill;
    e.edge = g.edge;
    add(e);
  }
  for (const auto& b : p.bands) {
    LegendEntry e;
    e.kind = LegendEntry::kFill;
    e.label = b.label;
    e.colour = b.fill;
    add(e);
  }
  for (const auto& a : p.arrows) {
    LegendEntry e;
    e.kind = LegendEntry::kArrow;
    e.label = a.label;
    e.colour = a.colour;
    e.width_px = a.width_px;
    e.arrow_px = 28;
    add(e);
    if (a.key_value > 0 && !a.key_label.empty()) {
      LegendEntry k = e;
      k.label = "scale: " + a.key_label;
      k.arrow_px = a.key_value * a.length_per_unit * arrow_px_per_unit_x;
      add(k);
    }
  }
  return out;
}

// What one panel needs around its axes, before the panels of a row / column are aligned.
struct Needs {
  Rect cell;
  double left = 0, top = 0, bottom = 0;   // margins
  double right_fixed = 0;                 // pad + limit labels + colour bar
  double limit_col = 0, bar_col = 0;
  double legend_w = 0, legend_h = 0;      // one entry per row
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  PanelPlan::Place place = PanelPlan::kNoLegend;
  std::vector<LegendEntry> legend;
  double below_h = 0;                     // extra bottom margin for a legend below
};

double LegendEntryWidth(const LegendEntry& e, double em) {
  const double sample = e.kind == LegendEntry::kArrow ? std::max(28.0, e.arrow_px) : 28.0;
  return sample + 0.5 * em + TextWidthPx(e.label, em);
}

// Equal scale: widen the range that has slack so one unit has the same pixel length on both axes.
void ApplyEqualScale(const Rect& box, double& x0, double& x1, double& y0, double& y1) {
  const double sx = (x1 - x0) / box.w(), sy = (y1 - y0) / box.h();
  if (sx > sy) {
    const double c = 0.5 * (y0 + y1), half = 0.5 * sx * box.h();
    y0 = c - half;
    y1 = c + half;
  } else {
    const double c = 0.5 * (x0 + x1), half = 0.5 * sy * box.w();
    x0 = c - half;
    x1 = c + half;
  }
}

// Whether anything drawn in the panel would show inside rect r (pixels): lines, points, arrows,
// fills, bands, limit and marker lines, texts, a heat map.
bool Crowded(const Panel& p, const Rect& box, double x0, double x1, double y0, double y1, Rect r) {
  if (p.heat_map) return true;
  r.l -= 3;
  r.t -= 3;
  r.r += 3;
  r.b += 3;
  auto px = [&](double x, double y) {
    return Pt{box.l + (x - x0) / (x1 - x0) * box.w(), box.b - (y - y0) / (y1 - y0) * box.h()};
  };
  auto inside = [&](const Pt& q, double pad) {
    return q.x >= r.l - pad && q.x <= r.r + pad && q.y >= r.t - pad && q.y <= r.b + pad;
  };
  for (const auto& l : p.lines) {
    for (std::size_t k = 0; k + 1 < l.x.size(); ++k) {
      if (!std::isfinite(l.x[k]) || !std::isfinite(l.y[k]) || !std::isfinite(l.x[k + 1]) || !std::isfinite(l.y[k + 1])) continue;
      Pt a = px(l.x[k], l.y[k]), b = px(l.x[k + 1], l.y[k + 1]);
      if (ClipSegment(a, b, r)) return true;
    }
    if (l.x.size() == 1 && inside(px(l.x[0], l.y[0]), 0)) return true;
  }
  for (const auto& s : p.points) {
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k]) && inside(px(s.x[k], s.y[k]), 0.5 * s.size_px)) return true;
    }
  }
  for (const auto& a : p.arrows) {
    for (std::size_t k = 0; k < a.x.size(); k += std::max<std::size_t>(1, a.stride)) {
      Pt b0 = px(a.x[k], a.y[k]);
      Pt b1 = px(a.x[k] + a.u[k] * a.length_per_unit, a.y[k] + a.v[k] * a.length_per_unit);
      if (ClipSegment(b0, b1, r)) return true;
    }
  }
  for (const auto& g : p.polygons) {
    std::vector<Pt> poly;
    for (std::size_t k = 0; k < g.x.size(); ++k) poly.push_back(px(g.x[k], g.y[k]));
    if (!ClipPolygon(poly, r).empty()) return true;
  }
  for (const auto& b : p.bands) {
    const double a0 = px(std::min(b.x0, b.x1), 0).x, a1 = px(std::max(b.x0, b.x1), 0).x;
    if (a1 >= r.l && a0 <= r.r) return true;
  }
  for (const auto& l : p.limits) {
    const double y = px(0, l.y).y;
    if (y >= r.t && y <= r.b) return true;
  }
  for (const auto& m : p.markers) {
    const double x = px(m.x, 0).x;
    if (x >= r.l - 0.5 * box.w() * 0.2 && x <= r.r) return true;  // its label runs right of the line
  }
  for (const auto& t : p.texts) {
    if (inside(px(t.x, t.y), 10)) return true;
  }
  return false;
}

// Legend box corners in preference order: top right, top left, bottom right, bottom left.
std::array<Rect, 4> LegendCorners(const Rect& box, double w, double h, double inset) {
  return {Rect{box.r - inset - w, box.t + inset, box.r - inset, box.t + inset + h},
          Rect{box.l + inset, box.t + inset, box.l + inset + w, box.t + inset + h},
          Rect{box.r - inset - w, box.b - inset - h, box.r - inset, box.b - inset},
          Rect{box.l + inset, box.b - inset - h, box.l + inset + w, box.b - inset}};
}

FigurePlan Plan(const Figure& f) {
  Require(f.width_px >= 64 && f.height_px >= 64 && f.width_px <= 8000 && f.height_px <= 8000,
          "figure size " + std::to_string(f.width_px) + "x" + std::to_string(f.height_px) + " is outside 64..8000 px");
  Require(!f.panels.empty(), "figure \"" + f.title + "\" has no panels");
  Require(f.columns >= 1, "figure columns must be >= 1");
  Require(f.font_px >= 6 && f.font_px <= 60, "figure font_px must be within 6..60");
  for (std::size_t i = 0; i < f.panels.size(); ++i) CheckPanel(f.panels[i], i);

  FigurePlan plan;
  plan.em = f.font_px;
  plan.tick_em = 0.9 * f.font_px;
  plan.title_em = 1.15 * f.font_px;
  const double em = plan.em;
  const std::size_t n = f.panels.size();
  const int cols = std::min<int>(f.columns, static_cast<int>(n));
  const int rows = static_cast<int>((n + cols - 1) / cols);
  const double top0 = f.title.empty() ? 0.0 : 2.4 * plan.title_em;
  const double cell_w = static_cast<double>(f.width_px) / cols;
  const double cell_h = (f.height_px - top0) / rows;
  const double row_h = 1.45 * em;
  const double inset = 0.5 * em;

  // 1. What each panel needs on its own.
  std::vector<Needs> needs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Panel& p = f.panels[i];
    Needs& nd = needs[i];
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    nd.cell = Rect{col * cell_w, top0 + row * cell_h, (col + 1) * cell_w, top0 + (row + 1) * cell_h};

    Extent ex, ey;
    bool x_tight = true;
    for (const auto& l : p.lines) {
      for (double v : l.x) ex.Add(v);
      for (double v : l.y) ey.Add(v);
    }
    for (const auto& s : p.points) {
      for (double v : s.x) ex.Add(v);
      for (double v : s.y) ey.Add(v);
      x_tight = false;
    }
    for (const auto& g : p.polygons) {
      for (double v : g.x) ex.Add(v);
      for (double v : g.y) ey.Add(v);
      x_tight = false;
    }
    for (const auto& a : p.arrows) {
      for (std::size_t k = 0; k < a.x.size(); k += std::max<std::size_t>(1, a.stride)) {
        ex.Add(a.x[k]);
        ey.Add(a.y[k]);
        ex.Add(a.x[k] + a.u[k] * a.length_per_unit);
        ey.Add(a.y[k] + a.v[k] * a.length_per_unit);
      }
      x_tight = false;
    }
    for (const auto& b : p.bands) {
      ex.Add(b.x0);
      ex.Add(b.x1);
    }
    for (const auto& l : p.limits) ey.Add(l.y);
    for (const auto& m : p.markers) ex.Add(m.x);
    for (const auto& t : p.texts) {
      ex.Add(t.x);
      ey.Add(t.y);
    }
    double x_pad = x_tight ? 0.0 : 0.04, y_pad = 0.06;
    if (p.heat_map) {
      const HeatMap& h = *p.heat_map;
      ex.Add(h.x.front());
      ex.Add(h.x.back());
      ey.Add(h.y.front());
      ey.Add(h.y.back());
      x_pad = 0.0;
      y_pad = 0.0;
    }
    ResolveRange(p.x, ex, x_pad, nd.x_min, nd.x_max);
    ResolveRange(p.y, ey, y_pad, nd.y_min, nd.y_max);

    const double est_h = nd.cell.h() - 5.0 * em;
    const Ticks yt0 = NiceTicks(nd.y_min, nd.y_max, static_cast<int>(std::clamp(est_h / (2.6 * em), 2.0, 9.0)));
    double y_tick_w = 0;
    for (const auto& s : yt0.labels) y_tick_w = std::max(y_tick_w, TextWidthPx(s, plan.tick_em));
    nd.left = 0.6 * em + 1.3 * em + 0.5 * em + y_tick_w + 0.4 * em;  // pad, y title, gap, ticks, tick gap
    nd.top = p.title.empty() ? 0.9 * em : 2.1 * plan.title_em;
    nd.bottom = 0.4 * em + 1.2 * plan.tick_em + 0.4 * em + 1.2 * em + 0.5 * em;

    double limit_w = 0;
    for (const auto& l : p.limits) limit_w = std::max(limit_w, TextWidthPx(l.label, plan.tick_em));
    nd.limit_col = limit_w > 0 ? limit_w + 0.8 * em : 0.0;
    if (p.heat_map) {
      const HeatMap& h = *p.heat_map;
      Extent ez;
      for (double v : h.z) ez.Add(v);
      const double z0 = std::isnan(h.z_min) ? (ez.Valid() ? ez.lo : 0.0) : h.z_min;
      double z1 = std::isnan(h.z_max) ? (ez.Valid() ? ez.hi : 1.0) : h.z_max;
      if (!(z1 > z0)) z1 = z0 + 1;
      const Ticks ct = NiceTicks(z0, z1, 5);
      double w = 0;
      for (const auto& s : ct.labels) w = std::max(w, TextWidthPx(s, plan.tick_em));
      nd.bar_col = 0.8 * em + 1.1 * em + 0.4 * em + w + 0.6 * em + 1.3 * em;
    }
    nd.right_fixed = 0.8 * em + nd.limit_col + nd.bar_col;

    if (p.legend != LegendPlace::kNone) {
      const double approx_box_w = std::max(40.0, nd.cell.w() - nd.left - nd.right_fixed);
      nd.legend = CollectLegend(p, approx_box_w / (nd.x_max - nd.x_min));
      if (p.heat_map && !p.heat_map->bold_levels.empty() && !p.heat_map->bold_label.empty()) {
        LegendEntry e;
        e.kind = LegendEntry::kLine;
        e.label = p.heat_map->bold_label;
        e.colour = colours::kBlack;
        e.width_px = 3;
        nd.legend.insert(nd.legend.begin(), e);
      }
    }
    for (const auto& e : nd.legend) nd.legend_w = std::max(nd.legend_w, LegendEntryWidth(e, em));
    nd.legend_h = static_cast<double>(nd.legend.size()) * row_h;

    // Where the legend goes.
    if (nd.legend.empty()) {
      nd.place = PanelPlan::kNoLegend;
    } else if (p.legend == LegendPlace::kRight) {
      nd.place = PanelPlan::kRight;
    } else if (p.legend == LegendPlace::kBelow) {
      nd.place = PanelPlan::kBelow;
    } else {
      Rect box{nd.cell.l + nd.left, nd.cell.t + nd.top, nd.cell.r - nd.right_fixed, nd.cell.b - nd.bottom};
      double x0 = nd.x_min, x1 = nd.x_max, y0 = nd.y_min, y1 = nd.y_max;
      if (p.equal_scale && box.w() > 1 && box.h() > 1) ApplyEqualScale(box, x0, x1, y0, y1);
      bool free_corner = false;
      if (box.w() > nd.legend_w + 4 * em && box.h() > nd.legend_h + 2 * em) {
        for (const Rect& r : LegendCorners(box, nd.legend_w + 0.8 * em, nd.legend_h + 0.4 * em, inset)) {
          if (!Crowded(p, box, x0, x1, y0, y1, r)) {
            free_corner = true;
            break;
          }
        }
      }
      const double legend_col = nd.legend_w + 1.0 * em;
      if (free_corner) {
        nd.place = PanelPlan::kInside;
      } else if (nd.cell.w() - nd.left - nd.right_fixed - legend_col >= 0.6 * nd.cell.w()) {
        nd.place = PanelPlan::kRight;
      } else {
        nd.place = PanelPlan::kBelow;
      }
    }
  }

  // 2. Align: panels in a column share left and right edges, panels in a row share top and bottom.
  std::vector<double> col_left(cols, 0), col_right(cols, 0), row_top(rows, 0), row_bottom(rows, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int col = static_cast<int>(i) % cols;
    const Needs& nd = needs[i];
    const double right = nd.right_fixed + (nd.place == PanelPlan::kRight ? nd.legend_w + 1.0 * em : 0.0);
    col_left[col] = std::max(col_left[col], nd.left);
    col_right[col] = std::max(col_right[col], right);
  }
  for (std::size_t i = 0; i < n; ++i) {
    Needs& nd = needs[i];
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    if (nd.place == PanelPlan::kBelow) {
      const double avail = nd.cell.w() - col_left[col] - col_right[col];
      double x = 0;
      int lines = 1;
      for (const auto& e : nd.legend) {
        const double w = LegendEntryWidth(e, em) + 1.2 * em;
        if (x > 0 && x + w > avail) {
          ++lines;
          x = 0;
        }
        x += w;
      }
      nd.below_h = 0.3 * em + lines * row_h;
    }
    row_top[row] = std::max(row_top[row], nd.top);
    row_bottom[row] = std::max(row_bottom[row], nd.bottom + nd.below_h);
  }

  // 3. Boxes, ranges, ticks, legend rectangles.
  for (std::size_t i = 0; i < n; ++i) {
    const Panel& p = f.panels[i];
    const Needs& nd = needs[i];
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    PanelPlan pp;
    Rect box{nd.cell.l + col_left[col], nd.cell.t + row_top[row], nd.cell.r - col_right[col],
             nd.cell.b - row_bottom[row]};
    Require(box.w() > 40 && box.h() > 40,
            "panel " + std::to_string(i) + " \"" + p.title + "\": no room for the axes in a " +
                std::to_string(static_cast<int>(nd.cell.w())) + "x" + std::to_string(static_cast<int>(nd.cell.h())) +
                " px cell (legend or labels too wide; enlarge the figure)");
    pp.layout.x_min = nd.x_min;
    pp.layout.x_max = nd.x_max;
    pp.layout.y_min = nd.y_min;
    pp.layout.y_max = nd.y_max;
    if (p.equal_scale) ApplyEqualScale(box, pp.layout.x_min, pp.layout.x_max, pp.layout.y_min, pp.layout.y_max);
    pp.box = box;
    pp.layout.left_px = static_cast<int>(std::lround(box.l));
    pp.layout.top_px = static_cast<int>(std::lround(box.t));
    pp.layout.right_px = static_cast<int>(std::lround(box.r));
    pp.layout.bottom_px = static_cast<int>(std::lround(box.b));
    pp.y_ticks = NiceTicks(pp.layout.y_min, pp.layout.y_max, static_cast<int>(std::clamp(box.h() / (2.6 * em), 2.0, 9.0)));
    Ticks xt;
    for (int target = 10; target >= 2; --target) {
      xt = NiceTicks(pp.layout.x_min, pp.layout.x_max, target);
      double widest = 0;
      for (const auto& s : xt.labels) widest = std::max(widest, TextWidthPx(s, plan.tick_em));
      const double spacing = box.w() * xt.step / (pp.layout.x_max - pp.layout.x_min);
      if (widest + 1.2 * em < spacing) break;
    }
    pp.x_ticks = xt;

    // Right column: limit labels, then the colour bar, then a right legend.
    double x = box.r + 0.5 * em;
    pp.limit_label_x = x;
    x += nd.limit_col;
    if (p.heat_map) {
      const HeatMap& h = *p.heat_map;
      Extent ez;
      for (double v : h.z) ez.Add(v);
      pp.z_min = std::isnan(h.z_min) ? (ez.Valid() ? ez.lo : 0.0) : h.z_min;
      pp.z_max = std::isnan(h.z_max) ? (ez.Valid() ? ez.hi : 1.0) : h.z_max;
      if (!(pp.z_max > pp.z_min)) pp.z_max = pp.z_min + 1;
      pp.colour_ticks = NiceTicks(pp.z_min, pp.z_max, 5);
      pp.colour_bar = Rect{x + 0.3 * em, box.t, x + 0.3 * em + 1.1 * em, box.b};
      pp.colour_bar_ticks_x = pp.colour_bar.r + 0.4 * em;
      double w = 0;
      for (const auto& s : pp.colour_ticks.labels) w = std::max(w, TextWidthPx(s, plan.tick_em));
      pp.colour_bar_title_x = pp.colour_bar_ticks_x + w + 0.6 * em + 1.0 * em;
      x += nd.bar_col;
    }

    // Legend: key arrows get their true length now the scale is known.
    pp.legend = nd.legend;
    const double px_per_x = box.w() / (pp.layout.x_max - pp.layout.x_min);
    for (auto& e : pp.legend) {
      if (e.kind == LegendEntry::kArrow && e.label.rfind("scale: ", 0) == 0) {
        for (const auto& a : p.arrows) {
          if ("scale: " + a.key_label == e.label) e.arrow_px = a.key_value * a.length_per_unit * px_per_x;
        }
      }
    }
    double legend_w = 0;
    for (const auto& e : pp.legend) legend_w = std::max(legend_w, LegendEntryWidth(e, em));
    pp.legend_row = row_h;
    pp.place = nd.place;
    if (pp.place == PanelPlan::kInside) {
      const double w = legend_w + 0.8 * em, h = nd.legend_h + 0.4 * em;
      const auto corners = LegendCorners(box, w, h, inset);
      pp.legend_rect = corners[0];
      for (const Rect& r : corners) {
        if (!Crowded(p, box, pp.layout.x_min, pp.layout.x_max, pp.layout.y_min, pp.layout.y_max, r)) {
          pp.legend_rect = r;
          break;
        }
      }
    } else if (pp.place == PanelPlan::kRight) {
      pp.legend_rect = Rect{x + 0.5 * em, box.t, x + 0.5 * em + legend_w, box.t + nd.legend_h};
    } else if (pp.place == PanelPlan::kBelow) {
      const double y0 = box.b + nd.bottom + 0.1 * em;
      pp.legend_rect = Rect{box.l, y0, box.r, y0 + nd.below_h};
    }
    plan.panels.push_back(std::move(pp));
  }
  return plan;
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

void DrawPanel(Canvas& cv, const FigurePlan& fp, const Panel& p, const PanelPlan& pp) {
  const Rect& box = pp.box;
  const PanelLayout& L = pp.layout;
  auto to_px = [&](double x, double y) {
    return Pt{box.l + (x - L.x_min) / (L.x_max - L.x_min) * box.w(),
              box.b - (y - L.y_min) / (L.y_max - L.y_min) * box.h()};
  };
  const double em = fp.em;
  const Colour kFrame{60, 60, 60};
  const Colour kGridColour{225, 225, 225};

  // Heat map: Dens in the overlay frame too (grid nodes placed at their pixel positions, clamped to
  // the box), at depth 0 under every other layer; contours by marching squares (thin white, labelled;
  // bold black), so their widths and labels match the rest of the figure.
  if (p.heat_map) {
    const HeatMap& h = *p.heat_map;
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
    auto contour = [&](double level) {
      std::vector<Pt> segs;  // end-point pairs, pixels, clipped
      std::vector<Pt> raw;
      for (std::size_t j = 0; j + 1 < h.y.size(); ++j) {
        for (std::size_t i = 0; i + 1 < h.x.size(); ++i) MarchSquare(h, i, j, level, raw);
      }
      for (std::size_t k = 0; k + 1 < raw.size(); k += 2) {
        Pt a0 = to_px(raw[k].x, raw[k].y), b0 = to_px(raw[k + 1].x, raw[k + 1].y);
        if (ClipSegment(a0, b0, box)) {
          segs.push_back(a0);
          segs.push_back(b0);
        }
      }
      return segs;
    };
    std::vector<Pt> placed;
    const Ticks level_fmt = NiceTicks(pp.z_min, pp.z_max, 8);
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(level_fmt.step) + 1e-9)));
    for (double level : h.contour_levels) {
      const std::vector<Pt> segs = contour(level);
      for (std::size_t k = 0; k + 1 < segs.size(); k += 2) {
        cv.Segment(segs[k], segs[k + 1], Colour{255, 255, 255}, Dash::kSolid, 1, kZPolygon);
      }
      // Label where it is far from the other labels and from the edges, nearest the centre.
      const std::string text = FormatNumber(level, decimals);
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
      if (found) {
        placed.push_back(at);
        cv.Rectangle(Rect{at.x - 0.5 * tw, at.y - 0.5 * th, at.x + 0.5 * tw, at.y + 0.5 * th}, Colour{255, 255, 255},
                     kZText - 0.01);
        cv.Text(at.x, at.y + 0.5 * kCapPerEm * fp.tick_em, text, fp.tick_em, 'C', Colour{40, 40, 40}, false, kZText);
      }
    }
    for (double level : h.bold_levels) {
      const std::vector<Pt> segs = contour(level);
      for (std::size_t k = 0; k + 1 < segs.size(); k += 2) {
        cv.Segment(segs[k], segs[k + 1], Colour{0, 0, 0}, Dash::kSolid, 3, kZPolygon + 0.01);
      }
    }
  }

  // Polygons.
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
  // Bands.
  for (const auto& b : p.bands) {
    const double x0 = std::max(std::min(b.x0, b.x1), L.x_min), x1 = std::min(std::max(b.x0, b.x1), L.x_max);
    if (x1 <= x0) continue;
    cv.Rectangle(Rect{to_px(x0, 0).x, box.t, to_px(x1, 0).x, box.b}, b.fill, kZBand);
  }
  // Grid (not over a heat map: it would read as contours).
  if (p.grid && !p.heat_map) {
    for (double v : pp.x_ticks.values) {
      const double x = to_px(v, 0).x;
      cv.Segment({x, box.t}, {x, box.b}, kGridColour, Dash::kSolid, 1, kZGrid);
    }
    for (double v : pp.y_ticks.values) {
      const double y = to_px(0, v).y;
      cv.Segment({box.l, y}, {box.r, y}, kGridColour, Dash::kSolid, 1, kZGrid);
    }
  }
  // Lines, clipped to the box; NaN breaks a line.
  for (std::size_t li = 0; li < p.lines.size(); ++li) {
    const auto& l = p.lines[li];
    const double z = kZLine + 0.001 * static_cast<double>(li);
    std::vector<Pt> run;
    auto flush = [&] {
      if (run.size() >= 2) cv.Polyline(run, l.colour, l.dash, l.width_px, z);
      run.clear();
    };
    for (std::size_t k = 0; k + 1 < l.x.size(); ++k) {
      if (!std::isfinite(l.x[k]) || !std::isfinite(l.y[k]) || !std::isfinite(l.x[k + 1]) ||
          !std::isfinite(l.y[k + 1])) {
        flush();
        continue;
      }
      Pt a = to_px(l.x[k], l.y[k]), b = to_px(l.x[k + 1], l.y[k + 1]);
      const Pt a0 = a;
      if (!ClipSegment(a, b, box)) {
        flush();
        continue;
      }
      const bool continues = !run.empty() && a.x == a0.x && a.y == a0.y &&
                             std::fabs(run.back().x - a.x) < 1e-9 && std::fabs(run.back().y - a.y) < 1e-9;
      if (!continues) {
        flush();
        run.push_back(a);
      }
      run.push_back(b);
    }
    flush();
  }
  // Arrows.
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
  // Points.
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
  // Limit lines with their labels right of the box; labels pushed apart when they would collide.
  {
    struct Lab {
      double y;
      std::string text;
      Colour c;
    };
    std::vector<Lab> labs;
    for (const auto& l : p.limits) {
      if (l.y < L.y_min || l.y > L.y_max) continue;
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
  // Marker lines with labels at the top inside the box.
  for (const auto& m : p.markers) {
    if (m.x < L.x_min || m.x > L.x_max) continue;
    const double x = to_px(m.x, 0).x;
    cv.Segment({x, box.t}, {x, box.b}, m.colour, m.dash, m.width_px, kZMarker);
    // The label runs right of the line unless that would leave the box.
    const bool flip = x + 0.3 * em + TextWidthPx(m.label, 0.85 * em) > box.r;
    cv.Text(flip ? x - 0.3 * em : x + 0.3 * em, box.t + 0.3 * em + kCapPerEm * 0.85 * em, m.label, 0.85 * em,
            flip ? 'R' : 'L', Colour{80, 80, 80}, false, kZMarker + 0.01);
  }
  for (const auto& t : p.texts) {
    const Pt q = to_px(t.x, t.y);
    cv.Text(q.x, q.y + 0.5 * kCapPerEm * em, t.text, 0.9 * em, 'L', t.colour, false, kZText);
  }

  // Frame, ticks, tick labels, axis titles, panel title.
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

  // Colour bar.
  if (p.heat_map) {
    const HeatMap& h = *p.heat_map;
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

  // Legend: framed inside a free corner, a column right of the axes, or rows below them.
  if (pp.place == PanelPlan::kNoLegend) return;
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
    double sample_w = 28;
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
        sample_w = std::max(28.0, e.arrow_px);
        cv.SetArrowPx(ArrowHeadPx(e.width_px));
        cv.Segment({x0, cy}, {x0 + std::max(4.0, e.arrow_px), cy}, e.colour, Dash::kSolid, e.width_px, kZLabel, true);
        break;
    }
    cv.Text(x0 + sample_w + 0.5 * em, cy + 0.5 * kCapPerEm * em, e.label, em, 'L', Colour{0, 0, 0});
    if (pp.place == PanelPlan::kBelow) {
      x0 += entry_w + 1.2 * em;
    } else {
      y += row;
    }
  }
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

namespace {
struct EnvelopeCorners {
  double rated_at_max, mom_corner, mom_at_max;
};
EnvelopeCorners Corners(const TorqueSpeedEnvelope& e) {
  return {std::isnan(e.rated_torque_at_max_speed_Nm) ? e.rated_torque_Nm : e.rated_torque_at_max_speed_Nm,
          std::isnan(e.momentary_corner_speed_rpm) ? e.rated_speed_rpm : e.momentary_corner_speed_rpm,
          std::isnan(e.momentary_torque_at_max_speed_Nm) ? e.momentary_torque_Nm : e.momentary_torque_at_max_speed_Nm};
}
double Knee(double w, double w_corner, double t_corner, double w_max, double t_max) {
  if (w <= w_corner || w_max <= w_corner) return t_corner;
  return t_corner + (t_max - t_corner) * (w - w_corner) / (w_max - w_corner);
}
void CheckEnvelope(const TorqueSpeedEnvelope& e) {
  Require(e.rated_torque_Nm > 0 && e.momentary_torque_Nm >= e.rated_torque_Nm,
          "envelope \"" + e.name + "\": need 0 < rated torque <= momentary torque");
  Require(e.rated_speed_rpm > 0 && e.max_speed_rpm >= e.rated_speed_rpm,
          "envelope \"" + e.name + "\": need 0 < rated speed <= max speed");
}
}  // namespace

bool InsideContinuous(const TorqueSpeedEnvelope& e, double speed_rpm, double torque_Nm) {
  const EnvelopeCorners c = Corners(e);
  const double w = std::fabs(speed_rpm), t = std::fabs(torque_Nm);
  return w <= e.max_speed_rpm && t <= Knee(w, e.rated_speed_rpm, e.rated_torque_Nm, e.max_speed_rpm, c.rated_at_max);
}

bool InsideMomentary(const TorqueSpeedEnvelope& e, double speed_rpm, double torque_Nm) {
  const EnvelopeCorners c = Corners(e);
  const double w = std::fabs(speed_rpm), t = std::fabs(torque_Nm);
  return w <= e.max_speed_rpm && t <= Knee(w, c.mom_corner, e.momentary_torque_Nm, e.max_speed_rpm, c.mom_at_max);
}

Panel TorqueSpeedPanel(const TorqueSpeedEnvelope& e, const std::vector<OperatingPoints>& points,
                       const std::string& title) {
  CheckEnvelope(e);
  const EnvelopeCorners c = Corners(e);
  Panel p;
  p.title = title;
  p.x = AxisSpec{"speed |ω|", "rpm", 0.0, kAuto};
  p.y = AxisSpec{"torque |τ|", "N·m", 0.0, kAuto};
  Polygon mom;
  mom.x = {0, 0, c.mom_corner, e.max_speed_rpm, e.max_speed_rpm};
  mom.y = {0, e.momentary_torque_Nm, e.momentary_torque_Nm, c.mom_at_max, 0};
  mom.label = "momentary region";
  mom.fill = Tint(colours::kOrange, 0.28);
  mom.edge = colours::kOrange;
  Polygon cont;
  cont.x = {0, 0, e.rated_speed_rpm, e.max_speed_rpm, e.max_speed_rpm};
  cont.y = {0, e.rated_torque_Nm, e.rated_torque_Nm, c.rated_at_max, 0};
  cont.label = "continuous region";
  cont.fill = Tint(colours::kBlue, 0.30);
  cont.edge = colours::kBlue;
  p.polygons = {mom, cont};
  char buf[96];
  std::snprintf(buf, sizeof buf, "rated %.3g N·m", e.rated_torque_Nm);
  p.limits.push_back(LimitLine{e.rated_torque_Nm, buf, colours::kBlue, Dash::kDashed, 1.2});
  std::snprintf(buf, sizeof buf, "momentary %.3g N·m", e.momentary_torque_Nm);
  p.limits.push_back(LimitLine{e.momentary_torque_Nm, buf, colours::kVermillion, Dash::kDashed, 1.2});
  std::snprintf(buf, sizeof buf, "max %.4g rpm", e.max_speed_rpm);
  p.markers.push_back(MarkerLine{e.max_speed_rpm, buf, colours::kGrey, Dash::kDotted, 1.2});
  double t_max = e.momentary_torque_Nm, w_max = e.max_speed_rpm;
  for (const auto& op : points) {
    Require(op.speed_rpm.size() == op.torque_Nm.size(), "operating points \"" + op.label + "\": speed/torque lengths differ");
    PointSeries s;
    s.label = op.label;
    s.colour = op.colour;
    s.marker = op.marker;
    s.size_px = op.size_px;
    for (std::size_t k = 0; k < op.speed_rpm.size(); ++k) {
      s.x.push_back(std::fabs(op.speed_rpm[k]));
      s.y.push_back(std::fabs(op.torque_Nm[k]));
      if (std::isfinite(s.x.back())) w_max = std::max(w_max, s.x.back());
      if (std::isfinite(s.y.back())) t_max = std::max(t_max, s.y.back());
    }
    p.points.push_back(std::move(s));
  }
  p.x.max = 1.06 * w_max;
  p.y.max = 1.1 * t_max;
  return p;
}

Image TextBand(const std::string& text, int width_px, int height_px, double font_px) {
  Require(width_px >= 16 && height_px >= 8, "TextBand: size too small");
  const OneOmpThread one_thread;
  Canvas cv(width_px, height_px);
  cv.Text(0.5 * width_px, 0.5 * height_px + 0.5 * kCapPerEm * font_px, text, font_px, 'C', Colour{0, 0, 0});
  return ToImage(cv.gr());
}

}  // namespace forcebot::reports
