#include "design/size_run/size_job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "control/common/stats.hpp"
#include "control/profile/profile_io.hpp"
#include "design/gantry/gantry_model.hpp"
#include "design/sizing/sizing_json.hpp"

namespace forcebot::sizing {

const char* const kSizingCsvHeader =
    "t_s,x_m,z_m,vx_mps,vz_mps,ax_mps2,az_mps2,load_x_N,load_z_N,force_x_N,force_z_N,out_torque_x_Nm,"
    "out_torque_z_Nm,out_speed_x_rpm,out_speed_z_rpm,motor_torque_x_Nm,motor_torque_z_Nm,motor_speed_x_rpm,"
    "motor_speed_z_rpm";

namespace {



// Places one foot's treadmill-frame track in rig coordinates:
//   x_rig = x_tm - (min x_tm + max x_tm) / 2 + x_center     (the track's excursion centred on the workspace)
//   z_rig = z - z_floor + ground_z,  z_floor = 5th percentile of z over the stance samples
FootReplay PlaceFoot(const std::string& name, const mocap::FootTrack& f, const profile::Workspace& ws) {
  FootReplay r;
  r.name = name;
  r.t_s = f.t_s;
  const auto [xmin, xmax] = std::minmax_element(f.x_m.begin(), f.x_m.end());
  const double x_off = 0.5 * (*xmin + *xmax) - ws.x_center_m;
  std::vector<double> stance_z;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.stance[i]) stance_z.push_back(f.z_m[i]);
  const double z_floor = Quantile(stance_z.empty() ? f.z_m : stance_z, 0.05);
  r.x_m.resize(f.size());
  r.z_m.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    r.x_m[i] = f.x_m[i] - x_off;
    r.z_m[i] = f.z_m[i] - z_floor + ws.ground_z_m;
  }
  r.vx_mps = f.vx_mps;
  r.vz_mps = f.vz_mps;
  r.ax_mps2 = f.ax_mps2;
  r.az_mps2 = f.az_mps2;
  r.stance = f.stance;
  return r;
}

// Whole gait cycles of one foot: heel strike to its next heel strike, as sample ranges.
std::vector<std::pair<std::size_t, std::size_t>> Cycles(const mocap::Trial& trial, char foot, std::size_t n) {
  std::vector<std::size_t> strikes;
  for (const auto& e : trial.events) {
    if (e.foot != foot || e.kind != mocap::GaitEvent::Kind::kHeelStrike) continue;
    const double idx = std::round((e.t_s - trial.t0_s) * trial.sample_rate_hz);
    if (idx >= 0 && idx < static_cast<double>(n)) strikes.push_back(static_cast<std::size_t>(idx));
  }
  std::vector<std::pair<std::size_t, std::size_t>> cycles;
  for (std::size_t k = 1; k < strikes.size(); ++k) cycles.emplace_back(strikes[k - 1], strikes[k]);
  return cycles;
}


AxisResult SizeAxis(const std::string& axis, const profile::Axis& rig_axis, const FootReplay& right,
                    const FootReplay& left, const Catalog& catalog, const Margins& margins) {
  AxisResult a;
  a.axis = axis;
  const bool is_x = axis == "x";
  a.mechanics.travel_per_rev_m = rig_axis.drivetrain.travel_per_rev_m;
  a.mechanics.moving_mass_kg = rig_axis.mechanics.moving_mass_kg;
  a.coulomb_N = rig_axis.mechanics.coulomb_friction_N;
  a.viscous_Ns_per_m = rig_axis.mechanics.viscous_friction_Ns_per_m;
  const std::vector<AxisDemand> feet = {DemandOf(right, is_x), DemandOf(left, is_x)};
  a.sweep = Sweep(axis, feet, catalog, a.mechanics, margins);
  a.selected = BestCandidate(a.sweep);
  a.paper = FindCandidate(a.sweep, rig_axis.drivetrain.motor, rig_axis.drivetrain.gearbox,
                          rig_axis.drivetrain.gear_ratio);
  double lo = 1e300, hi = -1e300;
  for (const FootReplay* f : {&right, &left}) {
    const auto& q = is_x ? f->x_m : f->z_m;
    const auto [mn, mx] = std::minmax_element(q.begin(), q.end());
    // Each gantry has its own travel: the worse foot's excursion decides.
    if (*mx - *mn > hi - lo) { lo = *mn; hi = *mx; }
  }
  a.workspace = CheckWorkspace(axis, lo, hi, rig_axis.limits.max_m - rig_axis.limits.min_m, margins);
  return a;
}

