// Tests of gap filling against a known trajectory (a swinging marker, a smooth curve).
#include "design/mocap/gaps.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace forcebot::mocap {
namespace {

TrcData Swing(std::size_t n = 200, double rate = 100) {
  TrcData d;
  TrcMarker m;
  m.name = "R.Heel";
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    d.t_s.push_back(t);
    d.frame_number.push_back(static_cast<long>(k + 1));
    d.line_of_frame.push_back(static_cast<int>(k + 7));
    m.x_m.push_back(1.2 * t + 0.3 * std::sin(2 * 3.14159265358979 * t));  // walking plus swing
    m.y_m.push_back(0.05 + 0.1 * std::sin(3.14159265358979 * t) * std::sin(3.14159265358979 * t));
    m.z_m.push_back(0.1);
  }
  d.markers.push_back(m);
  return d;
}

TEST(Gaps, ShortGapsAreFilledCloseToTheTruth) {
  const TrcData truth = Swing();
  TrcData d = truth;
  for (std::size_t k : {20ul, 100ul, 101ul, 102ul, 103ul, 104ul}) d.markers[0].x_m[k] = std::nan("");  // 1 and 5 frames
  const GapReport r = FillGaps(d, {"R.Heel"}, 0.1);
  ASSERT_EQ(r.filled.size(), 2u);
  EXPECT_EQ(r.filled[1].frames, 5u);
  EXPECT_NEAR(r.filled[1].begin_s, 1.0, 1e-12);
  EXPECT_NEAR(r.filled[1].length_s, 0.05, 1e-12);
  EXPECT_TRUE(r.long_gaps.empty());
  EXPECT_EQ(r.first, 0u);
  EXPECT_EQ(r.last, 199u);
  for (std::size_t k = 0; k < 200; ++k) EXPECT_NEAR(d.markers[0].x_m[k], truth.markers[0].x_m[k], 1e-3) << k;
}

TEST(Gaps, LongGapsAndGapsAtTheEndsAreLeftOut) {
  TrcData d = Swing();
  for (std::size_t k = 30; k < 80; ++k) d.markers[0].y_m[k] = std::nan("");  // 0.5 s
  d.markers[0].z_m[199] = std::nan("");                                          // at the end: no support after
  const GapReport r = FillGaps(d, {"R.Heel"}, 0.1);
  EXPECT_TRUE(r.filled.empty());
  ASSERT_EQ(r.long_gaps.size(), 2u);
  EXPECT_NEAR(r.long_gaps[0].length_s, 0.5, 1e-12);
  EXPECT_EQ(r.first, 80u);  // the longest complete stretch
  EXPECT_EQ(r.last, 198u);
}

}  // namespace
}  // namespace forcebot::mocap
