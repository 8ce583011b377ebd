// A trial reshaped to another walking speed for sizing, checked against physics rather than against itself:
// the stance foot slides at the new belt speed, the cycle is the walk ratio's, the body weight is still carried
// over whole cycles, each step's horizontal impulse scales with the speed, and every channel keeps one time base.
#include "design/size_run/speed_scaling.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/common/input_error.hpp"
#include "design/sim/gait_scaling.hpp"

namespace forcebot::sizing {
namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

mocap::Trial Subject01() {
  mocap::TrialOptions o;
  o.markers_path = kRoot + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
  o.grf_path = kRoot + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
  return mocap::LoadTrial(o);
}

std::vector<double> HeelStrikes(const mocap::Trial& t, char foot) {
  std::vector<double> out;
  for (const mocap::GaitEvent& e : t.events)
    if (e.foot == foot && e.kind == mocap::GaitEvent::Kind::kHeelStrike) out.push_back(e.t_s);
  return out;
}

// Over the right foot's whole gait cycles: the mean total vertical GRF (N), the median backward speed of the
// stance foot (m/s, treadmill frame), and the mean per-cycle horizontal impulse of its braking part (N s, < 0).
struct CycleFigures {
  double mean_grf_z_N = 0, stance_speed_mps = 0, braking_impulse_Ns = 0, cycle_s = 0;
};
CycleFigures Figures(const mocap::Trial& t) {
  const std::vector<double> hs = HeelStrikes(t, 'R');
  EXPECT_GE(hs.size(), 2u);
  CycleFigures f;
  if (hs.size() < 2) return f;
  const double dt = t.right.t_s[1] - t.right.t_s[0];
  double sum_z = 0, braking = 0;
  std::size_t n = 0;
  std::vector<double> stance_v;
  for (std::size_t k = 0; k < t.right.size(); ++k) {
    if (t.right.t_s[k] < hs.front() || t.right.t_s[k] >= hs.back()) continue;
    sum_z += t.right.grf_z_N[k] + t.left.grf_z_N[k];
    ++n;
    if (t.right.stance[k]) {
      stance_v.push_back(-t.right.vx_mps[k]);
      braking += std::min(0.0, t.right.grf_x_N[k]) * dt;
    }
  }
  std::sort(stance_v.begin(), stance_v.end());
  const double cycles = static_cast<double>(hs.size() - 1);
  f.mean_grf_z_N = sum_z / static_cast<double>(n);
  f.stance_speed_mps = stance_v[stance_v.size() / 2];
  f.braking_impulse_Ns = braking / cycles;
  f.cycle_s = (hs.back() - hs.front()) / cycles;
  return f;
}

TEST(SpeedScaling, SlowerWalkerIsPhysicallyConsistent) {
  const mocap::Trial trial = Subject01();
  const CycleFigures before = Figures(trial);
  SpeedScaling s;
  const mocap::Trial slow = ScaleTrialToSpeed(trial, 0.6, s);
  ASSERT_TRUE(s.applied);
  EXPECT_DOUBLE_EQ(slow.walking_speed_mps, 0.6);
  EXPECT_NEAR(s.plan.source.speed_mps, trial.walking_speed_mps, 1e-12);
  const CycleFigures after = Figures(slow);
  // The stance foot rides the belt: its median backward speed is the new walking speed (the trial's own stance
  // foot gives its speed to the same 5 %).
  EXPECT_NEAR(before.stance_speed_mps, trial.walking_speed_mps, 0.05 * trial.walking_speed_mps);
  EXPECT_NEAR(after.stance_speed_mps, 0.6, 0.05 * 0.6);
  // The cycle is the walk ratio's at 0.6 m/s (to a sample), longer than the trial's.
  EXPECT_NEAR(after.cycle_s, s.plan.target.cycle_s, 0.02);
  EXPECT_GT(after.cycle_s, before.cycle_s);
  // Stride: speed x cycle.
  EXPECT_NEAR(s.plan.target.stride_m, 0.6 * s.plan.target.cycle_s, 1e-9);
  // The body weight is carried over whole cycles at any speed (within 2 %).
  EXPECT_NEAR(after.mean_grf_z_N, before.mean_grf_z_N, 0.02 * before.mean_grf_z_N);
  // Each step's braking impulse scales with the speed (Hof 1996: a b = v'/v), within 5 %.
  EXPECT_NEAR(after.braking_impulse_Ns / before.braking_impulse_Ns, 0.6 / trial.walking_speed_mps, 0.05);
  // One time base for every channel, markers included.
  for (const mocap::FootTrack* f : {&slow.right, &slow.left}) {
    EXPECT_EQ(f->x_m.size(), f->t_s.size());
    EXPECT_EQ(f->grf_z_N.size(), f->t_s.size());
    EXPECT_EQ(f->heel.x_m.size(), f->t_s.size());
    EXPECT_EQ(f->toe.az_mps2.size(), f->t_s.size());
  }
  EXPECT_LE(slow.events.back().t_s, slow.right.t_s.back());
}

TEST(SpeedScaling, OutsideTheLawIsAnErrorNamingTheTrialAndSpeed) {
  const mocap::Trial trial = Subject01();
  SpeedScaling s;
  try {
    ScaleTrialToSpeed(trial, 3.0, s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("subject01_walk1.trc: walking speed 3.000 m/s"));
  }
  EXPECT_FALSE(s.applied);
}

}  // namespace
}  // namespace forcebot::sizing
