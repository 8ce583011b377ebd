// Fault names, severities and the fixed-size fault record (see io_faults.hpp).
#include "control/can/io_faults.hpp"

#include <cstdio>
#include <cstring>

#include "control/can/canopen.hpp"

namespace forcebot::can {

namespace {
struct Info {
  const char* name;
  Severity severity;
};
constexpr Info kInfo[] = {
    {"bus_off", Severity::kStop},
    {"bus_error_passive", Severity::kWarn},
    {"bus_down", Severity::kStop},
    {"bus_restart_failed", Severity::kStop},
    {"rx_overflow", Severity::kWarn},
    {"tx_refused", Severity::kStop},
    {"node_missing", Severity::kStop},
    {"sdo_timeout", Severity::kStop},
    {"sdo_abort", Severity::kStop},
    {"sdo_protocol", Severity::kStop},
    {"heartbeat_lost", Severity::kStop},
    {"node_rebooted", Severity::kStop},
    {"node_state_unexpected", Severity::kStop},
    {"emcy", Severity::kStop},
    {"pdo_timeout", Severity::kStop},
    {"unknown_node", Severity::kWarn},
    {"drive_fault", Severity::kStop},
    {"drive_left_operation", Severity::kStop},
    {"drive_quick_stop", Severity::kStop},
    {"drive_enable_timeout", Severity::kStop},
    {"drive_mode_mismatch", Severity::kStop},
    {"ati_watchdog_reset", Severity::kWarn},
    {"ati_dac_adc_too_high", Severity::kStop},
    {"ati_dac_adc_too_low", Severity::kStop},
    {"ati_artificial_ground_out_of_range", Severity::kStop},
    {"ati_supply_too_high", Severity::kStop},
    {"ati_supply_too_low", Severity::kStop},
    {"ati_bad_active_calibration", Severity::kStop},
    {"ati_eeprom_failure", Severity::kStop},
    {"ati_configuration_invalid", Severity::kStop},
    {"ati_reserved_status_bit", Severity::kStop},
    {"ati_temperature_too_high", Severity::kStop},
    {"ati_temperature_too_low", Severity::kStop},
    {"ati_can_bus_error", Severity::kWarn},
    {"ati_any_error", Severity::kStop},
    {"ati_startup_failed", Severity::kStop},
    {"ati_bad_units", Severity::kStop},
    {"ati_calibration_mismatch", Severity::kStop},
    {"ati_reply_missed", Severity::kWarn},
    {"ati_late_reply", Severity::kStop},
    {"ati_out_of_order", Severity::kStop},
    {"estop_heartbeat_lost", Severity::kStop},
    {"estop_pressed", Severity::kStop},
    {"startup_timeout", Severity::kStop},
    {"tare_loaded", Severity::kStop},
    {"stop_requested", Severity::kWarn},
};
static_assert(sizeof kInfo / sizeof kInfo[0] == size_t(FaultCode::kCount), "one name per fault code");
}  // namespace

const char* FaultName(FaultCode code) {
  return code < FaultCode::kCount ? kInfo[size_t(code)].name : "unknown_fault";
}
Severity FaultSeverity(FaultCode code) {
  return code < FaultCode::kCount ? kInfo[size_t(code)].severity : Severity::kStop;
}

void RigIoFaults::Raise(FaultCode code, const char* source, double t_s, uint32_t detail, uint32_t detail2) {
  Raise(code, FaultSeverity(code), source, t_s, detail, detail2);
}

void RigIoFaults::Raise(FaultCode code, Severity severity, const char* source, double t_s, uint32_t detail,
                        uint32_t detail2) {
  if (severity == Severity::kStop) stop_requested = true;
  for (int i = 0; i < size; ++i) {
    FaultEntry& e = entries[i];
    if (e.code == code && std::strcmp(e.source, source) == 0) {
      ++e.count;
      e.last_t_s = t_s;
      if (severity == Severity::kStop) e.severity = Severity::kStop;
      return;
    }
  }
  if (size == kCapacity) {
    overflowed = true;
    return;
  }
  FaultEntry& e = entries[size++];
  e.code = code;
  e.severity = severity;
  e.source = source;
  e.detail = detail;
  e.detail2 = detail2;
  e.first_t_s = e.last_t_s = t_s;
  e.count = 1;
}

bool RigIoFaults::Has(FaultCode code) const { return Find(code) != nullptr; }

bool RigIoFaults::Has(FaultCode code, const char* source) const {
  for (int i = 0; i < size; ++i) {
    if (entries[i].code == code && std::strcmp(entries[i].source, source) == 0) return true;
  }
  return false;
}

const FaultEntry* RigIoFaults::Find(FaultCode code) const {
  for (int i = 0; i < size; ++i) {
    if (entries[i].code == code) return &entries[i];
  }
  return nullptr;
}

int RigIoFaults::StopCount() const {
  int n = 0;
  for (int i = 0; i < size; ++i) n += entries[i].severity == Severity::kStop;
  return n;
}

void RigIoFaults::Clear() {
  size = 0;
  stop_requested = false;
  overflowed = false;
}

void RigIoFaults::DescribeTo(const FaultEntry& e, char* buf, size_t n) {
  if (n == 0) return;
  const char* sev = e.severity == Severity::kStop ? "stop" : "warn";
  int len = 0;
  switch (e.code) {
    case FaultCode::kSdoAbort:
      len = std::snprintf(buf, n, "%s: %s 0x%08X %s (0x%04X:%02X) [%s]", e.source, FaultName(e.code), e.detail,
                          canopen::SdoAbortName(e.detail), e.detail2 >> 8, e.detail2 & 0xFF, sev);
      break;
    case FaultCode::kSdoTimeout:
    case FaultCode::kNodeMissing:
    case FaultCode::kSdoProtocol:
      len = std::snprintf(buf, n, "%s: %s (0x%04X:%02X) [%s]", e.source, FaultName(e.code), e.detail >> 8,
                          e.detail & 0xFF, sev);
      break;
    case FaultCode::kEmcy: {
      char reg[96];
      canopen::ErrorRegisterText(uint8_t(e.detail2), reg, sizeof reg);
      len = std::snprintf(buf, n, "%s: emcy 0x%04X %s, error register 0x%02X (%s) [%s]", e.source, e.detail,
                          canopen::EmcyCodeName(uint16_t(e.detail)), e.detail2, reg, sev);
      break;
    }
    case FaultCode::kNodeStateUnexpected:
      len = std::snprintf(buf, n, "%s: %s (%s) [%s]", e.source, FaultName(e.code),
                          canopen::NmtStateName(uint8_t(e.detail)), sev);
      break;
    case FaultCode::kTareLoaded:
      len = std::snprintf(buf, n, "%s: %s: |F| %u N at the tare: is someone on the platform? [%s]", e.source,
                          FaultName(e.code), e.detail, sev);
      break;
    default:
      len = std::snprintf(buf, n, "%s: %s (detail 0x%X) [%s]", e.source, FaultName(e.code), e.detail, sev);
      break;
  }
  if (e.count > 1 && len >= 0 && size_t(len) < n) std::snprintf(buf + len, n - size_t(len), " x%u", e.count);
}

std::string RigIoFaults::Describe(const FaultEntry& e) {
  char buf[320];
  DescribeTo(e, buf, sizeof buf);
  return buf;
}

std::string RigIoFaults::Summary() const {
  std::string s;
  for (int i = 0; i < size; ++i) s += Describe(entries[i]) + "\n";
  if (overflowed) s += "(more faults were dropped: the record is full)\n";
  return s;
}

}  // namespace forcebot::can
