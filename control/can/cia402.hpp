// CiA 402 servo drive over CANopen, host side: statusword decoding, controlword commands, unit conversion
// (encoder counts <-> metres), and Cia402Drive, the state machine that configures one drive by SDO at
// start-up (mode 9 = cyclic synchronous velocity, PDO maps, heartbeat producer 0x1017 and consumer 0x1016,
// abort-connection option 0x6007, quick-stop option 0x605A, interpolation period 0x60C2), starts it (NMT),
// walks the drive state machine to the requested state, and exchanges PDOs every cycle while supervising it
// (statusword, TPDO timeouts, heartbeat, EMCY; the limit switches are reported in DriveStatus, the supervisor judges them).
//
// Drive state from the statusword (bits 6 5 3 2 1 0 = SOD QS F OE SO RTSO):
//   xxxx xxxx x0xx 0000  Not ready to switch on      xxxx xxxx x1xx 0000  Switch on disabled
//   xxxx xxxx x01x 0001  Ready to switch on          xxxx xxxx x01x 0011  Switched on
//   xxxx xxxx x01x 0111  Operation enabled           xxxx xxxx x00x 0111  Quick stop active
//   xxxx xxxx x0xx 1111  Fault reaction active       xxxx xxxx x0xx 1000  Fault
// Controlword commands (bits 7 3 2 1 0): shutdown 0x06, switch on 0x07, enable operation 0x0F,
//   disable voltage 0x00, quick stop 0x02, disable operation 0x07, fault reset 0x80 (rising edge of bit 7).
//
// Units: position_actual 0x6064 in encoder counts, velocity 0x606C / 0x60FF in counts per second of the
// motor encoder (assumption: no factor group configured); metres through the gear and the stage:
//     x_m = counts * travel_per_rev_m / (gear_ratio * encoder_counts_per_rev)
//
// Rate: Process/OnFrame/WriteCyclic from the 1 kHz loop with the time passed in; no clock, no blocking,
// no allocation after Configure(), no exceptions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "control/can/bus_layout.hpp"
#include "control/can/can_bus.hpp"
#include "control/can/canopen.hpp"
#include "control/can/io_faults.hpp"

namespace forcebot::can::cia402 {

enum class DriveState : uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};
const char* DriveStateName(DriveState s);
DriveState DecodeStatusword(uint16_t sw);

namespace cw {
constexpr uint16_t kShutdown = 0x0006;
constexpr uint16_t kSwitchOn = 0x0007;
constexpr uint16_t kDisableOperation = 0x0007;
constexpr uint16_t kEnableOperation = 0x000F;
constexpr uint16_t kDisableVoltage = 0x0000;
constexpr uint16_t kQuickStop = 0x0002;
constexpr uint16_t kFaultReset = 0x0080;
}  // namespace cw

// Digital inputs 0x60FD (CiA 402): bit 0 negative limit switch, bit 1 positive limit switch, bit 2 home.
constexpr uint32_t kDiNegativeLimit = 1u << 0;
constexpr uint32_t kDiPositiveLimit = 1u << 1;
constexpr uint32_t kDiHome = 1u << 2;

constexpr int8_t kModeCyclicSyncVelocity = 9;

// Counts <-> SI for one axis (values from the rig profile's Drivetrain).
struct DriveUnits {
  double encoder_counts_per_rev = 8388608;  // 23-bit, motor side
  double gear_ratio = 1.0;                  // motor rev per output rev
  double travel_per_rev_m = 0.1;            // linear travel per output revolution
  double MetresPerCount() const { return travel_per_rev_m / (gear_ratio * encoder_counts_per_rev); }
  double CountsToMetres(int32_t counts) const { return counts * MetresPerCount(); }
  double CountsPerSToMps(int32_t counts_per_s) const { return counts_per_s * MetresPerCount(); }
  // Rounded to the nearest count, saturated to int32.
  int32_t MetresToCounts(double x_m) const;
  int32_t MpsToCountsPerS(double v_mps) const;
};

// Everything the host reports about one drive, every cycle (the supervisor's input).
struct DriveStatus {
  uint16_t statusword = 0;
  DriveState state = DriveState::kNotReadyToSwitchOn;
  int8_t mode_display = 0;
  int32_t position_counts = 0;
  int32_t velocity_counts_per_s = 0;
  uint32_t digital_inputs = 0;
  double position_m = 0.0;
  double velocity_mps = 0.0;                // from 0x606C (as fresh as its TPDO)
  double velocity_from_position_mps = 0.0;  // finite difference of consecutive position TPDOs
  bool limit_negative = false, limit_positive = false;
  double t_s = 0.0;                         // receive time of the newest TPDO carrying the statusword
  uint64_t tpdo_count = 0;
  bool valid = false;                       // at least one TPDO since start
  uint8_t nmt_state = 0xFF;                 // from the heartbeat
  uint16_t last_emcy_code = 0;
  uint8_t error_register = 0;
};