// The chosen drivetrain's numbers come from the catalog: their provenance notes replace the rig
// description's (travel per revolution and encoder resolution stay the rig's own).
void ReplaceDrivetrainSources(profile::RigProfile& p, const std::string& axis, const Catalog& catalog,
                              const Candidate& c) {
  const std::string prefix = "axes." + axis + ".drivetrain.";
  p.sources.erase(std::remove_if(p.sources.begin(), p.sources.end(),
                                 [&](const profile::SourceNote& s) {
                                   return s.key.rfind(prefix, 0) == 0 &&
                                          s.key != prefix + "travel_per_rev_m" &&
                                          s.key != prefix + "encoder_counts_per_rev";
                                 }),
                  p.sources.end());
  const Motor* m = catalog.FindMotor(c.motor);
  const GearStage* g = catalog.FindStage(c.gearbox, c.gear_ratio);
  if (!m || !g) return;
  const auto note = [&](const std::string& field, const Quantity& q) {
    p.sources.push_back({prefix + field, q.source + " (catalog " + q.file + ": " + q.key + ")", q.verified});
  };
  note("motor_rated_torque_Nm", m->rated_torque_Nm);
  note("motor_peak_torque_Nm", m->peak_torque_Nm);
  note("motor_max_speed_rpm", m->max_speed_rpm);
  note("motor_rated_speed_rpm", m->rated_speed_rpm);
  note("motor_inertia_kgm2", m->rotor_inertia_kgm2);
  note("motor_torque_constant_Nm_per_A", m->torque_constant_Nm_per_A);
  note("max_inertia_ratio", m->max_inertia_ratio);
  note("gear_efficiency", g->efficiency);
  note("gear_inertia_kgm2", g->input_inertia_kgm2);
}

const Candidate& Chosen(const AxisResult& a) {
  if (a.selected) return *a.selected;
  if (a.paper) return *a.paper;
  return a.sweep.front();
}

}  // namespace

AxisDemand DemandOf(const FootReplay& r, bool x_axis) {
  AxisDemand d;
  d.label = r.name;
  d.t_s = r.t_s;
  d.force_N = x_axis ? r.force_x_N : r.force_z_N;
  d.v_mps = x_axis ? r.vx_mps : r.vz_mps;
  d.a_mps2 = x_axis ? r.ax_mps2 : r.az_mps2;
  d.cycles = r.cycles;
  return d;
}

