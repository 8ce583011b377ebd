// The closed-loop check's oscillation detector against the closed form: a centred moving average of N samples
// keeps D = sin(pi f N T) / (N sin(pi f T)) of a sampled sine of frequency f, so the fast part of A sin(2 pi f t)
// has amplitude A (1 - D) and, over whole periods, RMS A |1 - D| / sqrt(2). Swings pool over both feet and axes;
// stance rows and swings shorter than the window contribute nothing; a safe stop always counts.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/common/input_error.hpp"
#include "design/fit/closed_loop_check.hpp"

namespace forcebot::fit {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPeriod_s = 0.001;
constexpr double kWindow_s = 0.1;  // 101 samples, centred

// The right foot in swing throughout with f_x (and f_z when both) = A sin(2 pi f t); the left foot in stance.
std::vector<runtime::RigLogRow> SwingRows(double duration_s, double amplitude_N, double f_hz, bool both_axes) {
  const auto n = static_cast<std::size_t>(duration_s / kPeriod_s + 0.5);
  std::vector<runtime::RigLogRow> rows(n);
  for (std::size_t k = 0; k < n; ++k) {
    rows[k].t_s = static_cast<double>(k) * kPeriod_s;
    rows[k].r.phase = 0;
    rows[k].r.fx_N = amplitude_N * std::sin(2 * kPi * f_hz * rows[k].t_s);
    rows[k].r.fz_N = both_axes ? rows[k].r.fx_N : 0.0;
    rows[k].l.phase = 1;
    rows[k].l.fz_N = -600.0;  // the user's weight in stance: not a swing force
  }
  return rows;
}

double KeptFraction(double f_hz) {
  const double n = 101;
  return std::sin(kPi * f_hz * n * kPeriod_s) / (n * std::sin(kPi * f_hz * kPeriod_s));
}

TEST(SwingForceFastRms, GaitForceAt1p5HzPassesTheAverageAlmostWhole) {
  // 2.1 s: the 2000 samples evaluated (50 kept off each end) are exactly three periods of 1.5 Hz.
  const auto rows = SwingRows(2.1, 40.0, 1.5, true);
  const double expected = 40.0 * std::abs(1 - KeptFraction(1.5)) / std::sqrt(2.0);
  const double rms = SwingForceFastRms(rows, kPeriod_s, kWindow_s);
  EXPECT_NEAR(rms, expected, 1e-6 * 40.0);
  EXPECT_LT(rms, 2.0);
  EXPECT_FALSE(SustainedOscillation(0, rms, 10.0));
}

TEST(SwingForceFastRms, RingingAt10HzIsKeptWholeAndPoolsOverAxes) {
  // 2 s: 1900 evaluated samples, 19 periods of 10 Hz.
  const double hf_rms = 15.0 * std::abs(1 - KeptFraction(10.0)) / std::sqrt(2.0);
  const double both = SwingForceFastRms(SwingRows(2.0, 15.0, 10.0, true), kPeriod_s, kWindow_s);
  EXPECT_NEAR(both, hf_rms, 1e-6 * 15.0);
  EXPECT_TRUE(SustainedOscillation(0, both, 10.0)) << both;
  // Ringing on x alone: the quiet z axis's samples count too, so the pooled RMS is 1 / sqrt(2) of it.
  const double x_only = SwingForceFastRms(SwingRows(2.0, 15.0, 10.0, false), kPeriod_s, kWindow_s);
  EXPECT_NEAR(x_only, hf_rms / std::sqrt(2.0), 1e-6 * 15.0);
  EXPECT_FALSE(SustainedOscillation(0, x_only, 10.0)) << x_only;
}

TEST(SwingForceFastRms, StanceAndShortSwingsContributeNothing) {
  auto rows = SwingRows(2.0, 15.0, 10.0, true);
  const double base = SwingForceFastRms(rows, kPeriod_s, kWindow_s);
  // A 60-sample left swing (shorter than the 101-sample window) with a large ringing force: not evaluated.
  for (std::size_t k = 500; k < 560; ++k) {
    rows[k].l.phase = 0;
    rows[k].l.fx_N = 200.0 * ((k % 2) ? 1.0 : -1.0);
  }
  EXPECT_DOUBLE_EQ(SwingForceFastRms(rows, kPeriod_s, kWindow_s), base);
  // All in stance: no swing, 0.
  for (auto& row : rows) row.r.phase = row.l.phase = 1;
  EXPECT_EQ(SwingForceFastRms(rows, kPeriod_s, kWindow_s), 0.0);
  EXPECT_EQ(SwingForceFastRms({}, kPeriod_s, kWindow_s), 0.0);
}

TEST(SustainedOscillation, ASafeStopAlwaysCountsAndTheLimitIsStrict) {
  EXPECT_TRUE(SustainedOscillation(1, 0.0, 10.0));
  EXPECT_FALSE(SustainedOscillation(0, 10.0, 10.0));
  EXPECT_TRUE(SustainedOscillation(0, 10.001, 10.0));
}

TEST(SwingForceFastRms, BadWindowIsAClearError) {
  const auto rows = SwingRows(0.5, 1.0, 1.0, true);
  EXPECT_THROW(SwingForceFastRms(rows, 0.0, kWindow_s), InputError);
  EXPECT_THROW(SwingForceFastRms(rows, kPeriod_s, std::nan("")), InputError);
  EXPECT_THROW(SwingForceFastRms(rows, kPeriod_s, -0.1), InputError);
}

}  // namespace
}  // namespace forcebot::fit
