// The CAN backend's report, typed: what the start-up found (buses, nodes, tares), how it went (each step and its
// duration, the phase reached, the error), the faults, the force-to-command latency and the shutdown's outcome, and
// (the CAN rehearsal) the bus load measured beside the plan. Filled by CanRigBackend on the slow path (Start, Stop,
// Report); written as JSON only at the edge (can_json.hpp: can.json, can_report.json) and as text (ReportText).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "control/can/ati_netcan.hpp"
#include "control/can/bus_layout.hpp"
#include "control/can/can_bus.hpp"
#include "control/can/rig_io.hpp"

namespace forcebot::can {

// How the shutdown ended.
enum class StopOutcome : uint8_t {
  kNotRun,       // Stop() not called, or nothing was started
  kDisabled,     // decelerated, held, disabled in order (disable operation -> shutdown -> disable voltage)
  kLeftHolding,  // the platforms never unloaded (or their load was unknown): nothing was disabled; the drives
                 // quick-stop and hold on their own when the host's heartbeat ends (0x1016 + 0x6007 = 3,
                 // 0x605A = 6): the operator powers them down once the user is off
  kTimeout,      // the ordered disable did not finish in stop_timeout_s
  kFailed,       // the start-up had failed (nothing was enabled)
};
const char* StopOutcomeName(StopOutcome o);

// One step of the start-up sequence: a RigIo phase, when it began and how long it took (bus time, s).
struct StartupStep {
  RigIoPhase phase = RigIoPhase::kIdle;
  double start_s = 0.0;     // since the start of the sequence
  double duration_s = 0.0;
};

// Force-to-command latency figures (us) over the run; samples = new force readings that produced a command.
struct LatencyFigures {
  double median_us = 0, p99_us = 0, max_us = 0;
  std::uint64_t samples = 0;
};

// One bus as the start-up's interface check saw it.
struct BusCheckReport {
  std::string name, interface;
  double bitrate_bps = 0;    // the layout's
  double planned_load = 0;   // fraction of the bitrate (bus_plan.hpp)
  BusState state = BusState::kErrorActive;
  bool has_interface = false;            // an OS interface (SocketCAN; the in-memory bus has none)
  std::optional<InterfaceInfo> netlink;  // with an interface: its netlink view, if it could be read
};

// The untared mean wrench the tare removed from one sensor (N, N·m, sensor axes).
struct TareReport {
  std::string sensor;
  Foot foot = Foot::kRight;
  ati::Wrench untared;
};

// One bus's load over the loop, measured on the bus (the rehearsal's in-memory buses) beside the plan's figure.
struct BusLoadReport {
  std::string bus;
  double planned_load = 0;   // fraction of the bitrate, worst case (bus_plan.hpp)
  double measured_load = 0;  // frames on the wire x worst-case bits / (bitrate x window)
  double window_s = 0;       // bus time measured over
  std::uint64_t frames = 0;
  double DifferencePoints() const { return 100.0 * (measured_load - planned_load); }
};

struct CanReport {
  bool dry_run = false;
  bool interfaces_checked = false;       // Start ran the interface check (buses is filled)
  std::vector<BusCheckReport> buses;
  bool sequence_ran = false;             // Start got past the interfaces (startup_s, steps, nodes, tare are filled)
  double startup_s = 0.0;                // bus time of the whole start-up
  std::vector<StartupStep> startup_steps;
  std::vector<std::string> nodes;        // one line per node: serial, name, firmware
  std::vector<TareReport> tare;
  std::optional<RigIoPhase> phase;       // the phase the start-up reached
  std::optional<RigIoPhase> failed_in;   // the start-up failed in this phase
  std::string error;                     // why the start-up failed ("" if it did not)
  std::vector<std::string> faults;       // every fault recorded, warnings included (RigIoFaults::Describe)
  std::string reason;                    // the I/O fault the backend reported ("" if none)
  StopOutcome stop_outcome = StopOutcome::kNotRun;
  LatencyFigures force_to_command_latency;
  // The rehearsal (design/sim/can_rehearsal): the backend's name and the measured bus load (empty on the rig).
  std::string backend;
  std::vector<BusLoadReport> bus_load;
};

// What force_to_command_latency_us measures, in words (the JSON's "definition").
inline constexpr const char* kForceToCommandLatencyDefinition =
    "per new force reading: from the receive stamp of its last frame to the send time of the RPDOs carrying the "
    "command computed from it";
// How bus_load is measured, in words (the JSON's "bus_load_basis").
inline constexpr const char* kBusLoadBasis =
    "frames counted on each in-memory bus over the loop (both directions), each at the planner's worst-case frame "
    "length (bus_plan.hpp), over bitrate x window";

// The report for the terminal: buses, nodes, tares, start-up time, phase, stop faults, shutdown.
std::string CanReportText(const CanReport& report, const std::string& stop_faults);

}  // namespace forcebot::can
