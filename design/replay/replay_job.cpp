#include "design/replay/replay_job.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "control/common/input_error.hpp"
#include "control/common/stats.hpp"
#include "control/core/controller.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/rig_controller.hpp"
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

namespace {


double Max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

// Samples where phase p of one foot changes.
std::vector<std::size_t> Changes(const std::vector<int>& p) {
  std::vector<std::size_t> c;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (p[i] != p[i - 1]) c.push_back(i);
  return c;
}

nlohmann::json Metrics(const ReplayResult& r, const sim::SimRig& rig, const ReplayOptions& o) {
  const auto& rows = r.rows;
  const std::size_t n = rows.size();
  const double period_s = r.profile.control.period_s;
  nlohmann::json m;
  // Phase agreement.
  std::size_t agree = 0;
  std::vector<int> phase[2], truth[2];
  for (int f = 0; f < 2; ++f) {
    phase[f].resize(n);
    truth[f].resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    phase[0][i] = rows[i].r.phase;
    phase[1][i] = rows[i].l.phase;
    for (int f = 0; f < 2; ++f) {
      truth[f][i] = r.true_stance[f][i];
      agree += phase[f][i] == truth[f][i];
    }
  }
  m["phase_agreement"] = n ? static_cast<double>(agree) / static_cast<double>(2 * n) : 0.0;
  // Heel-strike latency: true swing -> stance, then the controller's next swing -> stance within 0.5 s.
  std::vector<double> latency_ms;
  std::size_t missed = 0;
  for (int f = 0; f < 2; ++f)
    for (std::size_t i = 1; i < n; ++i) {
      if (!(truth[f][i] == 1 && truth[f][i - 1] == 0)) continue;
      if (i + static_cast<std::size_t>(0.3 / period_s) >= n) continue;  // too close to the end to be seen
      bool found = false;
      for (std::size_t j = i > 200 ? i - 200 : 1; j < n && j < i + static_cast<std::size_t>(0.5 / period_s); ++j)
        if (phase[f][j] == 1 && phase[f][j - 1] == 0) {
          latency_ms.push_back((static_cast<double>(j) - static_cast<double>(i)) * period_s * 1e3);
          found = true;
          break;
        }
      missed += !found;
    }
  m["heel_strike_latency_ms_median"] = Quantile(latency_ms, 0.5);
  m["heel_strike_latency_ms_max"] = Max(latency_ms);
  m["heel_strikes_true"] = latency_ms.size() + missed;
  m["heel_strikes_missed"] = missed;
  // Swing forces and tracking. Steady walking: from each foot's second swing on (the first swing of a
  // foot starts from standing, before the controller has timed a step of it); the *_all figures include it.
  const auto window = static_cast<std::ptrdiff_t>(o.transition_window_s / period_s + 0.5);
  std::vector<double> fx, fz, track, track_tr, fx_all, fz_all;
  for (int f = 0; f < 2; ++f) {
    // The first true swing of this foot that follows a true stance of at least 0.15 s.
    std::size_t steady_from = n;
    {
      int swings = 0;
      std::size_t stance_run = 0;
      for (std::size_t i = 1; i < n; ++i) {
        stance_run = truth[f][i - 1] == 1 ? stance_run + 1 : 0;
        if (truth[f][i] == 0 && truth[f][i - 1] == 1 && stance_run * period_s >= 0.15 && ++swings == 2) {
          steady_from = i;
          break;
        }
      }
    }
    std::vector<std::uint8_t> near(n, 0);
    for (const std::size_t c : Changes(phase[f]))
      for (std::ptrdiff_t d = -window; d <= window; ++d) {
        const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(c) + d;
        if (k >= 0 && k < static_cast<std::ptrdiff_t>(n)) near[static_cast<std::size_t>(k)] = 1;
      }
    for (std::size_t i = 0; i < n; ++i) {
      const runtime::RigLogFoot& lf = f == 0 ? rows[i].r : rows[i].l;
      if (rows[i].fault != 0) continue;
      if (truth[f][i] == 0) {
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
      else if (phase[f][i] == 0) track.push_back(e);
    }
  }
  m["swing_force_p95_N"] = {{"x", Quantile(fx, 0.95)}, {"z", Quantile(fz, 0.95)}};
  m["swing_force_peak_N"] = {{"x", Max(fx)}, {"z", Max(fz)}};
  m["swing_force_p95_all_N"] = {{"x", Quantile(fx_all, 0.95)}, {"z", Quantile(fz_all, 0.95)}};
  m["swing_force_peak_all_N"] = {{"x", Max(fx_all)}, {"z", Max(fz_all)}};
  m["swing_metrics_basis"] = "steady walking: each foot's swings from its second on (the *_all figures include "
                             "the first, which starts from standing)";
  m["swing_force_rms_N"] = {
      {"x", fx.empty() ? 0.0 : std::sqrt(std::inner_product(fx.begin(), fx.end(), fx.begin(), 0.0) / fx.size())},
      {"z", fz.empty() ? 0.0 : std::sqrt(std::inner_product(fz.begin(), fz.end(), fz.begin(), 0.0) / fz.size())}};
  m["swing_tracking_error_p95_mps"] = Quantile(track, 0.95);
  m["transition_tracking_error_peak_mps"] = Max(track_tr);
  m["transition_window_s"] = o.transition_window_s;
  // Walking speed and travel.
  const double true_speed = rig.truth().walking_speed_mps;
  double est = 0;
  std::size_t est_n = 0;
  for (std::size_t i = n / 2; i < n; ++i) {
    est += rows[i].walk_speed_mps;
    ++est_n;
  }
  m["walk_speed_true_mps"] = true_speed;
  m["walk_speed_est_mps"] = est_n ? est / static_cast<double>(est_n) : 0.0;
  m["walk_speed_steady_window_s"] = {rows.empty() ? 0.0 : rows[n / 2].t_s, rows.empty() ? 0.0 : rows.back().t_s};
  m["travel_x_m"] = n ? rows.back().travel_x_m : 0.0;
  m["travel_z_m"] = n ? rows.back().travel_z_m : 0.0;
  m["travel_true_x_m"] = rig.truth().travel_x_m;
  m["travel_true_z_m"] = rig.truth().travel_z_m;
  // Limits and stops.
  std::size_t violations = 0, stops = 0;
  const auto& lx = r.profile.x.limits;
  const auto& lz = r.profile.z.limits;
  for (std::size_t i = 0; i < n; ++i) {
    bool v = false;
    for (const runtime::RigLogFoot* lf : {&rows[i].r, &rows[i].l})
      v |= lf->x_m < lx.min_m || lf->x_m > lx.max_m || lf->z_m < lz.min_m || lf->z_m > lz.max_m;
    violations += v;
    if (r.mode[i] == static_cast<int>(control::SupervisorMode::kStopping) &&
        (i == 0 || r.mode[i - 1] != static_cast<int>(control::SupervisorMode::kStopping)))
      ++stops;
  }
  m["limit_violations"] = violations;
  m["safe_stops"] = stops;
  int first_fault = 0;
  for (const auto& row : rows)
    if (row.fault != 0) {
      first_fault = row.fault;
      break;
    }
  m["fault"] = first_fault;
  m["fault_name"] = control::FaultName(static_cast<control::FaultCode>(first_fault));
  // Step heights (every terrain): per controller heel strike, the commanded ground and the platform's
  // height over the middle third of that stance.
  nlohmann::json steps = nlohmann::json::array();
  double worst_step_err = 0;
  for (int f = 0; f < 2; ++f) {
    for (std::size_t i = 1; i < n; ++i) {
      if (!(phase[f][i] == 1 && phase[f][i - 1] == 0)) continue;
      std::size_t e = i;
      while (e < n && phase[f][e] == 1) ++e;
      if (e == n || e - i < 30) continue;  // a stance cut by the end of the run, or a blip
      const std::size_t a = i + (e - i) / 3, b = i + 2 * (e - i) / 3;
      double z = 0, g = 0;
      for (std::size_t k = a; k < b; ++k) {
        z += f == 0 ? rows[k].r.z_m : rows[k].l.z_m;
        g += r.ground_z_m[f][k];
      }
      z /= static_cast<double>(b - a);
      g /= static_cast<double>(b - a);
      if (o.terrain.kind != "slope") worst_step_err = std::max(worst_step_err, std::abs(z - g));
      steps.push_back({{"foot", f == 0 ? "right" : "left"}, {"t_s", rows[i].t_s}, {"ground_z_m", g},
                       {"platform_z_m", z}, {"error_m", z - g}});
    }
  }
  m["steps"] = steps;
  m["step_height_error_max_m"] = worst_step_err;
  m["overruns"] = r.loop.overruns;
  m["cycles"] = r.loop.cycles;
  m["realtime_factor"] = r.loop.realtime_factor;
  m["step_time_median_us"] = r.loop.step_median_us;
  m["step_time_p99_us"] = r.loop.step_p99_us;
  m["terrain"] = {{"kind", o.terrain.kind}, {"slope_deg", o.terrain.slope_deg}, {"source", o.terrain.source},
                  {"step_heights_m", o.terrain.step_heights_m}};
  m["user_model"] = nlohmann::json::parse(rig.UserModelJson());
  return m;
}

}  // namespace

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

ReplayResult RunReplay(const ReplayOptions& o) {
  if (!(o.time_scale > 0) || !std::isfinite(o.time_scale)) throw InputError("--time-scale: must be a positive number");
  if (o.duration_s < 0 || !std::isfinite(o.duration_s)) throw InputError("--duration: must be >= 0 s");
  ReplayResult r;
  r.options = o;
  r.profile = profile::LoadProfileOrThrow(o.profile_path);
  const mocap::Trial trial = mocap::LoadTrial(o.trial);
  r.trial_name = std::filesystem::path(trial.markers_file).filename().string();
  if (o.cycles < 1 || o.cycles > 100) throw InputError("--cycles: must be within 1..100");
  std::string cycles_note;
  const sim::UserMotion motion = MotionForReplay(trial, o.cycles, &cycles_note);

  control::ControllerParams params = control::ParamsFromProfile(r.profile);
  const std::string mode = o.speed_mode.empty() ? r.profile.walking.speed_mode : o.speed_mode;
  if (mode == "dynamic") params.speed.mode = control::SpeedMode::kDynamic;
  else if (mode == "fixed") params.speed.mode = control::SpeedMode::kFixed;
  else throw InputError("--speed-mode: '" + mode + "' (expected fixed or dynamic)");
  params.speed.fixed_speed_mps = o.speed_mps > 0 ? o.speed_mps : trial.walking_speed_mps / o.time_scale;
  if (params.speed.fixed_speed_mps > params.speed.max_speed_mps + 1e-9 && params.speed.mode == control::SpeedMode::kFixed)
    throw InputError("walking speed " + std::to_string(params.speed.fixed_speed_mps) + " m/s is above the cap " +
                     std::to_string(params.speed.max_speed_mps) +
                     " m/s (walking.max_speed_mps): slow the trial with --time-scale or give --speed");
  if (o.terrain.kind == "slope") control::UseSlopeTerrain(params, o.terrain.slope_deg);
  else if (o.terrain.kind == "uneven")
    control::UseUnevenTerrain(params, o.terrain.step_heights_m.data(), static_cast<int>(o.terrain.step_heights_m.size()),
                              true);
  else control::UseFlatTerrain(params);

  sim::SimOptions so;
  so.time_scale = o.time_scale;
  so.seed = o.seed;
  sim::SimRig rig(r.profile, motion, so);
  std::string error;
  if (!rig.Start(error)) throw std::runtime_error("simulated rig did not start: " + error);

  runtime::RigController controller(params, 0.0);
  controller.SetHook(o.hook);
  controller.RequestActivate();
  runtime::LoopOptions lo;
  lo.period_s = r.profile.control.period_s;
  lo.duration_s = o.duration_s > 0 ? o.duration_s : rig.motion().duration_s;
  lo.realtime = o.realtime;
  const auto cycles = static_cast<std::size_t>(lo.duration_s / lo.period_s + 1.5);
  runtime::RigLog log(cycles);
  for (int f = 0; f < 2; ++f) {
    r.true_stance[f].reserve(cycles);
    r.ground_z_m[f].reserve(cycles);
  }
  r.mode.reserve(cycles);
  auto timer = std::make_unique<runtime::StepTimer>();
  r.loop = runtime::RunLoop(
      rig,
      [&](double t_s, const runtime::RigReadings& readings, runtime::RigCommands& commands) {
        controller.Cycle(t_s, readings, commands);
        const control::ControllerOutput& out = controller.output();
        // The virtual user lands where the controller's virtual ground will be (terrain).
        for (int f = 0; f < 2; ++f)
          if (out.foot[static_cast<std::size_t>(f)].phase == control::Phase::kSwing)
            rig.SetLandingHeight(f, out.foot[static_cast<std::size_t>(f)].ground_z_m);
        log.Append(runtime::MakeLogRow(readings, out));
        for (int f = 0; f < 2; ++f) {
          r.true_stance[f].push_back(rig.truth().foot[f].stance ? 1 : 0);
          r.ground_z_m[f].push_back(out.foot[static_cast<std::size_t>(f)].ground_z_m);
        }
        r.mode.push_back(static_cast<int>(out.mode));
        return true;
      },
      lo, *timer);
  rig.Stop();
  r.rows = log.rows();
  r.metrics = Metrics(r, rig, o);
  r.metrics["trial"] = {{"markers_file", trial.markers_file}, {"grf_file", trial.grf_file},
                        {"walking_speed_mps", trial.walking_speed_mps}, {"subject_mass_kg", trial.subject_mass_kg}};
  r.metrics["time_scale"] = o.time_scale;
  r.metrics["gait_cycles"] = o.cycles;
  if (!cycles_note.empty()) r.metrics["gait_cycles_note"] = cycles_note;
  r.metrics["speed_mode"] = mode;
  r.metrics["speed_cmd_mps"] = params.speed.fixed_speed_mps;
  r.metrics["admittance"] = {{"x", {{"mass_kg", r.profile.x.admittance.mass_kg},
                                    {"damping_Ns_per_m", r.profile.x.admittance.damping_Ns_per_m},
                                    {"discretisation", r.profile.x.admittance.discretisation}}},
                             {"z", {{"mass_kg", r.profile.z.admittance.mass_kg},
                                    {"damping_Ns_per_m", r.profile.z.admittance.damping_Ns_per_m},
                                    {"discretisation", r.profile.z.admittance.discretisation}}}};
  r.sidecar = {{"format", "forcebot rig log 1"},
               {"columns", std::vector<std::string>(runtime::kRigLogColumns,
                                                    runtime::kRigLogColumns + runtime::kRigLogNumColumns)},
               {"period_s", lo.period_s},
               {"backend", "sim"},
               {"versions", {{"forcebot", FORCEBOT_VERSION}}},
               {"profile_file", o.profile_path},
               {"profile", profile::ToYaml(r.profile)},
               {"user_model", r.metrics["user_model"]},
               {"trial", r.metrics["trial"]},
               {"time_scale", o.time_scale},
               {"terrain", r.metrics["terrain"]},
               {"speed_mode", mode},
               {"dropped_rows", log.dropped()}};
  return r;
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
  for (const auto& [name, doc] : {std::pair<std::string, const nlohmann::json*>{"log.json", &r.sidecar},
                                  std::pair<std::string, const nlohmann::json*>{"replay.json", &r.metrics}}) {
    std::ofstream f(dir + "/" + name);
    if (!f) throw InputError(dir + "/" + name + ": cannot write");
    f << doc->dump(2) << "\n";
    written.push_back(dir + "/" + name);
  }
  return written;
}

}  // namespace forcebot::replay
