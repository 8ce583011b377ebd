// The replay's figures from its log and truth (see replay_metrics.hpp): one function per group of figures.
#include "design/replay/replay_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/common/stats.hpp"

namespace forcebot::replay {

namespace {

double Max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

double Rms(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::sqrt(std::inner_product(v.begin(), v.end(), v.begin(), 0.0) / v.size());
}

// Samples where phase p of one foot changes.
std::vector<std::size_t> Changes(const std::vector<int>& p) {
  std::vector<std::size_t> c;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (p[i] != p[i - 1]) c.push_back(i);
  return c;
}

// Per foot, the controller's phase and the true stance flag, as int sequences.
struct Phases {
  std::vector<int> phase[2], truth[2];
};

Phases PhasesOf(const ReplayTrace& t) {
  const auto& rows = *t.rows;
  const std::size_t n = rows.size();
  Phases p;
  for (int f = 0; f < 2; ++f) {
    p.phase[f].resize(n);
    p.truth[f].resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    p.phase[0][i] = rows[i].r.phase;
    p.phase[1][i] = rows[i].l.phase;
    for (int f = 0; f < 2; ++f) p.truth[f][i] = t.true_stance[f][i];
  }
  return p;
}

// Phase agreement and heel-strike latency: per true swing -> stance, the controller's next swing -> stance
// within 0.5 s (strikes closer than 0.3 s to the end are not counted: too close to be seen).
void MeasurePhase(const Phases& p, double period_s, ReplayMetrics& m) {
  const std::size_t n = p.phase[0].size();
  std::size_t agree = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int f = 0; f < 2; ++f) agree += p.phase[f][i] == p.truth[f][i];
  m.phase_agreement = n ? static_cast<double>(agree) / static_cast<double>(2 * n) : 0.0;
  std::vector<double> latency_ms;
  std::size_t missed = 0, extra = 0;
  const auto end_skip = static_cast<std::size_t>(0.3 / period_s);
  for (int f = 0; f < 2; ++f) {
    std::vector<std::uint8_t> matched(n, 0);  // the controller's strikes that answered a true one
    for (std::size_t i = 1; i < n; ++i) {
      if (!(p.truth[f][i] == 1 && p.truth[f][i - 1] == 0)) continue;
      if (i + end_skip >= n) continue;
      bool found = false;
      for (std::size_t j = i > 200 ? i - 200 : 1; j < n && j < i + static_cast<std::size_t>(0.5 / period_s); ++j)
        if (p.phase[f][j] == 1 && p.phase[f][j - 1] == 0 && !matched[j]) {
          latency_ms.push_back((static_cast<double>(j) - static_cast<double>(i)) * period_s * 1e3);
          matched[j] = 1;
          found = true;
          break;
        }
      missed += !found;
    }
    // Extra: a controller strike no true one answers (the same end window left out).
    for (std::size_t j = 1; j + end_skip < n; ++j) extra += p.phase[f][j] == 1 && p.phase[f][j - 1] == 0 && !matched[j];
  }
  m.heel_strike_latency_ms_median = Quantile(latency_ms, 0.5);
  m.heel_strike_latency_ms_max = Max(latency_ms);
  m.heel_strikes_true = latency_ms.size() + missed;
  m.heel_strikes_missed = missed;
  m.heel_strikes_extra = extra;
}

// The first true swing of a foot that follows a true stance of at least 0.15 s and is its second such swing:
// where steady walking starts for that foot (n: never).
std::size_t SteadyFrom(const std::vector<int>& truth, double period_s) {
  const std::size_t n = truth.size();
  int swings = 0;
  std::size_t stance_run = 0;
  for (std::size_t i = 1; i < n; ++i) {
    stance_run = truth[i - 1] == 1 ? stance_run + 1 : 0;
    if (truth[i] == 0 && truth[i - 1] == 1 && stance_run * period_s >= 0.15 && ++swings == 2) return i;
  }
  return n;
}

// Cycles within +-window samples of a change of the controller's phase.
std::vector<std::uint8_t> NearChanges(const std::vector<int>& phase, std::ptrdiff_t window) {
  const std::size_t n = phase.size();
  std::vector<std::uint8_t> near(n, 0);
  for (const std::size_t c : Changes(phase))
    for (std::ptrdiff_t d = -window; d <= window; ++d) {
      const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(c) + d;
      if (k >= 0 && k < static_cast<std::ptrdiff_t>(n)) near[static_cast<std::size_t>(k)] = 1;
    }
  return near;
}

// Swing forces and tracking. Steady walking: from each foot's second swing on (the first swing of a foot starts
// from standing, before the controller has timed a step of it); the *_all figures include it. Faulted cycles
// are left out.
void MeasureSwing(const ReplayTrace& t, const Phases& p, double transition_window_s, ReplayMetrics& m) {
  const auto& rows = *t.rows;
  const std::size_t n = rows.size();
  const auto window = static_cast<std::ptrdiff_t>(transition_window_s / t.period_s + 0.5);
  std::vector<double> fx, fz, track, track_tr, fx_all, fz_all;
  for (int f = 0; f < 2; ++f) {
    const std::size_t steady_from = SteadyFrom(p.truth[f], t.period_s);
    const std::vector<std::uint8_t> near = NearChanges(p.phase[f], window);
    for (std::size_t i = 0; i < n; ++i) {
      const runtime::RigLogFoot& lf = f == 0 ? rows[i].r : rows[i].l;
      if (rows[i].fault != 0) continue;
      if (p.truth[f][i] == 0) {
        fx_all.push_back(std::abs(lf.fx_N));
        fz_all.push_back(std::abs(lf.fz_N));
        if (i >= steady_from) {
          fx.push_back(std::abs(lf.fx_N));
          fz.push_back(std::abs(lf.fz_N));
        }
      }
      const double e = std::hypot(lf.vx_cmd_mps - lf.vx_mps, lf.vz_cmd_mps - lf.vz_mps);
      if (i < steady_from) continue;
      if (near[i]) track_tr.push_back(e);
      else if (p.phase[f][i] == 0) track.push_back(e);
    }
  }
  m.swing_force_p95_N = {Quantile(fx, 0.95), Quantile(fz, 0.95)};
  m.swing_force_peak_N = {Max(fx), Max(fz)};
  m.swing_force_p95_all_N = {Quantile(fx_all, 0.95), Quantile(fz_all, 0.95)};
  m.swing_force_peak_all_N = {Max(fx_all), Max(fz_all)};
  m.swing_force_rms_N = {Rms(fx), Rms(fz)};
  m.swing_tracking_error_p95_mps = Quantile(track, 0.95);
  m.transition_tracking_error_peak_mps = Max(track_tr);
  m.transition_window_s = transition_window_s;
}

// A user who stops inside the run: from the walk's end, when the belt is at rest for good, its largest deceleration
// and the rearmost platform.
void MeasureUserStop(const ReplayTrace& t, const ReplayTruth& truth, ReplayMetrics& m) {
  const auto& rows = *t.rows;
  if (rows.empty() || !(truth.walk_end_s < rows.back().t_s)) return;
  ReplayMetrics::UserStop& u = m.user_stop;
  u.stopped = true;
  u.walk_end_s = truth.walk_end_s;
  u.rearmost_x_m = 1e300;
  double rest_t_s = -1;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].t_s < truth.walk_end_s) continue;
    u.decel_max_mps2 = std::max(u.decel_max_mps2, (rows[i - 1].walk_speed_mps - rows[i].walk_speed_mps) / t.period_s);
    u.rearmost_x_m = std::min({u.rearmost_x_m, rows[i].r.x_m, rows[i].l.x_m});
    if (rows[i].walk_speed_mps != 0.0) rest_t_s = -1;
    else if (rest_t_s < 0) rest_t_s = rows[i].t_s;
  }
  u.to_rest_s = rest_t_s < 0 ? -1.0 : rest_t_s - truth.walk_end_s;
}

