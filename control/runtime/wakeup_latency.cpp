// wakeup_latency: the real-time loop (loop.hpp, RunLoop) with the real controller step (RigController, default
// parameters) against a backend that only stamps the time, for S seconds at SCHED_FIFO priority P and period T,
// printing how late each cycle woke after its deadline: cycles, median, p99, p99.9 and max (us). `tools/bench
// wakeup` runs it beside cyclictest (rt-tests) at the same priority and interval and prints both.
// Usage: wakeup_latency [--seconds S] [--priority P] [--period-us T]     (defaults 30, 80, 1000)
// Exit 2 on a bad flag; 0 otherwise (a priority that is not permitted is a warning: the figures then say so).
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "control/core/controller.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_controller.hpp"

namespace {

// The seam with nothing behind it: the readings carry the loop time only (the controller faults on the silent
// sensors and holds, and still runs its whole step every cycle).
class ClockOnlyBackend : public forcebot::runtime::RigBackend {
 public:
  bool Start(std::string&) override { return true; }
  void Read(double t_s, forcebot::runtime::RigReadings& out) noexcept override { out.t_s = t_s; }
  void Write(double, const forcebot::runtime::RigCommands&) noexcept override {}
  void Stop() override {}
};

bool ParseNumber(const char* flag, const char* text, double lo, double hi, double& out) {
  char* end = nullptr;
  const double v = text ? std::strtod(text, &end) : 0.0;
  if (!text || end == text || *end != '\0' || !(v >= lo && v <= hi)) {
    std::fprintf(stderr, "wakeup_latency: %s '%s': expected a number in [%g, %g]\n", flag, text ? text : "", lo, hi);
    return false;
  }
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 30, priority = 80, period_us = 1000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    bool ok = false;
    if (a == "--seconds") ok = ParseNumber("--seconds", v, 0.01, 3600, seconds);
    else if (a == "--priority") ok = ParseNumber("--priority", v, 1, 99, priority);
    else if (a == "--period-us") ok = ParseNumber("--period-us", v, 100, 100000, period_us);
    else std::fprintf(stderr, "wakeup_latency: unknown flag '%s' (--seconds, --priority, --period-us)\n", a.c_str());
    if (!ok) return 2;
    ++i;
  }
  for (const std::string& w : forcebot::runtime::SetupRealtime(static_cast<int>(priority)))
    std::fprintf(stderr, "wakeup_latency: warning: %s\n", w.c_str());
  forcebot::runtime::RigController controller(forcebot::control::ControllerParams{}, 0.0);
  ClockOnlyBackend backend;
  auto step = std::make_unique<forcebot::runtime::StepTimer>();
  auto wakeup = std::make_unique<forcebot::runtime::StepTimer>();
  forcebot::runtime::LoopOptions o;
  o.period_s = 1e-6 * period_us;
  o.duration_s = seconds;
  o.realtime = true;
  const forcebot::runtime::LoopStats s = forcebot::runtime::RunLoop(
      backend,
      [&](double t_s, const forcebot::runtime::RigReadings& in, forcebot::runtime::RigCommands& out) {
        controller.Cycle(t_s, in, out);
        return true;
      },
      o, *step, nullptr, wakeup.get());
  std::printf("loop        cycles %llu  median %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us  (step median %.1f us, "
              "overruns %llu)\n",
              static_cast<unsigned long long>(s.wakeups), s.wakeup_median_us, s.wakeup_p99_us, s.wakeup_p999_us,
              s.wakeup_max_us, s.step_median_us, static_cast<unsigned long long>(s.overruns));
  return 0;
}
