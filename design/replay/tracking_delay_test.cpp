// The tracking delay on synthetic signals with a known answer: a command and the same signal k samples later (per
// segment and pooled), a first-order lag (a fraction of a cycle), two channels taken together, a gain and an offset
// (which a correlation does not see), segments too short or too flat, and the swing segments away from transitions.
#include "design/replay/tracking_delay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "control/common/input_error.hpp"

namespace forcebot::replay {
namespace {

std::vector<bool> Flags(const std::string& s) {
  std::vector<bool> v;
  for (char c : s) v.push_back(c == '1');
  return v;
}

// A smooth random-looking command (sum of incommensurate sines) and the same signal k samples later.
std::vector<double> Signal(std::size_t n, double dt) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    v[i] = 0.6 * std::sin(2 * M_PI * 1.3 * t) + 0.3 * std::sin(2 * M_PI * 3.7 * t + 0.4) +
           0.1 * std::sin(2 * M_PI * 7.1 * t);
  }
  return v;
}

TEST(EstimateDelay, RecoversAKnownDelayPerSegmentAndPooled) {
  const double dt = 1e-3;
  const std::size_t n = 4000, delay = 12;
  const auto c = Signal(n, dt);
  std::vector<double> m(n, 0.0);
  for (std::size_t i = delay; i < n; ++i) m[i] = c[i - delay];
  const DelayEstimate d = EstimateDelay(c, m, {{100, 1300}, {1500, 2500}, {2700, 3900}}, dt, 0.1);
  ASSERT_EQ(d.segments, 3u);
  EXPECT_NEAR(d.pooled_ms, 12.0, 0.3);
  EXPECT_GT(d.pooled_correlation, 0.99);
  for (double s : d.segment_ms) EXPECT_NEAR(s, 12.0, 0.3);
  EXPECT_NEAR(d.min_ms, 12.0, 0.3);
  EXPECT_NEAR(d.max_ms, 12.0, 0.3);
}

TEST(EstimateDelay, FractionalDelayByParabola) {
  // A first-order lag with time constant tau delays a slow signal by about tau: 5 ms here.
  const double dt = 1e-3, tau = 0.005;
  const std::size_t n = 3000;
  const auto c = Signal(n, dt);
  std::vector<double> m(n, 0.0);
  const double a = std::exp(-dt / tau);
  for (std::size_t i = 1; i < n; ++i) m[i] = a * m[i - 1] + (1 - a) * c[i - 1];
  const DelayEstimate d = EstimateDelay(c, m, {{200, 2900}}, dt, 0.1);
  ASSERT_EQ(d.segments, 1u);
  EXPECT_GT(d.pooled_ms, 4.5);
  EXPECT_LT(d.pooled_ms, 6.5);
}

TEST(EstimateDelay, SkipsShortAndFlatSegments) {
  const double dt = 1e-3;
  const auto c = Signal(2000, dt);
  const std::vector<double> flat(2000, 0.3);
  // 100 samples < 4 x 100-sample lag range: skipped; a flat command: skipped.
  EXPECT_EQ(EstimateDelay(c, c, {{0, 100}}, dt, 0.1).segments, 0u);
  const DelayEstimate d = EstimateDelay(flat, flat, {{0, 2000}}, dt, 0.1);
  EXPECT_EQ(d.segments, 0u);
  EXPECT_TRUE(std::isnan(d.pooled_ms));
  EXPECT_THROW(EstimateDelay(c, flat, {{0, 10}}, 0.0), InputError);
}

// Two channels, both delayed by 9 samples, one of them scaled and offset (a velocity loop with a gain error and a
// bias): the correlation peak is the delay all the same, per segment and pooled over the channels.
TEST(EstimateDelay, TwoChannelsTogetherIgnoringGainAndOffset) {
  const double dt = 1e-3;
  const std::size_t n = 3000, delay = 9;
  const auto cx = Signal(n, dt);
  std::vector<double> cz(n), mx(n, 0.0), mz(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) cz[i] = 0.5 * cx[(i + 400) % n];
  for (std::size_t i = delay; i < n; ++i) {
    mx[i] = cx[i - delay];
    mz[i] = 0.7 * cz[i - delay] + 0.05;
  }
  const DelayEstimate d = EstimateDelay({{cx, mx}, {cz, mz}}, {{100, 1400}, {1500, 2900}}, dt);
  ASSERT_EQ(d.segments, 2u);
  EXPECT_NEAR(d.pooled_ms, 9.0, 0.3);
  EXPECT_NEAR(d.median_ms, 9.0, 0.3);
  EXPECT_GT(d.pooled_correlation, 0.99);
  const DelayEstimate z = EstimateDelay(cz, mz, {{100, 1400}}, dt);
  EXPECT_NEAR(z.pooled_ms, 9.0, 0.3);
  std::vector<double> short_m(n - 1);
  EXPECT_THROW(EstimateDelay({{cx, mx}, {cz, short_m}}, {{0, 10}}, dt), InputError);
}

TEST(Segments, AwayFromChanges) {
  // Changes at 3 (0->1) and 9 (1->0); window 1 removes 2..4 and 8..10.
  const auto s = SegmentsAwayFromChanges(Flags("000111111000000"), 1);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].first, 5u);
  EXPECT_EQ(s[0].second, 8u);
  EXPECT_TRUE(SegmentsAwayFromChanges(Flags("0000"), 2).empty());
  const auto all = SegmentsAwayFromChanges(Flags("1111"), 2);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].second, 4u);
}

}  // namespace
}  // namespace forcebot::replay
