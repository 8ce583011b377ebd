// End-to-end safety: the real controller (RigController) at 1 kHz against the simulated rig with the
// virtual user walking subject01 at 0.4 m/s. Each rule is tripped mid-walk by a fault injected into the
// simulation; the run must then show the supervisor's safe stop as a person strapped in needs it:
// the commands ramp to rest (never faster than the stop deceleration), every axis comes to rest and is
// held, Z does not drop (it goes down no further than the stop's own braking distance and lag plus 2 mm), the drives are
// never disabled, the reason is named and latched, and a reset is refused while the cause is present.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "control/core/controller.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_controller.hpp"
#include "design/mocap/trial.hpp"
#include "design/sim/sim_rig.hpp"
#include "design/sim/user_motion.hpp"

namespace {

using forcebot::control::FaultCode;
using forcebot::control::SupervisorMode;
namespace runtime = forcebot::runtime;
namespace sim = forcebot::sim;

const std::string kRoot = FORCEBOT_SOURCE_DIR;

struct Setup {
  forcebot::profile::RigProfile profile = forcebot::profile::LoadProfileOrThrow(kRoot + "/data/rig/forcebot.yaml");
  sim::UserMotion motion;
  Setup() {
    forcebot::mocap::TrialOptions o;
    o.markers_path = kRoot + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
    o.grf_path = kRoot + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
    motion = sim::UserMotionFromTrial(forcebot::mocap::LoadTrial(o));
  }
};

const Setup& Shared() {
  static const Setup s;
  return s;
}

struct Trace {
  FaultCode fault = FaultCode::kNone;
  double t_fault_s = -1;        // first cycle with a latched fault
  double t_held_s = -1;         // first cycle in kHeld
  double max_cmd_rate_mps2 = 0; // largest |dv_cmd/dt| while stopping
  double z_at_fault_m[2] = {0, 0};
  double vz_at_fault_mps[2] = {0, 0};
  double z_min_after_m[2] = {1e9, 1e9};
  double max_speed_held_mps = 0;
  double held_pos_m[4] = {0, 0, 0, 0};  // axis positions when the hold began
  double max_drift_held_m = 0;          // largest excursion from them while held
  bool ever_disabled = false;
  bool reset_refused_while_present = false;
  SupervisorMode final_mode = SupervisorMode::kInactive;
};

// Runs 4 s of walking; at t_inject the fault is injected; at t_reset a reset is requested (cause still present).
Trace RunWithFault(const std::function<void(sim::SimRig&)>& inject, double t_inject_s = 2.0) {
  const Setup& s = Shared();
  sim::SimOptions so;
  so.time_scale = 2.8;
  sim::SimRig rig(s.profile, s.motion, so);
  std::string error;
  EXPECT_TRUE(rig.Start(error)) << error;
  forcebot::control::ControllerParams params = forcebot::control::ParamsFromProfile(s.profile);
  params.speed.fixed_speed_mps = s.motion.walking_speed_mps / so.time_scale;
  runtime::RigController controller(params, 0.0);
  controller.RequestActivate();
  Trace tr;
  double prev_cmd[4] = {0, 0, 0, 0};
  bool injected = false, reset_asked = false;
  runtime::LoopOptions lo;
  lo.period_s = s.profile.control.period_s;
  lo.duration_s = 4.5;
  auto timer = std::make_unique<runtime::StepTimer>();
  runtime::RunLoop(
      rig,
      [&](double t, const runtime::RigReadings& readings, runtime::RigCommands& commands) {
        if (!injected && t >= t_inject_s) {
          inject(rig);
          injected = true;
        }
        if (tr.t_held_s > 0 && !reset_asked && t > tr.t_held_s + 0.2) {
          controller.RequestReset();
          reset_asked = true;
        }
        controller.Cycle(t, readings, commands);
        const auto& out = controller.output();
        for (const auto& a : commands.axis) tr.ever_disabled |= !a.enable;
        if (out.fault != FaultCode::kNone && tr.t_fault_s < 0) {
          tr.t_fault_s = t;
          tr.fault = out.fault;
          for (int f = 0; f < 2; ++f) {
            tr.z_at_fault_m[f] = readings.foot[f].z.position_m;
            tr.vz_at_fault_mps[f] = readings.foot[f].z.velocity_mps;
          }
        }
        if (tr.t_fault_s >= 0) {
          for (int f = 0; f < 2; ++f) tr.z_min_after_m[f] = std::min(tr.z_min_after_m[f], readings.foot[f].z.position_m);
          for (int i = 0; i < 4; ++i) {
            const double v = commands.axis[i].velocity_mps;
            if (out.mode == SupervisorMode::kStopping)
              tr.max_cmd_rate_mps2 = std::max(tr.max_cmd_rate_mps2, std::abs(v - prev_cmd[i]) / lo.period_s);
          }
        }
        if (out.mode == SupervisorMode::kHeld) {
          if (tr.t_held_s < 0) {
            tr.t_held_s = t;
            for (int f = 0; f < 2; ++f) {
              tr.held_pos_m[2 * f] = readings.foot[f].x.position_m;
              tr.held_pos_m[2 * f + 1] = readings.foot[f].z.position_m;
            }
          }
          for (int f = 0; f < 2; ++f)
            tr.max_drift_held_m = std::max({tr.max_drift_held_m,
                                            std::abs(readings.foot[f].x.position_m - tr.held_pos_m[2 * f]),
                                            std::abs(readings.foot[f].z.position_m - tr.held_pos_m[2 * f + 1])});
          for (int i = 0; i < 4; ++i) EXPECT_EQ(commands.axis[i].velocity_mps, 0.0);
          if (t > tr.t_held_s + 0.1)
            for (int f = 0; f < 2; ++f)
              tr.max_speed_held_mps = std::max({tr.max_speed_held_mps, std::abs(readings.foot[f].x.velocity_mps),
                                                std::abs(readings.foot[f].z.velocity_mps)});
        }
        if (reset_asked && out.mode == SupervisorMode::kHeld) tr.reset_refused_while_present = true;
        for (int i = 0; i < 4; ++i) prev_cmd[i] = commands.axis[i].velocity_mps;
        tr.final_mode = out.mode;
        return true;
      },
      lo, *timer);
  return tr;
}

// Z may go down after the fault only as far as the stop itself takes it: a platform moving down at v when
// the fault is seen brakes over v^2 / (2 a_stop), and the drive follows the ramp one velocity-loop lag and
// dead time late (v (tau + delay + one period)). Beyond that 2 mm are allowed: the held servo yields a little
// under the user's changing load (a velocity loop holds position only through its own lag). Anything more is a drop.
void ExpectZHeld(const Trace& tr, int f, const std::string& what) {
  const auto& p = Shared().profile;
  const double v_down = std::max(0.0, -tr.vz_at_fault_mps[f]);
  const double lag_s = p.z.velocity_loop.tau_s + p.z.velocity_loop.delay_s + p.control.period_s;
  const double allowed_m = v_down * v_down / (2 * p.safety.stop_decel_mps2) + v_down * lag_s + 0.002;
  const double drop_m = tr.z_at_fault_m[f] - tr.z_min_after_m[f];
  EXPECT_LT(drop_m, allowed_m) << what << ": Z dropped on foot " << f << " by " << drop_m * 1e3 << " mm (v down "
                               << v_down << " m/s at the fault, allowed " << allowed_m * 1e3 << " mm)";
}

void ExpectSafeStop(const Trace& tr, FaultCode expected, const std::string& what) {
  const auto& p = Shared().profile;
  EXPECT_EQ(tr.fault, expected) << what << ": " << forcebot::control::FaultName(tr.fault);
  ASSERT_GE(tr.t_fault_s, 2.0) << what << ": no fault before the injection";
  EXPECT_LT(tr.t_fault_s, 2.3) << what << ": the fault was seen late";
  ASSERT_GT(tr.t_held_s, 0) << what << ": never reached held";
  EXPECT_LT(tr.t_held_s - tr.t_fault_s, 1.0 / p.safety.stop_decel_mps2 + 0.6) << what;
  EXPECT_LE(tr.max_cmd_rate_mps2, p.safety.stop_decel_mps2 * 1.001 + 1e-9) << what << ": the stop ramp is too steep";
  // Held: the drives hold 0 velocity against the user, who keeps moving the free leg (the virtual user
  // goes on replaying the trial): the platforms may give a little, but stay put within a centimetre.
  EXPECT_LT(tr.max_speed_held_mps, 0.05) << what << ": not at rest while held";
  EXPECT_LT(tr.max_drift_held_m, 0.01) << what << ": the hold drifted";
  for (int f = 0; f < 2; ++f) ExpectZHeld(tr, f, what);
  EXPECT_FALSE(tr.ever_disabled) << what << ": a drive was disabled with the user on the platform";
  EXPECT_TRUE(tr.reset_refused_while_present) << what << ": a reset was accepted while the cause is present";
  EXPECT_EQ(tr.final_mode, SupervisorMode::kHeld) << what;
}

TEST(SafetyEndToEnd, EstopHeartbeatLost) {
  ExpectSafeStop(RunWithFault([](sim::SimRig& r) { r.StopHeartbeat(); }), FaultCode::kEstopHeartbeatLost, "heartbeat");
}

TEST(SafetyEndToEnd, EstopPressed) {
  ExpectSafeStop(RunWithFault([](sim::SimRig& r) { r.PressEstop(true); }), FaultCode::kEstopPressed, "E-stop");
}

TEST(SafetyEndToEnd, ForceSensorFrozenIsStale) {
  ExpectSafeStop(RunWithFault([](sim::SimRig& r) { r.InjectSensorFault(0, sim::SensorFault::kFrozen); }),
                 FaultCode::kSensorStale, "frozen sensor");
}

TEST(SafetyEndToEnd, ForceSensorNaN) {
  ExpectSafeStop(RunWithFault([](sim::SimRig& r) { r.InjectSensorFault(1, sim::SensorFault::kNaN); }),
                 FaultCode::kSensorInvalid, "NaN sensor");
}

TEST(SafetyEndToEnd, ForceSensorStatusBit) {
  ExpectSafeStop(RunWithFault([](sim::SimRig& r) { r.SetSensorStatus(0, 0x8000); }), FaultCode::kSensorFault,
                 "sensor status");
}

TEST(SafetyEndToEnd, LimitSwitch) {
  ExpectSafeStop(RunWithFault([](sim::SimRig& r) { r.ForceLimitSwitch(0, sim::LimitSide::kMax, true); }),
                 FaultCode::kLimitSwitch, "limit switch");
}

TEST(SafetyEndToEnd, BackendIoFault) {
  ExpectSafeStop(RunWithFault([](sim::SimRig& r) { r.InjectIoFault(7, "right bus off"); }), FaultCode::kIoFault,
                 "bus off");
}

// A faulted drive gives no torque: its axis cannot be held by the controller, so this one checks the others.
TEST(SafetyEndToEnd, DriveFaultStopsTheOtherAxesAndHoldsZ) {
  const Trace tr = RunWithFault([](sim::SimRig& r) { r.InjectDriveFault(0, true); });  // right X
  EXPECT_EQ(tr.fault, FaultCode::kDriveFault);
  ASSERT_GT(tr.t_held_s, 0);
  for (int f = 0; f < 2; ++f) ExpectZHeld(tr, f, "drive fault");
  EXPECT_FALSE(tr.ever_disabled);
}

// Limit-switch recovery on the simulated rig: the right X platform starts on its max switch (1 mm before the end
// stop) with the user standing on both platforms; the rig stops and holds with the fault latched; a jog toward the
// switch is refused, one away from it runs at the jog speed until the switch has opened plus the margin, then holds;
// the reset is refused before the jog and accepted after it.
TEST(SafetyEndToEnd, LimitSwitchRecoveryJogsTheAxisOffItsSwitch) {
  const auto& prof = Shared().profile;
  sim::SimRig rig(prof);
  rig.PlacePlatform(0, prof.x.limits.max_m - 0.001, prof.workspace.ground_z_m);
  rig.PlacePlatform(1, 0.0, prof.workspace.ground_z_m);
  for (int f = 0; f < 2; ++f) rig.SetUserForce(f, 0.0, -0.5 * 80 * 9.81);  // an 80 kg user standing
  std::string error;
  ASSERT_TRUE(rig.Start(error)) << error;
  const forcebot::control::ControllerParams params = forcebot::control::ParamsFromProfile(prof);
  runtime::RigController controller(params, 0.0);
  controller.RequestActivate();
  runtime::RigReadings r{};
  runtime::RigCommands c{};
  const double T = prof.control.period_s;
  const auto run = [&](int cycles, const std::function<void(int)>& each) {
    for (int k = 0; k < cycles; ++k) {
      const double t = rig.truth().t_s + T;
      rig.Read(t, r);
      controller.Cycle(t, r, c);
      rig.Write(t, c);
      if (each) each(k);
    }
  };
  run(600, nullptr);
  ASSERT_EQ(controller.output().mode, SupervisorMode::kHeld);
  ASSERT_EQ(controller.output().fault, FaultCode::kLimitSwitch);
  ASSERT_TRUE(r.foot[0].x.limit_max);
  controller.RequestReset();
  run(1, nullptr);
  EXPECT_EQ(controller.output().mode, SupervisorMode::kHeld) << "reset refused: the switch is pressed";
  controller.RequestJog(forcebot::RigAxis{forcebot::Foot::kRight, forcebot::Axis::kX}, +0.02);  // toward the switch
  run(50, nullptr);
  EXPECT_EQ(controller.output().mode, SupervisorMode::kHeld);
  const double x0 = r.foot[0].x.position_m;
  EXPECT_NEAR(x0, prof.x.limits.max_m - 0.001, 0.001) << "did not move";
  controller.RequestJog(forcebot::RigAxis{forcebot::Foot::kRight, forcebot::Axis::kX}, -0.3);  // away, faster than the jog speed allows
  double max_v = 0, release_x = 0, z_min = 1e9;
  bool released = false, jogged = false;
  run(3000, [&](int) {
    jogged |= controller.output().mode == SupervisorMode::kJogging;
    max_v = std::max(max_v, std::abs(r.foot[0].x.velocity_mps));
    for (int f = 0; f < 2; ++f) z_min = std::min(z_min, r.foot[f].z.position_m);
    for (const auto& a : c.axis) EXPECT_TRUE(a.enable);
    if (!released && !r.foot[0].x.limit_max) {
      released = true;
      release_x = r.foot[0].x.position_m;
    }
  });
  EXPECT_TRUE(jogged);
  ASSERT_TRUE(released);
  EXPECT_EQ(controller.output().mode, SupervisorMode::kHeld);
  EXPECT_LT(max_v, params.supervisor.jog_speed_mps * 1.2) << "the jog speed, with the servo's overshoot";
  EXPECT_GE(release_x - r.foot[0].x.position_m, params.supervisor.jog_margin_m - 1e-4);
  EXPECT_LE(release_x - r.foot[0].x.position_m, params.supervisor.jog_margin_m + 0.002);
  EXPECT_GT(z_min, prof.workspace.ground_z_m - 0.002) << "Z held the user throughout";
  controller.RequestReset();
  run(1, nullptr);
  EXPECT_EQ(controller.output().mode, SupervisorMode::kInactive) << "the cause is gone: the reset is accepted";
}

}  // namespace
