// The replay report page: the closed-loop replay's log, truth and metrics drawn and tabulated with reports/draw/.
#include "reports/pages/replay_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/core/supervisor.hpp"
#include "design/replay/paper_validation.hpp"
#include "design/replay/tracking_delay.hpp"
#include "design/sim/virtual_user.hpp"

namespace forcebot::report_jobs {

namespace rp = forcebot::reports;
namespace rj = forcebot::replay;
using rj::DelayEstimate;

namespace {

// The targets: the paper's section 6 measurements (phase, swing force, tracking, delay), and this project's own
// aims for what the paper does not measure, each said in words in the "source / note" column.
constexpr double kPhaseAgreementMin = 0.95;
constexpr double kSwingForceP95Max_N = 40.0;
constexpr double kSwingForcePeakMax_N = 60.0;
constexpr double kTrackingP95Max_mps = 0.1;
constexpr double kSpeedWithin = 0.10;       // dynamic speed: steady estimate within 10 % of the truth
constexpr double kTravelWithin = 0.10;      // travel within 10 %
constexpr double kStepErrorMax_m = 0.005;   // each step's commanded height within 5 mm
constexpr double kRealtimeFactorMin = 20.0; // replay >= 20x real time: a design study of many trials stays interactive
constexpr double kPaperDelayMax_ms = 20.0;  // the paper's velocity-profile delay, 6-20 ms outside transitions


std::string V(double v, int significant = 3) { return rp::FormatValue(v, significant); }

const char* FootName(int foot) { return foot == 0 ? "right" : "left"; }

void CheckFoot(const rj::ReplayResult& r, int foot) {
  if (foot != 0 && foot != 1) throw InputError("replay report: foot " + std::to_string(foot) + " (expected 0 or 1)");
  if (r.rows.empty()) throw InputError("replay report: the run has no log rows");
}

double PeriodOf(const rj::ReplayResult& r) {
  if (r.rows.size() >= 2) return (r.rows.back().t_s - r.rows.front().t_s) / static_cast<double>(r.rows.size() - 1);
  return r.profile.control.period_s;
}

std::size_t Samples(const rj::ReplayResult& r, double seconds) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(seconds / PeriodOf(r))));
}

// Index ranges of whole gait cycles (heel strike to heel strike) of a stance flag series.
std::vector<std::pair<std::size_t, std::size_t>> WholeCycles(const std::vector<bool>& stance) {
  std::vector<std::size_t> strikes;
  for (std::size_t i = 1; i < stance.size(); ++i)
    if (stance[i] && !stance[i - 1]) strikes.push_back(i);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t k = 1; k < strikes.size(); ++k) out.emplace_back(strikes[k - 1], strikes[k]);
  return out;
}

std::vector<double> Abs(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = std::abs(a[i] - b[i]);
  return out;
}

double MaxAbs(const std::vector<double>& v, const std::vector<bool>* where = nullptr, bool value = true) {
  double m = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!where || (*where)[i] == value) m = std::max(m, std::abs(v[i]));
  return m;
}

std::vector<rp::Band> StanceBands(const FootLog& f) {
  return rp::BandsWhere(f.t_s, f.stance, std::string("stance (controller)"));
}

}  // namespace

FootLog FootOf(const rj::ReplayResult& r, int foot) {
  CheckFoot(r, foot);
  FootLog f;
  const std::size_t n = r.rows.size();
  for (auto* v : {&f.t_s, &f.fx_N, &f.fz_N, &f.x_m, &f.z_m, &f.vx_mps, &f.vz_mps, &f.vx_cmd_mps, &f.vz_cmd_mps})
    v->reserve(n);
  for (const auto& row : r.rows) {
    const runtime::RigLogFoot& l = foot == 0 ? row.r : row.l;
    f.t_s.push_back(row.t_s);
    f.fx_N.push_back(l.fx_N);
    f.fz_N.push_back(l.fz_N);
    f.x_m.push_back(l.x_m);
    f.z_m.push_back(l.z_m);
    f.vx_mps.push_back(l.vx_mps);
    f.vz_mps.push_back(l.vz_mps);
    f.vx_cmd_mps.push_back(l.vx_cmd_mps);
    f.vz_cmd_mps.push_back(l.vz_cmd_mps);
    f.stance.push_back(l.phase == 1);
  }
  const auto& truth = r.true_stance[static_cast<std::size_t>(foot)];
  f.true_stance.assign(truth.begin(), truth.end());
  if (f.true_stance.size() != n) f.true_stance = f.stance;  // no truth recorded: the controller's phase
  return f;
}

TrackingDelay EstimateTrackingDelay(const rj::ReplayResult& r, int foot, double max_lag_s) {
  const FootLog f = FootOf(r, foot);
  std::vector<bool> swing(f.stance.size());
  for (std::size_t i = 0; i < swing.size(); ++i) swing[i] = !f.stance[i];
  const double window_s = r.options.transition_window_s > 0 ? r.options.transition_window_s : 0.05;
  const auto segments = rj::SegmentsAwayFromChanges(swing, Samples(r, window_s));
  const double dt = PeriodOf(r);
  return {rj::EstimateDelay(f.vx_cmd_mps, f.vx_mps, segments, dt, max_lag_s),
          rj::EstimateDelay(f.vz_cmd_mps, f.vz_mps, segments, dt, max_lag_s)};
}

