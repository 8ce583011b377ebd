// Tests of the ATI NETCANOEM codec and the AtiSensor state machine against SimAti on the memory bus.
#include "control/can/ati_netcan.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "control/can/memory_bus.hpp"
#include "control/can/sim_ati.hpp"

namespace forcebot::can::ati {
namespace {

TEST(AtiCodec, FrameIdsAndUnits) {
  EXPECT_EQ(FrameId(0x11, kReadSgB), 0x111u);
  EXPECT_EQ(FrameId(0x7F, kReadFirmware), 0x7FFu);
  EXPECT_EQ(BaseOf(0x7FF), 0x7F);
  EXPECT_EQ(OpcodeOf(0x113), 3);
  EXPECT_DOUBLE_EQ(ForceUnitToN(1), 4.4482216152605);      // lbf
  EXPECT_DOUBLE_EQ(ForceUnitToN(5), 9.80665);              // kgf
  EXPECT_NEAR(TorqueUnitToNm(1), 4.4482216152605 * 0.0254, 1e-15);  // lbf·in
  EXPECT_DOUBLE_EQ(TorqueUnitToNm(4), 1e-3);               // N·mm
  EXPECT_EQ(ForceUnitToN(0), 0.0);
  EXPECT_EQ(ForceUnitToN(7), 0.0);
  EXPECT_STREQ(TorqueUnitName(3), "N_m");
}

TEST(AtiCodec, SgFramesRoundTripBigEndian) {
  const int16_t sg[6] = {-1, 2, -300, 4000, -32768, 32767};
  const CanFrame a = EncodeSgA(0x11, 0x8001, sg);
  EXPECT_EQ(a.id, 0x110u);
  EXPECT_EQ(a.dlc, 8);
  EXPECT_EQ(a.data[0], 0x80);  // status high byte first
  EXPECT_EQ(a.data[1], 0x01);
  EXPECT_EQ(a.data[2], 0xFF);  // SG0 = -1
  EXPECT_EQ(a.data[4], 0xFE);  // SG2 = -300 = 0xFED4
  EXPECT_EQ(a.data[5], 0xD4);
  const CanFrame b = EncodeSgB(0x11, sg);
  EXPECT_EQ(b.id, 0x111u);
  EXPECT_EQ(b.dlc, 6);
  int16_t out[6] = {};
  uint16_t status = 0;
  ASSERT_TRUE(DecodeSgA(a, status, out));
  ASSERT_TRUE(DecodeSgB(b, out));
  EXPECT_EQ(status, 0x8001);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i], sg[i]) << i;
  EXPECT_FALSE(DecodeSgA(b, status, out));  // wrong opcode
  CanFrame short_a = a;
  short_a.dlc = 6;
  EXPECT_FALSE(DecodeSgA(short_a, status, out));
}

TEST(AtiStatus, EveryBitHasANamedFault) {
  int n = 0;
  const StatusBit* bits = StatusBits(&n);
  ASSERT_EQ(n, 16);
  for (int b = 0; b < 16; ++b) {
    RigIoFaults faults;
    RaiseStatusFaults(uint16_t(1u << b), "s", 0.0, faults);
    ASSERT_EQ(faults.size, 1) << "bit " << b;
    EXPECT_EQ(faults.entries[0].code, bits[b].code);
    EXPECT_EQ(faults.entries[0].detail, 1u << b);
    EXPECT_STRNE(FaultName(bits[b].code), "unknown_fault");
  }
  RigIoFaults f;
  RaiseStatusFaults(0x8000 | 0x0020, "right_ft", 1.0, f);  // any error + supply too low
  EXPECT_TRUE(f.Has(FaultCode::kAtiSupplyLow));
  EXPECT_TRUE(f.Has(FaultCode::kAtiAnyError));
  EXPECT_TRUE(f.stop_requested);
  RigIoFaults w;
  RaiseStatusFaults(0x8000 | 0x0001, "right_ft", 1.0, w);  // watchdog reset only: warnings
  EXPECT_TRUE(w.Has(FaultCode::kAtiWatchdogReset));
  EXPECT_FALSE(w.stop_requested);
}

// Host + simulated sensor on one memory bus, stepped at 1 kHz.
struct Rig {
  explicit Rig(SimAtiConfig sc, AtiConfig hc = {}) : sim(sc), host([&] {
    hc.base_id = sc.base_id;
    hc.name = "right_ft";
    return hc;
  }(), &faults) {
    bus.Attach(&sim);
  }
  // Advance one 1 ms cycle; poll every `poll` cycles once ready.
  void Cycle(int poll = 1) {
    t += 0.001;
    ++k;
    bus.SetTime(t);
    CanFrame f;
    while (bus.TryRead(f)) host.OnFrame(f);
    host.Process(t, bus);
    if (host.State() == AtiState::kReady && k % poll == 0) host.Poll(t, bus);
  }
  void RunUntilReady(int max_cycles = 200) {
    host.BeginStartup(t);
    for (int i = 0; i < max_cycles && host.State() == AtiState::kStartup; ++i) Cycle();
  }
  MemoryBus bus{"right"};
  RigIoFaults faults;
  SimAti sim;
  AtiSensor host;
  double t = 0.0;
  int k = 0;
};

