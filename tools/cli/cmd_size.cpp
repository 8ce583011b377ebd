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
#include "tools/output/output_dir.hpp"
#include "reports/pages/population_report.hpp"
#include "reports/pages/sizing_markdown.hpp"
#include "reports/pages/sizing_report.hpp"
#include "design/size_run/population.hpp"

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
  // Population sizing:
  std::string manifest;
  std::vector<std::string> aggregate;
  int jobs = 1;
  double percentile = -1;  // < 0: the manifest's, else 95
  double walking_speed_mps = 0;  // > 0: the trial(s) reshaped to this speed
  std::string segments;          // all / longest ("": the manifest's, else longest)
};

// --manifest (size every case, then aggregate) or --aggregate (folders sized elsewhere): the envelope,
// population.json / population.md and the page into --out.
// --segments all with one trial: each straight steady segment a case, then the envelope over them.
int RunPopulationSize(const SizeFlags& f, sizing::SizeOptions o) {
  const bool segments_of_one = f.manifest.empty() && f.aggregate.empty();
  if (!segments_of_one && (!f.trial.options.markers_path.empty() || !f.trial.options.grf_path.empty()))
    throw InputError("--manifest / --aggregate size many trials: --trial and --grf do not apply (name them in the manifest)");
  if (!f.manifest.empty() && !f.aggregate.empty()) throw InputError("give --manifest or --aggregate, not both");
  // One transaction for the whole population: the lock on --out, the cases and the envelope written into the
  // work folder, put in place (with manifest.json) only when every case and the envelope were written.
  output::OutputDir out(f.out);
  o.out_dir = out.Path();
  std::vector<std::string> dirs = f.aggregate;
  double p = f.percentile < 0 ? 95 : f.percentile;
  if (!f.manifest.empty() || segments_of_one) {
    sizing::PopulationOverrides overrides;
    overrides.percentile = f.percentile;
    overrides.segments = f.segments;
    if (f.walking_speed_mps > 0) overrides.speeds_mps = {f.walking_speed_mps};
    const sizing::PopulationPlan plan =
        segments_of_one ? sizing::PlanSegments(o) : sizing::PlanPopulation(f.manifest, o, overrides);
    if (!segments_of_one) p = plan.percentile;  // the manifest's, unless --percentile
    std::cout << "forcebot size: " << plan.cases.size() << " cases ("
              << (segments_of_one ? "the straight steady segments of " + o.trial.markers_path : f.manifest)
              << (plan.all_segments && !segments_of_one ? ", every straight steady segment" : "")
              << (plan.walking_speeds_mps.empty() ? "" : ", trials reshaped to the listed walking speeds") << "), "
              << f.jobs << " at a time\n" << std::flush;
    dirs = sizing::RunPopulation(plan, f.jobs, [](const sizing::SizeResult& r) {
      report_jobs::WriteSizingMarkdown(r, r.options.out_dir);  // each case's sizing.md beside its sizing.json
    });
    if (!f.manifest.empty()) out.AddInput(f.manifest);
    for (const sizing::PopulationCase& c : plan.cases)
      for (const auto& in : {c.options.trial.markers_path, c.options.trial.grf_path}) out.AddInput(in);
  }
  for (const auto& d : f.aggregate) out.AddInput(d);
  for (const auto& in : {f.profile, f.catalog, f.margins_file}) out.AddInput(in);
  sizing::Envelope env = sizing::AggregateSizings(dirs, p, sizing::LoadCatalogDir(f.catalog));
  for (sizing::CaseFigures& c : env.cases) c.dir = out.Final(c.dir);  // the cases as named once in place
  auto written = sizing::WriteEnvelope(env, out.Path());
  if (!f.no_report) {
    const auto pages = report_jobs::WritePopulationReport(env, out.Path());
    written.insert(written.end(), pages.begin(), pages.begin() + 2);
  }
  out.Commit();
  std::cout << "forcebot size: population envelope over " << env.cases.size() << " cases, "
            << sizing::PercentileName(p) << "\n";
  for (const sizing::AxisEnvelope* a : {&env.x, &env.z}) {
    std::cout << "  axis " << a->axis << ":";
    for (const sizing::EnvelopeFigure& fig : a->figures)
      if (fig.unit != "N" && fig.unit != "m/s")
        std::cout << " " << fig.name << " " << sizing::FormatNumber(fig.worst) << " " << fig.unit << " worst ("
                  << fig.worst_case << "), " << sizing::FormatNumber(fig.at_percentile) << " at "
                  << sizing::PercentileName(p) << ";";
    std::cout << "\n";
    for (const auto& [what, s] : {std::pair{"worst case", &a->worst_case}, std::pair{"percentile", &a->at_percentile}}) {
      std::cout << "    selection (" << what << "): ";
      if (s->found)
        std::cout << s->motor << " + " << s->gearbox << " " << s->gear_ratio << ":1, passes " << s->cases_passing
                  << " of " << env.cases.size() << " cases, min headroom " << sizing::FormatNumber(100 * s->min_margin)
                  << " %, inertia ratio " << sizing::FormatNumber(s->inertia_ratio) << "\n";
      else
        std::cout << "no candidate covers it\n";
    }
  }
  for (const auto& w : written) std::cout << "  wrote " << out.Final(w) << "\n";
  if (!f.manifest.empty()) std::cout << "  cases in " << out.FinalPath() << "/cases/\n";
  return env.x.worst_case.found && env.z.worst_case.found ? 0 : 3;
}

