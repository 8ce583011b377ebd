// CANopen (CiA 301) host building blocks (see canopen.hpp).
#include "control/can/canopen.hpp"

#include <cstdio>
#include <cstring>

namespace forcebot::can::canopen {

CanFrame NmtFrame(NmtCommand cmd, int node) { return MakeFrame(kNmtId, {uint8_t(cmd), uint8_t(node)}); }

const char* NmtStateName(uint8_t state) {
  switch (state & 0x7F) {
    case 0x00: return "boot_up";
    case 0x04: return "stopped";
    case 0x05: return "operational";
    case 0x7F: return "pre_operational";
    default: return "unknown_nmt_state";
  }
}

CanFrame HeartbeatFrame(int node, NmtState state) { return MakeFrame(HeartbeatId(node), {uint8_t(state)}); }
CanFrame SyncFrame(uint32_t id) {
  CanFrame f;
  f.id = id;
  return f;
}

bool HeartbeatConsumer::OnFrame(const CanFrame& f) {
  if (f.err || f.rtr || f.id != HeartbeatId(node_) || f.dlc < 1) return false;
  state_ = f.data[0] & 0x7F;
  if (state_ == uint8_t(NmtState::kBootUp)) ++boot_ups_;
  last_t_s_ = f.t_s;
  seen_ = true;
  lost_ = false;
  return true;
}

bool HeartbeatConsumer::Process(double now_s) {
  if (!armed_ || lost_) return false;
  if (now_s - last_t_s_ > timeout_s_) {
    lost_ = true;
    return true;
  }
  return false;
}

// ---- EMCY ----
bool DecodeEmcy(const CanFrame& f, Emcy& out) {
  if (f.err || f.rtr || f.dlc < 3) return false;
  out.code = GetU16LE(f.data);
  out.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) out.vendor[i] = f.dlc > 3 + i ? f.data[3 + i] : 0;
  return true;
}

CanFrame EncodeEmcy(int node, const Emcy& e) {
  CanFrame f;
  f.id = EmcyId(node);
  f.dlc = 8;
  PutU16LE(f.data, e.code);
  f.data[2] = e.error_register;
  std::memcpy(f.data + 3, e.vendor, 5);
  return f;
}