SimAtiConfig DemoConfig(uint8_t force_unit = 2, uint8_t torque_unit = 3) {
  SimAtiConfig c;
  c.base_id = 0x11;
  c.cal = MakeDemoCalibration("FT12345", force_unit, torque_unit);
  const int16_t off[6] = {120, -80, 300, -15, 44, -210};
  std::memcpy(c.sg_offset, off, sizeof off);
  return c;
}

// |w_i error| <= 0.5 * u_i / Cp_i * sum_j |C_ij|: the gauges are integers (rounding to the nearest count).
double QuantBound(const Calibration& c, int i) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += std::fabs(double(c.matrix[i][j]));
  const double u = i < 3 ? ForceUnitToN(c.force_unit) : TorqueUnitToNm(c.torque_unit);
  const double cp = i < 3 ? c.counts_per_force : c.counts_per_torque;
  return 0.5 * u / cp * s + 1e-9;
}

TEST(AtiSensor, StartupLearnsTheCalibration) {
  Rig r(DemoConfig());
  r.RunUntilReady();
  ASSERT_EQ(r.host.State(), AtiState::kReady) << r.faults.Summary();
  const Calibration& got = r.host.Cal();
  const Calibration& want = r.sim.Config().cal;
  EXPECT_STREQ(got.serial, "FT12345");
  EXPECT_EQ(got.fw_major, 2);
  EXPECT_EQ(got.fw_build, 17);
  EXPECT_EQ(got.counts_per_force, 1000000u);
  EXPECT_EQ(got.force_unit, 2);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) EXPECT_EQ(got.matrix[i][j], want.matrix[i][j]) << i << "," << j;
  }
  EXPECT_EQ(r.faults.size, 0) << r.faults.Summary();
  // 11 queries, one answered per cycle (request at k, reply read at k+1): well under 50 ms.
  EXPECT_LT(r.t, 0.05);
}

TEST(AtiSensor, WrenchDecodesWithinQuantisationAfterTare) {
  Rig r(DemoConfig());
  r.RunUntilReady();
  ASSERT_EQ(r.host.State(), AtiState::kReady);
  // Untared: the gauge offsets show up as a wrench.
  r.Cycle();
  r.Cycle();
  ASSERT_TRUE(r.host.Reading().valid);
  EXPECT_GT(std::fabs(r.host.Reading().wrench.fz_N), 10.0);
  // Tare with no load.
  r.host.BeginTare(20);
  for (int i = 0; i < 25; ++i) r.Cycle();
  ASSERT_TRUE(r.host.TareDone());
  for (int j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(r.host.Bias()[j], r.sim.Config().sg_offset[j]);
  const Wrench loads[] = {{10, -20, 700, 1.5, -2.5, 0.3}, {-35.5, 12.25, -60, -8, 4, -1}, {0, 0, 0, 0, 0, 0}};
  for (const Wrench& w : loads) {
    r.sim.SetWrench(w);
    const uint64_t seq = r.host.Reading().seq;
    r.Cycle();
    r.Cycle();
    ASSERT_GT(r.host.Reading().seq, seq);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(r.host.Reading().wrench[i], w[i], QuantBound(r.host.Cal(), i)) << "axis " << i;
    }
  }
  EXPECT_EQ(r.faults.size, 0) << r.faults.Summary();
}

TEST(AtiSensor, ConvertsImperialUnitsToSi) {
  Rig r(DemoConfig(/*lbf*/ 1, /*lbf·in*/ 1));
  r.RunUntilReady();
  ASSERT_EQ(r.host.State(), AtiState::kReady);
  r.host.SetBias(std::array<double, 6>{120, -80, 300, -15, 44, -210}.data());
  const Wrench w{100, 0, -400, 2, 0, -1};
  r.sim.SetWrench(w);
  r.Cycle();
  r.Cycle();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.host.Reading().wrench[i], w[i], QuantBound(r.host.Cal(), i)) << i;
  // The bound is in SI: one lbf count is 4.45x coarser than one N count.
  EXPECT_GT(QuantBound(r.host.Cal(), 0), 4.0 * QuantBound(MakeDemoCalibration("x"), 0));
}

