// The rig's CAN I/O: every bus of the layout with its drives, ATI sensors, SYNC, host heartbeat and E-stop
// receiver, run as one start-up sequencer and cyclic exchange. It is what the runtime's CAN backend wraps:
// the supervisor and controller see only RigIoInputs (wrench per foot, drive status per axis, E-stop) and
// RigIoFaults (named I/O faults), and hand back RigIoCommands (velocity per axis). RigIo reports; it does not judge
// the readings: sensor age and range, the limit switches and (while running) the E-stop are the supervisor's.
//
// Start-up: check buses -> configure (NMT pre-operational, each drive's SDO sequence, each sensor's queries;
// serials and names logged) -> start (NMT start, SYNC on) -> tare (average N readings per sensor, user off
// the platforms) -> enable (each drive to Operation enabled; --dry-run: to Ready to switch on only) -> run.
// Any stop fault before enabling ends in kFailed (nothing is enabled); so does a node the layout does not know
// (unknown_node is a stop fault until the drives run, a warning after) and, with tare_max_force_N, a loaded tare.
// The E-stop gates the enable: pressed or silent before the drives run, the start-up fails (estop_pressed,
// estop_heartbeat_lost). A stop fault while enabling, or RequestShutdown, starts the shutdown sequence: decelerate
// every axis command to 0 at stop_decel_mps2, hold hold_s at zero, then disable in order (disable operation ->
// shutdown -> disable voltage). A fault while running is only reported (Faults()): the safety supervisor above makes
// the safe stop and holds with the drives enabled; the backend runs the shutdown after it (CanRigBackend::Stop).
// Drives that lose the host (bus-off, host dead) stop themselves: their heartbeat consumer (0x1016) and
// abort-connection option (0x6007 = quick stop) are configured at start-up.
//
// Cycle order in Process(now_s) = ProcessRx + ProcessTx: read every frame of every bus -> state machines and
// supervision -> (a controller may run here) -> RPDOs (controlword + target velocity), SYNC, ATI READ_SG polls,
// host heartbeat.
// Rate: Process at the bus cycle (1 kHz); no clock, no blocking, no allocation after construction.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "control/can/ati_netcan.hpp"
#include "control/can/bus_layout.hpp"
#include "control/can/can_bus.hpp"
#include "control/can/cia402.hpp"
#include "control/can/io_faults.hpp"

namespace forcebot::can {

struct RigIoOptions {
  cia402::DriveUnits units_x;          // from the profile's axes.x.drivetrain
  cia402::DriveUnits units_z;
  bool dry_run = false;                // everything but enabling the drives
  int tare_samples = 50;               // readings averaged per sensor for the tare
  double sensor_timeout_s = 0.005;     // profile safety.sensor_timeout_s: each sensor's poll period must be shorter
  double stop_decel_mps2 = 5.0;        // profile safety.stop_decel_mps2: the shutdown's deceleration
  double hold_s = 0.2;                 // hold at zero velocity before disabling
  double sdo_timeout_s = 0.05;
  double state_timeout_s = 0.5;        // per drive-state transition
  double startup_timeout_s = 5.0;      // the whole start-up
  int max_frames_per_cycle = 512;      // per bus, so a babbling node cannot stall the loop
  // > 0: the tare fails (tare_loaded, the rig never enables) if a sensor's untared mean |F| exceeds this (N):
  // someone is standing on the platform, or the sensor is far off its zero.
  double tare_max_force_N = 0.0;
};

enum class RigIoPhase : uint8_t {
  kIdle,
  kCheckingBuses,
  kConfiguring,
  kStarting,
  kTaring,
  kEnabling,
  kRunning,   // drives enabled, commands followed
  kReady,     // dry run: configured, started, tared; drives held at Ready to switch on
  kStopping,  // decelerating the commands
  kHolding,   // zero velocity for hold_s
  kDisabling, // walking the drives down
  kStopped,   // done; drives disabled
  kFailed,    // start-up failed; nothing was enabled
};
const char* RigIoPhaseName(RigIoPhase p);
// The phases the cyclic exchange runs in (running, or the dry run's ready).
inline bool IsRunPhase(RigIoPhase p) { return p == RigIoPhase::kRunning || p == RigIoPhase::kReady; }

struct AxisIo {
  bool present = false;
  cia402::DriveStatus drive;
  double v_cmd_mps = 0.0;              // what was sent this cycle (after any stop ramp)
};

struct FootIo {
  bool sensor_present = false;
  ati::AtiReading force;               // tared wrench in N, N·m, with its status and timestamps
  PerAxis<AxisIo> axis;
};

struct RigIoInputs {
  PerFoot<FootIo> foot;
  bool estop_present = false;
  bool estop_pressed = false;          // the newest E-stop heartbeat says pressed
  double estop_last_s = -1.0;
  RigIoPhase phase = RigIoPhase::kIdle;
  double t_s = 0.0;
};

struct RigIoCommands {
  // DRIVE frame: the rig-frame command times the layout's direction (CanRigBackend::Write converts once, at the
  // edge); RigIo turns m/s into counts/s with the drive units.
  PerRigAxis<double> v_drive_mps;
};

// The ids a host must receive on bus `bus` of the layout (for SocketCAN CAN_RAW_FILTER): each drive's SDO
// reply, heartbeat, EMCY and TPDOs, each sensor's 16 opcodes, the E-stop heartbeat.
std::vector<uint32_t> RxIdsFor(const BusLayout& layout, size_t bus);

class RigIo {
 public:
  // `buses[i]` serves layout.buses[i] (not owned). Throws InputError if the layout is over its load budget
  // (with the plan's suggestions), if the buses' cycles differ, or if buses.size() does not match.
  RigIo(const BusLayout& layout, std::vector<CanBus*> buses, RigIoOptions options);
  ~RigIo();

