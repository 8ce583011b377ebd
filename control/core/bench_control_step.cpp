// Benchmark of the combined 1 kHz control step (controller.hpp): both feet, every law (gait phase, terrain, slope,
// dynamic speed, walking with admittance and push-off assist) and the supervisor. The inputs are a recorded
// closed-loop walk (test_gantries.hpp), replayed so the benchmark times Step() alone. Target: median <= 5 us.
// Run: bench_control_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "control/core/controller.hpp"
#include "control/core/test_gantries.hpp"

namespace forcebot::control {
namespace {

ControllerParams BenchParams() {
  profile::RigProfile prof;
  prof.x.limits.min_m = -0.5;
  prof.x.limits.max_m = 0.5;
  prof.z.limits.min_m = 0.0;
  prof.z.limits.max_m = 0.5;
  prof.walking.speed_mode = "dynamic";
  ControllerParams p = ParamsFromProfile(prof);
  UseSlopeTerrain(p, 5.0);
  p.walking.assist.enabled = true;
  return p;
}

// Records the inputs of a few seconds of walking.
std::vector<ControllerInput> RecordWalk(const ControllerParams& p, int n) {
  test::IdealGantries r(p);
  test::VirtualUser u;
  u.push_x_N = -15.0;
  r.Activate();
  std::vector<ControllerInput> inputs;
  inputs.reserve(static_cast<std::size_t>(n));
  Foot foot = Foot::kRight;
  while (static_cast<int>(inputs.size()) < n) {
    if (u.leg[Foot::kRight] == test::VirtualUser::Leg::kLoaded &&
        u.leg[Foot::kLeft] == test::VirtualUser::Leg::kLoaded) {
      u.leg[foot] = test::VirtualUser::Leg::kPull;
      foot = OtherFoot(foot);
    }
    u.Apply(r);
    r.Tick();
    // What the next Tick will feed, bar its time stamps and forces (Tick sets those first): close enough to walk.
    ControllerInput rec = r.in;
    rec.t_s = r.t + p.period_s;
    rec.estop_heartbeat_t_s = std::floor(rec.t_s / 0.1 + 1e-9) * 0.1;
    for (Foot f : kFeet) {
      rec.foot[f].sensor_t_s = rec.t_s;
      rec.foot[f].force_x_N = r.fx_N[f];
      rec.foot[f].force_z_N = r.fz_N[f];
    }
    inputs.push_back(rec);
  }
  return inputs;
}

void BM_ControlStep(benchmark::State& state) {
  const ControllerParams p = BenchParams();
  const std::vector<ControllerInput> inputs = RecordWalk(p, 8000);
  ControllerState s = MakeState(p, 0.0);
  std::size_t i = 0;
  double t_offset = 0.0;
  double heel_strikes = 0.0;
  const double span = inputs.back().t_s - inputs.front().t_s + p.period_s;
  for (auto _ : state) {
    ControllerInput in = inputs[i];
    in.t_s += t_offset;  // keep time monotonic across replays
    in.estop_heartbeat_t_s += t_offset;
    for (auto& f : in.foot) f.sensor_t_s += t_offset;
    in.activate_request = true;
    const ControllerOutput out = Step(p, s, in);
    benchmark::DoNotOptimize(out);
    if (out.foot[Foot::kRight].heel_strike || out.foot[Foot::kLeft].heel_strike) heel_strikes += 1.0;
    if (++i == inputs.size()) {
      // The recording starts over: so does the controller (its state follows the recorded platforms again).
      i = 0;
      t_offset += span;
      s = MakeState(p, in.t_s);
    }
  }
  state.counters["heel_strikes_per_8s"] = benchmark::Counter(heel_strikes * 8000.0, benchmark::Counter::kAvgIterations);
  state.counters["active"] = s.supervisor.mode == SupervisorMode::kActive ? 1.0 : 0.0;
}
BENCHMARK(BM_ControlStep);

}  // namespace
}  // namespace forcebot::control

BENCHMARK_MAIN();
