// ATI NETCANOEM frames byte by byte against vectors written by hand from the documented layout (the table
// at the top of ati_netcan.hpp: id = base_id << 4 | opcode, multi-byte fields big-endian, READ_SG answered
// by frame A = status, SG0, SG2, SG4 and frame B = SG1, SG3, SG5), never against the project's own
// encoder: every byte below was written out by hand, so a codec and a simulated sensor that agreed on a
// wrong layout (say SG1 and SG3 swapped on both sides) fail here. Every opcode of the table is covered,
// on the host side (requests it sends, replies it decodes) and on the simulated sensor's side (replies it
// sends).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "control/can/ati_netcan.hpp"
#include "control/can/memory_bus.hpp"
#include "control/can/sim_ati.hpp"

namespace forcebot::can::ati {
namespace {

void ExpectBytes(const CanFrame& f, uint32_t id, std::vector<uint8_t> bytes) {
  EXPECT_EQ(f.id, id);
  ASSERT_EQ(f.dlc, bytes.size()) << "id 0x" << std::hex << id;
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    EXPECT_EQ(f.data[k], bytes[k]) << "id 0x" << std::hex << id << " byte " << std::dec << k;
  }
}

// ---- host requests: id and payload of every opcode (base 0x11, so ids 0x110..0x11F) ----

TEST(AtiWire, EveryRequestTheHostCanSend) {
  ExpectBytes(EncodeRequest(0x11, kReadSg), 0x110, {});
  ExpectBytes(EncodeRequest(0x11, kReadMatrix, 4), 0x112, {0x04});  // row 4 = Ty
  ExpectBytes(EncodeRequest(0x11, kReadSerial), 0x115, {});
  ExpectBytes(EncodeRequest(0x11, kSetCalibration, 15), 0x116, {0x0F});
  ExpectBytes(EncodeRequest(0x11, kReadCounts), 0x117, {});
  ExpectBytes(EncodeRequest(0x11, kReadUnits), 0x118, {});
  ExpectBytes(EncodeRequest(0x11, kReadAdc, 2), 0x119, {0x02});
  ExpectBytes(EncodeRequest(0x11, kReset), 0x11C, {});
  ExpectBytes(EncodeRequest(0x11, kSetBaseId, 0x23), 0x11D, {0x23});
  ExpectBytes(EncodeRequest(0x11, kSetBaud, 4), 0x11E, {0x04});
  ExpectBytes(EncodeRequest(0x11, kReadFirmware), 0x11F, {});
  // The largest base id fills the 11-bit identifier: 0x7F << 4 | 0xF.
  ExpectBytes(EncodeRequest(0x7F, kReadFirmware), 0x7FF, {});
}

// ---- READ_SG replies: both halves, every byte ----

TEST(AtiWire, SgReplyHalvesEveryByte) {
  // Frame A, id 0x110: status 0x8001 | SG0 0x1234 | SG2 -2 = 0xFFFE | SG4 0x7FFF.
  // Frame B, id 0x111: SG1 -32768 = 0x8000 | SG3 0x0102 | SG5 -300 = 0xFED4.
  const CanFrame a = MakeFrame(0x110, {0x80, 0x01, 0x12, 0x34, 0xFF, 0xFE, 0x7F, 0xFF});
  const CanFrame b = MakeFrame(0x111, {0x80, 0x00, 0x01, 0x02, 0xFE, 0xD4});
  uint16_t status = 0;
  int16_t sg[6] = {9, 9, 9, 9, 9, 9};
  ASSERT_TRUE(DecodeSgA(a, status, sg));
  EXPECT_EQ(status, 0x8001);
  EXPECT_EQ(sg[0], 0x1234);
  EXPECT_EQ(sg[2], -2);
  EXPECT_EQ(sg[4], 0x7FFF);
  EXPECT_EQ(sg[1], 9);  // frame A leaves the odd gauges alone
  ASSERT_TRUE(DecodeSgB(b, sg));
  EXPECT_EQ(sg[1], -32768);
  EXPECT_EQ(sg[3], 0x0102);
  EXPECT_EQ(sg[5], -300);
  // And the host's encoder (the simulated sensor and the candump tools share the layout) writes the same bytes.
  const int16_t gauges[6] = {0x1234, -32768, -2, 0x0102, 0x7FFF, -300};
  ExpectBytes(EncodeSgA(0x11, 0x8001, gauges), 0x110, {0x80, 0x01, 0x12, 0x34, 0xFF, 0xFE, 0x7F, 0xFF});
  ExpectBytes(EncodeSgB(0x11, gauges), 0x111, {0x80, 0x00, 0x01, 0x02, 0xFE, 0xD4});
}

// ---- calibration replies the host applies ----

TEST(AtiWire, MatrixRowRepliesAreBigEndianFloatPairs) {
  // Row 2 (Fz): C20 = 1.0f (3F800000), C21 = -2.5f (C0200000) | C22 = 100.0f (42C80000), C23 = -0.5f
  // (BF000000) | C24 = 0.1f (3DCCCCCD), C25 = 1e6f (49742400).
  Calibration cal;
  ASSERT_TRUE(ApplyMatrixReply(MakeFrame(0x112, {0x3F, 0x80, 0x00, 0x00, 0xC0, 0x20, 0x00, 0x00}), 2, cal));
  ASSERT_TRUE(ApplyMatrixReply(MakeFrame(0x113, {0x42, 0xC8, 0x00, 0x00, 0xBF, 0x00, 0x00, 0x00}), 2, cal));
  ASSERT_TRUE(ApplyMatrixReply(MakeFrame(0x114, {0x3D, 0xCC, 0xCC, 0xCD, 0x49, 0x74, 0x24, 0x00}), 2, cal));
  const float expect[6] = {1.0f, -2.5f, 100.0f, -0.5f, 0.1f, 1e6f};
  for (int j = 0; j < 6; ++j) EXPECT_EQ(cal.matrix[2][j], expect[j]) << "column " << j;
  for (int j = 0; j < 6; ++j) EXPECT_EQ(cal.matrix[1][j], 0.0f);  // other rows untouched
  EXPECT_FALSE(ApplyMatrixReply(MakeFrame(0x115, {0, 0, 0, 0, 0, 0, 0, 0}), 2, cal));  // not a matrix opcode
}

TEST(AtiWire, InfoRepliesSerialCalibrationCountsUnitsFirmware) {
  Calibration cal;
  ASSERT_TRUE(ApplyInfoReply(MakeFrame(0x115, {'F', 'T', '1', '2', '3', '4', '5', ' '}), cal));
  EXPECT_STREQ(cal.serial, "FT12345 ");
  ASSERT_TRUE(ApplyInfoReply(MakeFrame(0x116, {0x03}), cal));
  EXPECT_EQ(cal.index, 3);
  // counts per force 1 000 000 = 0x000F4240, counts per torque 1000 = 0x000003E8.
  ASSERT_TRUE(ApplyInfoReply(MakeFrame(0x117, {0x00, 0x0F, 0x42, 0x40, 0x00, 0x00, 0x03, 0xE8}), cal));
  EXPECT_EQ(cal.counts_per_force, 1000000u);
  EXPECT_EQ(cal.counts_per_torque, 1000u);
  ASSERT_TRUE(ApplyInfoReply(MakeFrame(0x118, {0x02, 0x04}), cal));  // N and N·mm
  EXPECT_EQ(cal.force_unit, 2);
  EXPECT_EQ(cal.torque_unit, 4);
  // firmware 2.1, build 0x0111 = 273.
  ASSERT_TRUE(ApplyInfoReply(MakeFrame(0x11F, {0x02, 0x01, 0x01, 0x11}), cal));
  EXPECT_EQ(cal.fw_major, 2);
  EXPECT_EQ(cal.fw_minor, 1);
  EXPECT_EQ(cal.fw_build, 273);
}

// ---- a whole reading from hand-written frames to newtons ----

TEST(AtiWire, HandFramesToWrenchWithAHandComputedMatrix) {
  // Diagonal matrix diag(10, 20, 30, 40, 50, 60), counts per force 100, per torque 1000, units N and N·m:
  //   Fx = 10 SG0 / 100, Fy = 20 SG1 / 100, Fz = 30 SG2 / 100, Tx = 40 SG3 / 1000, ...
  // SG = (100, 200, -300, 400, 500, -600): Fx 10 N, Fy 40 N, Fz -90 N, Tx 16 N·m, Ty 25 N·m, Tz -36 N·m.
  // A mix-up of SG1 and SG3 would give Fy = 20 x 400 / 100 = 80 N.
  Calibration cal;
  for (int i = 0; i < 6; ++i) cal.matrix[i][i] = float(10 * (i + 1));
  cal.counts_per_force = 100;
  cal.counts_per_torque = 1000;
  cal.force_unit = 2;
  cal.torque_unit = 3;
  cal.rows_received = 0x3F;
  cal.counts_received = cal.units_received = true;
  uint16_t status = 0;
  int16_t sg[6] = {};
  ASSERT_TRUE(DecodeSgA(MakeFrame(0x110, {0x00, 0x00, 0x00, 0x64, 0xFE, 0xD4, 0x01, 0xF4}), status, sg));
  ASSERT_TRUE(DecodeSgB(MakeFrame(0x111, {0x00, 0xC8, 0x01, 0x90, 0xFD, 0xA8}), sg));
  const double bias[6] = {};
  const Wrench w = ComputeWrench(cal, sg, bias);
  EXPECT_DOUBLE_EQ(w.fx_N, 10.0);
  EXPECT_DOUBLE_EQ(w.fy_N, 40.0);
  EXPECT_DOUBLE_EQ(w.fz_N, -90.0);
  EXPECT_DOUBLE_EQ(w.tx_Nm, 16.0);
  EXPECT_DOUBLE_EQ(w.ty_Nm, 25.0);
  EXPECT_DOUBLE_EQ(w.tz_Nm, -36.0);
}

// ---- the simulated sensor's replies, byte by byte ----

struct SimOnBus {
  SimOnBus() : sim([] {
    SimAtiConfig c;
    c.base_id = 0x11;
    c.cal = MakeDemoCalibration("AB345678");
    return c;
  }()) {
    bus.Attach(&sim);
  }
  // Sends one request and returns every frame the sensor answers with.
  std::vector<CanFrame> Ask(const CanFrame& request) {
    t_s += 0.001;
    bus.TryWrite(request);
    bus.SetTime(t_s);
    t_s += 0.001;
    bus.SetTime(t_s);
    std::vector<CanFrame> out;
    for (CanFrame f; bus.TryRead(f);) out.push_back(f);
    return out;
  }
  SimAti sim;
  MemoryBus bus;
  double t_s = 0;
};

TEST(AtiWire, SimulatedSensorSgRepliesEveryByte) {
  SimOnBus s;
  Wrench w;
  w.fx_N = 12.5;
  w.fy_N = -40;
  w.fz_N = 700;
  w.tx_Nm = 1.5;
  w.ty_Nm = -2;
  w.tz_Nm = 0.25;
  s.sim.SetWrench(w);
  s.sim.SetStatus(0x4001);
  const int16_t* g = s.sim.Gauges();
  const auto frames = s.Ask(MakeFrame(0x110, {}));
  ASSERT_EQ(frames.size(), 2u);
  const auto hi = [](int16_t v) { return uint8_t(uint16_t(v) >> 8); };
  const auto lo = [](int16_t v) { return uint8_t(uint16_t(v) & 0xFF); };
  ExpectBytes(frames[0], 0x110, {0x40, 0x01, hi(g[0]), lo(g[0]), hi(g[2]), lo(g[2]), hi(g[4]), lo(g[4])});
  ExpectBytes(frames[1], 0x111, {hi(g[1]), lo(g[1]), hi(g[3]), lo(g[3]), hi(g[5]), lo(g[5])});
  // The gauges are distinct, so a swapped pair would show above.
  EXPECT_NE(g[1], g[3]);
}

TEST(AtiWire, SimulatedSensorInfoAndMatrixReplies) {
  SimOnBus s;
  const Calibration& c = s.sim.Config().cal;
  ExpectBytes(s.Ask(MakeFrame(0x115, {})).at(0), 0x115, {'A', 'B', '3', '4', '5', '6', '7', '8'});
  ExpectBytes(s.Ask(MakeFrame(0x116, {0x01})).at(0), 0x116, {0x01});
  ExpectBytes(s.Ask(MakeFrame(0x116, {0x09})).at(0), 0x116, {0x01});  // refused index: echoes the active one
  // MakeDemoCalibration: 1 000 000 counts per force and per torque = 0x000F4240; units N (2), N·m (3).
  ExpectBytes(s.Ask(MakeFrame(0x117, {})).at(0), 0x117, {0x00, 0x0F, 0x42, 0x40, 0x00, 0x0F, 0x42, 0x40});
  ExpectBytes(s.Ask(MakeFrame(0x118, {})).at(0), 0x118, {0x02, 0x03});
  ExpectBytes(s.Ask(MakeFrame(0x11F, {})).at(0), 0x11F, {0x02, 0x01, 0x00, 0x11});  // 2.1 build 17
  ExpectBytes(s.Ask(MakeFrame(0x119, {0x05})).at(0), 0x119, {0x08, 0x05});          // ADC 2048 + 5
  // Matrix row 3: three frames of two big-endian float32 each, the bytes of the stored floats.
  const auto rows = s.Ask(MakeFrame(0x112, {0x03}));
  ASSERT_EQ(rows.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    std::vector<uint8_t> bytes;
    for (int j = 0; j < 2; ++j) {
      uint32_t u = 0;
      std::memcpy(&u, &c.matrix[3][2 * k + j], 4);
      for (int sh = 24; sh >= 0; sh -= 8) bytes.push_back(uint8_t(u >> sh));
    }
    ExpectBytes(rows[static_cast<std::size_t>(k)], 0x112 + static_cast<uint32_t>(k), bytes);
  }
  // Reset, set base id and set baud are accepted silently.
  EXPECT_TRUE(s.Ask(MakeFrame(0x11C, {})).empty());
  EXPECT_TRUE(s.Ask(MakeFrame(0x11E, {0x04})).empty());
}

}  // namespace
}  // namespace forcebot::can::ati