namespace {

// The metrics table's rows in the making: judged ones carry a target and whether the run meets it.
struct MetricRows {
  std::vector<MetricRow> rows;
  void AddJudged(const std::string& name, const std::string& value, const std::string& target,
                 const std::string& source, bool good) {
    rows.push_back({name, value, target, source, true, good});
  }
  void AddInfo(const std::string& name, const std::string& value, const std::string& source) {
    rows.push_back({name, value, "", source, false, false});
  }
};

void AddGaitRows(MetricRows& t, const rj::ReplayMetrics& m) {
  const double pa = m.phase_agreement;
  t.AddJudged("phase agreement (both feet, against the GRF truth)", V(pa, 4), AtLeast(kPhaseAgreementMin),
              "our aim: the controller's stance/swing agrees with the force-plate truth 95 % of the time",
              pa >= kPhaseAgreementMin);
  t.AddInfo("heel-strike latency, median / max", V(m.heel_strike_latency_ms_median) + " / " +
                                                      V(m.heel_strike_latency_ms_max) + " ms",
            "true heel strike to the controller's stance");
  const auto missed = static_cast<double>(m.heel_strikes_missed);
  const auto strikes = static_cast<double>(m.heel_strikes_true);
  t.AddJudged("heel strikes missed", Count(missed) + " of " + Count(strikes), "0", "", missed == 0);
}

void AddSwingRows(MetricRows& t, const rj::ReplayMetrics& m) {
  for (const char* axis : {"x", "z"}) {
    const bool x = axis[0] == 'x';
    const double p95 = x ? m.swing_force_p95_N.x : m.swing_force_p95_N.z;
    const double peak = x ? m.swing_force_peak_N.x : m.swing_force_peak_N.z;
    t.AddJudged(std::string("swing force p95 |f_") + axis + "|", WithUnit(p95, "N"), AtMost(kSwingForceP95Max_N, "N"),
                "paper: mostly within 40 N", p95 <= kSwingForceP95Max_N);
    t.AddJudged(std::string("swing force peak |f_") + axis + "|", WithUnit(peak, "N"),
                AtMost(kSwingForcePeakMax_N, "N"), "paper: transient peak 60 N", peak <= kSwingForcePeakMax_N);
  }
  const double track = m.swing_tracking_error_p95_mps;
  t.AddJudged("swing tracking error p95 (outside ±" + Fmt("%.0f", 1e3 * m.transition_window_s) + " ms of transitions)",
              WithUnit(track, "m/s"), AtMost(kTrackingP95Max_mps, "m/s"), "paper: within 100 mm/s",
              track <= kTrackingP95Max_mps);
  t.AddInfo("transition tracking error peak", WithUnit(m.transition_tracking_error_peak_mps, "m/s"),
            "paper: spikes at the transitions");
}

void AddDelayRows(MetricRows& t, const rj::ReplayResult& r) {
  for (int foot = 0; foot < 2; ++foot) {
    const TrackingDelay d = EstimateTrackingDelay(r, foot);
    for (const auto& [axis, e] : {std::pair<const char*, const DelayEstimate*>{"x", &d.x}, {"z", &d.z}}) {
      const std::string name = std::string("velocity delay ") + axis + ", " + FootName(foot) + " foot (cross-correlation)";
      if (e->segments == 0) {
        t.AddInfo(name, "—", "no swing long enough to measure");
        continue;
      }
      t.AddJudged(name, WithUnit(e->pooled_ms, "ms", 2) + " (per swing " + V(e->min_ms, 2) + "–" + V(e->max_ms, 2) + ")",
                  AtMost(kPaperDelayMax_ms, "ms"), "paper: 6–20 ms", e->pooled_ms <= kPaperDelayMax_ms);
    }
  }
}

void AddSpeedAndTravelRows(MetricRows& t, const rj::ReplayResult& r) {
  const rj::ReplayMetrics& m = r.metrics;
  const double v_true = m.walk_speed_true_mps, v_est = m.walk_speed_est_mps;
  const bool speed_ok = std::abs(v_est - v_true) <= kSpeedWithin * std::abs(v_true);
  if (r.speed_mode == "dynamic")
    t.AddJudged("walking speed, steady estimate vs truth", WithUnit(v_est, "m/s") + " vs " + WithUnit(v_true, "m/s"),
                "within 10 %", "our aim: the estimated walking speed within 10 % of the walker's", speed_ok);
  else
    t.AddInfo("walking speed, commanded vs truth", WithUnit(v_est, "m/s") + " vs " + WithUnit(v_true, "m/s"),
              "fixed speed: the command");
  const double tx = m.travel_x_m, tx_true = m.travel_true_x_m;
  t.AddJudged("travel x vs truth", WithUnit(tx, "m") + " vs " + WithUnit(tx_true, "m"), "within 10 %",
              "our aim: the VR travel within 10 % of the distance walked",
              std::abs(tx - tx_true) <= kTravelWithin * std::abs(tx_true));
  const double tz = m.travel_z_m;
  if (r.options.terrain.kind == "slope") {
    const double expect = std::tan(r.options.terrain.slope_deg * 3.14159265358979323846 / 180.0) * tx;
    t.AddJudged("travel z vs slope × travel x", WithUnit(tz, "m") + " vs " + WithUnit(expect, "m"), "within 10 %",
                "our aim: the climb within 10 % of what the slope implies",
                std::abs(tz - expect) <= kTravelWithin * std::abs(expect));
  } else {
    t.AddInfo("travel z", WithUnit(tz, "m"), "truth " + WithUnit(m.travel_true_z_m, "m"));
    const double step_err = m.step_height_error_max_m;
    t.AddJudged("step height error, worst step", WithUnit(1e3 * step_err, "mm"), AtMost(1e3 * kStepErrorMax_m, "mm"),
                "our aim: each mid-stance platform height within 5 mm of the commanded ground",
                step_err <= kStepErrorMax_m);
  }
}

void AddSafetyAndLoopRows(MetricRows& t, const rj::ReplayResult& r) {
  const rj::ReplayMetrics& m = r.metrics;
  const auto lv = static_cast<double>(m.limit_violations);
  const auto stops = static_cast<double>(m.safe_stops);
  t.AddJudged("limit violations (cycles beyond travel)", Count(lv), "0", "the workspace: paper sec 2.1", lv == 0);
  const double fault = static_cast<int>(m.first_fault);
  const std::string fault_name = control::FaultName(m.first_fault);
  t.AddJudged("first fault in the log", Count(fault) + " " + fault_name, "0 none", "supervisor (latched)", fault == 0);
  t.AddJudged("safe stops", Count(stops) + (stops > 0 ? " (" + fault_name + ")" : ""), "0", "", stops == 0);
  const double rtf = r.loop.realtime_factor;
  if (r.options.realtime) {
    const auto overruns = static_cast<double>(r.loop.overruns);
    t.AddJudged("overruns", Count(overruns), "0", "real-time loop", overruns == 0);
  } else {
    t.AddJudged("real-time factor", Fmt("%.0f", rtf) + "×", AtLeast(kRealtimeFactorMin) + "×",
                "our aim: a replay 20× faster than real time", rtf >= kRealtimeFactorMin);
  }
  t.AddInfo("control step time, median / p99", V(r.loop.step_median_us) + " / " + V(r.loop.step_p99_us) + " µs", "");
  if (r.options.realtime)
    t.AddInfo("wake-up latency, median / p99 / p99.9 / max",
              V(r.loop.wakeup_median_us) + " / " + V(r.loop.wakeup_p99_us) + " / " + V(r.loop.wakeup_p999_us) + " / " +
                  V(r.loop.wakeup_max_us) + " µs",
              "how late each cycle woke after its deadline");
  t.AddInfo("cycles", Count(static_cast<double>(r.loop.cycles)), "");
}

}  // namespace

