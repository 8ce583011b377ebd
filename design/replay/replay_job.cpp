#include "design/replay/replay_job.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "control/can/bus_layout.hpp"
#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/core/controller.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/rig_controller.hpp"
#include "design/sim/can_rehearsal.hpp"
#include "design/sim/sim_rig.hpp"
#include "design/sim/user_motion.hpp"

namespace forcebot::replay {

TerrainSpec ParseTerrain(const std::string& spec) {
  TerrainSpec t;
  t.source = spec;
  if (spec.empty() || spec == "flat") return t;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind == "slope") {
    t.kind = "slope";
    char* end = nullptr;
    t.slope_deg = std::strtod(arg.c_str(), &end);
    if (arg.empty() || end != arg.c_str() + arg.size() || !std::isfinite(t.slope_deg) || std::abs(t.slope_deg) > 30)
      throw InputError("--terrain " + spec + ": slope:DEG needs an angle in degrees within +-30");
    return t;
  }
  if (kind == "uneven") {
    t.kind = "uneven";
    std::ifstream in(arg);
    if (arg.empty() || !in) throw InputError("--terrain " + spec + ": cannot read the step-height file '" + arg + "'");
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::stringstream ss(line);
      std::string cell;
      if (!(ss >> cell)) continue;
      char* end = nullptr;
      const double h = std::strtod(cell.c_str(), &end);
      std::string rest;
      if (end != cell.c_str() + cell.size() || !std::isfinite(h) || (ss >> rest))
        throw InputError(arg + ":" + std::to_string(lineno) + ": expected one step height in metres, got '" + line + "'");
      if (std::abs(h) > 0.2)
        throw InputError(arg + ":" + std::to_string(lineno) + ": step height " + cell + " m is beyond +-0.2 m");
      t.step_heights_m.push_back(h);
    }
    if (t.step_heights_m.empty()) throw InputError(arg + ": no step heights in the file");
    if (t.step_heights_m.size() > static_cast<std::size_t>(control::kMaxTerrainSteps))
      throw InputError(arg + ": " + std::to_string(t.step_heights_m.size()) + " steps, at most " +
                       std::to_string(control::kMaxTerrainSteps));
    return t;
  }
  throw InputError("--terrain " + spec + ": expected flat, slope:DEG or uneven:FILE");
}

int CyclesToFill(const mocap::Trial& trial, double trial_s) {
  if (!(trial_s > trial.duration_s)) return 1;
  std::vector<double> strikes;
  for (const auto& e : trial.events)
    if (e.foot == 'R' && e.kind == mocap::GaitEvent::Kind::kHeelStrike) strikes.push_back(e.t_s);
  if (strikes.size() < 2 || !(strikes[1] > strikes[0])) return 1;  // the run then stands at the trial's end
  return std::min(100, static_cast<int>(std::ceil(trial_s / (strikes[1] - strikes[0]))));
}