namespace {
struct CodeName {
  uint32_t code;
  const char* name;
};
// CiA 301 (generic classes, communication) and CiA 402 (drive) emergency error codes.
constexpr CodeName kEmcy[] = {
    {0x0000, "error_reset_or_no_error"},
    {0x1000, "generic_error"},
    {0x2000, "current"},
    {0x2100, "current_device_input_side"},
    {0x2200, "current_inside_device"},
    {0x2300, "current_device_output_side"},
    {0x2310, "continuous_over_current"},
    {0x2320, "short_circuit_earth_leakage"},
    {0x3000, "voltage"},
    {0x3100, "mains_voltage"},
    {0x3200, "voltage_inside_device"},
    {0x3210, "dc_link_over_voltage"},
    {0x3220, "dc_link_under_voltage"},
    {0x3300, "output_voltage"},
    {0x4000, "temperature"},
    {0x4100, "ambient_temperature"},
    {0x4200, "device_temperature"},
    {0x4210, "excess_temperature_device"},
    {0x4300, "drive_temperature"},
    {0x4310, "excess_temperature_drive"},
    {0x5000, "device_hardware"},
    {0x6000, "device_software"},
    {0x6100, "internal_software"},
    {0x6200, "user_software"},
    {0x6300, "data_set"},
    {0x7000, "additional_modules"},
    {0x7100, "power"},
    {0x7120, "motor"},
    {0x7121, "motor_blocked"},
    {0x7300, "sensor"},
    {0x7305, "incremental_sensor_1_fault"},
    {0x8000, "monitoring"},
    {0x8100, "communication"},
    {0x8110, "can_overrun"},
    {0x8120, "can_error_passive"},
    {0x8130, "life_guard_or_heartbeat_error"},
    {0x8140, "recovered_from_bus_off"},
    {0x8150, "can_id_collision"},
    {0x8200, "protocol_error"},
    {0x8210, "pdo_not_processed_length_error"},
    {0x8220, "pdo_length_exceeded"},
    {0x8230, "dam_mpdo_not_processed"},
    {0x8240, "unexpected_sync_data_length"},
    {0x8250, "rpdo_timeout"},
    {0x8300, "torque_control"},
    {0x8311, "excess_torque"},
    {0x8400, "velocity_speed_controller"},
    {0x8500, "position_controller"},
    {0x8600, "positioning_controller"},
    {0x8611, "following_error"},
    {0x8612, "reference_limit"},
    {0x9000, "external_error"},
    {0xF000, "additional_functions"},
    {0xFF00, "device_specific"},
};

const char* Lookup(const CodeName* table, size_t n, uint32_t code) {
  for (size_t i = 0; i < n; ++i) {
    if (table[i].code == code) return table[i].name;
  }
  return nullptr;
}

constexpr CodeName kAbort[] = {
    {0x05030000, "toggle_bit_not_alternated"},
    {0x05040000, "sdo_protocol_timed_out"},
    {0x05040001, "command_specifier_not_valid"},
    {0x05040002, "invalid_block_size"},
    {0x05040003, "invalid_sequence_number"},
    {0x05040004, "crc_error"},
    {0x05040005, "out_of_memory"},
    {0x06010000, "unsupported_access"},
    {0x06010001, "read_of_write_only_object"},
    {0x06010002, "write_of_read_only_object"},
    {0x06020000, "object_does_not_exist"},
    {0x06040041, "object_cannot_be_mapped"},
    {0x06040042, "pdo_length_exceeded"},
    {0x06040043, "general_parameter_incompatibility"},
    {0x06040047, "general_internal_incompatibility"},
    {0x06060000, "hardware_error"},
    {0x06070010, "data_type_length_mismatch"},
    {0x06070012, "data_type_length_too_high"},
    {0x06070013, "data_type_length_too_low"},
    {0x06090011, "sub_index_does_not_exist"},
    {0x06090030, "value_range_exceeded"},
    {0x06090031, "value_too_high"},
    {0x06090032, "value_too_low"},
    {0x06090036, "maximum_less_than_minimum"},
    {0x060A0023, "resource_not_available"},
    {0x08000000, "general_error"},
    {0x08000020, "data_cannot_be_stored"},
    {0x08000021, "data_cannot_be_stored_local_control"},
    {0x08000022, "data_cannot_be_stored_device_state"},
    {0x08000023, "no_object_dictionary"},
    {0x08000024, "no_data_available"},
};
constexpr CodeName kAbortText[] = {
    {0x05030000, "Toggle bit not alternated."},
    {0x05040000, "SDO protocol timed out."},
    {0x05040001, "Client/server command specifier not valid or unknown."},
    {0x05040002, "Invalid block size."},
    {0x05040003, "Invalid sequence number."},
    {0x05040004, "CRC error."},
    {0x05040005, "Out of memory."},
    {0x06010000, "Unsupported access to an object."},
    {0x06010001, "Attempt to read a write only object."},
    {0x06010002, "Attempt to write a read only object."},
    {0x06020000, "Object does not exist in the object dictionary."},
    {0x06040041, "Object cannot be mapped to the PDO."},
    {0x06040042, "The number and length of the objects to be mapped would exceed PDO length."},
    {0x06040043, "General parameter incompatibility reason."},
    {0x06040047, "General internal incompatibility in the device."},
    {0x06060000, "Access failed due to a hardware error."},
    {0x06070010, "Data type does not match, length of service parameter does not match."},
    {0x06070012, "Data type does not match, length of service parameter too high."},
    {0x06070013, "Data type does not match, length of service parameter too low."},
    {0x06090011, "Sub-index does not exist."},
    {0x06090030, "Invalid value for parameter (download only); value range of parameter exceeded."},
    {0x06090031, "Value of parameter written too high (download only)."},
    {0x06090032, "Value of parameter written too low (download only)."},
    {0x06090036, "Maximum value is less than minimum value."},
    {0x060A0023, "Resource not available: SDO connection."},
    {0x08000000, "General error."},
    {0x08000020, "Data cannot be transferred or stored to the application."},
    {0x08000021, "Data cannot be transferred or stored to the application because of local control."},
    {0x08000022, "Data cannot be transferred or stored to the application because of the present device state."},
    {0x08000023, "Object dictionary dynamic generation fails or no object dictionary is present."},
    {0x08000024, "No data available."},
};
}  // namespace

const char* EmcyCodeName(uint16_t code) {
  constexpr size_t n = sizeof kEmcy / sizeof kEmcy[0];
  for (uint32_t mask : {0xFFFFu, 0xFFF0u, 0xFF00u, 0xF000u}) {
    if (const char* s = Lookup(kEmcy, n, code & mask)) return s;
  }
  return "unknown_emcy_code";
}

void ErrorRegisterText(uint8_t reg, char* out, size_t n) {
  static const char* const kBits[8] = {"generic",         "current", "voltage",  "temperature",
                                       "communication",   "device_profile", "reserved", "manufacturer"};
  if (n == 0) return;
  out[0] = 0;
  size_t used = 0;
  for (int b = 0; b < 8; ++b) {
    if (!(reg & (1u << b))) continue;
    const int w = std::snprintf(out + used, n - used, "%s%s", used ? "," : "", kBits[b]);
    if (w < 0 || size_t(w) >= n - used) return;
    used += size_t(w);
  }
}