int RunSize(const SizeFlags& f) {
  sizing::SizeOptions o;
  o.trial = f.manifest.empty() && f.aggregate.empty() ? ResolveTrialFlags(f.trial) : f.trial.options;
  o.profile_path = f.profile;
  o.catalog_dir = f.catalog;
  o.load.model = sizing::ParseLoadModel(f.load_model);
  o.load.design_mass_kg = f.design_mass_kg;
  o.load.ramp_s = f.ramp_s;
  o.out_dir = f.out;
  o.walking_speed_mps = f.walking_speed_mps;
  if (!f.margins_file.empty()) {
    std::ifstream in(f.margins_file);
    if (!in) throw InputError("--margins " + f.margins_file + ": cannot read");
    std::stringstream text;
    text << in.rdbuf();
    o.margins = sizing::MarginsFromYaml(text.str(), f.margins_file);
  }
  if (!f.manifest.empty() || !f.aggregate.empty() || f.segments == "all") return RunPopulationSize(f, o);
  output::OutputDir out(f.out);  // lock, work folder; Commit below puts it in place
  o.out_dir = out.Path();
  reports::Progress progress("forcebot size", 1 + (f.no_report ? 0 : report_jobs::kSizingReportSteps));
  const sizing::SizeResult r = sizing::RunSizing(o);
  progress.Advance();
  auto written = sizing::WriteSizingOutputs(r);
  written.insert(written.begin() + 1, report_jobs::WriteSizingMarkdown(r, o.out_dir));  // after sizing.json
  std::string report_path;
  if (!f.no_report) {
    report_jobs::ReportOptions ro;
    ro.on_step = [&progress] { progress.Advance(); };
    const auto pages = report_jobs::WriteSizingReport(r, o.out_dir, ro);
    written.insert(written.end(), pages.begin(), pages.begin() + 2);  // report.html, report.md (PNGs beside)
    report_path = pages.front();
  }
  for (const auto& in : {o.trial.markers_path, o.trial.grf_path, f.profile, f.catalog, f.margins_file}) out.AddInput(in);
  out.Commit();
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
  const mocap::Trial& t = r.trial;
  std::cout << "  markers: right heel " << t.right_heel << ", right toe " << t.right_toe << ", left heel "
            << t.left_heel << ", left toe " << t.left_toe << " (right heel: " << t.right_heel_source << ")\n";
  if (t.used_stretch >= 0)
    std::cout << "  analysed " << sizing::FormatNumber(t.t0_s) << "-" << sizing::FormatNumber(t.t0_s + t.duration_s)
              << " s of " << sizing::FormatNumber(t.record_begin_s) << "-" << sizing::FormatNumber(t.record_end_s)
              << " s, walking direction " << sizing::FormatNumber(t.heading_deg) << " deg (" << t.heading_source
              << "), " << t.filled_gaps.size() << " gap(s) filled\n";
  for (const std::string& why : t.forced) std::cout << "  WARNING (--force): " << why << "\n";
  if (r.speed_scaling.applied) std::cout << "  walking speed reshaped: " << r.speed_scaling.summary << "\n";
  const std::vector<int> straight = mocap::StraightSegments(t);
  if (straight.size() > 1)
    std::cout << "  sized on one of " << straight.size() << " straight steady segments (--segments all sizes each "
              << "and their envelope; --segment K one)\n";
  line(r.x);
  line(r.z);
  std::cout << "  workspace: x " << sizing::FormatNumber(r.x.workspace.demand) << " of "
            << sizing::FormatNumber(r.x.workspace.limit) << " m, z " << sizing::FormatNumber(r.z.workspace.demand)
            << " of " << sizing::FormatNumber(r.z.workspace.limit) << " m: "
            << (r.x.workspace.passes && r.z.workspace.passes ? "fits" : "DOES NOT FIT") << "\n";
  for (const auto& p : written) std::cout << "  wrote " << out.Final(p) << "\n";
  if (!report_path.empty()) std::cout << "  report: " << out.Final(report_path) << "\n";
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
  cmd->add_option("--design-mass", flags->design_mass_kg, "design user mass [kg]")
      ->capture_default_str()
      ->check(bounds::DesignMass());
  cmd->add_option("--ramp-s", flags->ramp_s, "ramp time of the ramp load model at stance transitions [s]")
      ->capture_default_str()
      ->check(bounds::RampSeconds());
  cmd->add_option("--margins", flags->margins_file, "YAML with peak_torque, rms_torque, speed, inertia_ratio, workspace_m");
  cmd->add_option("--out", flags->out, "output folder")->capture_default_str();
  cmd->add_flag("--no-report", flags->no_report, "skip the report page (report.html, report.md and its PNGs)");
  cmd->add_option("--manifest", flags->manifest,
                  "population sizing: every trial of this manifest (data/mocap/trials.yaml's format) at every design "
                  "mass of its population: map; cases in --out/cases/, the envelope in --out")
      ->check(CLI::ExistingFile);
  cmd->add_option("--aggregate", flags->aggregate,
                  "population envelope from folders of independent size runs (each with a sizing.json)")
      ->expected(1, -1);
  cmd->add_option("--jobs", flags->jobs, "cases sized at a time with --manifest")->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--percentile", flags->percentile,
                  "the envelope's percentile over the cases (0-100]; default: the manifest's, else 95")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--walking-speed", flags->walking_speed_mps,
                  "reshape the trial (with --manifest: every trial) to this walking speed [m/s], with the stride and "
                  "cadence of the subject's walk ratio (design/size_run/speed_scaling.hpp); default: as recorded")
      ->check(CLI::Range(0.1, 5.0));
  cmd->add_option("--segments", flags->segments,
                  "all: size every straight steady walking segment of the trial (or of each manifest trial) as a case "
                  "and their envelope; longest (default, or the manifest's population.segments): the longest")
      ->check(CLI::IsMember({"all", "longest"}));
  cmd->add_option("--segment", flags->trial.options.segment,
                  "size this straight steady segment (0, 1, ... in time order) instead of the longest")
      ->check(CLI::Range(0, 1000));
  registry.Add("size", [flags] { return RunSize(*flags); });
  registry.SetDefault([flags] { return RunSize(*flags); });
}

}  // namespace forcebot::cli
