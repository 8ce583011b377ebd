// The figure layout (see plot_layout.hpp): every size in pixels, derived from the font size.
#include "reports/draw/plot_layout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "control/common/input_error.hpp"
#include "reports/draw/text_metrics.hpp"

namespace forcebot::reports::detail {

std::string Hex(Colour c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "{x%02X%02X%02X}", c.r, c.g, c.b);
  return buf;
}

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

void Require(bool ok, const std::string& what) {
  if (!ok) throw InputError("plot: " + what);
}

std::string AxisTitle(const AxisSpec& a) {
  if (a.unit == "-") return a.name;
  return a.name.empty() ? "[" + a.unit + "]" : a.name + " [" + a.unit + "]";
}

double LegendEntryWidth(const LegendEntry& e, double em) {
  const double sample = e.kind == LegendEntry::kArrow ? std::max(28.0, e.arrow_px) : 28.0;
  return sample + 0.5 * em + TextWidthPx(e.label, em);
}

namespace {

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

LegendEntry Entry(LegendEntry::Kind kind, const std::string& label, Colour colour) {
  LegendEntry e;
  e.kind = kind;
  e.label = label;
  e.colour = colour;
  return e;
}

// One entry per labelled series (the first of each label and colour): lines, points, fills, bands, arrows and
// an arrow series' scale key.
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
    LegendEntry e = Entry(LegendEntry::kLine, l.label, l.colour);
    e.dash = l.dash;
    e.width_px = l.width_px;
    add(e);
  }
  for (const auto& s : p.points) {
    LegendEntry e = Entry(LegendEntry::kMarker, s.label, s.colour);
    e.marker = s.marker;
    e.filled = s.filled;
    e.size_px = std::max(6.0, s.size_px);
    add(e);
  }
  for (const auto& g : p.polygons) {
    LegendEntry e = Entry(LegendEntry::kFill, g.label, g.fill);
    e.edge = g.edge;
    add(e);
  }
  for (const auto& b : p.bands) add(Entry(LegendEntry::kFill, b.label, b.fill));
  for (const auto& a : p.arrows) {
    LegendEntry e = Entry(LegendEntry::kArrow, a.label, a.colour);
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

// ---- Plan, step by step

void CheckFigure(const Figure& f) {
  Require(f.width_px >= 64 && f.height_px >= 64 && f.width_px <= 8000 && f.height_px <= 8000,
          "figure size " + std::to_string(f.width_px) + "x" + std::to_string(f.height_px) + " is outside 64..8000 px");
  Require(!f.panels.empty(), "figure \"" + f.title + "\" has no panels");
  Require(f.columns >= 1, "figure columns must be >= 1");
  Require(f.font_px >= 6 && f.font_px <= 60, "figure font_px must be within 6..60");
  for (std::size_t i = 0; i < f.panels.size(); ++i) CheckPanel(f.panels[i], i);
}

// The data ranges: everything drawn, padded (not along x for lines alone, not at all for a heat map), unless the
// axis gives its own limits.
void DataRange(const Panel& p, Needs& nd) {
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
}

// The margins around the axes: y title and tick labels left, the title above, x ticks and title below, and the
// fixed part of the right column (limit labels, colour bar).
void Margins(const Panel& p, const FigurePlan& plan, Needs& nd) {
  const double em = plan.em;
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
}

// The legend's entries (a heat map's bold contour first) and the size of one column of them.
void LegendEntries(const Panel& p, double em, double row_h, Needs& nd) {
  if (p.legend != LegendPlace::kNone) {
    const double approx_box_w = std::max(40.0, nd.cell.w() - nd.left - nd.right_fixed);
    nd.legend = CollectLegend(p, approx_box_w / (nd.x_max - nd.x_min));
    if (p.heat_map && !p.heat_map->bold_levels.empty() && !p.heat_map->bold_label.empty()) {
      LegendEntry e = Entry(LegendEntry::kLine, p.heat_map->bold_label, colours::kBlack);
      e.width_px = 3;
      nd.legend.insert(nd.legend.begin(), e);
    }
  }
  for (const auto& e : nd.legend) nd.legend_w = std::max(nd.legend_w, LegendEntryWidth(e, em));
  nd.legend_h = static_cast<double>(nd.legend.size()) * row_h;
}

// Where the legend goes: as asked, else inside a corner nothing is drawn in, else right of the axes when the
// axes keep 60 % of the cell, else below.
PanelPlan::Place LegendPlaceOf(const Panel& p, const Needs& nd, double em, double inset) {
  if (nd.legend.empty()) return PanelPlan::kNoLegend;
  if (p.legend == LegendPlace::kRight) return PanelPlan::kRight;
  if (p.legend == LegendPlace::kBelow) return PanelPlan::kBelow;
  Rect box{nd.cell.l + nd.left, nd.cell.t + nd.top, nd.cell.r - nd.right_fixed, nd.cell.b - nd.bottom};
  double x0 = nd.x_min, x1 = nd.x_max, y0 = nd.y_min, y1 = nd.y_max;
  if (p.equal_scale && box.w() > 1 && box.h() > 1) ApplyEqualScale(box, x0, x1, y0, y1);
  if (box.w() > nd.legend_w + 4 * em && box.h() > nd.legend_h + 2 * em) {
    for (const Rect& r : LegendCorners(box, nd.legend_w + 0.8 * em, nd.legend_h + 0.4 * em, inset))
      if (!Crowded(p, box, x0, x1, y0, y1, r)) return PanelPlan::kInside;
  }
  const double legend_col = nd.legend_w + 1.0 * em;
  if (nd.cell.w() - nd.left - nd.right_fixed - legend_col >= 0.6 * nd.cell.w()) return PanelPlan::kRight;
  return PanelPlan::kBelow;
}

// What one panel needs on its own.
Needs PanelNeeds(const Panel& p, const Rect& cell, const FigurePlan& plan, double row_h, double inset) {
  Needs nd;
  nd.cell = cell;
  DataRange(p, nd);
  Margins(p, plan, nd);
  LegendEntries(p, plan.em, row_h, nd);
  nd.place = LegendPlaceOf(p, nd, plan.em, inset);
  return nd;
}

// The shared edges: panels in a column share left and right edges, panels in a row share top and bottom.
struct Edges {
  std::vector<double> col_left, col_right, row_top, row_bottom;
};

// Aligns the panels; a legend below gets its rows (filled to the aligned width) in needs[i].below_h.
Edges Align(std::vector<Needs>& needs, int cols, int rows, double em, double row_h) {
  Edges g{std::vector<double>(cols, 0), std::vector<double>(cols, 0), std::vector<double>(rows, 0),
          std::vector<double>(rows, 0)};
  for (std::size_t i = 0; i < needs.size(); ++i) {
    const int col = static_cast<int>(i) % cols;
    const Needs& nd = needs[i];
    const double right = nd.right_fixed + (nd.place == PanelPlan::kRight ? nd.legend_w + 1.0 * em : 0.0);
    g.col_left[col] = std::max(g.col_left[col], nd.left);
    g.col_right[col] = std::max(g.col_right[col], right);
  }
  for (std::size_t i = 0; i < needs.size(); ++i) {
    Needs& nd = needs[i];
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    if (nd.place == PanelPlan::kBelow) {
      const double avail = nd.cell.w() - g.col_left[col] - g.col_right[col];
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
    g.row_top[row] = std::max(g.row_top[row], nd.top);
    g.row_bottom[row] = std::max(g.row_bottom[row], nd.bottom + nd.below_h);
  }
  return g;
}

// The axes box's ranges (equal scale applied) and ticks: as many x ticks as fit with their labels apart.
void AxesAndTicks(const Panel& p, const Needs& nd, const Rect& box, const FigurePlan& plan, PanelPlan& pp) {
  const double em = plan.em;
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
}

// The right column: limit labels, then the colour bar. Returns where a right legend starts.
double RightColumn(const Panel& p, const Needs& nd, const FigurePlan& plan, PanelPlan& pp) {
  const double em = plan.em;
  const Rect& box = pp.box;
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
  return x;
}

// The legend's rectangle; key arrows get their true length now the scale is known.
void PlaceLegend(const Panel& p, const Needs& nd, double x, double em, double row_h, double inset, PanelPlan& pp) {
  const Rect& box = pp.box;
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
}

}  // namespace

FigurePlan Plan(const Figure& f) {
  CheckFigure(f);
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

  std::vector<Needs> needs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    const Rect cell{col * cell_w, top0 + row * cell_h, (col + 1) * cell_w, top0 + (row + 1) * cell_h};
    needs[i] = PanelNeeds(f.panels[i], cell, plan, row_h, inset);
  }
  const Edges g = Align(needs, cols, rows, em, row_h);
  for (std::size_t i = 0; i < n; ++i) {
    const Panel& p = f.panels[i];
    const Needs& nd = needs[i];
    const int col = static_cast<int>(i) % cols, row = static_cast<int>(i) / cols;
    const Rect box{nd.cell.l + g.col_left[col], nd.cell.t + g.row_top[row], nd.cell.r - g.col_right[col],
                   nd.cell.b - g.row_bottom[row]};
    Require(box.w() > 40 && box.h() > 40,
            "panel " + std::to_string(i) + " \"" + p.title + "\": no room for the axes in a " +
                std::to_string(static_cast<int>(nd.cell.w())) + "x" + std::to_string(static_cast<int>(nd.cell.h())) +
                " px cell (legend or labels too wide; enlarge the figure)");
    PanelPlan pp;
    AxesAndTicks(p, nd, box, plan, pp);
    const double x = RightColumn(p, nd, plan, pp);
    PlaceLegend(p, nd, x, em, row_h, inset, pp);
    plan.panels.push_back(std::move(pp));
  }
  return plan;
}

}  // namespace forcebot::reports::detail