// What the host must know to run one drive.
struct DriveConfig {
  DriveLayout layout;                       // node id, name, PDO maps, heartbeat, options
  DriveUnits units;
  int host_node_id = 0x7F;
  double host_heartbeat_timeout_s = 0.15;   // written into the drive's 0x1016
  double cycle_s = 0.001;                   // SYNC period (0x60C2 interpolation period)
  double sdo_timeout_s = 0.05;
  double state_timeout_s = 0.5;             // each drive-state transition must finish within this
};

enum class DrivePhase : uint8_t {
  kIdle,          // nothing yet
  kConfiguring,   // SDO sequence running (node must be pre-operational)
  kConfigured,    // all SDOs done; waiting for Start()
  kStarting,      // NMT start sent; waiting for operational (heartbeat or first TPDO)
  kOperational,   // PDOs running; the drive state machine follows the requested target
  kFault,         // configuration or start failed (see the fault record); nothing more is sent
};
const char* DrivePhaseName(DrivePhase p);

class Cia402Drive {
 public:
  // Builds the SDO configuration sequence (allocates here, never later).
  Cia402Drive(DriveConfig config, RigIoFaults* faults);

  void BeginConfigure(double now_s);  // runs the SDO sequence from Process()
  void Start(double now_s, CanBus& bus);  // NMT start this node (after kConfigured)
  // Target drive state: kOperationEnabled (run), kReadyToSwitchOn (dry run / after a stop),
  // kSwitchOnDisabled (power off). The controlword walks toward it one transition at a time; a drive in
  // Fault is fault-reset on the way, unless it faulted after reaching the target (then it stays in Fault
  // until RequestState is called again).
  void RequestState(DriveState target, double now_s);
  DriveState Target() const { return target_; }
  bool AtTarget() const;

  // Every frame received on this drive's bus; true if it was this node's (SDO, TPDO, EMCY, heartbeat).
  bool OnFrame(const CanFrame& f);
  // SDO sequence, start-up checks, heartbeat and PDO supervision. Call every cycle before WriteCyclic.
  void Process(double now_s, CanBus& bus);
  // The host's command for this cycle (held between calls).
  void SetTargetVelocity(double v_mps) { v_cmd_mps_ = v_mps; }
  // Send the RPDOs due in this cycle (`cycle` counts control cycles). Only in kOperational.
  void WriteCyclic(uint64_t cycle, CanBus& bus);
  // Called when the host sent a SYNC (counts SYNCs for the TPDO timeout).
  void OnSyncSent() { ++syncs_; }
  // Turn run-time supervision (the drive left Operation enabled without being told) on once enabled.
  void Supervise(bool on) { supervise_ = on; }

  DrivePhase Phase() const { return phase_; }
  const DriveStatus& Status() const { return status_; }
  const DriveConfig& Config() const { return config_; }
  uint16_t Controlword() const { return controlword_; }
  uint32_t Serial() const { return serial_; }
  const char* DeviceName() const { return device_name_; }
  const char* Name() const { return config_.layout.name.c_str(); }
  size_t SdoSteps() const { return steps_.size(); }
  size_t SdoStepsDone() const { return step_; }

 private:
  struct Step {
    bool upload;
    uint16_t index;
    uint8_t sub;
    uint32_t value;
    uint8_t size;
    bool optional;  // an abort "object does not exist" is accepted
    uint8_t what;   // what to do with an upload's answer (see the .cpp)
  };
  void BuildSteps();
  void Raise(FaultCode code, uint32_t detail = 0, uint32_t detail2 = 0);
  void FailPhase(FaultCode code, uint32_t detail = 0, uint32_t detail2 = 0);
  void OnTpdo(const PdoLayout& p, const CanFrame& f);
  void StepStateMachine(double now_s);

  DriveConfig config_;
  RigIoFaults* faults_;
  std::vector<Step> steps_;
  size_t step_ = 0;
  bool step_started_ = false;
  canopen::SdoClient sdo_;
  canopen::HeartbeatConsumer hb_;
  DrivePhase phase_ = DrivePhase::kIdle;
  DriveState target_ = DriveState::kSwitchOnDisabled;
  double target_t_s_ = 0.0;      // when the current transition started
  DriveState last_state_ = DriveState::kNotReadyToSwitchOn;
  bool reached_target_once_ = false;
  bool supervise_ = false;
  uint16_t controlword_ = cw::kDisableVoltage;
  bool fault_reset_high_ = false;
  double v_cmd_mps_ = 0.0;
  double now_s_ = 0.0;
  double start_t_s_ = 0.0;
  uint64_t syncs_ = 0, syncs_at_last_tpdo_ = 0;
  bool pdo_timeout_raised_ = false;
  bool have_prev_pos_ = false;
  int32_t prev_pos_counts_ = 0;
  uint64_t prev_pos_sync_ = 0;
  DriveStatus status_;
  uint32_t serial_ = 0;
  char device_name_[33] = {};
};

}  // namespace forcebot::can::cia402
