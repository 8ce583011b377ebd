// Report figures drawn with MathGL (headless mglGraph, its own vector fonts, WritePNG). Takes plain data:
// series of doubles with labels and units; knows nothing of the solver that produced them. Report time only.
//
// A Figure is a canvas of a set size in pixels with a grid of Panels. A Panel is one pair of axes with
// layers drawn in this order: heat map, filled polygons, shaded x-bands, grid, lines, arrows, points,
// limit lines, texts. Its legend goes in a corner of the axes that no data, fill or line crosses, or
// outside (right, or below in narrow panels); limit-line labels sit just right of the axes box at their
// height; so neither covers data. Panels in one column share their left and right edges. Colours default to the Okabe-Ito palette
// (colour-blind safe); the heat map uses viridis.
//
// Text: plain UTF-8 ("τ [N·m]", "≤ 100 mm/s"). MathGL markup is escaped except sub/superscript groups
// written with braces: "m_{v}" draws m with subscript v, "x_tm_m" draws literally.
// Every axis must name its unit (use "-" for a dimensionless one): an empty unit is an InputError.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "reports/draw/image.hpp"

namespace forcebot::reports {

struct Colour {
  std::uint8_t r = 0, g = 0, b = 0;
};

// Okabe & Ito (2008) colour-blind safe palette.
namespace colours {
inline constexpr Colour kBlack{0, 0, 0};
inline constexpr Colour kOrange{230, 159, 0};
inline constexpr Colour kSkyBlue{86, 180, 233};
inline constexpr Colour kGreen{0, 158, 115};
inline constexpr Colour kYellow{240, 228, 66};
inline constexpr Colour kBlue{0, 114, 178};
inline constexpr Colour kVermillion{213, 94, 0};
inline constexpr Colour kPurple{204, 121, 167};
inline constexpr Colour kGrey{120, 120, 120};
}  // namespace colours

// The i-th series colour (blue, vermillion, green, orange, purple, sky blue, black, yellow, repeating).
Colour SeriesColour(std::size_t i);
// c mixed with white: opacity 1 gives c, 0 gives white (light fills that stay opaque and printable).
constexpr Colour Tint(Colour c, double opacity) {
  auto mix = [opacity](std::uint8_t v) {
    return static_cast<std::uint8_t>(255.0 - (255.0 - v) * opacity + 0.5);
  };
  return Colour{mix(c.r), mix(c.g), mix(c.b)};
}

enum class Dash { kSolid, kDashed, kDotted, kDashDot };
enum class Marker { kCircle, kSquare, kTriangle, kDiamond, kCross, kPlus, kStar };

inline constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();

struct AxisSpec {
  std::string name;          // "time", "output torque"
  std::string unit;          // "s", "N·m", "-" for dimensionless; required
  double min = kAuto;        // NaN: from the data (with a small pad)
  double max = kAuto;
};

struct LineSeries {
  std::vector<double> x, y;  // same length; NaN breaks the line
  std::string label;         // empty: not in the legend
  Colour colour = colours::kBlue;
  double width_px = 2.0;
  Dash dash = Dash::kSolid;
};

struct PointSeries {
  std::vector<double> x, y;
  std::string label;
  Colour colour = colours::kVermillion;
  Marker marker = Marker::kCircle;
  double size_px = 7.0;      // marker diameter
  bool filled = true;
};

// A shaded interval of x over the full height of the axes (gait phases: stance shaded).
struct Band {
  double x0 = 0, x1 = 0;
  std::string label;         // bands sharing a label share one legend entry
  Colour fill = Tint(colours::kSkyBlue, 0.25);
};

// A horizontal limit line; its label is written right of the axes box at the line's height.
struct LimitLine {
  double y = 0;
  std::string label;         // "rated 6.37 N·m"
  Colour colour = colours::kVermillion;
  Dash dash = Dash::kDashed;
  double width_px = 1.5;
};

// A vertical marker line (heel strike, toe-off); label drawn at the top, inside the axes.
struct MarkerLine {
  double x = 0;
  std::string label;
  Colour colour = colours::kGrey;
  Dash dash = Dash::kDotted;
  double width_px = 1.5;
};

// A filled closed polygon (torque-speed regions, workspace outline).
struct Polygon {
  std::vector<double> x, y;  // vertices, not repeated at the end
  std::string label;
  Colour fill = Tint(colours::kBlue, 0.2);
  std::optional<Colour> edge;  // outline colour, none: no outline
  double edge_width_px = 1.5;
};

// Arrows (u, v) drawn from points (x, y): interaction-force vectors along the foot path.
// An arrow of value (u, v) spans (u, v) * length_per_unit in axis units, so lengths are comparable
// across figures; a key arrow of key_value units is drawn in the legend with key_label.
struct ArrowSeries {
  std::vector<double> x, y, u, v;
  double length_per_unit = 0.001;   // axis units per unit of (u, v), e.g. 0.001 m per N
  std::size_t stride = 1;           // draw every stride-th arrow
  std::string label;                // "interaction force"
  double key_value = 0;             // e.g. 50 (N); 0: no key arrow
  std::string key_label;            // "50 N"
  Colour colour = colours::kOrange;
  double width_px = 2.0;
};

struct TextNote {
  double x = 0, y = 0;              // axis units; the text starts here (left aligned, vertically centred)
  std::string text;
  Colour colour = colours::kBlack;
};

// A scalar field z(x, y) on a rectangular grid: z[j * x.size() + i] is the value at (x[i], y[j]).
struct HeatMap {
  std::vector<double> x, y, z;      // x ascending, y ascending; NaN cells are left white
  std::string value_name;           // colour bar title, "effort"
  std::string value_unit;           // required, "N" or "-"
  double z_min = kAuto, z_max = kAuto;
  std::vector<double> contour_levels;   // thin labelled contours
  std::vector<double> bold_levels;      // thick black contours (a stability boundary at margin = 0)
  std::string bold_label;               // legend entry for the bold contours ("stable boundary: margin = 0")
  bool reverse = false;             // low values bright instead of dark
};

// kFit: inside the axes in a corner no data crosses, else right of the axes when the panel is wide,
// else below the axes.
enum class LegendPlace { kFit, kRight, kBelow, kNone };

struct Panel {
  std::string title;
  AxisSpec x, y;
  std::optional<HeatMap> heat_map;
  std::vector<Polygon> polygons;
  std::vector<Band> bands;
  std::vector<LineSeries> lines;
  std::vector<ArrowSeries> arrows;
  std::vector<PointSeries> points;
  std::vector<LimitLine> limits;
  std::vector<MarkerLine> markers;
  std::vector<TextNote> texts;
  bool equal_scale = false;         // one axis unit is the same length in x and y (paths in metres)
  bool grid = true;                 // light grid at the ticks (never drawn over a heat map)
  LegendPlace legend = LegendPlace::kFit;
};

struct Figure {
  int width_px = 1200;
  int height_px = 500;
  std::string title;                // above all panels; empty: none
  int columns = 1;                  // panels fill rows left to right
  std::vector<Panel> panels;
  double font_px = 15.0;            // body text height (tick labels slightly smaller, titles larger)
};

// Where a panel's axes box ended up and which ranges it shows, so callers and tests can map data to pixels.
struct PanelLayout {
  int left_px = 0, top_px = 0, right_px = 0, bottom_px = 0;  // the axes box, pixels from the top-left
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;        // the ranges drawn
  // Pixel column / row of a data point (rounded), top-left origin.
  int PixelX(double x) const;
  int PixelY(double y) const;
};

// Checks the figure (sizes, units, series lengths) and computes the layout. Throws InputError.
std::vector<PanelLayout> Layout(const Figure& figure);
// Draws the figure. The image is width_px x height_px, opaque.
Image Render(const Figure& figure);
// Draws and writes it with MathGL's PNG writer. Throws InputError naming the path.
void SavePng(const Figure& figure, const std::string& path);

// ---- helpers that build common panels from plain numbers ----

// Turns a per-sample flag (e.g. stance) into shaded bands covering the flagged spans of t.
std::vector<Band> BandsWhere(const std::vector<double>& t, const std::vector<bool>& flag,
                             const std::string& label, Colour fill = Tint(colours::kSkyBlue, 0.25));

// Text drawn with MathGL's fonts into a white band (captions of render strips). height_px tall.
Image TextBand(const std::string& text, int width_px, int height_px, double font_px = 15.0);

}  // namespace forcebot::reports