std::vector<MetricRow> ReplayMetricRows(const rj::ReplayResult& r) {
  MetricRows t;
  AddGaitRows(t, r.metrics);
  AddSwingRows(t, r.metrics);
  AddDelayRows(t, r);
  AddSpeedAndTravelRows(t, r);
  AddSafetyAndLoopRows(t, r);
  return t.rows;
}

rp::Figure ReplayTrackingFigure(const rj::ReplayResult& r, int foot, const ReportOptions& o) {
  const FootLog f = FootOf(r, foot);
  const auto bands = StanceBands(f);
  rp::Figure fig;
  fig.width_px = o.figure_width_px;
  fig.height_px = 980;
  fig.title = std::string("Velocity tracking, ") + FootName(foot) + " foot: target (the command) and actual";
  const auto vel_panel = [&](const char* axis, const std::vector<double>& cmd, const std::vector<double>& act) {
    rp::Panel p;
    p.title = std::string(axis) + " axis";
    p.x = {"time", "s"};
    p.y = {std::string("velocity v_{") + axis + "}", "m/s"};
    p.bands = bands;
    p.lines.push_back({f.t_s, cmd, "target (command)", rp::colours::kBlue, 2.2});
    p.lines.push_back({f.t_s, act, "actual (measured)", rp::colours::kVermillion, 1.4});
    p.legend = rp::LegendPlace::kRight;
    return p;
  };
  rp::Panel err;
  err.title = "tracking error |target − actual|";
  err.x = {"time", "s"};
  err.y = {"error", "m/s"};
  err.bands = bands;
  err.lines.push_back({f.t_s, Abs(f.vx_cmd_mps, f.vx_mps), "x axis", rp::colours::kBlue, 1.6});
  err.lines.push_back({f.t_s, Abs(f.vz_cmd_mps, f.vz_mps), "z axis", rp::colours::kGreen, 1.6});
  err.limits.push_back({kTrackingP95Max_mps, "100 mm/s", rp::colours::kVermillion});
  err.legend = rp::LegendPlace::kRight;
  fig.panels = {vel_panel("x", f.vx_cmd_mps, f.vx_mps), vel_panel("z", f.vz_cmd_mps, f.vz_mps), err};
  return fig;
}

