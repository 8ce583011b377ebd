// The CAN layer's JSON views (see can_json.hpp).
#include "control/can/can_json.hpp"

namespace forcebot::can {

nlohmann::json PlanToJson(const BusPlan& plan) {
  nlohmann::json j;
  j["load_limit"] = plan.load_limit;
  j["buses"] = nlohmann::json::array();
  for (const auto& b : plan.buses) {
    nlohmann::json jb;
    jb["name"] = b.name;
    jb["interface"] = b.interface;
    jb["bitrate_bps"] = b.bitrate_bps;
    jb["cycle_s"] = b.cycle_s;
    jb["frames"] = nlohmann::json::array();
    for (const auto& f : b.frames) {
      jb["frames"].push_back({{"name", f.name},
                              {"id", f.id},
                              {"dlc", f.dlc},
                              {"per_cycle", f.per_cycle},
                              {"worst_bits", f.worst_bits}});
    }
    jb["worst_bits_per_cycle"] = b.worst_bits_per_cycle;
    jb["load"] = b.load;
    j["buses"].push_back(jb);
  }
  return j;
}

namespace {

nlohmann::json ToJson(const BusCheckReport& b) {
  nlohmann::json j = {{"name", b.name},
                      {"interface", b.interface},
                      {"bitrate_bps", b.bitrate_bps},
                      {"planned_load", b.planned_load},
                      {"state", BusStateName(b.state)}};
  if (b.has_interface && b.netlink) {
    j["interface_bitrate_bps"] = b.netlink->bitrate_bps;
    j["netlink_state"] = b.netlink->state_name;
    j["tx_errors"] = b.netlink->tx_errors;
    j["rx_errors"] = b.netlink->rx_errors;
  } else if (b.has_interface) {
    j["interface_bitrate_bps"] = nullptr;  // the interface could not be queried (allowed without require_bitrate)
  }
  return j;
}

nlohmann::json ToJson(const TareReport& t) {
  const ati::Wrench& w = t.untared;
  return {{"sensor", t.sensor},
          {"foot", FootName(t.foot)},
          {"untared_force_N", {w.fx_N, w.fy_N, w.fz_N}},
          {"untared_torque_Nm", {w.tx_Nm, w.ty_Nm, w.tz_Nm}}};
}

nlohmann::json ToJson(const BusLoadReport& l) {
  return {{"bus", l.bus},
          {"planned_load", l.planned_load},
          {"measured_load", l.measured_load},
          {"difference_points", l.DifferencePoints()},
          {"window_s", l.window_s},
          {"frames", l.frames}};
}

// The start-up's own part: steps, nodes, tares, the phase reached and why it failed.
void AddStartup(const CanReport& r, nlohmann::json& j) {
  if (r.sequence_ran) {
    j["startup_s"] = r.startup_s;
    nlohmann::json steps = nlohmann::json::array();
    for (const StartupStep& st : r.startup_steps) {
      steps.push_back({{"step", RigIoPhaseName(st.phase)}, {"start_s", st.start_s}, {"duration_s", st.duration_s}});
    }
    j["startup_steps"] = steps;
    j["nodes"] = r.nodes;
    nlohmann::json tares = nlohmann::json::array();
    for (const TareReport& t : r.tare) tares.push_back(ToJson(t));
    j["tare"] = tares;
  }
  if (r.phase) j["phase"] = RigIoPhaseName(*r.phase);
  if (r.failed_in) j["failed_in"] = RigIoPhaseName(*r.failed_in);
  if (!r.error.empty()) j["error"] = r.error;
}

}  // namespace

nlohmann::json ToJson(const CanReport& r) {
  nlohmann::json j = nlohmann::json::object();
  j["dry_run"] = r.dry_run;
  if (r.interfaces_checked) {
    nlohmann::json buses = nlohmann::json::array();
    for (const BusCheckReport& b : r.buses) buses.push_back(ToJson(b));
    j["buses"] = buses;
  }
  AddStartup(r, j);
  j["faults"] = r.faults;
  j["reason"] = r.reason;
  j["stop_outcome"] = StopOutcomeName(r.stop_outcome);
  const LatencyFigures& l = r.force_to_command_latency;
  j["force_to_command_latency_us"] = {{"median", l.median_us}, {"p99", l.p99_us}, {"max", l.max_us},
                                      {"samples", l.samples}, {"definition", kForceToCommandLatencyDefinition}};
  if (!r.backend.empty()) {
    j["backend"] = r.backend;
    nlohmann::json loads = nlohmann::json::array();
    for (const BusLoadReport& b : r.bus_load) loads.push_back(ToJson(b));
    j["bus_load"] = loads;
    j["bus_load_basis"] = kBusLoadBasis;
  }
  return j;
}

}  // namespace forcebot::can
