// fit.json, the updated profile and the fitting commands' entry points (see fit_io.hpp).
#include "design/fit/fit_io.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/profile/profile_io.hpp"
#include "control/runtime/rig_log.hpp"

namespace forcebot::fit {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A number for JSON: null when not finite or a "never" sentinel (>= 1e9, e.g. no gain crossover).
json Jn(double v) { return (std::isfinite(v) && std::fabs(v) < 1e9) ? json(v) : json(nullptr); }

std::string Num(double a, int sig) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", sig, a);
  return buf;
}

// Sets (or adds) the provenance note of `key`.
void SetNote(profile::RigProfile& p, const std::string& key, const std::string& source, bool verified = false) {
  for (profile::SourceNote& s : p.sources)
    if (s.key == key) {
      s.source = source;
      s.verified = verified;
      return;
    }
  p.sources.push_back({key, source, verified});
}

void CheckValid(const profile::RigProfile& p, const std::string& what) {
  const std::vector<profile::Problem> problems = profile::ValidateProfile(p);
  if (!problems.empty())
    throw InputError(what + ": the updated profile has problems:\n" + profile::FormatProblems(problems, "profile.yaml"));
}

// The base profile: the given path, else the sidecar log.json's `profile` beside the log.
bool BaseProfile(const std::string& profile_path, const std::string& log_path, profile::RigProfile& out,
                 std::string& note) {
  if (!profile_path.empty()) {
    out = profile::LoadProfileOrThrow(profile_path);
    note = "base profile: " + profile_path;
    return true;
  }
  if (log_path.empty()) {
    note = "profile.yaml not written: no base profile given";
    return false;
  }
  fs::path side = fs::path(log_path).parent_path() / "log.json";
  const std::string stem = fs::path(log_path).stem().string();
  if (!fs::exists(side)) side = fs::path(log_path).parent_path() / (stem + ".json");
  if (!fs::exists(side)) {
    note = "profile.yaml not written: no base profile (give one, or keep the replay's log.json beside " + log_path + ")";
    return false;
  }
  json j;
  try {
    std::ifstream f(side);
    j = json::parse(f);
  } catch (const std::exception& e) {
    throw InputError(side.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("profile") || !j["profile"].is_string()) {
    note = "profile.yaml not written: " + side.string() + " has no `profile` (YAML text)";
    return false;
  }
  const profile::LoadResult r = profile::LoadProfileFromString(j["profile"].get<std::string>(), side.string() + ":profile");
  if (!r.ok())
    throw InputError(side.string() + ": its profile has problems:\n" + profile::FormatProblems(r.problems, side.string()));
  out = r.profile;
  note = "base profile: the `profile` of " + side.string();
  return true;
}

void EnsureDir(const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw InputError("--out " + out_dir + ": cannot create the folder" + (ec ? ": " + ec.message() : std::string()));
}

// Merges `sections` into out_dir/fit.json (keeping the other sections of an existing one) and writes it.
std::string WriteFitJson(const std::string& out_dir, const json& sections) {
  const std::string path = (fs::path(out_dir) / "fit.json").string();
  json doc = json::object();
  if (fs::exists(path)) {
    try {
      std::ifstream f(path);
      doc = json::parse(f);
      if (!doc.is_object()) doc = json::object();
    } catch (const std::exception&) {
      doc = json::object();  // an unreadable old fit.json is replaced, not merged
    }
  }
  for (auto it = sections.begin(); it != sections.end(); ++it) doc[it.key()] = it.value();
  doc["format"] = "forcebot fit 1";
  WriteFileChecked(path, doc.dump(2) + "\n");
  return path;
}

// Writes the profile, re-loads it and checks nothing changed on the way (the controller loads it unchanged).
std::string WriteCheckedProfile(const profile::RigProfile& p, const std::string& out_dir) {
  const std::string path = (fs::path(out_dir) / "profile.yaml").string();
  profile::WriteProfile(p, path);
  const profile::LoadResult back = profile::LoadProfile(path);
  if (!back.ok()) throw InputError(path + ": written but does not load:\n" + profile::FormatProblems(back.problems, path));
  const std::vector<std::string> diff = profile::ProfileDifferences(p, back.profile);
  if (!diff.empty()) throw InputError(path + ": written but re-loads differently at " + diff.front());
  return path;
}

json ModelJson(const AxisLoopParams& m) {
  return {{"period_s", m.period_s},
          {"plant_gain", m.plant_gain},
          {"plant_tau_s", m.plant_tau_s},
          {"plant_delay_s", m.plant_delay_s},
          {"rubber_stiffness_N_per_m", m.rubber_stiffness_N_per_m},
          {"rubber_damping_Ns_per_m", m.rubber_damping_Ns_per_m},
          {"sensor_latency_cycles", m.sensor_latency_cycles},
          {"plate_mass_kg", m.plate_mass_kg},
          {"leg_mass_kg", m.leg_mass_kg},
          {"nominal_leg_stiffness_N_per_m", m.leg_stiffness_N_per_m},
          {"nominal_leg_damping_Ns_per_m", m.leg_damping_Ns_per_m}};
}

json StabilityJson(const StabilityReport& s) {
  return {{"stability_margin", Jn(s.stability_margin)},
          {"margin_exact_delay", Jn(s.margin_exact_delay)},
          {"margin_whole_cycle_delay", Jn(s.margin_whole_cycle_delay)},
          {"min_damping_ratio", Jn(s.min_damping_ratio)},
          {"gain_margin_dB", Jn(s.gain_margin_dB)},
          {"phase_margin_deg", Jn(s.phase_margin_deg)},
          {"margin_at_required_gain_margin", Jn(s.margin_at_gain_margin)},
          {"worst_user", {{"leg_stiffness_N_per_m", s.worst_k_N_per_m}, {"leg_damping_Ns_per_m", s.worst_c_Ns_per_m}}},
          {"worst_pole_hz", Jn(s.worst_pole_hz)},
          {"stable", s.stable},
          {"checks", s.checks}};
}

json GainsJson(const GainSet& g) {
  return {{"mass_kg", g.mass_kg},
          {"damping_Ns_per_m", g.damping_Ns_per_m},
          {"transition_mass_kg", g.transition_mass_kg},
          {"transition_damping_Ns_per_m", g.transition_damping_Ns_per_m},
          {"transition_window_s", g.transition_window_s}};
}

// Inverse-variance mean of the identifiable feet of one profile axis.
struct Combined {
  bool any = false;
  double gain = 0, tau_s = 0, delay_s = 0;
  std::string text;
};
Combined Combine(const std::vector<PlantFit>& fits, const std::string& profile_axis) {
  Combined c;
  double wg = 0, wt = 0, wd = 0;
  for (const PlantFit& f : fits) {
    if (!f.identifiable || ColumnsForAxis(f.axis).profile_axis != profile_axis) continue;
    auto w = [](double sd, double floor) { return 1.0 / std::pow(std::max(sd, floor), 2); };
    const double a = w(f.gain_std, 1e-6), b = w(f.tau_s_std, 1e-7), d = w(f.delay_s_std, 1e-7);
    c.gain += a * f.model.gain;
    c.tau_s += b * f.model.tau_s;
    c.delay_s += d * f.model.delay_s;
    wg += a;
    wt += b;
    wd += d;
    c.text += (c.any ? "; " : "") + f.axis + ": K " + Num(f.model.gain, 4) + ", tau " + Num(f.model.tau_s * 1e3, 4) +
              " +- " + Num(f.tau_s_std * 1e3, 2) + " ms, delay " + Num(f.model.delay_s * 1e3, 4) + " +- " +
              Num(f.delay_s_std * 1e3, 2) + " ms, nrmse " + Num(f.nrmse, 3);
    c.any = true;
  }
  if (c.any) {
    c.gain /= wg;
    c.tau_s /= wt;
    c.delay_s /= wd;
  }
  return c;
}

}  // namespace