rp::Figure ReplayForcePathFigure(const rj::ReplayResult& r, int foot, const ReportOptions& o) {
  const FootLog f = FootOf(r, foot);
  auto cycles = WholeCycles(f.stance);
  if (cycles.size() > 3) cycles.erase(cycles.begin(), cycles.end() - 3);
  if (cycles.empty()) cycles.emplace_back(0, f.t_s.size());
  rp::Panel p;
  const auto& terrain = r.options.terrain;
  std::string what = terrain.kind == "slope" ? "slope " + V(terrain.slope_deg) + "°" : terrain.kind;
  p.title = std::string(FootName(foot)) + " foot, " + what + " terrain, " + r.speed_mode + " speed " +
            V(r.speed_cmd_mps) + " m/s";
  p.x = {"x (forward)", "m"};
  p.y = {"z (up)", "m"};
  p.equal_scale = true;
  const std::size_t swing_stride = Samples(r, 0.03), stance_stride = Samples(r, 0.08);
  rp::ArrowSeries swing, stance;
  swing.length_per_unit = 0.002;
  swing.label = "interaction force in swing (2 mm per N)";
  swing.key_value = 50;
  swing.key_label = "50 N";
  swing.colour = rp::colours::kOrange;
  stance.length_per_unit = 0.0002;
  stance.label = "in stance (0.2 mm per N)";
  stance.key_value = 500;
  stance.key_label = "500 N";
  stance.colour = rp::colours::kGrey;
  stance.width_px = 1.5;
  rp::PointSeries strikes{{}, {}, "heel strike", rp::colours::kBlack, rp::Marker::kTriangle, 9};
  rp::PointSeries offs{{}, {}, "toe-off", rp::colours::kBlack, rp::Marker::kSquare, 8, false};
  std::size_t k = 0;
  for (const auto& [b, e] : cycles) {
    rp::LineSeries path;
    path.x.assign(f.x_m.begin() + static_cast<std::ptrdiff_t>(b), f.x_m.begin() + static_cast<std::ptrdiff_t>(e));
    path.y.assign(f.z_m.begin() + static_cast<std::ptrdiff_t>(b), f.z_m.begin() + static_cast<std::ptrdiff_t>(e));
    char label[80];
    std::snprintf(label, sizeof label, "step %zu, %.2f–%.2f s", k + 1, f.t_s[b], f.t_s[e - 1]);
    path.label = label;
    path.colour = rp::SeriesColour(k == 0 ? 0 : k == 1 ? 2 : 4);  // blue, green, purple: not the arrows' colours
    path.width_px = 2.0;
    p.lines.push_back(path);
    for (std::size_t i = b; i < e; ++i) {
      const bool st = f.stance[i];
      if (i > b && st && !f.stance[i - 1]) {
        strikes.x.push_back(f.x_m[i]);
        strikes.y.push_back(f.z_m[i]);
      }
      if (i > b && !st && f.stance[i - 1]) {
        offs.x.push_back(f.x_m[i]);
        offs.y.push_back(f.z_m[i]);
      }
      rp::ArrowSeries& a = st ? stance : swing;
      if ((i - b) % (st ? stance_stride : swing_stride) != 0) continue;
      a.x.push_back(f.x_m[i]);
      a.y.push_back(f.z_m[i]);
      a.u.push_back(f.fx_N[i]);
      a.v.push_back(f.fz_N[i]);
    }
    strikes.x.push_back(f.x_m[b]);
    strikes.y.push_back(f.z_m[b]);
    ++k;
  }
  if (!swing.x.empty()) p.arrows.push_back(swing);
  if (!stance.x.empty()) p.arrows.push_back(stance);
  p.points = {strikes, offs};
  p.legend = rp::LegendPlace::kRight;
  rp::Figure fig;
  fig.width_px = o.figure_width_px;
  fig.height_px = 620;
  fig.title = "Interaction force along the platform path (rig frame)";
  fig.panels = {p};
  return fig;
}

rp::Figure ReplayAxesFigure(const rj::ReplayResult& r, int foot, const ReportOptions& o) {
  const FootLog f = FootOf(r, foot);
  const auto bands = StanceBands(f);
  std::vector<bool> swing_truth(f.true_stance.size());
  for (std::size_t i = 0; i < swing_truth.size(); ++i) swing_truth[i] = !f.true_stance[i];
  rp::Figure fig;
  fig.width_px = o.figure_width_px;
  fig.height_px = 940;
  fig.columns = 2;
  fig.title = std::string("Force, velocity and position per axis, ") + FootName(foot) + " foot";
  std::vector<rp::Panel> panels;
  struct AxisData {
    const char* name;
    const std::vector<double>*force, *vel, *pos;
  };
  const AxisData axes[] = {{"x", &f.fx_N, &f.vx_mps, &f.x_m}, {"z", &f.fz_N, &f.vz_mps, &f.z_m}};
  rp::Panel force[2], vel[2], pos[2];
  for (int a = 0; a < 2; ++a) {
    const AxisData& d = axes[a];
    // The y range shows the swing forces (what the user must push); stance forces (the user's weight on Z)
    // run off the scale.
    const double swing_peak = MaxAbs(*d.force, &swing_truth, true);
    const double range = std::max(80.0, 1.25 * std::max(swing_peak, kSwingForcePeakMax_N));
    force[a].title = std::string(d.name) + " axis: interaction force";
    force[a].x = {"time", "s"};
    force[a].y = {std::string("force f_{") + d.name + "}", "N", -range, range};
    force[a].bands = bands;
    force[a].lines.push_back({f.t_s, *d.force, "", rp::colours::kOrange, 1.5});
    force[a].limits = {{kSwingForceP95Max_N, "40 N", rp::colours::kGrey, rp::Dash::kDotted},
                       {-kSwingForceP95Max_N, "", rp::colours::kGrey, rp::Dash::kDotted},
                       {kSwingForcePeakMax_N, "60 N", rp::colours::kVermillion},
                       {-kSwingForcePeakMax_N, "", rp::colours::kVermillion}};
    force[a].legend = rp::LegendPlace::kNone;
    vel[a].title = std::string(d.name) + " axis: platform velocity";
    vel[a].x = {"time", "s"};
    vel[a].y = {std::string("velocity v_{") + d.name + "}", "m/s"};
    vel[a].bands = bands;
    vel[a].lines.push_back({f.t_s, *d.vel, "", rp::colours::kBlue, 1.5});
    vel[a].legend = rp::LegendPlace::kNone;
    pos[a].title = std::string(d.name) + " axis: platform position";
    pos[a].x = {"time", "s"};
    pos[a].y = {std::string("position ") + d.name, "m"};
    pos[a].bands = bands;
    pos[a].lines.push_back({f.t_s, *d.pos, "", rp::colours::kBlack, 1.5});
    pos[a].legend = rp::LegendPlace::kNone;
  }
  fig.panels = {force[0], force[1], vel[0], vel[1], pos[0], pos[1]};
  ThinLimitLabels(fig);
  return fig;
}

