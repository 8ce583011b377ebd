// CiA 402 drive, host side (see cia402.hpp).
#include "control/can/cia402.hpp"

#include <cmath>
#include <cstring>
#include <utility>

namespace forcebot::can::cia402 {

const char* DriveStateName(DriveState s) {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn: return "not_ready_to_switch_on";
    case DriveState::kSwitchOnDisabled: return "switch_on_disabled";
    case DriveState::kReadyToSwitchOn: return "ready_to_switch_on";
    case DriveState::kSwitchedOn: return "switched_on";
    case DriveState::kOperationEnabled: return "operation_enabled";
    case DriveState::kQuickStopActive: return "quick_stop_active";
    case DriveState::kFaultReactionActive: return "fault_reaction_active";
    case DriveState::kFault: return "fault";
  }
  return "?";
}

DriveState DecodeStatusword(uint16_t sw) {
  if ((sw & 0x004F) == 0x0000) return DriveState::kNotReadyToSwitchOn;
  if ((sw & 0x004F) == 0x0040) return DriveState::kSwitchOnDisabled;
  if ((sw & 0x006F) == 0x0021) return DriveState::kReadyToSwitchOn;
  if ((sw & 0x006F) == 0x0023) return DriveState::kSwitchedOn;
  if ((sw & 0x006F) == 0x0027) return DriveState::kOperationEnabled;
  if ((sw & 0x006F) == 0x0007) return DriveState::kQuickStopActive;
  if ((sw & 0x004F) == 0x000F) return DriveState::kFaultReactionActive;
  if ((sw & 0x004F) == 0x0008) return DriveState::kFault;
  return DriveState::kNotReadyToSwitchOn;  // undefined bit patterns: treat as not ready
}

namespace {
int32_t SaturatingRound(double v) {
  const double r = std::round(v);
  if (r >= 2147483647.0) return 2147483647;
  if (r <= -2147483648.0) return int32_t(-2147483647 - 1);
  return int32_t(r);
}
}  // namespace

int32_t DriveUnits::MetresToCounts(double x_m) const { return SaturatingRound(x_m / MetresPerCount()); }
int32_t DriveUnits::MpsToCountsPerS(double v_mps) const { return SaturatingRound(v_mps / MetresPerCount()); }

const char* DrivePhaseName(DrivePhase p) {
  switch (p) {
    case DrivePhase::kIdle: return "idle";
    case DrivePhase::kConfiguring: return "configuring";
    case DrivePhase::kConfigured: return "configured";
    case DrivePhase::kStarting: return "starting";
    case DrivePhase::kOperational: return "operational";
    case DrivePhase::kFault: return "fault";
  }
  return "?";
}

namespace {
enum What : uint8_t { kNone = 0, kPresence = 1, kSerial = 2, kDeviceName = 3, kModeCheck = 4, kArmHeartbeat = 5 };
}

Cia402Drive::Cia402Drive(DriveConfig config, RigIoFaults* faults) : config_(std::move(config)), faults_(faults) {
  const int node = config_.layout.node_id;
  sdo_.Configure(node, config_.sdo_timeout_s);
  hb_.Configure(node, config_.layout.heartbeat_timeout_s);
  BuildSteps();
}

