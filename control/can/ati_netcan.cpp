// ATI NETCANOEM host side: codec, units, status bits, AtiSensor (see ati_netcan.hpp for the protocol).
#include "control/can/ati_netcan.hpp"

#include <cmath>
#include <cstring>
#include <utility>

namespace forcebot::can::ati {

const char* OpcodeName(int opcode) {
  switch (opcode) {
    case kReadSg: return "read_sg";
    case kReadSgB: return "read_sg_b";
    case kReadMatrix: return "read_matrix";
    case kReadMatrixB: return "read_matrix_b";
    case kReadMatrixC: return "read_matrix_c";
    case kReadSerial: return "read_serial";
    case kSetCalibration: return "set_calibration";
    case kReadCounts: return "read_counts";
    case kReadUnits: return "read_units";
    case kReadAdc: return "read_adc";
    case kReset: return "reset";
    case kSetBaseId: return "set_base_id";
    case kSetBaud: return "set_baud";
    case kReadFirmware: return "read_firmware";
    default: return "unknown";
  }
}

double ForceUnitToN(uint8_t code) {
  switch (code) {
    case 1: return 4.4482216152605;      // lbf
    case 2: return 1.0;                  // N
    case 3: return 4448.2216152605;      // klbf
    case 4: return 1000.0;               // kN
    case 5: return 9.80665;              // kgf
    case 6: return 0.00980665;           // gf
    default: return 0.0;
  }
}
double TorqueUnitToNm(uint8_t code) {
  switch (code) {
    case 1: return 0.1129848290276167;   // lbf·in = 4.4482216152605 N * 0.0254 m
    case 2: return 1.3558179483314004;   // lbf·ft = 4.4482216152605 N * 0.3048 m
    case 3: return 1.0;                  // N·m
    case 4: return 0.001;                // N·mm
    case 5: return 0.0980665;            // kgf·cm
    case 6: return 1000.0;               // kN·m
    default: return 0.0;
  }
}
const char* ForceUnitName(uint8_t code) {
  static const char* const k[] = {"?", "lbf", "N", "klbf", "kN", "kgf", "gf"};
  return code <= 6 ? k[code] : "?";
}
const char* TorqueUnitName(uint8_t code) {
  static const char* const k[] = {"?", "lbf_in", "lbf_ft", "N_m", "N_mm", "kgf_cm", "kN_m"};
  return code <= 6 ? k[code] : "?";
}

namespace {
constexpr StatusBit kBits[] = {
    {0, FaultCode::kAtiWatchdogReset, Severity::kWarn, "watchdog reset"},
    {1, FaultCode::kAtiDacAdcTooHigh, Severity::kStop, "DAC/ADC check result too high"},
    {2, FaultCode::kAtiDacAdcTooLow, Severity::kStop, "DAC/ADC check result too low"},
    {3, FaultCode::kAtiArtificialGround, Severity::kStop, "artificial analog ground out of range"},
    {4, FaultCode::kAtiSupplyHigh, Severity::kStop, "power supply too high"},
    {5, FaultCode::kAtiSupplyLow, Severity::kStop, "power supply too low"},
    {6, FaultCode::kAtiBadCalibration, Severity::kStop, "bad active calibration"},
    {7, FaultCode::kAtiEepromFailure, Severity::kStop, "EEPROM failure"},
    {8, FaultCode::kAtiConfigInvalid, Severity::kStop, "configuration invalid"},
    {9, FaultCode::kAtiReservedBit, Severity::kStop, "reserved bit 9"},
    {10, FaultCode::kAtiReservedBit, Severity::kStop, "reserved bit 10"},
    {11, FaultCode::kAtiTempHigh, Severity::kStop, "sensor temperature too high"},
    {12, FaultCode::kAtiTempLow, Severity::kStop, "sensor temperature too low"},
    {13, FaultCode::kAtiReservedBit, Severity::kStop, "reserved bit 13"},
    {14, FaultCode::kAtiCanBusError, Severity::kWarn, "CAN bus error"},
    {15, FaultCode::kAtiAnyError, Severity::kStop, "any error"},
};
constexpr uint16_t kWarnOnlyMask = (1u << 0) | (1u << 14);
}  // namespace

const StatusBit* StatusBits(int* count) {
  *count = int(sizeof kBits / sizeof kBits[0]);
  return kBits;
}

namespace {
// The severity of a set bit within its status word.
Severity BitSeverity(uint16_t status, const StatusBit& b) {
  // Bit 15 only summarises the others: when only warning bits accompany it, it is a warning too.
  if (b.bit == 15 && (status & 0x7FFF) != 0 && (status & 0x7FFF & ~kWarnOnlyMask) == 0) return Severity::kWarn;
  return b.severity;
}
}  // namespace

void RaiseStatusFaults(uint16_t status, const char* source, double t_s, RigIoFaults& faults) {
  if (status == 0) return;
  for (const auto& b : kBits) {
    if (!(status & (1u << b.bit))) continue;
    faults.Raise(b.code, BitSeverity(status, b), source, t_s, status, uint32_t(b.bit));
  }
}

Health StatusHealth(uint16_t status) {
  Health h;
  for (const auto& b : kBits) {
    if (!(status & (1u << b.bit))) continue;
    const HealthLevel l = BitSeverity(status, b) == Severity::kStop ? HealthLevel::kFault : HealthLevel::kWarning;
    if (l > h.level) h = {l, uint16_t(b.code), FaultName(b.code)};
  }
  return h;
}

double Wrench::operator[](int i) const {
  switch (i) {
    case 0: return fx_N;
    case 1: return fy_N;
    case 2: return fz_N;
    case 3: return tx_Nm;
    case 4: return ty_Nm;
    default: return tz_Nm;
  }
}
double& Wrench::operator[](int i) {
  switch (i) {
    case 0: return fx_N;
    case 1: return fy_N;
    case 2: return fz_N;
    case 3: return tx_Nm;
    case 4: return ty_Nm;
    default: return tz_Nm;
  }
}

bool Calibration::Complete() const {
  return rows_received == 0x3F && counts_received && units_received && counts_per_force > 0 &&
         counts_per_torque > 0 && ForceUnitToN(force_unit) > 0 && TorqueUnitToNm(torque_unit) > 0;
}

Wrench ComputeWrench(const Calibration& cal, const int16_t sg[6], const double bias[6]) {
  // w_i = u_i / Cp_i * sum_j C_ij (sg_j - b_j)
  const double kf = ForceUnitToN(cal.force_unit) / double(cal.counts_per_force);
  const double kt = TorqueUnitToNm(cal.torque_unit) / double(cal.counts_per_torque);
  Wrench w;
  for (int i = 0; i < 6; ++i) {
    double s = 0;
    for (int j = 0; j < 6; ++j) s += double(cal.matrix[i][j]) * (double(sg[j]) - bias[j]);
    w[i] = s * (i < 3 ? kf : kt);
  }
  return w;
}

CanFrame EncodeRequest(int base_id, int opcode) {
  CanFrame f;
  f.id = FrameId(base_id, opcode);
  return f;
}
CanFrame EncodeRequest(int base_id, int opcode, uint8_t arg) {
  CanFrame f = EncodeRequest(base_id, opcode);
  f.dlc = 1;
  f.data[0] = arg;
  return f;
}
CanFrame EncodeSgA(int base_id, uint16_t status, const int16_t sg[6]) {
  CanFrame f;
  f.id = FrameId(base_id, kReadSg);
  f.dlc = 8;
  PutU16BE(f.data, status);
  PutU16BE(f.data + 2, uint16_t(sg[0]));
  PutU16BE(f.data + 4, uint16_t(sg[2]));
  PutU16BE(f.data + 6, uint16_t(sg[4]));
  return f;
}
CanFrame EncodeSgB(int base_id, const int16_t sg[6]) {
  CanFrame f;
  f.id = FrameId(base_id, kReadSgB);
  f.dlc = 6;
  PutU16BE(f.data, uint16_t(sg[1]));
  PutU16BE(f.data + 2, uint16_t(sg[3]));
  PutU16BE(f.data + 4, uint16_t(sg[5]));
  return f;
}
bool DecodeSgA(const CanFrame& f, uint16_t& status, int16_t sg[6]) {
  if (OpcodeOf(f.id) != kReadSg || f.dlc != 8 || f.rtr || f.err) return false;
  status = GetU16BE(f.data);
  sg[0] = GetI16BE(f.data + 2);
  sg[2] = GetI16BE(f.data + 4);
  sg[4] = GetI16BE(f.data + 6);
  return true;
}
bool DecodeSgB(const CanFrame& f, int16_t sg[6]) {
  if (OpcodeOf(f.id) != kReadSgB || f.dlc != 6 || f.rtr || f.err) return false;
  sg[1] = GetI16BE(f.data);
  sg[3] = GetI16BE(f.data + 2);
  sg[5] = GetI16BE(f.data + 4);
  return true;
}

bool ApplyMatrixReply(const CanFrame& f, int row, Calibration& cal) {
  const int op = OpcodeOf(f.id);
  if (op < kReadMatrix || op > kReadMatrixC || f.dlc != 8 || row < 0 || row > 5) return false;
  const int col = 2 * (op - kReadMatrix);
  cal.matrix[row][col] = GetF32BE(f.data);
  cal.matrix[row][col + 1] = GetF32BE(f.data + 4);
  return true;
}

bool ApplyInfoReply(const CanFrame& f, Calibration& cal) {
  switch (OpcodeOf(f.id)) {
    case kReadSerial:
      if (f.dlc != 8) return false;
      std::memcpy(cal.serial, f.data, 8);
      cal.serial[8] = 0;
      return true;
    case kSetCalibration:
      if (f.dlc != 1) return false;
      cal.index = f.data[0];
      return true;
    case kReadCounts:
      if (f.dlc != 8) return false;
      cal.counts_per_force = GetU32BE(f.data);
      cal.counts_per_torque = GetU32BE(f.data + 4);
      cal.counts_received = true;
      return true;
    case kReadUnits:
      if (f.dlc != 2) return false;
      cal.force_unit = f.data[0];
      cal.torque_unit = f.data[1];
      cal.units_received = true;
      return true;
    case kReadFirmware:
      if (f.dlc != 4) return false;
      cal.fw_major = f.data[0];
      cal.fw_minor = f.data[1];
      cal.fw_build = GetU16BE(f.data + 2);
      return true;
    default:
      return false;
  }
}

const char* AtiStateName(AtiState s) {
  switch (s) {
    case AtiState::kIdle: return "idle";
    case AtiState::kStartup: return "startup";
    case AtiState::kReady: return "ready";
    case AtiState::kFault: return "fault";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------------
namespace {
// The start-up queries in order. `expect` is a bit mask of the reply opcodes' bits relative to `op`.
struct Query {
  uint8_t op;
  int arg;        // -1: no argument; -2: the configured calibration index; >= 0: matrix row
  int replies;    // reply frames (opcodes op, op+1, ...)
  uint8_t dlc;    // reply dlc
};
constexpr Query kQueries[] = {
    {kReadSerial, -1, 1, 8},     {kReadFirmware, -1, 1, 4}, {kSetCalibration, -2, 1, 1},
    {kReadMatrix, 0, 3, 8},      {kReadMatrix, 1, 3, 8},    {kReadMatrix, 2, 3, 8},
    {kReadMatrix, 3, 3, 8},      {kReadMatrix, 4, 3, 8},    {kReadMatrix, 5, 3, 8},
    {kReadCounts, -1, 1, 8},     {kReadUnits, -1, 1, 2},
};
constexpr int kNumQueries = int(sizeof kQueries / sizeof kQueries[0]);
}  // namespace

AtiSensor::AtiSensor(AtiConfig config, RigIoFaults* faults) : config_(std::move(config)), faults_(faults) {}

void AtiSensor::Fail(FaultCode code, uint32_t detail) {
  state_ = AtiState::kFault;
  if (faults_) faults_->Raise(code, config_.name.c_str(), now_s_, detail);
}

void AtiSensor::BeginStartup(double now_s) {
  now_s_ = now_s;
  cal_ = Calibration{};
  state_ = AtiState::kStartup;
  step_ = 0;
  tries_ = 0;
  got_ = 0;
  query_pending_ = true;
  await_ = Await::kNone;
  reading_ = AtiReading{};
}

void AtiSensor::SendQuery(double now_s, CanBus& bus) {
  const Query& q = kQueries[step_];
  CanFrame f = q.arg == -1 ? EncodeRequest(config_.base_id, q.op)
                           : EncodeRequest(config_.base_id, q.op,
                                           uint8_t(q.arg == -2 ? config_.calibration : q.arg));
  got_ = 0;
  query_t_s_ = now_s;
  if (bus.TryWrite(f)) {
    query_pending_ = false;
  } else if (faults_) {
    faults_->Raise(FaultCode::kTxRefused, Severity::kWarn, config_.name.c_str(), now_s, f.id);
  }
}

void AtiSensor::StepDone(double now_s, CanBus& bus) {
  ++step_;
  tries_ = 0;
  if (step_ >= kNumQueries) {
    if (!cal_.Complete()) {
      Fail(FaultCode::kAtiBadUnits, uint32_t(cal_.force_unit) << 8 | cal_.torque_unit);
      return;
    }
    state_ = AtiState::kReady;
    return;
  }
  SendQuery(now_s, bus);
}

void AtiSensor::Process(double now_s, CanBus& bus) {
  now_s_ = now_s;
  if (state_ == AtiState::kStartup) {
    const Query& q = kQueries[step_];
    const uint8_t all = uint8_t((1u << q.replies) - 1);
    if (got_ == all) {
      // Checks on the completed query.
      if (q.op == kSetCalibration && cal_.index != config_.calibration) {
        Fail(FaultCode::kAtiCalibrationMismatch, cal_.index);
        return;
      }
      if (q.op == kReadUnits && (ForceUnitToN(cal_.force_unit) == 0 || TorqueUnitToNm(cal_.torque_unit) == 0)) {
        Fail(FaultCode::kAtiBadUnits, uint32_t(cal_.force_unit) << 8 | cal_.torque_unit);
        return;
      }
      StepDone(now_s, bus);
      return;
    }
    if (query_pending_) {
      SendQuery(now_s, bus);
      return;
    }
    if (now_s - query_t_s_ > config_.query_timeout_s) {
      if (++tries_ > config_.query_retries) {
        Fail(FaultCode::kAtiStartupFailed, q.op);
        return;
      }
      SendQuery(now_s, bus);
    }
    return;
  }
}

void AtiSensor::Poll(double now_s, CanBus& bus) {
  now_s_ = now_s;
  if (state_ != AtiState::kReady) return;
  if (await_ == Await::kA || await_ == Await::kB) {
    if (faults_) faults_->Raise(FaultCode::kAtiReplyMissed, config_.name.c_str(), now_s, uint32_t(requests_));
  }
  if (!bus.TryWrite(EncodeRequest(config_.base_id, kReadSg))) {
    if (faults_) faults_->Raise(FaultCode::kTxRefused, Severity::kWarn, config_.name.c_str(), now_s, config_.base_id);
    await_ = Await::kNone;
    return;
  }
  ++requests_;
  request_t_s_ = now_s;
  await_ = Await::kA;
}

bool AtiSensor::OnFrame(const CanFrame& f) {
  if (f.err || f.ext || BaseOf(f.id) != config_.base_id || (f.id >> 11) != 0) return false;
  const int op = OpcodeOf(f.id);
  if (state_ == AtiState::kStartup) {
    const Query& q = kQueries[step_];
    const int k = op - q.op;
    if (k < 0 || k >= q.replies || f.dlc != q.dlc) return true;  // ours, but not the awaited reply
    if (q.op == kReadMatrix) {
      ApplyMatrixReply(f, q.arg, cal_);
      got_ |= uint8_t(1u << k);
      if (got_ == 0x7) cal_.rows_received |= uint8_t(1u << q.arg);
    } else {
      ApplyInfoReply(f, cal_);
      got_ |= 1;
    }
    return true;
  }
  if (state_ != AtiState::kReady) return true;
  if (op == kReadSg && f.dlc == 8) {
    OnSgA(f);
  } else if (op == kReadSgB && f.dlc == 6) {
    OnSgB(f);
  }
  return true;
}

void AtiSensor::OnSgA(const CanFrame& f) {
  const char* me = config_.name.c_str();
  switch (await_) {
    case Await::kA:
      if (f.t_s - request_t_s_ > config_.late_after_s) {
        if (faults_) faults_->Raise(FaultCode::kAtiLateReply, me, f.t_s, uint32_t((f.t_s - request_t_s_) * 1e6));
        await_ = Await::kDiscard;
        return;
      }
      DecodeSgA(f, pend_status_, pend_sg_);
      await_ = Await::kB;
      return;
    case Await::kB:  // a second first half: the previous second half is missing
      if (faults_) faults_->Raise(FaultCode::kAtiOutOfOrder, me, f.t_s, 0xA);
      await_ = Await::kDiscard;
      return;
    case Await::kNone:  // no request outstanding: an answer to one we gave up on
      if (faults_) faults_->Raise(FaultCode::kAtiLateReply, me, f.t_s, uint32_t((f.t_s - request_t_s_) * 1e6));
      return;
    case Await::kDiscard:
      return;
  }
}

void AtiSensor::OnSgB(const CanFrame& f) {
  const char* me = config_.name.c_str();
  switch (await_) {
    case Await::kA:  // second half before the first
      if (faults_) faults_->Raise(FaultCode::kAtiOutOfOrder, me, f.t_s, 0xB);
      await_ = Await::kDiscard;
      return;
    case Await::kNone:
      if (faults_) faults_->Raise(FaultCode::kAtiLateReply, me, f.t_s, uint32_t((f.t_s - request_t_s_) * 1e6));
      return;
    case Await::kDiscard:
      return;
    case Await::kB:
      break;
  }
  if (f.t_s - request_t_s_ > config_.late_after_s) {
    if (faults_) faults_->Raise(FaultCode::kAtiLateReply, me, f.t_s, uint32_t((f.t_s - request_t_s_) * 1e6));
    await_ = Await::kDiscard;
    return;
  }
  DecodeSgB(f, pend_sg_);
  await_ = Await::kNone;
  // A complete reading.
  if (tare_count_ < tare_target_) {
    for (int j = 0; j < 6; ++j) tare_sum_[j] += pend_sg_[j];
    if (++tare_count_ == tare_target_) {
      for (int j = 0; j < 6; ++j) bias_[j] = tare_sum_[j] / tare_target_;
    }
  }
  reading_.status = pend_status_;
  std::memcpy(reading_.sg, pend_sg_, sizeof pend_sg_);
  reading_.wrench = ComputeWrench(cal_, pend_sg_, bias_);
  reading_.t_s = f.t_s;
  reading_.request_t_s = request_t_s_;
  ++reading_.seq;
  reading_.valid = true;
  if (faults_) RaiseStatusFaults(pend_status_, me, f.t_s, *faults_);
}

void AtiSensor::BeginTare(int samples) {
  tare_target_ = samples > 0 ? samples : 1;
  tare_count_ = 0;
  for (double& s : tare_sum_) s = 0;
}

void AtiSensor::SetBias(const double bias[6]) {
  for (int j = 0; j < 6; ++j) bias_[j] = bias[j];
}

}  // namespace forcebot::can::ati
