// `forcebot fit plant | admittance | user-mass`: identify the rig's velocity loops from a rig log, fit the
// admittance gains (Ceres) stable for the whole user range, and the walking-speed estimator's lumped user
// mass. Each writes fit.json and an updated profile.yaml (with provenance) into --out (design/fit);
// `fit plant` and `fit admittance` also write the report page there (reports/pages/fit_report.hpp; --no-report: not).
// `fit admittance` then verifies the fitted gains in closed loop: full replays of the trial against the
// simulated rig for the stiffest and softest users of the profile's range, fitted and paper's gains.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "design/fit/fit_io.hpp"
#include "design/fit/swing_reference.hpp"
#include "design/mocap/trial.hpp"
#include "design/replay/replay_job.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/trial_flags.hpp"
#include "reports/pages/fit_report.hpp"

namespace forcebot::cli {

namespace {

struct FitFlags {
  std::string log;
  std::string axes;
  std::string profile;
  std::string out = "out/fit";
  TrialFlags trial;
  double time_scale = 2.8;
  bool trial_given = false;
  bool verify = true;
  bool report = true;
};

void PrintOutput(const fit::FitOutput& o) {
  if (!o.profile_note.empty()) std::cout << "  profile: " << o.profile_note << "\n";
  for (const auto& c : o.profile_changes) std::cout << "  changed " << c << "\n";
  for (const auto& p : o.written) std::cout << "  wrote " << p << "\n";
}

int RunFitPlant(const FitFlags& f) {
  if (f.log.empty()) throw InputError("fit plant: --log LOG.csv is required");
  const fit::PlantFitReport r = fit::FitPlantFromLog(f.log, fit::ParseAxes(f.axes), f.out, {}, f.profile);
  std::cout << "forcebot fit plant: " << f.log << "\n";
  bool any = false;
  for (const auto& a : r.axes) {
    std::cout << "  " << a.axis << ": " << a.message << "\n";
    any |= a.identifiable;
  }
  PrintOutput(r.output);
  if (f.report) std::cout << "  report: " << report_jobs::WriteFitPlantReport(r, f.out).front() << "\n";
  return any ? 0 : 3;
}

int RunFitUserMass(const FitFlags& f) {
  if (f.log.empty()) throw InputError("fit user-mass: --log LOG.csv is required");
  const fit::UserMassReport r = fit::FitUserMassToDir(f.log, f.out, {}, f.profile);
  std::cout << "forcebot fit user-mass: " << f.log << ": " << r.fit.mass_kg << " kg\n";
  PrintOutput(r.output);
  return 0;
}

// A replay of the trial with this profile and one user corner; returns replay.json's figures.
nlohmann::json VerifyReplay(const profile::RigProfile& p, const mocap::TrialOptions& trial, double time_scale,
                            double k_N_per_m, double c_Ns_per_m, const std::string& dir) {
  profile::RigProfile user_corner = p;
  user_corner.user.leg_stiffness_N_per_m = k_N_per_m;
  user_corner.user.leg_damping_Ns_per_m = c_Ns_per_m;
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/profile.yaml";
  profile::WriteProfile(user_corner, path);
  replay::ReplayOptions o;
  o.trial = trial;
  o.profile_path = path;
  o.time_scale = time_scale;
  o.out_dir = dir;
  const replay::ReplayResult r = replay::RunReplay(o);
  replay::WriteReplayOutputs(r);
  // Sustained oscillation: the swing force's fast part. Per swing and axis, hf = f - (f averaged over
  // 100 ms, centred): the gait's own force (1-3 Hz at this speed) passes the average almost whole, a
  // loop ringing at 5 Hz or faster does not. Its RMS over every swing above 10 N (or a safe stop) counts
  // as sustained oscillation.
  const auto& rows = r.rows;
  const auto half = static_cast<std::size_t>(0.05 / r.profile.control.period_s);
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
        if (phase(i) != 0) { ++i; continue; }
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
  const double hf_rms_N = n_hf ? std::sqrt(hf2 / static_cast<double>(n_hf)) : 0.0;
  nlohmann::json j = {{"leg_stiffness_N_per_m", k_N_per_m},
                      {"leg_damping_Ns_per_m", c_Ns_per_m},
                      {"swing_force_p95_N", r.metrics["swing_force_p95_N"]},
                      {"swing_force_peak_N", r.metrics["swing_force_peak_N"]},
                      {"swing_force_rms_N", r.metrics["swing_force_rms_N"]},
                      {"swing_tracking_error_p95_mps", r.metrics["swing_tracking_error_p95_mps"]},
                      {"safe_stops", r.metrics["safe_stops"]},
                      {"fault_name", r.metrics["fault_name"]},
                      {"swing_force_fast_rms_N", hf_rms_N}};
  j["sustained_oscillation"] = r.metrics["safe_stops"].get<int>() > 0 || hf_rms_N > 10.0;
  return j;
}

int RunFitAdmittance(const FitFlags& f) {
  if (f.profile.empty()) throw InputError("fit admittance: --profile P is required");
  const profile::RigProfile p = profile::LoadProfileOrThrow(f.profile);
  fit::AdmittanceFitOptions o;
  const mocap::TrialOptions trial_options = ResolveTrialFlags(f.trial);
  if (f.trial_given) {
    const mocap::Trial t = mocap::LoadTrial(trial_options);
    std::vector<std::uint8_t> swing(t.right.stance.size());
    for (std::size_t i = 0; i < swing.size(); ++i) swing[i] = t.right.stance[i] ? 0 : 1;
    const std::string name = std::filesystem::path(t.markers_file).filename().string();
    const fit::SwingReferencePair refs = fit::SlowDown(
        fit::SwingReferencesFromTrack(t.right.vx_mps, t.right.vz_mps, swing, 1.0 / t.sample_rate_hz, 0.3, name),
        f.time_scale);
    o.reference_x = refs.x;
    o.reference_z = refs.z;
    std::ostringstream source;
    source << name << " (right foot, slowed " << f.time_scale << "x)";
    o.source = source.str();
  }
  const fit::AdmittanceFitReport r = fit::FitAdmittance(p, o, f.out, f.profile);
  std::cout << "forcebot fit admittance: " << f.profile << "\n"
            << "  x: " << r.fit.x.message << "\n"
            << "  z: " << r.fit.z.message << "\n";
  for (const auto* a : {&r.fit.x, &r.fit.z}) {
    if (!a->explanation.empty()) std::cout << "  " << a->axis << ": " << a->explanation << "\n";
    if (!a->transition.message.empty()) std::cout << "  " << a->axis << " transitions: " << a->transition.message << "\n";
  }
  PrintOutput(r.output);
  if (!f.verify || !r.output.profile_written) {
    if (f.report)
      std::cout << "  report: " << report_jobs::WriteFitAdmittanceReport(r, nlohmann::json(), f.out).front() << "\n";
    return r.fit.x.feasible && r.fit.z.feasible ? 0 : 3;
  }

  // Closed-loop verification with the full simulated rig, fitted vs paper gains, stiffest / softest users.
  const std::string fitted_path = f.out + "/profile.yaml";
  const profile::RigProfile fitted = profile::LoadProfileOrThrow(fitted_path);
  profile::RigProfile paper = fitted;
  for (profile::Axis* a : {&paper.x, &paper.z}) {
    a->admittance.mass_kg = 8.0;
    a->admittance.damping_Ns_per_m = 4.0;
    a->admittance.transition_window_s = 0;
  }
  const auto& u = p.user;
  const std::pair<const char*, std::pair<double, double>> corners[] = {
      {"stiffest", {u.leg_stiffness_max_N_per_m, u.leg_damping_min_Ns_per_m}},
      {"softest", {u.leg_stiffness_min_N_per_m, u.leg_damping_min_Ns_per_m}},
      {"nominal", {u.leg_stiffness_N_per_m, u.leg_damping_Ns_per_m}}};
  nlohmann::json check = nlohmann::json::array();
  bool fitted_ok = true;
  for (const auto& [name, kc] : corners) {
    for (const auto& [label, prof] : {std::pair<std::string, const profile::RigProfile*>{"fitted", &fitted},
                                      std::pair<std::string, const profile::RigProfile*>{"paper", &paper}}) {
      nlohmann::json j = VerifyReplay(*prof, trial_options, f.time_scale, kc.first, kc.second,
                                      f.out + "/verify_" + label + "_" + name);
      j["user"] = name;
      j["gains"] = label;
      if (label == "fitted") fitted_ok &= !j["sustained_oscillation"].get<bool>();
      std::cout << "  closed loop, " << label << " gains, " << name << " user (" << kc.first << " N/m, " << kc.second
                << " N·s/m): swing force p95 x " << j["swing_force_p95_N"]["x"] << " z " << j["swing_force_p95_N"]["z"]
                << " N, " << (j["sustained_oscillation"].get<bool>() ? "SUSTAINED OSCILLATION" : "no sustained oscillation")
                << (j["safe_stops"].get<int>() ? " (safe stop: " + j["fault_name"].get<std::string>() + ")" : "") << "\n";
      check.push_back(j);
    }
  }
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(f.out + "/fit.json"));
  doc["closed_loop_check"] = {{"time_scale", f.time_scale},
                              {"trial", trial_options.markers_path},
                              {"runs", check},
                              {"fitted_gains_ok", fitted_ok}};
  std::ofstream(f.out + "/fit.json") << doc.dump(2) << "\n";
  if (f.report)
    std::cout << "  report: " << report_jobs::WriteFitAdmittanceReport(r, doc["closed_loop_check"], f.out).front() << "\n";
  return r.fit.x.feasible && r.fit.z.feasible && fitted_ok ? 0 : 3;
}

}  // namespace