const char* SdoAbortName(uint32_t code) {
  const char* s = Lookup(kAbort, sizeof kAbort / sizeof kAbort[0], code);
  return s ? s : "unknown_abort_code";
}
const char* SdoAbortText(uint32_t code) {
  const char* s = Lookup(kAbortText, sizeof kAbortText / sizeof kAbortText[0], code);
  return s ? s : "Unknown abort code.";
}

const char* SdoStatusName(SdoStatus s) {
  switch (s) {
    case SdoStatus::kIdle: return "idle";
    case SdoStatus::kBusy: return "busy";
    case SdoStatus::kDone: return "done";
    case SdoStatus::kAborted: return "aborted";
    case SdoStatus::kTimeout: return "timeout";
    case SdoStatus::kError: return "error";
  }
  return "?";
}

// ---- SDO client ----
// Command bytes (CiA 301 7.2.4.3):
//   client: initiate download 001x nnes, download segment 000t nnnc, initiate upload 0100 0000,
//           upload segment 011t 0000, abort 1000 0000
//   server: initiate download 0110 0000, download segment 001t 0000, initiate upload 010x nnes,
//           upload segment 000t nnnc, abort 1000 0000
void SdoClient::Queue(const CanFrame& f) {
  out_ = f;
  out_pending_ = true;
}

static CanFrame SdoFrame(int node, uint8_t cmd, uint16_t index, uint8_t sub) {
  CanFrame f;
  f.id = SdoClientToServerId(node);
  f.dlc = 8;
  f.data[0] = cmd;
  PutU16LE(f.data + 1, index);
  f.data[3] = sub;
  return f;
}

void SdoClient::Abort(uint32_t code, SdoStatus status) {
  CanFrame f = SdoFrame(node_, 0x80, index_, sub_);
  PutU32LE(f.data + 4, code);
  Queue(f);
  abort_code_ = code;
  status_ = status;
  phase_ = Phase::kNone;
}

bool SdoClient::StartDownload(uint16_t index, uint8_t sub, const uint8_t* data, size_t n, double now_s) {
  if (status_ == SdoStatus::kBusy || n == 0 || n > kMaxBytes) return false;
  index_ = index;
  sub_ = sub;
  std::memcpy(buf_, data, n);
  size_ = n;
  offset_ = 0;
  toggle_ = false;
  last_segment_sent_ = false;
  abort_code_ = 0;
  t_last_s_ = now_s;
  status_ = SdoStatus::kBusy;
  phase_ = Phase::kDownloadInit;
  if (n <= 4) {
    // expedited, size indicated: 0010 nn11, n = 4 - size
    CanFrame f = SdoFrame(node_, uint8_t(0x23 | ((4 - n) << 2)), index, sub);
    std::memcpy(f.data + 4, data, n);
    Queue(f);
  } else {
    // segmented, size indicated: 0010 0001, data = size
    CanFrame f = SdoFrame(node_, 0x21, index, sub);
    PutU32LE(f.data + 4, uint32_t(n));
    Queue(f);
  }
  return true;
}

bool SdoClient::StartDownloadU32(uint16_t index, uint8_t sub, uint32_t v, size_t n, double now_s) {
  uint8_t b[4];
  PutU32LE(b, v);
  return StartDownload(index, sub, b, n > 4 ? 4 : n, now_s);
}

bool SdoClient::StartUpload(uint16_t index, uint8_t sub, double now_s) {
  if (status_ == SdoStatus::kBusy) return false;
  index_ = index;
  sub_ = sub;
  size_ = 0;
  expected_ = 0;
  toggle_ = false;
  abort_code_ = 0;
  t_last_s_ = now_s;
  status_ = SdoStatus::kBusy;
  phase_ = Phase::kUploadInit;
  Queue(SdoFrame(node_, 0x40, index, sub));
  return true;
}

void SdoClient::QueueNextDownloadSegment() {
  const size_t n = size_ - offset_ < 7 ? size_ - offset_ : 7;
  const bool last = offset_ + n >= size_;
  CanFrame f;
  f.id = SdoClientToServerId(node_);
  f.dlc = 8;
  f.data[0] = uint8_t((toggle_ ? 0x10 : 0) | ((7 - n) << 1) | (last ? 1 : 0));
  std::memcpy(f.data + 1, buf_ + offset_, n);
  offset_ += n;
  last_segment_sent_ = last;
  Queue(f);
}

uint32_t SdoClient::DataU32() const {
  uint8_t b[4] = {0, 0, 0, 0};
  std::memcpy(b, buf_, size_ < 4 ? size_ : 4);
  return GetU32LE(b);
}

