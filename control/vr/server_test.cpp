// The VR link's server against real sockets (Beast clients on this machine): hello and roles, a viewer's stop and
// terrain refused, errors for malformed / unknown / out-of-limit messages, the message size limit, the token
// rule for any address other than 127.0.0.1 (tested on 127.0.0.2, which is still this machine: 401 without the
// token), the Origin check, the client count limit, and states at the set rate.
#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "control/vr/server.hpp"

namespace forcebot::vr {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;

profile::RigProfile Profile() {
  return profile::LoadProfileOrThrow(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
}

struct Client {
  net::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  // Connects to host:port/ws (target may carry a query); throws on a refused handshake.
  void Connect(const std::string& host, unsigned short port, const std::string& target = "/ws",
               const std::string& origin = "") {
    tcp::resolver resolver(ioc);
    net::connect(ws.next_layer(), resolver.resolve(host, std::to_string(port)));
    if (!origin.empty())
      ws.set_option(websocket::stream_base::decorator(
          [origin](websocket::request_type& req) { req.set(http::field::origin, origin); }));
    ws.handshake(host + ":" + std::to_string(port), target);
  }
  json Read() {
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  }
  // The next message of the given type (states interleave).
  json ReadType(const std::string& type) {
    for (int i = 0; i < 1000; ++i) {
      json j = Read();
      if (j["type"] == type) return j;
    }
    return {};
  }
  void Send(const std::string& text) { ws.write(net::buffer(text)); }
};

// An HTTP GET; returns the status code.
int HttpGet(const std::string& host, unsigned short port, const std::string& target) {
  net::io_context ioc;
  tcp::resolver resolver(ioc);
  beast::tcp_stream stream(ioc);
  stream.connect(resolver.resolve(host, std::to_string(port)));
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, host);
  http::write(stream, req);
  beast::flat_buffer b;
  http::response<http::string_body> res;
  http::read(stream, b, res);
  return static_cast<int>(res.result_int());
}

struct Server {
  explicit Server(ServerOptions o = {}) : server(link, Opts(std::move(o)), LimitsFromProfile(Profile())) {
    server.Start();
    // A loop stand-in that publishes snapshots at 1 kHz.
    pub = std::thread([this] {
      runtime::RigReadings r;
      control::ControllerOutput out;
      for (int k = 0; !quit; ++k) {
        r.foot[0].x.position_m = 0.0001 * (k % 1000);
        link.AfterStep(0.001 * k, r, out);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  }
  ~Server() {
    quit = true;
    pub.join();
    server.Stop();
  }
  static ServerOptions Opts(ServerOptions o) {
    o.rig_json = RigDescriptionJson(Profile());
    o.urdf = "<robot name=\"t\"/>";
    return o;
  }
  VrLink link;
  VrServer server;
  std::atomic<bool> quit{false};
  std::thread pub;
};

// What the loop would take from the link this cycle.
// The stop request the controller takes at its next cycle (kNone: none).
control::StopCause StopTaken(runtime::RigController& rc) {
  runtime::RigCommands c;
  rc.Cycle(1.0, runtime::RigReadings{}, c);
  return rc.last_input().stop_request;
}

TEST(VrServer, HelloThenTheFirstClientControlsAndTheOthersView) {
  runtime::RigController rc(control::ParamsFromProfile(Profile()), 0.0);  // outlives the server
  Server s;
  s.link.Attach(&rc);  // as RigController::SetHook does (without its cycle hook: the stand-in publishes)
  Client a, b;
  a.Connect("127.0.0.1", s.server.port());
  const json ha = a.Read();
  EXPECT_EQ(ha["type"], "hello");
  EXPECT_EQ(ha["protocol"], "forcebot-vr/1");
  EXPECT_EQ(ha["role"], "controller");
  EXPECT_EQ(ha["rate_hz"], 90.0);
  b.Connect("127.0.0.1", s.server.port());
  EXPECT_EQ(b.Read()["role"], "viewer");
  // A viewer's stop and terrain are refused, and nothing reaches the loop.
  b.Send(R"({"type":"stop"})");
  EXPECT_NE(b.ReadType("error")["message"].get<std::string>().find("viewer"), std::string::npos);
  b.Send(R"({"type":"terrain","foot":"right","step_height_m":0.05})");
  EXPECT_NE(b.ReadType("error")["message"].get<std::string>().find("viewer"), std::string::npos);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(StopTaken(rc), control::StopCause::kNone);
  // The controller's stop does reach it: the controller's own stop request, cause kVr.
  a.Send(R"({"type":"stop","reason":"test"})");
  a.Send(R"({"type":"ping","id":1,"client_t_ms":5})");
  a.ReadType("pong");  // the stop was handled before the ping
  EXPECT_EQ(StopTaken(rc), control::StopCause::kVr);
  s.link.Attach(nullptr);
}

TEST(VrServer, BadMessagesGetErrorsAndTheServerStaysUp) {
  Server s;
  Client a;
  a.Connect("127.0.0.1", s.server.port());
  a.Read();
  const std::pair<const char*, const char*> cases[] = {
      {"{not json", "malformed JSON"},
      {"[1,2]", "JSON object"},
      {R"({"type":"teleport"})", "unknown message type"},
      {R"({"type":"terrain","foot":"middle","step_height_m":0.1})", "foot"},
      {R"({"type":"terrain","foot":"right","step_height_m":"high"})", "must be a number"},
      {R"({"type":"terrain","foot":"right","step_height_m":2.0})", "outside"},
      {R"({"type":"terrain","slope_deg":45})", "outside"},
      {R"({"type":"terrain","foot":"right","step_height_m":0.1,"extra":1})", "unknown field"},
      {R"({"type":"contact","foot":"left","contact":"yes","t_s":1})", "true or false"},
      {R"({"type":"contact","foot":"left","contact":true})", "missing field 't_s'"},
  };
  for (const auto& [text, expect] : cases) {
    a.Send(text);
    const json e = a.ReadType("error");
    EXPECT_NE(e["message"].get<std::string>().find(expect), std::string::npos) << text << " -> " << e.dump();
  }
  // Nothing refused reached the loop: the first valid terrain is what the loop sees.
  a.Send(R"({"type":"terrain","foot":"left","step_height_m":0.07})");
  a.Send(R"({"type":"ping","id":2,"client_t_ms":0})");
  a.ReadType("pong");
  EXPECT_EQ(s.server.stats().inputs_to_loop, 1u);
  // A frame over the 4 KiB limit closes that connection; the server keeps serving others.
  a.Send(R"({"type":"stop","reason":")" + std::string(5000, 'x') + "\"}");
  beast::flat_buffer b;
  beast::error_code ec;
  for (int i = 0; i < 1000 && !ec; ++i) a.ws.read(b, ec);
  EXPECT_TRUE(ec == websocket::error::closed || ec) << ec.message();
  EXPECT_EQ(a.ws.reason().code, websocket::close_code::too_big);
  Client c;
  c.Connect("127.0.0.1", s.server.port());
  EXPECT_EQ(c.Read()["type"], "hello");
}

TEST(VrServer, AnyAddressOtherThanTheDefaultLoopbackNeedsAToken) {
  VrLink link;
  ServerOptions o;
  o.host = "127.0.0.2";
  VrServer bare(link, o, LimitsFromProfile(Profile()));
  EXPECT_THROW(bare.Start(), InputError);  // refuses to listen there without a token

  ServerOptions t;
  t.host = "127.0.0.2";
  t.token = "s3cret-token";
  Server s(t);
  EXPECT_EQ(HttpGet("127.0.0.2", s.server.port(), "/rig.urdf"), 401);
  EXPECT_EQ(HttpGet("127.0.0.2", s.server.port(), "/rig.urdf?token=wrong-token!"), 401);
  EXPECT_EQ(HttpGet("127.0.0.2", s.server.port(), "/rig.urdf?token=s3cret-token"), 200);
  Client no;
  try {
    no.Connect("127.0.0.2", s.server.port(), "/ws");
    ADD_FAILURE() << "the handshake without a token was accepted";
  } catch (const boost::system::system_error& e) {
    EXPECT_EQ(e.code(), websocket::error::upgrade_declined);
  }
  Client yes;
  yes.Connect("127.0.0.2", s.server.port(), "/ws?token=s3cret-token");
  EXPECT_EQ(yes.Read()["type"], "hello");
  EXPECT_GE(s.server.stats().refused_401, 3u);
}

TEST(VrServer, AForeignOriginIsRefused) {
  Server s;
  Client evil;
  EXPECT_THROW(evil.Connect("127.0.0.1", s.server.port(), "/ws", "http://evil.example"), boost::system::system_error);
  Client same;
  same.Connect("127.0.0.1", s.server.port(), "/ws", "http://127.0.0.1:" + std::to_string(s.server.port()));
  EXPECT_EQ(same.Read()["type"], "hello");
  EXPECT_EQ(s.server.stats().refused_403, 1u);
}

TEST(VrServer, ClientCountIsLimited) {
  ServerOptions o;
  o.max_clients = 2;
  Server s(o);
  Client a, b, c;
  a.Connect("127.0.0.1", s.server.port());
  a.Read();
  b.Connect("127.0.0.1", s.server.port());
  b.Read();
  EXPECT_THROW(c.Connect("127.0.0.1", s.server.port()), boost::system::system_error);
  EXPECT_EQ(s.server.stats().refused_503, 1u);
}

TEST(VrServer, StatesArriveAtTheSetRateWithEvents) {
  ServerOptions o;
  o.rate_hz = 200;
  Server s(o);
  Client a;
  a.Connect("127.0.0.1", s.server.port());
  a.Read();
  json first = a.ReadType("state");
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  for (; n < 100; ++n) a.ReadType("state");
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The schedule itself is checked exactly below (NextStateTick); here only that the server paces at all: never
  // faster than the set rate (+15 %), and not several times slower (a machine loaded enough to slow it 4x is noted).
  EXPECT_LE(n / dt, 230.0);
  EXPECT_GE(n / dt, 50.0);
  EXPECT_TRUE(first["feet"]["right"].contains("x_m"));
  EXPECT_EQ(first["fault"], nullptr);
  EXPECT_EQ(HttpGet("127.0.0.1", s.server.port(), "/rig.urdf"), 200);
  EXPECT_EQ(HttpGet("127.0.0.1", s.server.port(), "/../etc/passwd"), 404);
}

// The state schedule, without a clock: on time, one period after the last tick; late, at once (catch-up, so the
// rate holds); more than ten periods late, from now (no burst).
TEST(VrServer, StateScheduleKeepsTheRateAndNeverBursts) {
  using std::chrono::milliseconds;
  const std::chrono::steady_clock::time_point t0{};
  const milliseconds period(5);
  EXPECT_EQ(NextStateTick(t0, t0 + milliseconds(1), period), t0 + period);
  EXPECT_EQ(NextStateTick(t0, t0 + milliseconds(30), period), t0 + period);  // late: fires at once
  EXPECT_EQ(NextStateTick(t0, t0 + milliseconds(56), period), t0 + milliseconds(56));  // > 10 periods: restart
  // 1000 ticks on time span exactly 1000 periods: 200 Hz.
  auto tick = t0;
  for (int k = 0; k < 1000; ++k) tick = NextStateTick(tick, tick, period);
  EXPECT_EQ(tick - t0, 1000 * period);
}

}  // namespace
}  // namespace forcebot::vr
