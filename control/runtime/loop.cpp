#include "control/runtime/loop.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace forcebot::runtime {

void StepTimer::Add(double us) noexcept {
  int bin = static_cast<int>(us * 10.0);
  if (bin < 0) bin = 0;
  if (bin >= kBins) bin = kBins - 1;
  ++bins_[static_cast<std::size_t>(bin)];
  ++n_;
  if (us > max_us_) max_us_ = us;
}

double StepTimer::Quantile(double q) const noexcept {
  if (n_ == 0) return 0.0;
  const auto target = static_cast<std::uint64_t>(q * static_cast<double>(n_ - 1)) + 1;
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= target) return (b + 0.5) / 10.0;
  }
  return max_us_;
}

void SummariseWakeups(const StepTimer& wakeup, LoopStats& stats) noexcept {
  stats.wakeups = wakeup.count();
  stats.wakeup_median_us = wakeup.Quantile(0.5);
  stats.wakeup_p99_us = wakeup.Quantile(0.99);
  stats.wakeup_p999_us = wakeup.Quantile(0.999);
  stats.wakeup_max_us = wakeup.max_us();
}

std::vector<std::string> SetupRealtime(int priority) {
  std::vector<std::string> warnings;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    warnings.push_back(std::string("mlockall not permitted (") + std::strerror(errno) +
                       "): memory may be paged out, expect latency spikes");
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
    warnings.push_back(std::string("SCHED_FIFO priority ") + std::to_string(priority) + " not permitted (" +
                       std::strerror(errno) + "): running with normal scheduling, expect overruns");
  return warnings;
}

}  // namespace forcebot::runtime