SizeResult RunSizing(const SizeOptions& options) {
  SizeResult r;
  r.options = options;
  r.rig = profile::LoadProfileOrThrow(options.profile_path);
  r.catalog = LoadCatalogDir(options.catalog_dir);
  if (!(options.load.design_mass_kg > 0) || !std::isfinite(options.load.design_mass_kg))
    throw InputError("--design-mass: must be a positive number of kg");
  if (!(options.load.ramp_s >= 0) || !std::isfinite(options.load.ramp_s))
    throw InputError("--ramp-s: must be a non-negative number of seconds");
  r.trial = mocap::LoadTrial(options.trial);
  r.summary = mocap::Summarize(r.trial);

  r.right = PlaceFoot("right", r.trial.right, r.rig.workspace);
  r.left = PlaceFoot("left", r.trial.left, r.rig.workspace);
  r.right.cycles = Cycles(r.trial, 'R', r.right.t_s.size());
  r.left.cycles = Cycles(r.trial, 'L', r.left.t_s.size());

  gantry::GantryParams gp;
  gp.x_moving_mass_kg = r.rig.x.mechanics.moving_mass_kg;
  gp.z_moving_mass_kg = r.rig.z.mechanics.moving_mass_kg;
  gp.x_coulomb_N = r.rig.x.mechanics.coulomb_friction_N;
  gp.x_viscous_Ns_per_m = r.rig.x.mechanics.viscous_friction_Ns_per_m;
  gp.z_coulomb_N = r.rig.z.mechanics.coulomb_friction_N;
  gp.z_viscous_Ns_per_m = r.rig.z.mechanics.viscous_friction_Ns_per_m;
  gp.gravity_mps2 = options.load.gravity_mps2;
  gantry::GantryModel model(gp);

  const std::pair<FootReplay*, const mocap::FootTrack*> feet[] = {{&r.right, &r.trial.right},
                                                                  {&r.left, &r.trial.left}};
  for (auto [replay, track] : feet) {
    FootLoad load = ComputeLoad(*track, r.trial.subject_mass_kg, options.load);
    replay->load_x_N = std::move(load.x_N);
    replay->load_z_N = std::move(load.z_N);
    replay->ramp_filled_samples = load.ramp_filled_samples;
    gantry::GantryTrajectory traj{replay->x_m,    replay->z_m,    replay->vx_mps,   replay->vz_mps,
                                  replay->ax_mps2, replay->az_mps2, replay->load_x_N, replay->load_z_N};
    gantry::ActuatorForceSeries forces;
    model.InverseDynamicsSeries(traj, forces, gantry::DynamicsPath::kLinearFromSimbody);
    replay->force_x_N = std::move(forces.force_x_N);
    replay->force_z_N = std::move(forces.force_z_N);
    if (replay->ramp_filled_samples > 0) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "%s foot: %zu stance samples (%.3f s) have no force plate; the ramp model (design weight) "
                    "fills them in",
                    replay->name.c_str(), replay->ramp_filled_samples,
                    static_cast<double>(replay->ramp_filled_samples) / r.trial.sample_rate_hz);
      r.notes.push_back(buf);
    }
    if (replay->cycles.empty())
      r.notes.push_back(replay->name + " foot: no whole gait cycle in the trial; RMS figures use the whole record");
  }

  r.x = SizeAxis("x", r.rig.x, r.right, r.left, r.catalog, options.margins);
  r.z = SizeAxis("z", r.rig.z, r.right, r.left, r.catalog, options.margins);
  r.passes = r.x.selected && r.z.selected && r.x.workspace.passes && r.z.workspace.passes;

  r.chosen = r.rig;
  if (r.x.selected) {
    r.chosen.x.drivetrain = ToProfileDrivetrain(r.catalog, *r.x.selected, r.x.mechanics.travel_per_rev_m);
    ReplaceDrivetrainSources(r.chosen, "x", r.catalog, *r.x.selected);
  }
  if (r.z.selected) {
    r.chosen.z.drivetrain = ToProfileDrivetrain(r.catalog, *r.z.selected, r.z.mechanics.travel_per_rev_m);
    ReplaceDrivetrainSources(r.chosen, "z", r.catalog, *r.z.selected);
  }
  // Keep the encoder resolution and the inertia-ratio guideline the rig description gives.
  r.chosen.x.drivetrain.encoder_counts_per_rev = r.rig.x.drivetrain.encoder_counts_per_rev;
  r.chosen.z.drivetrain.encoder_counts_per_rev = r.rig.z.drivetrain.encoder_counts_per_rev;
  r.chosen.design_user_mass_kg = options.load.design_mass_kg;
  r.chosen.generated_by = "forcebot size (trial " + r.trial.markers_file + ", load model " +
                          ToString(options.load.model) + ")";
  return r;
}

