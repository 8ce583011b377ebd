// Benchmarks of report production: one typical figure (two stacked panels, 1200x640, two strides at
// 500 Hz), the envelope and heat-map figures, a four-frame render strip, and a sizing-like report
// (four figures, a strip, report.html + report.md written). The budget: a sizing report adds
// at most 2 s to `size`.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "reports/draw/plot.hpp"
#include "reports/pages/torque_speed_panel.hpp"
#include "reports/draw/render.hpp"
#include "reports/draw/report.hpp"

namespace rp = forcebot::reports;

namespace {

struct Series {
  std::vector<double> t, tau, w, x, z, fx, fz;
  std::vector<bool> stance;
};

Series MakeSeries() {
  Series s;
  for (int k = 0; k <= 1100; ++k) {
    const double t = 0.002 * k, ph = std::fmod(t, 1.1) / 1.1;
    s.t.push_back(t);
    s.stance.push_back(ph < 0.62);
    s.tau.push_back(ph < 0.62 ? 0.5 : 25 * std::sin((ph - 0.62) / 0.38 * 6.2832));
    s.w.push_back(ph < 0.62 ? -340 : -340 + 1780 * std::pow(std::sin((ph - 0.62) / 0.38 * 3.1416), 2));
    s.x.push_back(ph < 0.62 ? 0.25 - 0.5 * ph / 0.62 : -0.25 + 0.5 * (ph - 0.62) / 0.38);
    s.z.push_back(ph < 0.62 ? 0.1 : 0.1 + 0.14 * std::sin((ph - 0.62) / 0.38 * 3.1416));
    s.fx.push_back(ph < 0.62 ? -15 : 20 * std::cos((ph - 0.62) / 0.38 * 6.2832));
    s.fz.push_back(ph < 0.62 ? -40 : 10);
  }
  return s;
}

rp::Figure TimeFigure(const Series& s) {
  rp::Figure f;
  f.width_px = 1200;
  f.height_px = 640;
  f.title = "X axis at the gearbox output (3:1)";
  rp::Panel a;
  a.title = "torque";
  a.x = {"time", "s"};
  a.y = {"torque τ", "N·m"};
  a.bands = rp::BandsWhere(s.t, s.stance, "stance");
  a.lines.push_back({s.t, s.tau, "required torque"});
  a.limits = {{19.1, "rated 19.1 N·m"}, {-19.1, "rated −19.1 N·m"}, {57.3, "momentary 57.3 N·m"}};
  rp::Panel b = a;
  b.title = "speed";
  b.y = {"speed ω", "rpm"};
  b.lines = {{s.t, s.w, "required speed", rp::colours::kGreen}};
  b.limits = {{1667, "max 1667 rpm"}, {-1667, "max −1667 rpm"}};
  f.panels = {a, b};
  return f;
}

rp::Figure EnvelopeFigure(const Series& s) {
  rp::Figure f;
  f.width_px = 1200;
  f.height_px = 520;
  f.columns = 2;
  rp::TorqueSpeedEnvelope e{"motor x 3:1", 19.1, 1000, 1667, 57.3, 9.0, rp::kAuto, 36.0};
  f.panels = {rp::TorqueSpeedPanel(e, {{s.w, s.tau, "operating points"}}, "X"),
              rp::TorqueSpeedPanel(e, {{s.w, s.tau, "operating points"}}, "Z")};
  return f;
}

rp::Figure HeatFigure() {
  rp::HeatMap h;
  for (int i = 0; i <= 40; ++i) h.x.push_back(1 + 0.5 * i);
  for (int j = 0; j <= 40; ++j) h.y.push_back(j);
  for (double c : h.y) {
    for (double m : h.x) h.z.push_back(0.4 * std::log((c + 1) / (18 - 0.7 * m + 3 * std::sin(m / 3))));
  }
  h.value_name = "stability margin";
  h.value_unit = "-";
  h.bold_levels = {0.0};
  h.contour_levels = {-0.5, 0.5};
  rp::Panel p;
  p.x = {"m_{v}", "kg"};
  p.y = {"c_{v}", "N·s/m"};
  p.heat_map = h;
  rp::Figure f;
  f.width_px = 1200;
  f.height_px = 560;
  f.columns = 2;
  f.panels = {p, p};
  return f;
}

std::vector<rp::GantryScene> Scenes(const Series& s) {
  std::vector<rp::GantryScene> out;
  for (int i = 0; i < 4; ++i) {
    rp::GantryScene sc;
    sc.width_px = 580;
    sc.height_px = 360;
    sc.label = "frame " + std::to_string(i);
    const std::size_t k = static_cast<std::size_t>(i) * 130;
    sc.right.x_m = s.x[k];
    sc.right.z_m = s.z[k];
    sc.left.x_m = s.x[(k + 275) % s.x.size()];
    sc.left.z_m = s.z[(k + 275) % s.z.size()];
    sc.right.trace_x_m = s.x;
    sc.right.trace_z_m = s.z;
    out.push_back(sc);
  }
  return out;
}

void BM_TimeFigureRender(benchmark::State& state) {
  const Series s = MakeSeries();
  const rp::Figure f = TimeFigure(s);
  rp::Render(f);  // first call per thread loads the font
  for (auto _ : state) benchmark::DoNotOptimize(rp::Render(f));
}
BENCHMARK(BM_TimeFigureRender)->Unit(benchmark::kMillisecond);

void BM_TimeFigureSavePng(benchmark::State& state) {
  const Series s = MakeSeries();
  const rp::Figure f = TimeFigure(s);
  const std::string path = (std::filesystem::temp_directory_path() / "forcebot_bench_time.png").string();
  for (auto _ : state) rp::SavePng(f, path);
}
BENCHMARK(BM_TimeFigureSavePng)->Unit(benchmark::kMillisecond);

void BM_EnvelopeFigure(benchmark::State& state) {
  const rp::Figure f = EnvelopeFigure(MakeSeries());
  for (auto _ : state) benchmark::DoNotOptimize(rp::Render(f));
}
BENCHMARK(BM_EnvelopeFigure)->Unit(benchmark::kMillisecond);

void BM_HeatMapFigure(benchmark::State& state) {
  const rp::Figure f = HeatFigure();
  for (auto _ : state) benchmark::DoNotOptimize(rp::Render(f));
}
BENCHMARK(BM_HeatMapFigure)->Unit(benchmark::kMillisecond);

void BM_RenderStrip4(benchmark::State& state) {
  auto renderer = rp::MakeOffscreenRenderer();
  const auto scenes = Scenes(MakeSeries());
  for (auto _ : state) benchmark::DoNotOptimize(rp::RenderStrip(*renderer, scenes, 30, 8, 2));
}
BENCHMARK(BM_RenderStrip4)->Unit(benchmark::kMillisecond);

// What `size` would add: its figures, a strip, both pages and their PNGs, from a fresh renderer.
void BM_SizingLikeReport(benchmark::State& state) {
  const Series s = MakeSeries();
  const auto dir = std::filesystem::temp_directory_path() / "forcebot_bench_report";
  for (auto _ : state) {
    rp::Report r("sizing");
    r.Section("time").Plot(TimeFigure(s), "x_time.png", "X").Plot(TimeFigure(s), "z_time.png", "Z");
    r.Section("envelope").Plot(EnvelopeFigure(s), "envelope.png", "envelope");
    auto renderer = rp::MakeOffscreenRenderer();
    r.Section("renders").Picture(rp::RenderStrip(*renderer, Scenes(s), 30, 8, 2), "strip.png", "strip");
    r.Table("paper vs ours", {"quantity", "paper", "ours"}, {{"X torque [N·m]", "24.1", "27.0"}});
    std::filesystem::remove_all(dir);
    r.WriteHtml(dir.string());
    r.WriteMarkdown((dir / "report.md").string());
  }
}
BENCHMARK(BM_SizingLikeReport)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
