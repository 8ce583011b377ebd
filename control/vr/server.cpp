// The VR link's WebSocket server (Boost.Beast, one io_context on one thread). See server.hpp.
#include "control/vr/server.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <boost/asio/ip/address.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "control/common/input_error.hpp"
#include "control/runtime/loop.hpp"

namespace forcebot::vr {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

void ParseListen(const std::string& spec, std::string& host, unsigned short& port) {
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw InputError("--vr-listen " + spec + ": expected HOST:PORT (e.g. 127.0.0.1:0, port 0 = any free port)");
  host = spec.substr(0, colon);
  const std::string p = spec.substr(colon + 1);
  char* end = nullptr;
  const long v = std::strtol(p.c_str(), &end, 10);
  if (p.empty() || *end != '\0' || v < 0 || v > 65535)
    throw InputError("--vr-listen " + spec + ": the port must be a number in 0..65535");
  port = static_cast<unsigned short>(v);
  boost::system::error_code ec;
  net::ip::make_address(host, ec);
  if (ec) throw InputError("--vr-listen " + spec + ": '" + host + "' is not a numeric IP address");
}

class WsSession;

struct VrServer::Impl {
  Impl(VrLink& l, ServerOptions o, VrLimits li) : link(l), opt(std::move(o)), lim(li) {}
  VrLink& link;
  ServerOptions opt;
  VrLimits lim;
  // stats (read from other threads)
  std::atomic<std::uint64_t> connections{0}, http_requests{0}, refused_401{0}, refused_403{0}, refused_503{0},
      messages_in{0}, inputs_to_loop{0}, errors_sent{0}, states_sent{0}, rate_limited{0}, queue_full{0}, too_big{0};
  std::vector<std::weak_ptr<WsSession>> sessions;
  const WsSession* controller = nullptr;
  int tcp_open = 0;
  std::uint64_t next_event = 0;
  std::chrono::steady_clock::time_point next_tick;
  std::chrono::steady_clock::time_point look_until{};  // a tick that found no new state looks again until then
  // Declared after what the sessions touch: the io_context's destructor destroys the pending handlers and with
  // them the sessions, whose destructors update tcp_open and controller. The acceptor and timer go before it.
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer tick{ioc};