namespace {

nlohmann::json AxisJson(const AxisResult& a, const Catalog& catalog) {
  const Candidate& c = Chosen(a);
  const Motor* m = catalog.FindMotor(c.motor);
  const GearStage* g = catalog.FindStage(c.gearbox, c.gear_ratio);
  // The worse foot: the one that decides the peak motor torque rule.
  int foot = -1;
  for (const auto& chk : c.checks)
    if (chk.rule == "peak_motor_torque") foot = chk.foot;
  nlohmann::json j;
  j["foot"] = foot == 0 ? "right" : foot == 1 ? "left" : "";
  j["moving_mass_kg"] = a.mechanics.moving_mass_kg;
  j["friction_N"] = a.coulomb_N;
  j["viscous_Ns_per_m"] = a.viscous_Ns_per_m;
  j["travel_per_rev_m"] = a.mechanics.travel_per_rev_m;
  j["gear_ratio"] = c.gear_ratio;
  j["gearbox"] = c.gearbox;
  j["gear_efficiency"] = g ? g->efficiency.value : 0.0;
  j["gear_inertia_kgm2"] = g ? g->input_inertia_kgm2.value : 0.0;
  j["motor"] = c.motor;
  j["motor_inertia_kgm2"] = m ? m->rotor_inertia_kgm2.value : 0.0;
  j["motor_rated_torque_Nm"] = m ? m->rated_torque_Nm.value : 0.0;
  j["motor_peak_torque_Nm"] = m ? m->peak_torque_Nm.value : 0.0;
  j["motor_max_speed_rpm"] = m ? m->max_speed_rpm.value : 0.0;
  const nlohmann::json fig = ToJson(c.figures);
  for (auto it = fig.begin(); it != fig.end(); ++it) j[it.key()] = it.value();
  j["passes"] = c.passes;
  j["selected"] = a.selected != nullptr;
  j["selection"] = a.selected ? "best passing candidate" :
                   a.paper    ? "no candidate passes: the rig description's drivetrain is shown" :
                                "no candidate passes: the closest one is shown";
  j["checks"] = nlohmann::json::array();
  for (const auto& chk : c.checks) j["checks"].push_back(ToJson(chk));
  j["workspace"] = ToJson(a.workspace);
  if (a.paper) j["paper_drivetrain"] = ToJson(*a.paper);
  return j;
}

void AddAssumption(nlohmann::json& list, const std::string& name, double value, const std::string& unit,
                   const std::string& source, bool verified) {
  list.push_back({{"name", name}, {"value", value}, {"unit", unit}, {"source", source}, {"verified", verified}});
}

const profile::SourceNote* FindSource(const profile::RigProfile& p, const std::string& key) {
  for (const auto& s : p.sources)
    if (s.key == key) return &s;
  return nullptr;
}

nlohmann::json Assumptions(const SizeResult& r) {
  nlohmann::json list = nlohmann::json::array();
  const auto from_profile = [&](const std::string& key, double value, const std::string& unit) {
    const profile::SourceNote* s = FindSource(r.rig, key);
    AddAssumption(list, "rig profile: " + key, value, unit,
                  s ? s->source : "rig description " + r.options.profile_path + " (no source note)",
                  s ? s->verified : false);
  };
  from_profile("axes.x.mechanics.moving_mass_kg", r.rig.x.mechanics.moving_mass_kg, "kg");
  from_profile("axes.z.mechanics.moving_mass_kg", r.rig.z.mechanics.moving_mass_kg, "kg");
  from_profile("axes.x.mechanics.coulomb_friction_N", r.rig.x.mechanics.coulomb_friction_N, "N");
  from_profile("axes.x.mechanics.viscous_friction_Ns_per_m", r.rig.x.mechanics.viscous_friction_Ns_per_m, "N·s/m");
  from_profile("axes.z.mechanics.coulomb_friction_N", r.rig.z.mechanics.coulomb_friction_N, "N");
  from_profile("axes.z.mechanics.viscous_friction_Ns_per_m", r.rig.z.mechanics.viscous_friction_Ns_per_m, "N·s/m");
  from_profile("axes.x.drivetrain.travel_per_rev_m", r.rig.x.drivetrain.travel_per_rev_m, "m");
  from_profile("axes.z.drivetrain.travel_per_rev_m", r.rig.z.drivetrain.travel_per_rev_m, "m");
  from_profile("workspace.x_range_m", r.rig.workspace.x_range_m, "m");
  from_profile("workspace.z_range_m", r.rig.workspace.z_range_m, "m");
  AddAssumption(list, "design user mass", r.options.load.design_mass_kg, "kg",
                "the paper's sizing load (section 2.1); --design-mass", true);
  AddAssumption(list, "load model: " + ToString(r.options.load.model), r.options.load.ramp_s, "s",
                r.options.load.model == LoadModel::kGrf
                    ? "measured GRF scaled by design/subject mass; ramp (value = ramp time) only where no plate"
                    : "the paper's: design weight in stance, ramped over this time at transitions",
                true);
  AddAssumption(list, "gravity", r.options.load.gravity_mps2, "m/s^2", "standard gravity", true);
  AddAssumption(list, "subject mass (" + r.trial.mass_source + ")", r.trial.subject_mass_kg, "kg",
                r.trial.mass_source == "manifest" ? "data/mocap/SOURCE.md via " + r.trial.manifest_file
                                                  : r.trial.mass_source,
                r.trial.mass_source != "grf-estimate");
  AddAssumption(list, "walking speed (" + r.trial.speed_source + ")", r.trial.walking_speed_mps, "m/s",
                "estimated from the trial: " + r.trial.speed_source, false);
  AddAssumption(list, "marker low-pass cutoff", r.trial.cutoff_hz, "Hz", r.trial.filter, true);
  AddAssumption(list, "margin: peak torque", r.options.margins.peak_torque, "1",
                "demand x (1 + margin) <= limit", true);
  AddAssumption(list, "margin: RMS torque", r.options.margins.rms_torque, "1", "demand x (1 + margin) <= limit", true);
  AddAssumption(list, "margin: speed", r.options.margins.speed, "1", "demand x (1 + margin) <= limit", true);
  AddAssumption(list, "margin: inertia ratio", r.options.margins.inertia_ratio, "1",
                "demand x (1 + margin) <= the family's allowable ratio", true);
  AddAssumption(list, "margin: workspace", r.options.margins.workspace_m, "m", "kept free at each end of travel", true);
  // Every catalog number the chosen (and the paper's) drivetrains rest on.
  std::vector<std::string> seen;
  for (const AxisResult* a : {&r.x, &r.z}) {
    for (const Candidate* c : {&Chosen(*a), a->paper}) {
      if (!c) continue;
      for (const Quantity& q : NumbersUsed(r.catalog, *c)) {
        const std::string name = q.file + ": " + q.key;
        if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
        seen.push_back(name);
        list.push_back(ToJson(q));
      }
    }
  }
  return list;
}

// printf-style formatting of one number; every caller passes a literal format.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}
#pragma GCC diagnostic pop

// " N·m" etc.; nothing for a dimensionless "1".
std::string Unit(const std::string& unit) { return unit.empty() || unit == "1" ? "" : " " + unit; }

std::string Pct(double ours, double paper) {
  if (paper == 0) return "";
  return Fmt("%+.0f %%", 100.0 * (ours / paper - 1.0));
}

}  // namespace

