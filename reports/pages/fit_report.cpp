// The fit report pages: the admittance fit's effort / margin maps, fitted vs paper and the closed-loop check;
// the plant fit's overlays of measured, commanded and modelled velocity. Drawn and tabulated with reports/draw/.
#include "reports/pages/fit_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "control/common/input_error.hpp"

namespace forcebot::report_jobs {

namespace rp = forcebot::reports;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string V(double v, int significant = 3) { return rp::FormatValue(v, significant); }

std::vector<double> Log10(const std::vector<double>& v) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] > 0 ? std::log10(v[i]) : kNaN;
  return out;
}

// Cell edges of grid values g (ascending): midpoints between neighbours, the ends mirrored.
std::vector<double> Edges(const std::vector<double>& g) {
  std::vector<double> e(g.size() + 1);
  if (g.empty()) return e;
  if (g.size() == 1) return {g[0] - 0.5, g[0] + 0.5};
  for (std::size_t i = 1; i < g.size(); ++i) e[i] = 0.5 * (g[i - 1] + g[i]);
  e[0] = g[0] - (e[1] - g[0]);
  e[g.size()] = g.back() + (g.back() - e[g.size() - 1]);
  return e;
}

void CheckGrid(const fit::Heatmap& h, char axis) {
  const std::size_t n = h.mass_kg.size() * h.damping_Ns_per_m.size();
  if (n == 0 || h.swing_force_rms_N.size() != n || h.stability_margin.size() != n || h.feasible.size() != n ||
      h.min_damping_ratio.size() != n)
    throw InputError(std::string("fit report: axis ") + axis + ": the fit's grid is empty or its fields differ in size");
}

}  // namespace

rp::LineSeries FeasibleBoundary(const fit::Heatmap& h) {
  rp::LineSeries line;
  const std::vector<double> lm = Log10(h.mass_kg), lc = Log10(h.damping_Ns_per_m);
  const std::vector<double> em = Edges(lm), ec = Edges(lc);
  const std::size_t nm = lm.size(), nc = lc.size();
  const auto feasible = [&](std::size_t ic, std::size_t im) { return h.feasible[ic * nm + im] != 0; };
  const auto segment = [&](double x0, double y0, double x1, double y1) {
    line.x.insert(line.x.end(), {x0, x1, kNaN});
    line.y.insert(line.y.end(), {y0, y1, kNaN});
  };
  for (std::size_t ic = 0; ic < nc; ++ic)
    for (std::size_t im = 0; im < nm; ++im) {
      if (im + 1 < nm && feasible(ic, im) != feasible(ic, im + 1)) segment(em[im + 1], ec[ic], em[im + 1], ec[ic + 1]);
      if (ic + 1 < nc && feasible(ic, im) != feasible(ic + 1, im)) segment(em[im], ec[ic + 1], em[im + 1], ec[ic + 1]);
    }
  line.label = "feasibility boundary (margin, damping ratio, gain margin met inside)";
  line.colour = rp::colours::kBlack;
  line.width_px = 3.0;
  line.dash = rp::Dash::kDashed;
  return line;
}

