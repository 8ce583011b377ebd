// Tests of the walking algorithm of one foot and the terrain source (walking.hpp): stance slide and ground hold,
// the escalator slope, swing through the admittance, workspace braking and landing, transitions (initialisation
// and slew), the push-off assist against a virtual leg, and anti-windup through AcceptCommand.
#include "control/core/walking.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace forcebot::control {
namespace {

constexpr double kT = 1e-3;
constexpr double kGround = 0.1;

TEST(Terrain, GroundHeightsForFlatSlopeAndUneven) {
  Terrain t;
  t.ground_z_m = 0.1;
  t.x_center_m = 0.2;
  EXPECT_DOUBLE_EQ(GroundZ(t, 5, 0.7), 0.1);
  t.kind = TerrainKind::kSlope;
  t.slope = 0.25;
  EXPECT_DOUBLE_EQ(GroundZ(t, 0, 0.2), 0.1);
  EXPECT_DOUBLE_EQ(GroundZ(t, 9, 0.6), 0.1 + 0.25 * 0.4);
  EXPECT_DOUBLE_EQ(GroundZ(t, 9, -0.2), 0.1 - 0.25 * 0.4);
  // A world slope: after travelling 2 m forward and 0.5 m up (= 0.25 * 2) it is the same plane in the rig; with
  // 0.4 m up only, the rig surface sits 0.1 m higher.
  EXPECT_NEAR(GroundZ(t, 9, 0.6, 2.0, 0.5), 0.1 + 0.25 * 0.4, 1e-15);
  EXPECT_NEAR(GroundZ(t, 9, 0.6, 2.0, 0.4), 0.1 + 0.25 * 0.4 + 0.1, 1e-15);
  t.kind = TerrainKind::kUneven;
  t.step_count = 3;
  t.step_height_m[0] = 0.0;
  t.step_height_m[1] = 0.05;
  t.step_height_m[2] = -0.03;
  EXPECT_DOUBLE_EQ(GroundZ(t, 1, 0.0), 0.15);
  EXPECT_DOUBLE_EQ(GroundZ(t, 2, 0.3), 0.07);
  EXPECT_DOUBLE_EQ(GroundZ(t, 4, 0.3), 0.15);  // repeats
  t.repeat = false;
  EXPECT_DOUBLE_EQ(GroundZ(t, 4, 0.3), 0.07);  // keeps the last
  t.step_count = 0;
  EXPECT_DOUBLE_EQ(GroundZ(t, 4, 0.3), 0.1);   // empty table: flat
}

TEST(Walking, AssistProgressRisesSmoothlyOverItsWindow) {
  PushOffAssist a;
  EXPECT_EQ(AssistProgress(a, 0.0), 1.0);  // off by default: nothing left to inject
  a.enabled = true;
  a.window_s = 0.2;
  EXPECT_EQ(AssistProgress(a, 0.0), 0.0);
  EXPECT_NEAR(AssistProgress(a, 0.1), 0.5, 1e-15);
  EXPECT_EQ(AssistProgress(a, 0.2), 1.0);
  EXPECT_EQ(AssistProgress(a, 5.0), 1.0);
  // Monotone, with zero slope at both ends (the feed-forward acceleration blends in and out).
  double prev = 0.0;
  for (double t = 0.0; t < 0.2; t += 0.001) {
    ASSERT_GE(AssistProgress(a, t), prev - 1e-15);
    prev = AssistProgress(a, t);
  }
  EXPECT_LT(AssistProgress(a, 0.001), 1e-3);
  EXPECT_GT(AssistProgress(a, 0.199), 1.0 - 1e-3);
}

// An ideal-ish platform: each axis follows its command through a first-order lag (tau), integrated at kT.
struct Platform {
  double x = 0.0, z = kGround, vx = 0.0, vz = 0.0;
  double tau_s = 0.0;
  void Apply(double vx_cmd, double vz_cmd) {
    const double a = tau_s > 0 ? 1.0 - std::exp(-kT / tau_s) : 1.0;
    vx += a * (vx_cmd - vx);
    vz += a * (vz_cmd - vz);
    x += vx * kT;
    z += vz * kT;
  }
};

struct Rig {
  WalkingParams p;
  WalkingFootState s;
  Platform plat;
  Rig() {
    p.soft_limits = WorkspaceBox{-0.48, 0.48, 0.02, 0.48};
    s.z_ref_m = kGround;
  }
  WalkingFootOutput Step1(Phase phase, double fx, double fz, double belt, double slope = 0.0, bool hs = false,
                          bool to = false, double ground = kGround) {
    WalkingFootInput in;
    in.phase = phase;
    in.heel_strike = hs;
    in.toe_off = to;
    in.force_x_N = fx;
    in.force_z_N = fz;
    in.x_m = plat.x;
    in.z_m = plat.z;
    in.vx_mps = plat.vx;
    in.vz_mps = plat.vz;
    in.stance_vx_mps = belt;
    in.stance_slope = slope;
    in.ground_z_m = ground;
    const WalkingFootOutput o = Step(p, s, in, kT);
    plat.Apply(o.vx_cmd_mps, o.vz_cmd_mps);
    return o;
  }
};

TEST(Walking, StanceSlidesAtTheBeltAndHoldsTheVirtualGround) {
  Rig r;
  r.plat.z = kGround - 0.002;  // 2 mm below the ground: the hold lifts it back
  r.plat.tau_s = 0.005;
  WalkingFootOutput o;
  for (int k = 0; k < 40; ++k) o = r.Step1(Phase::kStance, 0.0, -700.0, -0.4);
  EXPECT_DOUBLE_EQ(o.vx_cmd_mps, -0.4);  // reached through the 20 m/s^2 slew in 20 ms
  for (int k = 0; k < 500; ++k) o = r.Step1(Phase::kStance, -30.0, -700.0, -0.4);
  EXPECT_NEAR(r.plat.z, kGround, 1e-4);
  EXPECT_NEAR(r.plat.vx, -0.4, 1e-9);
  // The hold correction is bounded: a 5 cm error asks for hold_max_speed_mps, not 20 * 0.05 = 1 m/s.
  r.plat.z = kGround - 0.05;
  for (int k = 0; k < 30; ++k) o = r.Step1(Phase::kStance, 0.0, -700.0, -0.4);
  EXPECT_NEAR(o.vz_cmd_mps, r.p.hold_max_speed_mps, 1e-12);
}

TEST(Walking, StanceOnASlopeSlidesAlongItLikeAnEscalator) {
  Rig r;
  const double slope = 0.2;  // about 11 degrees uphill
  // Start at the slide velocity so the slew plays no part.
  r.s.vx_cmd_mps = -0.4;
  r.s.vz_cmd_mps = slope * -0.4;
  r.plat.vx = -0.4;
  r.plat.vz = slope * -0.4;
  r.plat.x = 0.3;
  r.s.z_ref_m = r.plat.z;
  const double x0 = r.plat.x, z0 = r.plat.z;
  WalkingFootOutput o;
  for (int k = 0; k < 500; ++k) o = r.Step1(Phase::kStance, 0.0, -700.0, -0.4, slope);
  EXPECT_NEAR(o.vz_cmd_mps, slope * -0.4, 1e-6);  // v_z = m v_x: backward and down
  EXPECT_NEAR(r.plat.x - x0, -0.2, 1e-9);
  // Exact but for the hold correction catching up one step of slide (z_ref moves before the platform does).
  EXPECT_NEAR((r.plat.z - z0) / (r.plat.x - x0), slope, 1e-3);
  EXPECT_NEAR(o.z_ref_m, z0 + slope * (r.plat.x - x0), 1e-9);
}

TEST(Walking, SwingFollowsTheForceThroughTheAdmittance) {
  Rig r;
  AdmittanceState ref_x, ref_z;
  for (int k = 0; k < 300; ++k) {
    const double fx = 15.0, fz = 10.0;  // pulling forward and up
    const WalkingFootOutput o = r.Step1(Phase::kSwing, fx, fz, -0.4);
    const double vx = Step(r.p.admittance_x, ref_x, AdmittanceInput{fx}, kT).v_mps;
    const double vz = Step(r.p.admittance_z, ref_z, AdmittanceInput{fz}, kT).v_mps;
    ASSERT_NEAR(o.vx_cmd_mps, vx, 1e-12);
    ASSERT_NEAR(o.vz_cmd_mps, vz, 1e-12);
  }
  EXPECT_GT(r.plat.vz, 0.0);  // up when pulled up
  EXPECT_GT(r.plat.vx, 0.0);
}

TEST(Walking, SwingBrakesBeforeTheSoftLimitsAndLandsOnTheGround) {
  Rig r;
  r.plat.tau_s = 0.0;
  double peak_x = -1.0;
  bool limited = false;
  for (int k = 0; k < 3000; ++k) {
    const WalkingFootOutput o = r.Step1(Phase::kSwing, 60.0, 0.0, -0.4);  // a strong forward push, 3 s
    const double d = r.p.soft_limits.x_max_m - r.plat.x;
    ASSERT_LE(o.vx_cmd_mps, std::sqrt(2.0 * r.p.brake_decel_mps2 * std::max(d, 0.0)) + 0.1);
    peak_x = std::max(peak_x, r.plat.x);
    limited = limited || o.workspace_limited;
  }
  EXPECT_TRUE(limited);
  EXPECT_LE(peak_x, r.p.soft_limits.x_max_m + 1e-5);  // sampled sqrt(2 a d): < 2 a T^2
  EXPECT_GT(peak_x, r.p.soft_limits.x_max_m - 0.01);
  // A push down in swing from 15 cm above the ground: it lands on the virtual ground, never through it.
  r.plat.z = kGround + 0.15;
  double lowest = 1.0;
  for (int k = 0; k < 2000; ++k) {
    r.Step1(Phase::kSwing, 0.0, -60.0, -0.4);
    lowest = std::min(lowest, r.plat.z);
  }
  EXPECT_GE(lowest, kGround - 4e-5);  // < 2 a T^2 with a = 20 m/s^2
  EXPECT_NEAR(r.plat.z, kGround, 1e-4);
  // Pulling up hard: stops before the top soft limit.
  double highest = 0.0;
  for (int k = 0; k < 4000; ++k) {
    r.Step1(Phase::kSwing, 0.0, 200.0, -0.4);
    highest = std::max(highest, r.plat.z);
  }
  EXPECT_LE(highest, r.p.soft_limits.z_max_m + 1e-5);
}

TEST(Walking, ToeOffStartsTheAdmittanceFromThePlatformVelocity) {
  Rig r;
  r.plat.tau_s = 0.005;
  for (int k = 0; k < 300; ++k) r.Step1(Phase::kStance, -20.0, -600.0, -0.4);
  ASSERT_NEAR(r.plat.vx, -0.4, 1e-6);
  const double before = r.s.vx_cmd_mps;
  // Toe-off with a 30 N forward pull: the command continues from the belt velocity; a naive reset of the
  // admittance to 0 would jump it by 0.4 m/s.
  const WalkingFootOutput o = r.Step1(Phase::kSwing, 30.0, 40.0, -0.4, 0.0, false, true);
  EXPECT_LE(std::fabs(o.vx_cmd_mps - before), r.p.command_accel_x_mps2 * kT + 1e-12);
  EXPECT_NEAR(o.vx_cmd_mps, -0.4 * std::exp(-4.0 * kT / 8.0) + 30.0 * kT / 8.0, 1e-5);
  // Every later step changes by at most A T too.
  double prev = o.vx_cmd_mps;
  for (int k = 0; k < 200; ++k) {
    const WalkingFootOutput q = r.Step1(Phase::kSwing, 30.0, 40.0, -0.4);
    ASSERT_LE(std::fabs(q.vx_cmd_mps - prev), r.p.command_accel_x_mps2 * kT + 1e-12);
    prev = q.vx_cmd_mps;
  }
}

TEST(Walking, SwingUsesTheTransitionGainsRightAfterToeOff) {
  // Profile-style schedule: a heavier, more damped admittance for the first 50 ms of swing, then the normal one.
  Rig r;
  r.p.admittance_z.transition_mass_kg = 20.0;
  r.p.admittance_z.transition_damping_Ns_per_m = 60.0;
  r.p.admittance_z.transition_window_s = 0.0495;  // 50 samples (0 .. 49 ms), clear of rounding in the time sum
  for (int k = 0; k < 50; ++k) r.Step1(Phase::kStance, 0.0, -600.0, 0.0);
  AdmittanceParams transition = r.p.admittance_z;
  transition.mass_kg = 20.0;
  transition.damping_Ns_per_m = 60.0;
  transition.transition_window_s = 0.0;
  AdmittanceState ref;
  ref.v_mps = r.plat.vz;
  double v = 0.0;
  for (int k = 0; k < 50; ++k) {  // 0 .. 49 ms after toe-off: the transition gains
    v = r.Step1(Phase::kSwing, 0.0, 40.0, 0.0, 0.0, false, k == 0).vz_cmd_mps;
    ASSERT_NEAR(v, Step(transition, ref, AdmittanceInput{40.0}, kT).v_mps, 1e-12) << k;
  }
  // From 50 ms on: the normal gains, continuing from the same velocity (bumpless).
  AdmittanceParams normal = r.p.admittance_z;
  normal.transition_window_s = 0.0;
  AdmittanceState cont;
  cont.v_mps = v;
  const double next = r.Step1(Phase::kSwing, 0.0, 40.0, 0.0).vz_cmd_mps;
  EXPECT_NEAR(next, Step(normal, cont, AdmittanceInput{40.0}, kT).v_mps, 1e-12);
}

TEST(Walking, HeelStrikeCommandIsSlewLimitedToTheStanceTarget) {
  Rig r;
  r.s.vx_cmd_mps = 0.5;  // landing: moving forward and down
  r.s.vz_cmd_mps = -0.3;
  r.plat.vx = 0.5;
  r.plat.vz = -0.3;
  double px = 0.5, pz = -0.3;
  const double A = r.p.command_accel_x_mps2;
  int steps_to_target = -1;
  for (int k = 0; k < 100; ++k) {
    const WalkingFootOutput o = r.Step1(Phase::kStance, 0.0, -500.0, -0.4, 0.0, k == 0, false, kGround);
    ASSERT_LE(std::fabs(o.vx_cmd_mps - px), A * kT + 1e-12);
    ASSERT_LE(std::fabs(o.vz_cmd_mps - pz), r.p.command_accel_z_mps2 * kT + 1e-12);
    px = o.vx_cmd_mps;
    pz = o.vz_cmd_mps;
    if (steps_to_target < 0 && o.vx_cmd_mps == -0.4) steps_to_target = k + 1;
  }
  EXPECT_EQ(steps_to_target, 45);  // 0.9 m/s at 20 m/s^2
  EXPECT_EQ(r.s.z_ref_m, kGround);
}

// A virtual leg: after toe-off the foot rises and swings forward; the leg pulls the platform toward it through a
// spring-damper (K, D): f = K (p_foot - p) + D (v_foot - v). Returns the peak |f| over the first 0.25 s of swing.
double PeakPullAfterToeOff(bool assist) {
  Rig r;
  r.plat.tau_s = 0.005;
  r.p.assist.enabled = assist;  // defaults: dv = (1.0, 0.35) m/s over 0.1 s
  for (int k = 0; k < 300; ++k) r.Step1(Phase::kStance, 0.0, -600.0, -0.4);
  const double K = 2000.0, D = 60.0;
  double fx_foot = r.plat.x, fz_foot = r.plat.z;
  double peak = 0.0;
  for (int k = 0; k < 250; ++k) {
    const double t = k * kT;
    // Foot: vx from -0.4 to +1.0 m/s over 0.1 s, vz 0.35 m/s for 0.15 s then 0.
    const double vxf = -0.4 + 1.4 * std::min(t / 0.1, 1.0);
    const double vzf = t < 0.15 ? 0.35 : 0.0;
    fx_foot += vxf * kT;
    fz_foot += vzf * kT;
    const double fx = K * (fx_foot - r.plat.x) + D * (vxf - r.plat.vx);
    const double fz = K * (fz_foot - r.plat.z) + D * (vzf - r.plat.vz);
    peak = std::max(peak, std::hypot(fx, fz));
    r.Step1(Phase::kSwing, fx, fz, -0.4, 0.0, false, k == 0);
  }
  return peak;
}

TEST(Walking, PushOffAssistLowersThePullTheUserNeeds) {
  const double without = PeakPullAfterToeOff(false);
  const double with = PeakPullAfterToeOff(true);
  std::printf("peak leg force over the first 0.25 s of swing: %.1f N without assist, %.1f N with\n", without, with);
  EXPECT_GT(without, 40.0);  // the paper's "pull" at push-off
  EXPECT_LT(with, 0.7 * without) << "without " << without << " N, with " << with << " N";
}

TEST(Walking, AcceptCommandKeepsTheAdmittanceFromWindingUp) {
  Rig r;
  // The supervisor holds the swing command at 0 for 1 s against a steady 20 N push.
  for (int k = 0; k < 1000; ++k) {
    r.Step1(Phase::kSwing, 20.0, 0.0, -0.4);
    AcceptCommand(r.s, 0.0, 0.0);
  }
  EXPECT_EQ(r.s.adm_x.v_mps, 0.0);
  // Released: the command starts from 0, not from a wound-up 1 s of integration (~2 m/s).
  const WalkingFootOutput o = r.Step1(Phase::kSwing, 20.0, 0.0, -0.4);
  EXPECT_NEAR(o.vx_cmd_mps, 20.0 * kT / 8.0, 1e-5);
}

}  // namespace
}  // namespace forcebot::control