nlohmann::json SizingJson(const SizeResult& r) {
  nlohmann::json j;
  j["trial"] = {{"markers_file", r.trial.markers_file},
                {"grf_file", r.trial.grf_file},
                {"subject_mass_kg", r.trial.subject_mass_kg},
                {"mass_source", r.trial.mass_source},
                {"walking_speed_mps", r.trial.walking_speed_mps},
                {"speed_source", r.trial.speed_source},
                {"treadmill", r.trial.treadmill},
                {"duration_s", r.trial.duration_s},
                {"sample_rate_hz", r.trial.sample_rate_hz},
                {"filter", r.trial.filter},
                {"markers", {{"right_heel", r.trial.right_heel}, {"right_toe", r.trial.right_toe},
                             {"left_heel", r.trial.left_heel}, {"left_toe", r.trial.left_toe}}},
                {"notes", r.trial.notes}};
  const auto& s = r.summary;
  j["motion"] = {{"step_length_heel_m", s.max_step_length_heel_m},
                 {"step_length_world_m", s.max_step_length_world_m},
                 {"clearance_m", s.overall.clearance_m},
                 {"peak_vx_tm_mps", s.overall.peak_vx_tm_mps},
                 {"peak_vx_world_mps", s.overall.peak_vx_world_mps},
                 {"peak_vz_mps", s.overall.peak_vz_mps},
                 {"peak_ax_mps2", s.overall.peak_ax_mps2},
                 {"peak_az_mps2", s.overall.peak_az_mps2},
                 {"peak_grf_z_N", s.peak_grf_z_N},
                 {"peak_grf_z_bw", s.peak_grf_z_bw}};
  j["design_mass_kg"] = r.options.load.design_mass_kg;
  j["load_model"] = ToString(r.options.load.model);
  j["load_ramp_s"] = r.options.load.ramp_s;
  j["workspace"] = {{"x_range_m", r.x.workspace.demand},
                    {"z_range_m", r.z.workspace.demand},
                    {"limit_x_m", r.x.workspace.limit},
                    {"limit_z_m", r.z.workspace.limit},
                    {"margin_m", r.options.margins.workspace_m},
                    {"fits", r.x.workspace.passes && r.z.workspace.passes}};
  j["margins"] = ToJson(r.options.margins);
  j["axes"] = {{"x", AxisJson(r.x, r.catalog)}, {"z", AxisJson(r.z, r.catalog)}};
  j["candidates"] = nlohmann::json::array();
  for (const AxisResult* a : {&r.x, &r.z})
    for (const Candidate& c : a->sweep) j["candidates"].push_back(ToJson(c));
  j["passes"] = r.passes;
  j["assumptions"] = Assumptions(r);
  j["notes"] = r.notes;
  return j;
}

