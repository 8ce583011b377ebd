// The real rig's hardware backend: runtime::RigBackend (control/runtime/rig_io.hpp) over RigIo, the CAN
// start-up sequencer and cyclic exchange, and a set of CanBus (SocketCAN on the rig, MemoryBus with simulated
// devices in tests). The controller above it is the same one the simulated rig runs.
// Rate: Read/Write once per control cycle (1 kHz): never block, allocate or throw. Start/Stop: slow path.
//
// Cycle: Read(t) takes the bus time of the cycle from the BusClock, runs RigIo::ProcessRx (every frame of every
// bus, state machines, supervision) and fills RigReadings; the controller steps; Write(t) hands the set-points to
// RigIo::ProcessTx (RPDOs, then SYNC, ATI polls, host heartbeat). Readings and commands go out in the cycle they
// were computed in.
//
// Units and frames (every mapping from the bus layout, bus_layout.hpp, and the profile's drivetrain):
//   position  x_rig_m = direction * counts * travel_per_rev_m / (gear_ratio * encoder_counts_per_rev) + position_offset_m
//   velocity  v_rig   = direction * v_drive: 0x606C when a TPDO carries it every cycle, else the 1 kHz difference
//             of the position TPDO (the default layout sends velocity every 10th SYNC only)
//   force     F_rig[i] = rig_sign[i] F_sensor[rig_from[i]] (the ATI's `rig_axes`), N and N·m, tared at start-up
//   limits    0x60FD bit 0 (negative) / bit 1 (positive), swapped when direction = -1
//   time      every stamp in loop time: t_loop = t_bus - (bus time of this cycle - loop time of this cycle), so
//             ages are the bus clock's (SocketCAN: kernel receive stamps on CLOCK_MONOTONIC)
//   io        the I/O's health (control/common/health.hpp): a fault with cause = the can::FaultCode of the first
//             stop fault the I/O recorded (bus off, node lost, SDO failure, PDO timeout, EMCY, ...; sensor status
//             bits come as the sensor's health instead), cause_name = its description
//             ("right_x: emcy 0x8611 following_error, ..."), in the backend's own buffer, which lives as long as
//             the backend (a drive's Fault statusword is named by its EMCY once that arrives).
//   sensor    each reading's health from its status bits (ati::StatusHealth): warning bits are warnings, fault
//             bits faults named by the bit; the supervisor judges them.
// A stop request is the controller's input (RigController::RequestStop), not the backend's.
// Start-up steps: every RigIo phase the start-up went through, with its bus time (StartupSteps, Report).
// Force-to-command latency: for each new force reading (per foot), from the receive stamp of its last frame to the
// send time (BusClock::Now) of the RPDOs that carry the command computed from it, in a preallocated histogram
// (ForceToCommandLatency).
// A run-time fault does not disable anything: RigIo only reports it, the supervisor ramps every axis to 0 and
// holds with the drives enabled (Z never drops). Disabling is Stop()'s job: the shutdown sequence, after the
// supervisor's safe stop (RigIo::RequestShutdown).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/can/bus_clock.hpp"
#include "control/can/bus_layout.hpp"
#include "control/can/can_bus.hpp"
#include "control/can/can_report.hpp"
#include "control/can/rig_io.hpp"
#include "control/profile/rig_profile.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_io.hpp"

namespace forcebot::can {

struct CanBackendOptions {
  RigIoOptions io;                     // units, timeouts, dry run (BackendOptionsFromProfile fills it)
  double estop_period_s = 0.0;         // > 0: the layout's E-stop period must equal it (profile safety section)
  int estop_missed_periods = 0;        // > 0: likewise
  double start_timeout_s = 10.0;       // bus time for the whole Start
  bool require_bitrate = true;         // SocketCAN: the interface's bitrate must be readable (not vcan) and match
  double unload_force_N = 100.0;       // Stop(): every platform's |F| below this ...
  double unload_settle_s = 0.5;        // ... for this long before the drives are disabled
  double unload_timeout_s = 30.0;      // still loaded after this: the drives are left holding (see Stop)
  double stop_timeout_s = 5.0;         // the ordered disable must be done within this
  std::function<void(const std::string&)> log;  // slow-path progress messages (may be empty)
  const std::atomic<bool>* abort = nullptr;     // turns true (a signal): Start gives up, nothing is enabled
};

// From the profile: the drivetrain units of axes.x / axes.z (encoder_counts_per_rev, gear_ratio,
// travel_per_rev_m), safety.{sensor_timeout_s, stop_decel_mps2, estop_heartbeat_period_s,
// estop_missed_periods}; the tare refuses > 250 N per sensor
// (a setting: below a standing adult's share per foot, above a platform's own weight and a sensor's zero offset).
CanBackendOptions BackendOptionsFromProfile(const profile::RigProfile& profile, bool dry_run);

class CanRigBackend : public runtime::RigBackend {
 public:
  // `buses[i]` serves layout.buses[i]; buses and clock are not owned. Throws InputError if the layout is over its
  // load budget (with the plan's suggestions), has no E-stop receiver (the supervisor needs its heartbeat), leaves
  // a (foot, axis) without a drive or a foot without a sensor, or disagrees with the profile on the E-stop period.
  CanRigBackend(const BusLayout& layout, std::vector<CanBus*> buses, BusClock* clock, CanBackendOptions options);
  ~CanRigBackend() override;