rp::Figure AdmittanceMapFigure(const fit::AxisAdmittanceFit& a, const ReportOptions& o) {
  const fit::Heatmap& h = a.grid;
  CheckGrid(h, a.axis);
  const std::vector<double> lm = Log10(h.mass_kg), lc = Log10(h.damping_Ns_per_m);
  rp::HeatMap effort, margin;
  effort.x = margin.x = lm;
  effort.y = margin.y = lc;
  double e_min = std::numeric_limits<double>::infinity(), e_max = -e_min, m_min = e_min, m_max = -e_min;
  for (std::size_t i = 0; i < h.swing_force_rms_N.size(); ++i) {
    const double e = h.swing_force_rms_N[i], m = h.stability_margin[i];
    // Efforts span decades (near the unstable edge they run away): coloured by log10.
    const bool e_ok = std::isfinite(e) && e > 0;
    effort.z.push_back(e_ok ? std::log10(e) : kNaN);
    margin.z.push_back(std::isfinite(m) ? m : kNaN);
    if (e_ok) e_min = std::min(e_min, e), e_max = std::max(e_max, e);
    if (std::isfinite(m)) m_min = std::min(m_min, m), m_max = std::max(m_max, m);
  }
  if (std::isfinite(e_min)) {
    effort.z_min = std::log10(e_min);
    effort.z_max = std::log10(std::max(std::min(e_max, 100 * e_min), 1.01 * e_min));  // beyond 100x: saturated
  }
  effort.value_name = "log_{10} swing effort (RMS force)";
  effort.value_unit = "log_{10} N";
  effort.reverse = true;
  margin.value_name = "stability margin 1 − max|pole|";
  margin.value_unit = "-";
  if (std::isfinite(m_min)) {
    // Unstable cells can be far below zero: clip so the stable side keeps its colours.
    const double span = std::max(std::abs(m_max), 10 * a.required_margin);
    margin.z_min = std::max(m_min, -span);
    margin.z_max = m_max;
  }
  margin.bold_levels = {a.required_margin};
  margin.bold_label = "required margin " + V(a.required_margin);

  const rp::PointSeries fitted{{std::log10(a.fitted.mass_kg)}, {std::log10(a.fitted.damping_Ns_per_m)},
                               "fitted (" + ShortNumber(a.fitted.mass_kg) + " kg, " + ShortNumber(a.fitted.damping_Ns_per_m) + " N·s/m)",
                               rp::colours::kVermillion, rp::Marker::kCircle, 13};
  const rp::PointSeries paper{{std::log10(a.paper.mass_kg)}, {std::log10(a.paper.damping_Ns_per_m)},
                              "paper (" + ShortNumber(a.paper.mass_kg) + " kg, " + ShortNumber(a.paper.damping_Ns_per_m) + " N·s/m)",
                              rp::colours::kOrange, rp::Marker::kDiamond, 14};
  rp::Panel pe;
  pe.title = std::string("swing effort, ") + a.axis + " axis";
  pe.x = {"log_{10} virtual mass m_{v}", "log_{10} kg"};
  pe.y = {"log_{10} virtual damping c_{v}", "log_{10} N·s/m"};
  pe.heat_map = effort;
  {
    // A white halo under the dashed black boundary keeps it visible on dark and bright cells alike.
    const rp::LineSeries boundary = FeasibleBoundary(h);
    rp::LineSeries halo = boundary;
    halo.label.clear();
    halo.colour = {255, 255, 255};
    halo.width_px = 6.0;
    halo.dash = rp::Dash::kSolid;
    pe.lines = {halo, boundary};
  }
  pe.points = {paper, fitted};
  pe.legend = rp::LegendPlace::kBelow;
  rp::Panel pm = pe;
  pm.title = std::string("stability margin over the user box, ") + a.axis + " axis";
  pm.heat_map = margin;
  rp::Figure fig;
  fig.width_px = o.figure_width_px;
  fig.height_px = 620;
  fig.columns = 2;
  fig.title = std::string("Admittance gains, ") + a.axis + " axis: effort and stability over (m_v, c_v)";
  fig.panels = {pe, pm};
  return fig;
}