std::string SizingMarkdown(const SizeResult& r) {
  const PaperTable1 p;
  const auto& s = r.summary.overall;
  const Candidate& cx = Chosen(r.x);
  const Candidate& cz = Chosen(r.z);
  const Motor* mx = r.catalog.FindMotor(cx.motor);
  const Motor* mz = r.catalog.FindMotor(cz.motor);
  const GearStage* gx = r.catalog.FindStage(cx.gearbox, cx.gear_ratio);
  const GearStage* gz = r.catalog.FindStage(cz.gearbox, cz.gear_ratio);
  const double ex = gx ? gx->efficiency.value : 1.0, ez = gz ? gz->efficiency.value : 1.0;
  const double px = r.x.mechanics.travel_per_rev_m, pz = r.z.mechanics.travel_per_rev_m;
  constexpr double kTwoPiLocal = 6.283185307179586;
  std::ostringstream md;
  md << "# Actuator sizing: " << std::filesystem::path(r.trial.markers_file).filename().string() << "\n\n";
  md << "Trial: `" << r.trial.markers_file << "` + `" << r.trial.grf_file << "`, subject "
     << Fmt("%.1f", r.trial.subject_mass_kg) << " kg (" << r.trial.mass_source << "), walking speed "
     << Fmt("%.3f", r.trial.walking_speed_mps) << " m/s (" << r.trial.speed_source << "), "
     << (r.trial.treadmill ? "treadmill" : "overground") << ", " << Fmt("%.2f", r.trial.duration_s) << " s.\n";
  md << "Design user " << Fmt("%.0f", r.options.load.design_mass_kg) << " kg, load model `"
     << ToString(r.options.load.model) << "`. Rig description `" << r.options.profile_path << "`.\n\n";
  md << "**Result: " << (r.passes ? "both axes have a passing drivetrain" : "NOT every axis has a passing drivetrain")
     << ".**\n\n";

  md << "## Table 1, ours beside the paper's\n\n";
  md << "| Motion capture data | ours | paper | diff |\n|---|---|---|---|\n";
  const auto row = [&](const std::string& name, double ours, double paper, const char* fmt, const std::string& unit) {
    md << "| " << name << " | " << Fmt(fmt, ours) << " " << unit << " | " << Fmt(fmt, paper) << " " << unit << " | "
       << Pct(ours, paper) << " |\n";
  };
  row("Foot step length x (heel to heel)", r.summary.max_step_length_heel_m, p.step_length_m, "%.2f", "m");
  row("Foot clearance z (platform point)", s.clearance_m, p.clearance_m, "%.2f", "m");
  row("Foot velocity \\|vx\\| max (treadmill frame)", s.peak_vx_tm_mps, p.vx_mps, "%.2f", "m/s");
  row("Foot velocity \\|vz\\| max", s.peak_vz_mps, p.vz_mps, "%.2f", "m/s");
  row("Foot acceleration \\|ax\\| max", s.peak_ax_mps2, p.ax_mps2, "%.2f", "m/s²");
  row("Foot acceleration \\|az\\| max", s.peak_az_mps2, p.az_mps2, "%.2f", "m/s²");
  md << "\n| Simulation result (gearbox output) | X ours | X paper | Z ours | Z paper |\n|---|---|---|---|---|\n";
  const auto row2 = [&](const std::string& name, double ox, double px_, double oz, double pz_, const char* fmt,
                        const std::string& unit) {
    // A paper value of 0 means the paper gives none.
    const auto cell = [&](double v, bool paper) {
      if (paper && v == 0) return std::string("—");
      return Fmt(fmt, v) + (unit.empty() ? "" : " " + unit);
    };
    md << "| " << name << " | " << cell(ox, false) << " | " << cell(px_, true) << " | " << cell(oz, false) << " | "
       << cell(pz_, true) << " |\n";
  };
  row2("Max torque \\|τ\\| (gearbox output)", cx.figures.peak_out_torque_Nm, p.x_torque_Nm, cz.figures.peak_out_torque_Nm,
       p.z_torque_Nm, "%.1f", "N·m");
  row2("Max actuator force", cx.figures.peak_force_N, p.x_force_N, cz.figures.peak_force_N, p.z_force_N, "%.0f", "N");
  row2("Max speed \\|ω\\| (gearbox output)", cx.figures.peak_out_speed_rpm, p.x_speed_rpm, cz.figures.peak_out_speed_rpm,
       p.z_speed_rpm, "%.0f", "rpm");
  row2("RMS torque over whole gait cycles (gearbox output)", cx.figures.rms_out_torque_Nm, 0,
       cz.figures.rms_out_torque_Nm, 0, "%.1f", "N·m");
  md << "\n| Selected motor | X ours | X paper | Z ours | Z paper |\n|---|---|---|---|---|\n";
  md << "| Motor | " << cx.motor << " | omron R88M-1L2K030TS2 | " << cz.motor << " | omron R88M-1L2K030TS2 |\n";
  md << "| Gearbox | " << cx.gearbox << " | Parker PV90 | " << cz.gearbox << " | Parker RX90 |\n";
  if (mx && mz) {
    row2("Gear reduction ratio", cx.gear_ratio, p.x_ratio, cz.gear_ratio, p.z_ratio, "%.0f", "");
    row2("Rated motor torque (after gear, x ratio x efficiency)", mx->rated_torque_Nm.value * cx.gear_ratio * ex,
         p.x_rated_after_Nm, mz->rated_torque_Nm.value * cz.gear_ratio * ez, p.z_rated_after_Nm, "%.1f", "N·m");
    row2("Rated actuator force (after gear)", mx->rated_torque_Nm.value * cx.gear_ratio * ex * kTwoPiLocal / px,
         p.x_rated_force_N, mz->rated_torque_Nm.value * cz.gear_ratio * ez * kTwoPiLocal / pz, p.z_rated_force_N,
         "%.0f", "N");
    row2("Momentary max torque (after gear)", mx->peak_torque_Nm.value * cx.gear_ratio * ex, p.x_peak_after_Nm,
         mz->peak_torque_Nm.value * cz.gear_ratio * ez, p.z_peak_after_Nm, "%.1f", "N·m");
    row2("Momentary max force (after gear)", mx->peak_torque_Nm.value * cx.gear_ratio * ex * kTwoPiLocal / px,
         p.x_peak_force_N, mz->peak_torque_Nm.value * cz.gear_ratio * ez * kTwoPiLocal / pz, p.z_peak_force_N,
         "%.0f", "N");
    row2("Max rotation speed (after gear)", mx->max_speed_rpm.value / cx.gear_ratio, p.x_max_after_rpm,
         mz->max_speed_rpm.value / cz.gear_ratio, p.z_max_after_rpm, "%.0f", "rpm");
  }
  md << "\nThe paper's \"motor torque\" and \"motor speed\" are gearbox-output figures (its after-gear table and "
        "forces imply ~"
     << Fmt("%.3f", px) << " m and ~" << Fmt("%.3f", pz)
     << " m of travel per output revolution, the values the rig description uses). Ours are computed from the "
        "trial with the moving masses, friction and load model stated below. The paper's Z speed (403 rpm) "
        "is not consistent with its own foot speed (0.86 m/s at ~0.24 m/rev is ~216 rpm); we do not tune to it.\n\n";

  md << "## Selection, with margins\n\n";
  md << "Rule: a check passes when demand x (1 + margin) <= limit. Margins: peak torque "
     << Fmt("%.0f %%", 100 * r.options.margins.peak_torque) << ", RMS torque "
     << Fmt("%.0f %%", 100 * r.options.margins.rms_torque) << ", speed " << Fmt("%.0f %%", 100 * r.options.margins.speed)
     << ", inertia ratio " << Fmt("%.0f %%", 100 * r.options.margins.inertia_ratio) << ", workspace "
     << Fmt("%.3f m", r.options.margins.workspace_m) << " each end.\n\n";
  for (const AxisResult* a : {&r.x, &r.z}) {
    const Candidate& c = Chosen(*a);
    md << "### Axis " << a->axis << ": " << c.motor << " + " << c.gearbox << " " << Fmt("%.0f", c.gear_ratio) << ":1"
       << (a->selected ? " (selected)" : " (NO candidate passes; shown: " + std::string(a->paper ? "the rig's own" : "closest") + ")")
       << "\n\n| check | demand | limit | utilisation | headroom | passes |\n|---|---|---|---|---|---|\n";
    for (const auto& chk : c.checks)
      md << "| " << chk.description << " | " << FormatNumber(chk.demand) << Unit(chk.unit) << " | "
         << FormatNumber(chk.limit) << Unit(chk.unit) << " | " << Fmt("%.0f %%", 100 * chk.utilisation) << " | "
         << (chk.demand > 0 ? Fmt("%+.0f %%", 100 * (chk.limit / chk.demand - 1)) : std::string("-")) << " | "
         << (chk.passes ? "yes" : "**no**") << " |\n";
    md << "| workspace " << a->axis << " | " << Fmt("%.3f", a->workspace.demand) << " m | "
       << Fmt("%.3f", a->workspace.limit) << " m | " << Fmt("%.0f %%", 100 * a->workspace.utilisation) << " | "
       << Fmt("%.3f m", a->workspace.limit - a->workspace.demand) << " | " << (a->workspace.passes ? "yes" : "**no**")
       << " |\n\nRMS basis: " << c.figures.rms_basis << ".\n\n";
    if (a->paper && a->paper != &c) {
      md << "The paper's drivetrain on this axis (" << a->paper->motor << " + " << a->paper->gearbox << " "
         << Fmt("%.0f", a->paper->gear_ratio) << ":1): " << (a->paper->passes ? "passes" : "fails") << ", rank "
         << a->paper->rank << " of " << a->sweep.size() << ", min headroom "
         << Fmt("%+.0f %%", 100 * a->paper->min_margin) << ".";
      for (const auto& reason : a->paper->reasons) md << " " << reason << ".";
      md << "\n\n";
    }
  }

  md << "## Candidates\n\n";
  for (const AxisResult* a : {&r.x, &r.z}) {
    std::size_t passing = 0;
    for (const auto& c : a->sweep) passing += c.passes;
    md << "### Axis " << a->axis << ": " << passing << " of " << a->sweep.size() << " pass\n\n"
       << "| rank | motor | gearbox | ratio | peak τm N·m | RMS τm N·m | peak nm rpm | J ratio | passes | why not |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    // The first passing ones and the closest failing ones here; every candidate is in sizing.json.
    constexpr int kShown = 12;
    int shown_pass = 0, shown_fail = 0;
    for (const auto& c : a->sweep) {
      if (c.passes ? ++shown_pass > kShown : ++shown_fail > kShown) continue;
      std::string why;
      for (const auto& reason : c.reasons) why += (why.empty() ? "" : "; ") + reason;
      md << "| " << c.rank << " | " << c.motor << " | " << c.gearbox << " | " << Fmt("%.0f", c.gear_ratio) << " | "
         << Fmt("%.2f", c.figures.peak_motor_torque_Nm) << " | " << Fmt("%.2f", c.figures.rms_motor_torque_Nm) << " | "
         << Fmt("%.0f", c.figures.peak_motor_speed_rpm) << " | " << Fmt("%.1f", c.figures.inertia_ratio) << " | "
         << (c.passes ? "yes" : "no") << " | " << why << " |\n";
    }
    md << "\n(The first " << kShown << " passing and the " << kShown
       << " closest failing candidates; sizing.json lists all.)\n\n";
  }

  md << "## Assumptions\n\nUnverified numbers are marked **unverified**: check them before buying.\n\n"
        "| name | value | unit | source | verified |\n|---|---|---|---|---|\n";
  for (const auto& a : Assumptions(r))
    md << "| " << a["name"].get<std::string>() << " | " << FormatNumber(a["value"].is_null() ? 0.0 : a["value"].get<double>())
       << " | " << a["unit"].get<std::string>() << " | " << a["source"].get<std::string>() << " | "
       << (a["verified"].get<bool>() ? "yes" : "**unverified**") << " |\n";
  if (!r.notes.empty() || !r.trial.notes.empty()) {
    md << "\n## Notes\n\n";
    for (const auto& n : r.trial.notes) md << "- " << n << "\n";
    for (const auto& n : r.notes) md << "- " << n << "\n";
  }
  return md.str();
}

