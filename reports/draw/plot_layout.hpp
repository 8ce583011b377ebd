// Internal to reports/draw/: the figure layout. Plan(figure) validates a figure and places every panel: the
// axes box, ranges and ticks, the legend (inside a free corner, right of the axes or below them), the
// limit-line labels and the colour bar, with panels in a column sharing left and right edges and panels in a
// row sharing top and bottom. plot.cpp draws what the plan says.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/draw/clip.hpp"
#include "reports/draw/plot.hpp"

namespace forcebot::reports::detail {

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  double step = 1;
};

// v with `decimals` decimals and a real minus sign.
std::string FormatNumber(double v, int decimals);
// About `target` ticks at 1, 2 or 5 times a power of ten within [lo, hi].
Ticks NiceTicks(double lo, double hi, int target);
// MathGL's colour markup, {xRRGGBB}.
std::string Hex(Colour c);
// Throws InputError("plot: what") unless ok.
void Require(bool ok, const std::string& what);
// "name [unit]" ("name" for "-").
std::string AxisTitle(const AxisSpec& a);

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


// Width of a legend entry: its sample, a gap and its label.
double LegendEntryWidth(const LegendEntry& e, double em);

// Throws InputError naming the figure or panel for a bad figure.
FigurePlan Plan(const Figure& f);

}  // namespace forcebot::reports::detail
