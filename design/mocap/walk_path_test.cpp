// Tests of the walking direction and straight steady segments on paths with known answers.
#include "design/mocap/walk_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forcebot::mocap {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Path {
  std::vector<double> t, x, z;
  // Appends `s` seconds at speed v (m/s) along heading h (deg), with a lateral sway of 3 cm per stride.
  void Walk(double s, double v, double h_deg, double rate = 100) {
    const double h = h_deg * kPi / 180;
    for (int k = 0; k < static_cast<int>(s * rate); ++k) {
      const double t0 = t.empty() ? 0 : t.back() + 1 / rate;
      const double x0 = x.empty() ? 0 : x.back(), z0 = z.empty() ? 0 : z.back();
      const double sway = 0.03 * std::sin(2 * kPi * t0 / 1.1) - (t.empty() ? 0 : 0.03 * std::sin(2 * kPi * (t0 - 1 / rate) / 1.1));
      t.push_back(t0);
      x.push_back(x0 + v / rate * std::cos(h) - sway * std::sin(h));
      z.push_back(z0 + v / rate * std::sin(h) + sway * std::cos(h));
    }
  }
};

TEST(WalkPath, StraightWalkIsOneSegmentWithItsHeading) {
  for (double h : {0.0, 90.0, -135.0, 30.0}) {
    Path p;
    p.Walk(3.0, 1.3, h);
    const auto s = WalkStretches(p.t, p.x, p.z, WalkPathParams{});
    ASSERT_EQ(s.size(), 1u) << h;
    EXPECT_EQ(s[0].kind, "straight steady walking");
    EXPECT_NEAR(s[0].heading_deg, h, 3.0);
    EXPECT_NEAR(s[0].speed_mps, 1.3, 0.05);
    EXPECT_EQ(s[0].first, 0u);
    EXPECT_EQ(s[0].last, p.t.size() - 1);
  }
}

TEST(WalkPath, StandWalkTurnWalkStand) {
  Path p;
  p.Walk(1.5, 0.0, 0);
  p.Walk(3.0, 1.2, 0);
  p.Walk(0.6, 0.6, 90);  // the turn: a short sideways stretch between the two headings
  p.Walk(3.0, 1.2, 180);
  p.Walk(1.5, 0.0, 180);
  const auto s = WalkStretches(p.t, p.x, p.z, WalkPathParams{});
  int straight = 0;
  for (const auto& w : s)
    if (w.kind == "straight steady walking") {
      ++straight;
      EXPECT_TRUE(std::fabs(w.heading_deg) < 5 || std::fabs(std::fabs(w.heading_deg) - 180) < 5) << w.heading_deg;
    }
  EXPECT_EQ(straight, 2);
  EXPECT_EQ(s.front().kind, "standing");
  EXPECT_EQ(s.back().kind, "standing");
  // Every frame is in exactly one stretch, in order.
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_EQ(s[i].first, s[i - 1].last + 1);
}

TEST(WalkPath, SpeedChangeEndsASegment) {
  Path p;
  p.Walk(3.0, 0.8, 0);
  p.Walk(3.0, 1.6, 0);  // doubling the speed: beyond the 25 % steadiness tolerance
  const auto s = WalkStretches(p.t, p.x, p.z, WalkPathParams{});
  int straight = 0;
  for (const auto& w : s) straight += w.kind == "straight steady walking";
  EXPECT_EQ(straight, 2);
}

TEST(WalkPath, SnapsOnlyNearALabAxis) {
  bool snapped = false;
  EXPECT_DOUBLE_EQ(SnapHeading(3.0 * kPi / 180, WalkPathParams{}, snapped), 0.0);
  EXPECT_TRUE(snapped);
  EXPECT_NEAR(SnapHeading(-92.0 * kPi / 180, WalkPathParams{}, snapped), -kPi / 2, 1e-12);
  EXPECT_NEAR(SnapHeading(30.0 * kPi / 180, WalkPathParams{}, snapped), 30.0 * kPi / 180, 1e-12);
  EXPECT_FALSE(snapped);
}

TEST(WalkPath, WalkingFrameRotation) {
  // Walking along lab +Z: forward is +Z and the walker's right is lab -X.
  double x = 0.2, z = 1.0;
  ToWalkingFrame(0.0, 1.0, x, z);
  EXPECT_DOUBLE_EQ(x, 1.0);
  EXPECT_DOUBLE_EQ(z, -0.2);
}

}  // namespace
}  // namespace forcebot::mocap
