// The VR link's WebSocket server (forcebot-vr/1, Boost.Beast), on its own non-real-time thread. It serves, on one
// port: the WebSocket at /ws, the browser reference client (a static folder) under /, and the rig's URDF at
// /rig.urdf. It talks to the loop only through a VrLink (snapshots in, inputs out): nothing a client does can block
// or slow the loop.
// Security:
//   - listens on 127.0.0.1 by default; any other address needs a token (Start refuses to run without one), checked
//     at the HTTP request / WebSocket handshake: `?token=T` or `Authorization: Bearer T`, else 401;
//   - an Origin header, when present, must be this server's own page (http://<Host>) or one of allowed_origins,
//     else 403;
//   - at most max_clients connections (503 past that), a handshake timeout (slow handshakes are cut), an HTTP
//     header limit, a WebSocket message limit (max_message_bytes: a bigger frame closes the connection with 1009);
//   - a per-client rate limit (token bucket: rate_msgs_per_s, burst); over it a message is refused with an error;
//   - the first client is the `controller` (terrain, contact, heartbeat, stop); the others are `viewer`s whose
//     inputs are refused with an error (they may ping). read_only (vr-play): everyone is a viewer.
//   - a client that does not read its messages loses states (a bounded queue per client), never the server.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "control/vr/link.hpp"
#include "control/vr/protocol.hpp"

namespace forcebot::vr {

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 0;            // 0: any free port (see VrServer::port())
  double rate_hz = 90;                // state messages per second (1..1000)
  std::size_t max_message_bytes = 4096;
  int max_clients = 8;
  double rate_msgs_per_s = 200;       // per client
  double burst_msgs = 400;
  double handshake_timeout_s = 2.0;
  std::size_t max_queued_messages = 64;  // per client, outgoing
  std::string token;                  // required when host is not 127.0.0.1
  std::vector<std::string> allowed_origins;
  std::string static_root;            // folder served under / ("": none)
  bool read_only = false;             // every client a viewer (vr-play)
  std::string rig_json;               // hello's rig object
  std::string urdf;                   // hello's urdf, and /rig.urdf
};

struct ServerStats {
  std::uint64_t connections = 0;      // WebSocket sessions opened
  std::uint64_t http_requests = 0;
  std::uint64_t refused_401 = 0, refused_403 = 0, refused_503 = 0;
  std::uint64_t messages_in = 0, inputs_to_loop = 0, errors_sent = 0, states_sent = 0;
  std::uint64_t rate_limited = 0, queue_full = 0, too_big = 0;
};

class VrServer {
 public:
  VrServer(VrLink& link, ServerOptions options, VrLimits limits);
  ~VrServer();
  VrServer(const VrServer&) = delete;
  VrServer& operator=(const VrServer&) = delete;

  // Binds and starts the server thread. Throws forcebot::InputError naming the address for a bad host, a host
  // other than 127.0.0.1 without a token, or a port it cannot bind.
  void Start();
  unsigned short port() const noexcept { return port_; }
  void Stop();
  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  unsigned short port_ = 0;
};

// The state schedule: the tick after `previous` is one period later. A late tick fires at once (next <= now), so the
// rate holds on a busy machine; more than ten periods late, the schedule restarts from now instead of bursting.
inline std::chrono::steady_clock::time_point NextStateTick(std::chrono::steady_clock::time_point previous,
                                                           std::chrono::steady_clock::time_point now,
                                                           std::chrono::steady_clock::duration period) noexcept {
  const auto next = previous + period;
  return next + 10 * period < now ? now : next;
}

// "HOST:PORT" -> host, port. Throws forcebot::InputError naming the flag.
void ParseListen(const std::string& spec, std::string& host, unsigned short& port);

}  // namespace forcebot::vr