void Cia402Drive::BuildSteps() {
  const DriveLayout& L = config_.layout;
  const int node = L.node_id;
  steps_.clear();
  steps_.reserve(96);
  auto up = [&](uint16_t i, uint8_t s, uint8_t what, bool optional) {
    steps_.push_back({true, i, s, 0, 0, optional, what});
  };
  auto down = [&](uint16_t i, uint8_t s, uint32_t v, uint8_t size, uint8_t what = kNone) {
    steps_.push_back({false, i, s, v, size, false, what});
  };
  up(0x1000, 0, kPresence, false);  // device type: is the node there at all?
  up(0x1018, 4, kSerial, true);     // identity: serial number
  up(0x1008, 0, kDeviceName, true); // manufacturer device name (segmented)
  down(0x6060, 0, uint32_t(uint8_t(kModeCyclicSyncVelocity)), 1);
  // PDO mapping (CiA 301): invalidate, clear the map, write the entries, set the count,
  // set the transmission type, validate. Unused PDOs are only invalidated.
  for (int dir = 0; dir < 2; ++dir) {
    const bool tx = dir == 1;
    const std::vector<PdoLayout>& pdos = tx ? L.tpdo : L.rpdo;
    for (int k = 1; k <= 4; ++k) {
      const uint32_t cob = tx ? canopen::TpdoId(k, node) : canopen::RpdoId(k, node);
      const uint16_t comm = uint16_t((tx ? 0x1800 : 0x1400) + k - 1);
      const uint16_t map = uint16_t((tx ? 0x1A00 : 0x1600) + k - 1);
      down(comm, 1, 0x80000000u | cob, 4);
      const PdoLayout* p = nullptr;
      for (const auto& q : pdos) {
        if (q.number == k) p = &q;
      }
      if (!p) continue;
      down(map, 0, 0, 1);
      for (size_t i = 0; i < p->objects.size(); ++i) {
        const PdoObjectInfo* o = p->objects[i];
        down(map, uint8_t(i + 1), (uint32_t(o->index) << 16) | (uint32_t(o->sub) << 8) | o->bits, 4);
      }
      down(map, 0, uint32_t(p->objects.size()), 1);
      // TPDO: synchronous, every n-th SYNC. RPDO: synchronous (applied at the next SYNC).
      down(comm, 2, tx ? uint32_t(p->every_cycles) : 1u, 1);
      down(comm, 1, cob, 4);
    }
  }
  const uint32_t hb_ms = uint32_t(std::lround(L.heartbeat_period_s * 1e3));
  down(0x1017, 0, hb_ms, 2, kArmHeartbeat);
  const uint32_t cons_ms = uint32_t(std::lround(config_.host_heartbeat_timeout_s * 1e3));
  down(0x1016, 1, (uint32_t(config_.host_node_id) << 16) | (cons_ms & 0xFFFF), 4);
  down(0x6007, 0, uint32_t(uint16_t(int16_t(L.abort_connection_option))), 2);
  down(0x605A, 0, uint32_t(uint16_t(int16_t(L.quick_stop_option))), 2);
  // Interpolation time period 0x60C2: value * 10^index s. Pick the smallest exponent giving an integer.
  int exp10 = -3;
  double value = config_.cycle_s * 1e3;
  while (exp10 > -6 && std::fabs(value - std::round(value)) > 1e-9) {
    value *= 10;
    --exp10;
  }
  down(0x60C2, 1, uint32_t(std::lround(value)) & 0xFF, 1);
  down(0x60C2, 2, uint32_t(uint8_t(int8_t(exp10))), 1);
  up(0x6061, 0, kModeCheck, false);
}

void Cia402Drive::Raise(FaultCode code, uint32_t detail, uint32_t detail2) {
  if (faults_) faults_->Raise(code, Name(), now_s_, detail, detail2);
}

void Cia402Drive::FailPhase(FaultCode code, uint32_t detail, uint32_t detail2) {
  Raise(code, detail, detail2);
  phase_ = DrivePhase::kFault;
}

void Cia402Drive::BeginConfigure(double now_s) {
  now_s_ = now_s;
  phase_ = DrivePhase::kConfiguring;
  step_ = 0;
  step_started_ = false;
  status_ = DriveStatus{};
  hb_.Disarm();
}

void Cia402Drive::Start(double now_s, CanBus& bus) {
  now_s_ = now_s;
  if (phase_ != DrivePhase::kConfigured) return;
  if (!bus.TryWrite(canopen::NmtFrame(canopen::NmtCommand::kStart, config_.layout.node_id))) {
    Raise(FaultCode::kTxRefused, 0);
    return;
  }
  phase_ = DrivePhase::kStarting;
  start_t_s_ = now_s;
}

void Cia402Drive::RequestState(DriveState target, double now_s) {
  // Every request re-arms the transition (and is the only way to fault-reset a drive that faulted
  // after reaching its target: faults are sticky until the host asks again).
  target_ = target;
  target_t_s_ = now_s;
  reached_target_once_ = false;
}

