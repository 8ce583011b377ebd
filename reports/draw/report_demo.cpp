// report_demo: writes a sample report with every plot type and a render strip into a folder, from
// synthetic gait-like data (no solver), so the look of the report library can be checked by eye.
// Usage: report_demo OUT_DIR
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "reports/draw/plot.hpp"
#include "reports/pages/torque_speed_panel.hpp"
#include "reports/draw/progress.hpp"
#include "reports/draw/render.hpp"
#include "reports/draw/report.hpp"

namespace rp = forcebot::reports;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Gait {
  std::vector<double> t_s, x_m, z_m, vx_mps, vz_mps, fx_N, fz_N, tau_x_Nm, tau_z_Nm, w_x_rpm, w_z_rpm;
  std::vector<bool> stance;
};

// Two strides of a treadmill-frame foot path: stance slides back at 0.4 m/s on the ground (z = 0.10 m),
// swing lifts 0.14 m and returns forward. Forces and torques are shaped like the paper's figures.
Gait MakeGait() {
  Gait g;
  const double period = 1.1, stance_frac = 0.62, step = 0.5, ground = 0.10, lift = 0.14;
  const double dt = 0.002;
  for (double t = 0; t <= 2 * period + 1e-9; t += dt) {
    const double ph = std::fmod(t, period) / period;
    double x, z;
    const bool st = ph < stance_frac;
    if (st) {
      const double s = ph / stance_frac;
      x = step / 2 - step * s;
      z = ground;
    } else {
      // Swing velocity v_s + (v_peak - v_s)(1 - cos 2 pi s)/2 meets the stance velocity at both ends
      // and covers +step: v_peak = 2 step / T_sw - v_s.
      const double s = (ph - stance_frac) / (1 - stance_frac);
      const double t_sw = (1 - stance_frac) * period, v_s = -step / (stance_frac * period);
      const double v_peak = 2 * step / t_sw - v_s;
      x = -step / 2 + t_sw * (v_s * s + (v_peak - v_s) * 0.5 * (s - std::sin(2 * kPi * s) / (2 * kPi)));
      z = ground + lift * std::pow(std::sin(kPi * s), 2) * (1 - 0.3 * s);
    }
    g.t_s.push_back(t);
    g.x_m.push_back(x);
    g.z_m.push_back(z);
    g.stance.push_back(st);
  }
  const std::size_t n = g.t_s.size();
  g.vx_mps.resize(n);
  g.vz_mps.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
    g.vx_mps[k] = (g.x_m[b] - g.x_m[a]) / (g.t_s[b] - g.t_s[a]);
    g.vz_mps[k] = (g.z_m[b] - g.z_m[a]) / (g.t_s[b] - g.t_s[a]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
    const double ax = (g.vx_mps[b] - g.vx_mps[a]) / (g.t_s[b] - g.t_s[a]);
    const double az = (g.vz_mps[b] - g.vz_mps[a]) / (g.t_s[b] - g.t_s[a]);
    // 90 kg user load in stance, ramped over about 60 ms at the transitions (as the paper's sizing).
    double share = 0;
    int count = 0;
    for (std::size_t j = (k >= 15 ? k - 15 : 0); j <= std::min(n - 1, k + 15); ++j, ++count) share += g.stance[j] ? 1 : 0;
    const double load = 90 * 9.81 * share / count;
    g.fx_N.push_back(g.stance[k] ? -15.0 : 8.0 * ax / 10);
    g.fz_N.push_back(g.stance[k] ? -40.0 : 6.0 * az / 10 + 10);
    g.tau_x_Nm.push_back((44 * ax + 30 * g.vx_mps[k]) * 0.129 / (2 * kPi));
    g.tau_z_Nm.push_back((7 * (az + 9.81) + load) * 0.239 / (2 * kPi));
    g.w_x_rpm.push_back(g.vx_mps[k] / 0.129 * 60);
    g.w_z_rpm.push_back(g.vz_mps[k] / 0.239 * 60);
  }
  return g;
}

double Ms(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
}