namespace {

std::vector<std::vector<rp::Cell>> FittedVsPaper(const fit::AxisAdmittanceFit& a) {
  const auto& s = a.stability;
  const auto& ps = a.paper_stability;
  std::vector<std::vector<rp::Cell>> rows;
  rows.push_back({"virtual mass m_v", ShortNumber(a.fitted.mass_kg) + " kg", ShortNumber(a.paper.mass_kg) + " kg", "—"});
  rows.push_back({"virtual damping c_v", ShortNumber(a.fitted.damping_Ns_per_m) + " N·s/m",
                  ShortNumber(a.paper.damping_Ns_per_m) + " N·s/m", "—"});
  // Lower than the paper's: good; higher while the paper's gains meet the requirements: bad; higher than an
  // infeasible paper point: no mark (the price of stability; the explanation says so).
  const bool lower = a.effort.swing_force_rms_N <= a.paper_effort.swing_force_rms_N;
  const bool paper_ok = ps.stability_margin >= a.required_margin && ps.min_damping_ratio >= a.required_damping_ratio &&
                        ps.gain_margin_dB >= a.required_gain_margin_dB;
  const std::string rms = WithUnit(a.effort.swing_force_rms_N, "N");
  rows.push_back({"swing force RMS (nominal user)", lower || paper_ok ? Judged(rms, lower) : rp::Cell(rms),
                  WithUnit(a.paper_effort.swing_force_rms_N, "N"), "lower is better"});
  rows.push_back({"swing force peak", WithUnit(a.effort.swing_force_peak_N, "N"),
                  WithUnit(a.paper_effort.swing_force_peak_N, "N"), "—"});
  rows.push_back({"stability margin 1 − max|pole| (corners)",
                  Judged(V(s.stability_margin), s.stability_margin >= a.required_margin),
                  Judged(V(ps.stability_margin), ps.stability_margin >= a.required_margin), AtLeast(a.required_margin)});
  rows.push_back({"min damping ratio ζ",
                  Judged(V(s.min_damping_ratio), s.min_damping_ratio >= a.required_damping_ratio),
                  Judged(V(ps.min_damping_ratio), ps.min_damping_ratio >= a.required_damping_ratio),
                  AtLeast(a.required_damping_ratio)});
  rows.push_back({"gain margin", Judged(WithUnit(s.gain_margin_dB, "dB"), s.gain_margin_dB >= a.required_gain_margin_dB),
                  Judged(WithUnit(ps.gain_margin_dB, "dB"), ps.gain_margin_dB >= a.required_gain_margin_dB),
                  AtLeast(a.required_gain_margin_dB, "dB")});
  rows.push_back({"phase margin", WithUnit(s.phase_margin_deg, "°"), WithUnit(ps.phase_margin_deg, "°"), "—"});
  rows.push_back({"worst user (k, c)", V(s.worst_k_N_per_m) + " N/m, " + V(s.worst_c_Ns_per_m) + " N·s/m",
                  V(ps.worst_k_N_per_m) + " N/m, " + V(ps.worst_c_Ns_per_m) + " N·s/m", "—"});
  rows.push_back({"5 × 5 box grid: margin / ζ", V(a.verification.stability_margin) + " / " +
                                                   V(a.verification.min_damping_ratio), "—", "verification"});
  return rows;
}

}  // namespace

namespace {

// The closed-loop replays of the check, one row per run, oscillation and safe stops marked bad.
void AddClosedLoopSection(rp::Report& rep, const fit::ClosedLoopCheck* check) {
  rep.Section("Closed-loop check");
  if (!check || check->runs.empty()) {
    rep.Note("Not run (--no-verify, or no profile was written): the fitted gains are checked on the linear model only.");
    return;
  }
  rep.Paragraph("Full closed-loop replays of " + (check->trial.empty() ? std::string("the trial") : check->trial) +
                " (time scale " + V(check->time_scale) + ") against the simulated rig, for the stiffest, softest and "
                "nominal users, with the fitted gains and with the paper's. Sustained oscillation: the swing force's "
                "part above a 100 ms moving average has an RMS above " + ShortNumber(check->oscillation_rms_max_N) +
                " N, or a safe stop.");
  std::vector<std::vector<rp::Cell>> rows;
  std::size_t bad_fitted = 0;
  for (const fit::ClosedLoopRun& run : check->runs) {
    const auto& m = run.metrics;
    const auto stops = static_cast<double>(m.safe_stops);
    if (run.sustained_oscillation && run.gains == "fitted") ++bad_fitted;
    rows.push_back({run.gains, run.user, V(run.leg_stiffness_N_per_m), V(run.leg_damping_Ns_per_m),
                    WithUnit(m.swing_force_p95_N.x, "N"), WithUnit(m.swing_force_p95_N.z, "N"),
                    WithUnit(run.swing_force_fast_rms_N, "N"),
                    run.sustained_oscillation ? rp::Cell("yes", rp::Mark::kBad) : rp::Cell("no", rp::Mark::kGood),
                    stops > 0 ? rp::Cell(Count(stops) + " (" + control::FaultName(m.first_fault) + ")", rp::Mark::kBad)
                              : rp::Cell(Count(stops))});
  }
  if (bad_fitted > 0) rep.Warning(std::to_string(bad_fitted) + " closed-loop run(s) with the fitted gains oscillate.");
  rep.Table("Closed-loop replays", {"gains", "user", "k (N/m)", "c (N·s/m)", "swing p95 |f_x|", "swing p95 |f_z|",
                                    "fast-force RMS", "sustained oscillation", "safe stops"},
            rows, "Swing forces: the sensor's force while the virtual user is truly in swing (replay.json).");
}

}  // namespace