bool Cia402Drive::AtTarget() const { return status_.valid && status_.state == target_; }

bool Cia402Drive::OnFrame(const CanFrame& f) {
  if (f.err || f.rtr || f.ext) return false;
  const int node = config_.layout.node_id;
  if (f.id == canopen::SdoServerToClientId(node)) {
    sdo_.OnFrame(f, f.t_s);
    return true;
  }
  if (f.id == canopen::HeartbeatId(node)) {
    hb_.OnFrame(f);
    status_.nmt_state = hb_.State();
    if (phase_ == DrivePhase::kOperational || phase_ == DrivePhase::kStarting) {
      if (hb_.State() == uint8_t(canopen::NmtState::kBootUp)) {
        Raise(FaultCode::kNodeRebooted, hb_.State());
      } else if (phase_ == DrivePhase::kOperational && hb_.State() != uint8_t(canopen::NmtState::kOperational)) {
        Raise(FaultCode::kNodeStateUnexpected, hb_.State());
      }
    }
    return true;
  }
  if (f.id == canopen::EmcyId(node)) {
    canopen::Emcy e;
    if (canopen::DecodeEmcy(f, e)) {
      status_.last_emcy_code = e.code;
      status_.error_register = e.error_register;
      if (e.code != 0) Raise(FaultCode::kEmcy, e.code, e.error_register);
    }
    return true;
  }
  for (const auto& p : config_.layout.tpdo) {
    if (f.id == canopen::TpdoId(p.number, node)) {
      if (phase_ == DrivePhase::kOperational || phase_ == DrivePhase::kStarting) OnTpdo(p, f);
      return true;
    }
  }
  return false;
}

void Cia402Drive::OnTpdo(const PdoLayout& p, const CanFrame& f) {
  if (f.dlc != p.Bytes()) return;  // a PDO of the wrong length is not processed (the timeout will tell)
  const uint8_t* d = f.data;
  bool has_sw = false, has_pos = false;
  for (const PdoObjectInfo* o : p.objects) {
    switch (o->index) {
      case 0x6041:
        status_.statusword = GetU16LE(d);
        status_.state = DecodeStatusword(status_.statusword);
        has_sw = true;
        break;
      case 0x6064:
        status_.position_counts = int32_t(GetU32LE(d));
        status_.position_m = config_.units.CountsToMetres(status_.position_counts);
        has_pos = true;
        break;
      case 0x606C:
        status_.velocity_counts_per_s = int32_t(GetU32LE(d));
        status_.velocity_mps = config_.units.CountsPerSToMps(status_.velocity_counts_per_s);
        break;
      case 0x60FD:
        status_.digital_inputs = GetU32LE(d);
        status_.limit_negative = (status_.digital_inputs & kDiNegativeLimit) != 0;
        status_.limit_positive = (status_.digital_inputs & kDiPositiveLimit) != 0;
        break;
      case 0x6061:
        status_.mode_display = int8_t(d[0]);
        break;
      default:
        break;
    }
    d += o->bits / 8;
  }
  if (has_pos) {
    if (have_prev_pos_ && syncs_ > prev_pos_sync_) {
      const double dt = double(syncs_ - prev_pos_sync_) * config_.cycle_s;
      // wrap-safe difference of the 32-bit position
      const int32_t dc = int32_t(uint32_t(status_.position_counts) - uint32_t(prev_pos_counts_));
      status_.velocity_from_position_mps = config_.units.CountsToMetres(dc) / dt;
    }
    have_prev_pos_ = true;
    prev_pos_counts_ = status_.position_counts;
    prev_pos_sync_ = syncs_;
  }
  if (has_sw) {
    status_.t_s = f.t_s;
    status_.valid = true;
    syncs_at_last_tpdo_ = syncs_;
    pdo_timeout_raised_ = false;
  }
  ++status_.tpdo_count;
}

