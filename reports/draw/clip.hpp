// Internal to reports/draw/: pixel-space geometry for the figures. Segments and polygons clipped to the axes
// box (Cohen-Sutherland, Sutherland-Hodgman), and simple polygons cut into triangles (ear clipping) for the
// canvas's filled faces. Pixels, top-left origin.
#pragma once

#include <array>
#include <vector>

namespace forcebot::reports::detail {

struct Rect {
  double l = 0, t = 0, r = 0, b = 0;  // pixels, top-left origin
  double w() const { return r - l; }
  double h() const { return b - t; }
};

struct Pt {
  double x, y;
};

// Clips segment a-b to rect in place. false: fully outside.
bool ClipSegment(Pt& a, Pt& b, const Rect& r);
// The part of a polygon inside rect (empty when none, or fewer than 3 vertices).
std::vector<Pt> ClipPolygon(std::vector<Pt> poly, const Rect& r);
// Triangles covering a simple polygon of either winding (stops, leaving the rest, if it is not simple).
std::vector<std::array<Pt, 3>> Triangulate(std::vector<Pt> p);

}  // namespace forcebot::reports::detail