sim::UserMotion MotionForReplay(const mocap::Trial& trial, int cycles, std::string* note) {
  sim::UserMotion m = sim::UserMotionFromTrial(trial);
  if (cycles <= 1) return m;
  std::vector<double> strikes;
  for (const auto& e : trial.events)
    if (e.foot == 'R' && e.kind == mocap::GaitEvent::Kind::kHeelStrike) strikes.push_back(e.t_s);
  if (strikes.size() < 2)
    throw InputError(trial.markers_file + ": --cycles needs a whole gait cycle (two right heel strikes); the trial has " +
                     std::to_string(strikes.size()));
  const auto& t = m.foot[0].t_s;
  const auto index = [&](double ts) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), ts) - t.begin());
  };
  const std::size_t b = index(strikes[0]), e = index(strikes[1]);
  const std::size_t period = e - b;
  const double dt = t.size() > 1 ? t[1] - t[0] : 1e-3;
  sim::UserMotion out = m;
  double worst = 0;
  for (int f = 0; f < 2; ++f) {
    const sim::FootMotion& in = m.foot[f];
    sim::FootMotion& r = out.foot[f];
    r = sim::FootMotion{};
    const double dx = in.x_m[e] - in.x_m[b], dz = in.z_m[e] - in.z_m[b];
    worst = std::max({worst, std::abs(dx), std::abs(dz)});
    for (int c = 0; c < cycles; ++c)
      for (std::size_t k = 0; k < period; ++k) {
        const std::size_t i = b + k;
        const double w = static_cast<double>(k) / static_cast<double>(period);
        r.t_s.push_back(t[b] + static_cast<double>(c * period + k) * dt);
        r.x_m.push_back(in.x_m[i] - dx * w);
        r.z_m.push_back(in.z_m[i] - dz * w);
        r.vx_mps.push_back(in.vx_mps[i] - dx / (static_cast<double>(period) * dt));
        r.vz_mps.push_back(in.vz_mps[i] - dz / (static_cast<double>(period) * dt));
        r.ax_mps2.push_back(in.ax_mps2[i]);
        r.az_mps2.push_back(in.az_mps2[i]);
        r.grf_x_N.push_back(in.grf_x_N[i]);
        r.grf_z_N.push_back(in.grf_z_N[i]);
        r.grf_valid.push_back(in.grf_valid[i]);
        r.stance.push_back(in.stance[i]);
      }
  }
  out.source = m.source + " (gait cycle " + std::to_string(strikes[0]) + "-" + std::to_string(strikes[1]) + " s x " +
               std::to_string(cycles) + ")";
  if (note) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "gait cycle %.3f-%.3f s repeated %d times; largest end-to-start mismatch %.1f mm "
                                   "(removed as a linear drift per cycle)",
                  strikes[0], strikes[1], cycles, 1e3 * worst);
    *note = buf;
  }
  return out;
}

void CheckCommandedSpeed(double commanded_mps, double trial_speed_mps, double time_scale) {
  if (!(commanded_mps > 0)) return;  // not given: the rig walks at the virtual user's own speed
  const double user_mps = trial_speed_mps / time_scale;
  // The virtual user steps at the trial's speed / K. A belt speed off by more than this slides the stance foot
  // against the platform, about 0.05 m over a 0.6 s stance at 0.03 m/s and 10 %, and the user feels that slide
  // as force: the run would measure the mismatch, not the controller.
  const double tolerance_mps = std::max(kSpeedToleranceMinMps, kSpeedToleranceFraction * user_mps);
  if (std::abs(commanded_mps - user_mps) > tolerance_mps) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "--walk-speed %.3g m/s: the virtual user walks the trial at %.3g m/s (its %.3g m/s / --time-scale "
                  "%.3g); the commanded speed must be within %.2g m/s of it (10 %%, at least 0.03 m/s), or the stance "
                  "foot slides against the platform: give --time-scale %.3g to walk it at %.3g m/s",
                  commanded_mps, user_mps, trial_speed_mps, time_scale, tolerance_mps, trial_speed_mps / commanded_mps,
                  commanded_mps);
    throw InputError(buf);
  }
}

void CheckBed(const std::string& bed) {
  if (bed != "scaled" && bed != "stretch") throw InputError("--bed '" + bed + "': expected scaled or stretch");
}

double UserSpeedMps(const ReplayOptions& o, double trial_speed_mps) {
  return o.bed == "scaled" && o.speed_mps > 0 ? o.speed_mps : trial_speed_mps / o.time_scale;
}

