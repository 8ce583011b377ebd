// `forcebot replay` (closed loop, as fast as the machine allows) and `forcebot rig --backend sim`
// (the same loop in real time): the real controller against the simulated rig whose virtual user
// walks a real trial. Writes log.csv, log.json and replay.json into --out, and the report page (report.html,
// report.md and its PNGs, reports/pages) unless --no-report.
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/stop_signal.hpp"
#include "design/replay/paper_controller.hpp"
#include "design/replay/replay_job.hpp"
#include "reports/draw/progress.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/profile_checks.hpp"
#include "tools/cli/rig_can.hpp"
#include "tools/cli/trial_flags.hpp"
#include "tools/output/output_dir.hpp"
#include "reports/pages/replay_report.hpp"
#include "tools/cli/vr_session.hpp"

namespace forcebot::cli {

namespace {

struct ReplayFlags {
  TrialFlags trial;
  std::string profile = SourceDir() + "/data/rig/forcebot.yaml";
  std::string terrain = "flat";
  std::string speed_mode;
  double walk_speed_mps = 0;
  double time_scale = 1.0;
  std::string bed = "scaled";
  int cycles = 1;
  double duration_s = 0;
  std::uint64_t seed = 1;
  std::string out = "out/replay";
  std::string backend = "sim";
  std::string controller = "profile";
  bool no_report = false;
  VrFlags vr;                 // rig only: --vr-listen
};

void AddReplayFlags(CLI::App* cmd, ReplayFlags& f) {
  AddTrialFlags(cmd, f.trial);
  cmd->add_option("--profile", f.profile, "rig profile (a sizing or fitting output, or data/rig/forcebot.yaml)")
      ->capture_default_str();
  cmd->add_option("--terrain", f.terrain, "flat | slope:DEG | uneven:FILE (one step height in metres per line)")
      ->capture_default_str();
  cmd->add_option("--speed-mode", f.speed_mode, "fixed | dynamic (default: the profile's walking.speed_mode)")
      ->check(CLI::IsMember({"fixed", "dynamic"}));
  cmd->add_option("--walk-speed", f.walk_speed_mps,
                  "fixed walking speed [m/s] (default: the trial's speed / time scale)")
      ->check(bounds::WalkingSpeed());
  cmd->add_option("--time-scale", f.time_scale, "slow the trial down K times (2.8: subject01 at 0.4 m/s)")
      ->capture_default_str()
      ->check(bounds::TimeScale());
  cmd->add_option("--bed", f.bed,
                  "scaled (the trial reshaped to a walker at the run's speed: walk-ratio stride and cadence, GRF "
                  "scaled; design/sim/gait_scaling.hpp) | stretch (the trial --time-scale times slower in time)")
      ->capture_default_str()
      ->check(CLI::IsMember({"scaled", "stretch"}));
  cmd->add_option("--cycles", f.cycles, "walk the trial's first whole gait cycle this many times (steady walking)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  cmd->add_option("--duration", f.duration_s, "loop time to run [s] (default: the slowed trial's length)")
      ->check(bounds::Duration());
  cmd->add_option("--seed", f.seed, "sensor-noise seed")->capture_default_str()->check(bounds::Seed());
  cmd->add_option("--out", f.out, "output folder")->capture_default_str();
  cmd->add_flag("--no-report", f.no_report, "skip the report page (report.html, report.md and its PNGs)");
}

// The profile the run drives, with the paper's controller when asked (replay only). The profile's own gains must
// keep the loop stable for its whole user box (else exit 2, before anything runs); the paper's are run as they
// are, to compare against, and the instability (if any) is a warning in the terminal and in replay.json.
profile::RigProfile ProfileForRun(const ReplayFlags& f, replay::ReplayOptions& o) {
  profile::RigProfile p = profile::LoadProfileOrThrow(f.profile);
  o.controller = f.controller;
  if (f.controller != "paper") {
    CheckAdmittanceStable(p, f.profile);
    return p;
  }
  p = replay::WithPaperController(p);
  o.controller_note = AdmittanceInstability(p, f.profile + " (with the paper's controller)");
  if (!o.controller_note.empty()) std::cerr << "forcebot replay: warning: " << o.controller_note << "\n";
  return p;
}

replay::ReplayOptions Resolve(const ReplayFlags& f, bool realtime, bool dry_run) {
  replay::ReplayOptions o;
  o.trial = ResolveTrialFlags(f.trial);
  o.profile_path = f.profile;
  o.terrain = replay::ParseTerrain(f.terrain);
  o.speed_mode = f.speed_mode;
  o.speed_mps = f.walk_speed_mps;
  o.time_scale = f.time_scale;
  o.bed = f.bed;
  o.cycles = f.cycles;
  o.duration_s = f.duration_s;
  o.seed = f.seed;
  o.out_dir = f.out;
  o.realtime = realtime;
  o.backend = f.backend == "can-sim" ? replay::ReplayOptions::Backend::kCanSim : replay::ReplayOptions::Backend::kSim;
  o.dry_run = dry_run && o.backend == replay::ReplayOptions::Backend::kCanSim;  // sim: nothing to dry-run
  return o;
}

// can-sim: the CAN side of the run (can.json) in a few lines. Returns false if the shutdown did not end disabled.
bool PrintCanRehearsal(const nlohmann::json& c) {
  std::cout << "  CAN start-up " << c["startup_s"].get<double>() << " s (bus time):";
  for (const auto& st : c["startup_steps"]) {
    std::cout << " " << st["step"].get<std::string>() << " " << st["duration_s"].get<double>() << " s;";
  }
  std::cout << "\n";
  for (const auto& b : c["bus_load"]) {
    std::cout << "  bus " << b["bus"].get<std::string>() << ": load measured " << 100.0 * b["measured_load"].get<double>()
              << " %, planned " << 100.0 * b["planned_load"].get<double>() << " %\n";
  }
  const auto& l = c["force_to_command_latency_us"];
  std::cout << "  force-to-command latency median " << l["median"].get<double>() << " us, p99 " << l["p99"].get<double>()
            << " us, max " << l["max"].get<double>() << " us\n"
            << "  shutdown: " << c["stop_outcome"].get<std::string>() << "\n";
  return c["stop_outcome"].get<std::string>() == "disabled";
}

// The figures, each at its precision with its unit.
void PrintReplay(const replay::ReplayResult& r, const char* command) {
  const replay::ReplayMetrics& m = r.metrics;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "forcebot %s: %s, bed %s, time scale %g, terrain %s, %s speed\n"
                "  cycles %llu, realtime factor %.1f, overruns %llu\n"
                "  phase agreement %.4f, heel-strike latency median %.0f ms, max %.0f ms, missed %zu, extra %zu\n"
                "  swing force p95 x %.1f N, z %.1f N; peak x %.1f N, z %.1f N\n"
                "  swing tracking error p95 %.3f m/s, transitions peak %.3f m/s\n"
                "  walking speed true %.3f, estimated %.3f m/s; travel x %.3f m (true %.3f), z %.3f m\n"
                "  limit violations %zu, safe stops %zu (%s)\n",
                command, r.trial_name.c_str(), r.options.bed.c_str(), r.options.time_scale, r.options.terrain.kind.c_str(),
                r.speed_mode.c_str(), static_cast<unsigned long long>(r.loop.cycles), r.loop.realtime_factor,
                static_cast<unsigned long long>(r.loop.overruns), m.phase_agreement, m.heel_strike_latency_ms_median,
                m.heel_strike_latency_ms_max, m.heel_strikes_missed, m.heel_strikes_extra,
                m.swing_force_p95_N.x, m.swing_force_p95_N.z, m.swing_force_peak_N.x, m.swing_force_peak_N.z,
                m.swing_tracking_error_p95_mps, m.transition_tracking_error_peak_mps, m.walk_speed_true_mps,
                m.walk_speed_est_mps, m.travel_x_m, m.travel_true_x_m, m.travel_z_m, m.limit_violations, m.safe_stops,
                control::FaultName(m.first_fault));
  std::cout << buf;
  if (r.options.realtime) {
    std::snprintf(buf, sizeof buf, "  wake-up latency median %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us\n",
                  r.loop.wakeup_median_us, r.loop.wakeup_p99_us, r.loop.wakeup_p999_us, r.loop.wakeup_max_us);
    std::cout << buf;
  }
  if (m.user_stop.stopped) {
    std::snprintf(buf, sizeof buf,
                  "  user stops at %.2f s: belt at rest %.3f s later, deceleration max %.2f m/s^2, rearmost foot %.3f m\n",
                  m.user_stop.walk_end_s, m.user_stop.to_rest_s, m.user_stop.decel_max_mps2, m.user_stop.rearmost_x_m);
    std::cout << buf;
  }
  if (r.options.bed == "scaled") std::cout << "  walker " << sim::GaitScalingSummary(r.gait_scaling) << "\n";
}

int RunReplayCommand(const ReplayFlags& f, bool realtime, bool dry_run = false) {
  if (realtime) {
    for (const auto& w : runtime::SetupRealtime(80)) std::cerr << "forcebot rig: warning: " << w << "\n";
  }
  // rig: live (its log is streamed in place, readable after a crash); replay: a work folder swapped in at the end.
  output::OutputDir out(f.out, realtime ? output::OutputDir::Mode::kLive : output::OutputDir::Mode::kBatch);
  replay::ReplayOptions options = Resolve(f, realtime, dry_run);
  const profile::RigProfile profile = ProfileForRun(f, options);
  options.out_dir = out.Path();
  if (realtime) options.stop = runtime::InstallStopSignalHandlers();  // SIGINT / SIGTERM: safe stop, then outputs
  for (const auto& in : {options.trial.markers_path, options.trial.grf_path, f.profile}) out.AddInput(in);
  reports::Progress progress(realtime ? "forcebot rig" : "forcebot replay",
                             1 + (f.no_report ? 0 : report_jobs::kReplayReportSteps));
  VrSession vr(f.vr, profile, out.Path(), "forcebot rig");
  options.hook = vr.hook();
  const replay::ReplayResult r = replay::RunReplay(profile, options);
  progress.Advance();
  auto written = replay::WriteReplayOutputs(r);
  for (const auto& p : vr.Finish()) written.push_back(p);
  std::string report_path;
  if (!f.no_report) {
    report_jobs::ReportOptions ro;
    ro.on_step = [&progress] { progress.Advance(); };
    const auto pages = report_jobs::WriteReplayReport(r, r.options.out_dir, ro);
    written.insert(written.end(), pages.begin(), pages.begin() + 2);  // report.html, report.md (PNGs beside)
    report_path = pages.front();
  }
  out.Commit();
  progress.Finish();
  const std::string command = realtime ? "rig --backend " + f.backend : std::string("replay");
  PrintReplay(r, command.c_str());
  const bool shutdown_ok = !r.can_report || PrintCanRehearsal(*r.can_report);
  for (const auto& p : written) std::cout << "  wrote " << out.Final(p) << "\n";
  if (!report_path.empty()) std::cout << "  report: " << out.Final(report_path) << "\n";
  return r.metrics.safe_stops == 0 && r.metrics.limit_violations == 0 && shutdown_ok ? 0 : 3;
}

}  // namespace

void RegisterReplay(CLI::App& app, Registry& registry) {
  auto flags = std::make_shared<ReplayFlags>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Closed-loop mocap replay: the real controller at 1 kHz against the simulated rig whose virtual user "
                "walks a trial, as fast as the machine allows (exit 3 on a safe stop or a limit violation)");
  AddReplayFlags(cmd, *flags);
  cmd->add_option("--controller", flags->controller,
                  "profile (the profile's gains and laws) | paper (the paper's: 8 kg / 4 N·s/m, forward Euler, pull-only "
                  "toe-off, no push-off assist, no feed-forward)")
      ->capture_default_str()
      ->check(CLI::IsMember({"profile", "paper"}));
  registry.Add("replay", [flags] { return RunReplayCommand(*flags, false); });

