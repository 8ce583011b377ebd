// Benchmark of the whole sizing job on the shipped subject01 trial (2.5 s): ingest, placement, load,
// Simbody inverse dynamics, the full catalog sweep on both axes, and writing every output file.
// Run: tools/bench bench_size   (target: <= 2 s for the whole command on this 2-core machine)
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include <fstream>

#include "design/size_run/population.hpp"
#include "design/size_run/size_job.hpp"

namespace {

forcebot::sizing::SizeOptions Subject01() {
  const std::string root = FORCEBOT_SOURCE_DIR;
  forcebot::sizing::SizeOptions o;
  o.trial.markers_path = root + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
  o.trial.grf_path = root + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
  o.profile_path = root + "/data/rig/forcebot.yaml";
  o.catalog_dir = root + "/data/catalog";
  o.out_dir = (std::filesystem::temp_directory_path() / "forcebot_bench_size").string();
  return o;
}

void BM_SizeJobSubject01(benchmark::State& state) {
  const auto o = Subject01();
  for (auto _ : state) {
    auto r = forcebot::sizing::RunSizing(o);
    benchmark::DoNotOptimize(r.passes);
  }
}
BENCHMARK(BM_SizeJobSubject01)->Unit(benchmark::kMillisecond);

void BM_SizeJobWithOutputsSubject01(benchmark::State& state) {
  const auto o = Subject01();
  for (auto _ : state) {
    auto r = forcebot::sizing::RunSizing(o);
    auto files = forcebot::sizing::WriteSizingOutputs(r);
    benchmark::DoNotOptimize(files.size());
  }
}
BENCHMARK(BM_SizeJobWithOutputsSubject01)->Unit(benchmark::kMillisecond);

// Population sizing (--manifest) of N trials at one design user, J cases at a time: the shipped trials
// in turn (subject01, Rajagopal, subject4, then again), each case sized and written. Wall time.
void BM_Population(benchmark::State& state) {
  const std::string root = FORCEBOT_SOURCE_DIR;
  const auto trials = static_cast<int>(state.range(0));
  const auto jobs = static_cast<int>(state.range(1));
  const auto dir = std::filesystem::temp_directory_path() / "forcebot_bench_population";
  std::filesystem::create_directories(dir);
  const std::string manifest = (dir / "m.yaml").string();
  {
    const char* files[3][3] = {
        {"opensim_gait2392_subject01/subject01_walk1.trc", "opensim_gait2392_subject01/subject01_walk1_grf.mot", "72.6"},
        {"opensim_rajagopal2016_walk/motion_capture_walk.trc", "opensim_rajagopal2016_walk/grf_walk.mot", "85.07"},
        {"addbiomech_subject4/walking1.trc", "addbiomech_subject4/walking1_grf.mot", "62.6"}};
    std::ofstream m(manifest);
    m << "population: {design_masses_kg: [90]}\ntrials:\n";
    for (int i = 0; i < trials; ++i) {
      const auto& f = files[i % 3];
      m << "  - {name: t" << i << ", markers: " << root << "/data/mocap/" << f[0] << ", grf: " << root
        << "/data/mocap/" << f[1] << ", subject_mass_kg: " << f[2] << ", subject_mass_source: SOURCE.md, treadmill: " << (i % 3 == 0 ? "true" : "false")
        << "}\n";
    }
  }
  forcebot::sizing::SizeOptions base = Subject01();
  base.out_dir = (dir / "out").string();
  const auto plan = forcebot::sizing::PlanPopulation(manifest, base, {}, -1);
  for (auto _ : state) {
    auto dirs = forcebot::sizing::RunPopulation(plan, jobs);
    benchmark::DoNotOptimize(dirs.size());
  }
}
BENCHMARK(BM_Population)
    ->ArgNames({"trials", "jobs"})
    ->Args({1, 1})
    ->Args({3, 1})
    ->Args({6, 1})
    ->Args({3, 2})
    ->Args({6, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