rp::Figure ReplaySpeedFigure(const rj::ReplayResult& r, const ReportOptions& o) {
  const FootLog right = FootOf(r, 0), left = FootOf(r, 1);
  const std::size_t n = r.rows.size();
  std::vector<double> est(n), neg_r(n), neg_l(n), tx(n), tz(n), tx_true(n);
  const double v_true = r.metrics.walk_speed_true_mps;
  const double t0 = r.rows.front().t_s;
  for (std::size_t i = 0; i < n; ++i) {
    est[i] = r.rows[i].walk_speed_mps;
    neg_r[i] = right.stance[i] ? -right.vx_mps[i] : std::nan("");
    neg_l[i] = left.stance[i] ? -left.vx_mps[i] : std::nan("");
    tx[i] = r.rows[i].travel_x_m;
    tz[i] = r.rows[i].travel_z_m;
    tx_true[i] = v_true * (r.rows[i].t_s - t0);
  }
  rp::Panel sp;
  sp.title = "walking speed (controller) against the platforms in stance (−v_{x})";
  sp.x = {"time", "s"};
  sp.y = {"speed", "m/s"};
  sp.lines.push_back({right.t_s, est, "walking speed (controller)", rp::colours::kBlack, 3.0});
  sp.lines.push_back({right.t_s, neg_r, "−v_{x}, right platform in stance", rp::colours::kVermillion, 1.4});
  sp.lines.push_back({right.t_s, neg_l, "−v_{x}, left platform in stance", rp::colours::kSkyBlue, 1.4});
  sp.limits.push_back({v_true, "truth " + V(v_true) + " m/s", rp::colours::kGreen, rp::Dash::kDashed, 2.0});
  const double cap = r.profile.safety.max_walking_speed_mps;
  sp.limits.push_back({cap, "cap " + V(cap) + " m/s", rp::colours::kVermillion, rp::Dash::kDotted});
  sp.legend = rp::LegendPlace::kRight;
  rp::Panel tr;
  tr.title = "travel d_{x}: the controller's integral against the truth";
  tr.x = {"time", "s"};
  tr.y = {"travel d_{x}", "m"};
  tr.lines.push_back({right.t_s, tx, "d_{x} (controller)", rp::colours::kBlack, 3.0});
  tr.lines.push_back({right.t_s, tx_true, "truth (true speed × time)", rp::colours::kGreen, 2.0, rp::Dash::kDashed});
  tr.legend = rp::LegendPlace::kRight;
  rp::Panel tzp;
  tzp.title = "travel d_{z}";
  tzp.x = {"time", "s"};
  tzp.y = {"travel d_{z}", "m"};
  tzp.lines.push_back({right.t_s, tz, "d_{z} (controller)", rp::colours::kBlack, 2.0});
  if (r.options.terrain.kind == "slope") {
    std::vector<double> expect(n);
    const double m = std::tan(r.options.terrain.slope_deg * 3.14159265358979323846 / 180.0);
    for (std::size_t i = 0; i < n; ++i) expect[i] = m * tx[i];
    tzp.lines.push_back({right.t_s, expect, "slope × d_{x}", rp::colours::kGreen, 2.0, rp::Dash::kDashed});
  }
  tzp.legend = rp::LegendPlace::kRight;
  // A flat run's d_z is 0 throughout: keep at least 0.1 m of range so the ticks stay readable.
  {
    double lo = 0, hi = 0;
    for (const auto& l : tzp.lines)
      for (double v : l.y) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    if (hi - lo < 0.1) {
      const double mid = 0.5 * (lo + hi);
      tzp.y.min = mid - 0.05;
      tzp.y.max = mid + 0.05;
    }
  }
  rp::Figure fig;
  fig.width_px = o.figure_width_px;
  fig.height_px = 860;
  fig.title = "Walking speed and travel (" + r.speed_mode + " speed)";
  fig.panels = {sp, tr, tzp};
  ThinLimitLabels(fig);
  return fig;
}

rp::Figure ReplayFaultFigure(const rj::ReplayResult& r, const ReportOptions& o) {
  const std::size_t n = r.rows.size();
  std::vector<double> t(n), mode(n), fault(n);
  std::vector<int> codes = {0};
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = r.rows[i].t_s;
    mode[i] = i < r.mode.size() ? r.mode[i] : std::nan("");
    fault[i] = r.rows[i].fault;
    if (std::find(codes.begin(), codes.end(), r.rows[i].fault) == codes.end()) codes.push_back(r.rows[i].fault);
  }
  rp::Panel pm;
  pm.title = "supervisor mode";
  pm.x = {"time", "s"};
  pm.y = {"mode", "-", -0.4, 3.4};
  for (int k = 0; k <= 3; ++k)
    pm.limits.push_back({static_cast<double>(k), control::ModeName(static_cast<control::SupervisorMode>(k)),
                         rp::colours::kGrey, rp::Dash::kDotted, 1.0});
  pm.lines.push_back({t, mode, "", rp::colours::kBlue, 2.5});
  pm.legend = rp::LegendPlace::kNone;
  pm.grid = false;
  rp::Panel pf;
  pf.title = "fault code (0 = none; latched until reset)";
  pf.x = {"time", "s"};
  const int top = *std::max_element(codes.begin(), codes.end());
  pf.y = {"fault code", "-", -0.4, std::max(1.4, top + 0.4)};
  std::sort(codes.begin(), codes.end());
  for (int c : codes)
    pf.limits.push_back({static_cast<double>(c), std::to_string(c) + " " + control::FaultName(static_cast<control::FaultCode>(c)),
                         rp::colours::kGrey, rp::Dash::kDotted, 1.0});
  pf.lines.push_back({t, fault, "", rp::colours::kVermillion, 2.5});
  pf.legend = rp::LegendPlace::kNone;
  pf.grid = false;
  rp::Figure fig;
  fig.width_px = o.figure_width_px;
  fig.height_px = 520;
  fig.title = "Fault timeline";
  fig.panels = {pm, pf};
  return fig;
}