  void BeginStartup(double now_s);
  // One cycle: ProcessRx(now_s) then ProcessTx(now_s).
  void Process(double now_s);
  // The cycle in two halves, so a controller can run between them: Rx reads every frame, runs the state
  // machines and supervision and publishes Inputs(); Tx turns the commands into this cycle's RPDOs, then
  // SYNC, ATI polls and the host heartbeat. Call both with the same now_s, Rx first.
  void ProcessRx(double now_s);
  void ProcessTx(double now_s);
  void SetCommands(const RigIoCommands& c) { commands_ = c; }
  // The shutdown sequence (after the supervisor's safe stop; or a start-up given up): running or enabling, decelerate,
  // hold, disable in order; earlier in the start-up, fail (nothing is enabled).
  void RequestShutdown(double now_s);

  RigIoPhase Phase() const { return phase_; }
  const RigIoInputs& Inputs() const { return inputs_; }
  const RigIoFaults& Faults() const { return faults_; }
  // Start-up log: one line per node (serial, name, firmware) once configured.
  std::vector<std::string> NodeReport() const;
  // The ids this host must receive on bus i (for SocketCAN CAN_RAW_FILTER).
  std::vector<uint32_t> RxIds(size_t bus) const;
  double CycleSeconds() const { return cycle_s_; }
  const BusLayout& Layout() const { return layout_; }
  // The devices (nullptr if the layout has none there): for start-up reports and the backend's unit mapping.
  const cia402::Cia402Drive* Drive(Foot f, Axis a) const;
  const ati::AtiSensor* Sensor(Foot f) const;
  // The untared mean wrench the tare removed (N, N·m, sensor axes); valid once the tare is done.
  bool TareWrench(Foot f, ati::Wrench* out) const;

 private:
  struct BusIo;
  // The shutdown sequence (decelerate the commands, hold, disable in order): on RequestShutdown, after the
  // supervisor's own safe stop has brought every axis to rest, or a stop fault while enabling.
  void BeginShutdown(double now_s);
  void Fail(double now_s);
  void EnterPhase(RigIoPhase p, double now_s);
  // ProcessRx's steps, one per phase of the start-up, and the shutdown's.
  void StepCheckingBuses(double now_s);
  void StepConfiguring(double now_s);
  void StepStarting(double now_s);
  void StepTaring(double now_s);
  void CheckTareUnloaded(double now_s);
  void StepEnabling(double now_s);
  void StepShutdown(double now_s);
  // ReadBus's steps.
  void CheckBusState(BusIo& b, double now_s);
  void OnErrorFrame(BusIo& b, const CanFrame& f, double now_s);
  void OnEstopFrame(BusIo& b, const CanFrame& f, double now_s);
  bool OnUnknownNode(BusIo& b, const CanFrame& f, double now_s);
  void ReadBus(BusIo& b, double now_s);
  void WriteBus(BusIo& b, double now_s);
  void Publish(double now_s);
  bool AllDrives(bool (*pred)(const cia402::Cia402Drive&)) const;
  void RequestAll(cia402::DriveState s, double now_s);

  BusLayout layout_;
  RigIoOptions options_;
  std::vector<std::unique_ptr<BusIo>> buses_;
  RigIoFaults faults_;
  RigIoPhase phase_ = RigIoPhase::kIdle;
  double cycle_s_ = 0.001;
  double phase_t_s_ = 0.0;
  double startup_t_s_ = 0.0;
  double last_s_ = 0.0;
  double dt_s_ = 0.0;
  bool disabling_to_sod_ = false;
  RigIoCommands commands_;
  RigIoInputs inputs_;
};

}  // namespace forcebot::can