// The controller's walking speed over the second half of the walk, and its travel at the end, beside the truth.
void MeasureSpeedAndTravel(const ReplayTrace& t, const ReplayTruth& truth, ReplayMetrics& m) {
  const auto& rows = *t.rows;
  const std::size_t n = rows.size();
  std::size_t n_walk = 0;  // rows while the user walks
  while (n_walk < n && rows[n_walk].t_s < truth.walk_end_s) ++n_walk;
  double est = 0;
  std::size_t est_n = 0;
  for (std::size_t i = n_walk / 2; i < n_walk; ++i) {
    est += rows[i].walk_speed_mps;
    ++est_n;
  }
  m.walk_speed_true_mps = truth.walking_speed_mps;
  m.walk_speed_est_mps = est_n ? est / static_cast<double>(est_n) : 0.0;
  m.walk_speed_steady_from_s = n_walk ? rows[n_walk / 2].t_s : 0.0;
  m.walk_speed_steady_to_s = n_walk ? rows[n_walk - 1].t_s : 0.0;
  m.travel_x_m = n ? rows.back().travel_x_m : 0.0;
  m.travel_z_m = n ? rows.back().travel_z_m : 0.0;
  m.travel_true_x_m = truth.travel_x_m;
  m.travel_true_z_m = truth.travel_z_m;
}

