// Protocol forcebot-vr/1: JSON text messages over WebSocket between the rig process and the VR side (Unity, or the
// browser reference client). One JSON Schema per message type in control/vr/schema/ (the tests validate every
// encoded and every accepted message against them). Encoding and decoding run on the server thread, never in the
// loop.
//   server -> client: hello (on connect), state (at rate_hz), error, pong
//   client -> server: terrain, contact, heartbeat, stop, ping
// The decoder is strict: unknown types, unknown or missing fields, wrong types, non-finite numbers and values
// outside the profile's limits are refused with a message naming the field (sent back as an `error`).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "control/profile/rig_profile.hpp"
#include "control/vr/link.hpp"

namespace forcebot::vr {

inline constexpr const char* kProtocol = "forcebot-vr/1";

// What the VR side may ask, from the profile: a landing height keeps the platform inside its soft Z travel with
// the workspace margin; a slope stays within what the workspace can hold over its length, atan(z_range / x_range).
struct VrLimits {
  double step_height_min_m = 0, step_height_max_m = 0;  // above the flat virtual ground
  double slope_max_deg = 0;                             // |slope|
};
VrLimits LimitsFromProfile(const profile::RigProfile& profile);

enum class ClientKind : std::uint8_t { kTerrainStep, kTerrainSlope, kContact, kHeartbeat, kStop, kPing };

struct ClientMessage {
  ClientKind kind = ClientKind::kHeartbeat;
  int foot = 0;               // terrain step, contact: 0 right, 1 left
  double value = 0;           // terrain step: step_height_m; terrain slope: slope_deg
  bool contact = false;       // contact
  double t_s = 0;             // contact: the VR side's time
  double client_t_ms = 0;     // ping: the client's clock, echoed in the pong
  double id = 0;              // ping: echoed
};

// Decodes one client text. Returns "" and fills `msg`, or the reason it is refused.
std::string DecodeClientMessage(std::string_view text, const VrLimits& limits, ClientMessage& msg);

// The VrInput a terrain / contact message becomes in the loop.
VrInput ToInput(const ClientMessage& msg) noexcept;

struct HelloInfo {
  double rate_hz = 90;
  bool controller = false;    // this client's role
  std::string rig_json;       // the "rig" object (RigDescriptionJson)
  std::string urdf;
};
// The rig object of hello: workspace, travel, ground and plate sizes (m).
std::string RigDescriptionJson(const profile::RigProfile& profile);

std::string EncodeHello(const HelloInfo& info);
// A state message; events are those numbered from *next_event (updated) up to the snapshot's count (the ring's
// last kEventRing at most).
std::string EncodeState(const VrSnapshot& s, std::uint64_t* next_event);
std::string EncodeError(std::string_view message);
std::string EncodePong(double id, double client_t_ms, double server_mono_s);

}  // namespace forcebot::vr
