// The closed-loop check of fitted admittance gains (see closed_loop_check.hpp).
#include "design/fit/closed_loop_check.hpp"

#include <cmath>
#include <utility>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "design/replay/replay_job.hpp"

namespace forcebot::fit {

double SwingForceFastRms(const std::vector<runtime::RigLogRow>& rows, double period_s, double window_s) {
  if (!(period_s > 0) || !(window_s >= 0) || !std::isfinite(window_s))
    throw InputError("closed-loop check: the fast-force window needs a positive period and a finite width >= 0 s");
  const auto half = static_cast<std::size_t>(0.5 * window_s / period_s);
  double hf2 = 0;
  std::size_t n_hf = 0;
  for (int foot = 0; foot < 2; ++foot)
    for (int axis = 0; axis < 2; ++axis) {
      const auto phase = [&](std::size_t k) { return foot == 0 ? rows[k].r.phase : rows[k].l.phase; };
      const auto force = [&](std::size_t k) {
        const auto& ft = foot == 0 ? rows[k].r : rows[k].l;
        return axis == 0 ? ft.fx_N : ft.fz_N;
      };
      std::size_t i = 0;
      while (i < rows.size()) {
        if (phase(i) != 0) {
          ++i;
          continue;
        }
        std::size_t e = i;
        while (e < rows.size() && phase(e) == 0) ++e;
        for (std::size_t k = i + half; k + half < e; ++k) {
          double mean = 0;
          for (std::size_t m = k - half; m <= k + half; ++m) mean += force(m);
          mean /= static_cast<double>(2 * half + 1);
          hf2 += std::pow(force(k) - mean, 2);
          ++n_hf;
        }
        i = e;
      }
    }
  return n_hf ? std::sqrt(hf2 / static_cast<double>(n_hf)) : 0.0;
}

bool SustainedOscillation(std::size_t safe_stops, double swing_force_fast_rms_N, double oscillation_rms_max_N) {
  return safe_stops > 0 || swing_force_fast_rms_N > oscillation_rms_max_N;
}

namespace {

struct UserCorner {
  const char* name;
  double k_N_per_m, c_Ns_per_m;
};

ClosedLoopRun RunCorner(const profile::RigProfile& gains_profile, const char* gains, const UserCorner& user,
                        const ClosedLoopCheckOptions& o) {
  profile::RigProfile p = gains_profile;
  p.user.leg_stiffness_N_per_m = user.k_N_per_m;
  p.user.leg_damping_Ns_per_m = user.c_Ns_per_m;
  replay::ReplayOptions ro;
  ro.trial = o.trial;
  ro.time_scale = o.time_scale;
  ro.bed = o.bed;  // the bed the fit's swing references come from
  ro.profile_path = std::string("closed-loop check: ") + gains + " gains, " + user.name + " user";
  if (!o.runs_out_dir.empty()) ro.out_dir = o.runs_out_dir + "/verify_" + gains + "_" + user.name;
  const replay::ReplayResult r = replay::RunReplay(p, ro);
  if (!o.runs_out_dir.empty()) replay::WriteReplayOutputs(r);
  ClosedLoopRun run;
  run.user = user.name;
  run.gains = gains;
  run.leg_stiffness_N_per_m = user.k_N_per_m;
  run.leg_damping_Ns_per_m = user.c_Ns_per_m;
  run.metrics = r.metrics;
  run.swing_force_fast_rms_N = SwingForceFastRms(r.rows, r.profile.control.period_s, o.fast_force_window_s);
  run.sustained_oscillation =
      SustainedOscillation(r.metrics.safe_stops, run.swing_force_fast_rms_N, o.oscillation_rms_max_N);
  return run;
}

}  // namespace

ClosedLoopCheck CheckClosedLoop(const profile::RigProfile& fitted, const ClosedLoopCheckOptions& o) {
  if (!(o.oscillation_rms_max_N > 0) || !std::isfinite(o.oscillation_rms_max_N))
    throw InputError("--oscillation-rms-max: must be a positive force in N");
  profile::RigProfile paper = fitted;
  for (profile::Axis* a : {&paper.x, &paper.z}) {
    a->admittance.mass_kg = o.paper.mass_kg;
    a->admittance.damping_Ns_per_m = o.paper.damping_Ns_per_m;
    a->admittance.transition_window_s = 0;
  }
  const auto& u = fitted.user;
  const UserCorner corners[] = {{"stiffest", u.leg_stiffness_max_N_per_m, u.leg_damping_min_Ns_per_m},
                                {"softest", u.leg_stiffness_min_N_per_m, u.leg_damping_min_Ns_per_m},
                                {"nominal", u.leg_stiffness_N_per_m, u.leg_damping_Ns_per_m}};
  ClosedLoopCheck check;
  check.time_scale = o.time_scale;
  check.bed = o.bed;
  check.trial = o.trial.markers_path;
  check.oscillation_rms_max_N = o.oscillation_rms_max_N;
  check.fitted_gains_ok = true;
  for (const UserCorner& c : corners)
    for (const auto& [label, prof] : {std::pair<const char*, const profile::RigProfile*>{"fitted", &fitted},
                                      std::pair<const char*, const profile::RigProfile*>{"paper", &paper}}) {
      check.runs.push_back(RunCorner(*prof, label, c, o));
      if (check.runs.back().gains == "fitted") check.fitted_gains_ok &= !check.runs.back().sustained_oscillation;
    }
  return check;
}

nlohmann::json ClosedLoopCheckJson(const ClosedLoopCheck& check) {
  nlohmann::json runs = nlohmann::json::array();
  for (const ClosedLoopRun& r : check.runs) {
    const replay::ReplayMetrics& m = r.metrics;
    runs.push_back({{"user", r.user},
                    {"gains", r.gains},
                    {"leg_stiffness_N_per_m", r.leg_stiffness_N_per_m},
                    {"leg_damping_Ns_per_m", r.leg_damping_Ns_per_m},
                    {"swing_force_p95_N", {{"x", m.swing_force_p95_N.x}, {"z", m.swing_force_p95_N.z}}},
                    {"swing_force_peak_N", {{"x", m.swing_force_peak_N.x}, {"z", m.swing_force_peak_N.z}}},
                    {"swing_force_rms_N", {{"x", m.swing_force_rms_N.x}, {"z", m.swing_force_rms_N.z}}},
                    {"swing_tracking_error_p95_mps", m.swing_tracking_error_p95_mps},
                    {"safe_stops", m.safe_stops},
                    {"fault_name", control::FaultName(m.first_fault)},
                    {"swing_force_fast_rms_N", r.swing_force_fast_rms_N},
                    {"sustained_oscillation", r.sustained_oscillation}});
  }
  return {{"time_scale", check.time_scale},
          {"bed", check.bed},
          {"trial", check.trial},
          {"oscillation_rms_max_N", check.oscillation_rms_max_N},
          {"runs", runs},
          {"fitted_gains_ok", check.fitted_gains_ok}};
}

}  // namespace forcebot::fit