// Torque and speed of one axis against time, gait phases shaded, the motor's limits drawn.
rp::Figure AxisFigure(const Gait& g, const std::string& axis, const std::vector<double>& tau,
                      const std::vector<double>& w, double ratio, double max_rpm) {
  rp::Figure f;
  f.width_px = 1200;
  f.height_px = 640;
  f.title = axis + " axis at the gearbox output (" + std::to_string(static_cast<int>(ratio)) + ":1)";
  rp::Panel tq;
  tq.title = "torque";
  tq.x = {"time", "s"};
  tq.y = {"torque τ", "N·m"};
  tq.bands = rp::BandsWhere(g.t_s, g.stance, "stance (right foot)");
  tq.lines.push_back({g.t_s, tau, "required torque", rp::colours::kBlue, 2.0});
  const double rated = ratio * 6.37, momentary = ratio * 19.1;
  tq.limits.push_back({rated, "rated " + rp::FormatValue(rated) + " N·m", rp::colours::kBlue});
  tq.limits.push_back({-rated, "rated −" + rp::FormatValue(rated) + " N·m", rp::colours::kBlue});
  tq.limits.push_back({momentary, "momentary " + rp::FormatValue(momentary) + " N·m", rp::colours::kVermillion});
  tq.limits.push_back({-momentary, "momentary −" + rp::FormatValue(momentary) + " N·m", rp::colours::kVermillion});
  rp::Panel sp;
  sp.title = "speed";
  sp.x = {"time", "s"};
  sp.y = {"speed ω", "rpm"};
  sp.bands = tq.bands;
  sp.lines.push_back({g.t_s, w, "required speed", rp::colours::kGreen, 2.0});
  sp.limits.push_back({max_rpm, "max " + rp::FormatValue(max_rpm) + " rpm", rp::colours::kVermillion});
  sp.limits.push_back({-max_rpm, "max −" + rp::FormatValue(max_rpm) + " rpm", rp::colours::kVermillion});
  f.panels = {tq, sp};
  return f;
}

rp::Figure EnvelopeFigure(const Gait& g) {
  rp::Figure f;
  f.width_px = 1200;
  f.height_px = 520;
  f.columns = 2;
  rp::TorqueSpeedEnvelope ex{"R88M-1L2K030T x 3:1", 3 * 6.37, 1000, 1667, 3 * 19.1, 3 * 3.0, rp::kAuto, 3 * 12.0};
  rp::TorqueSpeedEnvelope ez{"R88M-1L2K030T x 10:1", 10 * 6.37, 300, 500, 10 * 19.1, 10 * 3.0, rp::kAuto, 10 * 12.0};
  rp::OperatingPoints opx{g.w_x_rpm, g.tau_x_Nm, "operating points", rp::colours::kBlack};
  rp::OperatingPoints opz{g.w_z_rpm, g.tau_z_Nm, "operating points", rp::colours::kBlack};
  rp::Panel px = rp::TorqueSpeedPanel(ex, {opx}, "X: R88M-1L2K030T × 3:1");
  px.points.push_back({{1351}, {24.1}, "paper's simulated need", rp::colours::kVermillion, rp::Marker::kDiamond, 11});
  rp::Panel pz = rp::TorqueSpeedPanel(ez, {opz}, "Z: R88M-1L2K030T × 10:1");
  pz.points.push_back({{403}, {40.3}, "paper's simulated need", rp::colours::kVermillion, rp::Marker::kDiamond, 11});
  f.panels = {px, pz};
  return f;
}