namespace {

std::string JsonText(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return ShortNumber(v.get<double>());
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + JsonText(e);
    return "[" + s + "]";
  }
  return v.dump();
}

// "leg_stiffness_N_per_m" -> ("leg stiffness", "N/m"): the unit in the key written out.
std::pair<std::string, std::string> KeyAndUnit(const std::string& key) {
  const std::pair<const char*, const char*> units[] = {
      {"_N_per_m", "N/m"}, {"_Ns_per_m", "N·s/m"}, {"_kg", "kg"}, {"_mps", "m/s"}, {"_m", "m"}, {"_s", "s"}, {"_N", "N"}};
  std::string name = key, unit;
  for (const auto& [suffix, u] : units) {
    const std::string sfx = suffix;
    if (name.size() > sfx.size() && name.compare(name.size() - sfx.size(), sfx.size(), sfx) == 0) {
      name.resize(name.size() - sfx.size());
      unit = u;
      break;
    }
  }
  std::replace(name.begin(), name.end(), '_', ' ');
  return {name, unit};
}

// The supervisor's mode and fault transitions (time, mode, fault), at most max_rows.
std::vector<std::vector<rp::Cell>> Transitions(const rj::ReplayResult& r, std::size_t max_rows, std::size_t& total) {
  std::vector<std::vector<rp::Cell>> rows;
  total = 0;
  int last_mode = -1, last_fault = -1;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const int mode = i < r.mode.size() ? r.mode[i] : -1;
    const int fault = r.rows[i].fault;
    if (mode == last_mode && fault == last_fault) continue;
    ++total;
    if (rows.size() < max_rows) {
      rows.push_back({Fmt("%.3f s", r.rows[i].t_s),
                      mode < 0 ? "—" : control::ModeName(static_cast<control::SupervisorMode>(mode)),
                      rp::Cell(std::to_string(fault) + " " + control::FaultName(static_cast<control::FaultCode>(fault)),
                               fault == 0 ? rp::Mark::kNone : rp::Mark::kBad)});
    }
    last_mode = mode;
    last_fault = fault;
  }
  return rows;
}

std::string ReplayTitle(const rj::ReplayResult& r) {
  return std::string(r.options.realtime ? "Real-time sim rig run: " : "Closed-loop replay: ") + r.trial_name + ", " +
         r.options.terrain.kind + " terrain, " +
         (r.options.bed == "scaled" ? sim::GaitScalingSummary(r.gait_scaling)
                                    : "stretched bed, time scale " + V(r.options.time_scale));
}

void AddMissedTargetsWarning(rp::Report& rep, const std::vector<MetricRow>& rows) {
  std::size_t bad = 0;
  for (const auto& row : rows) bad += row.judged && !row.good;
  if (bad > 0)
    rep.Warning(std::to_string(bad) + " figure(s) miss their target: see the metrics table (marked “over limit”).");
}

void AddSummary(rp::Report& rep, const rj::ReplayResult& r) {
  const auto& ax = r.profile.x.admittance;
  const auto& az = r.profile.z.admittance;
  rep.Section("Summary").KeyValues(
      "Run",
      {{"trial", r.trial.markers_file, "", r.trial_name},
       {"rig profile", r.options.profile_path, "", ""},
       {"terrain", r.options.terrain.source.empty() ? r.options.terrain.kind : r.options.terrain.source, "", ""},
       {"walking speed", r.speed_mode + ", " + V(r.speed_cmd_mps), "m/s",
        "the trial's " + V(r.trial.walking_speed_mps) + " m/s slowed " +
            V(r.options.time_scale) + "×"},
       {"time scale K", V(r.options.time_scale), "", "the trial runs K times slower"},
       {"duration", Fmt("%.3f", r.rows.back().t_s - r.rows.front().t_s + PeriodOf(r)), "s",
        Count(static_cast<double>(r.loop.cycles)) + " cycles at " + V(1.0 / r.profile.control.period_s) + " Hz"},
       {"admittance x", "m_v " + V(ax.mass_kg) + " kg, c_v " + V(ax.damping_Ns_per_m) + " N·s/m", "",
        ax.discretisation + (ax.provenance.empty() ? "" : ", " + ax.provenance)},
       {"admittance z", "m_v " + V(az.mass_kg) + " kg, c_v " + V(az.damping_Ns_per_m) + " N·s/m", "",
        az.discretisation + (az.provenance.empty() ? "" : ", " + az.provenance)},
       {"loop", r.options.realtime ? "real time" : "as fast as possible", "",
        "real-time factor " + V(r.loop.realtime_factor)},
       {"sensor-noise seed", std::to_string(r.options.seed), "", ""}});
}