// Cycles beyond the hard travel, entries into "stopping", and the first fault code of the log.
void MeasureLimitsAndStops(const ReplayTrace& t, ReplayMetrics& m) {
  const auto& rows = *t.rows;
  const auto& mode = *t.mode;
  const std::size_t n = rows.size();
  const int stopping = static_cast<int>(control::SupervisorMode::kStopping);
  std::size_t violations = 0, stops = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool v = false;
    for (const runtime::RigLogFoot* lf : {&rows[i].r, &rows[i].l})
      v |= lf->x_m < t.x_limits.min_m || lf->x_m > t.x_limits.max_m || lf->z_m < t.z_limits.min_m ||
           lf->z_m > t.z_limits.max_m;
    violations += v;
    if (mode[i] == stopping && (i == 0 || mode[i - 1] != stopping)) ++stops;
  }
  m.limit_violations = violations;
  m.safe_stops = stops;
  m.first_fault = control::FaultCode::kNone;
  for (const auto& row : rows)
    if (row.fault != 0) {
      m.first_fault = static_cast<control::FaultCode>(row.fault);
      break;
    }
}

// Step heights (every terrain): per controller heel strike, the commanded ground and the platform's height over
// the middle third of that stance; stances cut by the end of the run, or shorter than 30 cycles, are skipped.
void MeasureSteps(const ReplayTrace& t, const Phases& p, ReplayMetrics& m) {
  const auto& rows = *t.rows;
  const std::size_t n = rows.size();
  m.steps.clear();
  double worst = 0;
  for (int f = 0; f < 2; ++f) {
    const std::vector<int>& phase = p.phase[f];
    for (std::size_t i = 1; i < n; ++i) {
      if (!(phase[i] == 1 && phase[i - 1] == 0)) continue;
      std::size_t e = i;
      while (e < n && phase[e] == 1) ++e;
      if (e == n || e - i < 30) continue;
      const std::size_t a = i + (e - i) / 3, b = i + 2 * (e - i) / 3;
      double z = 0, g = 0;
      for (std::size_t k = a; k < b; ++k) {
        z += f == 0 ? rows[k].r.z_m : rows[k].l.z_m;
        g += t.ground_z_m[f][k];
      }
      z /= static_cast<double>(b - a);
      g /= static_cast<double>(b - a);
      if (!t.slope) worst = std::max(worst, std::abs(z - g));
      m.steps.push_back({f, rows[i].t_s, g, z, z - g});
    }
  }
  m.step_height_error_max_m = worst;
}

nlohmann::json XZJson(const XZ& v) { return {{"x", v.x}, {"z", v.z}}; }

}  // namespace