void Cia402Drive::Process(double now_s, CanBus& bus) {
  now_s_ = now_s;
  if (hb_.Process(now_s)) Raise(FaultCode::kHeartbeatLost, uint32_t((now_s - hb_.LastTime()) * 1e3));
  switch (phase_) {
    case DrivePhase::kIdle:
    case DrivePhase::kConfigured:
    case DrivePhase::kFault:
      return;
    case DrivePhase::kConfiguring: {
      if (step_ >= steps_.size()) {
        phase_ = DrivePhase::kConfigured;
        return;
      }
      const Step& s = steps_[step_];
      if (!step_started_) {
        if (s.upload) {
          sdo_.StartUpload(s.index, s.sub, now_s);
        } else {
          sdo_.StartDownloadU32(s.index, s.sub, s.value, s.size, now_s);
        }
        step_started_ = true;
      }
      sdo_.Process(now_s, bus);
      const uint32_t where = (uint32_t(s.index) << 8) | s.sub;
      switch (sdo_.Status()) {
        case canopen::SdoStatus::kBusy:
        case canopen::SdoStatus::kIdle:
          return;
        case canopen::SdoStatus::kDone:
          if (s.what == kSerial) serial_ = sdo_.DataU32();
          if (s.what == kDeviceName) {
            const size_t n = sdo_.Size() < sizeof device_name_ - 1 ? sdo_.Size() : sizeof device_name_ - 1;
            std::memcpy(device_name_, sdo_.Data(), n);
            device_name_[n] = 0;
          }
          if (s.what == kModeCheck && int8_t(sdo_.Data()[0]) != kModeCyclicSyncVelocity) {
            FailPhase(FaultCode::kDriveModeMismatch, sdo_.Data()[0]);
            return;
          }
          if (s.what == kArmHeartbeat) hb_.Arm(now_s);
          break;
        case canopen::SdoStatus::kAborted:
          if (!(s.optional && (sdo_.AbortCode() == canopen::abort::kNoObject ||
                               sdo_.AbortCode() == canopen::abort::kNoSubIndex))) {
            FailPhase(FaultCode::kSdoAbort, sdo_.AbortCode(), where);
            return;
          }
          break;
        case canopen::SdoStatus::kTimeout:
          // No answer to the very first request: the node is not on the bus.
          FailPhase(step_ == 0 ? FaultCode::kNodeMissing : FaultCode::kSdoTimeout, where);
          sdo_.Process(now_s, bus);  // send our abort
          return;
        case canopen::SdoStatus::kError:
          FailPhase(FaultCode::kSdoProtocol, where, sdo_.AbortCode());
          sdo_.Process(now_s, bus);
          return;
      }
      ++step_;
      step_started_ = false;
      if (step_ >= steps_.size()) phase_ = DrivePhase::kConfigured;
      return;
    }
    case DrivePhase::kStarting: {
      if (status_.valid || hb_.State() == uint8_t(canopen::NmtState::kOperational)) {
        phase_ = DrivePhase::kOperational;
        target_t_s_ = now_s;
        return;
      }
      const double budget = std::fmax(config_.state_timeout_s, 3.0 * config_.layout.heartbeat_period_s);
      if (now_s - start_t_s_ > budget) FailPhase(FaultCode::kStartupTimeout, uint32_t(DrivePhase::kStarting));
      return;
    }
    case DrivePhase::kOperational:
      StepStateMachine(now_s);
      return;
  }
}