std::string TodayUtc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

json PlantFitJson(const PlantFit& f) {
  return {{"gain", f.model.gain},
          {"tau_s", f.model.tau_s},
          {"delay_s", f.model.delay_s},
          {"delay_cycles", f.dt_s > 0 ? json(f.model.delay_s / f.dt_s) : json(nullptr)},
          {"gain_std", f.gain_std},
          {"tau_s_std", f.tau_s_std},
          {"delay_s_std", f.delay_s_std},
          {"nrmse", Jn(f.nrmse)},
          {"identifiable", f.identifiable},
          {"fitted", f.fitted},
          {"message", f.message},
          {"samples_used", f.samples_used},
          {"segments", f.segments},
          {"command_std_mps", f.command_std_mps},
          {"command_rms_frequency_hz", f.command_rms_frequency_hz},
          {"noise_scale_mps", f.noise_scale_mps},
          {"huber_delta_mps", f.huber_delta_mps},
          {"covariance_ok", f.covariance_ok},
          {"iterations", f.iterations},
          {"crosscorr_lag_cycles", f.crosscorr_lag_cycles},
          {"initial", {{"gain", f.initial.gain}, {"tau_s", f.initial.tau_s}, {"delay_s", f.initial.delay_s}}},
          {"method", "output error (simulated model over each valid segment), Huber loss, Ceres LM; exact ZOH with "
                     "fractional delay; covariance by ceres::Covariance scaled by the residual variance"}};
}