RunReport BuildFitAdmittanceReport(const fit::AdmittanceFitReport& r, const fit::ClosedLoopCheck* check,
                                   const ReportOptions& o) {
  const auto step = [&] {
    if (o.on_step) o.on_step();
  };
  RunReport out("Admittance fit: m_v, c_v per axis");
  rp::Report& rep = out.page;
  const fit::AdmittanceFit& f = r.fit;
  for (const auto* a : {&f.x, &f.z})
    if (!a->feasible)
      rep.Warning(std::string("Axis ") + a->axis + ": no gain pair met the requirements; the paper's gains are kept.");

  std::vector<rp::KeyValue> summary = {{"swing reference", f.source.empty() ? "synthetic swing" : f.source, "", ""}};
  for (const auto* a : {&f.x, &f.z})
    summary.push_back({std::string("axis ") + a->axis,
                       "m_v " + ShortNumber(a->fitted.mass_kg) + " kg, c_v " + ShortNumber(a->fitted.damping_Ns_per_m) + " N·s/m", "",
                       a->discretisation + ", " + a->method});
  summary.push_back({"profile", r.output.profile_written ? "written" : "not written", "", r.output.profile_note});
  rep.Section("Summary").KeyValues("The fit", summary);
  if (!r.output.profile_changes.empty()) {
    std::string changed;
    for (const auto& c : r.output.profile_changes) changed += (changed.empty() ? "" : ", ") + c;
    rep.Note("Profile keys changed: " + changed + ".");
  }

  for (const auto* a : {&f.x, &f.z}) {
    const std::string ax(1, a->axis);
    rep.Section("Axis " + ax);
    rep.Paragraph(a->message);
    rep.Paragraph("Swing effort: RMS of the force on the platform from toe-off to the end of the reference swing (" +
                  a->reference_source + "), for the nominal user (k " + V(a->box.k_nominal_N_per_m) + " N/m, c " +
                  V(a->box.c_nominal_Ns_per_m) + " N·s/m). Stability: over the user box k " + V(a->box.k_min_N_per_m) +
                  "–" + V(a->box.k_max_N_per_m) + " N/m, c " + V(a->box.c_min_Ns_per_m) + "–" +
                  V(a->box.c_max_Ns_per_m) + " N·s/m. Both maps are drawn against log10 of the gains; white cells "
                  "did not evaluate (unstable).");
    out.Plot(AdmittanceMapFigure(*a, o), "fit_admittance_" + ax + ".png",
             "Axis " + ax + ": swing effort (log10 colour scale) and stability margin over (m_v, c_v), the "
             "feasibility boundary (dashed), the required margin (solid contour), the fitted point and the paper's.");
    step();
    rep.Table("Axis " + ax + ": fitted vs the paper's gains on the same model",
              {"figure", "fitted", "paper", "requirement"}, FittedVsPaper(*a),
              a->toe_off_note.empty() ? "" : "Toe-off: " + a->toe_off_note);
    if (!a->explanation.empty()) rep.Note("Why the fit does not beat the paper: " + a->explanation);
    if (!a->transition.message.empty())
      rep.Note("Transition gains " + std::string(a->transition.offered ? "(offered)" : "(not offered)") + ": " +
               a->transition.message);
  }

  AddClosedLoopSection(rep, check);
  return out;
}

std::vector<std::string> WriteFitAdmittanceReport(const fit::AdmittanceFitReport& r, const fit::ClosedLoopCheck* check,
                                                  const std::string& dir, const ReportOptions& o) {
  return WriteReportFiles(BuildFitAdmittanceReport(r, check, o), dir);
}

// ---- plant ----