  bool TokenRequired() const { return !opt.token.empty(); }
  int LiveSessions() {
    sessions.erase(std::remove_if(sessions.begin(), sessions.end(), [](const auto& w) { return w.expired(); }),
                   sessions.end());
    return static_cast<int>(sessions.size());
  }
  void Accept();
  void Tick();
  void SendAt(std::chrono::steady_clock::time_point at);
};

namespace {

bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

std::string QueryValue(std::string_view target, std::string_view key) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return "";
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view kv = rest.substr(0, amp);
    const auto eq = kv.find('=');
    if (eq != std::string_view::npos && kv.substr(0, eq) == key) return std::string(kv.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return "";
}

template <class Req>
bool Authorized(const VrServer::Impl& s, const Req& req) {
  if (!s.TokenRequired()) return true;
  const auto target = req.target();
  std::string t = QueryValue(std::string_view(target.data(), target.size()), "token");
  const auto auth = req[http::field::authorization];
  if (t.empty() && auth.size() > 7 && auth.substr(0, 7) == "Bearer ") t = std::string(auth.substr(7));
  return SameToken(t, s.opt.token);
}

template <class Req>
bool OriginAllowed(const VrServer::Impl& s, const Req& req) {
  const auto it = req.find(http::field::origin);
  if (it == req.end()) return true;  // not a browser (a browser always sends Origin on a WebSocket)
  const std::string origin(it->value());
  if (origin == "http://" + std::string(req[http::field::host])) return true;
  return std::find(s.opt.allowed_origins.begin(), s.opt.allowed_origins.end(), origin) != s.opt.allowed_origins.end();
}

const char* MimeType(const std::string& ext) {
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css";
  if (ext == ".png") return "image/png";
  if (ext == ".json") return "application/json";
  return nullptr;
}

// The file under root for a request path, or "" (not found / not allowed: only plain names, known types).
std::string StaticFile(const std::string& root, std::string_view target) {
  if (root.empty()) return "";
  std::string path(target.substr(0, target.find('?')));
  if (path == "/") path = "/index.html";
  if (path.find("..") != std::string::npos) return "";
  for (char c : path)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '/' || c == '.' || c == '_' || c == '-')) return "";
  const std::filesystem::path p = std::filesystem::path(root) / path.substr(1);
  if (!MimeType(p.extension().string())) return "";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) return "";
  return p.string();
}

}  // namespace

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, VrServer::Impl& s) : ws_(std::move(socket)), s_(s) {
    ++s_.tcp_open;
    tokens_ = s_.opt.burst_msgs;
    refill_s_ = runtime::MonotonicNow_s();
  }
  ~WsSession() {
    --s_.tcp_open;
    if (s_.controller == this) s_.controller = nullptr;
  }

  void Accept(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout t{};
    t.handshake_timeout = std::chrono::milliseconds(static_cast<long>(s_.opt.handshake_timeout_s * 1000));
    t.idle_timeout = std::chrono::seconds(10);
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(s_.opt.max_message_bytes);
    ws_.auto_fragment(false);
    ws_.async_accept(req, beast::bind_front_handler(&WsSession::OnAccept, shared_from_this()));
  }

  void Send(std::shared_ptr<const std::string> msg) {
    if (closed_) return;
    if (queue_.size() >= s_.opt.max_queued_messages) {
      ++s_.queue_full;
      return;
    }
    queue_.push_back(std::move(msg));
    if (queue_.size() == 1) DoWrite();
  }

 private:
  void OnAccept(beast::error_code ec) {
    if (ec) return;
    ++s_.connections;
    controller_ = !s_.opt.read_only && s_.controller == nullptr;
    if (controller_) s_.controller = this;
    s_.sessions.push_back(weak_from_this());
    HelloInfo h;
    h.rate_hz = s_.opt.rate_hz;
    h.controller = controller_;
    h.rig_json = s_.opt.rig_json;
    h.urdf = s_.opt.urdf;
    Send(std::make_shared<const std::string>(EncodeHello(h)));
    DoRead();
  }

  void DoRead() { ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::OnRead, shared_from_this())); }

  void OnRead(beast::error_code ec, std::size_t) {
    if (ec) {
      if (ec == websocket::error::message_too_big) ++s_.too_big;  // Beast closes with 1009 (too big)
      closed_ = true;
      return;
    }
    const bool text = ws_.got_text();
    const std::string msg = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    Handle(text, msg);
    DoRead();
  }

  void Error(const std::string& why) {
    ++s_.errors_sent;
    Send(std::make_shared<const std::string>(EncodeError(why)));
  }

  // Token bucket: tokens += rate dt (at most burst); a message costs one.
  bool WithinRate() {
    const double now = runtime::MonotonicNow_s();
    tokens_ = std::min(s_.opt.burst_msgs, tokens_ + (now - refill_s_) * s_.opt.rate_msgs_per_s);
    refill_s_ = now;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

  void Handle(bool text, const std::string& raw) {
    ++s_.messages_in;
    if (!WithinRate()) {
      ++s_.rate_limited;
      if (!rate_error_sent_) Error("rate limit: more than the allowed messages per second; messages dropped");
      rate_error_sent_ = true;
      return;
    }
    rate_error_sent_ = false;
    if (!text) return Error("binary frames are not part of forcebot-vr/1 (JSON text only)");
    ClientMessage m;
    if (const std::string e = DecodeClientMessage(raw, s_.lim, m); !e.empty()) return Error(e);
    if (m.kind == ClientKind::kPing) {
      Send(std::make_shared<const std::string>(EncodePong(m.id, m.client_t_ms, runtime::MonotonicNow_s())));
      return;
    }
    if (!controller_) return Error("refused: this client is a viewer; only the controller sends terrain, contact, heartbeat or stop");
    switch (m.kind) {
      case ClientKind::kHeartbeat: s_.link.Heartbeat(); return;
      case ClientKind::kStop: s_.link.RequestStop(); return;
      default:
        if (!s_.link.PushInput(ToInput(m))) return Error("busy: the loop's input queue is full; message dropped");
        ++s_.inputs_to_loop;
        return;
    }
  }

  void DoWrite() {
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front()), beast::bind_front_handler(&WsSession::OnWrite, shared_from_this()));
  }

  void OnWrite(beast::error_code ec, std::size_t) {
    if (ec) {
      closed_ = true;
      queue_.clear();
      return;
    }
    queue_.pop_front();
    if (!queue_.empty()) DoWrite();
  }

  websocket::stream<beast::tcp_stream> ws_;
  VrServer::Impl& s_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool controller_ = false, closed_ = false, rate_error_sent_ = false;
  double tokens_ = 0, refill_s_ = 0;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, VrServer::Impl& s) : stream_(std::move(socket)), s_(s) { ++s_.tcp_open; }
  ~HttpSession() { --s_.tcp_open; }

  void Run() {
    stream_.expires_after(std::chrono::milliseconds(static_cast<long>(s_.opt.handshake_timeout_s * 1000)));
    parser_.emplace();
    parser_->header_limit(8192);
    parser_->body_limit(1024);
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::OnRead, shared_from_this()));
  }

 private:
  void OnRead(beast::error_code ec, std::size_t) {
    if (ec) return;  // timeout (slow handshake), oversized header, client gone: drop the connection
    ++s_.http_requests;
    http::request<http::string_body> req = parser_->release();
    if (!Authorized(s_, req)) {
      ++s_.refused_401;
      return Reply(req, http::status::unauthorized, "text/plain", "401: a token is required on this address\n");
    }
    if (!OriginAllowed(s_, req)) {
      ++s_.refused_403;
      return Reply(req, http::status::forbidden, "text/plain", "403: origin not allowed\n");
    }
    const std::string path(req.target().substr(0, req.target().find('?')));
    if (websocket::is_upgrade(req)) {
      if (path != "/ws") return Reply(req, http::status::not_found, "text/plain", "the WebSocket is at /ws\n");
      if (s_.LiveSessions() >= s_.opt.max_clients) {
        ++s_.refused_503;
        return Reply(req, http::status::service_unavailable, "text/plain", "503: too many clients\n");
      }
      std::make_shared<WsSession>(stream_.release_socket(), s_)->Accept(std::move(req));
      return;
    }
    if (req.method() != http::verb::get) return Reply(req, http::status::method_not_allowed, "text/plain", "GET only\n");
    if (path == "/rig.urdf") return Reply(req, http::status::ok, "application/xml", s_.opt.urdf);
    const std::string file = StaticFile(s_.opt.static_root, std::string_view(req.target().data(), req.target().size()));
    if (file.empty()) return Reply(req, http::status::not_found, "text/plain", "404\n");
    std::ifstream in(file, std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    Reply(req, http::status::ok, MimeType(std::filesystem::path(file).extension().string()), body.str());
  }

  void Reply(const http::request<http::string_body>& req, http::status status, const char* type, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req.version());
    res->set(http::field::server, "forcebot-vr");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(false);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  VrServer::Impl& s_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void VrServer::Impl::Accept() {
  acceptor.async_accept(ioc, [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) {
      // Every connection costs a little until its handshake times out: cap the open ones (WebSocket sessions
      // are capped again at max_clients at the upgrade).
      if (tcp_open >= 2 * opt.max_clients + 8) {
        ++refused_503;
        beast::error_code ignored;
        socket.close(ignored);
      } else {
        // Each state goes out when it is written: without TCP_NODELAY, Nagle holds a small write back until the
        // previous one is acknowledged, and the client's delayed ACK (40 ms on Linux) shows up as the latency tail.
        beast::error_code ignored;
        socket.set_option(tcp::no_delay(true), ignored);
        std::make_shared<HttpSession>(std::move(socket), *this)->Run();
      }
    }
    Accept();
  });
}