rp::Figure GainFigure() {
  rp::HeatMap effort, margin;
  for (double m = 1; m <= 20.001; m += 0.5) effort.x.push_back(m);
  for (double c = 0; c <= 40.001; c += 1) effort.y.push_back(c);
  margin.x = effort.x;
  margin.y = effort.y;
  for (double c : effort.y) {
    for (double m : effort.x) {
      effort.z.push_back(20 + 2.0 * m + 0.8 * c + 30.0 / (m + 1));
      margin.z.push_back(0.4 * std::log((c + 1) / (18 - 0.7 * m + 3 * std::sin(m / 3))));
    }
  }
  effort.value_name = "effort (RMS force)";
  effort.value_unit = "N";
  effort.contour_levels = {30, 40, 50, 60};
  margin.value_name = "stability margin";
  margin.value_unit = "-";
  margin.bold_levels = {0.0};
  margin.bold_label = "stability boundary (margin = 0)";
  margin.contour_levels = {-0.5, 0.5};
  rp::Panel pe;
  pe.title = "effort";
  pe.x = {"virtual mass m_{v}", "kg"};
  pe.y = {"virtual damping c_{v}", "N·s/m"};
  pe.heat_map = effort;
  rp::PointSeries paper{{8}, {4}, "paper (8 kg, 4 N·s/m)", rp::colours::kOrange, rp::Marker::kDiamond, 12};
  rp::PointSeries fitted{{6.2}, {9.5}, "fitted (6.2 kg, 9.5 N·s/m)", rp::colours::kSkyBlue, rp::Marker::kCircle, 12};
  pe.points = {paper, fitted};
  pe.legend = rp::LegendPlace::kBelow;
  rp::Panel pm = pe;
  pm.title = "stability margin (positive: stable)";
  pm.heat_map = margin;
  rp::Figure f;
  f.width_px = 1200;
  f.height_px = 560;
  f.columns = 2;
  f.panels = {pe, pm};
  return f;
}

rp::Figure QuiverFigure(const Gait& g) {
  rp::Panel p;
  p.title = "flat ground, 0.4 m/s: interaction force along the platform path (right foot)";
  p.x = {"x (forward)", "m"};
  p.y = {"z (up)", "m"};
  p.equal_scale = true;
  const std::size_t n1 = g.t_s.size() / 2;  // one stride
  auto first = [n1](const std::vector<double>& v) { return std::vector<double>(v.begin(), v.begin() + n1); };
  p.lines.push_back({first(g.x_m), first(g.z_m), "platform path", rp::colours::kBlue, 2.0});
  rp::ArrowSeries a;
  a.x = first(g.x_m);
  a.y = first(g.z_m);
  a.u = first(g.fx_N);
  a.v = first(g.fz_N);
  a.length_per_unit = 0.001;
  a.stride = 12;
  a.label = "interaction force";
  a.key_value = 50;
  a.key_label = "50 N";
  p.arrows.push_back(a);
  rp::Figure f;
  f.width_px = 1200;
  f.height_px = 460;
  f.panels = {p};
  return f;
}

