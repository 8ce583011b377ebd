// The monotonic bus clock of the real rig (see bus_clock.hpp).
#include "control/can/bus_clock.hpp"

#include <cerrno>

namespace forcebot::can {

namespace {

constexpr long long kNsPerS = 1000000000LL;

double ToSeconds(const timespec& ts) { return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec); }

void AddNs(timespec& ts, long long ns) {
  long long n = ts.tv_nsec + ns;
  ts.tv_sec += time_t(n / kNsPerS);
  ts.tv_nsec = long(n % kNsPerS);
}

}  // namespace

double MonotonicBusClock::Tick(double cycle_s) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const long long period_ns = (long long)(cycle_s * 1e9 + 0.5);
  if (!have_deadline_) {
    deadline_ = now;
    have_deadline_ = true;
  }
  AddNs(deadline_, period_ns);
  // Far behind (the loop ran in between, or a stall): restart the deadlines from now.
  const long long late_ns = (now.tv_sec - deadline_.tv_sec) * kNsPerS + (now.tv_nsec - deadline_.tv_nsec);
  if (late_ns > 0) {
    deadline_ = now;
    AddNs(deadline_, period_ns);
  }
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline_, nullptr) == EINTR) {
  }
  return ToSeconds(deadline_);
}

double MonotonicBusClock::Now() const noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return ToSeconds(now);
}

double MonotonicBusClock::AtLoopTime(double) noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  have_deadline_ = false;  // the next Tick starts its deadlines afresh
  return ToSeconds(now);
}

}  // namespace forcebot::can
