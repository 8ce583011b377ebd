// Benchmark: producing the sizing report of the shipped subject01 trial (four time figures, two envelope
// figures, the OSMesa strip, report.html + report.md + PNGs written), excluding the sizing itself, which
// runs once before the timing. The budget: the report adds at most 2 s to `forcebot size`.
//   build/reports/pages/bench_sizing_report --benchmark_repetitions=7
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>

#include "reports/pages/sizing_report.hpp"

namespace {

namespace fs = std::filesystem;

const forcebot::sizing::SizeResult& Sizing() {
  static const forcebot::sizing::SizeResult r = [] {
    forcebot::sizing::SizeOptions o;
    const std::string root = FORCEBOT_SOURCE_DIR;
    o.trial.markers_path = root + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
    o.trial.grf_path = root + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
    o.profile_path = root + "/data/rig/forcebot.yaml";
    o.catalog_dir = root + "/data/catalog";
    return forcebot::sizing::RunSizing(o);
  }();
  return r;
}

void BM_SizingReport(benchmark::State& state) {
  const auto& r = Sizing();
  const std::string dir = (fs::temp_directory_path() / ("forcebot_bench_sizing_report_" + std::to_string(::getpid()))).string();
  for (auto _ : state) {
    const auto paths = forcebot::report_jobs::WriteSizingReport(r, dir);
    benchmark::DoNotOptimize(paths.data());
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}
BENCHMARK(BM_SizingReport)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(7)->ReportAggregatesOnly(true);

void BM_SizingReportNoRender(benchmark::State& state) {
  const auto& r = Sizing();
  const std::string dir = (fs::temp_directory_path() / ("forcebot_bench_sizing_report_nr_" + std::to_string(::getpid()))).string();
  forcebot::report_jobs::ReportOptions o;
  o.render = false;
  for (auto _ : state) {
    const auto paths = forcebot::report_jobs::WriteSizingReport(r, dir, o);
    benchmark::DoNotOptimize(paths.data());
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}
BENCHMARK(BM_SizingReportNoRender)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
