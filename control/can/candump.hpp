// candump captures: parsing `candump -l` log lines and decoding a capture of the rig's buses into force and
// drive rows (functions only; the `forcebot can decode` command wires them to files).
//
// Line format (can-utils log format): `(1700000000.123456) can0 123#DEADBEEF`
//   id: 3 hex digits (11-bit) or 8 hex digits (29-bit; with bit 0x20000000 set it is an error frame);
//   data: 0..8 hex byte pairs; `123#R` or `123#R4` is a remote frame (optional dlc digit);
//   an optional trailing `T`/`R` (direction) is accepted; blank lines and lines starting with '#' are skipped.
//   CAN FD lines (`123##...`) are refused by ParseCandumpLine; ParseCandump skips them and counts them.
// Decoding: the ATI calibration (matrix rows, counts per unit, unit codes, serial) is learned from the
// capture's own start-up replies, as the rig does live; each complete READ_SG reply pair gives one force
// row, untared unless tare_seconds asks for a bias = mean gauges of the first tare_seconds of readings;
// forces in N and N·m from the unit codes. Drive rows decode the TPDOs through the layout's PDO maps, plus
// EMCY and NMT-state events. Bad input throws forcebot::InputError naming origin:line.
// Not real-time code.
#pragma once

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "control/can/ati_netcan.hpp"
#include "control/can/bus_layout.hpp"
#include "control/can/can_bus.hpp"
#include "control/can/cia402.hpp"

namespace forcebot::can {

struct CandumpRecord {
  std::string iface;
  CanFrame frame;   // frame.t_s = the line's timestamp
  int line = 0;     // 1-based line number in the capture
};

// Parse one line. false for a blank or comment line; throws InputError "origin:line: ..." if malformed.
bool ParseCandumpLine(const std::string& text, int line_no, const std::string& origin, CandumpRecord* out);
// What ParseCandump skipped that is not a comment.
struct CandumpParseNotes {
  int fd_lines = 0;        // CAN FD frames (`id##flags data`): not on the rig's classic CAN buses
  int first_fd_line = 0;
};
std::vector<CandumpRecord> ParseCandump(std::istream& in, const std::string& origin,
                                        CandumpParseNotes* notes = nullptr);
// One `candump -l` line for a frame (for writing captures, e.g. from MemoryBus::Trace()).
std::string FormatCandumpLine(const CanFrame& f, const std::string& iface);

struct DecodeOptions {
  const BusLayout* layout = nullptr;
  std::string bus;                         // layout bus name or interface; empty: every bus, by interface
  std::map<Foot, int> ati_base;            // overrides of the sensors' base ids, per foot
  double tare_seconds = 0.0;               // > 0: bias from the first tare_seconds of readings per sensor
  std::string origin = "capture";          // the capture's file name, for messages ("file:line: ...")
  cia402::DriveUnits units_x, units_z;
};

struct ForceRow {
  double t_s = 0;
  Foot foot = Foot::kRight;
  ati::Wrench wrench;                      // N, N·m
  uint16_t status = 0;
  int line = 0;                            // line of the second reply half
};

struct DriveRow {
  double t_s = 0;
  std::string drive;
  Foot foot = Foot::kRight;
  Axis axis = Axis::kX;
  uint16_t statusword = 0;
  cia402::DriveState state = cia402::DriveState::kNotReadyToSwitchOn;
  double position_m = 0, velocity_mps = 0;
  uint32_t digital_inputs = 0;
  std::string event;                       // "", "emcy 0x8611 following_error", "nmt operational", ...
};

struct DecodeResult {
  std::vector<ForceRow> forces;
  std::vector<DriveRow> drives;
  std::vector<std::string> notes;          // what was learned (serials, calibrations), what was skipped
};

// Throws InputError naming the capture when no record is on a bus of the layout (and the interfaces seen), when a
// sensor's calibration has a non-finite value, or a READ_SG reply comes before its calibration. Timestamps that
// go backwards are kept in capture order for the drive rows, force rows are sorted by time, and a note says so.
DecodeResult DecodeCandump(const std::vector<CandumpRecord>& records, const DecodeOptions& options);
// t_s,foot,fx_N,fy_N,fz_N,tx_Nm,ty_Nm,tz_Nm,status
void WriteForcesCsv(const DecodeResult& r, std::ostream& out);
// t_s,drive,foot,axis,statusword,state,position_m,velocity_mps,digital_inputs,event
void WriteDrivesCsv(const DecodeResult& r, std::ostream& out);

}  // namespace forcebot::can
