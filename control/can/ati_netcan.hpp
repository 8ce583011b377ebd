// ATI NETCANOEM force/torque sensor protocol (host side): frame codec, units, status bits, and the
// AtiSensor state machine (start-up queries, cyclic READ_SG polling, tare, start-up timeouts, reply pairing).
//
// Protocol (ATI manual 9610-05-1030 "Net CAN OEM"; the manual itself was not findable with the search
// tool, so the layout below is taken from two independent public drivers that cite it, and the rest
// is stated as an assumption where marked):
//   frame id = base_id << 4 | opcode, base_id 0..0x7F; every multi-byte field is big-endian.
//   0x0 READ_SG         request dlc 0 -> reply 0x0 dlc 8: status u16, SG0, SG2, SG4 (i16)
//                                        reply 0x1 dlc 6: SG1, SG3, SG5 (i16)
//   0x2 READ_MATRIX     request dlc 1: axis row r (0 Fx .. 5 Tz) -> replies 0x2, 0x3, 0x4, dlc 8 each:
//                       (C[r][0], C[r][1]), (C[r][2], C[r][3]), (C[r][4], C[r][5]) as float32
//   0x5 READ_SERIAL     -> dlc 8 ASCII
//   0x6 SET_CALIBRATION request dlc 1: index 0..15 -> echo dlc 1 (the now active index)
//   0x7 READ_COUNTS     -> dlc 8: counts per force u32, counts per torque u32
//   0x8 READ_UNITS      -> dlc 2: force unit code, torque unit code
//   0x9 READ_ADC        request dlc 1: index -> dlc 2 (diagnostic voltage)
//   0xC RESET (no reply), 0xD SET_BASE_ID (dlc 1), 0xE SET_BAUD (dlc 1: divisor)
//   0xF READ_FIRMWARE   -> dlc 4: major u8, minor u8, build u16
//   unit codes: force 1 lbf, 2 N, 3 klbf, 4 kN, 5 kgf, 6 gf; torque 1 lbf·in, 2 lbf·ft, 3 N·m, 4 N·mm,
//   5 kgf·cm, 6 kN·m.
//   status bits: 0 watchdog reset, 1 DAC/ADC check too high, 2 too low, 3 artificial analog ground out of
//   range, 4 supply too high, 5 supply too low, 6 bad active calibration, 7 EEPROM failure, 8 configuration
//   invalid, 11 sensor temperature too high, 12 too low, 14 CAN bus error, 15 any error; 9, 10, 13 are
//   reserved. Assumption (severity): bits 0 and 14 are warnings (informational / bus health, reported
//   separately), every other bit, and 15 alone, asks for a safe stop.
//
// Wrench law (host side; bias b from the tare, C the active matrix, Cp counts per unit, u the unit in SI):
//     w_i = u_i / Cp_i * sum_j C_ij (sg_j - b_j),  i = Fx, Fy, Fz (Cp = Cp_force, u = N per force unit),
//                                                   Tx, Ty, Tz (Cp = Cp_torque, u = N·m per torque unit)
//
// Rate: Process/Poll from the 1 kHz loop, time passed in (now_s); no clock, no blocking, no allocation
// after construction, no exceptions.
#pragma once

#include <cstdint>
#include <string>

#include "control/can/can_bus.hpp"
#include "control/can/io_faults.hpp"
#include "control/common/health.hpp"

