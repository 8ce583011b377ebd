// Tests of the safety supervisor (supervisor.hpp): the mode machine over every state x event, one trip test per
// rule, the clamps (actuator speed, walking speed, soft-limit braking), the safe stop (ramp, hold, Z never drops),
// latching, first-fault reporting, and reset only once the cause is gone.
#include "control/core/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <string>

namespace forcebot::control {
namespace {

constexpr RigAxis kRightX{Foot::kRight, Axis::kX}, kRightZ{Foot::kRight, Axis::kZ};
constexpr RigAxis kLeftX{Foot::kLeft, Axis::kX}, kLeftZ{Foot::kLeft, Axis::kZ};

constexpr double kT = 1e-3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Supervisor, NextModeOverEveryStateAndEvent) {
  using M = SupervisorMode;
  struct Ev {
    const char* name;
    SupervisorEvents e;
  };
  const Ev events[] = {
      {"none", {false, false, false, false}},         {"fault", {true, false, false, false}},
      {"activate", {false, true, false, false}},      {"reset", {false, false, true, false}},
      {"at_rest", {false, false, false, true}},       {"fault+activate", {true, true, false, false}},
      {"fault+reset", {true, false, true, false}},    {"fault+at_rest", {true, false, false, true}},
      {"activate+reset", {false, true, true, false}}, {"reset+at_rest", {false, false, true, true}},
  };
  // expected[mode][event], written from the rules in supervisor.hpp.
  const M expected[4][10] = {
      /* inactive */ {M::kInactive, M::kStopping, M::kActive, M::kInactive, M::kInactive, M::kStopping, M::kStopping,
                      M::kStopping, M::kActive, M::kInactive},
      /* active   */ {M::kActive, M::kStopping, M::kActive, M::kActive, M::kActive, M::kStopping, M::kStopping,
                      M::kStopping, M::kActive, M::kActive},
      /* stopping */ {M::kStopping, M::kStopping, M::kStopping, M::kStopping, M::kHeld, M::kStopping, M::kStopping,
                      M::kHeld, M::kStopping, M::kHeld},
      /* held     */ {M::kHeld, M::kHeld, M::kHeld, M::kInactive, M::kHeld, M::kHeld, M::kHeld, M::kHeld, M::kInactive,
                      M::kInactive},
  };
  const M modes[4] = {M::kInactive, M::kActive, M::kStopping, M::kHeld};
  for (int m = 0; m < 4; ++m) {
    for (int e = 0; e < 10; ++e) {
      EXPECT_EQ(NextMode(modes[m], events[e].e), expected[m][e]) << ModeName(modes[m]) << " + " << events[e].name;
    }
  }
}

TEST(Supervisor, AStopRequestLeavesActiveAndInactiveLikeAFault) {
  SupervisorEvents stop;
  stop.stop = true;
  EXPECT_EQ(NextMode(SupervisorMode::kInactive, stop), SupervisorMode::kStopping);
  EXPECT_EQ(NextMode(SupervisorMode::kActive, stop), SupervisorMode::kStopping);
  EXPECT_EQ(NextMode(SupervisorMode::kStopping, stop), SupervisorMode::kStopping);
  EXPECT_EQ(NextMode(SupervisorMode::kHeld, stop), SupervisorMode::kHeld);
  stop.activate = true;  // a stop wins over an activation
  EXPECT_EQ(NextMode(SupervisorMode::kInactive, stop), SupervisorMode::kStopping);
  stop.at_rest = true;
  EXPECT_EQ(NextMode(SupervisorMode::kStopping, stop), SupervisorMode::kHeld);
}

TEST(Supervisor, StopCausesHaveDistinctNames) {
  std::set<std::string> names;
  for (int c = 0; c <= static_cast<int>(StopCause::kFault); ++c) {
    const std::string n = StopCauseName(static_cast<StopCause>(c));
    EXPECT_NE(n, "unknown") << c;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), 6u);
  EXPECT_FALSE(IsStopRequest(StopCause::kNone));
  EXPECT_FALSE(IsStopRequest(StopCause::kFault));
  EXPECT_TRUE(IsStopRequest(StopCause::kEndOfRun));
}

TEST(Supervisor, FaultCodesHaveDistinctNamesAndTheLowestWins) {
  std::set<std::string> names;
  for (int c = 0; c < kNumFaultCodes; ++c) {
    const std::string n = FaultName(static_cast<FaultCode>(c));
    EXPECT_NE(n, "unknown") << c;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kNumFaultCodes));
  EXPECT_STREQ(FaultName(FaultCode::kNone), "none");
  EXPECT_EQ(static_cast<int>(FaultCode::kNone), 0);
  EXPECT_STREQ(FaultName(static_cast<FaultCode>(200)), "unknown");
  EXPECT_EQ(FirstFault(0), FaultCode::kNone);
  EXPECT_EQ(FirstFault(FaultBit(FaultCode::kDriveFault) | FaultBit(FaultCode::kLimitSwitch)), FaultCode::kLimitSwitch);
}

