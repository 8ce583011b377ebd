// Thresholds and limits of the supervisor and the gait phase, tested exactly where they sit:
//   - every supervisor rule with a threshold, at the threshold (not tripped: the rules say "more than") and one
//     floating-point step past it (tripped);
//   - a safe stop that begins near each soft limit of each axis: the stop ramp must still obey the soft-limit
//     braking law, so the axis stops before the limit;
//   - a stall gap during a stop: the ramp carries at most one command timeout's worth of deceleration;
//   - the gait phase's hysteresis, on at "more than" its threshold and off at "less than" the threshold minus
//     the hysteresis, each tested exactly at both edges.
// The expected values are written from the rules in supervisor.hpp and gait_phase.hpp, not read back from the code.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control/core/gait_phase.hpp"
#include "control/core/supervisor.hpp"

namespace forcebot::control {
namespace {

constexpr RigAxis kRightX{Foot::kRight, Axis::kX}, kRightZ{Foot::kRight, Axis::kZ};
constexpr RigAxis kLeftX{Foot::kLeft, Axis::kX}, kLeftZ{Foot::kLeft, Axis::kZ};

constexpr double kInf = std::numeric_limits<double>::infinity();

SupervisorParams Limits() {
  SupervisorParams p;
  for (RigAxis i : kRigAxes) {
    p.axis[i] = i.axis == Axis::kZ ? AxisLimits{0.0, 0.5, 0.02, 0.48} : AxisLimits{-0.5, 0.5, -0.48, 0.48};
  }
  return p;
}

// A healthy input at time t_s: fresh sensors and heartbeat, axes at rest in the middle of their travel.
SupervisorInput Healthy(double t_s) {
  SupervisorInput in;
  in.t_s = t_s;
  in.estop_heartbeat_t_s = t_s;
  for (auto& s : in.sensor) {
    s.t_s = t_s;
    s.force_z_N = -300.0;
  }
  for (RigAxis i : kRigAxes) in.axis[i].x_m = i.axis == Axis::kZ ? 0.25 : 0.0;
  return in;
}

bool Trips(const SupervisorParams& p, const SupervisorState& s, const SupervisorInput& in, FaultCode code) {
  return (CheckFaults(p, s, in) & FaultBit(code)) != 0;
}

// Each age below is t - t_event with t_event = 0, so the age is exactly the threshold in floating point.
TEST(SupervisorThreshold, HeartbeatLostOnlyPastMissedTimesPeriod) {
  const SupervisorParams p = Limits();
  const SupervisorState s;
  const double age = p.estop_missed_periods * p.estop_heartbeat_period_s;  // 0.2 s
  SupervisorInput in = Healthy(age);
  in.estop_heartbeat_t_s = 0.0;
  EXPECT_FALSE(Trips(p, s, in, FaultCode::kEstopHeartbeatLost)) << "2 periods exactly is not 'more than 2'";
  in = Healthy(std::nextafter(age, kInf));
  in.estop_heartbeat_t_s = 0.0;
  EXPECT_TRUE(Trips(p, s, in, FaultCode::kEstopHeartbeatLost));
}

TEST(SupervisorThreshold, SensorStaleOnlyPastTheTimeout) {
  const SupervisorParams p = Limits();
  const SupervisorState s;
  SupervisorInput in = Healthy(p.sensor_timeout_s);
  in.sensor[Foot::kLeft].t_s = 0.0;
  EXPECT_FALSE(Trips(p, s, in, FaultCode::kSensorStale));
  in = Healthy(std::nextafter(p.sensor_timeout_s, kInf));
  in.sensor[Foot::kLeft].t_s = 0.0;
  EXPECT_TRUE(Trips(p, s, in, FaultCode::kSensorStale));
}

TEST(SupervisorThreshold, CommandTimeoutOnlyPastTheTimeout) {
  const SupervisorParams p = Limits();
  SupervisorState s;
  s.has_prev = true;
  s.t_prev_s = 0.0;
  EXPECT_FALSE(Trips(p, s, Healthy(p.command_timeout_s), FaultCode::kCommandTimeout));
  EXPECT_TRUE(Trips(p, s, Healthy(std::nextafter(p.command_timeout_s, kInf)), FaultCode::kCommandTimeout));
}

TEST(SupervisorThreshold, OverspeedOutOfWorkspaceAndForceRangeExactlyAtTheirLimits) {
  const SupervisorParams p = Limits();
  const SupervisorState s;
  const double v_max = p.max_actuator_speed_mps + p.overspeed_margin_mps;
  for (RigAxis i : kRigAxes) {
    const RigAxis k = i;
    for (double sign : {1.0, -1.0}) {
      SupervisorInput in = Healthy(0.5);
      in.axis[k].v_mps = sign * v_max;
      EXPECT_FALSE(Trips(p, s, in, FaultCode::kOverspeed)) << RigAxisName(i);
      in.axis[k].v_mps = sign * std::nextafter(v_max, kInf);
      EXPECT_TRUE(Trips(p, s, in, FaultCode::kOverspeed)) << RigAxisName(i);
    }
    const double hi = p.axis[k].hard_max_m + p.hard_limit_tolerance_m;
    const double lo = p.axis[k].hard_min_m - p.hard_limit_tolerance_m;
    SupervisorInput in = Healthy(0.5);
    in.axis[k].x_m = hi;
    EXPECT_FALSE(Trips(p, s, in, FaultCode::kOutOfWorkspace)) << RigAxisName(i);
    in.axis[k].x_m = std::nextafter(hi, kInf);
    EXPECT_TRUE(Trips(p, s, in, FaultCode::kOutOfWorkspace)) << RigAxisName(i);
    in.axis[k].x_m = lo;
    EXPECT_FALSE(Trips(p, s, in, FaultCode::kOutOfWorkspace)) << RigAxisName(i);
    in.axis[k].x_m = std::nextafter(lo, -kInf);
    EXPECT_TRUE(Trips(p, s, in, FaultCode::kOutOfWorkspace)) << RigAxisName(i);
  }
  for (Foot foot : kFeet) {
    for (bool z : {false, true}) {
      SupervisorInput in = Healthy(0.5);
      double& f = z ? in.sensor[foot].force_z_N : in.sensor[foot].force_x_N;
      f = -p.sensor_max_force_N;
      EXPECT_FALSE(Trips(p, s, in, FaultCode::kSensorOutOfRange));
      f = std::nextafter(-p.sensor_max_force_N, -kInf);
      EXPECT_TRUE(Trips(p, s, in, FaultCode::kSensorOutOfRange));
    }
  }
}

TEST(SupervisorThreshold, SpeedClampsExactlyAtTheirLimits) {
  const SupervisorParams p = Limits();
  EXPECT_EQ(LimitWalkSpeed(p, p.max_walking_speed_mps), p.max_walking_speed_mps);
  EXPECT_EQ(LimitWalkSpeed(p, std::nextafter(p.max_walking_speed_mps, kInf)), p.max_walking_speed_mps);
  const AxisLimits& lim = p.axis[kRightX];
  EXPECT_EQ(LimitAxisCommand(p, lim, p.max_actuator_speed_mps, 0.0), p.max_actuator_speed_mps);
  EXPECT_EQ(LimitAxisCommand(p, lim, -2.0, 0.0), -p.max_actuator_speed_mps);
  // At the soft limit, nothing further toward it; away from it, the request passes.
  EXPECT_EQ(LimitAxisCommand(p, lim, 0.3, lim.soft_max_m), 0.0);
  EXPECT_EQ(LimitAxisCommand(p, lim, -0.3, lim.soft_max_m), -0.3);
  EXPECT_EQ(LimitAxisCommand(p, lim, -0.3, lim.soft_min_m), 0.0);
}

// One supervisor stepped at 1 kHz on ideal axes (position integrates the command).
struct Loop {
  SupervisorParams p = Limits();
  SupervisorState s;
  SupervisorInput in = Healthy(0.0);
  double t = 0.0;
  SupervisorOutput Step(double dt_s = 1e-3) {
    t += dt_s;
    in.t_s = t;
    in.estop_heartbeat_t_s = t;
    for (auto& sen : in.sensor) sen.t_s = t;
    const SupervisorOutput out = control::Step(p, s, in);
    for (RigAxis i : kRigAxes) {
      auto& a = in.axis[i];
      a.v_mps = out.v_cmd_mps[i];
      a.x_m += a.v_mps * dt_s;
    }
    in.activate_request = false;
    return out;
  }
};

TEST(SupervisorThreshold, AStopThatBeginsNearASoftLimitStillBrakesBeforeIt) {
  // Each axis, each end: running at full speed toward the limit while far from it, the axis is then found
  // 2 cm from the soft limit (its measured position, e.g. after a lagging or slipping axis) in the step a
  // fault starts the stop. The stop ramp alone (5 m/s^2 from 1 m/s) would need 0.1 m; the soft-limit law,
  // |v| <= sqrt(2 a d), still applies while stopping, so the axis brakes harder and stops at the limit.
  for (RigAxis axis : kRigAxes) {
    for (double dir : {1.0, -1.0}) {
      Loop l;
      const RigAxis k = axis;
      const AxisLimits lim = l.p.axis[k];
      l.in.activate_request = true;
      l.Step();
      for (RigAxis a : kRigAxes) l.in.axis[a].v_request_mps = 0.0;
      l.in.axis[k].v_request_mps = dir * 1.0;
      l.Step();
      ASSERT_DOUBLE_EQ(l.s.v_cmd_mps[k], dir * 1.0) << RigAxisName(axis) << ": not yet at full speed";
      const double soft = dir > 0 ? lim.soft_max_m : lim.soft_min_m;
      l.in.axis[k].x_m = soft - dir * 0.02;
      l.in.estop_pressed = true;
      double worst_overrun = -1;
      for (int n = 0; n < 400; ++n) {
        const double d = dir * (soft - l.in.axis[k].x_m);  // distance left to the soft limit
        const SupervisorOutput out = l.Step();
        EXPECT_EQ(out.mode == SupervisorMode::kStopping || out.mode == SupervisorMode::kHeld, true);
        EXPECT_LE(std::fabs(out.v_cmd_mps[k]), std::sqrt(2.0 * l.p.stop_decel_mps2 * std::max(d, 0.0)) + 1e-12)
            << RigAxisName(axis) << " dir " << dir << " step " << n;
        worst_overrun = std::max(worst_overrun, dir * (l.in.axis[k].x_m - soft));
      }
      EXPECT_LE(worst_overrun, 1e-3) << RigAxisName(axis) << " dir " << dir << " passed its soft limit";
      EXPECT_EQ(l.s.mode, SupervisorMode::kHeld);
    }
  }
}

TEST(SupervisorThreshold, AStallGapDuringAStopCarriesOneCommandTimeoutOfRampAtMost) {
  Loop l;
  l.in.activate_request = true;
  l.Step();
  for (RigAxis a : kRigAxes) l.in.axis[a].v_request_mps = 0.6;
  for (int n = 0; n < 5; ++n) l.Step();
  l.in.estop_pressed = true;
  l.Step();
  ASSERT_EQ(l.s.mode, SupervisorMode::kStopping);
  const double before = l.s.v_cmd_mps[kRightX];
  ASSERT_GT(before, 0.5);
  // The loop stalls for 50 ms (five command timeouts). The next ramp step drops the command by
  // a x command_timeout_s, not by a x 50 ms: no jump toward zero after a gap.
  l.Step(0.05);
  EXPECT_NEAR(l.s.v_cmd_mps[kRightX], before - l.p.stop_decel_mps2 * l.p.command_timeout_s, 1e-12);
  // And the ramp goes on at one period per step afterwards.
  const double after_gap = l.s.v_cmd_mps[kRightX];
  l.Step();
  EXPECT_NEAR(l.s.v_cmd_mps[kRightX], after_gap - l.p.stop_decel_mps2 * 1e-3, 1e-12);
}

// ---- gait phase hysteresis, exactly at both edges ----

GaitFootInput Foot(double force_z_N, double z_m = 0.0) {
  GaitFootInput in;
  in.force_z_N = force_z_N;
  in.z_m = z_m;
  in.ground_z_m = 0.0;
  return in;
}

TEST(GaitThreshold, PullConditionOnAboveItsThresholdOffBelowThresholdMinusHysteresis) {
  const GaitParams p;  // lift 30 N, hysteresis 5 N
  GaitFootState s;
  UpdateConditions(p, s, Foot(p.swing_lift_force_N), 1e-3);
  EXPECT_FALSE(s.pull_on) << "exactly the threshold is not 'more than'";
  UpdateConditions(p, s, Foot(std::nextafter(p.swing_lift_force_N, kInf)), 1e-3);
  EXPECT_TRUE(s.pull_on);
  const double off = p.swing_lift_force_N - p.force_hysteresis_N;
  UpdateConditions(p, s, Foot(off), 1e-3);
  EXPECT_TRUE(s.pull_on) << "exactly threshold - hysteresis is not 'less than'";
  UpdateConditions(p, s, Foot(std::nextafter(off, -kInf)), 1e-3);
  EXPECT_FALSE(s.pull_on);
}

TEST(GaitThreshold, LoadAndUnloadConditionsAtTheirEdges) {
  GaitParams p;
  p.toe_off_unload_force_N = 50.0;
  GaitFootState s;
  s.load_on = false;
  UpdateConditions(p, s, Foot(-p.stance_load_force_N), 1e-3);  // load L = 60 N exactly
  EXPECT_FALSE(s.load_on);
  UpdateConditions(p, s, Foot(-std::nextafter(p.stance_load_force_N, kInf)), 1e-3);
  EXPECT_TRUE(s.load_on);
  UpdateConditions(p, s, Foot(-(p.stance_load_force_N - p.force_hysteresis_N)), 1e-3);  // 55 N exactly
  EXPECT_TRUE(s.load_on);
  UpdateConditions(p, s, Foot(-std::nextafter(p.stance_load_force_N - p.force_hysteresis_N, -kInf)), 1e-3);
  EXPECT_FALSE(s.load_on);
  // Unload: on when L < 50, off when L > 55.
  GaitFootState u;
  UpdateConditions(p, u, Foot(-p.toe_off_unload_force_N), 1e-3);
  EXPECT_FALSE(u.unload_on) << "L exactly 50 N is not 'less than'";
  UpdateConditions(p, u, Foot(-std::nextafter(p.toe_off_unload_force_N, -kInf)), 1e-3);
  EXPECT_TRUE(u.unload_on);
  UpdateConditions(p, u, Foot(-(p.toe_off_unload_force_N + p.force_hysteresis_N)), 1e-3);
  EXPECT_TRUE(u.unload_on) << "L exactly 55 N is not 'more than'";
  UpdateConditions(p, u, Foot(-std::nextafter(p.toe_off_unload_force_N + p.force_hysteresis_N, kInf)), 1e-3);
  EXPECT_FALSE(u.unload_on);
}

TEST(GaitThreshold, GroundContactAtItsHeightEdges) {
  const GaitParams p;  // tolerance 5 mm, hysteresis 5 mm
  GaitFootState s;
  s.at_ground = false;
  UpdateConditions(p, s, Foot(0.0, p.ground_contact_tolerance_m), 1e-3);
  EXPECT_TRUE(s.at_ground) << "h exactly the tolerance is at ground (h <= tol)";
  const double off = p.ground_contact_tolerance_m + p.ground_hysteresis_m;
  UpdateConditions(p, s, Foot(0.0, off), 1e-3);
  EXPECT_TRUE(s.at_ground) << "h exactly tol + hysteresis is not 'more than'";
  UpdateConditions(p, s, Foot(0.0, std::nextafter(off, kInf)), 1e-3);
  EXPECT_FALSE(s.at_ground);
  UpdateConditions(p, s, Foot(0.0, std::nextafter(p.ground_contact_tolerance_m, kInf) + 1e-9), 1e-3);
  EXPECT_FALSE(s.at_ground);
}

}  // namespace
}  // namespace forcebot::control
