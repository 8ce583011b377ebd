// forcebot-vr/1 encode / decode. See protocol.hpp.
#include "control/vr/protocol.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <initializer_list>

#include <nlohmann/json.hpp>

#include "control/core/supervisor.hpp"
#include "control/vr/urdf.hpp"

namespace forcebot::vr {

using nlohmann::json;

VrLimits LimitsFromProfile(const profile::RigProfile& p) {
  VrLimits l;
  const double z_lo = p.z.limits.min_m + p.z.limits.soft_margin_m + p.workspace.margin_m;
  const double z_hi = p.z.limits.max_m - p.z.limits.soft_margin_m - p.workspace.margin_m;
  l.step_height_min_m = std::min(0.0, z_lo - p.workspace.ground_z_m);
  l.step_height_max_m = std::max(0.0, z_hi - p.workspace.ground_z_m);
  constexpr double kPi = 3.14159265358979323846;
  l.slope_max_deg = std::atan2(p.workspace.z_range_m, p.workspace.x_range_m) * 180.0 / kPi;
  return l;
}

namespace {

// Only these keys (besides "type") may appear; a missing required one is named.
std::string CheckKeys(const json& j, std::initializer_list<const char*> required,
                      std::initializer_list<const char*> optional) {
  for (const char* k : required)
    if (!j.contains(k)) return std::string("missing field '") + k + "'";
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "type") continue;
    bool known = false;
    for (const char* r : required) known = known || k == r;
    for (const char* o : optional) known = known || k == o;
    if (!known) return "unknown field '" + k + "'";
  }
  return "";
}

std::string Number(const json& j, const char* key, double& out) {
  const json& v = j.at(key);
  if (!v.is_number()) return std::string("'") + key + "' must be a number";
  out = v.get<double>();
  if (!std::isfinite(out)) return std::string("'") + key + "' must be finite";
  return "";
}

std::string FootOf(const json& j, int& foot) {
  const json& v = j.at("foot");
  if (!v.is_string()) return "'foot' must be \"right\" or \"left\"";
  const auto& s = v.get_ref<const std::string&>();
  if (s == "right") foot = 0;
  else if (s == "left") foot = 1;
  else return "'foot' must be \"right\" or \"left\", not \"" + s.substr(0, 32) + "\"";
  return "";
}


std::string Terrain(const json& j, const VrLimits& lim, ClientMessage& m) {
  char b[160];
  if (j.contains("slope_deg")) {
    if (auto e = CheckKeys(j, {"slope_deg"}, {}); !e.empty()) return "terrain: " + e;
    if (auto e = Number(j, "slope_deg", m.value); !e.empty()) return "terrain: " + e;
    if (std::fabs(m.value) > lim.slope_max_deg) {
      std::snprintf(b, sizeof b, "terrain: slope_deg %.2f is outside +-%.2f deg (the workspace's Z range over its X range)",
                    m.value, lim.slope_max_deg);
      return b;
    }
    m.kind = ClientKind::kTerrainSlope;
    return "";
  }
  if (auto e = CheckKeys(j, {"foot", "step_height_m"}, {}); !e.empty()) return "terrain: " + e;
  if (auto e = FootOf(j, m.foot); !e.empty()) return "terrain: " + e;
  if (auto e = Number(j, "step_height_m", m.value); !e.empty()) return "terrain: " + e;
  if (m.value < lim.step_height_min_m || m.value > lim.step_height_max_m) {
    std::snprintf(b, sizeof b, "terrain: step_height_m %.3f is outside [%.3f, %.3f] m (the profile's Z travel)", m.value,
                  lim.step_height_min_m, lim.step_height_max_m);
    return b;
  }
  m.kind = ClientKind::kTerrainStep;
  return "";
}

}  // namespace

std::string DecodeClientMessage(std::string_view text, const VrLimits& lim, ClientMessage& m) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return "malformed JSON";
  if (!j.is_object()) return "a message must be a JSON object";
  if (!j.contains("type") || !j["type"].is_string()) return "missing string field 'type'";
  const auto& type = j["type"].get_ref<const std::string&>();
  m = ClientMessage{};
  if (type == "terrain") return Terrain(j, lim, m);
  if (type == "contact") {
    if (auto e = CheckKeys(j, {"foot", "contact", "t_s"}, {}); !e.empty()) return "contact: " + e;
    if (auto e = FootOf(j, m.foot); !e.empty()) return "contact: " + e;
    if (!j["contact"].is_boolean()) return "contact: 'contact' must be true or false";
    m.contact = j["contact"].get<bool>();
    if (auto e = Number(j, "t_s", m.t_s); !e.empty()) return "contact: " + e;
    m.kind = ClientKind::kContact;
    return "";
  }
  if (type == "heartbeat") {
    if (auto e = CheckKeys(j, {}, {"t_s"}); !e.empty()) return "heartbeat: " + e;
    if (j.contains("t_s"))
      if (auto e = Number(j, "t_s", m.t_s); !e.empty()) return "heartbeat: " + e;
    m.kind = ClientKind::kHeartbeat;
    return "";
  }
  if (type == "stop") {
    if (auto e = CheckKeys(j, {}, {"reason"}); !e.empty()) return "stop: " + e;
    if (j.contains("reason") && !j["reason"].is_string()) return "stop: 'reason' must be a string";
    m.kind = ClientKind::kStop;
    return "";
  }
  if (type == "ping") {
    if (auto e = CheckKeys(j, {"id", "client_t_ms"}, {}); !e.empty()) return "ping: " + e;
    if (auto e = Number(j, "id", m.id); !e.empty()) return "ping: " + e;
    if (auto e = Number(j, "client_t_ms", m.client_t_ms); !e.empty()) return "ping: " + e;
    m.kind = ClientKind::kPing;
    return "";
  }
  return "unknown message type '" + type.substr(0, 32) + "'";
}