void VrServer::Impl::Tick() {
  const auto period = std::chrono::microseconds(static_cast<long>(1e6 / opt.rate_hz));
  next_tick = NextStateTick(next_tick, std::chrono::steady_clock::now(), period);
  SendAt(next_tick);
}

// A tick sends the newest state. A tick that finds none newer than the last one sent (a catch-up tick right after a
// late one, before the loop's next cycle) looks again every 0.5 ms for up to half a period, so that it sends the
// loop's next state instead of nothing; with no loop running it gives up and waits for the next tick.
void VrServer::Impl::SendAt(std::chrono::steady_clock::time_point at) {
  tick.expires_at(at);
  tick.async_wait([this](beast::error_code ec) {
    if (ec) return;
    const VrSnapshot* snap = link.TakeSnapshot();
    if (!snap) {
      const auto now = std::chrono::steady_clock::now();
      if (look_until == std::chrono::steady_clock::time_point{})
        look_until = now + std::chrono::microseconds(static_cast<long>(0.5e6 / opt.rate_hz));
      if (now < look_until) return SendAt(now + std::chrono::microseconds(500));
    }
    look_until = {};
    if (snap) {
      auto msg = std::make_shared<const std::string>(EncodeState(*snap, &next_event));
      for (const auto& w : sessions)
        if (auto sp = w.lock()) {
          sp->Send(msg);
          ++states_sent;
        }
    }
    Tick();
  });
}