namespace {

json CornersJson(const AxisAdmittanceFit& f) {
  json corners = json::array();
  const char* names[4] = {"k_min,c_min", "k_min,c_max", "k_max,c_min", "k_max,c_max"};
  for (std::size_t i = 0; i < f.corner_swing_force_rms_N.size() && i < 4; ++i)
    corners.push_back({{"user", names[i]}, {"swing_force_rms_N", Jn(f.corner_swing_force_rms_N[i])}});
  return corners;
}

json GridJson(const AxisAdmittanceFit& f) {
  json grid = {{"mass_kg", f.grid.mass_kg},
               {"damping_Ns_per_m", f.grid.damping_Ns_per_m},
               {"layout", "row-major over (damping, mass): index = i_damping * len(mass_kg) + i_mass"}};
  json eff = json::array(), mar = json::array(), zet = json::array(), fea = json::array();
  for (std::size_t i = 0; i < f.grid.swing_force_rms_N.size(); ++i) {
    eff.push_back(Jn(f.grid.swing_force_rms_N[i]));
    mar.push_back(Jn(f.grid.stability_margin[i]));
    zet.push_back(Jn(f.grid.min_damping_ratio[i]));
    fea.push_back(f.grid.feasible[i] != 0);
  }
  grid["swing_force_rms_N"] = eff;
  grid["stability_margin"] = mar;
  grid["min_damping_ratio"] = zet;
  grid["feasible"] = fea;
  return grid;
}

json UserBoxJson(const AxisAdmittanceFit& f) {
  return {{"leg_stiffness_min_N_per_m", f.box.k_min_N_per_m},
          {"leg_stiffness_max_N_per_m", f.box.k_max_N_per_m},
          {"leg_damping_min_Ns_per_m", f.box.c_min_Ns_per_m},
          {"leg_damping_max_Ns_per_m", f.box.c_max_Ns_per_m},
          {"leg_stiffness_N_per_m", f.box.k_nominal_N_per_m},
          {"leg_damping_Ns_per_m", f.box.c_nominal_Ns_per_m}};
}

json TransitionJson(const TransitionOffer& t) {
  return {{"offered", t.offered},
          {"gains", GainsJson(t.gains)},
          {"window_s", t.window_s},
          {"peak_without_N", Jn(t.peak_without_N)},
          {"peak_with_N", Jn(t.peak_with_N)},
          {"reduction", Jn(t.reduction)},
          {"rms_without_N", Jn(t.rms_without_N)},
          {"rms_with_N", Jn(t.rms_with_N)},
          {"candidates", t.candidates},
          {"message", t.message}};
}

json NominalUserJson(const NominalUserFit& n) {
  return {{"feasible", n.feasible},
          {"gains", GainsJson(n.fitted)},
          {"swing_force_rms_N", Jn(n.swing_force_rms_N)},
          {"stability_margin", Jn(n.stability_margin)},
          {"min_damping_ratio", Jn(n.min_damping_ratio)},
          {"paper_swing_force_rms_N", Jn(n.paper_swing_force_rms_N)},
          {"paper_stability_margin", Jn(n.paper_stability_margin)},
          {"paper_min_damping_ratio", Jn(n.paper_min_damping_ratio)},
          {"method", "grid only, stability for the nominal user alone"}};
}

}  // namespace

