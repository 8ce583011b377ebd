// Simulated CiA 402 servo drive (see sim_drive.hpp).
#include "control/can/sim_drive.hpp"

#include <cmath>
#include <cstring>
#include <utility>

namespace forcebot::can::cia402 {

using canopen::NmtState;
namespace ab = canopen::abort;

SimDrive::SimDrive(SimDriveConfig config) : config_(std::move(config)) { BuildDictionary(); }

void SimDrive::BuildDictionary() {
  od_.clear();
  auto put = [&](uint16_t i, uint8_t s, uint32_t v, uint8_t size, Access a, bool map = false) {
    Entry e;
    e.value = v;
    e.size = size;
    e.access = a;
    e.mappable = map;
    od_[Key(i, s)] = e;
  };
  auto text = [&](uint16_t i, Access a, const std::string& t) {
    Entry e;
    e.size = 0;
    e.access = a;
    e.text = t;
    od_[Key(i, 0)] = e;
  };
  put(0x1000, 0, 0x00020192, 4, Access::kRo);  // device profile 402, servo drive
  put(0x1001, 0, 0, 1, Access::kRo);
  text(0x1008, Access::kRo, config_.device_name);
  put(0x1016, 0, 1, 1, Access::kRo);
  put(0x1016, 1, 0, 4, Access::kRw);
  put(0x1017, 0, 0, 2, Access::kRw);
  put(0x1018, 0, 4, 1, Access::kRo);
  put(0x1018, 1, 0x000000AB, 4, Access::kRo);
  put(0x1018, 2, 0x00000402, 4, Access::kRo);
  put(0x1018, 3, 1, 4, Access::kRo);
  put(0x1018, 4, config_.serial, 4, Access::kRo);
  for (int k = 0; k < 4; ++k) {
    put(uint16_t(0x1400 + k), 0, 2, 1, Access::kRo);
    put(uint16_t(0x1400 + k), 1, 0x80000000u | canopen::RpdoId(k + 1, config_.node_id), 4, Access::kRw);
    put(uint16_t(0x1400 + k), 2, 0xFF, 1, Access::kRw);
    put(uint16_t(0x1800 + k), 0, 2, 1, Access::kRo);
    put(uint16_t(0x1800 + k), 1, 0x80000000u | canopen::TpdoId(k + 1, config_.node_id), 4, Access::kRw);
    put(uint16_t(0x1800 + k), 2, 0xFF, 1, Access::kRw);
    for (uint16_t base : {uint16_t(0x1600), uint16_t(0x1A00)}) {
      put(uint16_t(base + k), 0, 0, 1, Access::kRw);
      for (uint8_t s = 1; s <= 8; ++s) put(uint16_t(base + k), s, 0, 4, Access::kRw);
    }
  }
  text(0x2000, Access::kRw, "");
  put(0x603F, 0, 0, 2, Access::kRo, true);
  put(0x6040, 0, 0, 2, Access::kRw, true);
  put(0x6041, 0, 0, 2, Access::kRo, true);
  put(0x6007, 0, 1, 2, Access::kRw);
  put(0x605A, 0, 2, 2, Access::kRw);
  put(0x6060, 0, 0, 1, Access::kRw, true);
  put(0x6061, 0, 0, 1, Access::kRo, true);
  put(0x6064, 0, 0, 4, Access::kRo, true);
  put(0x606C, 0, 0, 4, Access::kRo, true);
  put(0x6085, 0, uint32_t(config_.quick_stop_decel_counts_per_s2 > 4.29e9 ? 4294967295.0
                                                                           : config_.quick_stop_decel_counts_per_s2),
      4, Access::kRw);
  put(0x60C2, 0, 2, 1, Access::kRo);
  put(0x60C2, 1, 1, 1, Access::kRw);
  put(0x60C2, 2, uint8_t(int8_t(-3)), 1, Access::kRw);
  put(0x60FD, 0, 0, 4, Access::kRo, true);
  put(0x60FF, 0, 0, 4, Access::kRw, true);
}

void SimDrive::ResetCommunication() {
  for (int k = 0; k < 4; ++k) {
    od_[Key(uint16_t(0x1400 + k), 1)].value = 0x80000000u | canopen::RpdoId(k + 1, config_.node_id);
    od_[Key(uint16_t(0x1800 + k), 1)].value = 0x80000000u | canopen::TpdoId(k + 1, config_.node_id);
    od_[Key(uint16_t(0x1600 + k), 0)].value = 0;
    od_[Key(uint16_t(0x1A00 + k), 0)].value = 0;
    rpdo_have_[k] = false;
  }
  od_[Key(0x1017, 0)].value = 0;
  od_[Key(0x1016, 1)].value = 0;
  host_hb_last_s_ = -1.0;
  host_hb_lost_ = false;
  seg_ = Seg::kNone;
}

void SimDrive::Reboot() {
  BuildDictionary();
  ResetCommunication();
  booted_ = false;
  first_tick_s_ = -1.0;
  nmt_ = uint8_t(NmtState::kBootUp);
  state_ = DriveState::kNotReadyToSwitchOn;
  v_ = 0.0;
}

uint16_t SimDrive::Statusword() const {
  uint16_t sw = 0x0200;  // remote
  switch (state_) {
    case DriveState::kNotReadyToSwitchOn: sw |= 0x0000; break;
    case DriveState::kSwitchOnDisabled: sw |= 0x0040; break;
    case DriveState::kReadyToSwitchOn: sw |= 0x0021; break;
    case DriveState::kSwitchedOn: sw |= 0x0033; break;
    case DriveState::kOperationEnabled: sw |= 0x1037; break;  // + bit 12: drive follows the command value
    case DriveState::kQuickStopActive: sw |= 0x0017; break;
    case DriveState::kFaultReactionActive: sw |= 0x001F; break;
    case DriveState::kFault: sw |= 0x0008; break;
  }
  return sw;
}

int8_t SimDrive::Mode() const { return int8_t(uint8_t(od_.at(Key(0x6060, 0)).value)); }
double SimDrive::TargetVelocityCountsPerS() const { return double(int32_t(od_.at(Key(0x60FF, 0)).value)); }

uint32_t SimDrive::ObjectValue(uint16_t index, uint8_t sub) const {
  auto it = od_.find(Key(index, sub));
  return it == od_.end() ? 0 : it->second.value;
}

void SimDrive::SendEmcy(MemoryBus& bus, uint16_t code, uint8_t reg) {
  canopen::Emcy e;
  e.code = code;
  e.error_register = reg;
  Send(bus, canopen::EncodeEmcy(config_.node_id, e));
}

void SimDrive::EnterFault(uint16_t code, uint8_t reg, MemoryBus* bus) {
  state_ = DriveState::kFaultReactionActive;
  fault_code_ = code;
  fault_reg_ = reg;
  od_[Key(0x603F, 0)].value = code;
  od_[Key(0x1001, 0)].value = reg;
  if (bus) {
    SendEmcy(*bus, code, reg);
  } else {
    fault_pending_emcy_ = true;
  }
}

void SimDrive::InjectFault(uint16_t emcy_code, uint8_t error_register) { EnterFault(emcy_code, error_register, nullptr); }

bool SimDrive::PdoValid(uint16_t comm_index) const { return !(od_.at(Key(comm_index, 1)).value & 0x80000000u); }

// ---- SDO server ----
// A segment request must continue the transfer in progress (else "command specifier" abort) with the
// toggle bit alternating (else "toggle bit not alternated"). False: aborted, nothing more to do.
bool SimDrive::SegmentInOrder(MemoryBus& bus, Seg expected, bool toggle) {
  if (seg_ != expected) {
    SdoAbort(bus, seg_index_, seg_sub_, ab::kCommandSpecifier);
    return false;
  }
  if (toggle != seg_toggle_) {
    SdoAbort(bus, seg_index_, seg_sub_, ab::kToggleBit);
    return false;
  }
  return true;
}

void SimDrive::SdoAbort(MemoryBus& bus, uint16_t index, uint8_t sub, uint32_t code) {
  CanFrame f;
  f.id = canopen::SdoServerToClientId(config_.node_id);
  f.dlc = 8;
  f.data[0] = 0x80;
  PutU16LE(f.data + 1, index);
  f.data[3] = sub;
  PutU32LE(f.data + 4, code);
  Send(bus, f);
  seg_ = Seg::kNone;
}

uint32_t SimDrive::CheckRead(uint16_t index, uint8_t sub) const {
  auto inj = sdo_aborts_.find(Key(index, sub));
  if (inj != sdo_aborts_.end()) return inj->second;
  auto it = od_.find(Key(index, sub));
  if (it == od_.end()) return od_.count(Key(index, 0)) ? ab::kNoSubIndex : ab::kNoObject;
  if (it->second.access == Access::kWo) return ab::kWriteOnly;
  return 0;
}

uint32_t SimDrive::Write(uint16_t index, uint8_t sub, const uint8_t* data, size_t n) {
  auto inj = sdo_aborts_.find(Key(index, sub));
  if (inj != sdo_aborts_.end()) return inj->second;
  auto it = od_.find(Key(index, sub));
  if (it == od_.end()) return od_.count(Key(index, 0)) ? ab::kNoSubIndex : ab::kNoObject;
  Entry& e = it->second;
  if (e.access == Access::kRo) return ab::kReadOnly;
  if (e.size == 0) {
    if (n > 32) return ab::kLengthTooHigh;
    e.text.assign(reinterpret_cast<const char*>(data), n);
    return 0;
  }
  if (n != e.size) return n > e.size ? ab::kLengthTooHigh : ab::kLengthTooLow;
  uint32_t v = 0;
  for (size_t i = 0; i < n; ++i) v |= uint32_t(data[i]) << (8 * i);
  const int32_t sv = e.size == 1 ? int8_t(v) : e.size == 2 ? int16_t(v) : int32_t(v);
  // Object-specific rules.
  if (index == 0x6060 && sv != kModeCyclicSyncVelocity) return ab::kValueRange;  // only CSV is supported
  if (index == 0x6007 && (sv < 0 || sv > 3)) return ab::kValueRange;
  if (index == 0x605A && !(sv == 0 || sv == 1 || sv == 2 || sv == 5 || sv == 6)) return ab::kValueRange;
  const bool rx_map = index >= 0x1600 && index <= 0x1603, tx_map = index >= 0x1A00 && index <= 0x1A03;
  if (rx_map || tx_map) {
    const uint16_t comm = uint16_t(index - 0x200);  // 0x1600 -> 0x1400, 0x1A00 -> 0x1800
    if (PdoValid(comm)) return ab::kUnsupportedAccess;  // mapping changes need the PDO invalid
    if (sub == 0) {
      if (v > 8) return ab::kValueRange;
      int bits = 0;
      for (uint8_t s = 1; s <= v; ++s) {
        const uint32_t m = od_[Key(index, s)].value;
        auto obj = od_.find(Key(uint16_t(m >> 16), uint8_t(m >> 8)));
        if (obj == od_.end() || !obj->second.mappable) return ab::kNotMappable;
        bits += int(m & 0xFF);
      }
      if (bits > 64) return ab::kPdoLength;
    } else {
      if (od_[Key(index, 0)].value != 0) return ab::kUnsupportedAccess;  // sub 0 must be 0 while editing
      auto obj = od_.find(Key(uint16_t(v >> 16), uint8_t(v >> 8)));
      if (obj == od_.end() || !obj->second.mappable) return ab::kNotMappable;
      if (int(v & 0xFF) != 8 * obj->second.size) return ab::kLengthMismatch;
    }
  }
  if ((index >= 0x1400 && index <= 0x1403) || (index >= 0x1800 && index <= 0x1803)) {
    if (sub == 2 && !(v <= 240 || v >= 252)) return ab::kValueRange;
  }
  e.value = v;
  return 0;
}

void SimDrive::OnSdo(const CanFrame& f, MemoryBus& bus) {
  if (f.dlc != 8) return;
  const uint8_t ccs = f.data[0] >> 5;
  CanFrame r;
  r.id = canopen::SdoServerToClientId(config_.node_id);
  r.dlc = 8;
  switch (ccs) {
    case 1: OnSdoInitiateDownload(f, r, bus); return;
    case 0: OnSdoDownloadSegment(f, r, bus); return;
    case 2: OnSdoInitiateUpload(f, r, bus); return;
    case 3: OnSdoUploadSegment(f, r, bus); return;
    case 4: seg_ = Seg::kNone; return;  // abort from the client
    default: SdoAbort(bus, GetU16LE(f.data + 1), f.data[3], ab::kCommandSpecifier); return;
  }
}

// Initiate download: an expedited write, or the start of a segmented one (the object must take a string).
void SimDrive::OnSdoInitiateDownload(const CanFrame& f, CanFrame& r, MemoryBus& bus) {
  const uint8_t cmd = f.data[0];
  const uint16_t index = GetU16LE(f.data + 1);
  const uint8_t sub = f.data[3];
  const bool e = cmd & 0x02, s = cmd & 0x01;
  if (e) {
    const size_t n = s ? 4 - ((cmd >> 2) & 0x3) : 4;
    if (uint32_t code = Write(index, sub, f.data + 4, n)) {
      SdoAbort(bus, index, sub, code);
      return;
    }
  } else {
    auto it = od_.find(Key(index, sub));
    auto inj = sdo_aborts_.find(Key(index, sub));
    uint32_t code = inj != sdo_aborts_.end() ? inj->second : 0;
    if (!code && it == od_.end()) code = od_.count(Key(index, 0)) ? ab::kNoSubIndex : ab::kNoObject;
    if (!code && it->second.access == Access::kRo) code = ab::kReadOnly;
    if (!code && it->second.size != 0) code = ab::kLengthMismatch;
    if (code) {
      SdoAbort(bus, index, sub, code);
      return;
    }
    seg_ = Seg::kDownload;
    seg_index_ = index;
    seg_sub_ = sub;
    seg_buf_.clear();
    seg_toggle_ = false;
  }
  r.data[0] = 0x60;
  PutU16LE(r.data + 1, index);
  r.data[3] = sub;
  Send(bus, r);
}

// A download segment: appended; at the last, the whole value written.
void SimDrive::OnSdoDownloadSegment(const CanFrame& f, CanFrame& r, MemoryBus& bus) {
  const uint8_t cmd = f.data[0];
  const bool t = cmd & 0x10;
  if (!SegmentInOrder(bus, Seg::kDownload, t)) return;
  const size_t n = 7 - ((cmd >> 1) & 0x7);
  seg_buf_.append(reinterpret_cast<const char*>(f.data + 1), n);
  r.data[0] = uint8_t(0x20 | (t ? 0x10 : 0));
  if (cmd & 0x01) {
    seg_ = Seg::kNone;
    if (uint32_t code = Write(seg_index_, seg_sub_, reinterpret_cast<const uint8_t*>(seg_buf_.data()),
                              seg_buf_.size())) {
      SdoAbort(bus, seg_index_, seg_sub_, code);
      return;
    }
  }
  seg_toggle_ = !seg_toggle_;
  Send(bus, r);
}

// Initiate upload: the dynamic objects refreshed, then an expedited value or the size of a segmented one.
void SimDrive::OnSdoInitiateUpload(const CanFrame& f, CanFrame& r, MemoryBus& bus) {
  const uint16_t index = GetU16LE(f.data + 1);
  const uint8_t sub = f.data[3];
  if (uint32_t code = CheckRead(index, sub)) {
    SdoAbort(bus, index, sub, code);
    return;
  }
  od_[Key(0x6041, 0)].value = Statusword();
  od_[Key(0x6061, 0)].value = od_[Key(0x6060, 0)].value;
  od_[Key(0x6064, 0)].value = uint32_t(int32_t(std::lround(x_)));
  od_[Key(0x606C, 0)].value = uint32_t(int32_t(std::lround(v_)));
  od_[Key(0x60FD, 0)].value = digital_inputs_;
  const Entry& e = od_[Key(index, sub)];
  PutU16LE(r.data + 1, index);
  r.data[3] = sub;
  if (e.size != 0 && e.size <= 4) {
    r.data[0] = uint8_t(0x43 | ((4 - e.size) << 2));
    PutU32LE(r.data + 4, e.value);
  } else if (e.size == 0 && e.text.size() <= 4 && !e.text.empty()) {
    r.data[0] = uint8_t(0x43 | ((4 - e.text.size()) << 2));
    std::memcpy(r.data + 4, e.text.data(), e.text.size());
  } else {
    r.data[0] = 0x41;
    PutU32LE(r.data + 4, uint32_t(e.text.size()));
    seg_ = Seg::kUpload;
    seg_index_ = index;
    seg_sub_ = sub;
    seg_buf_ = e.text;
    seg_off_ = 0;
    seg_toggle_ = false;
  }
  Send(bus, r);
}

// An upload segment: the next up-to-7 bytes, the last flagged.
void SimDrive::OnSdoUploadSegment(const CanFrame& f, CanFrame& r, MemoryBus& bus) {
  const bool t = f.data[0] & 0x10;
  if (!SegmentInOrder(bus, Seg::kUpload, t)) return;
  const size_t left = seg_buf_.size() - seg_off_;
  const size_t n = left < 7 ? left : 7;
  const bool last = seg_off_ + n >= seg_buf_.size();
  r.data[0] = uint8_t((t ? 0x10 : 0) | ((7 - n) << 1) | (last ? 1 : 0));
  std::memcpy(r.data + 1, seg_buf_.data() + seg_off_, n);
  seg_off_ += n;
  seg_toggle_ = !seg_toggle_;
  if (last) seg_ = Seg::kNone;
  Send(bus, r);
}

// ---- CiA 402 state machine ----
void SimDrive::ApplyControlword(uint16_t cw) {
  const bool reset_edge = (cw & 0x80) && !(last_cw_ & 0x80);
  last_cw_ = cw;
  od_[Key(0x6040, 0)].value = cw;
  if (state_ == DriveState::kFault) {
    if (reset_edge) {
      state_ = DriveState::kSwitchOnDisabled;
      fault_code_ = 0;
      od_[Key(0x603F, 0)].value = 0;
      od_[Key(0x1001, 0)].value = 0;
      fault_pending_emcy_ = true;  // EMCY 0x0000: error reset
    }
    return;
  }
  if (state_ == DriveState::kFaultReactionActive || state_ == DriveState::kNotReadyToSwitchOn) return;
  const bool disable_voltage = !(cw & 0x02);
  const bool quick_stop = (cw & 0x06) == 0x02;
  const bool shutdown = (cw & 0x87) == 0x06;
  const bool switch_on = (cw & 0x8F) == 0x07;
  const bool enable = (cw & 0x8F) == 0x0F;
  const int qs_option = int16_t(od_[Key(0x605A, 0)].value);
  switch (state_) {
    case DriveState::kSwitchOnDisabled:
      if (shutdown) state_ = DriveState::kReadyToSwitchOn;
      break;
    case DriveState::kReadyToSwitchOn:
      if (switch_on) state_ = DriveState::kSwitchedOn;
      else if (enable) state_ = DriveState::kOperationEnabled;  // transitions 3 + 4
      else if (disable_voltage || quick_stop) state_ = DriveState::kSwitchOnDisabled;
      break;
    case DriveState::kSwitchedOn:
      if (enable) state_ = DriveState::kOperationEnabled;
      else if (shutdown) state_ = DriveState::kReadyToSwitchOn;
      else if (disable_voltage || quick_stop) state_ = DriveState::kSwitchOnDisabled;
      break;
    case DriveState::kOperationEnabled:
      if (switch_on) state_ = DriveState::kSwitchedOn;
      else if (shutdown) state_ = DriveState::kReadyToSwitchOn;
      else if (disable_voltage) state_ = DriveState::kSwitchOnDisabled;
      else if (quick_stop) {
        if (qs_option == 0) {
          state_ = DriveState::kSwitchOnDisabled;
        } else {
          state_ = DriveState::kQuickStopActive;
          v_qs_ = v_;
        }
      }
      break;
    case DriveState::kQuickStopActive:
      if (disable_voltage) state_ = DriveState::kSwitchOnDisabled;
      else if (enable && qs_option >= 5) state_ = DriveState::kOperationEnabled;
      break;
    default:
      break;
  }
}

void SimDrive::OnSync(double, MemoryBus& bus) {
  ++syncs_;
  ApplyRpdos();  // synchronous RPDOs take effect at the SYNC
  SendTpdos(bus);
}

void SimDrive::ApplyRpdos() {
  for (int k = 0; k < 4; ++k) {
    if (!rpdo_have_[k]) continue;
    rpdo_have_[k] = false;
    const uint16_t map = uint16_t(0x1600 + k);
    const uint8_t* d = rpdo_frames_[k].data;
    const uint32_t count = od_[Key(map, 0)].value;
    for (uint8_t s = 1; s <= count; ++s) {
      const uint32_t m = od_[Key(map, s)].value;
      const uint16_t index = uint16_t(m >> 16);
      const int bytes = int(m & 0xFF) / 8;
      uint32_t v = 0;
      for (int i = 0; i < bytes; ++i) v |= uint32_t(d[i]) << (8 * i);
      d += bytes;
      if (index == 0x6040) {
        ApplyControlword(uint16_t(v));
      } else {
        od_[Key(index, uint8_t(m >> 8))].value = v;
      }
    }
  }
}

void SimDrive::SendTpdos(MemoryBus& bus) {
  // TPDOs of transmission type n answer every n-th SYNC.
  for (int k = 0; k < 4; ++k) {
    const uint16_t comm = uint16_t(0x1800 + k);
    if (!PdoValid(comm)) continue;
    const uint32_t type = od_[Key(comm, 2)].value;
    if (type == 0 || type > 240 || syncs_ % type != 0) continue;
    const uint16_t map = uint16_t(0x1A00 + k);
    CanFrame f;
    f.id = od_[Key(comm, 1)].value & 0x7FF;
    uint8_t* d = f.data;
    const uint32_t count = od_[Key(map, 0)].value;
    for (uint8_t s = 1; s <= count; ++s) {
      const uint32_t m = od_[Key(map, s)].value;
      const uint16_t index = uint16_t(m >> 16);
      const int bytes = int(m & 0xFF) / 8;
      uint32_t v = 0;
      switch (index) {
        case 0x6041: v = Statusword(); break;
        case 0x6064: v = uint32_t(int32_t(std::lround(x_))); break;
        case 0x606C: v = uint32_t(int32_t(std::lround(v_))); break;
        case 0x60FD: v = digital_inputs_; break;
        case 0x6061: v = od_[Key(0x6060, 0)].value; break;
        default: v = od_[Key(index, uint8_t(m >> 8))].value; break;
      }
      for (int i = 0; i < bytes; ++i) d[i] = uint8_t(v >> (8 * i));
      d += bytes;
      f.dlc = uint8_t(f.dlc + bytes);
    }
    Send(bus, f);
  }
}

void SimDrive::OnFrame(const CanFrame& f, double t_s, MemoryBus& bus) {
  if (silent_ || f.err || f.rtr || f.ext || !booted_) return;
  const int node = config_.node_id;
  if (f.id == canopen::kNmtId && f.dlc >= 2 && (f.data[1] == 0 || f.data[1] == node)) {
    switch (f.data[0]) {
      case 0x01: nmt_ = uint8_t(NmtState::kOperational); break;
      case 0x02: nmt_ = uint8_t(NmtState::kStopped); break;
      case 0x80: nmt_ = uint8_t(NmtState::kPreOperational); break;
      case 0x81: Reboot(); break;
      case 0x82:
        ResetCommunication();
        booted_ = false;
        first_tick_s_ = -1.0;
        break;
      default: break;
    }
    return;
  }
  if (nmt_ == uint8_t(NmtState::kStopped)) return;
  if (f.id == canopen::SdoClientToServerId(node)) {
    OnSdo(f, bus);
    return;
  }
  const uint32_t hb = od_[Key(0x1016, 1)].value;
  if (hb && f.id == canopen::HeartbeatId(int((hb >> 16) & 0x7F))) {
    host_hb_last_s_ = t_s;
    host_hb_lost_ = false;
    return;
  }
  if (nmt_ != uint8_t(NmtState::kOperational)) return;
  if (f.id == canopen::kSyncId) {
    OnSync(t_s, bus);
    return;
  }
  for (int k = 0; k < 4; ++k) {
    const uint16_t comm = uint16_t(0x1400 + k);
    if (!PdoValid(comm) || f.id != (od_[Key(comm, 1)].value & 0x7FF)) continue;
    int bytes = 0;
    const uint32_t count = od_[Key(uint16_t(0x1600 + k), 0)].value;
    for (uint8_t s = 1; s <= count; ++s) bytes += int(od_[Key(uint16_t(0x1600 + k), s)].value & 0xFF) / 8;
    if (f.dlc < bytes) {
      SendEmcy(bus, 0x8210, 0x10);  // PDO not processed due to length error
      return;
    }
    rpdo_frames_[k] = f;
    rpdo_have_[k] = true;
    const uint32_t type = od_[Key(comm, 2)].value;
    if (type >= 254) ApplyRpdos();  // event-driven: applies at once
    return;
  }
}

void SimDrive::Tick(double t_s, MemoryBus& bus) {
  if (first_tick_s_ < 0) {
    first_tick_s_ = t_s;
    last_tick_s_ = t_s;
  }
  const double dt = t_s - last_tick_s_;
  last_tick_s_ = t_s;
  if (silent_) return;
  if (!booted_) {
    if (t_s - first_tick_s_ >= config_.boot_time_s) {
      booted_ = true;
      Send(bus, canopen::HeartbeatFrame(config_.node_id, NmtState::kBootUp));
      nmt_ = uint8_t(NmtState::kPreOperational);
      if (state_ == DriveState::kNotReadyToSwitchOn) state_ = DriveState::kSwitchOnDisabled;
      last_hb_s_ = t_s;
    }
    return;
  }
  if (fault_pending_emcy_) {
    fault_pending_emcy_ = false;
    SendEmcy(bus, fault_code_, fault_reg_);
  }
  // Velocity loop and motion.
  double v_cmd = 0.0;
  if (state_ == DriveState::kOperationEnabled) {
    v_cmd = double(int32_t(od_[Key(0x60FF, 0)].value));
  } else if (state_ == DriveState::kQuickStopActive) {
    const double a = double(od_[Key(0x6085, 0)].value);
    const double step = a * dt;
    v_qs_ = std::fabs(v_qs_) <= step ? 0.0 : v_qs_ - std::copysign(step, v_qs_);
    v_cmd = v_qs_;
    const int qs_option = int16_t(od_[Key(0x605A, 0)].value);
    if (v_qs_ == 0.0 && std::fabs(v_) < 1.0 && (qs_option == 1 || qs_option == 2)) {
      state_ = DriveState::kSwitchOnDisabled;
    }
  } else if (state_ == DriveState::kFaultReactionActive) {
    state_ = DriveState::kFault;
  }
  v_cmd_ = v_cmd;
  if (dt > 0 && !follow_plant_) {
    v_ = v_cmd + (v_ - v_cmd) * std::exp(-dt / config_.tau_s);
    x_ += v_ * dt;
  }
  // Heartbeat producer.
  const double period = od_[Key(0x1017, 0)].value * 1e-3;
  if (period > 0 && heartbeat_on_ && t_s - last_hb_s_ >= period - 1e-9) {
    last_hb_s_ = t_s;
    Send(bus, canopen::HeartbeatFrame(config_.node_id, canopen::NmtState(nmt_)));
  }
  // Heartbeat consumer of the host: monitoring starts with the first heartbeat.
  const uint32_t hb = od_[Key(0x1016, 1)].value;
  const double consumer = (hb & 0xFFFF) * 1e-3;
  if (consumer > 0 && host_hb_last_s_ >= 0 && !host_hb_lost_ && t_s - host_hb_last_s_ > consumer) {
    host_hb_lost_ = true;
    SendEmcy(bus, 0x8130, 0x10);
    // CiA 301 error behaviour 0x1029:01 = 0 (default): an operational node goes pre-operational,
    // so it stops taking RPDOs from the lost host.
    if (nmt_ == uint8_t(canopen::NmtState::kOperational)) nmt_ = uint8_t(canopen::NmtState::kPreOperational);
    if (state_ == DriveState::kOperationEnabled) {
      switch (int16_t(od_[Key(0x6007, 0)].value)) {
        case 1: EnterFault(0x8130, 0x11, &bus); break;
        case 2: state_ = DriveState::kSwitchOnDisabled; break;
        case 3:
          state_ = DriveState::kQuickStopActive;
          v_qs_ = v_;
          break;
        default: break;
      }
    }
  }
}

}  // namespace forcebot::can::cia402
