// `forcebot size`: actuator sizing from a walking trial (design/size_run). Writes sizing.json,
// sizing_right.csv, sizing_left.csv, sizing.md and profile.yaml into --out, and the report page
// (report.html, report.md and its PNGs, reports/pages) unless --no-report.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "control/common/input_error.hpp"

#include "design/size_run/size_job.hpp"
#include "reports/draw/progress.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/trial_flags.hpp"
#include "reports/pages/sizing_report.hpp"

namespace forcebot::cli {

namespace {

struct SizeFlags {
  TrialFlags trial;
  std::string profile = SourceDir() + "/data/rig/forcebot.yaml";
  std::string catalog = SourceDir() + "/data/catalog";
  std::string load_model = "grf";
  double design_mass_kg = 90.0;
  double ramp_s = 0.1;
  std::string margins_file;
  std::string out = "out/sizing";
  bool no_report = false;
};

int RunSize(const SizeFlags& f) {
  sizing::SizeOptions o;
  o.trial = ResolveTrialFlags(f.trial);
  o.profile_path = f.profile;
  o.catalog_dir = f.catalog;
  o.load.model = sizing::ParseLoadModel(f.load_model);
  o.load.design_mass_kg = f.design_mass_kg;
  o.load.ramp_s = f.ramp_s;
  o.out_dir = f.out;
  if (!f.margins_file.empty()) {
    std::ifstream in(f.margins_file);
    if (!in) throw InputError("--margins " + f.margins_file + ": cannot read");
    std::stringstream text;
    text << in.rdbuf();
    o.margins = sizing::MarginsFromYaml(text.str(), f.margins_file);
  }
  reports::Progress progress("forcebot size", 1 + (f.no_report ? 0 : report_jobs::kSizingReportSteps));
  const sizing::SizeResult r = sizing::RunSizing(o);
  progress.Advance();
  auto written = sizing::WriteSizingOutputs(r);
  std::string report_path;
  if (!f.no_report) {
    report_jobs::ReportOptions ro;
    ro.on_step = [&progress] { progress.Advance(); };
    const auto pages = report_jobs::WriteSizingReport(r, o.out_dir, ro);
    written.insert(written.end(), pages.begin(), pages.begin() + 2);  // report.html, report.md (PNGs beside)
    report_path = pages.front();
  }
  progress.Finish();
  const auto line = [&](const sizing::AxisResult& a) {
    const sizing::Candidate* c = a.selected;
    std::cout << "  axis " << a.axis << ": ";
    if (c)
      std::cout << c->motor << " + " << c->gearbox << " " << c->gear_ratio << ":1, peak motor torque "
                << sizing::FormatNumber(c->figures.peak_motor_torque_Nm) << " N·m, RMS "
                << sizing::FormatNumber(c->figures.rms_motor_torque_Nm) << " N·m, peak motor speed "
                << sizing::FormatNumber(c->figures.peak_motor_speed_rpm) << " rpm, min headroom "
                << sizing::FormatNumber(100 * c->min_margin) << " %\n";
    else
      std::cout << "no candidate passes (see sizing.md)\n";
  };
  std::cout << "forcebot size: " << r.trial.markers_file << " (" << r.trial.walking_speed_mps << " m/s, "
            << r.trial.speed_source << "), design user " << o.load.design_mass_kg << " kg, load model "
            << f.load_model << "\n";
  line(r.x);
  line(r.z);
  std::cout << "  workspace: x " << sizing::FormatNumber(r.x.workspace.demand) << " of "
            << sizing::FormatNumber(r.x.workspace.limit) << " m, z " << sizing::FormatNumber(r.z.workspace.demand)
            << " of " << sizing::FormatNumber(r.z.workspace.limit) << " m: "
            << (r.x.workspace.passes && r.z.workspace.passes ? "fits" : "DOES NOT FIT") << "\n";
  for (const auto& p : written) std::cout << "  wrote " << p << "\n";
  if (!report_path.empty()) std::cout << "  report: " << report_path << "\n";
  return r.passes ? 0 : 3;
}

}  // namespace

void RegisterSize(CLI::App& app, Registry& registry) {
  auto flags = std::make_shared<SizeFlags>();
  CLI::App* cmd = app.add_subcommand(
      "size", "Actuator sizing: replay a walking trial through the Simbody gantry model and size every axis's motor "
              "and gear ratio (exit 3 when no candidate passes on some axis)");
  AddTrialFlags(cmd, flags->trial);
  cmd->add_option("--profile", flags->profile, "rig description (masses, friction, stages, workspace)")
      ->capture_default_str();
  cmd->add_option("--catalog", flags->catalog, "folder with motors.yaml and gearboxes.yaml")->capture_default_str();
  cmd->add_option("--load-model", flags->load_model, "grf (measured GRF scaled to the design user) or ramp (the paper's)")
      ->capture_default_str()
      ->check(CLI::IsMember({"grf", "ramp"}));
  cmd->add_option("--design-mass", flags->design_mass_kg, "design user mass [kg]")->capture_default_str();
  cmd->add_option("--ramp-s", flags->ramp_s, "ramp time of the ramp load model at stance transitions [s]")
      ->capture_default_str();
  cmd->add_option("--margins", flags->margins_file, "YAML with peak_torque, rms_torque, speed, inertia_ratio, workspace_m");
  cmd->add_option("--out", flags->out, "output folder")->capture_default_str();
  cmd->add_flag("--no-report", flags->no_report, "skip the report page (report.html, report.md and its PNGs)");
  registry.Add("size", [flags] { return RunSize(*flags); });
  registry.SetDefault([flags] { return RunSize(*flags); });
}

}  // namespace forcebot::cli