json AdmittanceAxisJson(const AxisAdmittanceFit& f) {
  return {{"mass_kg", f.fitted.mass_kg},
          {"damping_Ns_per_m", f.fitted.damping_Ns_per_m},
          {"transition_mass_kg", f.fitted.transition_mass_kg},
          {"transition_damping_Ns_per_m", f.fitted.transition_damping_Ns_per_m},
          {"transition_window_s", f.fitted.transition_window_s},
          {"discretisation", f.discretisation},
          {"swing_force_rms_N", Jn(f.effort.swing_force_rms_N)},
          {"swing_force_peak_N", Jn(f.effort.swing_force_peak_N)},
          {"transition_force_peak_N", Jn(f.effort.transition_force_peak_N)},
          {"stability_margin", Jn(f.stability.stability_margin)},
          {"min_damping_ratio", Jn(f.stability.min_damping_ratio)},
          {"gain_margin_dB", Jn(f.stability.gain_margin_dB)},
          {"phase_margin_deg", Jn(f.stability.phase_margin_deg)},
          {"stability", StabilityJson(f.stability)},
          {"verification_box_grid_5x5", StabilityJson(f.verification)},
          {"corner_swing_force_rms_N", CornersJson(f)},
          {"paper_mass_kg", f.paper.mass_kg},
          {"paper_damping_Ns_per_m", f.paper.damping_Ns_per_m},
          {"paper_swing_force_rms_N", Jn(f.paper_effort.swing_force_rms_N)},
          {"paper_swing_force_peak_N", Jn(f.paper_effort.swing_force_peak_N)},
          {"paper_transition_force_peak_N", Jn(f.paper_effort.transition_force_peak_N)},
          {"paper_stability_margin", Jn(f.paper_stability.stability_margin)},
          {"paper_min_damping_ratio", Jn(f.paper_stability.min_damping_ratio)},
          {"paper_gain_margin_dB", Jn(f.paper_stability.gain_margin_dB)},
          {"paper_phase_margin_deg", Jn(f.paper_stability.phase_margin_deg)},
          {"paper_stability", StabilityJson(f.paper_stability)},
          {"required", {{"stability_margin", f.required_margin},
                        {"min_damping_ratio", f.required_damping_ratio},
                        {"gain_margin_dB", f.required_gain_margin_dB}}},
          {"feasible", f.feasible},
          {"lower_effort_than_paper", f.lower_effort_than_paper},
          {"margin_at_least_paper", f.margin_at_least_paper},
          {"explanation", f.explanation},
          {"method", f.method},
          {"refined", f.refined},
          {"refine_iterations", f.refine_iterations},
          {"evaluations", f.evaluations},
          {"model", ModelJson(f.model)},
          {"user_box", UserBoxJson(f)},
          {"reference_source", f.reference_source},
          {"toe_off", f.toe_off_note},
          {"transition", TransitionJson(f.transition)},
          {"nominal_user", NominalUserJson(f.nominal_user)},
          {"grid", GridJson(f)},
          {"message", f.message}};
}

json UserMassJson(const UserMassFit& f) {
  return {{"mass_kg", f.mass_kg},
          {"mass_sem_kg", f.mass_sem_kg},
          {"mass_ci95_kg", f.mass_ci95_kg},
          {"mass_spread_kg", f.mass_spread_kg},
          {"t_start_s", f.t_start_s},
          {"t_end_s", f.t_end_s},
          {"duration_s", f.duration_s},
          {"samples", f.samples},
          {"source", f.source},
          {"message", f.message},
          {"method", "longest quiet double-stance stretch: m = -mean(f_z,r + f_z,l) / g; batch-means 95 % interval"}};
}