namespace {

// The controller's parameters for this run: the profile's, with the options' speed mode, fixed speed and terrain.
control::ControllerParams ParamsForRun(const profile::RigProfile& profile, const ReplayOptions& o,
                                       const mocap::Trial& trial, const std::string& mode) {
  control::ControllerParams params = control::ParamsFromProfile(profile);
  if (mode == "dynamic") params.speed.mode = control::SpeedMode::kDynamic;
  else if (mode == "fixed") params.speed.mode = control::SpeedMode::kFixed;
  else throw InputError("--speed-mode: '" + mode + "' (expected fixed or dynamic)");
  params.speed.fixed_speed_mps = o.speed_mps > 0 ? o.speed_mps : trial.walking_speed_mps / o.time_scale;
  if (o.bed == "stretch") CheckCommandedSpeed(o.speed_mps, trial.walking_speed_mps, o.time_scale);
  if (params.speed.fixed_speed_mps > params.speed.max_speed_mps + 1e-9 &&
      (params.speed.mode == control::SpeedMode::kFixed || o.speed_mps > 0))  // the cap holds for --walk-speed too
    throw InputError("walking speed " + std::to_string(params.speed.fixed_speed_mps) + " m/s is above the cap " +
                     std::to_string(params.speed.max_speed_mps) +
                     " m/s (walking.max_speed_mps): slow the trial with --time-scale or give --speed");
  if (o.terrain.kind == "slope") control::UseSlopeTerrain(params, o.terrain.slope_deg);
  else if (o.terrain.kind == "uneven")
    control::UseUnevenTerrain(params, o.terrain.step_heights_m.data(), static_cast<int>(o.terrain.step_heights_m.size()),
                              true);
  else control::UseFlatTerrain(params);
  return params;
}

// can-sim: the longest the end of a run may take (stop request -> held -> a short hold), loop time.
constexpr double kEndOfRunMaxS = 3.0;

// The end of a can-sim run, after the measured duration (not logged, not measured): a stop request, the
// supervisor's safe stop (ramp to rest, hold), then the loop ends once held for 0.1 s (or after kEndOfRunMaxS);
// the CAN shutdown sequence follows in the backend's Stop. The truth's travel is kept as it was at the end of the
// measured run.
struct EndOfRun {
  double stop_asked_t_s = -1.0, held_t_s = -1.0;
  double travel_true_x_m = 0.0, travel_true_z_m = 0.0;
  control::StopCause cause = control::StopCause::kNone;  // the supervisor's, at the end
  bool Cycle(double t_s, const sim::SimRig& rig, runtime::RigController& controller,
             const runtime::RigReadings& readings, runtime::RigCommands& commands) noexcept {
    if (stop_asked_t_s < 0) {
      controller.RequestStop(control::StopCause::kEndOfRun);
      stop_asked_t_s = t_s;
      travel_true_x_m = rig.truth().travel_x_m;
      travel_true_z_m = rig.truth().travel_z_m;
    }
    controller.Cycle(t_s, readings, commands);
    cause = controller.output().stop_cause;
    if (controller.output().mode == control::SupervisorMode::kHeld && held_t_s < 0) held_t_s = t_s;
    return !(held_t_s >= 0 && t_s - held_t_s >= 0.1) && t_s - stop_asked_t_s < kEndOfRunMaxS;
  }
};

// The loop: the controller against the started backend (the rig itself, or the CAN rehearsal in front of it) for
// duration_s (then, for can-sim, the end of the run); fills r.rows, r.dropped_rows, r.loop, the per-cycle truth,
// ground and mode, and the measured run's stop cause.
void RunClosedLoop(runtime::RigBackend& backend, sim::SimRig& rig, const control::ControllerParams& params,
                   double duration_s, bool activate, bool end_of_run, ReplayResult& r, EndOfRun& end) {
  const ReplayOptions& o = r.options;  // out_dir (the streamed log) and the stop request (SIGINT / SIGTERM)
  runtime::RigController controller(params, 0.0);
  controller.SetHook(r.options.hook);
  if (activate) controller.RequestActivate();
  runtime::LoopOptions lo;
  lo.period_s = r.profile.control.period_s;
  lo.duration_s = duration_s + (end_of_run ? kEndOfRunMaxS : 0.0);
  lo.realtime = r.options.realtime;
  std::string& run_cause = r.fault_cause;
  const std::size_t cycles = runtime::CheckedLogRows(duration_s, lo.period_s, "the run (--duration / --time-scale)");
  runtime::RigLog log(cycles);
  if (o.realtime) log.StreamTo(o.out_dir + "/log.csv");  // rig: readable up to the last 20 ms after a crash
  for (int f = 0; f < 2; ++f) {
    r.true_stance[f].reserve(cycles);
    r.ground_z_m[f].reserve(cycles);
  }
  r.mode.reserve(cycles);
  auto timer = std::make_unique<runtime::StepTimer>();
  auto wakeup = std::make_unique<runtime::StepTimer>();  // real time: how late each cycle woke
  double stop_t_s = -1.0;
  r.loop = runtime::RunLoop(
      backend,
      [&](double t_s, const runtime::RigReadings& readings, runtime::RigCommands& commands) {
        if (t_s >= duration_s) return end.Cycle(t_s, rig, controller, readings, commands);
        // A stop request (SIGINT / SIGTERM on rig): the supervisor's safe stop with cause signal; ended held.
        const bool stop = o.stop && o.stop->load(std::memory_order_relaxed);
        if (stop && stop_t_s < 0) {
          stop_t_s = t_s;
          controller.RequestStop(control::StopCause::kSignal);
        }
        controller.Cycle(t_s, readings, commands);
        const control::ControllerOutput& out = controller.output();
        // The virtual user lands where the controller's virtual ground will be (terrain).
        for (Foot foot : kFeet) {
          const int f = static_cast<int>(Index(foot));
          if (out.foot[foot].phase == control::Phase::kSwing) rig.SetLandingHeight(f, out.foot[foot].ground_z_m);
        }
        log.Append(runtime::MakeLogRow(readings, out));
        for (Foot foot : kFeet) {
          const std::size_t f = Index(foot);
          r.true_stance[f].push_back(rig.truth().foot[f].stance ? 1 : 0);
          r.ground_z_m[f].push_back(out.foot[foot].ground_z_m);
        }
        r.mode.push_back(static_cast<int>(out.mode));
        if (r.stop_cause == control::StopCause::kNone && out.stop_cause != control::StopCause::kNone) {
          r.stop_cause = out.stop_cause;
          run_cause = out.cause_name;  // (the one allocation of a stopped run; never in a good one)
        }
        return !(stop && (out.mode == control::SupervisorMode::kHeld || t_s - stop_t_s > 5.0));
      },
      lo, *timer, nullptr, wakeup.get());
  r.rows = log.rows();
  r.dropped_rows = log.dropped();
}

ReplayMetrics Measure(const ReplayResult& r, const sim::SimTruth& truth) {
  ReplayTrace t;
  t.rows = &r.rows;
  t.true_stance = r.true_stance;
  t.ground_z_m = r.ground_z_m;
  t.mode = &r.mode;
  t.period_s = r.profile.control.period_s;
  t.x_limits = r.profile.x.limits;
  t.z_limits = r.profile.z.limits;
  t.slope = r.options.terrain.kind == "slope";
  return MeasureReplay(t, {truth.walking_speed_mps, truth.travel_x_m, truth.travel_z_m,
                           r.user_model.active ? r.user_model.duration_s : 1e300},
                       r.options.transition_window_s);
}

}  // namespace