  // Interfaces up (SocketCAN: netlink state, bitrate equal to the layout's), every node answers (serials in the
  // report), configuration, tare (user off the platforms), enable (dry run: stops at Ready to switch on).
  // false with the reason (every stop fault, one per line) on any failure; nothing was enabled then.
  bool Start(std::string& error) override;
  void Read(double t_s, runtime::RigReadings& out) noexcept override;
  void Write(double t_s, const runtime::RigCommands& commands) noexcept override;
  // Holds at zero until every platform has unloaded (|F| < unload_force_N for unload_settle_s; a sensor without
  // a fresh healthy reading counts as loaded), then decelerates, holds and disables in order. See StopOutcome.
  void Stop() override;

  const RigIo& Io() const { return *io_; }
  // The start-up report (can_report.hpp): buses (interface, state, bitrate, planned load), nodes (serials, names,
  // firmware), tares, each step, the phase reached, the start-up time (bus time), the dry-run flag, the faults, the
  // force-to-command latency; after Stop the outcome. JSON at the edge: can_json.hpp.
  CanReport Report() const;
  std::string ReportText() const;
  // Every stop fault so far, one per line ("right_x: emcy 0x8611 following_error, ... [stop]").
  std::string FaultReport() const;
  // The description of the I/O fault Read reports ("" while there is none).
  const char* Reason() const { return reason_; }
  double StartupSeconds() const { return startup_s_; }
  const std::vector<StartupStep>& StartupSteps() const { return report_.startup_steps; }
  LatencyFigures ForceToCommandLatency() const;
  double CycleSeconds() const { return cycle_s_; }
  StopOutcome Outcome() const { return outcome_; }

 private:
  struct AxisMap {
    double direction = 1.0, offset_m = 0.0;
    bool velocity_every_cycle = false;  // 0x606C arrives every cycle
  };
  void Log(const std::string& m) const;
  bool CheckInterfaces(std::string& error);
  void ReportNodesAndTares();
  void RunStartupSequence(double t0);  // configure, start, tare, enable: until a run phase, a failure or the timeout
  void EndFailedStartup(double t0, std::string& error);
  void UpdateIoHealth() noexcept;
  bool PlatformsUnloaded(double now_s) const;
  void Settle(double seconds);
  double TickAndProcess();       // slow path: one cycle of RigIo on the clock's next tick

  BusLayout layout_;
  std::vector<CanBus*> buses_;
  BusClock* clock_;
  CanBackendOptions options_;
  std::unique_ptr<RigIo> io_;
  PerRigAxis<AxisMap> axis_;
  PerFoot<const AtiLayout*> ati_{{nullptr, nullptr}};
  double now_s_ = 0.0;
  double cycle_s_ = 0.001;
  Health io_health_;
  int first_fault_ = -1;          // its entry in the fault record
  bool reason_upgraded_ = false;  // drive_fault -> the same drive's EMCY
  char reason_[256] = {};
  bool started_ = false;
  double startup_s_ = 0.0;
  RigIoPhase failed_in_ = RigIoPhase::kIdle;
  bool aborted_ = false;
  StopOutcome outcome_ = StopOutcome::kNotRun;
  // Force-to-command latency: the receive stamp (bus clock) of each foot's reading used this cycle, its seq, and
  // the seq whose latency was last counted.
  std::unique_ptr<runtime::StepTimer> latency_;
  PerFoot<double> force_rx_s_;
  PerFoot<std::uint64_t> force_seq_, counted_seq_;
  CanReport report_;  // what Start and Stop found; Report() adds the faults, reason and latency
};

}  // namespace forcebot::can