namespace forcebot::can::ati {

enum Opcode : uint8_t {
  kReadSg = 0x0,
  kReadSgB = 0x1,
  kReadMatrix = 0x2,
  kReadMatrixB = 0x3,
  kReadMatrixC = 0x4,
  kReadSerial = 0x5,
  kSetCalibration = 0x6,
  kReadCounts = 0x7,
  kReadUnits = 0x8,
  kReadAdc = 0x9,
  kReset = 0xC,
  kSetBaseId = 0xD,
  kSetBaud = 0xE,
  kReadFirmware = 0xF,
};

constexpr uint32_t FrameId(int base_id, int opcode) { return (uint32_t(base_id) << 4) | uint32_t(opcode & 0xF); }
constexpr int BaseOf(uint32_t id) { return int((id >> 4) & 0x7F); }
constexpr int OpcodeOf(uint32_t id) { return int(id & 0xF); }
const char* OpcodeName(int opcode);

// SI factor of a unit code: N per force unit, N·m per torque unit; 0 if the code is unknown.
double ForceUnitToN(uint8_t code);
double TorqueUnitToNm(uint8_t code);
const char* ForceUnitName(uint8_t code);
const char* TorqueUnitName(uint8_t code);

// The status word's bits, their fault codes and severities.
struct StatusBit {
  int bit;
  FaultCode code;
  Severity severity;
  const char* text;
};
const StatusBit* StatusBits(int* count);
// Raise one fault per set bit (reserved bits -> kAtiReservedBit; 15 alone -> kAtiAnyError).
void RaiseStatusFaults(uint16_t status, const char* source, double t_s, RigIoFaults& faults);
// The sensor's verdict on a reading's status word, typed (control/common/health.hpp): a fault named by its first
// stop bit (FaultName of its code, e.g. "ati_supply_too_low"), else a warning named by its first warning bit
// (bits 0 and 14; bit 15 with only those), else ok. The same per-bit severities as RaiseStatusFaults.
Health StatusHealth(uint16_t status);
// The fault codes of the status bits (kAtiWatchdogReset .. kAtiAnyError).
constexpr bool IsStatusBitFault(FaultCode c) {
  return uint8_t(c) >= uint8_t(FaultCode::kAtiWatchdogReset) && uint8_t(c) <= uint8_t(FaultCode::kAtiAnyError);
}

struct Wrench {
  double fx_N = 0, fy_N = 0, fz_N = 0;
  double tx_Nm = 0, ty_Nm = 0, tz_Nm = 0;
  double operator[](int i) const;
  double& operator[](int i);
};

// What the sensor told us at start-up.
struct Calibration {
  float matrix[6][6] = {};          // active calibration matrix, rows Fx..Tz, columns SG0..SG5
  uint32_t counts_per_force = 0;
  uint32_t counts_per_torque = 0;
  uint8_t force_unit = 0;           // unit codes as sent
  uint8_t torque_unit = 0;
  uint8_t index = 0;                // active calibration
  char serial[9] = {};              // NUL-terminated
  uint8_t fw_major = 0, fw_minor = 0;
  uint16_t fw_build = 0;
  uint8_t rows_received = 0;        // bit r: matrix row r received
  bool counts_received = false, units_received = false;
  bool Complete() const;            // matrix, counts and known units
};

// w = diag(u_i / Cp_i) C (sg - bias), in N and N·m. Requires cal.Complete().
Wrench ComputeWrench(const Calibration& cal, const int16_t sg[6], const double bias[6]);

// ---- frame codec (shared by the host, the simulated sensor and the candump decoder) ----
CanFrame EncodeRequest(int base_id, int opcode);                       // dlc 0
CanFrame EncodeRequest(int base_id, int opcode, uint8_t arg);          // dlc 1
CanFrame EncodeSgA(int base_id, uint16_t status, const int16_t sg[6]);
CanFrame EncodeSgB(int base_id, const int16_t sg[6]);
bool DecodeSgA(const CanFrame& f, uint16_t& status, int16_t sg[6]);   // fills sg[0], sg[2], sg[4]
bool DecodeSgB(const CanFrame& f, int16_t sg[6]);                     // fills sg[1], sg[3], sg[5]
// Replies that carry calibration data: apply to `cal` (matrix rows need the requested row).
// Returns true if the frame was such a reply and was well-formed.
bool ApplyMatrixReply(const CanFrame& f, int row, Calibration& cal);  // opcodes 0x2..0x4, dlc 8
bool ApplyInfoReply(const CanFrame& f, Calibration& cal);             // opcodes 0x5, 0x6, 0x7, 0x8, 0xF

struct AtiConfig {
  std::string name = "ati";
  int base_id = 0x7F;
  int calibration = 0;
  double query_timeout_s = 0.02;    // start-up: each query's complete reply within this
  int query_retries = 2;            // start-up: resend a query this many times before giving up
  double late_after_s = 0.001;      // cyclic: a READ_SG reply half later than this after its request is late
};

struct AtiReading {
  Wrench wrench;                    // N, N·m, tared with the current bias
  uint16_t status = 0;
  int16_t sg[6] = {};
  double t_s = 0.0;                 // receive time of the second half
  double request_t_s = 0.0;         // when its READ_SG was sent
  uint64_t seq = 0;                 // complete readings so far
  bool valid = false;
};

enum class AtiState : uint8_t { kIdle, kStartup, kReady, kFault };
const char* AtiStateName(AtiState s);

class AtiSensor {
 public:
  AtiSensor(AtiConfig config, RigIoFaults* faults);

  // Start-up: serial, firmware, set calibration, matrix rows 0..5, counts, units; then kReady.
  void BeginStartup(double now_s);
  // Give it every received frame; true if the frame belongs to this sensor (id base_id << 4 | op).
  bool OnFrame(const CanFrame& frame);
  // Start-up queries and their timeouts. Call every cycle. (A reading's age and range are the supervisor's to
  // judge: the reading carries its receive stamp, t_s.)
  void Process(double now_s, CanBus& bus);
  // Cyclic: send READ_SG (first flags a previous request that never completed). Only in kReady.
  void Poll(double now_s, CanBus& bus);
  // Average the next n complete readings' gauges into the bias (the tare); the wrench is untared
  // (bias 0) until then.
  void BeginTare(int samples);
  bool TareDone() const { return tare_target_ > 0 && tare_count_ >= tare_target_; }
  void SetBias(const double bias[6]);
  const double* Bias() const { return bias_; }

  AtiState State() const { return state_; }
  const AtiReading& Reading() const { return reading_; }
  const Calibration& Cal() const { return cal_; }
  const AtiConfig& Config() const { return config_; }
  uint64_t Requests() const { return requests_; }

 private:
  enum class Await : uint8_t { kNone, kA, kB, kDiscard };
  void SendQuery(double now_s, CanBus& bus);
  void StepDone(double now_s, CanBus& bus);
  void Fail(FaultCode code, uint32_t detail);
  void OnSgA(const CanFrame& f);
  void OnSgB(const CanFrame& f);

  AtiConfig config_;
  RigIoFaults* faults_;
  AtiState state_ = AtiState::kIdle;
  Calibration cal_;
  // start-up
  int step_ = 0;                  // index into the query list
  int tries_ = 0;
  double query_t_s_ = 0.0;
  uint8_t got_ = 0;               // reply frames of the current query received (bit per frame)
  bool query_pending_ = false;    // a query must be (re)sent on the next Process
  double now_s_ = 0.0;
  // cyclic
  Await await_ = Await::kNone;
  double request_t_s_ = 0.0;
  uint16_t pend_status_ = 0;
  int16_t pend_sg_[6] = {};
  uint64_t requests_ = 0;
  AtiReading reading_;
  double bias_[6] = {};
  double tare_sum_[6] = {};
  int tare_count_ = 0, tare_target_ = 0;
};

}  // namespace forcebot::can::ati
