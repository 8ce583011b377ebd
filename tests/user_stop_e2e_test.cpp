// End-to-end: a user who stops walking. The virtual user walks whole gait cycles of each shipped trial and then
// stands (design/sim/user_motion.hpp: the stance feet stop sliding, a swing foot is set down, the weight shared);
// the run goes on for seconds after. In both speed modes the controller must see the stop (speed_estimator.hpp,
// the user-stop law) and bring the belt to rest within the profile's stop deceleration, short of the rear limit,
// and hold it there with no safe stop. Everything is measured from the log against the simulation's own end of the
// walk, not from the controller's opinion of itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "design/replay/replay_job.hpp"

using forcebot::replay::ReplayOptions;
using forcebot::replay::ReplayResult;
using forcebot::replay::RunReplay;

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

struct Case {
  std::string name, trc, grf;
  double time_scale;  // the trial's speed / K = about 0.4 m/s
  int cycles;         // whole gait cycles walked before the stop (1: the trial as it is, it has none)
  std::string mode;   // fixed | dynamic
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name << "_" << c.mode; }

const char* kS01Trc = "data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
const char* kS01Grf = "data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
const char* kRajTrc = "data/mocap/opensim_rajagopal2016_walk/motion_capture_walk.trc";
const char* kRajGrf = "data/mocap/opensim_rajagopal2016_walk/grf_walk.mot";
const char* kS4Trc = "data/mocap/addbiomech_subject4/walking1.trc";
const char* kS4Grf = "data/mocap/addbiomech_subject4/walking1_grf.mot";

const Case kCases[] = {
    {"subject01", kS01Trc, kS01Grf, 2.8, 2, "fixed"},  {"subject01", kS01Trc, kS01Grf, 2.8, 2, "dynamic"},
    {"rajagopal", kRajTrc, kRajGrf, 3.0, 2, "fixed"},  {"rajagopal", kRajTrc, kRajGrf, 3.0, 2, "dynamic"},
    {"subject4", kS4Trc, kS4Grf, 3.0, 1, "fixed"},     {"subject4", kS4Trc, kS4Grf, 3.0, 1, "dynamic"},
};

constexpr double kRunS = 10.0;

class UserStops : public ::testing::TestWithParam<Case> {};

TEST_P(UserStops, TheBeltComesToRestWithinTheStopDecelerationAndHolds) {
  const Case& c = GetParam();
  ReplayOptions o;
  o.trial.markers_path = kRoot + "/" + c.trc;
  o.trial.grf_path = kRoot + "/" + c.grf;
  o.profile_path = kRoot + "/data/rig/forcebot.yaml";
  o.time_scale = c.time_scale;
  o.cycles = c.cycles;
  o.duration_s = kRunS;
  o.speed_mode = c.mode;
  const ReplayResult r = RunReplay(o);
  EXPECT_EQ(r.metrics.safe_stops, 0u) << forcebot::control::FaultName(r.metrics.first_fault);
  EXPECT_EQ(r.metrics.limit_violations, 0u);
  ASSERT_FALSE(r.rows.empty());

  // The walk ends at the placed trial's end (sim time = loop time: the run starts at 0).
  const double t_end_s = r.user_model.duration_s;
  ASSERT_GT(t_end_s, 1.0);
  ASSERT_LT(t_end_s, kRunS - 4.0) << "the run must go on well past the walk";
  const double a_limit = r.profile.safety.stop_decel_mps2;
  const double x_soft_min = r.profile.x.limits.min_m + r.profile.x.limits.soft_margin_m;
  const double dt = r.profile.control.period_s;

  double v_at_end = 0.0, decel_max = 0.0, rest_t = -1.0, x_min = 1e9;
  for (std::size_t i = 1; i < r.rows.size(); ++i) {
    const auto& row = r.rows[i];
    x_min = std::min({x_min, row.r.x_m, row.l.x_m});
    if (row.t_s < t_end_s) {
      v_at_end = row.walk_speed_mps;
      continue;
    }
    decel_max = std::max(decel_max, (r.rows[i - 1].walk_speed_mps - row.walk_speed_mps) / dt);
    if (row.walk_speed_mps == 0.0) {
      if (rest_t < 0) rest_t = row.t_s;
    } else {
      rest_t = -1.0;  // at rest means at rest to the end
    }
  }
  ASSERT_GT(v_at_end, 0.2) << "walking at the end of the walk";
  ASSERT_GE(rest_t, 0.0) << "the belt never came to rest and stayed there";
  const double to_rest_s = rest_t - t_end_s;
  std::printf("[ %s %s ] walk ends %.2f s at %.3f m/s; belt at rest %.3f s later, deceleration max %.2f m/s^2 "
              "(limit %.1f); rearmost foot %.3f m (soft limit %.3f)\n",
              c.name.c_str(), c.mode.c_str(), t_end_s, v_at_end, to_rest_s, decel_max, a_limit, x_min, x_soft_min);
  EXPECT_LE(decel_max, a_limit * (1 + 1e-9));
  // The bound from the laws: the last foot set down (user_motion.hpp, 0.3 s), its heel strike confirmed (the gait
  // debounce and load rise, < 0.1 s), the longest double stance that means "stopped" (T_max, 1.0 s), the ramp v / a.
  EXPECT_LE(to_rest_s, 0.3 + 0.1 + 1.0 + v_at_end / a_limit);
  // Not carried to the rear: the rearmost foot keeps clear of the soft limit by more than the servo's lag.
  EXPECT_GT(x_min, x_soft_min + 0.02);
  // Held: both feet standing on still platforms at the end, no belt.
  const auto& last = r.rows.back();
  EXPECT_EQ(last.r.phase, 1);
  EXPECT_EQ(last.l.phase, 1);
  EXPECT_EQ(last.walk_speed_mps, 0.0);
  EXPECT_LT(std::fabs(last.r.vx_mps), 1e-3);
  EXPECT_LT(std::fabs(last.l.vx_mps), 1e-3);
  EXPECT_EQ(last.stop, 0) << "held by the walking law, not by a safe stop";
}

INSTANTIATE_TEST_SUITE_P(ShippedTrials, UserStops, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name + "_" + i.param.mode; });

}  // namespace
