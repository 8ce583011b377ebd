// End-to-end tests of the rig's CAN I/O on the default layout: two memory buses with 4 simulated CiA 402
// drives, 2 simulated ATI sensors and the E-stop receiver. Full start-up, 10 s of 1 kHz cycles with a
// stand-in controller (sine velocity commands, a moving wrench), every I/O fault path ending in a named fault
// while RigIo keeps running (the supervisor judges; can_backend_test runs each path into its safe stop), the
// shutdown sequence on request, and, before enabling, a failed start-up with nothing enabled.
// What the supervisor judges from the readings (sensor age and range, limit switches, the E-stop while running) is
// reported here as readings, not as faults; each rule trips in can_backend_test (CanBackendFault.*) and in
// control/core's supervisor tests.
#include "control/can/rig_io.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>

#include "control/can/bus_plan.hpp"
#include "control/can/memory_bus.hpp"
#include "control/can/sim_ati.hpp"
#include "control/can/sim_drive.hpp"
#include "control/can/sim_estop.hpp"
#include "control/can/sim_can_devices.hpp"
#include "control/common/input_error.hpp"

namespace forcebot::can {
namespace {

using cia402::DriveState;
const std::string kDefault = std::string(FORCEBOT_SOURCE_DIR) + "/control/can/default_bus.yaml";
constexpr double kPi = 3.14159265358979323846;

cia402::SimDriveConfig DriveConfig(int node) {
  cia402::SimDriveConfig c;
  c.node_id = node;
  c.serial = 1000 + uint32_t(node);
  c.device_name = "SimDrive " + std::to_string(node);
  return c;
}

// The default layout on simulated devices: d(0..3) = right_x, right_z, left_x, left_z.
struct World {
  explicit World(bool dry_run = false)
      : layout(LoadBusLayout(kDefault)),
        sim(layout),
        right(sim.Bus(0)),
        left(sim.Bus(1)),
        ati_r(sim.Ati(Foot::kRight)),
        ati_l(sim.Ati(Foot::kLeft)),
        estop(*sim.Estop()) {
    RigIoOptions o;
    o.units_x = cia402::DriveUnits{8388608, 3.0, 0.129};
    o.units_z = cia402::DriveUnits{8388608, 10.0, 0.239};
    o.dry_run = dry_run;
    rig = std::make_unique<RigIo>(layout, sim.Buses(), o);
  }
  cia402::SimDrive& d(int i) {
    const RigAxis a = RigAxisFromOrdinal(std::size_t(i));
    return sim.Drive(a.foot, a.axis);
  }
  void Step() {
    t += 0.001;
    sim.SetTime(t);
    rig->Process(t);
    for (auto* x : sim.Drives()) ever_enabled = ever_enabled || x->State() == DriveState::kOperationEnabled;
  }
  // Step until pred() or max_s of bus time; true if pred() became true.
  bool RunUntil(const std::function<bool()>& pred, double max_s) {
    const double end = t + max_s;
    while (t < end) {
      Step();
      if (pred()) return true;
    }
    return false;
  }
  bool StartUp() {
    rig->BeginStartup(t);
    return RunUntil([&] { return rig->Phase() == RigIoPhase::kRunning || rig->Phase() == RigIoPhase::kFailed ||
                                 rig->Phase() == RigIoPhase::kReady; },
                    3.0) &&
           rig->Phase() == RigIoPhase::kRunning;
  }
  bool Stopped(double max_s = 3.0) {
    return RunUntil([&] { return rig->Phase() == RigIoPhase::kStopped; }, max_s);
  }
  // Run with a constant command on every axis.
  void RunCommanded(double v, double s) {
    RigIoCommands c;
    for (RigAxis a : kRigAxes) c.v_drive_mps[a] = v;
    rig->SetCommands(c);
    RunUntil([] { return false; }, s);
  }
  BusLayout layout;
  SimCanDevices sim;
  MemoryBus& right;
  MemoryBus& left;
  ati::SimAti& ati_r;
  ati::SimAti& ati_l;
  SimEstop& estop;
  std::unique_ptr<RigIo> rig;
  double t = 0.0;
  bool ever_enabled = false;
};

double QuantBound(const ati::Calibration& c, int i) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += std::fabs(double(c.matrix[i][j]));
  const double u = i < 3 ? ati::ForceUnitToN(c.force_unit) : ati::TorqueUnitToNm(c.torque_unit);
  return 0.5 * u / (i < 3 ? c.counts_per_force : c.counts_per_torque) * s + 1e-9;
}

TEST(RigIo, FullStartupOfFourDrivesTwoSensorsAndSync) {
  World w;
  ASSERT_TRUE(w.StartUp()) << RigIoPhaseName(w.rig->Phase()) << "\n" << w.rig->Faults().Summary();
  EXPECT_EQ(w.rig->Faults().size, 0) << w.rig->Faults().Summary();
  for (auto* x : w.sim.Drives()) {
    EXPECT_EQ(x->State(), DriveState::kOperationEnabled);
    EXPECT_EQ(x->Mode(), 9);
    EXPECT_GT(x->SyncsSeen(), 50u);  // SYNC has been running since the drives were started
  }
  // Serials and calibrations logged.
  const auto report = w.rig->NodeReport();
  ASSERT_EQ(report.size(), 6u);
  EXPECT_NE(report[0].find("drive right_x node 1: serial 1001, name 'SimDrive 1', operational"), std::string::npos)
      << report[0];
  EXPECT_NE(report[2].find("ATI right_ft base 0x11: serial 'FT-R-001', firmware 2.1.17"), std::string::npos)
      << report[2];
  // Tared: the bias is the sensors' zero offset, and the unloaded wrench reads zero.
  const auto& in = w.rig->Inputs();
  ASSERT_TRUE(in.foot[Foot::kRight].force.valid);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(in.foot[Foot::kRight].force.wrench[i], 0.0, 1e-9);
  EXPECT_FALSE(in.estop_pressed);
  EXPECT_GT(in.estop_last_s, w.t - 0.2);  // the E-stop's heartbeat, 10 Hz
  EXPECT_TRUE(in.foot[Foot::kLeft].axis[Axis::kZ].present);
  // The SocketCAN filter list of the right bus: 2 drives x (sdo, hb, emcy, 2 tpdo) + 16 ATI ids + E-stop.
  EXPECT_EQ(w.rig->RxIds(0).size(), 2u * 5u + 16u + 1u);
  std::printf("start-up took %.3f s of bus time\n", w.t);
}

TEST(RigIo, TenSecondsAtOneKilohertzFollowSinesAndDecodeWrenches) {
  World w;
  ASSERT_TRUE(w.StartUp()) << w.rig->Faults().Summary();
  const double A = 0.3, om = 2 * kPi * 0.5, tau = 0.005, delay = 0.003;
  const double bound = A * om * (tau + delay) + 1e-4;  // first-order lag + transport delay on a sine
  const double t0 = w.t;
  double worst_v = 0, worst_f = 0;
  PerRigAxis<double> x_cmd, x0;
  for (RigAxis a : kRigAxes) x0[a] = w.rig->Inputs().foot[a.foot].axis[a.axis].drive.position_m;
  uint64_t readings = 0;
  PerFoot<uint64_t> seq;
  for (Foot f : kFeet) seq[f] = w.rig->Inputs().foot[f].force.seq;
  const auto wall0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 10000; ++k) {
    const double tk = w.t + 0.001 - t0;
    RigIoCommands c;
    for (RigAxis a : kRigAxes) c.v_drive_mps[a] = A * std::sin(om * tk + 0.7 * double(a.Ordinal()));
    w.rig->SetCommands(c);
    const PerFoot<ati::Wrench> wr{{{
        {20 * std::sin(3 * tk), -10 * std::cos(2 * tk), 600 + 300 * std::sin(2 * kPi * 1.3 * tk), 2 * std::sin(tk),
         -3 * std::sin(5 * tk), 0.5 * std::cos(tk)},
        {-15 * std::sin(2 * tk), 5.0, 450 + 350 * std::cos(2 * kPi * 0.9 * tk), -1.0, 1.5 * std::cos(tk), 0.0}}}};
    w.ati_r.SetWrench(wr[Foot::kRight]);
    w.ati_l.SetWrench(wr[Foot::kLeft]);
    w.Step();
    const auto& in = w.rig->Inputs();
    for (RigAxis a : kRigAxes) {
      const AxisIo& io = in.foot[a.foot].axis[a.axis];
      x_cmd[a] += io.v_cmd_mps * 0.001;
      if (tk > 0.1) {
        // the velocity the drive shows now answers the command of ~2.5 ms ago through the lag
        worst_v = std::fmax(worst_v, std::fabs(io.drive.velocity_from_position_mps -
                                               A * std::sin(om * (tk - 0.0025) + 0.7 * double(a.Ordinal()))));
      }
    }
    for (Foot f : kFeet) {
      if (in.foot[f].force.seq != seq[f]) {
        seq[f] = in.foot[f].force.seq;
        ++readings;
        const ati::Calibration& cal = f == Foot::kRight ? w.ati_r.Config().cal : w.ati_l.Config().cal;
        for (int i = 0; i < 6; ++i) {
          const double err = std::fabs(in.foot[f].force.wrench[i] - wr[f][i]);
          EXPECT_LE(err, QuantBound(cal, i)) << "foot " << FootName(f) << " axis " << i << " at " << tk;
          worst_f = std::fmax(worst_f, err / QuantBound(cal, i));
        }
      }
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  EXPECT_EQ(w.rig->Phase(), RigIoPhase::kRunning) << w.rig->Faults().Summary();
  EXPECT_EQ(w.rig->Faults().size, 0) << w.rig->Faults().Summary();
  EXPECT_LT(worst_v, bound);
  // Both sensors polled every 2nd cycle: 2 x 5000 readings in 10 s.
  EXPECT_EQ(readings, 10000u);
  for (RigAxis a : kRigAxes) {
    const double moved = w.rig->Inputs().foot[a.foot].axis[a.axis].drive.position_m - x0[a];
    // Position follows the integral of the command within the lag (A (tau + delay) at most).
    EXPECT_NEAR(moved, x_cmd[a], A * (tau + delay) + 1e-4) << RigAxisName(a);
  }
  std::printf("10 s of 1 kHz cycles: %.3f s wall, worst |v - v_cmd| %.5f m/s (bound %.5f), worst wrench error "
              "%.2f of the quantisation bound\n",
              wall_s, worst_v, bound, worst_f);
}

TEST(RigIo, DryRunNeverEnables) {
  World w(/*dry_run=*/true);
  w.rig->BeginStartup(w.t);
  ASSERT_TRUE(w.RunUntil([&] { return w.rig->Phase() == RigIoPhase::kReady; }, 3.0)) << w.rig->Faults().Summary();
  w.RunCommanded(0.2, 0.2);
  EXPECT_FALSE(w.ever_enabled);
  for (auto* x : w.sim.Drives()) {
    EXPECT_EQ(x->State(), DriveState::kReadyToSwitchOn);
    EXPECT_EQ(x->VelocityCountsPerS(), 0.0);
  }
}

// ---- start-up failures: named, and nothing is ever enabled ----

TEST(RigIoFault, NodeMissingAtStartup) {
  World w;
  w.d(2).SetSilent(true);
  EXPECT_FALSE(w.StartUp());
  EXPECT_EQ(w.rig->Phase(), RigIoPhase::kFailed);
  const FaultEntry* e = w.rig->Faults().Find(FaultCode::kNodeMissing);
  ASSERT_NE(e, nullptr) << w.rig->Faults().Summary();
  EXPECT_STREQ(e->source, "left_x");
  EXPECT_FALSE(w.ever_enabled);
}

TEST(RigIoFault, SdoAbortAtStartup) {
  World w;
  w.d(1).InjectSdoAbort(0x1A00, 0, canopen::abort::kPdoLength);
  EXPECT_FALSE(w.StartUp());
  const FaultEntry* e = w.rig->Faults().Find(FaultCode::kSdoAbort);
  ASSERT_NE(e, nullptr) << w.rig->Faults().Summary();
  EXPECT_EQ(RigIoFaults::Describe(*e), "right_z: sdo_abort 0x06040042 pdo_length_exceeded (0x1A00:00) [stop]");
  EXPECT_FALSE(w.ever_enabled);
}

TEST(RigIoFault, WrongNodeIdIsAnUnknownNodeAndFailsTheStartup) {
  World w;
  w.d(3) = cia402::SimDrive(DriveConfig(9));  // left_z answers as node 9
  EXPECT_FALSE(w.StartUp());
  EXPECT_EQ(w.rig->Phase(), RigIoPhase::kFailed);
  // Its boot-up heartbeat is the first sign: an unknown node before running is a stop fault.
  const FaultEntry* e = w.rig->Faults().Find(FaultCode::kUnknownNode);
  ASSERT_NE(e, nullptr) << w.rig->Faults().Summary();
  EXPECT_EQ(e->detail, 9u);
  EXPECT_EQ(e->severity, Severity::kStop);
  EXPECT_FALSE(w.ever_enabled);
}

TEST(RigIoFault, UnknownNodeWhileRunningIsOnlyLogged) {
  World w;
  ASSERT_TRUE(w.StartUp());
  w.right.DeviceSend(canopen::HeartbeatFrame(42, canopen::NmtState::kOperational));
  w.RunCommanded(0.0, 0.01);
  const FaultEntry* e = w.rig->Faults().Find(FaultCode::kUnknownNode);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->severity, Severity::kWarn);
  EXPECT_EQ(w.rig->Phase(), RigIoPhase::kRunning);
}

TEST(RigIoFault, TareWithSomeoneOnThePlatformFails) {
  BusLayout L = LoadBusLayout(kDefault);
  SimCanDevices sim(L);
  RigIoOptions o;
  o.tare_max_force_N = 250;
  RigIo rig(L, sim.Buses(), o);
  ati::Wrench standing;
  standing.fz_N = -441;  // half of 90 kg
  sim.Ati(Foot::kLeft).SetWrench(standing);
  rig.BeginStartup(0);
  bool enabled = false;
  double t = 0;
  for (int k = 0; k < 3000 && rig.Phase() != RigIoPhase::kFailed; ++k) {
    t += 0.001;
    sim.SetTime(t);
    rig.Process(t);
    for (auto* x : sim.Drives()) enabled = enabled || x->State() == DriveState::kOperationEnabled;
  }
  EXPECT_EQ(rig.Phase(), RigIoPhase::kFailed);
  const FaultEntry* e = rig.Faults().Find(FaultCode::kTareLoaded);
  ASSERT_NE(e, nullptr) << rig.Faults().Summary();
  EXPECT_STREQ(e->source, "left_ft");
  EXPECT_FALSE(rig.Faults().Has(FaultCode::kTareLoaded, "right_ft"));
  EXPECT_NEAR(double(e->detail), 441.0, 60.0);  // the load plus the gauges' zero offset
  EXPECT_FALSE(enabled);
}

// A device that spoils the start-up: it fails with the fault named, and nothing is ever enabled.
void ExpectStartupFails(const std::function<void(World&)>& spoil, FaultCode want, const char* source) {
  World w;
  spoil(w);
  EXPECT_FALSE(w.StartUp());
  EXPECT_TRUE(w.rig->Faults().Has(want, source)) << w.rig->Faults().Summary();
  EXPECT_FALSE(w.ever_enabled);
}

TEST(RigIoFault, AtiSilentAtStartup) {
  ExpectStartupFails([](World& w) { w.ati_l.SetSilent(true); }, FaultCode::kAtiStartupFailed, "left_ft");
}

// The E-stop gates the enable: pressed, or silent, before the drives run, the start-up fails with it named.
TEST(RigIoFault, EstopPressedBeforeEnableNeverEnables) {
  ExpectStartupFails([](World& w) { w.estop.SetPressed(true); }, FaultCode::kEstopPressed, "estop");
}

TEST(RigIoFault, EstopSilentBeforeEnableNeverEnables) {
  ExpectStartupFails([](World& w) { w.estop.SetSilent(true); }, FaultCode::kEstopHeartbeatLost, "estop");
}

TEST(RigIoFault, OverBudgetLayoutIsRefused) {
  BusLayout L = LoadBusLayout(kDefault);
  L.buses[0].ati[0].poll_every_cycles = 1;
  MemoryBus a, b;
  try {
    RigIo rig(L, {&a, &b}, RigIoOptions{});
    FAIL() << "accepted an over-budget layout";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bus right (can0): worst-case load 85.3 %"), std::string::npos) << m;
    EXPECT_NE(m.find("poll ATI right_ft every 2 cycles"), std::string::npos) << m;
  }
}

// ---- run-time faults: named and reported, the rig keeps following the commands (the supervisor above makes the
// safe stop); then the shutdown sequence on request: decelerate, hold, disable ----

// Bring the rig up, run at 0.25 m/s for a moment, inject; the fault is named (the first symptom may trail by a frame
// or two: the statusword before the EMCY) and RigIo still runs and follows the commands; the shutdown on request.
void ExpectReportedThenShutdown(World& w, const std::function<void()>& inject, FaultCode want, const char* source,
                                bool all_drives_disabled = true) {
  ASSERT_TRUE(w.StartUp()) << w.rig->Faults().Summary();
  w.RunCommanded(0.25, 0.3);
  inject();
  ASSERT_TRUE(w.RunUntil([&] { return w.rig->Faults().Has(want, source); }, 1.0)) << w.rig->Faults().Summary();
  EXPECT_TRUE(w.rig->Faults().stop_requested);
  w.RunCommanded(0.25, 0.05);
  EXPECT_EQ(w.rig->Phase(), RigIoPhase::kRunning) << "RigIo reports, the supervisor judges";
  for (RigAxis a : kRigAxes) EXPECT_EQ(w.rig->Inputs().foot[a.foot].axis[a.axis].v_cmd_mps, 0.25) << RigAxisName(a);
  // The shutdown sequence: the commands fall at stop_decel_mps2 = 5 m/s^2: 0.25 m/s in 50 ms, hold, disable.
  w.rig->RequestShutdown(w.t);
  ASSERT_TRUE(w.RunUntil([&] { return w.rig->Phase() == RigIoPhase::kHolding; }, 0.2)) << RigIoPhaseName(w.rig->Phase());
  ASSERT_TRUE(w.Stopped()) << RigIoPhaseName(w.rig->Phase());
  if (all_drives_disabled) {
    for (auto* x : w.sim.Drives()) {
      EXPECT_TRUE(x->State() == DriveState::kSwitchOnDisabled || x->State() == DriveState::kFault ||
                  x->State() == DriveState::kQuickStopActive)
          << DriveStateName(x->State());
      EXPECT_NEAR(x->VelocityCountsPerS(), 0.0, 1.0);
    }
  }
}

TEST(RigIoFault, HeartbeatLost) {
  World w;
  ExpectReportedThenShutdown(w, [&] { w.d(3).SetHeartbeatEnabled(false); }, FaultCode::kHeartbeatLost, "left_z");
}

TEST(RigIoFault, EmcyDuringRun) {
  World w;
  ExpectReportedThenShutdown(w, [&] { w.d(0).InjectFault(0x8611, 0x21); }, FaultCode::kEmcy, "right_x");
  const FaultEntry* e = w.rig->Faults().Find(FaultCode::kEmcy);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(RigIoFaults::Describe(*e),
            "right_x: emcy 0x8611 following_error, error register 0x21 (generic,device_profile) [stop]");
  EXPECT_TRUE(w.rig->Faults().Has(FaultCode::kDriveFault, "right_x"));
  EXPECT_EQ(w.d(0).State(), DriveState::kFault);  // not reset by the host
  EXPECT_EQ(w.d(1).State(), DriveState::kSwitchOnDisabled);
}

TEST(RigIoFault, AtiStatusErrorBits) {
  World w;
  ExpectReportedThenShutdown(w, [&] { w.ati_l.SetStatus(0x8000 | (1u << 5)); }, FaultCode::kAtiSupplyLow, "left_ft");
  EXPECT_TRUE(w.rig->Faults().Has(FaultCode::kAtiAnyError, "left_ft"));
}

TEST(RigIoFault, AtiFramesOutOfOrder) {
  World w;
  ExpectReportedThenShutdown(w, [&] { w.ati_r.SwapHalves(1); }, FaultCode::kAtiOutOfOrder, "right_ft");
}

TEST(RigIoFault, AtiFramesLate) {
  World w;
  ExpectReportedThenShutdown(w,
                    [&] {
                      FrameFault late;
                      late.kind = FrameFault::Kind::kDelay;
                      late.id = ati::FrameId(0x11, ati::kReadSg);
                      late.mask = 0x7FE;
                      late.delay_s = 0.0015;
                      late.count = 2;
                      w.right.AddFault(late);
                    },
                    FaultCode::kAtiLateReply, "right_ft");
}

// Sensor age, the E-stop while running and the limit switches are readings for the supervisor: RigIo records no
// fault for them and keeps running. (Their rules trip in can_backend_test: CanBackendFault.AtiSilent -> sensor_stale,
// EstopPressed, EstopHeartbeatLost, LimitSwitch, ForceOutOfRange.)
TEST(RigIo, WhatTheSupervisorJudgesIsReportedAsReadingsNotFaults) {
  World w;
  ASSERT_TRUE(w.StartUp()) << w.rig->Faults().Summary();
  w.RunCommanded(0.1, 0.1);
  const RigIoInputs& in = w.rig->Inputs();
  const uint64_t seq = in.foot[Foot::kRight].force.seq;
  w.ati_r.SetSilent(true);
  w.estop.SetPressed(true);
  w.d(1).SetDigitalInputs(cia402::kDiNegativeLimit);
  ati::Wrench heavy;
  heavy.fz_N = -3000;  // beyond the shipped profile's sensor_max_force_N (2000 N), within the gauges' span
  w.ati_l.SetWrench(heavy);
  w.RunCommanded(0.1, 0.05);
  EXPECT_EQ(in.foot[Foot::kRight].force.seq, seq);                     // no new reading ...
  EXPECT_GT(w.t - in.foot[Foot::kRight].force.t_s, 0.04);              // ... and its age shows
  EXPECT_TRUE(in.estop_pressed);
  EXPECT_TRUE(in.foot[Foot::kRight].axis[Axis::kZ].drive.limit_negative);
  EXPECT_NEAR(in.foot[Foot::kLeft].force.wrench.fz_N, -3000, 1.0);     // out of range, reported as read
  w.estop.SetPressed(false);
  w.estop.SetSilent(true);
  const double estop_last_s = in.estop_last_s;
  w.RunCommanded(0.1, 0.5);
  EXPECT_EQ(in.estop_last_s, estop_last_s);                            // the E-stop's heartbeat stopped: its age shows
  EXPECT_EQ(w.rig->Phase(), RigIoPhase::kRunning);
  EXPECT_EQ(w.rig->Faults().StopCount(), 0) << w.rig->Faults().Summary();
  EXPECT_FALSE(w.rig->Faults().stop_requested);
}

TEST(RigIoFault, BusOffRecoveredStillStops) {
  World w;
  ExpectReportedThenShutdown(w, [&] { w.right.InjectBusOff(/*restart_fails=*/false); }, FaultCode::kBusOff,
                    "bus right (can0)");
  EXPECT_EQ(w.right.Stats().restarts, 1u);
  EXPECT_FALSE(w.rig->Faults().Has(FaultCode::kBusRestartFailed));
}

TEST(RigIoFault, BusOffForGoodLeavesItsDrivesToQuickStopThemselves) {
  World w;
  ExpectReportedThenShutdown(w, [&] { w.left.InjectBusOff(/*restart_fails=*/true); }, FaultCode::kBusOff, "bus left (can1)",
                    /*all_drives_disabled=*/false);
  EXPECT_TRUE(w.rig->Faults().Has(FaultCode::kBusRestartFailed, "bus left (can1)"));
  // The right bus was stopped in order by the host...
  EXPECT_EQ(w.d(0).State(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(w.d(1).State(), DriveState::kSwitchOnDisabled);
  // ...the left drives lost the host's heartbeat (0x1016) and quick-stopped (0x6007 = 3, 0x605A = 6: hold).
  for (int i : {2, 3}) {
    EXPECT_TRUE(w.d(i).HostHeartbeatLost());
    EXPECT_EQ(w.d(i).State(), DriveState::kQuickStopActive);
    EXPECT_NEAR(w.d(i).VelocityCountsPerS(), 0.0, 1.0);
  }
}

TEST(RigIo, ShutdownOnRequestDeceleratesHoldsAndDisables) {
  World w;
  ASSERT_TRUE(w.StartUp()) << w.rig->Faults().Summary();
  w.RunCommanded(0.25, 0.3);
  w.rig->RequestShutdown(w.t);
  const double t0 = w.t;
  ASSERT_TRUE(w.RunUntil([&] { return w.rig->Phase() == RigIoPhase::kHolding; }, 0.2)) << RigIoPhaseName(w.rig->Phase());
  EXPECT_NEAR(w.t - t0, 0.25 / 5.0, 0.003);  // 0.25 m/s at stop_decel_mps2 = 5 m/s^2
  ASSERT_TRUE(w.Stopped());
  for (auto* x : w.sim.Drives()) EXPECT_EQ(x->State(), DriveState::kSwitchOnDisabled) << DriveStateName(x->State());
  EXPECT_EQ(w.rig->Faults().StopCount(), 0) << w.rig->Faults().Summary();
}

}  // namespace
}  // namespace forcebot::can