std::vector<std::string> WriteSizingOutputs(const SizeResult& r) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(r.options.out_dir, ec);
  if (ec) throw InputError("--out " + r.options.out_dir + ": cannot create the folder: " + ec.message());
  std::vector<std::string> written;
  const auto open = [&](const std::string& name) {
    const std::string path = (fs::path(r.options.out_dir) / name).string();
    std::ofstream f(path);
    if (!f) throw InputError(path + ": cannot write");
    written.push_back(path);
    return f;
  };
  {
    auto f = open("sizing.json");
    f << SizingJson(r).dump(2) << "\n";
    CloseChecked(f, written.back());
  }
  {
    auto f = open("sizing.md");
    f << SizingMarkdown(r);
    CloseChecked(f, written.back());
  }
  const Candidate& cx = Chosen(r.x);
  const Candidate& cz = Chosen(r.z);
  const DrivetrainParams dx = MakeDrivetrain(*r.catalog.FindMotor(cx.motor),
                                             *r.catalog.FindStage(cx.gearbox, cx.gear_ratio), r.x.mechanics);
  const DrivetrainParams dz = MakeDrivetrain(*r.catalog.FindMotor(cz.motor),
                                             *r.catalog.FindStage(cz.gearbox, cz.gear_ratio), r.z.mechanics);
  for (const FootReplay* foot : {&r.right, &r.left}) {
    const MotorSeries sx = ComputeSeries(DemandOf(*foot, true), dx);
    const MotorSeries sz = ComputeSeries(DemandOf(*foot, false), dz);
    auto f = open("sizing_" + foot->name + ".csv");
    f << kSizingCsvHeader << "\n";
    char line[512];
    for (std::size_t i = 0; i < foot->t_s.size(); ++i) {
      std::snprintf(line, sizeof line,
                    "%.4f,%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%.3f,%.3f,%.5f,%.5f,%.3f,%.3f\n",
                    foot->t_s[i], foot->x_m[i], foot->z_m[i], foot->vx_mps[i], foot->vz_mps[i], foot->ax_mps2[i],
                    foot->az_mps2[i], foot->load_x_N[i], foot->load_z_N[i], foot->force_x_N[i], foot->force_z_N[i],
                    sx.out_torque_Nm[i], sz.out_torque_Nm[i], sx.out_speed_rpm[i], sz.out_speed_rpm[i],
                    sx.motor_torque_Nm[i], sz.motor_torque_Nm[i], sx.motor_speed_rpm[i], sz.motor_speed_rpm[i]);
      f << line;
    }
    CloseChecked(f, written.back());
  }
  const std::string profile_path = (fs::path(r.options.out_dir) / "profile.yaml").string();
  profile::WriteProfile(r.chosen, profile_path);
  written.push_back(profile_path);
  return written;
}

}  // namespace forcebot::sizing
