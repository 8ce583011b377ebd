// The CAN layer's JSON views, for the edges that write files (`forcebot can plan --json`, the rig's
// can_report.json, the rehearsal's can.json): the typed results (bus_plan.hpp, can_report.hpp) in the key names the
// README documents. Its own target (forcebot_can_json), off the rig's real-time library: no real-time header
// includes this one. Offline; allocates.
#pragma once

#include <nlohmann/json.hpp>

#include "control/can/bus_plan.hpp"
#include "control/can/can_report.hpp"

namespace forcebot::can {

// {"buses": [{"name", "interface", "bitrate_bps", "cycle_s", "frames": [{"name","id","dlc","per_cycle",
//   "worst_bits"}], "worst_bits_per_cycle", "load"}], "load_limit"}
nlohmann::json PlanToJson(const BusPlan& plan);

// {dry_run, buses: [{name, interface, bitrate_bps, planned_load, state, [interface_bitrate_bps, netlink_state,
//  tx_errors, rx_errors]}], startup_s, startup_steps: [{step, start_s, duration_s}], nodes, tare: [{sensor, foot,
//  untared_force_N, untared_torque_Nm}], phase, failed_in, error, faults, reason, stop_outcome,
//  force_to_command_latency_us: {median, p99, max, samples, definition}; the rehearsal adds backend, bus_load:
//  [{bus, planned_load, measured_load, difference_points, window_s, frames}], bus_load_basis}. Keys whose step did
// not run are absent.
nlohmann::json ToJson(const CanReport& report);

}  // namespace forcebot::can