PlantOverlay PlantOverlayOf(const fit::PlantFit& fit, const runtime::RigLogTable& log, double window_s) {
  const fit::AxisColumns c = fit::ColumnsForAxis(fit.axis);
  const std::vector<double>& u = log.Column(c.command);
  const std::vector<double>& y = log.Column(c.measured);
  const std::vector<double>& t = log.Column("t_s");
  const std::vector<double>* fault = log.Has("fault") ? &log.Column("fault") : nullptr;
  const std::size_t n = log.rows;
  const double dt = log.dt_s > 0 ? log.dt_s : fit.dt_s;
  if (n == 0 || !(dt > 0)) throw InputError("fit report: " + log.path + ": the log has no rows or no period");
  const auto valid = [&](std::size_t k) {
    return std::isfinite(u[k]) && std::isfinite(y[k]) && (!fault || (*fault)[k] == 0);
  };
  const std::size_t w = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(window_s / dt)));
  // The window of w valid rows with the largest command variance (running sums); else the longest valid run.
  std::size_t best = n, run_start = 0, long_start = 0, long_len = 0;
  double best_var = -1, s1 = 0, s2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!valid(k)) {
      run_start = k + 1;
      s1 = s2 = 0;
      continue;
    }
    s1 += u[k];
    s2 += u[k] * u[k];
    if (k + 1 - run_start > w) {
      const double old = u[k - w];
      s1 -= old;
      s2 -= old * old;
    }
    const std::size_t len = k + 1 - run_start;
    if (len > long_len) long_len = len, long_start = run_start;
    if (len >= w) {
      const double var = s2 / static_cast<double>(w) - std::pow(s1 / static_cast<double>(w), 2);
      if (var > best_var) best_var = var, best = k + 1 - w;
    }
  }
  std::size_t begin = best, count = w;
  if (best == n) begin = long_start, count = long_len;
  if (count == 0) throw InputError("fit report: " + log.path + ": axis " + fit.axis + " has no valid rows");
  // Simulate from up to 0.1 s earlier (inside the same valid run) so the start-up transient is off the plot.
  std::size_t sim_from = begin;
  const std::size_t lead = static_cast<std::size_t>(std::lround(0.1 / dt));
  while (sim_from > 0 && begin - sim_from < lead && valid(sim_from - 1)) --sim_from;
  const std::vector<double> u_sim(u.begin() + static_cast<std::ptrdiff_t>(sim_from),
                                  u.begin() + static_cast<std::ptrdiff_t>(begin + count));
  const std::vector<double> y_hat = fit::SimulatePlant(fit.model, u_sim, y[sim_from], dt);
  PlantOverlay ov;
  ov.begin = begin;
  double e2 = 0;
  for (std::size_t k = begin; k < begin + count; ++k) {
    ov.t_s.push_back(t[k]);
    ov.command_mps.push_back(u[k]);
    ov.measured_mps.push_back(y[k]);
    const double m = y_hat[k - sim_from];
    ov.model_mps.push_back(m);
    e2 += (y[k] - m) * (y[k] - m);
  }
  ov.rms_residual_mps = std::sqrt(e2 / static_cast<double>(count));
  return ov;
}

rp::Figure PlantOverlayFigure(const fit::PlantFit& fit, const PlantOverlay& ov, const ReportOptions& o) {
  rp::Panel pv;
  pv.title = fit.axis + ": velocity (" + V(ov.t_s.empty() ? 0 : ov.t_s.back() - ov.t_s.front()) + " s of the log)";
  pv.x = {"time", "s"};
  pv.y = {"velocity", "m/s"};
  pv.lines.push_back({ov.t_s, ov.command_mps, "commanded", rp::colours::kGrey, 1.6, rp::Dash::kDashed});
  pv.lines.push_back({ov.t_s, ov.measured_mps, "measured", rp::colours::kBlue, 2.2});
  pv.lines.push_back({ov.t_s, ov.model_mps,
                      "fitted model (K " + V(fit.model.gain) + ", τ " + V(1e3 * fit.model.tau_s) + " ms, delay " +
                          V(1e3 * fit.model.delay_s) + " ms)",
                      rp::colours::kVermillion, 1.4});
  pv.legend = rp::LegendPlace::kRight;
  rp::Panel pr;
  pr.title = "residual measured − model (RMS " + V(1e3 * ov.rms_residual_mps) + " mm/s)";
  pr.x = {"time", "s"};
  pr.y = {"residual", "m/s"};
  std::vector<double> res(ov.t_s.size());
  for (std::size_t i = 0; i < res.size(); ++i) res[i] = ov.measured_mps[i] - ov.model_mps[i];
  pr.lines.push_back({ov.t_s, res, "residual", rp::colours::kGreen, 1.2});
  pr.legend = rp::LegendPlace::kRight;
  // Zoom: the 40 ms before and 120 ms after the command's largest change, where the lag and the dead time show.
  std::size_t k_step = 0;
  double du_max = -1;
  for (std::size_t i = 1; i < ov.command_mps.size(); ++i) {
    const double du = std::abs(ov.command_mps[i] - ov.command_mps[i - 1]);
    if (du > du_max) du_max = du, k_step = i;
  }
  rp::Panel pz;
  pz.x = {"time", "s"};
  pz.y = {"velocity", "m/s"};
  if (!ov.t_s.empty()) {
    const double t0 = ov.t_s[k_step] - 0.04, t1 = ov.t_s[k_step] + 0.12;
    rp::LineSeries c{{}, {}, "commanded", rp::colours::kGrey, 1.6, rp::Dash::kDashed};
    rp::LineSeries m{{}, {}, "measured", rp::colours::kBlue, 2.2};
    rp::LineSeries s{{}, {}, "fitted model", rp::colours::kVermillion, 1.4};
    for (std::size_t i = 0; i < ov.t_s.size(); ++i) {
      if (ov.t_s[i] < t0 || ov.t_s[i] > t1) continue;
      for (auto* l : {&c, &m, &s}) l->x.push_back(ov.t_s[i]);
      c.y.push_back(ov.command_mps[i]);
      m.y.push_back(ov.measured_mps[i]);
      s.y.push_back(ov.model_mps[i]);
    }
    pz.lines = {c, m, s};
    pz.title = "zoom: 160 ms around the command's largest change (t = " + V(ov.t_s[k_step]) + " s)";
  }
  pz.legend = rp::LegendPlace::kRight;
  rp::Figure fig;
  fig.width_px = o.figure_width_px;
  fig.height_px = 900;
  fig.title = "Velocity loop " + fit.axis + ": measured, commanded and the fitted model";
  fig.panels = {pv, pz, pr};
  return fig;
}

