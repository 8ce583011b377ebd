// Progress line: "\r<what> [#######.........]  42%  420/1000  3.2 s, ~4.4 s left".
#include "reports/draw/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace forcebot::reports {

namespace {
std::string Seconds(double s) {
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  } else {
    const int m = static_cast<int>(s / 60);
    std::snprintf(buf, sizeof buf, "%d min %02d s", m, static_cast<int>(s - 60 * m));
  }
  return buf;
}
}  // namespace

Progress::Progress(std::string what, std::size_t total, std::FILE* stream, ProgressMode mode)
    : what_(std::move(what)),
      total_(total),
      stream_(stream),
      enabled_(stream != nullptr &&
               (mode == ProgressMode::kAlways || (mode == ProgressMode::kIfTerminal && isatty(fileno(stream)) == 1))),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::seconds(1)) {}

Progress::~Progress() { Finish(); }

std::string Progress::Line(const std::string& what, std::size_t done, std::size_t total, double elapsed_s,
                           int bar_width) {
  std::string line = what;
  char buf[96];
  if (total > 0) {
    done = std::min(done, total);
    const double f = static_cast<double>(done) / static_cast<double>(total);
    const int filled = static_cast<int>(std::floor(f * bar_width));
    line += " [" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(bar_width - filled), '.') + "]";
    std::snprintf(buf, sizeof buf, " %3d%%  %zu/%zu  %s", static_cast<int>(std::floor(100 * f)), done, total,
                  Seconds(elapsed_s).c_str());
    line += buf;
    if (done > 0 && done < total) line += ", ~" + Seconds(elapsed_s / f - elapsed_s) + " left";
  } else {
    std::snprintf(buf, sizeof buf, "  %zu done  %s", done, Seconds(elapsed_s).c_str());
    line += buf;
  }
  return line;
}

void Progress::Advance(std::size_t n) {
  done_.fetch_add(n);
  Draw(false);
}

void Progress::Set(std::size_t done) {
  done_.store(done);
  Draw(false);
}

void Progress::Finish() {
  if (finished_.exchange(true)) return;
  Draw(true);
}

void Progress::Draw(bool final_draw) {
  if (!enabled_) return;
  std::unique_lock<std::mutex> lock(draw_mutex_, std::defer_lock);
  if (final_draw) {
    lock.lock();
  } else if (!lock.try_lock()) {
    return;  // another thread is drawing
  }
  const auto now = std::chrono::steady_clock::now();
  if (!final_draw && (finished_.load() || now - last_draw_ < std::chrono::milliseconds(100))) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string line = Line(what_, done_.load(), total_, elapsed);
  // Pad over a longer previous line.
  const std::size_t pad = last_len_ > line.size() ? last_len_ - line.size() : 0;
  std::fprintf(stream_, "\r%s%s%s", line.c_str(), std::string(pad, ' ').c_str(), final_draw ? "\n" : "");
  std::fflush(stream_);
  last_len_ = line.size();
}

}  // namespace forcebot::reports
