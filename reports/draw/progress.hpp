// A progress line for long runs (sweeps, fits, replays): redrawn in place on a terminal at most ten
// times a second, silent when the stream is not a terminal (logs, pipes, CI). Not for the 1 kHz loop:
// it reads the clock and writes to a stream. Advance() may be called from several threads.
//
//   Progress p("sweep m_v x c_v", 1200);   // stderr, shown only if stderr is a terminal
//   for (...) { ...; p.Advance(); }
//   p.Finish();                            // final line with the elapsed time
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace forcebot::reports {

enum class ProgressMode { kIfTerminal, kAlways, kNever };  // kIfTerminal: only when isatty(fileno(stream))

class Progress {
 public:
  Progress(std::string what, std::size_t total, std::FILE* stream = stderr, ProgressMode mode = ProgressMode::kIfTerminal);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(std::size_t n = 1);
  void Set(std::size_t done);
  // Draws the final state and ends the line; later calls do nothing. The destructor calls it.
  void Finish();
  bool Enabled() const { return enabled_; }
  std::size_t Done() const { return done_.load(); }

  // The line as drawn (without the leading carriage return), for tests.
  static std::string Line(const std::string& what, std::size_t done, std::size_t total, double elapsed_s,
                          int bar_width = 24);

 private:
  void Draw(bool final_draw);

  std::string what_;
  std::size_t total_;
  std::FILE* stream_;
  bool enabled_;
  std::atomic<std::size_t> done_{0};
  std::atomic<bool> finished_{false};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::size_t last_len_ = 0;
};

}  // namespace forcebot::reports