void AddMetricsTable(rp::Report& rep, const std::vector<MetricRow>& rows) {
  std::vector<std::vector<rp::Cell>> table;
  for (const auto& row : rows)
    table.push_back({row.name, row.judged ? Judged(row.value, row.good) : rp::Cell(row.value),
                     row.target.empty() ? "—" : row.target, row.source});
  rep.Section("Metrics against the targets")
      .Table("replay.json figures; targets: the paper's section 6 levels where it measures, our stated aims elsewhere",
             {"figure", "this run", "target", "source / note"}, table,
             "Swing forces: |f| measured by the sensor while the user is truly in swing. Tracking: |v_cmd − v| (2-D) in "
             "the controller's swing. Velocity delay: the lag maximising the cross-correlation of the commanded and "
             "measured velocity over the swings, outside the transition windows.");
}

// The paper's section-6 figures beside this run's, measured as `forcebot validate` measures them. Judged only
// where the paper's figures apply: its configuration on flat ground at 0.4 m/s (the shipped one is meant to land
// below the band).
void AddPaperTable(rp::Report& rep, const rj::ReplayResult& r) {
  const rj::PaperComparable c = rj::ComparableFromReplay(r);
  const bool judge = r.options.controller == "paper" && r.options.terrain.kind == "flat" &&
                     std::abs(r.speed_cmd_mps - 0.4) < 0.01;
  std::vector<std::vector<rp::Cell>> paper;
  for (std::size_t i = 0; i < rj::kNumPaperFigures; ++i) {
    const rj::PaperFigure& f = rj::kPaperFigures[i];
    const double v = rj::FigureValue(c, i);
    paper.push_back({f.key, f.paper, V(f.lo, 3) + " .. " + V(f.hi, 3) + " " + f.unit,
                     std::isnan(v)  ? rp::Cell("n/a")
                     : judge        ? Judged(WithUnit(v, f.unit, 3), v >= f.lo && v <= f.hi)
                                    : rp::Cell(WithUnit(v, f.unit, 3))});
  }
  rep.Table("The paper's figures (section 6, flat ground at 0.4 m/s) beside this run",
            {"figure", "paper", "tolerance", "this run"}, paper,
            "Tolerances and why: design/replay/paper_validation.hpp; `forcebot validate` runs every trial with the "
            "paper's configuration and the shipped one. Bed: " + r.options.bed + ".");
}

void AddTrackingFigure(RunReport& out, const rj::ReplayResult& r, const ReportOptions& o) {
  rp::Report& rep = out.page;
  rep.Section("1. Velocity tracking");
  rep.Paragraph("The paper's first measurement, right foot. Target: the velocity the controller commands (the "
                "admittance's output in swing, the walking speed in stance); actual: the platform's measured velocity. "
                "Stance (the controller's phase) shaded. The error spikes at the transitions, where the target jumps.");
  out.Plot(ReplayTrackingFigure(r, 0, o), "replay_tracking.png",
           "Velocity tracking of the right foot: target, actual and error per axis; the 100 mm/s line is the paper's level.");
}

void AddDelayTable(rp::Report& rep, const rj::ReplayResult& r) {
  std::vector<std::vector<rp::Cell>> delays;
  for (int foot = 0; foot < 2; ++foot) {
    const TrackingDelay d = EstimateTrackingDelay(r, foot);
    for (const auto& [axis, e] : {std::pair<const char*, const DelayEstimate*>{"x", &d.x}, {"z", &d.z}}) {
      const auto& vl = axis[0] == 'x' ? r.profile.x.velocity_loop : r.profile.z.velocity_loop;
      const bool ok = e->segments > 0;
      delays.push_back({std::string(FootName(foot)) + " " + axis,
                        ok ? Judged(WithUnit(e->pooled_ms, "ms", 2), e->pooled_ms <= kPaperDelayMax_ms) : rp::Cell("—"),
                        ok ? V(e->pooled_correlation, 3) : "—",
                        ok ? V(e->min_ms, 2) + " / " + V(e->median_ms, 2) + " / " + V(e->max_ms, 2) + " ms" : "—",
                        std::to_string(e->segments), WithUnit(1e3 * (vl.delay_s + vl.tau_s), "ms", 2)});
    }
  }
  rep.Table("Delay of the actual velocity behind the target, in swing (cross-correlation, lags 0–150 ms)",
            {"foot, axis", "delay (pooled)", "correlation", "per swing min / median / max", "swings",
             "velocity loop: delay + τ"},
            delays, "The paper measures 6–20 ms outside the transitions (4–6 ms of it communication). The last column is "
                    "what the profile's velocity-loop model alone gives.");
}

void AddForcePathFigure(RunReport& out, const rj::ReplayResult& r, const ReportOptions& o) {
  out.page.Section("2. Interaction force along the foot path");
  out.page.Paragraph("The paper's second measurement: the force the sensor measures on the platform, drawn as vectors "
                     "along the platform's x-z path over the last whole gait cycles of the right foot. Swing forces "
                     "(what the user pushes to move the platform) and stance forces (the user's weight on the virtual "
                     "ground) are drawn at different scales; both keys are in the legend.");
  out.Plot(ReplayForcePathFigure(r, 0, o), "replay_force_path.png",
           "Interaction-force vectors along the right platform's path, " + r.options.terrain.kind +
               " terrain (x, z to the same scale).");
}

void AddAxesFigure(RunReport& out, const rj::ReplayResult& r, const ReportOptions& o) {
  out.page.Section("3. Force, velocity and position per axis");
  out.page.Paragraph("The paper's third measurement, right foot, stance shaded: the interaction force (dotted: 40 N, "
                     "dashed: 60 N, the paper's levels), the platform's velocity and position per axis. The force axes "
                     "span the swing forces; in stance the user's weight (Z) and the belt's drag (X) run off the scale.");
  out.Plot(ReplayAxesFigure(r, 0, o), "replay_axes.png", "Force, velocity and position of the right platform per axis.");
}