ReplayMetrics MeasureReplay(const ReplayTrace& t, const ReplayTruth& truth, double transition_window_s) {
  if (!t.rows || !t.true_stance || !t.ground_z_m || !t.mode || !(t.period_s > 0))
    throw InputError("replay metrics: the trace is incomplete (rows, truth, ground, mode and a positive period)");
  const std::size_t n = t.rows->size();
  for (int f = 0; f < 2; ++f)
    if (t.true_stance[f].size() != n || t.ground_z_m[f].size() != n)
      throw InputError("replay metrics: the per-cycle truth and ground differ in length from the log");
  if (t.mode->size() != n) throw InputError("replay metrics: the per-cycle mode differs in length from the log");
  ReplayMetrics m;
  const Phases p = PhasesOf(t);
  MeasurePhase(p, t.period_s, m);
  MeasureSwing(t, p, transition_window_s, m);
  MeasureSpeedAndTravel(t, truth, m);
  MeasureUserStop(t, truth, m);
  MeasureLimitsAndStops(t, m);
  MeasureSteps(t, p, m);
  return m;
}

nlohmann::json ReplayMetricsJson(const ReplayMetrics& m) {
  nlohmann::json j;
  j["phase_agreement"] = m.phase_agreement;
  j["heel_strike_latency_ms_median"] = m.heel_strike_latency_ms_median;
  j["heel_strike_latency_ms_max"] = m.heel_strike_latency_ms_max;
  j["heel_strikes_true"] = m.heel_strikes_true;
  j["heel_strikes_missed"] = m.heel_strikes_missed;
  j["heel_strikes_extra"] = m.heel_strikes_extra;
  j["swing_force_p95_N"] = XZJson(m.swing_force_p95_N);
  j["swing_force_peak_N"] = XZJson(m.swing_force_peak_N);
  j["swing_force_p95_all_N"] = XZJson(m.swing_force_p95_all_N);
  j["swing_force_peak_all_N"] = XZJson(m.swing_force_peak_all_N);
  j["swing_metrics_basis"] = "steady walking: each foot's swings from its second on (the *_all figures include "
                             "the first, which starts from standing)";
  j["swing_force_rms_N"] = XZJson(m.swing_force_rms_N);
  j["swing_tracking_error_p95_mps"] = m.swing_tracking_error_p95_mps;
  j["transition_tracking_error_peak_mps"] = m.transition_tracking_error_peak_mps;
  j["transition_window_s"] = m.transition_window_s;
  j["walk_speed_true_mps"] = m.walk_speed_true_mps;
  j["walk_speed_est_mps"] = m.walk_speed_est_mps;
  j["walk_speed_steady_window_s"] = {m.walk_speed_steady_from_s, m.walk_speed_steady_to_s};
  j["travel_x_m"] = m.travel_x_m;
  j["travel_z_m"] = m.travel_z_m;
  j["travel_true_x_m"] = m.travel_true_x_m;
  j["travel_true_z_m"] = m.travel_true_z_m;
  if (m.user_stop.stopped)
    j["user_stop"] = {{"walk_end_s", m.user_stop.walk_end_s},
                      {"to_rest_s", m.user_stop.to_rest_s},
                      {"belt_decel_max_mps2", m.user_stop.decel_max_mps2},
                      {"rearmost_x_m", m.user_stop.rearmost_x_m}};
  j["limit_violations"] = m.limit_violations;
  j["safe_stops"] = m.safe_stops;
  j["fault"] = static_cast<int>(m.first_fault);
  j["fault_name"] = control::FaultName(m.first_fault);
  nlohmann::json steps = nlohmann::json::array();
  for (const StepHeight& s : m.steps)
    steps.push_back({{"foot", s.foot == 0 ? "right" : "left"}, {"t_s", s.t_s}, {"ground_z_m", s.ground_z_m},
                     {"platform_z_m", s.platform_z_m}, {"error_m", s.error_m}});
  j["steps"] = steps;
  j["step_height_error_max_m"] = m.step_height_error_max_m;
  return j;
}

}  // namespace forcebot::replay