  auto rig_flags = std::make_shared<ReplayFlags>();
  CLI::App* rig = app.add_subcommand(
      "rig", "Run the controller in real time on a backend: sim (the simulated rig with a virtual user), can-sim (the "
             "CAN backend against simulated CAN devices with the simulated rig behind them) or can (the real gantries "
             "over SocketCAN)");
  AddReplayFlags(rig, *rig_flags);
  rig->add_option("--backend", rig_flags->backend, "sim | can-sim | can")
      ->capture_default_str()
      ->check(CLI::IsMember({"sim", "can-sim", "can"}));
  auto dry_run = std::make_shared<bool>(false);
  rig->add_flag("--dry-run", *dry_run,
                "can, can-sim: everything but enabling the drives (interfaces, nodes, configuration, tare); the trial "
                "flags are ignored with --backend can");
  AddVrFlags(rig, rig_flags->vr);
  rig_flags->out = "out/rig";
  registry.Add("rig", [rig_flags, dry_run] {
    if (rig_flags->backend == "can") {
      RigCanOptions o;
      o.profile = rig_flags->profile;
      o.duration_s = rig_flags->duration_s;
      o.dry_run = *dry_run;
      o.out_dir = rig_flags->out;
      o.vr = rig_flags->vr;
      return RunRigCan(o);
    }
    return RunReplayCommand(*rig_flags, true, *dry_run);
  });
}

}  // namespace forcebot::cli
