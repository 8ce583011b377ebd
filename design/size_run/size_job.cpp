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
#include "design/gantry/gantry_params_from_profile.hpp"
#include "design/size_run/sensitivity.hpp"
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


// The linear stage the profile names for this axis. Sizing needs it (the stage's four rules) and its travel
// per revolution must be the profile's: one number, two places, no silent disagreement.
const LinearStage* StageOf(const std::string& axis, const profile::Axis& rig_axis, const Catalog& catalog) {
  const std::string key = "axes." + axis + ".drivetrain.stage";
  const std::string& id = rig_axis.drivetrain.stage;
  if (id.empty()) {
    throw InputError(key + ": not given; sizing checks the linear stage's own limits, so the profile must name "
                     "the axis' stage (an id of " + catalog.linear_stages_file + ")");
  }
  const LinearStage* st = catalog.FindLinearStage(id);
  if (!st) throw InputError(key + ": '" + id + "' is not in " + catalog.linear_stages_file);
  const double p = rig_axis.drivetrain.travel_per_rev_m;
  if (std::fabs(p - st->travel_per_rev_m.value) > 1e-3 * st->travel_per_rev_m.value) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4f m differs from stage %s's %.4f m", p, id.c_str(), st->travel_per_rev_m.value);
    throw InputError("axes." + axis + ".drivetrain.travel_per_rev_m: " + buf + " (" + st->travel_per_rev_m.key + ")");
  }
  return st;
}

AxisResult SizeAxis(const std::string& axis, const profile::Axis& rig_axis, const FootReplay& right,
                    const FootReplay& left, const Catalog& catalog, const Margins& margins) {
  AxisResult a;
  a.axis = axis;
  const bool is_x = axis == "x";
  a.mechanics.travel_per_rev_m = rig_axis.drivetrain.travel_per_rev_m;
  a.mechanics.moving_mass_kg = rig_axis.mechanics.moving_mass_kg;
  a.mechanics.stage = StageOf(axis, rig_axis, catalog);
  a.mechanics.stroke_m = rig_axis.limits.max_m - rig_axis.limits.min_m;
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
                                          s.key != prefix + "travel_per_rev_m" && s.key != prefix + "stage" &&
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

}  // namespace

const Candidate& Chosen(const AxisResult& a) {
  if (a.selected) return *a.selected;
  if (a.paper) return *a.paper;
  return a.sweep.front();
}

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