VrServer::VrServer(VrLink& link, ServerOptions options, VrLimits limits)
    : impl_(std::make_unique<Impl>(link, std::move(options), limits)) {}

VrServer::~VrServer() { Stop(); }

void VrServer::Start() {
  Impl& s = *impl_;
  const std::string where = "--vr-listen " + s.opt.host + ":" + std::to_string(s.opt.port);
  boost::system::error_code ec;
  const auto addr = net::ip::make_address(s.opt.host, ec);
  if (ec) throw InputError(where + ": '" + s.opt.host + "' is not a numeric IP address");
  if (s.opt.host != "127.0.0.1" && s.opt.token.empty())
    throw InputError(where + ": any address other than 127.0.0.1 needs a token: set FORCEBOT_VR_TOKEN, or the rig profile's vr.token_file");
  if (!(s.opt.rate_hz >= 1 && s.opt.rate_hz <= 1000)) throw InputError(where + ": the state rate must be 1..1000 Hz");
  const tcp::endpoint ep(addr, s.opt.port);
  s.acceptor.open(ep.protocol(), ec);
  if (!ec) s.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(ep, ec);
  if (!ec) s.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw InputError(where + ": cannot listen: " + ec.message());
  port_ = s.acceptor.local_endpoint().port();
  s.Accept();
  s.next_tick = std::chrono::steady_clock::now();
  s.Tick();
  thread_ = std::thread([&s] {
    // Not real time: if main() made the process SCHED_FIFO, this thread goes back to normal scheduling, where it
    // asks for a larger share (nice -10) so that the state ticks keep their rate on a busy machine. Both need the
    // privilege the loop's SCHED_FIFO needs: without it the thread stays as it is (and so does the loop), and the
    // loop always preempts it.
    sched_param sp{};
    if (pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp) == 0)
      setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), -10);
    s.ioc.run();
  });
}

void VrServer::Stop() {
  if (!thread_.joinable()) return;
  impl_->ioc.stop();
  thread_.join();
}

ServerStats VrServer::stats() const {
  const Impl& s = *impl_;
  ServerStats t;
  t.connections = s.connections;
  t.http_requests = s.http_requests;
  t.refused_401 = s.refused_401;
  t.refused_403 = s.refused_403;
  t.refused_503 = s.refused_503;
  t.messages_in = s.messages_in;
  t.inputs_to_loop = s.inputs_to_loop;
  t.errors_sent = s.errors_sent;
  t.states_sent = s.states_sent;
  t.rate_limited = s.rate_limited;
  t.queue_full = s.queue_full;
  t.too_big = s.too_big;
  return t;
}

}  // namespace forcebot::vr