ReplayResult RunReplay(const profile::RigProfile& profile, const ReplayOptions& o) {
  if (!(o.time_scale > 0) || !std::isfinite(o.time_scale)) throw InputError("--time-scale: must be a positive number");
  if (o.duration_s < 0 || !std::isfinite(o.duration_s)) throw InputError("--duration: must be >= 0 s");
  CheckBed(o.bed);
  ReplayResult r;
  r.options = o;
  r.profile = profile;
  const mocap::Trial trial = mocap::LoadTrial(o.trial);
  r.trial_name = std::filesystem::path(trial.markers_file).filename().string();
  r.trial = {trial.markers_file, trial.grf_file, trial.walking_speed_mps, trial.subject_mass_kg};
  if (o.cycles < 1 || o.cycles > 100) throw InputError("--cycles: must be within 1..100");
  const bool scaled = o.bed == "scaled";
  const double user_mps = UserSpeedMps(o, trial.walking_speed_mps);
  // Trial seconds per loop second: 1 / K stretched, the gait's time rate T / T' scaled.
  const double trial_per_loop =
      scaled ? sim::PlanGaitScaling(sim::UserMotionFromTrial(trial), user_mps).time_rate : 1.0 / o.time_scale;
  r.options.cycles = o.cycles > 1 ? o.cycles : CyclesToFill(trial, o.duration_s * trial_per_loop);
  sim::UserMotion motion = MotionForReplay(trial, r.options.cycles, &r.gait_cycles_note);
  if (scaled) {
    r.gait_scaling = sim::PlanGaitScaling(motion, user_mps);
    motion = sim::ScaleGait(motion, r.gait_scaling);
  }
  r.speed_mode = o.speed_mode.empty() ? r.profile.walking.speed_mode : o.speed_mode;
  const control::ControllerParams params = ParamsForRun(r.profile, o, trial, r.speed_mode);
  r.speed_cmd_mps = params.speed.fixed_speed_mps;

  sim::SimOptions so;
  so.time_scale = scaled ? 1.0 : o.time_scale;
  so.seed = o.seed;
  sim::SimRig rig(r.profile, motion, so);
  std::unique_ptr<sim::CanRehearsal> can_sim;
  runtime::RigBackend* backend = &rig;
  if (o.backend == ReplayOptions::Backend::kCanSim) {
    can_sim = std::make_unique<sim::CanRehearsal>(r.profile, can::LoadBusLayout(o.profile_path), rig, o.dry_run);
    backend = can_sim.get();
  }
  std::string error;
  if (!backend->Start(error)) {
    throw std::runtime_error(std::string(can_sim ? "CAN rehearsal" : "simulated rig") + " did not start: " + error);
  }
  EndOfRun end;
  RunClosedLoop(*backend, rig, params, o.duration_s > 0 ? o.duration_s : rig.motion().duration_s, !o.dry_run,
                can_sim != nullptr, r, end);
  backend->Stop();
  r.user_model = rig.user_model();
  sim::SimTruth truth = rig.truth();
  if (can_sim) {
    truth.travel_x_m = end.travel_true_x_m;
    truth.travel_z_m = end.travel_true_z_m;
    auto report = std::make_shared<nlohmann::json>(can_sim->Report());
    (*report)["end_of_run"] = {{"stop_requested_t_s", end.stop_asked_t_s},
                               {"held_t_s", end.held_t_s},
                               {"stop_cause", control::StopCauseName(end.cause)}};
    r.can_report = report;
  }
  r.metrics = Measure(r, truth);
  return r;
}

