// The control loop: read -> step -> write, once per period, on absolute deadlines.
// Real-time mode sleeps to each deadline with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) and
// advances the deadline by exactly one period (no drift); a cycle that ends past its deadline is an
// overrun (counted; the next deadline is still the next period boundary after now, so one late cycle
// does not cascade). As-fast-as-possible mode (replay) runs the same cycles on simulated time.
// Step times are binned into a preallocated histogram (0.1 us bins) so the loop never allocates; in real-time mode
// so is the wake-up latency of every cycle (given a second histogram): how late clock_nanosleep returned after the
// deadline it slept to, now - deadline (the figure cyclictest measures for a bare thread).
#pragma once

#include <time.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "control/runtime/rig_backend.hpp"

namespace forcebot::runtime {

struct LoopOptions {
  double period_s = 0.001;
  double duration_s = 10.0;   // loop time to run for (cycles = duration / period)
  bool realtime = false;      // true: sleep to wall-clock deadlines; false: as fast as possible
};

struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;       // realtime: cycles whose work ended after their deadline
  double step_median_us = 0;        // read + step + write, per cycle
  double step_p99_us = 0;
  double step_max_us = 0;
  // Real time, with a wake-up histogram: per cycle, how late the loop woke after its deadline (now - deadline).
  std::uint64_t wakeups = 0;
  double wakeup_median_us = 0, wakeup_p99_us = 0, wakeup_p999_us = 0, wakeup_max_us = 0;
  double wall_s = 0;                // wall-clock time of the whole loop
  double loop_s = 0;                // loop (simulated) time covered
  double realtime_factor = 0;       // loop_s / wall_s
  bool stopped_early = false;       // the cycle function or the stop flag ended it
};

// A histogram of step times (and of wake-up latencies): 0.1 us bins up to 10 ms, the rest in the last bin.
// Quantile(q) is the centre of the bin holding the sample of rank ceil-ish q (n - 1) + 1 (0.05 us resolution).
class StepTimer {
 public:
  void Add(double us) noexcept;
  double Quantile(double q) const noexcept;
  double max_us() const noexcept { return max_us_; }
  std::uint64_t count() const noexcept { return n_; }

 private:
  static constexpr int kBins = 100000;
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t n_ = 0;
  double max_us_ = 0;
};

// The wake-up figures of LoopStats from their histogram: count, median, p99, p99.9, max.
void SummariseWakeups(const StepTimer& wakeup, LoopStats& stats) noexcept;

inline double MonotonicNow_s() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Runs the loop. `cycle(t_s, readings, commands)` computes the commands from the readings and returns
// false to end the loop (it is told the loop time t_s = k * period). Between cycles, `stop` (if given)
// is polled: when it turns true the loop ends after the current cycle. The timers live in the caller
// (400 kB each: keep them off the real-time thread's stack); `wakeup` (optional) gets the wake-up latencies.
template <class Cycle>
LoopStats RunLoop(RigBackend& backend, Cycle&& cycle, const LoopOptions& options, StepTimer& timer,
                  const std::atomic<bool>* stop = nullptr, StepTimer* wakeup = nullptr) {
  LoopStats stats;
  RigReadings readings{};
  RigCommands commands{};
  const auto n = static_cast<std::uint64_t>(options.duration_s / options.period_s + 0.5);
  const auto period_ns = static_cast<long long>(options.period_s * 1e9 + 0.5);
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  const double wall0 = MonotonicNow_s();
  for (std::uint64_t k = 0; k < n; ++k) {
    if (stop && stop->load(std::memory_order_relaxed)) { stats.stopped_early = true; break; }
    const double t_s = static_cast<double>(k) * options.period_s;
    const double c0 = MonotonicNow_s();
    backend.Read(t_s, readings);
    const bool go_on = cycle(t_s, readings, commands);
    commands.t_s = t_s;
    backend.Write(t_s, commands);
    const double c1 = MonotonicNow_s();
    timer.Add((c1 - c0) * 1e6);
    ++stats.cycles;
    if (!go_on) { stats.stopped_early = true; break; }
    if (options.realtime) {
      // deadline += period (absolute); late work -> overrun, and skip to the next boundary after now.
      long long ns = deadline.tv_nsec + period_ns;
      deadline.tv_sec += static_cast<time_t>(ns / 1000000000LL);
      deadline.tv_nsec = static_cast<long>(ns % 1000000000LL);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const long long late_ns = (now.tv_sec - deadline.tv_sec) * 1000000000LL + (now.tv_nsec - deadline.tv_nsec);
      if (late_ns > 0) {
        ++stats.overruns;
        const long long skip = late_ns / period_ns + 1;
        ns = deadline.tv_nsec + skip * period_ns;
        deadline.tv_sec += static_cast<time_t>(ns / 1000000000LL);
        deadline.tv_nsec = static_cast<long>(ns % 1000000000LL);
      }
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
      }
      if (wakeup) {
        // Wake-up latency: now - deadline (>= 0 unless the clock misbehaves; a negative reading counts as 0).
        clock_gettime(CLOCK_MONOTONIC, &now);
        const long long woke_ns = (now.tv_sec - deadline.tv_sec) * 1000000000LL + (now.tv_nsec - deadline.tv_nsec);
        wakeup->Add(1e-3 * static_cast<double>(woke_ns));
      }
    }
  }
  stats.wall_s = MonotonicNow_s() - wall0;
  stats.loop_s = static_cast<double>(stats.cycles) * options.period_s;
  stats.realtime_factor = stats.wall_s > 0 ? stats.loop_s / stats.wall_s : 0;
  stats.step_median_us = timer.Quantile(0.5);
  stats.step_p99_us = timer.Quantile(0.99);
  stats.step_max_us = timer.max_us();
  if (wakeup) SummariseWakeups(*wakeup, stats);
  return stats;
}

// Real-time set-up for the process, in main (not in the logic): mlockall(MCL_CURRENT | MCL_FUTURE)
// and SCHED_FIFO at `priority` for the calling thread. Returns a warning per step that was not
// permitted (e.g. "SCHED_FIFO not permitted (EPERM): running with normal scheduling"); empty when all
// succeeded.
std::vector<std::string> SetupRealtime(int priority);

}  // namespace forcebot::runtime
