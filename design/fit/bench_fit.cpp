// Benchmarks of the fitting: the plant fit of one axis from a 10 s, 1 kHz walking log (aim: under 2 s, so a fit
// is interactive beside a walking session),
// and, for scale, the admittance fit of one axis on the linear model (25 x 25 grid + refinement).
// Run: build-<you>/design/fit/bench_fit --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "control/profile/profile_io.hpp"
#include "design/fit/admittance_fit.hpp"
#include "design/fit/plant_id.hpp"
#include "design/fit/synthetic_log.hpp"

namespace {

using namespace forcebot;

void BM_PlantFitOneAxis10s(benchmark::State& state) {
  fit::testing::SyntheticLogOptions o;
  o.duration_s = 10.0;
  o.plant[0] = {0.97, 0.0062, 0.0034};
  const auto rows = fit::testing::MakeSyntheticLog(o);
  std::vector<double> u, y;
  for (const auto& r : rows) {
    u.push_back(r.r.vx_cmd_mps);
    y.push_back(r.r.vx_mps);
  }
  bool ok = true;
  for (auto _ : state) {
    const fit::PlantFit f = fit::FitPlant(u, y, {}, o.dt_s, {}, "r_x");
    ok = ok && f.identifiable;
    benchmark::DoNotOptimize(f.model.tau_s);
  }
  if (!ok) state.SkipWithError("not identified");
  state.counters["samples"] = static_cast<double>(u.size());
}
BENCHMARK(BM_PlantFitOneAxis10s)->Unit(benchmark::kMillisecond);

void BM_AdmittanceFitOneAxis(benchmark::State& state) {
  const profile::RigProfile p =
      profile::LoadProfileOrThrow(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
  for (auto _ : state) {
    const fit::AxisAdmittanceFit f = fit::FitAdmittanceAxis(p, 'x', fit::AdmittanceFitOptions{});
    benchmark::DoNotOptimize(f.fitted.mass_kg);
  }
}
BENCHMARK(BM_AdmittanceFitOneAxis)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
