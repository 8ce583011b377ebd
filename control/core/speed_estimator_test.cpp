// Tests of the walking speed estimator, vertical compensation and travel (speed_estimator.hpp): the sign on real
// push-off GRF, clamping, deadband, leak, bias re-zero while standing, the heel-strike position term, the slope
// from fore / rear feet, and the travel integrals with their reported signs.
#include "control/core/speed_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/core/test_grf.hpp"

namespace forcebot::control {
namespace {

constexpr double kT = 1e-3;

SpeedEstimatorParams Dynamic() {
  SpeedEstimatorParams p;
  p.mode = SpeedMode::kDynamic;
  p.user_mass_kg = 70.0;
  p.force_deadband_N = 0.0;
  p.standstill_time_s = 1e9;  // off unless a test wants it
  return p;
}

SpeedEstimatorInput Stance(double fx_r, double fx_l, bool r = true, bool l = true) {
  SpeedEstimatorInput in;
  in.force_x_N = {fx_r, fx_l};
  in.stance = {r, l};
  return in;
}

TEST(SpeedEstimator, FixedModeGivesTheSetSpeedClamped) {
  SpeedEstimatorParams p;
  p.fixed_speed_mps = 0.4;
  SpeedEstimatorState s;
  SpeedEstimatorOutput o = Step(p, s, Stance(-100.0, 0.0), kT);
  EXPECT_DOUBLE_EQ(o.walk_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(o.platform_vx_mps, -0.4);
  p.fixed_speed_mps = 0.9;
  EXPECT_DOUBLE_EQ(Step(p, s, Stance(0.0, 0.0), kT).walk_speed_mps, 0.5);
  SpeedEstimatorInput off = Stance(0.0, 0.0);
  off.enabled = false;
  EXPECT_DOUBLE_EQ(Step(p, s, off, kT).walk_speed_mps, 0.0);
}

TEST(SpeedEstimator, PushingThePlatformBackAcceleratesTheUserForward) {
  // 35 N backward on the platform from the stance foot for 0.5 s: GRF +35 N on a 70 kg user, a = 0.5 m/s^2.
  SpeedEstimatorParams p = Dynamic();
  SpeedEstimatorState s;
  SpeedEstimatorOutput o;
  for (int k = 0; k < 500; ++k) o = Step(p, s, Stance(-35.0, 0.0, true, false), kT);
  EXPECT_NEAR(o.accel_mps2, 0.5, 1e-12);
  EXPECT_NEAR(o.walk_speed_mps, 0.25, 1e-9);
  EXPECT_NEAR(o.platform_vx_mps, -0.25, 1e-9);
  // The same force from a swing foot is not a ground reaction: ignored.
  SpeedEstimatorState s2;
  for (int k = 0; k < 500; ++k) o = Step(p, s2, Stance(-35.0, 0.0, false, false), kT);
  EXPECT_EQ(o.walk_speed_mps, 0.0);
  // Braking (pushing the platform forward) slows it back down, never below 0.
  for (int k = 0; k < 2000; ++k) o = Step(p, s, Stance(35.0, 0.0), kT);
  EXPECT_EQ(o.walk_speed_mps, 0.0);
}

TEST(SpeedEstimator, RealPushOffAcceleratesAndRealBrakingDecelerates) {
  // subject01, right stance 0.618-1.410 s: GRF_x on the foot is negative early (braking) and positive late
  // (propulsion). On the platform the force is -GRF; the estimator must slow down early and speed up late.
  const std::vector<test::GrfSample> g = test::ReadSubject01Grf();
  SpeedEstimatorParams p = Dynamic();
  p.user_mass_kg = 72.6;
  p.max_speed_mps = 10.0;  // no clamp in the way
  auto run = [&](double t0, double t1, double v0) {
    SpeedEstimatorState s;
    s.v_est_mps = v0;
    double impulse = 0.0;
    for (double t = t0; t < t1; t += kT) {
      const test::GrfSample x = test::GrfAt(g, t);
      Step(p, s, Stance(-x.fx_N[Foot::kRight], 0.0, true, false), kT);
      impulse += x.fx_N[Foot::kRight] * kT;
    }
    return std::make_pair(s.v_est_mps - v0, impulse / p.user_mass_kg);
  };
  const auto braking = run(0.62, 0.90, 1.0);
  const auto pushoff = run(1.10, 1.41, 1.0);
  EXPECT_LT(braking.first, -0.15);
  EXPECT_GT(pushoff.first, 0.25);
  EXPECT_NEAR(braking.first, braking.second, 1e-9);  // = the GRF impulse / m
  EXPECT_NEAR(pushoff.first, pushoff.second, 1e-9);
}

TEST(SpeedEstimator, SpeedIsClampedToTheMaximum) {
  SpeedEstimatorParams p = Dynamic();
  SpeedEstimatorState s;
  SpeedEstimatorOutput o;
  for (int k = 0; k < 5000; ++k) {
    o = Step(p, s, Stance(-200.0, -200.0), kT);
    ASSERT_LE(o.walk_speed_mps, 0.5);
  }
  EXPECT_DOUBLE_EQ(o.walk_speed_mps, 0.5);
}

TEST(SpeedEstimator, DeadbandStopsABiasedStandingUserFromCreeping) {
  // A 4 N sensor bias under a stance foot: without the deadband a standing user creeps to 0.11 m/s in 2 s.
  SpeedEstimatorParams p = Dynamic();
  SpeedEstimatorState s;
  for (int k = 0; k < 2000; ++k) Step(p, s, Stance(-4.0, -4.0, true, false), kT);
  EXPECT_GT(s.v_est_mps, 0.1);
  p.force_deadband_N = 5.0;
  SpeedEstimatorState t;
  for (int k = 0; k < 20000; ++k) Step(p, t, Stance(-4.0, 0.0, true, false), kT);
  EXPECT_EQ(t.v_est_mps, 0.0);
  // Past the deadband only the excess counts (soft deadband: continuous): 15 N -> 10 N.
  const SpeedEstimatorOutput o = Step(p, t, Stance(-15.0, 0.0, true, false), kT);
  EXPECT_NEAR(o.accel_mps2, 10.0 / 70.0, 1e-12);
}

TEST(SpeedEstimator, LeakDecaysTheEstimateWhenNoFootPushes) {
  SpeedEstimatorParams p = Dynamic();
  p.force_deadband_N = 5.0;
  p.leak_per_s = 0.5;
  SpeedEstimatorState s;
  s.v_est_mps = 0.4;
  for (int k = 0; k < 2000; ++k) Step(p, s, Stance(2.0, -2.0), kT);  // inside the deadband
  EXPECT_NEAR(s.v_est_mps, 0.4 * std::exp(-0.5 * 2.0), 1e-9);
  // While pushing, no leak.
  SpeedEstimatorState t;
  t.v_est_mps = 0.2;
  for (int k = 0; k < 1000; ++k) Step(p, t, Stance(-12.0, 0.0), kT);
  EXPECT_NEAR(t.v_est_mps, 0.2 + 7.0 / 70.0 * 1.0, 1e-9);
}

TEST(SpeedEstimator, StandingStillReZeroesTheForceBias) {
  // A 12 N bias (beyond the 5 N deadband) on the right sensor, user standing in double stance.
  SpeedEstimatorParams p = Dynamic();
  p.force_deadband_N = 5.0;
  p.standstill_time_s = 1.0;
  SpeedEstimatorState s;
  double peak = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const SpeedEstimatorOutput o = Step(p, s, Stance(-12.0, 0.0), kT);
    peak = std::max(peak, o.walk_speed_mps);
  }
  // Without re-zeroing it would be at 0.5 m/s (clamp) after 10 s. Here: the bias is learnt, the speed stays low.
  EXPECT_NEAR(s.bias_x_N[Foot::kRight], -12.0, 0.05);
  EXPECT_NEAR(s.bias_x_N[Foot::kLeft], 0.0, 1e-9);
  EXPECT_LT(s.v_est_mps, 0.005);
  EXPECT_LT(peak, 0.15);  // it crept for the first second (0.1 m/s^2), then was pulled back
  EXPECT_TRUE(s.standing);
  // A real push (40 N beyond the bias) is not absorbed into the bias and accelerates the user.
  SpeedEstimatorState t = s;
  t.standing = false;
  for (int k = 0; k < 300; ++k) Step(p, t, Stance(-52.0, 0.0, true, false), kT);  // single stance: walking
  EXPECT_NEAR(t.bias_x_N[Foot::kRight], -12.0, 0.05);
  EXPECT_GT(t.v_est_mps, 0.1);
}

TEST(SpeedEstimator, HeelStrikePositionTermCorrectsDrift) {
  SpeedEstimatorParams p = Dynamic();
  p.heel_strike_position_gain_per_s = 0.5;
  p.x_reference_m = 0.0;
  SpeedEstimatorState s;
  s.v_est_mps = 0.3;
  SpeedEstimatorInput in = Stance(0.0, 0.0);
  in.heel_strike = true;
  in.feet_mid_x_m = 0.1;  // the user drifted 10 cm forward: speed up by 0.05 m/s
  EXPECT_NEAR(Step(p, s, in, kT).walk_speed_mps, 0.35, 1e-12);
  in.feet_mid_x_m = -0.2;
  EXPECT_NEAR(Step(p, s, in, kT).walk_speed_mps, 0.25, 1e-12);
  in.heel_strike = false;  // only at heel strikes
  EXPECT_NEAR(Step(p, s, in, kT).walk_speed_mps, 0.25, 1e-12);
}

TEST(VerticalCompensation, SlopeFromForeAndRearFeetAtHeelStrike) {
  SlopeParams p;
  p.mode = VerticalCompensation::kEstimated;
  SlopeState s;
  // Fore foot 0.6 m ahead and 0.12 m higher: m = 0.2.
  SlopeOutput o = Step(p, s, SlopeInput{true, 0.3, 0.16, -0.3, 0.04});
  EXPECT_TRUE(o.updated);
  EXPECT_NEAR(o.slope, 0.2, 1e-12);
  // Between heel strikes it is kept.
  o = Step(p, s, SlopeInput{false, 0.3, 0.5, -0.3, 0.0});
  EXPECT_NEAR(o.slope, 0.2, 1e-12);
  // Feet too close in x: not updated (no division by ~0).
  o = Step(p, s, SlopeInput{true, 0.01, 0.3, 0.0, 0.0});
  EXPECT_FALSE(o.updated);
  EXPECT_NEAR(o.slope, 0.2, 1e-12);
  // Downhill, and clamped to max_abs_slope.
  o = Step(p, s, SlopeInput{true, 0.3, 0.0, -0.3, 0.06});
  EXPECT_NEAR(o.slope, -0.1, 1e-12);
  o = Step(p, s, SlopeInput{true, 0.3, 1.0, 0.1, 0.0});
  EXPECT_DOUBLE_EQ(o.slope, 1.0);
  // Off and known-slope modes.
  p.mode = VerticalCompensation::kOff;
  EXPECT_EQ(Step(p, s, SlopeInput{true, 0.3, 0.16, -0.3, 0.04}).slope, 0.0);
  p.mode = VerticalCompensation::kTerrainSlope;
  p.terrain_slope = 0.15;
  EXPECT_EQ(Step(p, s, SlopeInput{}).slope, 0.15);
}

TEST(Travel, IntegratesPlatformVelocityAndReportsTheUsersTravel) {
  // 0.4 m/s on a slope of 0.2 for 10 s: the platforms go back 4 m and down 0.8 m; the user travels +4 m, +0.8 m.
  TravelState s;
  TravelOutput o;
  for (int k = 0; k < 10000; ++k) o = Step(s, -0.4, 0.2 * -0.4, kT);
  EXPECT_NEAR(s.d_x_m, -4.0, 1e-9);
  EXPECT_NEAR(s.d_z_m, -0.8, 1e-9);
  EXPECT_NEAR(o.travel_x_m, 4.0, 1e-9);
  EXPECT_NEAR(o.travel_z_m, 0.8, 1e-9);
  EXPECT_NEAR(o.travel_z_m / o.travel_x_m, 0.2, 1e-12);
}

}  // namespace
}  // namespace forcebot::control
