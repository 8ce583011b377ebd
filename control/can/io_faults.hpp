// Named fault reasons raised by the CAN protocol layer (bus, CANopen/CiA 402 drives, ATI sensors, E-stop),
// collected in a fixed-size, allocation-free RigIoFaults record; the backend reports them to the safety supervisor
// as the I/O's health. What the supervisor judges from the readings themselves (limit switches, sensor staleness
// and range, the E-stop while running) is not recorded here: the devices report it, the supervisor decides.
// Rate: raised from the 1 kHz Process() calls; read by the supervisor every cycle.
// A fault is sticky (it stays in the record until Clear()); repeats of the same (code, source) bump a count.
// Severity kStop means "the rig must make a safe stop"; kWarn is logged, the rig keeps running.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace forcebot::can {

enum class FaultCode : uint8_t {
  // bus
  kBusOff,                // controller went bus-off (error frame or state poll)
  kBusErrorPassive,       // controller error-passive (warn)
  kBusDown,               // interface not up / not open
  kBusRestartFailed,      // Restart() after bus-off did not bring the bus back
  kRxOverflow,            // frames dropped before we read them (SO_RXQ_OVFL) (warn)
  kTxRefused,             // a frame we had to send could not be queued
  // CANopen node / SDO
  kNodeMissing,           // the first SDO of the start-up got no answer: the node is not on the bus
  kSdoTimeout,            // an SDO transfer timed out (detail: index << 8 | sub)
  kSdoAbort,              // the server aborted an SDO transfer (detail: abort code, detail2: index << 8 | sub)
  kSdoProtocol,           // an SDO reply that does not fit the transfer (wrong index, toggle, size)
  kHeartbeatLost,         // no heartbeat from a node within its consumer time
  kNodeRebooted,          // a node sent a boot-up message while we were using it
  kNodeStateUnexpected,   // a node's heartbeat reports an NMT state we did not command (detail: state)
  kEmcy,                  // a node sent an EMCY (detail: error code, detail2: error register)
  kPdoTimeout,            // a cyclic TPDO did not arrive for too many cycles
  kUnknownNode,           // a heartbeat from a node id the layout does not have (detail: node id) (warn)
  // CiA 402 drive
  kDriveFault,            // statusword reports Fault / Fault reaction active
  kDriveLeftOperation,    // the drive left Operation enabled without being told (detail: statusword)
  kDriveQuickStop,        // the drive is in Quick stop active without being told
  kDriveEnableTimeout,    // the drive did not reach the requested state in time (detail: statusword)
  kDriveModeMismatch,     // 0x6061 mode display is not cyclic synchronous velocity (detail: mode)
  // ATI NETCANOEM sensor (one per status bit, then protocol faults)
  kAtiWatchdogReset,      // status bit 0 (warn)
  kAtiDacAdcTooHigh,      // status bit 1
  kAtiDacAdcTooLow,       // status bit 2
  kAtiArtificialGround,   // status bit 3: artificial analog ground out of range
  kAtiSupplyHigh,         // status bit 4
  kAtiSupplyLow,          // status bit 5
  kAtiBadCalibration,     // status bit 6: bad active calibration
  kAtiEepromFailure,      // status bit 7
  kAtiConfigInvalid,      // status bit 8
  kAtiReservedBit,        // status bits 9, 10 or 13 (undocumented) set
  kAtiTempHigh,           // status bit 11: sensor temperature too high
  kAtiTempLow,            // status bit 12: sensor temperature too low
  kAtiCanBusError,        // status bit 14: the sensor saw CAN bus errors (warn)
  kAtiAnyError,           // status bit 15 (set with any error)
  kAtiStartupFailed,      // a start-up query got no (or no valid) reply (detail: opcode)
  kAtiBadUnits,           // unknown force/torque unit code (detail: force << 8 | torque)
  kAtiCalibrationMismatch,// the active-calibration echo differs from the request (detail: echoed index)
  kAtiReplyMissed,        // a READ_SG reply did not arrive before the next poll (warn)
  kAtiLateReply,          // a reply arrived after its deadline (it is discarded)
  kAtiOutOfOrder,         // reply halves out of order or unpaired (the reading is discarded)
  // E-stop receiver: start-up only (the sequencer does not enable with the E-stop pressed or silent); while the
  // rig runs the supervisor judges the E-stop from the readings (pressed, heartbeat time)
  kEstopHeartbeatLost,    // the E-stop receiver's heartbeat frame stopped
  kEstopPressed,          // the E-stop heartbeat reports the button pressed
  // sequencing
  kStartupTimeout,        // a start-up phase did not finish in its time budget (detail: phase)
  kTareLoaded,            // the tare saw a load on a platform (someone on it?) (detail: untared |F| in N)
  kStopRequested,         // the host asked for a stop (informational, warn)
  kCount
};

enum class Severity : uint8_t { kWarn, kStop };

// snake_case name of a fault code ("sdo_abort", "ati_supply_low", ...).
const char* FaultName(FaultCode code);
// Default severity of a fault code.
Severity FaultSeverity(FaultCode code);

struct FaultEntry {
  FaultCode code = FaultCode::kCount;
  Severity severity = Severity::kWarn;
  const char* source = "";   // device name (points into the owning device's configuration: stable)
  uint32_t detail = 0;       // code-specific (see FaultCode)
  uint32_t detail2 = 0;
  double first_t_s = 0.0;    // when it was first raised
  double last_t_s = 0.0;
  uint32_t count = 0;        // how many times it was raised
};

// The fault record handed to the supervisor. Fixed capacity: once full, further distinct faults only set
// `overflowed` (and stop_requested if they are stop faults).
struct RigIoFaults {
  static constexpr int kCapacity = 48;
  FaultEntry entries[kCapacity];
  int size = 0;
  bool stop_requested = false;   // at least one kStop fault was raised
  bool overflowed = false;

  // Raise (or repeat) a fault. Allocation-free; safe in the 1 kHz path.
  void Raise(FaultCode code, const char* source, double t_s, uint32_t detail = 0, uint32_t detail2 = 0);
  void Raise(FaultCode code, Severity severity, const char* source, double t_s, uint32_t detail = 0,
             uint32_t detail2 = 0);
  bool Has(FaultCode code) const;
  bool Has(FaultCode code, const char* source) const;
  const FaultEntry* Find(FaultCode code) const;
  int StopCount() const;
  void Clear();
  // "right_x: sdo_abort 0x06090030 value_range_exceeded (0x6060:00)": for logs, not for the 1 kHz path.
  static std::string Describe(const FaultEntry& e);
  // The same text into a caller's buffer (truncated to n - 1 characters): allocation-free, for the 1 kHz path.
  static void DescribeTo(const FaultEntry& e, char* out, size_t n);
  // All entries, one per line.
  std::string Summary() const;
};

}  // namespace forcebot::can