RunReport BuildFitPlantReport(const fit::PlantFitReport& r, const runtime::RigLogTable& log, const ReportOptions& o,
                              double window_s) {
  const auto step = [&] {
    if (o.on_step) o.on_step();
  };
  RunReport out("Velocity-loop identification: " + (r.log_path.empty() ? log.path : r.log_path));
  rp::Report& rep = out.page;
  std::size_t not_id = 0;
  for (const auto& a : r.axes) not_id += !a.identifiable;
  if (not_id > 0) rep.Warning(std::to_string(not_id) + " axis/axes not identifiable: see the table.");
  rep.Section("Summary");
  rep.Paragraph("Model per axis: v(s) / v_cmd(s) = K e^(−T_d s) / (τ s + 1), fitted to the log by simulation (output) "
                "error with a Huber loss (design/fit/plant_id.hpp); standard deviations from the Ceres covariance. "
                "NRMSE: RMS of the simulated output's error over std of the measured velocity.");
  std::vector<std::vector<rp::Cell>> rows;
  for (const auto& a : r.axes) {
    rows.push_back({a.axis, V(a.model.gain, 4) + " ± " + V(a.gain_std, 2),
                    V(1e3 * a.model.tau_s, 4) + " ± " + V(1e3 * a.tau_s_std, 2) + " ms",
                    V(1e3 * a.model.delay_s, 4) + " ± " + V(1e3 * a.delay_s_std, 2) + " ms", V(a.nrmse, 3),
                    Count(static_cast<double>(a.samples_used)),
                    a.identifiable ? rp::Cell("yes", rp::Mark::kGood) : rp::Cell("no", rp::Mark::kBad), a.message});
  }
  rep.Table("Fitted velocity loops (period " + V(1e3 * r.dt_s) + " ms)",
            {"axis", "gain K", "τ", "delay T_d", "NRMSE", "samples", "identifiable", "message"}, rows);
  if (!r.output.profile_note.empty()) rep.Note("Profile: " + r.output.profile_note);
  for (const auto& a : r.axes) {
    rep.Section("Axis " + a.axis);
    if (!a.fitted) {
      rep.Note("Not fitted: " + a.message);
      continue;
    }
    const PlantOverlay ov = PlantOverlayOf(a, log, window_s);
    out.Plot(PlantOverlayFigure(a, ov, o), "fit_plant_" + a.axis + ".png",
             a.axis + ": the commanded and measured velocity and the fitted model's simulated output over the " +
                 V(window_s) + " s where the command moves most, a zoom on its largest change, and the residual.");
    step();
  }
  return out;
}

std::vector<std::string> WriteFitPlantReport(const fit::PlantFitReport& r, const runtime::RigLogTable& log,
                                             const std::string& dir, const ReportOptions& o) {
  return WriteReportFiles(BuildFitPlantReport(r, log, o), dir);
}

std::vector<std::string> WriteFitPlantReport(const fit::PlantFitReport& r, const std::string& dir,
                                             const ReportOptions& o) {
  return WriteFitPlantReport(r, runtime::ReadRigLogCsv(r.log_path), dir, o);
}

}  // namespace forcebot::report_jobs