ReplayResult RunReplay(const ReplayOptions& o) { return RunReplay(profile::LoadProfileOrThrow(o.profile_path), o); }

namespace {

nlohmann::json TrialJson(const ReplayTrial& t) {
  return {{"markers_file", t.markers_file}, {"grf_file", t.grf_file}, {"walking_speed_mps", t.walking_speed_mps},
          {"subject_mass_kg", t.subject_mass_kg}};
}

nlohmann::json TerrainJson(const TerrainSpec& t) {
  return {{"kind", t.kind}, {"slope_deg", t.slope_deg}, {"source", t.source}, {"step_heights_m", t.step_heights_m}};
}

nlohmann::json GaitAtSpeedJson(const sim::GaitAtSpeed& g) {
  return {{"speed_mps", g.speed_mps}, {"stride_m", g.stride_m}, {"step_m", g.step_m},
          {"cadence_steps_per_min", g.cadence_steps_per_min}, {"cycle_s", g.cycle_s}};
}

// Which walker the run used: the stretch (time scale) or the gait-scaled one with its plan.
nlohmann::json BedJson(const ReplayResult& r) {
  if (r.options.bed != "scaled")
    return {{"kind", "stretch"}, {"time_scale", r.options.time_scale},
            {"note", "the trial slowed K times in time: stride and GRF magnitudes kept"}};
  const sim::GaitScaling& g = r.gait_scaling;
  return {{"kind", "scaled"},
          {"summary", sim::GaitScalingSummary(g)},
          {"law", "constant walk ratio (Sekiya & Nagasaki 1998); reshaping and GRF scaling after Hof 1996 "
                  "(design/sim/gait_scaling.hpp)"},
          {"walk_ratio_m_per_step_per_min", g.walk_ratio_m_per_step_per_min},
          {"trial", GaitAtSpeedJson(g.source)},
          {"walker", GaitAtSpeedJson(g.target)},
          {"time_rate", g.time_rate},
          {"length_scale", g.length_scale},
          {"force_x_scale", g.force_x_scale},
          {"force_z_dynamic_scale", g.force_z_dynamic_scale},
          {"swing_trial_s", g.swing_source_s},
          {"swing_walker_s", g.swing_target_s}};
}

// The real-time loop's wake-up latency (loop.hpp): how late each cycle woke after its deadline.
nlohmann::json WakeupJson(const runtime::LoopStats& l) {
  return {{"cycles", l.wakeups},       {"median", l.wakeup_median_us}, {"p99", l.wakeup_p99_us},
          {"p99_9", l.wakeup_p999_us}, {"max", l.wakeup_max_us}};
}

nlohmann::json AdmittanceJson(const profile::Admittance& a) {
  return {{"mass_kg", a.mass_kg}, {"damping_Ns_per_m", a.damping_Ns_per_m}, {"discretisation", a.discretisation}};
}

}  // namespace