SupervisorParams Params() {
  SupervisorParams p;
  for (RigAxis i : kRigAxes) {
    const bool z = i.axis == Axis::kZ;
    p.axis[i] = z ? AxisLimits{0.0, 0.5, 0.02, 0.48} : AxisLimits{-0.5, 0.5, -0.48, 0.48};
  }
  return p;
}

// A rig at 1 kHz with healthy inputs; positions integrate the commands (ideal axes).
struct Bench {
  SupervisorParams p = Params();
  SupervisorState s;
  SupervisorInput in;
  SupervisorOutput out;
  double t = 0.0;
  Bench() {
    for (RigAxis i : kRigAxes) in.axis[i].x_m = i.axis == Axis::kZ ? 0.1 : 0.0;
  }
  // One step; `mutate` edits the input after the healthy values are set.
  SupervisorOutput Tick(const std::function<void(SupervisorInput&)>& mutate = nullptr) {
    t += kT;
    in.t_s = t;
    in.estop_heartbeat_t_s = std::floor(t / 0.1) * 0.1;  // 10 Hz heartbeat
    for (auto& sen : in.sensor) {
      sen.t_s = t;
      sen.force_x_N = 3.0;
      sen.force_z_N = -350.0;
    }
    if (mutate) mutate(in);
    out = Step(p, s, in);
    for (RigAxis i : kRigAxes) {
      auto& a = in.axis[i];
      if (std::isfinite(a.v_mps) && std::isfinite(a.x_m)) {
        a.v_mps = out.v_cmd_mps[i];
        a.x_m += a.v_mps * kT;
      }
    }
    in.activate_request = false;
    in.reset_request = false;
    return out;
  }
  void Activate() {
    in.activate_request = true;
    Tick();
    ASSERT_EQ(s.mode, SupervisorMode::kActive);
  }
  void Request(double v) {
    for (RigAxis a : kRigAxes) in.axis[a].v_request_mps = v;
  }
};

TEST(Supervisor, InactiveMakesNoMotionAndActivationPassesRequests) {
  Bench b;
  b.Request(0.3);
  b.Tick();
  EXPECT_EQ(b.out.mode, SupervisorMode::kInactive);
  for (RigAxis a : kRigAxes) EXPECT_EQ(b.out.v_cmd_mps[a], 0.0);
  EXPECT_FALSE(b.out.motion_allowed);
  b.Activate();
  b.Tick();
  for (RigAxis a : kRigAxes) EXPECT_DOUBLE_EQ(b.out.v_cmd_mps[a], 0.3);
  EXPECT_EQ(b.out.fault, FaultCode::kNone);
  EXPECT_TRUE(b.out.motion_allowed);
}

