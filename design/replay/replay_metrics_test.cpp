// Tests of the replay's figures (replay_metrics.hpp) on synthetic traces whose answers are known by construction:
// heel strikes missed and extra against the truth, and the user-stop figures (time to rest, belt deceleration).
#include "design/replay/replay_metrics.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace forcebot::replay {
namespace {

constexpr double kT = 0.001;

struct Trace {
  std::vector<runtime::RigLogRow> rows;
  std::vector<std::uint8_t> stance[2];
  std::vector<double> ground[2];
  std::vector<int> mode;
  ReplayTrace View() const {
    ReplayTrace t;
    t.rows = &rows;
    t.true_stance = stance;
    t.ground_z_m = ground;
    t.mode = &mode;
    t.period_s = kT;
    t.x_limits.min_m = -0.5;
    t.x_limits.max_m = 0.5;
    t.z_limits.min_m = 0.0;
    t.z_limits.max_m = 0.5;
    return t;
  }
};

// n cycles; the right foot truly strikes at 1 s and 3 s (swing 0.5 s before each), the controller 40 ms later;
// the left foot stands throughout in truth and in the controller, except for `blip`: a controller swing at 2 s.
Trace Strikes(std::size_t n, bool blip, bool miss_second) {
  Trace tr;
  tr.rows.resize(n);
  for (int f = 0; f < 2; ++f) {
    tr.stance[f].assign(n, 1);
    tr.ground[f].assign(n, 0.1);
  }
  tr.mode.assign(n, 2);  // active
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kT;
    auto& row = tr.rows[i];
    row.t_s = t;
    const bool true_swing = (t >= 0.5 && t < 1.0) || (t >= 2.5 && t < 3.0);
    tr.stance[0][i] = true_swing ? 0 : 1;
    const bool ctl_swing = (t >= 0.54 && t < 1.04) || (t >= 2.54 && (miss_second || t < 3.04));
    row.r.phase = ctl_swing ? 0 : 1;
    row.l.phase = blip && t >= 2.0 && t < 2.1 ? 0 : 1;
    row.r.z_m = row.l.z_m = 0.1;
    row.walk_speed_mps = 0.4;
  }
  return tr;
}

TEST(ReplayMetrics, HeelStrikesLatencyMissedAndExtra) {
  const Trace ok = Strikes(4000, false, false);
  ReplayMetrics m = MeasureReplay(ok.View(), {0.4, 1.6, 0.0}, 0.05);
  EXPECT_EQ(m.heel_strikes_true, 2u);
  EXPECT_EQ(m.heel_strikes_missed, 0u);
  EXPECT_EQ(m.heel_strikes_extra, 0u);
  EXPECT_NEAR(m.heel_strike_latency_ms_median, 40.0, 1.0);
  // A controller heel strike on the left with no true one (a 0.1 s blip): extra; a right strike never seen: missed.
  const Trace bad = Strikes(4000, true, true);
  m = MeasureReplay(bad.View(), {0.4, 1.6, 0.0}, 0.05);
  EXPECT_EQ(m.heel_strikes_missed, 1u);
  EXPECT_EQ(m.heel_strikes_extra, 1u);
  EXPECT_FALSE(m.user_stop.stopped);  // walk_end_s defaults to never
}

TEST(ReplayMetrics, UserStopTimeToRestAndDeceleration) {
  Trace tr = Strikes(4000, false, false);
  // The walk ends at 3.5 s; the belt holds 0.4 m/s for 0.2 s, ramps down at 2 m/s^2 (0.2 s) and rests.
  for (auto& row : tr.rows) {
    const double t = row.t_s;
    row.walk_speed_mps = t < 3.7 ? 0.4 : (t < 3.9 ? 0.4 - 2.0 * (t - 3.7) : 0.0);
    row.l.x_m = t < 3.5 ? 0.0 : -0.1;
  }
  const ReplayMetrics m = MeasureReplay(tr.View(), {0.4, 1.4, 0.0, 3.5}, 0.05);
  ASSERT_TRUE(m.user_stop.stopped);
  EXPECT_NEAR(m.user_stop.to_rest_s, 0.4, 2 * kT);
  EXPECT_NEAR(m.user_stop.decel_max_mps2, 2.0, 1e-6);
  EXPECT_DOUBLE_EQ(m.user_stop.rearmost_x_m, -0.1);
  // The walking speed is averaged over the walk only (second half of [0, 3.5) s), not over the standing.
  EXPECT_NEAR(m.walk_speed_est_mps, 0.4, 1e-12);
  EXPECT_LT(m.walk_speed_steady_to_s, 3.5);
}

}  // namespace
}  // namespace forcebot::replay
