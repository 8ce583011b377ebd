// Benchmark of the simulated rig: one control cycle = Read (plant substeps for both feet up to t, sensors)
// + Write, with a virtual user walking the synthetic gait at K = 2.8 and a light admittance-like command.
// Replay must run >= 20x real time at 1 kHz, so a cycle (sim + controller) has < 50 us; the sim's share
// should stay well under 25 us.
// Run: bench_sim_rig --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "design/sim/sim_rig.hpp"
#include "design/sim/test_fixtures.hpp"

namespace forcebot::sim {
namespace {

void BM_SimRigCycle(benchmark::State& state) {
  SimOptions o;
  o.time_scale = 2.8;
  o.plant = state.range(0) == 0 ? PlantPath::kLinearFromSimbody : PlantPath::kSimbodyPerSubstep;
  testing::SyntheticGait g;
  g.duration_s = 30.0;  // long enough that the user keeps walking for the whole benchmark
  SimRig rig(testing::PaperProfile(), testing::MakeSyntheticGait(g), o);
  std::string err;
  rig.Start(err);
  runtime::RigReadings r;
  runtime::RigCommands c;
  for (auto& a : c.axis) a = {0.0, true};
  long k = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(k++) * 0.001;
    rig.Read(t, r);
    for (int f = 0; f < 2; ++f) {
      c.axis[2 * f].velocity_mps = r.foot[f].force.fx_N / 60.0;
      c.axis[2 * f + 1].velocity_mps = rig.truth().foot[f].stance ? 0.0 : r.foot[f].force.fz_N / 60.0;
    }
    c.t_s = t;
    rig.Write(t, c);
    benchmark::DoNotOptimize(r);
  }
  state.counters["realtime_x"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.001,
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimRigCycle)->Arg(0)->Arg(1)->ArgName("simbody_per_substep");

}  // namespace
}  // namespace forcebot::sim

BENCHMARK_MAIN();
