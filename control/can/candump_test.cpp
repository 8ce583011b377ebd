// Tests of candump parsing (every line form, malformed lines with their line numbers) and of the capture
// decoder on a capture written by the simulated rig (start-up + cycles): calibration learned from the
// capture, forces in N and N·m with and without tare, drive rows with states, positions and EMCY events.
#include "control/can/candump.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "control/can/rig_io.hpp"
#include "control/can/sim_can_devices.hpp"
#include "control/common/input_error.hpp"

namespace forcebot::can {
namespace {

const std::string kDefault = std::string(FORCEBOT_SOURCE_DIR) + "/control/can/default_bus.yaml";

CandumpRecord Parse(const std::string& line) {
  CandumpRecord r;
  EXPECT_TRUE(ParseCandumpLine(line, 1, "t.log", &r)) << line;
  return r;
}

std::string ErrorOf(const std::string& text) {
  std::istringstream in(text);
  try {
    ParseCandump(in, "capture.log");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CandumpParse, EveryLineForm) {
  CandumpRecord r = Parse("(1700000000.123456) can0 123#DEADBEEF");
  EXPECT_EQ(r.iface, "can0");
  EXPECT_NEAR(r.frame.t_s, 1700000000.123456, 1e-6);
  EXPECT_EQ(r.frame.id, 0x123u);
  EXPECT_EQ(r.frame.dlc, 4);
  EXPECT_EQ(r.frame.data[0], 0xDE);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  r = Parse("(0.5) vcan1 080#");
  EXPECT_EQ(r.frame.dlc, 0);
  r = Parse("(1.000000) can0 701#R");
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.dlc, 0);
  r = Parse("(1.000000) can0 701#R1");
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.dlc, 1);
  r = Parse("(1.000000) can0 18FF50E5#0102");
  EXPECT_TRUE(r.frame.ext);
  EXPECT_EQ(r.frame.id, 0x18FF50E5u);
  r = Parse("(1.000000) can0 20000040#0000000000000000");
  EXPECT_TRUE(r.frame.err);
  EXPECT_EQ(r.frame.id, kErrBusOff);
  r = Parse("  (2.25) can1 7FF#0011223344556677 T  ");
  EXPECT_EQ(r.frame.dlc, 8);
  EXPECT_EQ(r.frame.data[7], 0x77);
  CandumpRecord skip;
  EXPECT_FALSE(ParseCandumpLine("", 1, "t", &skip));
  EXPECT_FALSE(ParseCandumpLine("# a comment", 2, "t", &skip));
}

TEST(CandumpParse, MalformedLinesNameTheLine) {
  const std::string good = "(1.0) can0 123#00\n";
  EXPECT_NE(ErrorOf(good + "1.0 can0 123#00\n").find("capture.log:2: malformed candump line (no '(' timestamp)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(good + good + "(1.0) can0 12G#00\n").find("capture.log:3:"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0 123#ABC\n").find("data 'ABC' is not 0..8 hex byte pairs"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0 123#001122334455667788\n").find("not 0..8 hex byte pairs"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0 1234#00\n").find("id '1234' is not 3 or 8 hex digits"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0 800#00\n").find("above 0x7FF"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0 123##1DEAD\n").find("CAN FD frames are not supported"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0\n").find("missing interface or frame"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0 123#00 extra words\n").find("unexpected text"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.x) can0 123#00\n").find("timestamp '1.x'"), std::string::npos);
  EXPECT_NE(ErrorOf("(1.0) can0 123-00\n").find("no '#'"), std::string::npos);
  EXPECT_EQ(ErrorOf(good + "\n# note\n" + good), "");
}

TEST(CandumpFormat, RoundTrips) {
  for (const CanFrame& f : {MakeFrame(0x181, {1, 2, 3, 4, 5, 6}), MakeFrame(0x080, {})}) {
    CanFrame g = f;
    g.t_s = 12.345678;
    const CandumpRecord r = Parse(FormatCandumpLine(g, "can1"));
    EXPECT_EQ(r.iface, "can1");
    EXPECT_EQ(r.frame.id, f.id);
    EXPECT_EQ(r.frame.dlc, f.dlc);
    EXPECT_NEAR(r.frame.t_s, 12.345678, 1e-9);
  }
  CanFrame e;
  e.err = true;
  e.id = kErrController;
  e.dlc = 8;
  EXPECT_EQ(FormatCandumpLine(e, "can0"), "(0.000000) can0 20000004#0000000000000000");
  CanFrame r;
  r.id = 0x701;
  r.rtr = true;
  EXPECT_EQ(FormatCandumpLine(r, "can0"), "(0.000000) can0 701#R");
}

// A capture of the simulated rig: start-up, 0.1 s unloaded, then a constant wrench and commands, then an
// EMCY on left_z.
struct Capture {
  Capture() : layout(LoadBusLayout(kDefault)), sim(layout) {
    RigIoOptions o;
    o.units_x = cia402::DriveUnits{8388608, 3.0, 0.129};
    o.units_z = cia402::DriveUnits{8388608, 10.0, 0.239};
    RigIo rig(layout, sim.Buses(), o);
    sim.EnableTrace(true);
    rig.BeginStartup(t);
    auto step = [&] {
      t += 0.001;
      sim.SetTime(t);
      rig.Process(t);
    };
    while (rig.Phase() != RigIoPhase::kRunning && t < 3.0) step();
    t_running = t;
    for (int i = 0; i < 100; ++i) step();
    load_t = t;
    sim.Ati(Foot::kRight).SetWrench(w_right);
    sim.Ati(Foot::kLeft).SetWrench(w_left);
    RigIoCommands c;
    c.v_drive_mps[{Foot::kRight, Axis::kX}] = 0.2;
    c.v_drive_mps[{Foot::kLeft, Axis::kZ}] = -0.1;
    rig.SetCommands(c);
    for (int i = 0; i < 200; ++i) step();
    sim.Drive(Foot::kLeft, Axis::kZ).InjectFault(0x7121);
    for (int i = 0; i < 20; ++i) step();
    text = sim.CandumpCapture();
  }
  BusLayout layout;
  SimCanDevices sim;
  double t = 0.0, t_running = 0.0, load_t = 0.0;
  const ati::Wrench w_right{12.5, -7.0, 640.0, 1.25, -2.0, 0.4};
  const ati::Wrench w_left{-3.0, 22.0, 380.0, -0.8, 0.6, -0.1};
  std::string text;
};

const Capture& TheCapture() {
  static const Capture c;
  return c;
}

DecodeOptions Options(const Capture& c) {
  DecodeOptions o;
  o.layout = &c.layout;
  o.units_x = cia402::DriveUnits{8388608, 3.0, 0.129};
  o.units_z = cia402::DriveUnits{8388608, 10.0, 0.239};
  return o;
}

double QuantBound(const ati::Calibration& c, int i) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += std::fabs(double(c.matrix[i][j]));
  const double u = i < 3 ? ati::ForceUnitToN(c.force_unit) : ati::TorqueUnitToNm(c.torque_unit);
  return 0.5 * u / (i < 3 ? c.counts_per_force : c.counts_per_torque) * s + 1e-9;
}

TEST(CandumpDecode, LearnsCalibrationAndTaresFromTheCapture) {
  const Capture& c = TheCapture();
  std::istringstream in(c.text);
  const auto records = ParseCandump(in, "sim.log");
  ASSERT_GT(records.size(), 3000u);
  DecodeOptions o = Options(c);
  o.tare_seconds = 0.02;  // the first readings are unloaded (taring, then 100 ms of running)
  const DecodeResult r = DecodeCandump(records, o);
  bool right_note = false;
  for (const auto& n : r.notes) right_note = right_note || n.find("ATI right_ft base 0x11: serial 'FT-R-001'") == 0;
  EXPECT_TRUE(right_note);
  size_t loaded = 0, unloaded = 0;
  for (const auto& f : r.forces) {
    const ati::Wrench& want = f.t_s < c.load_t - 1e-9 ? ati::Wrench{} : (f.foot == Foot::kRight ? c.w_right : c.w_left);
    const ati::Calibration cal = ati::MakeDemoCalibration("x");
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(f.wrench[i], want[i], QuantBound(cal, i)) << "line " << f.line << " axis " << i;
    (f.t_s < c.load_t ? unloaded : loaded) += 1;
    EXPECT_EQ(f.status, 0);
  }
  EXPECT_GT(unloaded, 50u);
  EXPECT_GE(loaded, 2u * 110u);  // both feet, every 2nd cycle over >= 220 ms
  std::ostringstream csv;
  WriteForcesCsv(r, csv);
  EXPECT_EQ(csv.str().substr(0, csv.str().find('\n')), "t_s,foot,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm,status");
}

TEST(CandumpDecode, UntaredForcesCarryTheGaugeOffset) {
  const Capture& c = TheCapture();
  std::istringstream in(c.text);
  const DecodeResult r = DecodeCandump(ParseCandump(in, "sim.log"), Options(c));
  ASSERT_FALSE(r.forces.empty());
  // The sensor's zero offset read through its calibration: far from zero while unloaded.
  EXPECT_GT(std::fabs(r.forces.front().wrench.fz_N) + std::fabs(r.forces.front().wrench.fx_N), 10.0);
}

TEST(CandumpDecode, DriveRowsShowStatesPositionsAndEmcy) {
  const Capture& c = TheCapture();
  std::istringstream in(c.text);
  const DecodeResult r = DecodeCandump(ParseCandump(in, "sim.log"), Options(c));
  bool enabled = false, emcy = false, nmt = false;
  double x_first = NAN, x_last = NAN;
  for (const auto& d : r.drives) {
    enabled = enabled || (d.drive == "right_x" && d.state == cia402::DriveState::kOperationEnabled);
    if (d.drive == "left_z" && d.event == "emcy 0x7121 motor_blocked") emcy = true;
    nmt = nmt || d.event == "nmt operational";
    if (d.drive == "right_x" && d.event.empty()) {
      if (std::isnan(x_first)) x_first = d.position_m;
      x_last = d.position_m;
    }
  }
  EXPECT_TRUE(enabled);
  EXPECT_TRUE(emcy);
  EXPECT_TRUE(nmt);
  EXPECT_NEAR(x_last - x_first, 0.2 * 0.22, 0.01);  // 0.2 m/s for ~220 ms
  std::ostringstream csv;
  WriteDrivesCsv(r, csv);
  EXPECT_NE(csv.str().find(",left_z,left,z,"), std::string::npos);
  EXPECT_NE(csv.str().find("fault,"), std::string::npos);
}

TEST(CandumpDecode, NoCalibrationInTheCaptureIsAnError) {
  const Capture& c = TheCapture();
  // Drop everything before the drives were running: no READ_MATRIX replies are left.
  std::istringstream in(c.text);
  std::vector<CandumpRecord> late;
  for (const auto& rec : ParseCandump(in, "sim.log")) {
    if (rec.frame.t_s > c.t_running) late.push_back(rec);
  }
  try {
    DecodeCandump(late, Options(c));
    FAIL() << "decoded without a calibration";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("before its calibration was complete"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("capture:"), std::string::npos) << e.what();  // the default origin
  }
}

TEST(CandumpDecode, BaseOverrideAndBusSelection) {
  const Capture& c = TheCapture();
  std::istringstream in(c.text);
  const auto records = ParseCandump(in, "sim.log");
  DecodeOptions o = Options(c);
  o.bus = "left";
  const DecodeResult r = DecodeCandump(records, o);
  for (const auto& f : r.forces) EXPECT_EQ(f.foot, Foot::kLeft);
  for (const auto& d : r.drives) EXPECT_EQ(d.foot, Foot::kLeft);
  EXPECT_FALSE(r.forces.empty());
  o.ati_base[Foot::kLeft] = 0x33;  // wrong base: the left sensor is not found
  const DecodeResult none = DecodeCandump(records, o);
  EXPECT_TRUE(none.forces.empty());
}

// Issue 11, item 8: a capture that gives no data, a bad calibration, long rows, backwards time, CAN FD lines.
std::string DecodeError(const std::vector<CandumpRecord>& records, const DecodeOptions& o) {
  try {
    DecodeCandump(records, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CandumpDecode, NothingToDecodeIsAnErrorNamingTheFile) {
  const Capture& c = TheCapture();
  DecodeOptions o = Options(c);
  o.origin = "empty.log";
  EXPECT_NE(DecodeError({}, o).find("empty.log: no CAN frames in the capture"), std::string::npos);
  std::istringstream in("(1.000000) vcan7 123#00\n(1.001000) vcan7 181#00\n");
  o.origin = "other.log";
  const std::string e = DecodeError(ParseCandump(in, "other.log"), o);
  EXPECT_NE(e.find("other.log: none of its 2 frames is on an interface of the layout (can0, can1); seen: vcan7"),
            std::string::npos)
      << e;
}

TEST(CandumpDecode, ANonFiniteCalibrationIsAnErrorNotNanRows) {
  const Capture& c = TheCapture();
  std::istringstream in(c.text);
  auto records = ParseCandump(in, "sim.log");
  const int base = c.layout.buses[0].ati[0].base_id;
  bool poisoned = false;
  for (auto& r : records) {
    if (r.iface == c.layout.buses[0].interface && ati::BaseOf(r.frame.id) == base &&
        ati::OpcodeOf(r.frame.id) == ati::kReadMatrix && r.frame.dlc == 8) {
      const uint8_t nan_be[4] = {0x7F, 0xC0, 0x00, 0x00};  // IEEE 754 single quiet NaN, big-endian as ATI sends
      std::copy(nan_be, nan_be + 4, r.frame.data);
      poisoned = true;
      break;
    }
  }
  ASSERT_TRUE(poisoned);
  DecodeOptions o = Options(c);
  o.origin = "nan.log";
  const std::string e = DecodeError(records, o);
  EXPECT_NE(e.find("nan.log: ATI " + c.layout.buses[0].ati[0].name +
                   ": the calibration matrix in the capture has a non-finite value"),
            std::string::npos)
      << e;
}

TEST(CandumpDecode, BackwardTimeIsSaidAndRowsAreWholeLines) {
  const Capture& c = TheCapture();
  std::istringstream in(c.text);
  auto records = ParseCandump(in, "sim.log");
  records.back().frame.t_s = records[records.size() - 2].frame.t_s - 0.5;  // one step back in time
  const DecodeResult r = DecodeCandump(records, Options(c));
  bool said = false;
  for (const auto& n : r.notes) said |= n.find("timestamps go backwards 1 time(s), first at capture:") == 0;
  EXPECT_TRUE(said);
  // A row longer than any fixed buffer stays one line.
  DecodeResult big;
  DriveRow d;
  d.drive = std::string(500, 'd');
  d.event = std::string(400, 'e');
  big.drives = {d, d};
  std::ostringstream out;
  WriteDrivesCsv(big, out);
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  EXPECT_NE(text.find(std::string(400, 'e') + "\n"), std::string::npos);
}

TEST(CandumpParse, CanFdLinesAreSkippedAndCounted) {
  std::istringstream in("(1.0) can0 123#00\n(1.1) can0 123##1DEAD\n(1.2) can0 124##0BEEF\n(1.3) can0 123#01\n");
  CandumpParseNotes notes;
  const auto records = ParseCandump(in, "fd.log", &notes);
  EXPECT_EQ(records.size(), 2u);
  EXPECT_EQ(notes.fd_lines, 2);
  EXPECT_EQ(notes.first_fd_line, 2);
}

TEST(CandumpParse, BinaryBytesAreNotEchoedRaw) {
  const std::string e = ErrorOf("(1.0) can0 12\x1b[2J#00\n");
  EXPECT_NE(e.find("\\x1B[2J"), std::string::npos) << e;
  EXPECT_EQ(e.find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace forcebot::can