TEST(Supervisor, ActuatorAndWalkingSpeedsAreClamped) {
  Bench b;
  b.Activate();
  b.Request(2.5);
  b.Tick();
  for (RigAxis i : kRigAxes) {
    EXPECT_DOUBLE_EQ(b.out.v_cmd_mps[i], 1.0);
    EXPECT_TRUE(b.out.clamped[i]);
  }
  EXPECT_EQ(b.out.fault, FaultCode::kNone);  // a clamp, not a fault
  EXPECT_DOUBLE_EQ(LimitWalkSpeed(b.p, 0.8), 0.5);
  EXPECT_DOUBLE_EQ(LimitWalkSpeed(b.p, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(LimitWalkSpeed(b.p, -0.2), 0.0);
  EXPECT_DOUBLE_EQ(LimitWalkSpeed(b.p, kNaN), 0.0);
}

// An axis's own speed cap (profile axes.*.limits.max_speed_mps) below the actuator's: the supervisor, the only layer
// that clamps speed, holds that axis to it, and a measured speed past it plus the margin is an overspeed.
TEST(Supervisor, AnAxisOwnSpeedCapClampsItAndBoundsItsOverspeed) {
  Bench b;
  b.p.axis[kLeftZ].max_speed_mps = 0.6;
  b.Activate();
  b.Request(0.9);
  b.Tick();
  for (RigAxis i : kRigAxes) {
    EXPECT_DOUBLE_EQ(b.out.v_cmd_mps[i], i == kLeftZ ? 0.6 : 0.9) << RigAxisName(i);
    EXPECT_EQ(b.out.clamped[i], i == kLeftZ) << RigAxisName(i);
  }
  b.Tick([](SupervisorInput& in) { in.axis[kLeftZ].v_mps = 0.6 + 0.1 - 1e-9; });
  EXPECT_EQ(b.out.fault, FaultCode::kNone);
  b.Tick([](SupervisorInput& in) { in.axis[kLeftZ].v_mps = 0.6 + 0.1 + 1e-9; });
  EXPECT_EQ(b.out.fault, FaultCode::kOverspeed);
}

TEST(Supervisor, SoftLimitsBrakeWithTheStopDeceleration) {
  const SupervisorParams p = Params();
  const AxisLimits& x = p.axis[kRightX];
  // v <= sqrt(2 a d) toward the limit; free away from it; 0 toward it at / past it.
  EXPECT_NEAR(LimitAxisCommand(p, x, 1.0, x.soft_max_m - 0.1), 1.0, 1e-12);
  EXPECT_NEAR(LimitAxisCommand(p, x, 1.0, x.soft_max_m - 0.01), std::sqrt(2 * 5.0 * 0.01), 1e-12);
  EXPECT_EQ(LimitAxisCommand(p, x, 1.0, x.soft_max_m + 0.01), 0.0);
  EXPECT_DOUBLE_EQ(LimitAxisCommand(p, x, -0.7, x.soft_max_m + 0.01), -0.7);
  EXPECT_NEAR(LimitAxisCommand(p, x, -1.0, x.soft_min_m + 0.004), -std::sqrt(2 * 5.0 * 0.004), 1e-12);
  // Closed loop: every axis driven at full speed toward its upper limit stops at (not past) the soft limit, and
  // the deceleration it needs never exceeds the stop deceleration.
  Bench b;
  b.Activate();
  b.Request(1.0);
  PerRigAxis<double> prev{};
  for (int k = 0; k < 2000; ++k) {
    b.Tick();
    for (RigAxis i : kRigAxes) {
      // sqrt(2 a d) sampled at T can overshoot by less than 2 a T^2 = 10 um on an ideal axis.
      ASSERT_LE(b.in.axis[i].x_m, b.p.axis[i].soft_max_m + 1e-5);
      if (prev[i] > 0.05) {
        ASSERT_GE(b.out.v_cmd_mps[i] - prev[i], -b.p.stop_decel_mps2 * kT * 1.5) << k;
      }
      prev[i] = b.out.v_cmd_mps[i];
    }
  }
  for (RigAxis i : kRigAxes) EXPECT_NEAR(b.in.axis[i].x_m, b.p.axis[i].soft_max_m, 2e-3);
  EXPECT_EQ(b.out.fault, FaultCode::kNone);
}

// Trips one rule from the active mode; checks the code, the latch and the safe stop.
void ExpectTrip(const char* what, FaultCode code, const std::function<void(SupervisorInput&)>& cause,
                const std::function<void(Bench&)>& setup = nullptr) {
  SCOPED_TRACE(what);
  Bench b;
  if (setup) setup(b);
  b.Activate();
  b.Request(0.2);
  for (int k = 0; k < 50; ++k) b.Tick();
  ASSERT_EQ(b.out.fault, FaultCode::kNone);
  b.Tick(cause);
  EXPECT_EQ(b.out.fault, code) << FaultName(b.out.fault);
  EXPECT_TRUE(b.out.present_mask & FaultBit(code));
  EXPECT_EQ(b.out.mode, SupervisorMode::kStopping);
  EXPECT_FALSE(b.out.motion_allowed);
}

TEST(Supervisor, EveryRuleTrips) {
  ExpectTrip("estop button", FaultCode::kEstopPressed, [](SupervisorInput& in) { in.estop_pressed = true; });
  ExpectTrip("heartbeat lost", FaultCode::kEstopHeartbeatLost,
             [](SupervisorInput& in) { in.estop_heartbeat_t_s = in.t_s - 0.2 - 1e-6; });
  ExpectTrip("heartbeat never", FaultCode::kEstopHeartbeatLost,
             [](SupervisorInput& in) { in.estop_heartbeat_t_s = kNaN; });
  for (RigAxis i : kRigAxes) {
    ExpectTrip("limit min", FaultCode::kLimitSwitch, [i](SupervisorInput& in) { in.axis[i].limit_min = true; });
    ExpectTrip("limit max", FaultCode::kLimitSwitch, [i](SupervisorInput& in) { in.axis[i].limit_max = true; });
    ExpectTrip("drive", FaultCode::kDriveFault,
               [i](SupervisorInput& in) { in.axis[i].drive = {HealthLevel::kFault, 0x8611, "following_error"}; });
    ExpectTrip("overspeed", FaultCode::kOverspeed, [i](SupervisorInput& in) { in.axis[i].v_mps = -1.11; });
    ExpectTrip("position", FaultCode::kOutOfWorkspace,
               [i](SupervisorInput& in) { in.axis[i].x_m = (i.axis == Axis::kZ ? 0.5 : 0.5) + 0.0051; });
    ExpectTrip("NaN position", FaultCode::kMeasurementInvalid, [i](SupervisorInput& in) { in.axis[i].x_m = kNaN; });
    ExpectTrip("NaN velocity", FaultCode::kMeasurementInvalid, [i](SupervisorInput& in) { in.axis[i].v_mps = kNaN; });
    ExpectTrip("NaN command", FaultCode::kCommandInvalid,
               [i](SupervisorInput& in) { in.axis[i].v_request_mps = kNaN; });
  }
  for (Foot f : kFeet) {
    ExpectTrip("stale sensor", FaultCode::kSensorStale,
               [f](SupervisorInput& in) { in.sensor[f].t_s = in.t_s - 0.0051; });
    ExpectTrip("NaN force", FaultCode::kSensorInvalid, [f](SupervisorInput& in) { in.sensor[f].force_x_N = kNaN; });
    ExpectTrip("inf force", FaultCode::kSensorInvalid,
               [f](SupervisorInput& in) { in.sensor[f].force_z_N = -std::numeric_limits<double>::infinity(); });
    ExpectTrip("force range", FaultCode::kSensorOutOfRange,
               [f](SupervisorInput& in) { in.sensor[f].force_z_N = -2000.5; });
  }
  ExpectTrip("time backwards", FaultCode::kBadTime, [](SupervisorInput& in) { in.t_s -= 0.002; });
  ExpectTrip("time NaN", FaultCode::kBadTime, [](SupervisorInput& in) { in.t_s = kNaN; });
  ExpectTrip("backend I/O fault", FaultCode::kIoFault,
             [](SupervisorInput& in) { in.io = {HealthLevel::kFault, 1, "bus_off"}; });
  for (Foot f : kFeet) {
    ExpectTrip("sensor's own fault", FaultCode::kSensorFault,
               [f](SupervisorInput& in) { in.sensor[f].health = {HealthLevel::kFault, 27, "ati_supply_low"}; });
  }
  ExpectTrip("VR heartbeat lost", FaultCode::kVrLinkLost,
             [](SupervisorInput& in) { in.vr_heartbeat_t_s = in.t_s - 0.3 - 1e-6; });
  // Command timeout: the step before the fault was 11 ms earlier.
  {
    Bench b;
    b.Activate();
    b.Tick();
    b.t += 0.011 - kT;
    b.Tick();
    EXPECT_EQ(b.out.fault, FaultCode::kCommandTimeout);
    EXPECT_EQ(b.out.mode, SupervisorMode::kStopping);
  }
}

TEST(Supervisor, ThresholdsAreNotTrippedJustInsideThem) {
  Bench b;
  b.Activate();
  for (int k = 0; k < 10; ++k) {
    b.Tick([](SupervisorInput& in) {
      in.estop_heartbeat_t_s = in.t_s - 0.2 + 1e-9;  // 2 periods exactly is not "more than 2"
      in.sensor[Foot::kRight].t_s = in.t_s - 0.005 + 1e-9;
      in.sensor[Foot::kLeft].force_z_N = -1999.9;
      in.axis[kRightX].v_mps = 1.09;  // inside the 0.1 m/s overshoot margin
      in.axis[kRightZ].x_m = 0.5 + 0.0049;
      in.vr_heartbeat_t_s = in.t_s - 0.29;  // with the 10 ms gap below: 0.3 s - 1e-9, inside the VR timeout
    });
  }
  b.t += 0.01 - kT - 1e-9;  // a 10 ms gap is not a timeout
  b.Tick();
  EXPECT_EQ(b.out.fault, FaultCode::kNone) << FaultName(FirstFault(b.out.present_mask));
  EXPECT_EQ(b.out.mode, SupervisorMode::kActive);
}

TEST(Supervisor, SafeStopRampsEveryAxisToRestThenHolds) {
  Bench b;
  b.Activate();
  PerRigAxis<double> req{};
  req[kRightX] = 0.8;
  req[kRightZ] = -0.5;  // going down
  req[kLeftX] = -0.3;
  req[kLeftZ] = 0.9;
  for (int k = 0; k < 20; ++k) {
    for (RigAxis i : kRigAxes) b.in.axis[i].v_request_mps = req[i];
    b.Tick();
  }
  for (RigAxis i : kRigAxes) b.in.axis[i].x_m = i.axis == Axis::kZ ? 0.25 : 0.0;  // far from the limits
  b.Tick([](SupervisorInput& in) { in.estop_pressed = true; });
  ASSERT_EQ(b.out.mode, SupervisorMode::kStopping);
  PerRigAxis<double> prev{};
  for (RigAxis i : kRigAxes) prev[i] = b.out.v_cmd_mps[i];
  for (RigAxis i : kRigAxes) EXPECT_NEAR(prev[i], req[i] - std::copysign(5.0 * kT, req[i]), 1e-12);
  int steps = 1;
  while (b.out.mode == SupervisorMode::kStopping && steps < 1000) {
    b.Tick();  // the button stays pressed: the stop completes and holds all the same
    ++steps;
    for (RigAxis i : kRigAxes) {
      const double v = b.out.v_cmd_mps[i];
      ASSERT_LE(std::fabs(v - prev[i]), 5.0 * kT + 1e-12);  // the stop ramp
      ASSERT_LE(std::fabs(v), std::fabs(prev[i]) + 1e-15);  // toward rest, never past it
      ASSERT_GE(v * req[i], 0.0);                            // no reversal: Z going down stops, does not drop
      prev[i] = v;
    }
  }
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  EXPECT_NEAR(steps * kT, 0.9 / 5.0, 0.003);  // the fastest axis, 0.9 m/s at 5 m/s^2
  // Held: velocity 0 on every axis (Z holds the user) for as long as nobody resets, whatever is requested.
  b.Request(0.5);
  for (int k = 0; k < 5000; ++k) {
    b.Tick();
    for (RigAxis a : kRigAxes) ASSERT_EQ(b.out.v_cmd_mps[a], 0.0);
  }
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  EXPECT_EQ(b.out.fault, FaultCode::kEstopPressed);
}

TEST(Supervisor, FaultsLatchTheFirstIsKeptAndResetNeedsTheCauseGone) {
  Bench b;
  b.Activate();
  b.Tick([](SupervisorInput& in) { in.estop_pressed = true; });
  b.in.estop_pressed = false;  // released at once (Tick's mutations stick to the input)
  // A second cause later: the reason stays the first, the mask has both.
  for (int k = 0; k < 300; ++k) b.Tick([](SupervisorInput& in) { in.axis[kLeftX].limit_max = true; });
  EXPECT_EQ(b.out.fault, FaultCode::kEstopPressed);
  EXPECT_TRUE(b.out.latched_mask & FaultBit(FaultCode::kLimitSwitch));
  EXPECT_TRUE(b.out.latched_mask & FaultBit(FaultCode::kEstopPressed));
  ASSERT_EQ(b.out.mode, SupervisorMode::kHeld);
  // Reset while the limit switch is still pressed: refused.
  b.in.reset_request = true;
  b.Tick([](SupervisorInput& in) { in.axis[kLeftX].limit_max = true; });
  EXPECT_TRUE(b.out.reset_refused);
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  EXPECT_EQ(b.out.fault, FaultCode::kEstopPressed);
  // The cause gone but no reset: still latched.
  b.in.axis[kLeftX].limit_max = false;  // (Tick's mutations stick to the input)
  for (int k = 0; k < 100; ++k) b.Tick();
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  EXPECT_EQ(b.out.fault, FaultCode::kEstopPressed);
  // Activation does not bypass the latch.
  b.in.activate_request = true;
  b.Tick();
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  // Reset now: inactive, cleared; motion only after an explicit activate.
  b.in.reset_request = true;
  b.Tick();
  EXPECT_EQ(b.out.mode, SupervisorMode::kInactive);
  EXPECT_EQ(b.out.fault, FaultCode::kNone);
  EXPECT_EQ(b.out.latched_mask, 0u);
  b.Request(0.1);
  b.Tick();
  for (RigAxis a : kRigAxes) EXPECT_EQ(b.out.v_cmd_mps[a], 0.0);
  b.Activate();
  b.Tick();
  for (RigAxis a : kRigAxes) EXPECT_DOUBLE_EQ(b.out.v_cmd_mps[a], 0.1);
}

TEST(Supervisor, AFaultWhileInactiveLatchesToo) {
  Bench b;
  b.Tick([](SupervisorInput& in) { in.sensor[Foot::kLeft].force_x_N = kNaN; });
  EXPECT_EQ(b.out.fault, FaultCode::kSensorInvalid);
  b.Tick();  // (Tick rewrites the forces: the NaN is gone, the latch stays)
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);  // nothing was moving: at rest at once
  b.in.activate_request = true;
  b.Tick();
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
}

TEST(Supervisor, StoppingWaitsForTheAxesToSettleOrForTheSettleTimeout) {
  // A faulted drive keeps reporting 0.05 m/s (above rest_speed_mps) after the commands reached 0: held comes
  // settle_timeout_s (0.5 s) after the commands reached 0, not before.
  Bench b;
  b.Activate();
  b.Request(0.2);
  for (int k = 0; k < 20; ++k) b.Tick();
  auto coasting = [](SupervisorInput& in) {
    in.axis[kRightX].drive = {HealthLevel::kFault, 0, ""};
    in.axis[kRightX].v_mps = 0.05;
  };
  b.Tick(coasting);
  ASSERT_EQ(b.out.fault, FaultCode::kDriveFault);
  int k = 0;
  while (b.out.v_cmd_mps[kRightX] != 0.0 && k < 1000) {
    b.Tick(coasting);
    ++k;
  }
  EXPECT_NEAR(k * kT, 0.2 / 5.0, 2e-3);
  for (int j = 0; j < 480; ++j) b.Tick(coasting);
  EXPECT_EQ(b.out.mode, SupervisorMode::kStopping);
  for (int j = 0; j < 40; ++j) b.Tick(coasting);
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
}

// A stop request: the same safe stop (ramp, hold), its cause named, no fault latched; a reset is accepted at once.
TEST(SupervisorStop, ARequestRampsHoldsAndNamesItsCause) {
  Bench b;
  b.Activate();
  b.Request(0.4);
  for (int k = 0; k < 50; ++k) b.Tick();
  b.Tick([](SupervisorInput& in) { in.stop_request = StopCause::kOperator; });
  EXPECT_EQ(b.out.mode, SupervisorMode::kStopping);
  EXPECT_EQ(b.out.stop_cause, StopCause::kOperator);
  EXPECT_EQ(b.out.fault, FaultCode::kNone);
  EXPECT_GT(std::fabs(b.out.v_cmd_mps[kRightX]), 0.3);  // a ramp, not a jump to 0
  b.in.stop_request = StopCause::kNone;
  for (int k = 0; k < 300 && b.out.mode != SupervisorMode::kHeld; ++k) b.Tick();
  ASSERT_EQ(b.out.mode, SupervisorMode::kHeld);
  EXPECT_EQ(b.out.stop_cause, StopCause::kOperator);
  EXPECT_EQ(b.out.latched_mask, 0u);
  b.in.reset_request = true;
  b.Tick();
  EXPECT_EQ(b.out.mode, SupervisorMode::kInactive);
  EXPECT_EQ(b.out.stop_cause, StopCause::kNone);
}

TEST(SupervisorStop, AFaultInTheSameStepIsTheCause) {
  Bench b;
  b.Activate();
  for (int k = 0; k < 50; ++k) b.Tick();
  b.Tick([](SupervisorInput& in) {
    in.stop_request = StopCause::kEndOfRun;
    in.estop_pressed = true;
  });
  EXPECT_EQ(b.out.stop_cause, StopCause::kFault);
  EXPECT_EQ(b.out.fault, FaultCode::kEstopPressed);
  EXPECT_STREQ(b.out.cause_name, "estop_pressed");
}

// Devices report health; the supervisor judges: a warning is surfaced and never stops, a fault stops with the
// device's cause named.
TEST(SupervisorHealth, WarningsAreSurfacedAndNeverStop) {
  Bench b;
  b.Activate();
  b.Request(0.2);
  for (int k = 0; k < 500; ++k) {
    b.Tick([](SupervisorInput& in) {
      in.sensor[Foot::kLeft].health = {HealthLevel::kWarning, 22, "ati_watchdog_reset"};
      in.io = {HealthLevel::kWarning, 1, "bus_error_passive"};
    });
  }
  EXPECT_EQ(b.out.mode, SupervisorMode::kActive);
  EXPECT_EQ(b.out.fault, FaultCode::kNone);
  EXPECT_EQ(b.out.warning.level, HealthLevel::kWarning);
  EXPECT_STREQ(b.out.warning.cause_name, "bus_error_passive");
}

TEST(SupervisorHealth, ADeviceFaultNamesTheDevicesCause) {
  Bench b;
  b.Activate();
  for (int k = 0; k < 50; ++k) b.Tick();
  b.Tick([](SupervisorInput& in) { in.sensor[Foot::kRight].health = {HealthLevel::kFault, 29, "ati_eeprom_failure"}; });
  EXPECT_EQ(b.out.fault, FaultCode::kSensorFault);
  EXPECT_EQ(b.out.stop_cause, StopCause::kFault);
  EXPECT_STREQ(b.out.cause_name, "ati_eeprom_failure");
  // Latched: the named cause stays after the device recovers.
  for (int k = 0; k < 10; ++k) b.Tick();
  EXPECT_STREQ(b.out.cause_name, "ati_eeprom_failure");
}

// A drive's fault names its cause (the CAN backend: the EMCY code's name) in the stop; a warning never stops.
TEST(SupervisorHealth, ADriveFaultStopsTheRigWithTheDrivesNamedCause) {
  Bench b;
  b.Activate();
  for (int k = 0; k < 50; ++k) b.Tick([](SupervisorInput& in) { in.axis[kLeftZ].drive = {HealthLevel::kWarning, 1, "w"}; });
  EXPECT_EQ(b.out.mode, SupervisorMode::kActive);
  EXPECT_STREQ(b.out.warning.cause_name, "w");
  b.Tick([](SupervisorInput& in) { in.axis[kLeftZ].drive = {HealthLevel::kFault, 0x7121, "motor_blocked"}; });
  EXPECT_EQ(b.out.fault, FaultCode::kDriveFault);
  EXPECT_EQ(b.out.stop_cause, StopCause::kFault);
  EXPECT_EQ(b.out.mode, SupervisorMode::kStopping);
  EXPECT_STREQ(b.out.cause_name, "motor_blocked");
  for (int k = 0; k < 10; ++k) b.Tick();
  EXPECT_STREQ(b.out.cause_name, "motor_blocked") << "latched";
}

// The drive's Fault state seen a frame before its EMCY: the stop is first named by the state, then by the code.
TEST(SupervisorHealth, ADriveCauseCodeThatComesAfterItsFaultStateNamesTheStop) {
  Bench b;
  b.Activate();
  for (int k = 0; k < 50; ++k) b.Tick();
  b.Tick([](SupervisorInput& in) { in.axis[kRightX].drive = {HealthLevel::kFault, 0, "drive_fault_state"}; });
  EXPECT_STREQ(b.out.cause_name, "drive_fault_state");
  b.Tick([](SupervisorInput& in) { in.axis[kRightX].drive = {HealthLevel::kFault, 0x8611, "following_error"}; });
  EXPECT_STREQ(b.out.cause_name, "following_error");
  b.Tick([](SupervisorInput& in) { in.axis[kLeftX].drive = {HealthLevel::kFault, 0x7121, "motor_blocked"}; });
  EXPECT_STREQ(b.out.cause_name, "following_error") << "the first named cause stays";
}

// Found by the random fault schedules (design/sim/fault_schedule.hpp): an encoder that reports a position beyond
// the hard limit while its axis moves toward it made the stop's soft-limit law step the command to 0 at once.
// Such a position trips kOutOfWorkspace and cannot place the braking curve: the axis ramps like the others.
TEST(Supervisor, APositionBeyondTheHardLimitStopsByTheRampNotByAStep) {
  Bench b;
  b.Activate();
  for (int k = 0; k < 100; ++k) {
    b.in.axis[kRightX].v_request_mps = -0.45;
    b.in.axis[kRightX].x_m = 0.0;  // well inside, moving toward the min limit
    b.Tick();
  }
  ASSERT_NEAR(b.out.v_cmd_mps[kRightX], -0.45, 1e-12);
  b.Tick([](SupervisorInput& in) { in.axis[kRightX].x_m = -0.52; });  // 2 cm beyond hard_min (-0.5)
  EXPECT_EQ(b.out.mode, SupervisorMode::kStopping);
  EXPECT_EQ(b.out.fault, FaultCode::kOutOfWorkspace);
  EXPECT_NEAR(b.out.v_cmd_mps[kRightX], -0.45 + 5.0 * kT, 1e-12) << "one ramp step, not a step to 0";
  for (int k = 0; k < 10; ++k) b.Tick([](SupervisorInput& in) { in.axis[kRightX].x_m = -0.52; });
  EXPECT_NEAR(b.out.v_cmd_mps[kRightX], -0.45 + 11 * 5.0 * kT, 1e-12);
  // Inside the hard limits the soft-limit law still brakes the stop: 1 mm inside the soft limit it allows
  // sqrt(2 a d) = 0.1 m/s.
  b.Tick([](SupervisorInput& in) { in.axis[kRightX].x_m = -0.479; });
  EXPECT_NEAR(b.out.v_cmd_mps[kRightX], -std::sqrt(2 * 5.0 * 0.001), 1e-12);
}

// Limit-switch recovery: a bench whose right X axis has run onto its max switch (0.5 m) and is held with only
// kLimitSwitch latched; the switch is open below 0.498 m (it closes 2 mm before the end stop).
struct JogBench : Bench {
  JogBench() {
    Activate();
    in.axis[kRightX].x_m = 0.499;
    in.axis[kRightX].limit_max = true;
    Tick();
    EXPECT_EQ(out.fault, FaultCode::kLimitSwitch);
    for (int k = 0; k < 2000 && out.mode != SupervisorMode::kHeld; ++k) Tick();
    EXPECT_EQ(out.mode, SupervisorMode::kHeld);
  }
  // One step with the switch following the position: without a jog request, or with one for `axis` at jog_v.
  SupervisorOutput Step() { return Jog(false, kRightX, 0.0); }
  SupervisorOutput Step(RigAxis axis, double jog_v) { return Jog(true, axis, jog_v); }
  SupervisorOutput Jog(bool request, RigAxis axis, double jog_v) {
    in.jog_request = request;
    in.jog_axis = axis;
    in.jog_v_mps = jog_v;
    in.axis[kRightX].limit_max = in.axis[kRightX].x_m >= 0.498;
    Tick();
    in.jog_request = false;
    return out;
  }
};

TEST(SupervisorJog, AJogAwayFromThePressedSwitchRunsCappedEndsPastTheReleaseAndAllowsTheReset) {
  JogBench b;
  b.in.reset_request = true;
  b.Tick();
  ASSERT_TRUE(b.out.reset_refused) << "the switch is still pressed";
  b.Step(kRightX, -0.5);  // away from the max switch, asking for far more than the jog speed
  ASSERT_EQ(b.out.mode, SupervisorMode::kJogging);
  EXPECT_FALSE(b.out.jog_refused);
  EXPECT_EQ(b.out.fault, FaultCode::kLimitSwitch) << "the fault stays latched through the jog";
  double max_speed = 0, release_x = 0, prev = b.out.v_cmd_mps[kRightX];
  EXPECT_NEAR(prev, -5.0 * kT, 1e-12) << "the jog starts with one ramp step";
  bool released = false;
  int k = 0;
  for (; k < 5000 && b.out.mode == SupervisorMode::kJogging; ++k) {
    b.Step();
    const double v = b.out.v_cmd_mps[kRightX];
    max_speed = std::max(max_speed, std::fabs(v));
    EXPECT_LE(v, 0.0) << "only away from the switch";
    EXPECT_LE(std::fabs(v - prev), 5.0 * kT + 1e-12) << "ramped";
    prev = v;
    for (RigAxis i : kRigAxes) {
      if (i != kRightX) {
        EXPECT_EQ(b.out.v_cmd_mps[i], 0.0) << "the other axes hold";
      }
    }
    if (!released && !b.in.axis[kRightX].limit_max) {
      released = true;
      release_x = b.in.axis[kRightX].x_m;
    }
  }
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  EXPECT_NEAR(max_speed, b.p.jog_speed_mps, 1e-12) << "capped at the jog speed";
  ASSERT_TRUE(released);
  const double past = release_x - b.in.axis[kRightX].x_m;  // how far past the release point it stopped
  EXPECT_GE(past, b.p.jog_margin_m);
  // It stops within one ramp of the margin: v^2 / (2 a) + one period at the jog speed.
  EXPECT_LE(past, b.p.jog_margin_m + b.p.jog_speed_mps * b.p.jog_speed_mps / 10.0 + 2 * b.p.jog_speed_mps * kT);
  EXPECT_EQ(b.out.v_cmd_mps[kRightX], 0.0);
  b.in.reset_request = true;
  b.Tick();
  EXPECT_FALSE(b.out.reset_refused);
  EXPECT_EQ(b.out.mode, SupervisorMode::kInactive) << "the cause is gone: the reset is accepted";
}

TEST(SupervisorJog, TowardTheSwitchAnotherAxisAndNonFiniteRequestsAreRefused) {
  JogBench b;
  for (const auto& [axis, v] : {std::pair<RigAxis, double>{kRightX, 0.01}, {kRightX, 0.0}, {kRightX, kNaN},
                                {kRightZ, 0.01}, {kRightZ, -0.01}}) {
    b.Step(axis, v);
    EXPECT_TRUE(b.out.jog_refused) << RigAxisName(axis) << " v " << v;
    EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
    for (RigAxis a : kRigAxes) EXPECT_EQ(b.out.v_cmd_mps[a], 0.0);
  }
}

TEST(SupervisorJog, RefusedInAnyOtherFaultStateOrMode) {
  {  // another fault latched beside the limit switch (the E-stop was pressed, and released since)
    JogBench b;
    b.Tick([](SupervisorInput& in) { in.estop_pressed = true; });
    b.in.estop_pressed = false;
    b.Tick();
    ASSERT_EQ(b.out.present_mask, FaultBit(FaultCode::kLimitSwitch)) << "only the switch is present now";
    b.Step(kRightX, -0.01);
    EXPECT_TRUE(b.out.jog_refused);
    EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  }
  {  // another cause present now
    JogBench b;
    b.in.axis[kLeftX].drive = {HealthLevel::kFault, 0, ""};
    b.Step(kRightX, -0.01);
    EXPECT_TRUE(b.out.jog_refused);
    EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  }
  {  // active, not held
    Bench b;
    b.Activate();
    b.in.jog_request = true;
    b.in.jog_axis = kRightX;
    b.in.jog_v_mps = -0.01;
    b.Tick();
    EXPECT_TRUE(b.out.jog_refused);
    EXPECT_EQ(b.out.mode, SupervisorMode::kActive);
  }
}

TEST(SupervisorJog, AnotherCauseOrAStopDuringTheJogStartsTheSafeStop) {
  for (int variant = 0; variant < 2; ++variant) {
    JogBench b;
    b.Step(kRightX, -0.02);
    for (int k = 0; k < 30; ++k) b.Step();
    ASSERT_EQ(b.out.mode, SupervisorMode::kJogging);
    const double v0 = b.out.v_cmd_mps[kRightX];
    ASSERT_LT(v0, 0.0);
    if (variant == 0) b.in.estop_pressed = true; else b.in.stop_request = StopCause::kOperator;
    b.Step();
    b.in.stop_request = StopCause::kNone;
    EXPECT_EQ(b.out.mode, SupervisorMode::kStopping) << variant;
    EXPECT_NEAR(b.out.v_cmd_mps[kRightX], std::min(0.0, v0 + 5.0 * kT), 1e-12) << "ramps down from the jog speed";
    for (int k = 0; k < 1000 && b.out.mode == SupervisorMode::kStopping; ++k) b.Step();
    EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  }
}

TEST(SupervisorJog, AStuckSwitchEndsTheJogAfterItsTravelCap) {
  JogBench b;
  b.Step(kRightX, -0.02);
  for (int k = 0; k < 20000 && b.out.mode == SupervisorMode::kJogging; ++k) {
    b.in.axis[kRightX].limit_max = true;  // never opens
    b.Tick();
  }
  EXPECT_EQ(b.out.mode, SupervisorMode::kHeld);
  EXPECT_NEAR(0.499 - b.in.axis[kRightX].x_m, b.p.jog_max_travel_m, 0.001);
  b.in.reset_request = true;
  b.Tick();
  EXPECT_TRUE(b.out.reset_refused) << "still pressed";
}

}  // namespace
}  // namespace forcebot::control