void Cia402Drive::StepStateMachine(double now_s) {
  const DriveState s = status_.valid ? status_.state : DriveState::kNotReadyToSwitchOn;
  // Supervision: after reaching Operation enabled, leaving it without being told is a fault.
  if (supervise_ && target_ == DriveState::kOperationEnabled && reached_target_once_ &&
      s != DriveState::kOperationEnabled && s != last_state_) {
    if (s == DriveState::kFault || s == DriveState::kFaultReactionActive) {
      Raise(FaultCode::kDriveFault, status_.statusword);
    } else if (s == DriveState::kQuickStopActive) {
      Raise(FaultCode::kDriveQuickStop, status_.statusword);
    } else {
      Raise(FaultCode::kDriveLeftOperation, status_.statusword);
    }
  }
  // PDO supervision: the statusword TPDO must come every `every_cycles` SYNCs.
  if (status_.valid && !pdo_timeout_raised_) {
    const PdoLayout* p = config_.layout.TpdoWith(0x6041);
    const uint64_t limit = uint64_t(config_.layout.pdo_timeout_cycles) * uint64_t(p ? p->every_cycles : 1);
    if (syncs_ - syncs_at_last_tpdo_ > limit) {
      Raise(FaultCode::kPdoTimeout, uint32_t(syncs_ - syncs_at_last_tpdo_));
      pdo_timeout_raised_ = true;
    }
  }
  if (s == target_) {
    reached_target_once_ = true;
  } else if (!reached_target_once_ && now_s - target_t_s_ > config_.state_timeout_s) {
    Raise(FaultCode::kDriveEnableTimeout, status_.statusword, uint32_t(target_));
    target_t_s_ = now_s;  // raise again only after another full timeout
  }
  last_state_ = s;
  // The next controlword: one transition toward the target.
  uint16_t c = cw::kDisableVoltage;
  bool fault_reset = false;
  switch (target_) {
    case DriveState::kOperationEnabled:
      switch (s) {
        case DriveState::kFault: fault_reset = !reached_target_once_; break;  // not after a run-time fault
        case DriveState::kSwitchOnDisabled: c = cw::kShutdown; break;
        case DriveState::kReadyToSwitchOn: c = cw::kSwitchOn; break;
        case DriveState::kSwitchedOn: c = cw::kEnableOperation; break;
        case DriveState::kOperationEnabled: c = cw::kEnableOperation; break;
        default: c = cw::kDisableVoltage; break;  // not ready, fault reaction, quick stop -> via SOD
      }
      break;
    case DriveState::kReadyToSwitchOn:
      switch (s) {
        case DriveState::kOperationEnabled: c = cw::kDisableOperation; break;
        case DriveState::kSwitchedOn:
        case DriveState::kReadyToSwitchOn:
        case DriveState::kSwitchOnDisabled: c = cw::kShutdown; break;
        default: c = cw::kDisableVoltage; break;
      }
      break;
    case DriveState::kQuickStopActive:
      c = (s == DriveState::kOperationEnabled || s == DriveState::kQuickStopActive) ? cw::kQuickStop
                                                                                   : cw::kDisableVoltage;
      break;
    default:  // switch on disabled: power off
      c = cw::kDisableVoltage;
      break;
  }
  if (fault_reset) {
    // Fault reset acts on the rising edge of bit 7: alternate 0x0000 / 0x0080 per controlword sent
    // (fault_reset_high_: the last controlword sent had bit 7 set).
    c = fault_reset_high_ ? cw::kDisableVoltage : cw::kFaultReset;
  }
  controlword_ = c;
}

void Cia402Drive::WriteCyclic(uint64_t cycle, CanBus& bus) {
  if (phase_ != DrivePhase::kOperational) return;
  const int node = config_.layout.node_id;
  const bool enabled = target_ == DriveState::kOperationEnabled && status_.state == DriveState::kOperationEnabled;
  const int32_t v = enabled ? config_.units.MpsToCountsPerS(v_cmd_mps_) : 0;
  for (const auto& p : config_.layout.rpdo) {
    if (cycle % uint64_t(p.every_cycles) != 0) continue;
    CanFrame f;
    f.id = canopen::RpdoId(p.number, node);
    f.dlc = uint8_t(p.Bytes());
    uint8_t* d = f.data;
    bool has_cw = false;
    for (const PdoObjectInfo* o : p.objects) {
      if (o->index == 0x6040) {
        PutU16LE(d, controlword_);
        has_cw = true;
      } else if (o->index == 0x60FF) {
        PutU32LE(d, uint32_t(v));
      }
      d += o->bits / 8;
    }
    if (!bus.TryWrite(f)) {
      Raise(FaultCode::kTxRefused, f.id);
      continue;
    }
    if (has_cw) fault_reset_high_ = (controlword_ & cw::kFaultReset) != 0;
  }
}

}  // namespace forcebot::can::cia402