// Heel strike, mid-stance, toe-off, mid-swing of the right foot; the left foot half a cycle later.
// Traces: the last cycle of each platform's path.
std::vector<rp::GantryScene> StripScenes(const Gait& g) {
  const std::size_t n = g.t_s.size();
  const std::size_t per = n / 2;  // samples per gait cycle (two cycles were generated)
  auto scene_at = [&](std::size_t k, const std::string& label) {
    rp::GantryScene s;
    s.width_px = 580;
    s.height_px = 360;
    s.label = label;
    const std::size_t kl = (k + per / 2) % n;
    s.right.x_m = g.x_m[k];
    s.right.z_m = g.z_m[k];
    s.left.x_m = g.x_m[kl];
    s.left.z_m = g.z_m[kl];
    for (std::size_t j = 0; j < per; j += 4) {
      s.right.trace_x_m.push_back(g.x_m[(k + n - j) % n]);
      s.right.trace_z_m.push_back(g.z_m[(k + n - j) % n]);
      s.left.trace_x_m.push_back(g.x_m[(kl + n - j) % n]);
      s.left.trace_z_m.push_back(g.z_m[(kl + n - j) % n]);
    }
    return s;
  };
  const std::size_t toe_off = static_cast<std::size_t>(0.62 * per);
  return {scene_at(per, "heel strike (right)"), scene_at(per + toe_off / 2, "mid-stance"),
          scene_at(per + toe_off, "toe-off"), scene_at(per + (toe_off + per) / 2, "mid-swing")};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: report_demo OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const Gait g = MakeGait();
  const auto t_all = std::chrono::steady_clock::now();
  rp::Progress progress("report_demo", 8);

  rp::Report r("Sample sizing and replay report (synthetic data)");
  r.Warning("Every number on this page comes from synthetic gait-like data made by report_demo; "
            "it shows the report's layout, not the rig.");
  r.Section("Summary")
      .KeyValues("Run", {{"trial", "synthetic, 2 strides", "", "report_demo"},
                         {"walking speed", "0.40", "m/s", "fixed"},
                         {"user load", "90", "kg", "paper, section 2"},
                         {"moving mass X", "44", "kg", "implied by the paper's peak force", rp::Mark::kUnverified},
                         {"moving mass Z", "7", "kg", "implied by the paper's peak force", rp::Mark::kUnverified}})
      .Table("Requirements at the gearbox output: the paper's Table 1 beside ours",
             {"quantity", "paper", "ours", "motor limit", "status"},
             {{"X peak torque [N·m]", "24.1", "27.0", "19.1 rated, 57.3 momentary", {"momentary", rp::Mark::kWarning}},
              {"X peak speed [rpm]", "1351", "1443", "1667", {"within limits", rp::Mark::kGood}},
              {"Z peak torque [N·m]", "40.3", "36.0", "63.7 rated", {"within limits", rp::Mark::kGood}},
              {"Z peak speed [rpm]", "403", "221", "500", {"paper inconsistent", rp::Mark::kUnverified}}},
             "Ours: the synthetic path below. The paper's Z speed implies 1.6 m/s at 0.239 m/rev; its foot data "
             "peaks at 0.86 m/s.");
  progress.Advance();

  auto timed = [&](const rp::Figure& f, const std::string& file, const std::string& caption) {
    const auto t0 = std::chrono::steady_clock::now();
    r.Plot(f, file, caption);
    std::printf("%-14s %7.1f ms\n", file.c_str(), Ms(t0));
    progress.Advance();
  };
  r.Section("Torque and speed against time");
  timed(AxisFigure(g, "X", g.tau_x_Nm, g.w_x_rpm, 3, 1667), "x_time.png",
        "X axis over two strides; stance of the right foot shaded.");
  timed(AxisFigure(g, "Z", g.tau_z_Nm, g.w_z_rpm, 10, 500), "z_time.png",
        "Z axis over two strides; the 90 kg load is carried in stance.");
  r.Section("Operating points over the motor envelopes");
  timed(EnvelopeFigure(g), "envelope.png",
        "Every sample's |speed|, |torque| over the continuous and momentary regions of the candidate.");
  r.Section("Admittance gains");
  timed(GainFigure(), "gains.png", "Effort and stability margin over (m_v, c_v), fitted and paper gains marked.");
  r.Section("Replay");
  timed(QuiverFigure(g), "quiver.png", "Interaction force vectors along the platform path (1 mm per N).");
  {
    const auto t0 = std::chrono::steady_clock::now();
    auto renderer = rp::MakeOffscreenRenderer();
    const rp::Image strip = rp::RenderStrip(*renderer, StripScenes(g), 30, 8, 2);
    r.Picture(strip, "strip.png",
              "The rig at four moments of the right foot's cycle; traces: the last cycle of each platform "
              "(left blue, right vermillion). Renderer: " + renderer->Name() + ".");
    std::printf("%-14s %7.1f ms\n", "strip.png", Ms(t0));
    progress.Advance();
  }
  r.Section("Assumptions")
      .Bullets({"Sagittal plane only: rig x = lab x, rig z = lab y.",
                "Travel per output revolution: X 0.129 m, Z 0.239 m (implied by the paper's table).",
                "Moving masses are estimates (unverified) until the parts are weighed."})
      .Note("Rendering uses OSMesa, which upstream Mesa removed in 25.1; the renderer sits behind an interface.");
  const auto t0 = std::chrono::steady_clock::now();
  r.WriteHtml(out.string());
  r.WriteMarkdown((out / "report.md").string());
  progress.Advance();
  progress.Finish();
  std::printf("%-14s %7.1f ms\ntotal          %7.1f ms\n", "write", Ms(t0), Ms(t_all));
  return 0;
}
