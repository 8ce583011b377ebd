// Population sizing (`forcebot size --manifest M.yaml` and `forcebot size --aggregate DIR...`). Offline.
//   1. Plan: every trial of a manifest (design/mocap/manifest.hpp: paths, subject masses, marker names)
//      times every design-user mass of its `population:` map (design_masses_kg, else --design-mass).
//   2. Run: each case is an ordinary sizing run (size_job.hpp) into its own folder, `jobs` at a time.
//   3. Aggregate: from the cases' sizing.json files alone (so cases sized on other hosts, by GNU parallel
//      or a Slurm array, aggregate the same way), per axis and per demand figure the worst case (and
//      which case sets it) and the p-th percentile over the cases; the selection that covers the worst
//      case and the one that covers the percentile (the first candidate, smallest motor first, that
//      passes in at least that share of the cases).
// Demand figures at the gearbox output (peak and RMS torque, peak speed) depend only on the rig's
// stages, not on the motor; motor-side figures and the inertia ratio are those of the selection.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "design/size_run/size_job.hpp"

namespace forcebot::sizing {

struct PopulationCase {
  std::string name;                     // "<trial>_<mass>kg[_<speed>mps][_seg<k>]", also its folder under cases/
  std::string trial;                    // manifest entry name (or the trial file's stem)
  double design_mass_kg = 0;
  double walking_speed_mps = 0;         // the speed the trial is reshaped to (0: as recorded)
  int segment = -1;                     // the straight steady segment sized (-1: the longest)
  SizeOptions options;
};

struct PopulationPlan {
  std::string manifest_path;            // "" for the segments of one trial
  std::vector<double> design_masses_kg;
  std::vector<double> walking_speeds_mps;  // empty: each trial at its own speed
  bool all_segments = false;            // every straight steady segment of each trial, else the longest
  double percentile = 95;
  std::vector<PopulationCase> cases;
};

// What the command line may set over the manifest's population: map (empty / negative: the manifest's).
struct PopulationOverrides {
  std::vector<double> masses_kg;
  std::vector<double> speeds_mps;
  std::string segments;                 // "all", "longest" or "" (the manifest's, else longest)
  double percentile = -1;               // < 0: the manifest's, else 95
};

// base: the options every case starts from (profile, catalog, load model, margins, out_dir = the
// population's folder). Every trial x design mass x walking speed (population.walking_speeds_mps; none: the
// trial's own) x segment (population.segments: all / longest; all loads each trial once to count them).
// Throws InputError naming the manifest, line and key.
PopulationPlan PlanPopulation(const std::string& manifest_path, const SizeOptions& base,
                              const PopulationOverrides& overrides);
// The same with only masses and percentile set (as before segments and speeds).
PopulationPlan PlanPopulation(const std::string& manifest_path, const SizeOptions& base,
                              const std::vector<double>& masses, double percentile);
// The straight steady segments of base's one trial, each a case (at base's design mass and walking speed):
// `size --segments all` sizes each and over all. Throws InputError (the trial's).
PopulationPlan PlanSegments(const SizeOptions& base);

// Sizes every case (outputs in each case's out_dir, no report pages), `jobs` cases at a time. A case
// whose input is bad stops the run with its error, naming the case. after_case (if set) runs on the worker
// thread after a case's outputs are written (the CLI writes each case's sizing.md with it). Returns the case
// folders.
std::vector<std::string> RunPopulation(const PopulationPlan& plan, int jobs,
                                       const std::function<void(const SizeResult&)>& after_case = {});

struct CaseFigures {
  std::string name, dir, trial_file;
  double design_mass_kg = 0, subject_mass_kg = 0, walking_speed_mps = 0;
  // per axis ("x", "z"): gearbox-output peak torque N·m, RMS torque N·m, peak speed rpm
  double peak_out_torque_Nm[2] = {0, 0}, rms_out_torque_Nm[2] = {0, 0}, peak_out_speed_rpm[2] = {0, 0};
  double peak_force_N[2] = {0, 0}, peak_speed_mps[2] = {0, 0};
};

struct EnvelopeFigure {
  std::string name, unit;               // "peak torque (gearbox output)", "N·m"
  std::vector<double> values;           // one per case, in case order
  double worst = 0, at_percentile = 0;
  std::string worst_case;
};

struct PopulationSelection {
  bool found = false;
  std::string motor, gearbox;
  double gear_ratio = 0;
  std::size_t cases_passing = 0;
  double min_margin = 0;                // over the cases it covers
  // Worst over the cases it covers (motor side, this drivetrain):
  double peak_motor_torque_Nm = 0, rms_motor_torque_Nm = 0, peak_motor_speed_rpm = 0, inertia_ratio = 0;
  std::vector<std::string> uncovered;   // cases it does not pass
};

struct AxisEnvelope {
  std::string axis;
  std::vector<EnvelopeFigure> figures;  // peak torque, RMS torque, peak speed, peak force, peak linear speed
  EnvelopeFigure inertia_ratio_worst;   // of the worst-case selection, per case
  PopulationSelection worst_case, at_percentile;
};

struct Envelope {
  double percentile = 95;
  std::vector<CaseFigures> cases;
  AxisEnvelope x, z;
};

// Reads DIR/sizing.json of each folder. Throws InputError naming the file and key.
Envelope AggregateSizings(const std::vector<std::string>& dirs, double percentile, const Catalog& catalog);

// "p95", "p97.5": the percentile's short name.
std::string PercentileName(double percentile);

nlohmann::json EnvelopeJson(const Envelope& envelope);
std::string EnvelopeMarkdown(const Envelope& envelope);

// Writes population.json and population.md into out_dir (created); returns the paths.
std::vector<std::string> WriteEnvelope(const Envelope& envelope, const std::string& out_dir);

}  // namespace forcebot::sizing
