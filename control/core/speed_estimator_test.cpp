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
  p.stop.enabled = false;      // the user-stop law too (its own tests below)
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
  EXPECT_DOUBLE_EQ(Step(p, s, Stance(0.0, 0.0), kT).walk_speed_mps, 0.4 + p.stop.belt_accel_mps2 * kT);  // ramps
  SpeedEstimatorState fresh;
  EXPECT_DOUBLE_EQ(Step(p, fresh, Stance(0.0, 0.0), kT).walk_speed_mps, 0.5);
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

// --- The user who stops (UserStopParams): both speed modes. ---

// A walk in fixed mode: n steps of a double stance ds_s then a single stance ss_s (one foot swings).
void Walk(const SpeedEstimatorParams& p, SpeedEstimatorState& s, int n, double ds_s, double ss_s) {
  for (int i = 0; i < n; ++i) {
    for (double t = 0; t < ds_s - 1e-9; t += kT) ASSERT_EQ(Step(p, s, Stance(0.0, 0.0), kT).walk_speed_mps, 0.4);
    SpeedEstimatorInput off = Stance(0.0, 0.0, i % 2 == 0, i % 2 != 0);
    off.toe_off = true;
    ASSERT_EQ(Step(p, s, off, kT).walk_speed_mps, 0.4);
    off.toe_off = false;
    for (double t = kT; t < ss_s - 1e-9; t += kT) ASSERT_EQ(Step(p, s, off, kT).walk_speed_mps, 0.4);
  }
}

TEST(UserStop, TheThresholdIsTheUsersOwnDoubleStanceTimesKClampedToThePhysiologicalRange) {
  UserStopParams p;
  UserStopState s;
  EXPECT_DOUBLE_EQ(StopThreshold(p, s), p.min_double_stance_s);  // none seen yet: T_min
  s.recent_s = {0.2, 0.3};
  EXPECT_DOUBLE_EQ(StopThreshold(p, s), 0.6);  // k_ds x the longer
  s.recent_s = {0.8, 0.1};
  EXPECT_DOUBLE_EQ(StopThreshold(p, s), p.max_double_stance_s);
  s.recent_s = {0.1, 0.1};
  EXPECT_DOUBLE_EQ(StopThreshold(p, s), p.min_double_stance_s);
}

TEST(UserStop, FixedModeBrakesAtTheLimitAfterALongDoubleStanceAndRestartsAtTheNextToeOff) {
  SpeedEstimatorParams p;  // fixed 0.4 m/s
  p.stop.belt_accel_mps2 = 2.0;
  SpeedEstimatorState s;
  // Walking: double stances of 0.35 s (slow walking), single stances of 0.7 s: the belt never moves off 0.4.
  Walk(p, s, 4, 0.35, 0.7);
  const double t_stop = StopThreshold(p.stop, s.stop);
  EXPECT_NEAR(t_stop, 2.0 * 0.35, 2 * kT);
  // The user stops in double stance: 0.4 until T_stop, then -a per second to 0, then held.
  double t = 0, prev = 0.4, rest_t = -1;
  for (; t < 3.0; t += kT) {
    const SpeedEstimatorOutput o = Step(p, s, Stance(0.0, 0.0), kT);
    if (t < t_stop - 2 * kT) {
      ASSERT_EQ(o.walk_speed_mps, 0.4) << t;
    }
    ASSERT_LE(prev - o.walk_speed_mps, p.stop.belt_accel_mps2 * kT * (1 + 1e-9)) << t;
    ASSERT_GE(o.walk_speed_mps, 0.0);
    if (o.walk_speed_mps == 0.0 && rest_t < 0) rest_t = t;
    if (rest_t >= 0) {
      ASSERT_EQ(o.walk_speed_mps, 0.0) << "held at rest";
    }
    prev = o.walk_speed_mps;
    EXPECT_EQ(o.platform_vx_mps, -o.walk_speed_mps);
  }
  EXPECT_NEAR(rest_t, t_stop + 0.4 / 2.0, 3 * kT);
  EXPECT_TRUE(s.stop.stopped);
  // A toe-off: walking again, the belt ramps back at a to the fixed speed.
  SpeedEstimatorInput go = Stance(0.0, 0.0, true, false);
  go.toe_off = true;
  SpeedEstimatorOutput o = Step(p, s, go, kT);
  EXPECT_FALSE(o.user_stopped);
  EXPECT_NEAR(o.walk_speed_mps, 2.0 * kT, 1e-12);
  go.toe_off = false;
  for (int k = 0; k < 100; ++k) o = Step(p, s, go, kT);
  EXPECT_NEAR(o.walk_speed_mps, 2.0 * 0.101, 1e-9);
  for (int k = 0; k < 200; ++k) o = Step(p, s, go, kT);
  EXPECT_EQ(o.walk_speed_mps, 0.4);
  EXPECT_FALSE(o.belt_limited);
}

