// What a device (a force sensor, the backend's I/O layer) says about itself, typed: ok, warning or fault, with a
// named cause. Devices only report; the safety supervisor (control/core/supervisor.hpp) alone judges: a fault
// stops the rig (its safe stop, with this cause named), a warning is logged and surfaced and never stops it.
// `cause` is the reporting layer's own code (the CAN backend's can::FaultCode); `cause_name` its static snake_case
// name ("ati_supply_low"), for logs and reports only: no decision reads it.
#pragma once

#include <cstdint>

namespace forcebot {

enum class HealthLevel : std::uint8_t { kOk = 0, kWarning = 1, kFault = 2 };

inline const char* HealthLevelName(HealthLevel l) noexcept {
  switch (l) {
    case HealthLevel::kOk: return "ok";
    case HealthLevel::kWarning: return "warning";
    case HealthLevel::kFault: return "fault";
  }
  return "unknown";
}

struct Health {
  HealthLevel level = HealthLevel::kOk;
  std::uint16_t cause = 0;       // the reporting layer's code (0 with kOk)
  const char* cause_name = "";   // static string, never freed ("" with kOk)
};

// The worse of two reports: a fault over a warning over ok; the first of two equals.
constexpr const Health& Worse(const Health& a, const Health& b) noexcept { return b.level > a.level ? b : a; }

}  // namespace forcebot