VrInput ToInput(const ClientMessage& m) noexcept {
  VrInput v;
  v.foot = static_cast<std::uint8_t>(m.foot);
  v.value = m.value;
  v.contact = m.contact;
  v.vr_t_s = m.t_s;
  v.kind = m.kind == ClientKind::kTerrainSlope ? InputKind::kSlope
           : m.kind == ClientKind::kContact    ? InputKind::kContact
                                               : InputKind::kStepHeight;
  return v;
}

std::string RigDescriptionJson(const profile::RigProfile& p) {
  const UrdfGeometry g;
  json rig = {{"name", p.name},
              {"workspace", {{"x_range_m", p.workspace.x_range_m}, {"z_range_m", p.workspace.z_range_m},
                             {"x_center_m", p.workspace.x_center_m}, {"ground_z_m", p.workspace.ground_z_m}}},
              {"travel", {{"x_min_m", p.x.limits.min_m}, {"x_max_m", p.x.limits.max_m},
                          {"z_min_m", p.z.limits.min_m}, {"z_max_m", p.z.limits.max_m}}},
              {"plate", {{"length_m", g.plate_length_m}, {"width_m", g.plate_width_m},
                         {"thickness_m", g.plate_thickness_m}}},
              {"foot_spacing_m", g.foot_spacing_m}};
  return rig.dump();
}

std::string EncodeHello(const HelloInfo& h) {
  json j = {{"type", "hello"},
            {"protocol", kProtocol},
            {"rate_hz", h.rate_hz},
            {"role", h.controller ? "controller" : "viewer"},
            {"rig", json::parse(h.rig_json)},
            {"urdf", h.urdf}};
  return j.dump();
}

namespace {
json Foot(const FootSnapshot& f) {
  json j = {{"x_m", f.x_m}, {"z_m", f.z_m}, {"vx_mps", f.vx_mps}, {"vz_mps", f.vz_mps},
            {"fx_N", f.fx_N}, {"fz_N", f.fz_N}, {"phase", f.stance ? "stance" : "swing"}};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it->is_number() && !std::isfinite(it->get<double>())) *it = nullptr;  // JSON has no NaN
  return j;
}
}  // namespace

std::string EncodeState(const VrSnapshot& s, std::uint64_t* next_event) {
  json events = json::array();
  std::uint64_t first = *next_event;
  if (s.event_count > VrSnapshot::kEventRing) first = std::max(first, s.event_count - VrSnapshot::kEventRing);
  for (std::uint64_t i = first; i < s.event_count; ++i) {
    const GaitEvent& e = s.events[i % VrSnapshot::kEventRing];
    events.push_back({{"foot", e.foot == 0 ? "right" : "left"},
                      {"kind", e.kind == EventKind::kHeelStrike ? "heel_strike" : "toe_off"},
                      {"t_s", e.t_s}});
  }
  *next_event = s.event_count;
  // The stop's cause: the first latched fault by its name, else a stop request as "<who>_stop" (vr_stop, ...).
  const auto fault = static_cast<control::FaultCode>(s.fault);
  const auto stop = static_cast<control::StopCause>(s.stop_cause);
  json cause = nullptr;
  if (fault != control::FaultCode::kNone) {
    cause = control::FaultName(fault);
  } else if (control::IsStopRequest(stop)) {
    cause = std::string(control::StopCauseName(stop)) + "_stop";
  }
  json j = {{"type", "state"},
            {"seq", s.seq},
            {"t_s", s.t_s},
            {"mono_s", s.mono_s},
            {"feet", {{"right", Foot(s.feet[0])}, {"left", Foot(s.feet[1])}}},
            {"walk_speed_mps", s.walk_speed_mps},
            {"travel_x_m", s.travel_x_m},
            {"travel_z_m", s.travel_z_m},
            {"mode", control::ModeName(static_cast<control::SupervisorMode>(s.mode))},
            {"fault", cause},
            {"events", events}};
  return j.dump();
}

std::string EncodeError(std::string_view message) {
  return json{{"type", "error"}, {"message", std::string(message)}}.dump();
}

std::string EncodePong(double id, double client_t_ms, double server_mono_s) {
  return json{{"type", "pong"}, {"id", id}, {"client_t_ms", client_t_ms}, {"server_mono_s", server_mono_s}}.dump();
}

}  // namespace forcebot::vr
