// `forcebot fit plant | admittance | user-mass`: identify the rig's velocity loops from a rig log, fit the
// admittance gains (Ceres) stable for the whole user range, and the walking-speed estimator's lumped user
// mass. Each writes fit.json and an updated profile.yaml (with provenance) into --out (design/fit);
// `fit plant` and `fit admittance` also write the report page there (reports/pages/fit_report.hpp; --no-report: not).
// `fit admittance` then verifies the fitted gains in closed loop (design/fit/closed_loop_check.hpp): full replays
// of the trial against the simulated rig for the stiffest, softest and nominal users, fitted and paper's gains.
// Each command maps its flags to the library's options, calls one function and prints its typed result.
#include <cstdio>
#include <iostream>
#include <memory>

#include "control/common/input_error.hpp"
#include "design/fit/admittance_job.hpp"
#include "design/fit/fit_io.hpp"
#include "reports/pages/fit_report.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/trial_flags.hpp"
#include "tools/output/output_dir.hpp"

namespace forcebot::cli {

namespace {

struct FitFlags {
  std::string log;
  std::string axes;
  std::string profile;
  std::string out = "out/fit";
  TrialFlags trial;
  double time_scale = 2.8;
  std::string bed = "stretch";
  bool verify = true;
  double oscillation_rms_max_N = fit::ClosedLoopCheckOptions{}.oscillation_rms_max_N;
  bool report = true;
  const output::OutputDir* txn = nullptr;  // --out's transaction (out is its work folder)
};

// A path under the work folder as it is named once the run is committed.
std::string Shown(const FitFlags& f, const std::string& path) { return f.txn ? f.txn->Final(path) : path; }

void PrintOutput(const fit::FitOutput& o, const FitFlags& f) {
  if (!o.profile_note.empty()) std::cout << "  profile: " << o.profile_note << "\n";
  for (const auto& c : o.profile_changes) std::cout << "  changed " << c << "\n";
  for (const auto& p : o.written) std::cout << "  wrote " << Shown(f, p) << "\n";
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
  PrintOutput(r.output, f);
  if (f.report) std::cout << "  report: " << Shown(f, report_jobs::WriteFitPlantReport(r, f.out).front()) << "\n";
  return any ? 0 : 3;
}

int RunFitUserMass(const FitFlags& f) {
  if (f.log.empty()) throw InputError("fit user-mass: --log LOG.csv is required");
  const fit::UserMassReport r = fit::FitUserMassToDir(f.log, f.out, {}, f.profile);
  std::cout << "forcebot fit user-mass: " << f.log << ": " << r.fit.mass_kg << " kg\n";
  PrintOutput(r.output, f);
  return 0;
}

// One line per closed-loop run, figures at their precision with units.
void PrintClosedLoopCheck(const fit::ClosedLoopCheck& check) {
  for (const fit::ClosedLoopRun& run : check.runs) {
    const auto& m = run.metrics;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "  closed loop, %s gains, %s user (%g N/m, %g N·s/m): swing force p95 x %.1f z %.1f N, "
                  "fast-force RMS %.1f N, %s",
                  run.gains.c_str(), run.user.c_str(), run.leg_stiffness_N_per_m, run.leg_damping_Ns_per_m,
                  m.swing_force_p95_N.x, m.swing_force_p95_N.z, run.swing_force_fast_rms_N,
                  run.sustained_oscillation ? "SUSTAINED OSCILLATION" : "no sustained oscillation");
    std::cout << buf;
    if (m.safe_stops > 0) std::cout << " (safe stop: " << control::FaultName(m.first_fault) << ")";
    std::cout << "\n";
  }
}

int RunFitAdmittance(const FitFlags& f) {
  if (f.profile.empty()) throw InputError("fit admittance: --profile P is required");
  fit::AdmittanceJobOptions o;
  o.profile_path = f.profile;
  o.trial = ResolveTrialFlags(f.trial);
  o.time_scale = f.time_scale;
  o.bed = f.bed;
  o.verify = f.verify;
  o.check.oscillation_rms_max_N = f.oscillation_rms_max_N;
  o.out_dir = f.out;
  const fit::AdmittanceJobResult r = fit::RunAdmittanceJob(o);
  const fit::AdmittanceFit& a = r.fit.fit;
  std::cout << "forcebot fit admittance: " << f.profile << "\n"
            << "  x: " << a.x.message << "\n"
            << "  z: " << a.z.message << "\n";
  for (const auto* axis : {&a.x, &a.z}) {
    if (!axis->explanation.empty()) std::cout << "  " << axis->axis << ": " << axis->explanation << "\n";
    if (!axis->transition.message.empty())
      std::cout << "  " << axis->axis << " transitions: " << axis->transition.message << "\n";
  }
  PrintOutput(r.fit.output, f);
  if (r.check) PrintClosedLoopCheck(*r.check);
  if (f.report)
    std::cout << "  report: "
              << Shown(f, report_jobs::WriteFitAdmittanceReport(r.fit, r.check ? &*r.check : nullptr, f.out).front())
              << "\n";
  return r.ok() ? 0 : 3;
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
      ->check(bounds::TimeScale());
  adm->add_option("--bed", flags->bed, "stretch | scaled: the walk the reference and the check replays come from "
                                       "(as replay --bed)")
      ->capture_default_str()
      ->check(CLI::IsMember({"stretch", "scaled"}));
  adm->add_flag("!--no-verify", flags->verify, "skip the closed-loop replays");
  adm->add_option("--oscillation-rms-max", flags->oscillation_rms_max_N,
                  "closed-loop check: swing force RMS above its 100 ms moving average that counts as sustained "
                  "oscillation [N] (default: a quarter of the paper's 40 N swing level)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  adm->add_flag("!--no-report", flags->report, "skip the report page (report.html + report.md)");
  adm->add_option("--out", flags->out, "output folder")->capture_default_str();
  CLI::App* mass = fit->add_subcommand("user-mass", "The lumped user mass for the walking-speed estimator from a quiet-standing stretch of a log");
  mass->add_option("--log", flags->log, "rig log CSV")->required();
  mass->add_option("--profile", flags->profile, "base profile to update (default: the log's log.json)");
  mass->add_option("--out", flags->out, "output folder")->capture_default_str();
  registry.Add("fit", [flags, plant, adm, mass] {
    // --out's transaction: the fit writes into a work folder (with the earlier fit.json carried over, as fits
    // merge), committed in place when the fit has run.
    output::OutputDir out(flags->out);
    out.CarryOver("fit.json");
    FitFlags f = *flags;
    f.out = out.Path();
    f.txn = &out;
    for (const auto& in : {f.log, f.profile, f.trial.options.markers_path, f.trial.options.grf_path}) out.AddInput(in);
    int rc = 0;
    if (plant->parsed()) {
      rc = RunFitPlant(f);
    } else if (mass->parsed()) {
      rc = RunFitUserMass(f);
    } else {
      (void)adm;  // the trial (default: the shipped subject01) is the swing reference and the closed-loop walk
      rc = RunFitAdmittance(f);
    }
    out.Commit();
    return rc;
  });
}

}  // namespace forcebot::cli
