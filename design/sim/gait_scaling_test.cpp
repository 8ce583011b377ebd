// The gait-scaled slow walker against its laws, on a synthetic treadmill gait (known cycle, stance and speed) and
// on the shipped treadmill trial subject01 (72.6 kg, 1.13 m/s) through the real ingest: stride and cadence from
// the walk ratio at 0.4 and 1.2 m/s, the stance foot sliding at the commanded speed, the swing's share of the
// cycle kept, every step's braking and propulsive impulse in proportion to the speed, the vertical load around
// the body weight with its dynamic part scaled by the Froude ratio, and the bad input refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

#include "control/common/input_error.hpp"
#include "design/mocap/trial.hpp"
#include "design/sim/gait_scaling.hpp"
#include "design/sim/test_fixtures.hpp"

namespace forcebot::sim {
namespace {

const UserMotion& Subject01() {
  static const UserMotion m = [] {
    mocap::TrialOptions o;
    const std::string dir = std::string(FORCEBOT_SOURCE_DIR) + "/data/mocap/opensim_gait2392_subject01/";
    o.markers_path = dir + "subject01_walk1.trc";
    o.grf_path = dir + "subject01_walk1_grf.mot";
    return UserMotionFromTrial(mocap::LoadTrial(o));
  }();
  return m;
}

// Per whole stance of a foot (heel strike to toe-off inside the motion): the braking (negative) and propulsive
// (positive) x impulse of the GRF, trapezoid on the motion's samples.
struct StepImpulse {
  double braking_Ns = 0, propulsive_Ns = 0;
};
std::vector<StepImpulse> Impulses(const FootMotion& f) {
  std::vector<StepImpulse> out;
  const double dt = f.t_s[1] - f.t_s[0];
  std::size_t i = 1;
  while (i < f.size()) {
    if (!(f.stance[i] && !f.stance[i - 1])) {
      ++i;
      continue;
    }
    StepImpulse s;
    std::size_t j = i;
    for (; j < f.size() && f.stance[j]; ++j) (f.grf_x_N[j] < 0 ? s.braking_Ns : s.propulsive_Ns) += f.grf_x_N[j] * dt;
    if (j < f.size()) out.push_back(s);
    i = j;
  }
  return out;
}

// Heel-strike intervals and whole swings of a foot (s), from the stance flags.
std::vector<double> Cycles(const FootMotion& f) {
  std::vector<double> hs, out;
  for (std::size_t i = 1; i < f.size(); ++i)
    if (f.stance[i] && !f.stance[i - 1]) hs.push_back(f.t_s[i]);
  for (std::size_t k = 1; k < hs.size(); ++k) out.push_back(hs[k] - hs[k - 1]);
  return out;
}
std::vector<double> Swings(const FootMotion& f) {
  std::vector<double> out;
  double off = -1;
  for (std::size_t i = 1; i < f.size(); ++i) {
    if (!f.stance[i] && f.stance[i - 1]) off = f.t_s[i];
    if (f.stance[i] && !f.stance[i - 1] && off >= 0) out.push_back(f.t_s[i] - off);
  }
  return out;
}
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(GaitScaling, WalkRatioLawAtSlowAndBriskSpeeds) {
  // A walk ratio of 0.0064 m/(steps/min) (a typical young adult's, Sekiya & Nagasaki 1998): at 1.2 m/s the step
  // is sqrt(60 x 0.0064 x 1.2) = 0.679 m at 106.1 steps/min; at 0.4 m/s 0.392 m at 61.2 steps/min (hand computed).
  const double w = 0.0064;
  const GaitAtSpeed slow = GaitFromWalkRatio(w, 0.4), brisk = GaitFromWalkRatio(w, 1.2);
  EXPECT_NEAR(brisk.step_m, 0.6788, 1e-4);
  EXPECT_NEAR(brisk.cadence_steps_per_min, 106.07, 0.01);
  EXPECT_NEAR(slow.step_m, 0.3919, 1e-4);
  EXPECT_NEAR(slow.cadence_steps_per_min, 61.24, 0.01);
  for (const GaitAtSpeed& g : {slow, brisk}) {
    EXPECT_NEAR(g.step_m * g.cadence_steps_per_min / 60.0, g.speed_mps, 1e-12);  // v = step x cadence
    EXPECT_NEAR(g.stride_m / g.cycle_s, g.speed_mps, 1e-12);                     // v = stride / cycle
    EXPECT_NEAR(WalkRatio(g.stride_m, g.cycle_s), w, 1e-15);                     // the ratio is kept
  }
  EXPECT_NEAR(brisk.stride_m / slow.stride_m, std::sqrt(3.0), 1e-12);  // stride ~ sqrt(speed)
}

TEST(GaitScaling, SyntheticGaitSlowsWithTheLaw) {
  testing::SyntheticGait sg;  // 1.1 s cycle at 1.13 m/s, stance 60 %
  sg.duration_s = 6.0;
  const UserMotion m = testing::MakeSyntheticGait(sg);
  const GaitScaling g = PlanGaitScaling(m, 0.4);
  EXPECT_NEAR(g.source.cycle_s, 1.1, 0.002);
  EXPECT_NEAR(g.source.stride_m, 1.13 * 1.1, 0.003);
  EXPECT_NEAR(g.target.cycle_s, 1.1 * std::sqrt(1.13 / 0.4), 0.004);  // T ~ 1 / sqrt(v) at a constant walk ratio
  EXPECT_NEAR(g.swing_source_s, 0.4 * 1.1, 0.002);
  const UserMotion s = ScaleGait(m, g);
  EXPECT_DOUBLE_EQ(s.walking_speed_mps, 0.4);
  ASSERT_NO_THROW(ValidateUserMotion(s));
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(Median(Cycles(s.foot[f])), g.target.cycle_s, 0.002) << f;
    EXPECT_NEAR(Median(Swings(s.foot[f])), 0.4 * g.target.cycle_s, 0.002) << f;  // the swing keeps its share
    // The stance foot slides back at the commanded speed (mid-stance samples, away from the phase edges).
    std::vector<double> vx;
    for (std::size_t i = 50; i + 50 < s.foot[f].size(); ++i)
      if (s.foot[f].stance[i - 50] && s.foot[f].stance[i + 50]) vx.push_back(s.foot[f].vx_mps[i]);
    ASSERT_FALSE(vx.empty());
    EXPECT_NEAR(Median(vx), -0.4, 0.005) << f;
    // The swing's forward excursion shrinks to the new stride: per cycle x moves L' forward and L' back.
    const auto [lo, hi] = std::minmax_element(s.foot[f].x_m.begin(), s.foot[f].x_m.end());
    const auto [lo0, hi0] = std::minmax_element(m.foot[f].x_m.begin(), m.foot[f].x_m.end());
    EXPECT_NEAR((*hi - *lo) / (*hi0 - *lo0), g.length_scale, 0.01) << f;
  }
}

TEST(GaitScaling, Subject01ImpulsePerStepScalesWithSpeed) {
  const UserMotion& m = Subject01();
  for (double v : {0.4, 1.2}) {
    const GaitScaling g = PlanGaitScaling(m, v);
    const UserMotion s = ScaleGait(m, g);
    std::cout << "[ figures  ] subject01 " << GaitScalingSummary(g) << "\n";
    const double ratio = v / m.walking_speed_mps;
    for (int f = 0; f < 2; ++f) {
      const std::vector<StepImpulse> a = Impulses(m.foot[f]), b = Impulses(s.foot[f]);
      ASSERT_FALSE(a.empty());
      ASSERT_EQ(a.size(), b.size()) << "foot " << f << " at " << v << " m/s";
      for (std::size_t k = 0; k < a.size(); ++k) {
        // The trial's braking and propulsive impulses are several N s; scaled they follow v' / v within 3 %
        // (resampling puts the stance edges within a sample).
        EXPECT_NEAR(b[k].braking_Ns / a[k].braking_Ns, ratio, 0.03 * ratio) << "foot " << f << " step " << k;
        EXPECT_NEAR(b[k].propulsive_Ns / a[k].propulsive_Ns, ratio, 0.03 * ratio) << "foot " << f << " step " << k;
        if (v < 1) std::cout << "[ figures  ]   foot " << f << " step " << k << " braking " << a[k].braking_Ns
                             << " -> " << b[k].braking_Ns << " N s, propulsive " << a[k].propulsive_Ns << " -> "
                             << b[k].propulsive_Ns << " N s\n";
      }
    }
  }
}

TEST(GaitScaling, Subject01VerticalLoadAroundBodyWeightAndSwingDuration) {
  const UserMotion& m = Subject01();
  const GaitScaling g = PlanGaitScaling(m, 0.4);
  const UserMotion s = ScaleGait(m, g);
  const double W = m.subject_mass_kg * 9.81, k = (0.4 / m.walking_speed_mps) * (0.4 / m.walking_speed_mps);
  // subject01 is on plates throughout: the total vertical force's deviation from the body weight is the trial's
  // scaled by k, sample by sample (through the time map), so its RMS is k times the trial's.
  const auto rms_dev = [W](const UserMotion& u) {
    double sum = 0;
    for (std::size_t i = 0; i < u.foot[0].size(); ++i) {
      const double d = u.foot[0].grf_z_N[i] + u.foot[1].grf_z_N[i] - W;
      sum += d * d;
    }
    return std::sqrt(sum / static_cast<double>(u.foot[0].size()));
  };
  const double trial_rms = rms_dev(m), scaled_rms = rms_dev(s);
  std::cout << "[ figures  ] subject01 total vertical GRF - body weight: RMS " << trial_rms << " N -> " << scaled_rms
            << " N at 0.4 m/s (k = " << k << ")\n";
  EXPECT_NEAR(scaled_rms, k * trial_rms, 0.03 * k * trial_rms);
  // Swing: each of the trial's whole swings over the time rate, measured on the reshaped flags (within two
  // samples: the phase edges land on the nearest sample).
  std::vector<double> sw, sw0;
  for (int f = 0; f < 2; ++f) {
    const auto v = Swings(s.foot[f]), v0 = Swings(m.foot[f]);
    sw.insert(sw.end(), v.begin(), v.end());
    sw0.insert(sw0.end(), v0.begin(), v0.end());
  }
  ASSERT_EQ(sw.size(), sw0.size());
  const double dt = s.foot[0].t_s[1] - s.foot[0].t_s[0];
  for (std::size_t i = 0; i < sw.size(); ++i) EXPECT_NEAR(sw[i], sw0[i] / g.time_rate, 2 * dt) << "swing " << i;
  EXPECT_NEAR(g.swing_target_s, g.swing_source_s * g.target.cycle_s / g.source.cycle_s, 1e-12);
  std::cout << "[ figures  ] subject01 swing " << g.swing_source_s << " s at " << m.walking_speed_mps << " m/s -> "
            << Median(sw) << " s at 0.4 m/s\n";
}

TEST(GaitScaling, RefusesSpeedsOutsideTheLaw) {
  const UserMotion& m = Subject01();
  EXPECT_THROW(PlanGaitScaling(m, 0.0), InputError);
  EXPECT_THROW(PlanGaitScaling(m, 0.05), InputError);
  EXPECT_THROW(PlanGaitScaling(m, 1.6 * m.walking_speed_mps), InputError);
  EXPECT_THROW(PlanGaitScaling(m, std::nan("")), InputError);
  UserMotion standing = m;
  for (auto& f : standing.foot) std::fill(f.stance.begin(), f.stance.end(), std::uint8_t{1});
  EXPECT_THROW(PlanGaitScaling(standing, 0.4), InputError);
}

}  // namespace
}  // namespace forcebot::sim
