// Unit tests of the fault-schedule generator, the property checker and the ideal-gantry rig, on the paper's
// profile built in code and a synthetic gait (no files). The end-to-end run on the shipped trials is
// tests/fault_schedule_e2e_test.cpp.
#include "design/sim/fault_schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "control/runtime/rig_controller.hpp"
#include "design/sim/ideal_rig.hpp"
#include "design/sim/test_fixtures.hpp"

namespace forcebot::sim {
namespace {

using control::FaultCode;
using control::SupervisorMode;

std::vector<UserMotion> Trials() { return {testing::MakeSyntheticGait(testing::SyntheticGait{})}; }

TEST(FaultSchedule, GeneratorIsReproducibleAndInsideItsSpace) {
  const profile::RigProfile p = testing::PaperProfile();
  const ScheduleSpace sp = SpaceFromProfile(p, Trials(), false);
  std::set<FaultKind> kinds;
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    const FaultSchedule a = GenerateSchedule(sp, seed), b = GenerateSchedule(sp, seed);
    ASSERT_EQ(Describe(a, {"t"}), Describe(b, {"t"}));
    EXPECT_GE(a.user.mass_kg, 50.0);
    EXPECT_LE(a.user.mass_kg, 120.0);
    EXPECT_GE(a.user.leg_stiffness_N_per_m, p.user.leg_stiffness_min_N_per_m);
    EXPECT_LE(a.user.leg_stiffness_N_per_m, p.user.leg_stiffness_max_N_per_m);
    EXPECT_GE(a.user.leg_damping_Ns_per_m, p.user.leg_damping_min_Ns_per_m);
    EXPECT_LE(a.user.leg_damping_Ns_per_m, p.user.leg_damping_max_Ns_per_m);
    EXPECT_LE(a.walk_speed_mps, p.safety.max_walking_speed_mps);
    EXPECT_NEAR(a.time_scale * a.walk_speed_mps, sp.trial_speed_mps[0], 1e-9);
    ASSERT_GE(a.faults.size(), 1u);
    ASSERT_LE(a.faults.size(), 3u);
    for (const InjectedFault& f : a.faults) {
      kinds.insert(f.kind);
      EXPECT_GE(f.onset_s, 0.35);
      EXPECT_LE(f.onset_s, 0.95);
      EXPECT_GE(f.clear_s, f.onset_s);
      EXPECT_NE(f.kind, FaultKind::kBusOff) << "bus-off only on the CAN rehearsal";
    }
  }
  EXPECT_EQ(kinds.size(), static_cast<std::size_t>(kNumFaultKinds - 1)) << "every kind but bus-off drawn";
  const ScheduleSpace can = SpaceFromProfile(p, Trials(), true);
  for (std::uint64_t seed = 1; seed <= 200; ++seed)
    for (const InjectedFault& f : GenerateSchedule(can, seed).faults) {
      EXPECT_NE(f.kind, FaultKind::kDriveFault) << "the CAN rehearsal's drives are CAN nodes";
      EXPECT_NE(f.kind, FaultKind::kHeartbeatLost);
    }
}

// Z drop bound by hand: v = 0.3 m/s down, a = 5 m/s^2: 9 mm braking; lag 5 + 3 + 1 ms: 2.7 mm; 2 mm sag.
TEST(FaultSchedule, ZDropAllowanceByHand) {
  const profile::RigProfile p = testing::PaperProfile();
  ASSERT_DOUBLE_EQ(p.safety.stop_decel_mps2, 5.0);
  EXPECT_NEAR(ZDropAllowed_m(p, 0.3), 0.009 + 0.3 * (p.z.velocity_loop.tau_s + p.z.velocity_loop.delay_s + 0.001) + 0.002,
              1e-12);
  EXPECT_NEAR(ZDropAllowed_m(p, -1.0), 0.002, 1e-12) << "moving up at the stop: only the sag";
}

// Platforms at rest on the ground, drives enabled, a fresh force reading.
runtime::RigReadings RestingReadings(const profile::RigProfile& p) {
  runtime::RigReadings r{};
  for (auto& f : r.foot) {
    f.z.position_m = p.workspace.ground_z_m;
    f.x.enabled = f.z.enabled = true;
    f.force.valid = true;
  }
  return r;
}

runtime::RigCommands Commands(double v_mps) {
  runtime::RigCommands cmd{};
  for (auto& a : cmd.axis) a = {v_mps, true};
  return cmd;
}

// The checker judges from the rule's condition and the outputs, so a supervisor that misbehaves is caught. Here
// the "supervisor" is scripted: outputs that accept a reset with the E-stop still pressed, commands that jump.
TEST(FaultSchedule, CheckerCatchesAResetAcceptedWhileTheCauseIsPresent) {
  const profile::RigProfile p = testing::PaperProfile();
  const control::ControllerParams params = control::ParamsFromProfile(p);
  FaultSchedule s;
  s.faults.push_back({FaultKind::kEstopPressed, 0, 0, 0.010, 1.0});
  PropertyChecker c(p, params, s);
  runtime::RigReadings r = RestingReadings(p);
  runtime::RigCommands cmd = Commands(0.0);
  control::ControllerOutput out;
  out.mode = SupervisorMode::kActive;
  double t = 0;
  for (int k = 0; k < 10; ++k, t += 0.001) c.Observe(t, t, t - 0.001, r, r, out, cmd, false);
  r.estop_pressed = true;
  out.mode = SupervisorMode::kHeld;  // seen and held at once
  out.latched_mask = control::FaultBit(FaultCode::kEstopPressed);
  for (int k = 0; k < 5; ++k, t += 0.001) c.Observe(t, t, t - 0.001, r, r, out, cmd, false);
  out.mode = SupervisorMode::kInactive;  // the scripted supervisor takes the reset although the button is pressed
  c.Observe(t, t, t - 0.001, r, r, out, cmd, true);
  const ScheduleResult res = c.Finish();
  EXPECT_TRUE(res.property[static_cast<int>(Property::kDetection)].pass);
  EXPECT_TRUE(res.property[static_cast<int>(Property::kResetRefused)].checked);
  EXPECT_FALSE(res.property[static_cast<int>(Property::kResetRefused)].pass);
}

TEST(FaultSchedule, CheckerCatchesLateDetectionAndAStepInTheStopRamp) {
  const profile::RigProfile p = testing::PaperProfile();
  const control::ControllerParams params = control::ParamsFromProfile(p);
  FaultSchedule s;
  s.faults.push_back({FaultKind::kDriveFault, 1, 0, 0.005, 1.0});
  PropertyChecker c(p, params, s);
  runtime::RigReadings r = RestingReadings(p);
  runtime::RigCommands cmd = Commands(0.5);
  control::ControllerOutput out;
  out.mode = SupervisorMode::kActive;
  double t = 0;
  for (int k = 0; k < 6; ++k, t += 0.001) c.Observe(t, t, t - 0.001, r, r, out, cmd, false);
  r.foot[0].z.drive = sim::kSimDriveFault;  // onset: the next cycle must already show the stop ...
  r.foot[0].z.enabled = false;
  for (int k = 0; k < 3; ++k, t += 0.001) c.Observe(t, t, t - 0.001, r, r, out, cmd, false);
  out.mode = SupervisorMode::kStopping;  // ... which comes one cycle too late, and with a step
  out.latched_mask = control::FaultBit(FaultCode::kDriveFault);
  for (auto& a : cmd.axis) a.velocity_mps = 0.1;
  c.Observe(t, t, t - 0.001, r, r, out, cmd, false);
  const ScheduleResult res = c.Finish();
  EXPECT_FALSE(res.property[static_cast<int>(Property::kDetection)].pass);
  EXPECT_FALSE(res.property[static_cast<int>(Property::kStop)].pass);
  EXPECT_TRUE(res.property[static_cast<int>(Property::kDrivesOn)].pass) << "the faulted drive's own state is not judged";
}

// The ideal rig: a healthy axis follows its command through the lag after the delay; a faulted Z axis falls.
TEST(IdealRig, FollowsCommandsAndAFaultedZFalls) {
  const profile::RigProfile p = testing::PaperProfile();
  IdealRigOptions o;
  o.time_scale = 2.8;
  o.trial_start_s = 0.5;
  IdealRig rig(p, Trials()[0], o);
  std::string err;
  ASSERT_TRUE(rig.Start(err)) << err;
  runtime::RigReadings r{};
  runtime::RigCommands c{};
  for (auto& a : c.axis) a = {0.0, true};
  c.axis[0].velocity_mps = 0.2;
  const int d = static_cast<int>(std::lround(p.x.velocity_loop.delay_s / p.control.period_s));
  rig.Read(0.0, r);
  const double x0 = r.foot[0].x.position_m, z0 = r.foot[1].z.position_m;
  const int n = 200;
  for (int k = 1; k <= n; ++k) {
    rig.Write((k - 1) * 0.001, c);
    rig.Read(k * 0.001, r);
  }
  // v(k) = 0.2 (1 - (1 - alpha)^(k - d)): after 200 cycles at 5 ms lag, 0.2 m/s to 1e-17.
  EXPECT_NEAR(r.foot[0].x.velocity_mps, 0.2, 1e-6);
  const double alpha = 1 - std::exp(-p.control.period_s / p.x.velocity_loop.tau_s);
  double v = 0, x = x0;
  for (int k = 1; k <= n; ++k) {
    if (k - 1 >= d) v += alpha * (0.2 - v);
    x += 0.001 * v;
  }
  EXPECT_NEAR(r.foot[0].x.position_m, x, 1e-9);
  rig.InjectDriveFault(3, true);  // left Z: no torque under the user's load
  for (int k = n + 1; k <= n + 100; ++k) {
    rig.Write((k - 1) * 0.001, c);
    rig.Read(k * 0.001, r);
  }
  EXPECT_EQ(r.foot[1].z.drive.level, HealthLevel::kFault);
  EXPECT_FALSE(r.foot[1].z.enabled);
  EXPECT_LT(r.foot[1].z.position_m, z0 - 0.01) << "a limp Z axis falls";
}

// A few hundred schedules of the real controller on the ideal rig and the synthetic gait: every property holds.
TEST(FaultSchedule, RealControllerPassesRandomSchedulesOnTheIdealRig) {
  const profile::RigProfile p = testing::PaperProfile();
  const std::vector<UserMotion> trials = Trials();
  const ScheduleSpace sp = SpaceFromProfile(p, trials, false);
  int checked[kNumProperties] = {};
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const FaultSchedule s = GenerateSchedule(sp, seed);
    const ScheduleResult r = RunSchedule(p, "", trials, s, PlantKind::kIdeal);
    for (int i = 0; i < kNumProperties; ++i) {
      checked[i] += r.property[i].checked;
      EXPECT_TRUE(r.property[i].pass) << "seed " << seed << ": " << PropertyName(static_cast<Property>(i)) << ": "
                                      << r.property[i].why << "\n  " << Describe(s, {"synthetic"});
    }
  }
  for (int i = 0; i < kNumProperties; ++i)
    EXPECT_GT(checked[i], 20) << PropertyName(static_cast<Property>(i)) << " rarely exercised";
}

}  // namespace
}  // namespace forcebot::sim
