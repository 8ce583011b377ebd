// vr_flood: a hostile load on the VR link's server, for the flood figure (tools/vr-client/test/flood.sh), never
// against anything but this machine: 127.0.0.1 only, bounded in count and time.
//   vr_flood PORT [TOTAL_MESSAGES=100000] [SECONDS=20]
// Eight clients at once: one sends valid terrain at 10 kHz (the controller, it connects first); three send
// malformed JSON, wrong types and unknown types (about 3 kHz each); one sends 1 MiB frames (each closes its
// connection: it reconnects); one opens slow handshakes (a partial HTTP request left hanging, 16 at a time); one
// sends viewer stops, binary frames and out-of-limit terrain; one is a viewer that only reads and counts the states
// that keep coming. Prints what was sent, per kind, and the states the reader saw.
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<long> g_sent{0};
long g_total = 100000;
Clock::time_point g_end;
unsigned short g_port = 0;

bool Going() { return g_sent.load() < g_total && Clock::now() < g_end; }

std::unique_ptr<websocket::stream<tcp::socket>> Connect(net::io_context& ioc) {
  auto ws = std::make_unique<websocket::stream<tcp::socket>>(ioc);
  ws->next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), g_port));
  ws->handshake("127.0.0.1:" + std::to_string(g_port), "/ws");
  return ws;
}

// Sends texts from make(i) until the budget or time ends; reconnects when the server closes the connection.
template <class Make>
long Sender(Make make, bool binary_every_3rd, std::chrono::microseconds gap) {
  net::io_context ioc;
  long n = 0, reconnects = 0;
  while (Going()) {
    try {
      auto ws = Connect(ioc);
      for (long i = 0; Going(); ++i) {
        const std::string msg = make(n);
        ws->binary(binary_every_3rd && n % 3 == 0);
        ws->write(net::buffer(msg));
        ++n;
        g_sent.fetch_add(1);
        if (gap.count() > 0) std::this_thread::sleep_for(gap);
      }
      beast::error_code ec;
      ws->close(websocket::close_code::normal, ec);
    } catch (const std::exception&) {
      ++reconnects;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  return reconnects;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: vr_flood PORT [TOTAL_MESSAGES] [SECONDS]\n");
    return 2;
  }
  g_port = static_cast<unsigned short>(std::atoi(argv[1]));
  if (argc > 2) g_total = std::atol(argv[2]);
  const double seconds = argc > 3 ? std::atof(argv[3]) : 20.0;
  g_end = Clock::now() + std::chrono::milliseconds(static_cast<long>(seconds * 1000));
  const auto t0 = Clock::now();

  std::atomic<long> states_seen{0};
  long results[8] = {};
  std::vector<std::thread> threads;
  // 0: the controller, valid terrain at 10 kHz.
  threads.emplace_back([&] {
    results[0] = Sender([](long i) { return std::string(R"({"type":"terrain","foot":")") + (i % 2 ? "left" : "right") +
                                        R"(","step_height_m":0.0)" + std::to_string(i % 5) + "}"; },
                        false, std::chrono::microseconds(100));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // so that it is the controller
  // 1-3: malformed JSON, wrong types, unknown types.
  // (paced at about 3 kHz each, so that the 10^5 messages span most of the run rather than its first seconds)
  const std::chrono::microseconds kGap(300);
  threads.emplace_back([&] { results[1] = Sender([](long i) { return "{\"type\":\"terrain\",\"foot\":" + std::to_string(i); }, false, kGap); });
  threads.emplace_back([&] { results[2] = Sender([](long) { return std::string(R"({"type":"contact","foot":["r"],"contact":"yes","t_s":{}})"); }, false, kGap); });
  threads.emplace_back([&] { results[3] = Sender([](long i) { return "{\"type\":\"x" + std::to_string(i) + "\",\"vx_mps\":1e308}"; }, false, kGap); });
  // 4: 1 MiB frames, bounded to 200 (each closes its connection).
  threads.emplace_back([&] {
    const std::string big = R"({"type":"stop","reason":")" + std::string(1 << 20, 'x') + "\"}";
    net::io_context ioc;
    long sent = 0;
    while (Going() && sent < 200) {
      try {
        auto ws = Connect(ioc);
        ws->write(net::buffer(big));
        ++sent;
        g_sent.fetch_add(1);
        beast::flat_buffer b;
        for (;;) ws->read(b);  // until the server closes it (1009)
      } catch (const std::exception&) {
      }
    }
    results[4] = sent;
  });
  // 5: slow handshakes, 16 hanging at a time.
  threads.emplace_back([&] {
    net::io_context ioc;
    long opened = 0;
    while (Going()) {
      std::vector<tcp::socket> socks;
      for (int k = 0; k < 16; ++k) {
        try {
          tcp::socket s(ioc);
          s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), g_port));
          net::write(s, net::buffer(std::string("GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n")));
          socks.push_back(std::move(s));
          ++opened;
          g_sent.fetch_add(1);
        } catch (const std::exception&) {
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // past the server's handshake timeout
    }
    results[5] = opened;
  });
  // 6: a viewer's stops, binary frames, out-of-limit terrain.
  threads.emplace_back([&] {
    results[6] = Sender([](long i) {
      return i % 2 ? std::string(R"({"type":"stop"})") : std::string(R"({"type":"terrain","slope_deg":89})"); }, true, kGap);
  });
  // 7: a viewer that reads: the states keep coming.
  threads.emplace_back([&] {
    net::io_context ioc;
    try {
      auto ws = Connect(ioc);
      beast::flat_buffer b;
      while (Clock::now() < g_end && g_sent.load() < g_total) {
        ws->read(b);
        if (beast::buffers_to_string(b.data()).find("\"type\":\"state\"") != std::string::npos) ++states_seen;
        b.consume(b.size());
      }
    } catch (const std::exception&) {
    }
  });
  for (auto& t : threads) t.join();
  const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("vr_flood: %ld messages in %.1f s (8 clients); reconnects: terrain %ld, malformed %ld, wrong types %ld, "
              "unknown %ld; 1 MiB frames %ld; slow handshakes %ld; viewer inputs reconnects %ld; states seen by the "
              "reader %ld (%.1f Hz)\n",
              g_sent.load(), dt, results[0], results[1], results[2], results[3], results[4], results[5], results[6],
              states_seen.load(), states_seen.load() / dt);
  return 0;
}
