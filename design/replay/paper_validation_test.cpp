// The two log figures the paper reports and the replay metrics lack, on logs built here with a known answer: a
// platform velocity that is the command delayed by exactly 12 cycles (tracking delay 12 ms), swings of known
// length after a short first one (a standing start, skipped); and the tolerance table's own consistency.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "design/replay/paper_validation.hpp"

namespace forcebot::replay {
namespace {

constexpr double kPeriod = 0.001;

// Right foot: stance 400 rows, then swings of first_swing rows and then swing rows, each followed by 400 rows of
// stance; in swing v_cmd = (0.8 sin(pi s), 0.3 sin(2 pi s)) over the swing progress s, v = v_cmd delay rows late.
std::vector<runtime::RigLogRow> Log(int first_swing, int swing, int swings, int delay) {
  std::vector<runtime::RigLogRow> rows;
  std::vector<double> vx_cmd, vz_cmd;
  const auto add = [&](int phase, double vx, double vz) {
    runtime::RigLogRow r;
    r.t_s = static_cast<double>(rows.size()) * kPeriod;
    r.r.phase = phase;
    r.r.vx_cmd_mps = vx;
    r.r.vz_cmd_mps = vz;
    rows.push_back(r);
    vx_cmd.push_back(vx);
    vz_cmd.push_back(vz);
  };
  for (int i = 0; i < 400; ++i) add(1, 0, 0);
  for (int k = 0; k < swings; ++k) {
    const int n = k == 0 ? first_swing : swing;
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) / n;
      add(0, 0.8 * std::sin(M_PI * s), 0.3 * std::sin(2 * M_PI * s));
    }
    for (int i = 0; i < 400; ++i) add(1, 0, 0);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::size_t j = i >= static_cast<std::size_t>(delay) ? i - static_cast<std::size_t>(delay) : 0;
    rows[i].r.vx_mps = vx_cmd[j];
    rows[i].r.vz_mps = vz_cmd[j];
  }
  return rows;
}

TEST(PaperValidation, TrackingDelayIsTheLagOfAKnownDelay) {
  for (int delay : {0, 6, 12, 20, 45}) {
    const auto rows = Log(300, 800, 4, delay);
    EXPECT_NEAR(TrackingDelayMs(rows, 0, kPeriod, 0.05), delay, 0.3) << delay;  // the peak refined by a parabola
  }
  // The left foot never swings: no figure.
  EXPECT_LT(TrackingDelayMs(Log(300, 800, 4, 12), 1, kPeriod, 0.05), 0);
}

TEST(PaperValidation, SwingDurationSkipsTheStandingStart) {
  EXPECT_NEAR(MedianSwingS(Log(300, 870, 4, 0), 0, kPeriod), 0.870, 1e-9);
  EXPECT_LT(MedianSwingS(Log(300, 870, 1, 0), 0, kPeriod), 0);  // only the first swing: not steady
}

TEST(PaperValidation, TolerancesBracketThePapersFigures) {
  ASSERT_EQ(kNumPaperFigures, 6u);
  for (std::size_t i = 0; i < kNumPaperFigures; ++i) {
    const PaperFigure& f = kPaperFigures[i];
    EXPECT_LE(f.lo, f.paper_value) << f.key;
    EXPECT_GE(f.hi, f.paper_value) << f.key;
  }
  PaperComparable c;
  c.swing_force_p95_N = {41, 42};
  c.swing_force_peak_N = {58, 61};
  c.swing_tracking_error_p95_mps = 0.09;
  c.tracking_delay_ms = 11;
  c.swing_s = 0.9;
  const double expect[] = {41, 42, 61, 0.09, 11, 0.9};
  for (std::size_t i = 0; i < kNumPaperFigures; ++i) EXPECT_DOUBLE_EQ(FigureValue(c, i), expect[i]) << i;
  EXPECT_TRUE(std::isnan(FigureValue(NotMeasured(), 0)));
}

}  // namespace
}  // namespace forcebot::replay