std::vector<std::string> ApplyPlantFit(profile::RigProfile& p, const std::vector<PlantFit>& fits,
                                       const std::string& source, const std::string& date) {
  std::vector<std::string> changed;
  for (const char* ax : {"x", "z"}) {
    const Combined c = Combine(fits, ax);
    if (!c.any) continue;
    profile::VelocityLoop& v = std::string(ax) == "x" ? p.x.velocity_loop : p.z.velocity_loop;
    const std::string key = std::string("axes.") + ax + ".velocity_loop.";
    v.gain = c.gain;
    v.tau_s = c.tau_s;
    v.delay_s = c.delay_s;
    v.provenance = "fit plant: " + source + " " + date + " (" + c.text + ")";
    const std::string note = "fit plant from " + source + " (" + date + "), inverse-variance mean of " + c.text;
    for (const char* f : {"gain", "tau_s", "delay_s"}) {
      SetNote(p, key + f, note);
      changed.push_back(key + f);
    }
    changed.push_back(key + "provenance");
  }
  CheckValid(p, "fit plant");
  return changed;
}

std::vector<std::string> ApplyAdmittanceFit(profile::RigProfile& p, const AdmittanceFit& fit,
                                            const std::string& source, const std::string& date) {
  std::vector<std::string> changed;
  for (const AxisAdmittanceFit* f : {&fit.x, &fit.z}) {
    profile::Admittance& a = f->axis == 'z' ? p.z.admittance : p.x.admittance;
    const std::string key = std::string("axes.") + f->axis + ".admittance.";
    const std::string quality = "swing force rms " + Num(f->effort.swing_force_rms_N, 4) + " N (paper 8/4: " +
                                Num(f->paper_effort.swing_force_rms_N, 4) + " N), margin " +
                                Num(f->stability.stability_margin, 3) + ", damping ratio " +
                                Num(f->stability.min_damping_ratio, 3) + ", gain margin " +
                                Num(f->stability.gain_margin_dB, 3) + " dB over the user box";
    if (!f->feasible) {
      a.provenance = "fit admittance " + date + ": no gains met the requirements (" + f->explanation + "); kept: " +
                     a.provenance;
      changed.push_back(key + "provenance");
      continue;
    }
    a.mass_kg = f->fitted.mass_kg;
    a.damping_Ns_per_m = f->fitted.damping_Ns_per_m;
    a.transition_mass_kg = f->fitted.transition_mass_kg;
    a.transition_damping_Ns_per_m = f->fitted.transition_damping_Ns_per_m;
    a.transition_window_s = f->fitted.transition_window_s;
    a.discretisation = f->discretisation;
    a.provenance = "fit admittance: " + source + " " + date + ": " + quality;
    const std::string note = "fit admittance (" + date + ", " + f->reference_source + "): " + quality;
    for (const char* k : {"mass_kg", "damping_Ns_per_m", "transition_mass_kg", "transition_damping_Ns_per_m",
                          "transition_window_s"}) {
      changed.push_back(key + k);
    }
    SetNote(p, key + "mass_kg", note);
    SetNote(p, key + "damping_Ns_per_m", note);
    changed.push_back(key + "discretisation");
    changed.push_back(key + "provenance");
  }
  CheckValid(p, "fit admittance");
  return changed;
}

std::vector<std::string> ApplyUserMassFit(profile::RigProfile& p, const UserMassFit& f, const std::string& date) {
  p.walking.user_mass_kg = f.mass_kg;
  SetNote(p, "walking.user_mass_kg",
          "fit user-mass from " + f.source + " (" + date + "): " + f.message);
  CheckValid(p, "fit user-mass");
  return {"walking.user_mass_kg"};
}

