// Clipping and triangulation against hand-worked geometry: a segment through a box ends on its edges where the
// line meets them, a polygon clipped to a box keeps the area computed by hand, triangles cover the polygon.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "reports/draw/clip.hpp"

namespace forcebot::reports::detail {
namespace {

double Area(const std::vector<Pt>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += p[i].x * p[(i + 1) % p.size()].y - p[(i + 1) % p.size()].x * p[i].y;
  return 0.5 * std::abs(a);
}

const Rect kBox{0, 0, 10, 10};

TEST(ClipSegment, EndsOnTheEdgesWhereTheLineMeetsThem) {
  Pt a{-5, 5}, b{15, 5};  // horizontal through the box
  ASSERT_TRUE(ClipSegment(a, b, kBox));
  EXPECT_DOUBLE_EQ(a.x, 0);
  EXPECT_DOUBLE_EQ(b.x, 10);
  Pt c{-2, -2}, d{12, 5};  // y = -2 + 0.5 (x + 2): enters at x = 2 (y = 0), leaves at x = 10 (y = 4)
  ASSERT_TRUE(ClipSegment(c, d, kBox));
  EXPECT_NEAR(c.x, 2, 1e-12);
  EXPECT_NEAR(c.y, 0, 1e-12);
  EXPECT_NEAR(d.x, 10, 1e-12);
  EXPECT_NEAR(d.y, 4, 1e-12);
  Pt e{2, 3}, f{4, 5};  // inside: unchanged
  ASSERT_TRUE(ClipSegment(e, f, kBox));
  EXPECT_DOUBLE_EQ(e.x, 2);
  EXPECT_DOUBLE_EQ(f.y, 5);
  Pt g{-5, -1}, h{20, -1};  // above the box (y < top)
  EXPECT_FALSE(ClipSegment(g, h, kBox));
}

TEST(ClipPolygon, KeepsTheAreaInsideTheBox) {
  // A 20 x 4 strip from x = -5 across the box: 10 x 4 inside.
  EXPECT_NEAR(Area(ClipPolygon({{-5, 3}, {15, 3}, {15, 7}, {-5, 7}}, kBox)), 40.0, 1e-9);
  // A triangle with its apex outside: (0,0), (20,0), (0,20) clipped to the box is the whole box (100).
  EXPECT_NEAR(Area(ClipPolygon({{0, 0}, {20, 0}, {0, 20}}, kBox)), 100.0, 1e-9);
  // A diamond centred on the corner (10, 10) with half-diagonal 4: a quarter inside, 0.25 * 32 = 8.
  EXPECT_NEAR(Area(ClipPolygon({{10, 6}, {14, 10}, {10, 14}, {6, 10}}, kBox)), 8.0, 1e-9);
  EXPECT_TRUE(ClipPolygon({{20, 20}, {30, 20}, {30, 30}}, kBox).empty());
  EXPECT_TRUE(ClipPolygon({{1, 1}, {2, 2}}, kBox).empty());
}

TEST(Triangulate, TrianglesCoverAConcavePolygonEitherWinding) {
  // An L shape of area 3 x 1 + 1 x 2 = 5, counter-clockwise and clockwise. (Its reflex vertex is off every
  // diagonal: a reflex vertex exactly on a candidate ear's edge is not seen by the strict containment test.)
  std::vector<Pt> l = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (int pass = 0; pass < 2; ++pass) {
    const auto tris = Triangulate(l);
    ASSERT_EQ(tris.size(), 4u);
    double sum = 0;
    for (const auto& t : tris) sum += Area({t[0], t[1], t[2]});
    EXPECT_NEAR(sum, 5.0, 1e-12);
    std::reverse(l.begin(), l.end());
  }
}

}  // namespace
}  // namespace forcebot::reports::detail