void ComputeActuatorForces(const profile::RigProfile& rig, double gravity_mps2, FootReplay& right, FootReplay& left) {
  const gantry::GantryParams gp = gantry::GantryParamsFromProfile(rig, gravity_mps2);
  gantry::GantryModel model(gp);
  for (FootReplay* replay : {&right, &left}) {
    gantry::GantryTrajectory traj{replay->x_m,    replay->z_m,    replay->vx_mps,   replay->vz_mps,
                                  replay->ax_mps2, replay->az_mps2, replay->load_x_N, replay->load_z_N};
    gantry::ActuatorForceSeries forces;
    model.InverseDynamicsSeries(traj, forces, gantry::DynamicsPath::kLinearFromSimbody);
    replay->force_x_N = std::move(forces.force_x_N);
    replay->force_z_N = std::move(forces.force_z_N);
  }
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
  if (options.walking_speed_mps > 0) r.trial = ScaleTrialToSpeed(r.trial, options.walking_speed_mps, r.speed_scaling);
  r.summary = mocap::Summarize(r.trial);

  r.right = PlaceFoot("right", r.trial.right, r.rig.workspace);
  r.left = PlaceFoot("left", r.trial.left, r.rig.workspace);
  r.right.cycles = Cycles(r.trial, 'R', r.right.t_s.size());
  r.left.cycles = Cycles(r.trial, 'L', r.left.t_s.size());

  const std::pair<FootReplay*, const mocap::FootTrack*> feet[] = {{&r.right, &r.trial.right},
                                                                  {&r.left, &r.trial.left}};
  for (auto [replay, track] : feet) {
    FootLoad load = ComputeLoad(*track, r.trial.subject_mass_kg, options.load);
    replay->load_x_N = std::move(load.x_N);
    replay->load_z_N = std::move(load.z_N);
    replay->ramp_filled_samples = load.ramp_filled_samples;
  }
  ComputeActuatorForces(r.rig, options.load.gravity_mps2, r.right, r.left);
  for (auto [replay, track] : feet) {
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
  // Keep the encoder resolution and the linear stage the rig description gives.
  r.chosen.x.drivetrain.stage = r.rig.x.drivetrain.stage;
  r.chosen.z.drivetrain.stage = r.rig.z.drivetrain.stage;
  r.chosen.x.drivetrain.encoder_counts_per_rev = r.rig.x.drivetrain.encoder_counts_per_rev;
  r.chosen.z.drivetrain.encoder_counts_per_rev = r.rig.z.drivetrain.encoder_counts_per_rev;
  r.chosen.design_user_mass_kg = options.load.design_mass_kg;
  r.chosen.generated_by = "forcebot size (trial " + r.trial.markers_file + ", load model " +
                          ToString(options.load.model) + ")";
  r.unverified = UnverifiedDependencies(r);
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

// What the ingest decided about the trial as labs have it: markers and why, gaps, the walking
// direction and the stretches analysed and left out, and any check --force overrode.
nlohmann::json IngestJson(const mocap::Trial& t) {
  const auto gap = [](const mocap::MarkerGap& g) {
    return nlohmann::json{{"marker", g.marker}, {"start_s", g.begin_s}, {"length_s", g.length_s}, {"frames", g.frames}};
  };
  nlohmann::json j;
  j["markers"] = {{"right_heel", {{"name", t.right_heel}, {"source", t.right_heel_source}}},
                  {"right_toe", {{"name", t.right_toe}, {"source", t.right_toe_source}}},
                  {"left_heel", {{"name", t.left_heel}, {"source", t.left_heel_source}}},
                  {"left_toe", {{"name", t.left_toe}, {"source", t.left_toe_source}}},
                  {"pelvis", {{"names", t.pelvis_markers}, {"source", t.pelvis_source}}}};
  j["gaps_filled"] = nlohmann::json::array();
  for (const auto& g : t.filled_gaps) j["gaps_filled"].push_back(gap(g));
  j["gaps_left_out"] = nlohmann::json::array();
  for (const auto& g : t.long_gaps) j["gaps_left_out"].push_back(gap(g));
  j["walking_direction"] = {{"heading_deg", t.heading_deg}, {"snapped_to_lab_axis", t.heading_snapped},
                            {"source", t.heading_source}};
  j["segments"] = nlohmann::json::array();
  for (std::size_t i = 0; i < t.stretches.size(); ++i) {
    const mocap::WalkStretch& w = t.stretches[i];
    j["segments"].push_back({{"begin_s", w.begin_s}, {"end_s", w.end_s}, {"kind", w.kind},
                             {"heading_deg", w.heading_deg}, {"speed_mps", w.speed_mps},
                             {"used", static_cast<int>(i) == t.used_stretch}});
  }
  const std::vector<int> straight = mocap::StraightSegments(t);
  const auto used = std::find(straight.begin(), straight.end(), t.used_stretch);
  j["straight_segments"] = straight.size();
  j["segment_analysed"] = used == straight.end() ? -1 : static_cast<int>(used - straight.begin());
  j["analysed_s"] = {t.t0_s, t.t0_s + t.duration_s};
  j["record_s"] = {t.record_begin_s, t.record_end_s};
  j["forced"] = t.forced;
  return j;
}

// The walking speed the trial was reshaped to for sizing (applied false: as recorded).
nlohmann::json SpeedScalingJson(const SpeedScaling& s) {
  if (!s.applied) return {{"applied", false}};
  return {{"applied", true},
          {"source_speed_mps", s.plan.source.speed_mps}, {"target_speed_mps", s.plan.target.speed_mps},
          {"source_stride_m", s.plan.source.stride_m},   {"target_stride_m", s.plan.target.stride_m},
          {"source_cycle_s", s.plan.source.cycle_s},     {"target_cycle_s", s.plan.target.cycle_s},
          {"time_rate", s.plan.time_rate},               {"length_scale", s.plan.length_scale},
          {"law", "design/sim/gait_scaling.hpp (walk ratio, Sekiya & Nagasaki 1998; Hof 1996)"}};
}

nlohmann::json Assumptions(const SizeResult& r) {
  nlohmann::json list = nlohmann::json::array();
  for (const mocap::MarkerGap& g : r.trial.filled_gaps)
    AddAssumption(list, "gap filled by cubic spline: " + g.marker + " from " + FormatNumber(g.begin_s) + " s",
                  g.length_s, "s", "design/mocap/gaps.cpp (gaps up to --max-gap)", false);
  for (const std::string& f : r.trial.forced)
    AddAssumption(list, "check overridden by --force: " + f, 1, "1", "command line", false);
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

}  // namespace

std::string CandidatesCsv(const SizeResult& r) {
  std::vector<std::string> rules;  // every rule any candidate has, in first-seen order
  for (const AxisResult* a : {&r.x, &r.z})
    for (const Candidate& c : a->sweep)
      for (const RuleCheck& chk : c.checks)
        if (std::find(rules.begin(), rules.end(), chk.rule) == rules.end()) rules.push_back(chk.rule);
  const auto num = [](double v, int decimals) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return std::string(buf);
  };
  std::ostringstream csv;
  csv << "axis,rank,motor,gearbox,gear_ratio,passes,min_headroom";
  for (const std::string& rule : rules) csv << "," << rule << "_utilisation," << rule << "_passes";
  csv << "\n";
  for (const AxisResult* a : {&r.x, &r.z}) {
    for (const Candidate& c : a->sweep) {
      csv << a->axis << "," << c.rank << "," << c.motor << "," << c.gearbox << "," << c.gear_ratio << ","
          << (c.passes ? 1 : 0) << "," << num(c.min_margin, 4);
      for (const std::string& rule : rules) {
        const RuleCheck* chk = nullptr;
        for (const RuleCheck& x : c.checks)
          if (x.rule == rule) chk = &x;
        if (chk) {
          csv << "," << num(chk->utilisation, 4) << "," << (chk->passes ? 1 : 0);
        } else {
          csv << ",,";  // no such limit (direct drive has no gearbox rules)
        }
      }
      csv << "\n";
    }
  }
  return csv.str();
}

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
                {"ingest", IngestJson(r.trial)},
                {"speed_scaling", SpeedScalingJson(r.speed_scaling)},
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
  j["unverified_dependencies"] = nlohmann::json::array();
  for (const UnverifiedDependency& d : r.unverified) {
    j["unverified_dependencies"].push_back({{"axis", d.axis},
                                            {"name", d.name},
                                            {"value", d.value},
                                            {"unit", d.unit},
                                            {"source", d.source},
                                            {"worse_value", d.worse_value},
                                            {"headroom", d.headroom},
                                            {"headroom_worse", d.headroom_worse},
                                            {"share_of_headroom", d.share_of_headroom},
                                            {"deciding_rule", d.deciding_rule},
                                            {"passes_worse", d.passes_worse}});
  }
  j["notes"] = r.notes;
  return j;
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
    auto f = open("sizing_candidates.csv");
    f << CandidatesCsv(r);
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