bool SdoClient::OnFrame(const CanFrame& f, double now_s) {
  if (f.err || f.rtr || f.id != SdoServerToClientId(node_)) return false;
  if (status_ != SdoStatus::kBusy) return true;  // stray answer (e.g. after our timeout): ignore
  if (f.dlc < 4) {
    Abort(abort::kCommandSpecifier, SdoStatus::kError);
    return true;
  }
  t_last_s_ = now_s;
  const uint8_t cmd = f.data[0];
  const uint8_t scs = cmd >> 5;
  if (scs == 4) {  // server abort
    abort_code_ = f.dlc >= 8 ? GetU32LE(f.data + 4) : 0;
    status_ = SdoStatus::kAborted;
    phase_ = Phase::kNone;
    return true;
  }
  const bool addressed = GetU16LE(f.data + 1) == index_ && f.data[3] == sub_;
  bool fits = true;
  switch (phase_) {
    case Phase::kDownloadInit: fits = scs == 3 && addressed && OnDownloadInitReply(); break;
    case Phase::kDownloadSeg: fits = scs == 1 && OnDownloadSegmentReply(cmd); break;
    case Phase::kUploadInit: fits = scs == 2 && addressed && OnUploadInitReply(f); break;
    case Phase::kUploadSeg: fits = scs == 0 && OnUploadSegment(f); break;
    case Phase::kNone: break;
  }
  // A reply that does not fit the transfer.
  if (!fits) Abort(abort::kCommandSpecifier, SdoStatus::kError);
  return true;
}

void SdoClient::Finish() {
  status_ = SdoStatus::kDone;
  phase_ = Phase::kNone;
}

// Initiate download confirmed: expedited transfers are done, segmented ones send their first segment.
bool SdoClient::OnDownloadInitReply() {
  if (size_ <= 4) {
    Finish();
  } else {
    phase_ = Phase::kDownloadSeg;
    QueueNextDownloadSegment();
  }
  return true;
}

// A download segment confirmed (its toggle bit must match): the next one, or done after the last.
bool SdoClient::OnDownloadSegmentReply(uint8_t cmd) {
  const bool t = (cmd & 0x10) != 0;
  if (t != toggle_) {
    Abort(abort::kToggleBit, SdoStatus::kError);
  } else if (last_segment_sent_) {
    Finish();
  } else {
    toggle_ = !toggle_;
    QueueNextDownloadSegment();
  }
  return true;
}

// Initiate upload answered: an expedited value (done), or the size of a segmented one (request the first segment).
bool SdoClient::OnUploadInitReply(const CanFrame& f) {
  const uint8_t cmd = f.data[0];
  const bool e = (cmd & 0x02) != 0, s = (cmd & 0x01) != 0;
  if (e) {
    const size_t n = s ? 4 - ((cmd >> 2) & 0x3) : 4;
    std::memcpy(buf_, f.data + 4, n);
    size_ = n;
    Finish();
    return true;
  }
  expected_ = s ? GetU32LE(f.data + 4) : 0;
  if (expected_ > kMaxBytes) {
    Abort(abort::kOutOfMemory, SdoStatus::kError);
    return true;
  }
  phase_ = Phase::kUploadSeg;
  toggle_ = false;
  Queue(SdoFrame(node_, 0x60, 0, 0));
  out_.data[1] = out_.data[2] = out_.data[3] = 0;
  return true;
}

// An upload segment (its toggle bit must match; the total within kMaxBytes and, at the last, the size announced).
bool SdoClient::OnUploadSegment(const CanFrame& f) {
  const uint8_t cmd = f.data[0];
  const bool t = (cmd & 0x10) != 0;
  if (t != toggle_) {
    Abort(abort::kToggleBit, SdoStatus::kError);
    return true;
  }
  const size_t n = 7 - ((cmd >> 1) & 0x7);
  if (size_ + n > kMaxBytes) {
    Abort(abort::kOutOfMemory, SdoStatus::kError);
    return true;
  }
  std::memcpy(buf_ + size_, f.data + 1, n);
  size_ += n;
  if (cmd & 0x01) {
    if (expected_ && size_ != expected_) {
      Abort(abort::kLengthMismatch, SdoStatus::kError);
      return true;
    }
    Finish();
  } else {
    toggle_ = !toggle_;
    Queue(SdoFrame(node_, uint8_t(0x60 | (toggle_ ? 0x10 : 0)), 0, 0));
    out_.data[1] = out_.data[2] = out_.data[3] = 0;
  }
  return true;
}

void SdoClient::Process(double now_s, CanBus& bus) {
  // The timeout runs from the last request sent (or answer received), and also covers a request the bus
  // would not take.
  if (status_ == SdoStatus::kBusy && now_s - t_last_s_ > timeout_s_) Abort(abort::kTimeout, SdoStatus::kTimeout);
  if (out_pending_ && bus.TryWrite(out_)) {
    out_pending_ = false;
    if (status_ == SdoStatus::kBusy) t_last_s_ = now_s;
  }
}

}  // namespace forcebot::can::canopen