void RegisterFit(CLI::App& app, Registry& registry) {
  auto flags = std::make_shared<FitFlags>();
  CLI::App* fit = app.add_subcommand("fit", "Gain fitting with Ceres: identify the rig, fit the admittance, feed the profile");
  fit->require_subcommand(1);
  CLI::App* plant = fit->add_subcommand(
      "plant", "Identify each axis's velocity loop (gain, time constant, dead time) from a rig log (exit 3: no axis identifiable)");
  plant->add_option("--log", flags->log, "rig log CSV (forcebot replay / rig writes log.csv)")->required();
  plant->add_option("--axes", flags->axes, "comma list of r_x,r_z,l_x,l_z (default: all)");
  plant->add_option("--profile", flags->profile, "base profile to update (default: the log's log.json)");
  plant->add_option("--out", flags->out, "output folder")->capture_default_str();
  plant->add_flag("!--no-report", flags->report, "skip the report page (report.html + report.md)");
  CLI::App* adm = fit->add_subcommand(
      "admittance", "Fit m_v, c_v per axis: least swing effort, stable for the profile's whole user range; then verify "
                    "in closed loop against the simulated rig (exit 3: infeasible or oscillating)");
  adm->add_option("--profile", flags->profile, "rig profile (the identified plant in velocity_loop)")->required();
  AddTrialFlags(adm, flags->trial);
  adm->add_option("--time-scale", flags->time_scale, "slow the trial K times (2.8: subject01 at 0.4 m/s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  adm->add_flag("!--no-verify", flags->verify, "skip the closed-loop replays");
  adm->add_flag("!--no-report", flags->report, "skip the report page (report.html + report.md)");
  adm->add_option("--out", flags->out, "output folder")->capture_default_str();
  CLI::App* mass = fit->add_subcommand("user-mass", "The lumped user mass for the walking-speed estimator from a quiet-standing stretch of a log");
  mass->add_option("--log", flags->log, "rig log CSV")->required();
  mass->add_option("--profile", flags->profile, "base profile to update (default: the log's log.json)");
  mass->add_option("--out", flags->out, "output folder")->capture_default_str();
  registry.Add("fit", [flags, plant, adm, mass] {
    if (plant->parsed()) return RunFitPlant(*flags);
    if (mass->parsed()) return RunFitUserMass(*flags);
    flags->trial_given = true;  // the trial (default: the shipped subject01) is the swing reference
    (void)adm;
    return RunFitAdmittance(*flags);
  });
}

}  // namespace forcebot::cli