TEST(UserStop, AUserWhoResistsTheBeltStopsItBeforeTheDoubleStanceTimes) {
  // Double stance, the user standing against a running belt: the legs pull the platforms forward, +50 N each (a GRF
  // of -100 N on a 70 kg user). The speed lost since the last toe-off reaches beta v = 0.2 m/s after 0.14 s, well
  // before T_min.
  SpeedEstimatorParams p;
  SpeedEstimatorState s;
  const SpeedEstimatorInput in = Stance(50.0, 50.0);
  double t_stopped = -1;
  for (double t = 0; t < 0.5; t += kT) {
    const SpeedEstimatorOutput o = Step(p, s, in, kT);
    if (o.user_stopped && t_stopped < 0) t_stopped = t;
  }
  EXPECT_NEAR(t_stopped, 0.5 * 0.4 * 70.0 / 100.0, 2 * kT);
  EXPECT_LT(t_stopped, p.stop.min_double_stance_s);
  EXPECT_EQ(s.stop.belt_mps, 0.0);
  // Walking: 0.1 s double stances with that braking, each after a toe-off and a 0.1 s single stance: each lose
  // 0.14 m/s, less than half the belt, and the belt runs on.
  SpeedEstimatorState w;
  for (int k = 0; k < 2000; ++k) {
    const bool double_stance = (k / 100) % 2 == 0;
    SpeedEstimatorInput step = double_stance ? Stance(50.0, 50.0) : Stance(0.0, 0.0, true, false);
    step.toe_off = k % 200 == 100;
    ASSERT_EQ(Step(p, w, step, kT).walk_speed_mps, 0.4) << k;
  }
  // A single stance's own braking does not count (the swing is the user's business): 100 N for 0.5 s, no stop.
  SpeedEstimatorState single;
  for (int k = 0; k < 500; ++k) ASSERT_EQ(Step(p, single, Stance(100.0, 0.0, true, false), kT).walk_speed_mps, 0.4);
}

TEST(UserStop, DynamicModeBrakesTheEstimateAndItRestartsFromRest) {
  SpeedEstimatorParams p = Dynamic();
  p.stop.enabled = true;
  SpeedEstimatorState s;
  s.v_est_mps = 0.4;
  // Standing in double stance with no force: the estimate holds 0.4 (no leak) until T_min, then brakes at a.
  SpeedEstimatorOutput o;
  for (int k = 0; k < 1000; ++k) o = Step(p, s, Stance(0.0, 0.0), kT);
  EXPECT_TRUE(o.user_stopped);
  EXPECT_EQ(o.walk_speed_mps, 0.0);
  EXPECT_EQ(s.v_est_mps, 0.0);
  // A push-off after a toe-off: the estimate integrates from rest, a = 35 N / 70 kg.
  SpeedEstimatorInput push = Stance(-35.0, 0.0, true, false);
  push.toe_off = true;
  o = Step(p, s, push, kT);
  push.toe_off = false;
  for (int k = 1; k < 200; ++k) o = Step(p, s, push, kT);
  EXPECT_NEAR(o.walk_speed_mps, 0.5 * 0.2, 1e-9);
  EXPECT_FALSE(o.user_stopped);
}

TEST(UserStop, OffLeavesTheBeltRunning) {
  SpeedEstimatorParams p;
  p.stop.enabled = false;
  SpeedEstimatorState s;
  for (int k = 0; k < 3000; ++k) ASSERT_EQ(Step(p, s, Stance(100.0, 100.0), kT).walk_speed_mps, 0.4);
}

}  // namespace
}  // namespace forcebot::control