PlantFitReport FitPlantFromLog(const std::string& log_path, const std::vector<std::string>& axes_in,
                               const std::string& out_dir, const PlantFitOptions& options,
                               const std::string& profile_path) {
  const std::vector<std::string> axes = axes_in.empty() ? ParseAxes("") : axes_in;
  runtime::RigLogReadOptions ro;
  ro.required = RequiredPlantColumns(axes);
  const runtime::RigLogTable log = runtime::ReadRigLogCsv(log_path, ro);
  PlantFitReport r;
  r.log_path = log_path;
  r.dt_s = log.dt_s;
  for (const std::string& a : axes) r.axes.push_back(FitPlantAxis(log, a, options));
  EnsureDir(out_dir);
  const std::string date = TodayUtc();
  json plant = json::object();
  for (const PlantFit& f : r.axes) plant[f.axis] = PlantFitJson(f);
  profile::RigProfile p;
  if (BaseProfile(profile_path, log_path, p, r.output.profile_note)) {
    r.output.profile_changes = ApplyPlantFit(p, r.axes, log_path, date);
    r.output.written.push_back(WriteCheckedProfile(p, out_dir));
    r.output.profile_written = true;
    if (r.output.profile_changes.empty()) r.output.profile_note += "; no axis identifiable: velocity loops unchanged";
  }
  const json sections = {{"plant", plant},
                         {"plant_source", {{"log", log_path},
                                           {"rows", log.rows},
                                           {"dt_s", log.dt_s},
                                           {"date", date},
                                           {"profile", r.output.profile_note},
                                           {"profile_changes", r.output.profile_changes}}}};
  r.output.written.insert(r.output.written.begin(), WriteFitJson(out_dir, sections));
  return r;
}

UserMassReport FitUserMassToDir(const std::string& log_path, const std::string& out_dir,
                                const UserMassOptions& options, const std::string& profile_path) {
  UserMassReport r;
  r.fit = FitUserMassFromLog(log_path, options);
  EnsureDir(out_dir);
  const std::string date = TodayUtc();
  profile::RigProfile p;
  if (BaseProfile(profile_path, log_path, p, r.output.profile_note)) {
    r.output.profile_changes = ApplyUserMassFit(p, r.fit, date);
    r.output.written.push_back(WriteCheckedProfile(p, out_dir));
    r.output.profile_written = true;
  }
  json um = UserMassJson(r.fit);
  um["date"] = date;
  um["profile"] = r.output.profile_note;
  r.output.written.insert(r.output.written.begin(),
                          WriteFitJson(out_dir, {{"user_mass_kg", r.fit.mass_kg}, {"user_mass", um}}));
  return r;
}

std::string WriteFitJsonSections(const std::string& out_dir, const json& sections) {
  EnsureDir(out_dir);
  return WriteFitJson(out_dir, sections);
}

AdmittanceFitReport FitAdmittance(const profile::RigProfile& profile, const AdmittanceFitOptions& options,
                                  const std::string& out_dir, const std::string& profile_path) {
  AdmittanceFitReport r;
  r.fit = FitAdmittance(profile, options);
  EnsureDir(out_dir);
  const std::string date = TodayUtc();
  const std::string source = options.source.empty() ? r.fit.source : options.source;
  profile::RigProfile p = profile;
  r.output.profile_changes = ApplyAdmittanceFit(p, r.fit, source, date);
  r.output.written.push_back(WriteCheckedProfile(p, out_dir));
  r.output.profile_written = true;
  r.profile = p;
  r.output.profile_note = "base profile: " + (profile_path.empty() ? std::string("(given in code)") : profile_path);
  const json sections = {
      {"admittance", {{"x", AdmittanceAxisJson(r.fit.x)}, {"z", AdmittanceAxisJson(r.fit.z)}}},
      {"admittance_source", {{"reference", source},
                             {"profile", profile_path},
                             {"date", date},
                             {"effort", "RMS of the platform force over the swing, nominal user, linear closed-loop "
                                        "model unless a pluggable evaluator was given"},
                             {"stability", "1 - max|pole| and the oscillatory poles' damping ratio at the four corners "
                                           "of the user box (exact fractional delay and rounded up), gain margin by "
                                           "poles with the loop gain raised"},
                             {"profile_changes", r.output.profile_changes}}}};
  r.output.written.insert(r.output.written.begin(), WriteFitJson(out_dir, sections));
  return r;
}

}  // namespace forcebot::fit
