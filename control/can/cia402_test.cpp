// Tests of the CiA 402 host drive (Cia402Drive) against the simulated drive on the memory bus:
// statusword decoding, units, the SDO configuration, enabling, velocity following, and fault paths.
#include "control/can/cia402.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/can/memory_bus.hpp"
#include "control/can/sim_drive.hpp"

namespace forcebot::can::cia402 {
namespace {

TEST(Statusword, EveryStateDecodes) {
  struct Case {
    uint16_t sw;
    DriveState s;
  };
  const Case cases[] = {
      {0x0000, DriveState::kNotReadyToSwitchOn}, {0x0040, DriveState::kSwitchOnDisabled},
      {0x0250, DriveState::kSwitchOnDisabled},   {0x0021, DriveState::kReadyToSwitchOn},
      {0x0231, DriveState::kReadyToSwitchOn},    {0x0023, DriveState::kSwitchedOn},
      {0x0027, DriveState::kOperationEnabled},   {0x1637, DriveState::kOperationEnabled},
      {0x0007, DriveState::kQuickStopActive},    {0x000F, DriveState::kFaultReactionActive},
      {0x0008, DriveState::kFault},              {0x0218, DriveState::kFault},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(DecodeStatusword(c.sw), c.s) << std::hex << c.sw << " -> " << DriveStateName(DecodeStatusword(c.sw));
  }
}

TEST(DriveUnits, CountsAndMetresRoundTrip) {
  // X axis of the paper: 3:1 gear, ~0.129 m per output rev, 23-bit encoder.
  DriveUnits u{8388608, 3.0, 0.129};
  EXPECT_NEAR(u.MetresPerCount(), 0.129 / (3.0 * 8388608), 1e-18);
  EXPECT_EQ(u.MetresToCounts(0.129), 3 * 8388608);  // one output rev = three motor revs
  EXPECT_NEAR(u.CountsToMetres(u.MetresToCounts(0.4321)), 0.4321, u.MetresPerCount());
  EXPECT_EQ(u.MpsToCountsPerS(1.0), int32_t(std::lround(1.0 / u.MetresPerCount())));
  EXPECT_EQ(u.MpsToCountsPerS(1e6), 2147483647);  // saturates, no overflow
  EXPECT_EQ(u.MpsToCountsPerS(-1e6), -2147483647 - 1);
}

// One host drive + one simulated drive, stepped at 1 kHz with SYNC and the host heartbeat.
struct Loop {
  explicit Loop(SimDriveConfig sc = {}, double boot_s = 0.0) : sim([&] {
    sc.node_id = 1;
    sc.boot_time_s = boot_s;
    return sc;
  }()), host(MakeConfig(), &faults) {
    bus.Attach(&sim);
  }
  static DriveConfig MakeConfig() {
    DriveConfig c;
    c.layout.name = "right_x";
    c.layout.node_id = 1;
    PdoLayout r1;
    r1.number = 1;
    r1.objects = {FindPdoObject("controlword"), FindPdoObject("target_velocity")};
    PdoLayout t1;
    t1.number = 1;
    t1.objects = {FindPdoObject("statusword"), FindPdoObject("position_actual")};
    PdoLayout t2;
    t2.number = 2;
    t2.objects = {FindPdoObject("velocity_actual"), FindPdoObject("digital_inputs")};
    t2.every_cycles = 10;
    c.layout.rpdo = {r1};
    c.layout.tpdo = {t1, t2};
    c.layout.heartbeat_period_s = 0.1;
    c.layout.heartbeat_timeout_s = 0.25;
    c.units = DriveUnits{8388608, 3.0, 0.129};
    return c;
  }
  void Cycle() {
    t += 0.001;
    ++k;
    bus.SetTime(t);
    CanFrame f;
    while (bus.TryRead(f)) host.OnFrame(f);
    host.Process(t, bus);
    host.WriteCyclic(k, bus);
    bus.TryWrite(canopen::SyncFrame());
    host.OnSyncSent();
    if (k % 50 == 0) bus.TryWrite(canopen::HeartbeatFrame(0x7F, canopen::NmtState::kOperational));
  }
  // Configure, start and bring to `target`; returns false if it did not get there.
  bool BringUp(DriveState target = DriveState::kOperationEnabled, int max_cycles = 2000) {
    bus.TryWrite(canopen::NmtFrame(canopen::NmtCommand::kEnterPreOperational, 0));
    host.BeginConfigure(t);
    int i = 0;
    for (; i < max_cycles && host.Phase() == DrivePhase::kConfiguring; ++i) Cycle();
    if (host.Phase() != DrivePhase::kConfigured) return false;
    host.Start(t, bus);
    for (; i < max_cycles && host.Phase() == DrivePhase::kStarting; ++i) Cycle();
    if (host.Phase() != DrivePhase::kOperational) return false;
    host.RequestState(target, t);
    for (; i < max_cycles && !host.AtTarget(); ++i) Cycle();
    host.Supervise(host.AtTarget());
    return host.AtTarget();
  }
  MemoryBus bus{"right"};
  RigIoFaults faults;
  SimDrive sim;
  Cia402Drive host;
  double t = 0.0;
  uint64_t k = 0;
};

TEST(Cia402Drive, ConfiguresByPdoAndSdoThenEnables) {
  Loop L;
  ASSERT_TRUE(L.BringUp()) << L.faults.Summary() << DrivePhaseName(L.host.Phase());
  EXPECT_EQ(L.faults.size, 0) << L.faults.Summary();
  // What the SDO sequence wrote into the drive.
  EXPECT_EQ(L.sim.Mode(), 9);
  EXPECT_EQ(L.sim.ObjectValue(0x1A00, 0), 2u);
  EXPECT_EQ(L.sim.ObjectValue(0x1A00, 1), 0x60410010u);
  EXPECT_EQ(L.sim.ObjectValue(0x1A00, 2), 0x60640020u);
  EXPECT_EQ(L.sim.ObjectValue(0x1801, 2), 10u);           // TPDO2 every 10th SYNC
  EXPECT_EQ(L.sim.ObjectValue(0x1801, 1), 0x281u);        // valid, COB-ID 0x281
  EXPECT_EQ(L.sim.ObjectValue(0x1802, 1), 0x80000381u);   // TPDO3 unused: invalid
  EXPECT_EQ(L.sim.ObjectValue(0x1600, 2), 0x60FF0020u);
  EXPECT_EQ(L.sim.ObjectValue(0x1017, 0), 100u);
  EXPECT_EQ(L.sim.ObjectValue(0x1016, 1), (0x7Fu << 16) | 150u);
  EXPECT_EQ(L.sim.ObjectValue(0x6007, 0), 3u);
  EXPECT_EQ(L.sim.ObjectValue(0x605A, 0), 6u);
  EXPECT_EQ(L.sim.ObjectValue(0x60C2, 1), 1u);
  EXPECT_EQ(L.sim.ObjectValue(0x60C2, 2), 0xFDu);          // 1 * 10^-3 s
  EXPECT_EQ(L.host.Serial(), 1000u);
  EXPECT_STREQ(L.host.DeviceName(), "SimDrive CSV");
  EXPECT_EQ(L.sim.State(), DriveState::kOperationEnabled);
  EXPECT_EQ(L.host.Status().state, DriveState::kOperationEnabled);
  EXPECT_STREQ(canopen::NmtStateName(L.sim.NmtState()), "operational");
  // 4 + 2 x 4 PDO slots' SDOs ... finishes in well under a second of bus time.
  EXPECT_LT(L.t, 0.3);
}

TEST(Cia402Drive, FollowsVelocityAndReportsPositionInMetres) {
  Loop L;
  ASSERT_TRUE(L.BringUp());
  const double x0 = L.host.Status().position_m;
  L.host.SetTargetVelocity(0.5);
  for (int i = 0; i < 100; ++i) L.Cycle();
  // tau = 5 ms: after 100 ms the lag is gone (e^-20).
  EXPECT_NEAR(L.host.Status().velocity_mps, 0.5, 1e-3);
  EXPECT_NEAR(L.host.Status().velocity_from_position_mps, 0.5, 1e-3);
  // x(t) of a first-order lag from rest: v (t - tau (1 - e^-t/tau)), t = time the drive followed.
  const double moved = L.host.Status().position_m - x0;
  EXPECT_GT(moved, 0.5 * (0.1 - 0.005) - 0.003);
  EXPECT_LT(moved, 0.5 * 0.1);
  EXPECT_NEAR(L.sim.TargetVelocityCountsPerS() * L.host.Config().units.MetresPerCount(), 0.5, 1e-6);
  EXPECT_EQ(L.faults.size, 0) << L.faults.Summary();
}

TEST(Cia402Drive, DryRunStopsAtReadyToSwitchOn) {
  Loop L;
  ASSERT_TRUE(L.BringUp(DriveState::kReadyToSwitchOn));
  L.host.SetTargetVelocity(0.3);
  for (int i = 0; i < 50; ++i) L.Cycle();
  EXPECT_EQ(L.sim.State(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(L.sim.TargetVelocityCountsPerS(), 0.0);  // nothing commanded while not enabled
  EXPECT_EQ(L.sim.VelocityCountsPerS(), 0.0);
}

TEST(Cia402Drive, NodeMissing) {
  SimDriveConfig sc;
  Loop L(sc);
  L.sim.SetSilent(true);
  EXPECT_FALSE(L.BringUp());
  EXPECT_EQ(L.host.Phase(), DrivePhase::kFault);
  const FaultEntry* e = L.faults.Find(FaultCode::kNodeMissing);
  ASSERT_NE(e, nullptr) << L.faults.Summary();
  EXPECT_STREQ(e->source, "right_x");
  EXPECT_EQ(e->detail, 0x100000u);  // 0x1000:00, the first request
  EXPECT_EQ(RigIoFaults::Describe(*e), "right_x: node_missing (0x1000:00) [stop]");
}

TEST(Cia402Drive, NodeLostDuringConfigurationIsAnSdoTimeout) {
  Loop L;
  L.host.BeginConfigure(L.t);
  for (int i = 0; i < 10; ++i) L.Cycle();
  ASSERT_EQ(L.host.Phase(), DrivePhase::kConfiguring);
  const size_t done = L.host.SdoStepsDone();
  ASSERT_GT(done, 0u);
  L.sim.SetSilent(true);
  for (int i = 0; i < 100; ++i) L.Cycle();
  EXPECT_EQ(L.host.Phase(), DrivePhase::kFault);
  EXPECT_FALSE(L.faults.Has(FaultCode::kNodeMissing));  // it answered before
  const FaultEntry* e = L.faults.Find(FaultCode::kSdoTimeout);
  ASSERT_NE(e, nullptr) << L.faults.Summary();
  EXPECT_EQ(L.host.SdoStepsDone(), done);  // it stopped at the step that got no answer
}

TEST(Cia402Drive, SdoAbortAtStartupIsNamed) {
  Loop L;
  L.sim.InjectSdoAbort(0x6060, 0, canopen::abort::kValueRange);
  EXPECT_FALSE(L.BringUp());
  const FaultEntry* e = L.faults.Find(FaultCode::kSdoAbort);
  ASSERT_NE(e, nullptr) << L.faults.Summary();
  EXPECT_EQ(e->detail, 0x06090030u);
  EXPECT_EQ(e->detail2, 0x606000u);
  EXPECT_EQ(RigIoFaults::Describe(*e), "right_x: sdo_abort 0x06090030 value_range_exceeded (0x6060:00) [stop]");
}

TEST(Cia402Drive, EmcyAndDriveFaultAreNamedThenFaultResetRecovers) {
  Loop L;
  ASSERT_TRUE(L.BringUp());
  L.host.SetTargetVelocity(0.2);
  for (int i = 0; i < 20; ++i) L.Cycle();
  L.sim.InjectFault(0x2310, 0x03);  // continuous over current; error register generic + current
  for (int i = 0; i < 5; ++i) L.Cycle();
  const FaultEntry* e = L.faults.Find(FaultCode::kEmcy);
  ASSERT_NE(e, nullptr) << L.faults.Summary();
  EXPECT_EQ(e->detail, 0x2310u);
  EXPECT_EQ(RigIoFaults::Describe(*e),
            "right_x: emcy 0x2310 continuous_over_current, error register 0x03 (generic,current) [stop]");
  EXPECT_TRUE(L.faults.Has(FaultCode::kDriveFault, "right_x"));
  EXPECT_EQ(L.host.Status().state, DriveState::kFault);
  // The fault is sticky: the host does not reset it on its own.
  for (int i = 0; i < 50; ++i) L.Cycle();
  EXPECT_EQ(L.sim.State(), DriveState::kFault);
  // An explicit request fault-resets and re-enables.
  L.faults.Clear();
  L.host.RequestState(DriveState::kOperationEnabled, L.t);
  for (int i = 0; i < 50; ++i) L.Cycle();
  EXPECT_EQ(L.sim.State(), DriveState::kOperationEnabled);
  EXPECT_EQ(L.host.Status().last_emcy_code, 0x0000);  // EMCY "error reset" after the fault reset
}

TEST(Cia402Drive, HeartbeatLostIsNamed) {
  Loop L;
  ASSERT_TRUE(L.BringUp());
  L.sim.SetHeartbeatEnabled(false);
  for (int i = 0; i < 300; ++i) L.Cycle();
  EXPECT_TRUE(L.faults.Has(FaultCode::kHeartbeatLost, "right_x")) << L.faults.Summary();
}

TEST(Cia402Drive, PdoTimeoutWhenTheDriveFallsSilent) {
  Loop L;
  ASSERT_TRUE(L.BringUp());
  L.sim.SetSilent(true);
  for (int i = 0; i < 7; ++i) L.Cycle();
  EXPECT_TRUE(L.faults.Has(FaultCode::kPdoTimeout, "right_x")) << L.faults.Summary();
  EXPECT_FALSE(L.faults.Has(FaultCode::kHeartbeatLost));  // not yet: 0.25 s
}

// The drive reports its limit switches (0x60FD); the supervisor judges them (no I/O fault here).
TEST(Cia402Drive, LimitSwitchIsReportedNotJudged) {
  Loop L;
  ASSERT_TRUE(L.BringUp());
  L.sim.SetDigitalInputs(kDiPositiveLimit);
  for (int i = 0; i < 12; ++i) L.Cycle();  // digital inputs come every 10th SYNC
  EXPECT_TRUE(L.host.Status().limit_positive);
  EXPECT_FALSE(L.host.Status().limit_negative);
  EXPECT_EQ(L.host.Status().digital_inputs, kDiPositiveLimit);
  EXPECT_EQ(L.faults.size, 0) << L.faults.Summary();
}

TEST(Cia402Drive, HostHeartbeatLossMakesTheDriveQuickStop) {
  // The drive side of the safety chain: 0x1016 consumer + 0x6007 = 3 (quick stop) + 0x605A = 6 (hold).
  Loop L;
  ASSERT_TRUE(L.BringUp());
  L.host.SetTargetVelocity(0.3);
  for (int i = 0; i < 30; ++i) L.Cycle();
  ASSERT_GT(L.sim.VelocityCountsPerS(), 1000.0);
  // Host stops producing heartbeats but keeps everything else going.
  for (int i = 0; i < 250; ++i) {
    L.t += 0.001;
    ++L.k;
    L.bus.SetTime(L.t);
    CanFrame f;
    while (L.bus.TryRead(f)) L.host.OnFrame(f);
    L.host.Process(L.t, L.bus);
    L.host.WriteCyclic(L.k, L.bus);
    L.bus.TryWrite(canopen::SyncFrame());
    L.host.OnSyncSent();
  }
  EXPECT_TRUE(L.sim.HostHeartbeatLost());
  EXPECT_EQ(L.sim.State(), DriveState::kQuickStopActive);
  EXPECT_NEAR(L.sim.VelocityCountsPerS(), 0.0, 1.0);
  EXPECT_EQ(L.faults.Find(FaultCode::kEmcy)->detail, 0x8130u);  // heartbeat error
  // The drive went pre-operational (CiA 301 default error behaviour): the host sees it go quiet.
  EXPECT_TRUE(L.faults.Has(FaultCode::kPdoTimeout)) << L.faults.Summary();
  EXPECT_TRUE(L.faults.Has(FaultCode::kNodeStateUnexpected)) << L.faults.Summary();
}

}  // namespace
}  // namespace forcebot::can::cia402