nlohmann::json ReplayJson(const ReplayResult& r) {
  nlohmann::json m = ReplayMetricsJson(r.metrics);
  m["overruns"] = r.loop.overruns;
  m["cycles"] = r.loop.cycles;
  m["realtime_factor"] = r.loop.realtime_factor;
  m["step_time_median_us"] = r.loop.step_median_us;
  m["step_time_p99_us"] = r.loop.step_p99_us;
  if (r.options.realtime) m["wakeup_latency_us"] = WakeupJson(r.loop);
  m["terrain"] = TerrainJson(r.options.terrain);
  m["user_model"] = nlohmann::json::parse(sim::UserModelJson(r.user_model));
  m["trial"] = TrialJson(r.trial);
  m["time_scale"] = r.options.time_scale;
  m["bed"] = BedJson(r);
  m["gait_cycles"] = r.options.cycles;
  if (!r.gait_cycles_note.empty()) m["gait_cycles_note"] = r.gait_cycles_note;
  m["speed_mode"] = r.speed_mode;
  m["speed_cmd_mps"] = r.speed_cmd_mps;
  m["stop_cause"] = control::StopCauseName(r.stop_cause);
  m["fault_cause"] = r.fault_cause;
  m["admittance"] = {{"x", AdmittanceJson(r.profile.x.admittance)}, {"z", AdmittanceJson(r.profile.z.admittance)}};
  m["controller"] = r.options.controller;
  if (!r.options.controller_note.empty()) m["controller_note"] = r.options.controller_note;
  return m;
}

nlohmann::json LogSidecarJson(const ReplayResult& r) {
  return {{"format", "forcebot rig log 1"},
          {"columns", std::vector<std::string>(runtime::kRigLogColumns, runtime::kRigLogColumns + runtime::kRigLogNumColumns)},
          {"period_s", r.profile.control.period_s},
          {"backend", r.options.backend == ReplayOptions::Backend::kCanSim ? "can-sim" : "sim"},
          {"versions", {{"forcebot", FORCEBOT_VERSION}}},
          {"profile_file", r.options.profile_path},
          {"profile", profile::ToYaml(r.profile)},
          {"user_model", nlohmann::json::parse(sim::UserModelJson(r.user_model))},
          {"trial", TrialJson(r.trial)},
          {"time_scale", r.options.time_scale},
          {"bed", BedJson(r)},
          {"terrain", TerrainJson(r.options.terrain)},
          {"speed_mode", r.speed_mode},
          {"dropped_rows", r.dropped_rows},
          {"stop_cause", control::StopCauseName(r.stop_cause)},
          {"fault_cause", r.fault_cause},
          {"wakeup_latency_us", r.options.realtime ? WakeupJson(r.loop) : nlohmann::json(nullptr)}};
}

std::vector<std::string> WriteReplayOutputs(const ReplayResult& r) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(r.options.out_dir, ec);
  if (ec) throw InputError("--out " + r.options.out_dir + ": cannot create the folder: " + ec.message());
  const std::string dir = r.options.out_dir;
  std::vector<std::string> written;
  runtime::WriteRigLogCsv(r.rows, dir + "/log.csv");
  written.push_back(dir + "/log.csv");
  for (const auto& [name, doc] : {std::pair<std::string, nlohmann::json>{"log.json", LogSidecarJson(r)},
                                  std::pair<std::string, nlohmann::json>{"replay.json", ReplayJson(r)}}) {
    std::ofstream f(dir + "/" + name);
    if (!f) throw InputError(dir + "/" + name + ": cannot write");
    f << doc.dump(2) << "\n";
    CloseChecked(f, dir + "/" + name);
    written.push_back(dir + "/" + name);
  }
  if (r.can_report) {
    std::ofstream f(dir + "/can.json");
    if (!f) throw InputError(dir + "/can.json: cannot write");
    f << r.can_report->dump(2) << "\n";
    CloseChecked(f, dir + "/can.json");
    written.push_back(dir + "/can.json");
  }
  return written;
}

}  // namespace forcebot::replay