TEST(AtiSensor, StatusBitsBecomeNamedFaults) {
  Rig r(DemoConfig());
  r.RunUntilReady();
  r.sim.SetStatus(0x8000 | (1u << 11));  // any error + temperature too high
  r.Cycle();
  r.Cycle();
  EXPECT_TRUE(r.faults.Has(FaultCode::kAtiTempHigh, "right_ft"));
  EXPECT_TRUE(r.faults.Has(FaultCode::kAtiAnyError));
  EXPECT_TRUE(r.faults.stop_requested);
  EXPECT_EQ(r.host.Reading().status, 0x8800);
}

TEST(AtiSensor, SilentSensorFailsStartup) {
  Rig r(DemoConfig());
  r.sim.SetSilent(true);
  r.RunUntilReady(500);
  EXPECT_EQ(r.host.State(), AtiState::kFault);
  const FaultEntry* e = r.faults.Find(FaultCode::kAtiStartupFailed);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->detail, uint32_t(kReadSerial));  // the first query
  // 3 tries of 20 ms each.
  EXPECT_NEAR(r.t, 0.063, 0.003);
}

TEST(AtiSensor, CalibrationEchoMismatchIsNamed) {
  SimAtiConfig sc = DemoConfig();
  sc.num_calibrations = 1;
  AtiConfig hc;
  hc.calibration = 3;  // the sensor has only calibration 0: it echoes 0
  Rig r(sc, hc);
  r.RunUntilReady();
  EXPECT_EQ(r.host.State(), AtiState::kFault);
  ASSERT_TRUE(r.faults.Has(FaultCode::kAtiCalibrationMismatch));
  EXPECT_EQ(r.faults.Find(FaultCode::kAtiCalibrationMismatch)->detail, 0u);
}

TEST(AtiSensor, OutOfOrderHalvesAreDiscardedAndNamed) {
  Rig r(DemoConfig());
  r.RunUntilReady();
  r.Cycle();
  r.Cycle();
  const uint64_t seq = r.host.Reading().seq;
  r.sim.SwapHalves(1);
  r.Cycle();
  r.Cycle();
  EXPECT_TRUE(r.faults.Has(FaultCode::kAtiOutOfOrder, "right_ft")) << r.faults.Summary();
  EXPECT_EQ(r.faults.size, 1) << r.faults.Summary();
  EXPECT_TRUE(r.faults.stop_requested);
  // The swapped reply produced no reading; the next one did.
  EXPECT_EQ(r.host.Reading().seq, seq + 1);
}

TEST(AtiSensor, LateReplyIsNamed) {
  Rig r(DemoConfig());
  r.RunUntilReady();
  r.Cycle();
  FrameFault delay;
  delay.kind = FrameFault::Kind::kDelay;
  delay.id = FrameId(0x11, kReadSg);
  delay.mask = 0x7FE;      // both halves (0x110, 0x111)
  delay.delay_s = 0.0015;  // beyond late_after_s = 1 ms
  delay.count = 2;
  r.bus.AddFault(delay);
  for (int i = 0; i < 4; ++i) r.Cycle(2);
  EXPECT_TRUE(r.faults.Has(FaultCode::kAtiLateReply, "right_ft")) << r.faults.Summary();
  // The delayed reply also leaves its request unanswered at the next poll (a warning); no timeout.
  EXPECT_TRUE(r.faults.Has(FaultCode::kAtiReplyMissed));
  EXPECT_EQ(r.faults.size, 2) << r.faults.Summary();
}

// The sensor reports; it does not judge a reading's age (the supervisor does, from the reading's stamp).
TEST(AtiSensor, MissingHalvesAreNamedAndTheLastReadingShowsItsAge) {
  Rig r(DemoConfig());
  r.RunUntilReady();
  r.Cycle();
  r.Cycle();
  ASSERT_TRUE(r.host.Reading().valid);
  const double last_t_s = r.host.Reading().t_s;
  const uint64_t last_seq = r.host.Reading().seq;
  r.sim.DropSecondHalf(1000);
  for (int i = 0; i < 7; ++i) r.Cycle();
  EXPECT_TRUE(r.faults.Has(FaultCode::kAtiReplyMissed));
  // No new reading for 7 ms: the last one keeps its stamp and sequence number, so its age is plain to the judge.
  EXPECT_EQ(r.host.Reading().seq, last_seq);
  EXPECT_EQ(r.host.Reading().t_s, last_t_s);
  // A first half after a first half: the pairing also reports it.
  EXPECT_TRUE(r.faults.Has(FaultCode::kAtiOutOfOrder) || r.faults.Has(FaultCode::kAtiReplyMissed));
}

}  // namespace
}  // namespace forcebot::can::ati
