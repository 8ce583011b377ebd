// The force-plate stance detection's hysteresis exactly at its thresholds (gait_events.hpp: stance begins when
// the vertical force is more than on_N and ends when it is less than off_N): a force that sits exactly on a
// threshold must not switch the phase. Written from the rule, with forces built by hand.
#include <gtest/gtest.h>

#include <vector>

#include "design/mocap/gait_events.hpp"

namespace forcebot::mocap {
namespace {

// 1 s at 100 Hz: `level` from 0.2 s to 0.8 s, `rest` elsewhere.
std::vector<double> Plateau(double level, double rest, std::vector<double>& t) {
  std::vector<double> f;
  t.clear();
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.01 * k);
    f.push_back(k >= 20 && k <= 80 ? level : rest);
  }
  return f;
}

TEST(GaitEventsThreshold, AForceExactlyOnTheOnThresholdIsNotStance) {
  std::vector<double> t;
  const Debounce no_debounce{0.0, 0.0};
  const std::vector<double> on_the_threshold = Plateau(20.0, 0.0, t);
  EXPECT_TRUE(HysteresisIntervals(t, on_the_threshold, 20.0, 10.0, no_debounce).empty());
  const std::vector<double> just_above = Plateau(20.5, 0.0, t);
  const auto above = HysteresisIntervals(t, just_above, 20.0, 10.0, no_debounce);
  ASSERT_EQ(above.size(), 1u);
  EXPECT_NEAR(above[0].begin_s, 0.19 + 0.01 * 20.0 / 20.5, 1e-12);  // linear crossing of 20 N between 0 and 20.5
}

TEST(GaitEventsThreshold, AForceExactlyOnTheOffThresholdStaysStance) {
  // On at 100 N from 0.1 s, then exactly the 10 N off threshold from 0.2 to 0.8 s, then 0: stance lasts until
  // the force drops below 10 N after 0.8 s (its last 10 N sample), not when it reaches 10 N at 0.2 s.
  std::vector<double> t;
  std::vector<double> f = Plateau(10.0, 0.0, t);
  for (int k = 10; k < 20; ++k) f[static_cast<std::size_t>(k)] = 100.0;
  const auto s = HysteresisIntervals(t, f, 20.0, 10.0, Debounce{0.0, 0.0});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].end_s, 0.8, 1e-9);
}

}  // namespace
}  // namespace forcebot::mocap