void AddSpeedFigure(RunReport& out, const rj::ReplayResult& r, const ReportOptions& o) {
  out.page.Section("Walking speed and travel");
  out.Plot(ReplaySpeedFigure(r, o), "replay_speed.png",
           "The controller's walking speed against the truth and the stance platforms' −v_x (the paper's figure "
           "of the dynamic speed), and the travel it integrates (d_x, d_z) against the truth.");
}

void AddFaultFigure(RunReport& out, const rj::ReplayResult& r, const ReportOptions& o) {
  out.page.Section("Fault timeline");
  out.Plot(ReplayFaultFigure(r, o), "replay_faults.png", "Supervisor mode and fault code against time.");
}

void AddTransitionsTable(rp::Report& rep, const rj::ReplayResult& r) {
  std::size_t total = 0;
  const auto transitions = Transitions(r, 20, total);
  rep.Table("Mode and fault changes" + (total > transitions.size() ? " (the first " + std::to_string(transitions.size()) +
                                                                          " of " + std::to_string(total) + ")"
                                                                    : std::string()),
            {"time", "mode", "fault"}, transitions);
}

void AddStepHeights(rp::Report& rep, const rj::ReplayResult& r) {
  const rj::ReplayMetrics& m = r.metrics;
  if (m.steps.empty()) return;
  std::vector<std::vector<rp::Cell>> st;
  const std::size_t max_rows = 30;
  for (const rj::StepHeight& s : m.steps) {
    if (st.size() >= max_rows) break;
    const double err = s.error_m;
    st.push_back({FootName(s.foot), Fmt("%.3f s", s.t_s), Fmt("%.4f m", s.ground_z_m), Fmt("%.4f m", s.platform_z_m),
                  r.options.terrain.kind == "slope" ? rp::Cell(Fmt("%+.1f mm", 1e3 * err))
                                                    : Judged(Fmt("%+.1f mm", 1e3 * err), std::abs(err) <= kStepErrorMax_m)});
  }
  rep.Section("Step heights")
      .Table("Per landed step: the commanded ground and the platform's mid-stance height" +
                 (m.steps.size() > st.size() ? " (the first " + std::to_string(st.size()) + " of " +
                                                   std::to_string(m.steps.size()) + ")"
                                               : std::string()),
             {"foot", "heel strike", "commanded ground", "platform, mid-stance", "error"}, st,
             r.options.terrain.kind == "slope" ? "On a slope the ground moves under the stance foot: no target per step."
                                               : "Target: each mid-stance platform height within 5 mm of the commanded ground.");
}

void AddVirtualUser(rp::Report& rep, const rj::ReplayResult& r) {
  rep.Section("The virtual user");
  std::vector<rp::KeyValue> user;
  const nlohmann::json um = nlohmann::json::parse(sim::UserModelJson(r.user_model));
  for (auto it = um.begin(); it != um.end(); ++it) {
    if (it.key() == "law") continue;
    const auto [name, unit] = KeyAndUnit(it.key());
    user.push_back({name, JsonText(it.value()), unit, ""});
  }
  rep.Paragraph("Echoed from the simulation (replay.json user_model), so a result cannot hide a softened user.");
  rep.KeyValues("Virtual user parameters", user);
  if (!r.user_model.law.empty()) rep.Note("User force law: " + r.user_model.law);
}

// The render strip (calls o.on_step once).
void AddRigStrip(RunReport& out, const rj::ReplayResult& r, const ReportOptions& o) {
  out.page.Section("The rig during the run");
  const auto track = [](const FootLog& f) {
    PlatformTrack t;
    t.t_s = f.t_s;
    t.x_m = f.x_m;
    t.z_m = f.z_m;
    t.stance = f.stance;
    return t;
  };
  AddRenderStrip(out, track(FootOf(r, 0)), track(FootOf(r, 1)), GeometryFromProfile(r.profile), "replay_strip.png",
                 "this run (the controller's phases)", o);
}

// The page, section by section; o.on_step after each picture.
RunReport Build(const rj::ReplayResult& r, const ReportOptions& o) {
  if (r.rows.empty()) throw InputError("replay report: the run has no log rows");
  const auto step = [&] {
    if (o.on_step) o.on_step();
  };
  RunReport out(ReplayTitle(r));
  const auto rows = ReplayMetricRows(r);
  AddMissedTargetsWarning(out.page, rows);
  AddSummary(out.page, r);
  AddMetricsTable(out.page, rows);
  AddPaperTable(out.page, r);
  AddTrackingFigure(out, r, o);
  step();
  AddDelayTable(out.page, r);
  AddForcePathFigure(out, r, o);
  step();
  AddAxesFigure(out, r, o);
  step();
  AddSpeedFigure(out, r, o);
  step();
  AddFaultFigure(out, r, o);
  step();
  AddTransitionsTable(out.page, r);
  AddStepHeights(out.page, r);
  AddVirtualUser(out.page, r);
  AddRigStrip(out, r, o);
  return out;
}

}  // namespace

RunReport BuildReplayReport(const rj::ReplayResult& result, const ReportOptions& options) { return Build(result, options); }

std::vector<std::string> WriteReplayReport(const rj::ReplayResult& result, const std::string& dir,
                                           const ReportOptions& options) {
  return WriteReportFiles(Build(result, options), dir);
}

}  // namespace forcebot::report_jobs
