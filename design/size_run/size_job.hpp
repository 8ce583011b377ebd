// The sizing job (`forcebot size`): a walking trial in, motors and gear ratios out. Offline.
//   1. ingest the trial (design/mocap) -> each foot's platform point in the treadmill frame, 1 kHz;
//   2. place it in the rig's workspace (x centred on workspace.x_center_m, stance height on ground_z_m);
//   3. the user's load on each platform (load_model.hpp) and the Simbody gantry replay (design/gantry):
//      actuator force per axis and sample;
//   4. per axis, every catalog motor x gear ratio through the drivetrain and the sizing rules
//      (design/sizing), sized for the worse foot; the best passing one is selected;
//   5. the outputs: sizing.json, sizing_right.csv, sizing_left.csv, sizing_candidates.csv, profile.yaml
//      (sizing.md and the page: reports/pages).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/profile/rig_profile.hpp"
#include "design/mocap/summary.hpp"
#include "design/mocap/trial.hpp"
#include "design/size_run/load_model.hpp"
#include "design/size_run/speed_scaling.hpp"
#include "design/sizing/catalog.hpp"
#include "design/sizing/sizing.hpp"

namespace forcebot::sizing {

struct SizeOptions {
  mocap::TrialOptions trial;
  std::string profile_path;             // rig description (data/rig/forcebot.yaml)
  std::string catalog_dir;              // data/catalog
  LoadOptions load;
  Margins margins;
  std::string out_dir = "out/sizing";
  double walking_speed_mps = 0;         // > 0: the trial reshaped to this speed (speed_scaling.hpp); 0: as recorded
};

// One foot's replay, sample by sample, in rig coordinates (the CSV's columns before the drivetrain).
struct FootReplay {
  std::string name;                     // "right" / "left"
  std::vector<double> t_s, x_m, z_m, vx_mps, vz_mps, ax_mps2, az_mps2;
  std::vector<double> load_x_N, load_z_N, force_x_N, force_z_N;
  std::vector<std::uint8_t> stance;
  std::vector<std::pair<std::size_t, std::size_t>> cycles;  // whole gait cycles, heel strike to heel strike
  std::size_t ramp_filled_samples = 0;
};

struct AxisResult {
  std::string axis;                     // "x" / "z"
  std::vector<Candidate> sweep;         // ranked
  const Candidate* selected = nullptr;  // best passing, or nullptr
  const Candidate* paper = nullptr;     // the profile's (the paper's) drivetrain, if in the catalog
  AxisMechanics mechanics;
  double coulomb_N = 0, viscous_Ns_per_m = 0;
  RuleCheck workspace;
};

// One unverified number the selection rests on, and the selection with that number 20 % worse
// (design/size_run/sensitivity.hpp says how each kind of number is made worse).
struct UnverifiedDependency {
  std::string axis;             // "x" / "z"
  std::string name;             // catalog "file: key" or "rig profile: key"
  double value = 0;
  std::string unit, source;
  double worse_value = 0;       // the value tried
  double headroom = 0;          // the selection's min headroom as sized
  double headroom_worse = 0;    // ... with the worse value
  double share_of_headroom = 0; // (headroom - headroom_worse) / headroom (> 1: the margin is used up)
  std::string deciding_rule;    // the check with the least headroom with the worse value
  bool passes_worse = false;    // the selected candidate still passes every check with it
};

struct SizeResult {
  SizeOptions options;
  mocap::Trial trial;
  mocap::TrialSummary summary;
  profile::RigProfile rig;              // as loaded
  profile::RigProfile chosen;           // with the selected drivetrains (profile.yaml)
  Catalog catalog;
  FootReplay right, left;
  AxisResult x, z;
  bool passes = false;                  // both axes have a passing candidate and the workspace fits
  SpeedScaling speed_scaling;           // what --walking-speed did to the trial (applied false: nothing)
  std::vector<UnverifiedDependency> unverified;  // what the selection rests on that no source confirms
  std::vector<std::string> notes;
};

// The paper's Table 1 (section 2.1; DESIGN.md "Numbers from the paper"), for the comparison columns. Its
// "motor torque" and "motor speed" are gearbox-output figures. 0: the paper gives none.
struct PaperTable1 {
  double step_length_m = 0.67, clearance_m = 0.14;
  double vx_mps = 2.92, vz_mps = 0.86, ax_mps2 = 26.75, az_mps2 = 15.06;
  double x_torque_Nm = 24.1, z_torque_Nm = 40.3;
  double x_force_N = 1179, z_force_N = 1058;
  double x_speed_rpm = 1351, z_speed_rpm = 403;
  double x_ratio = 3, z_ratio = 10;
  double x_rated_after_Nm = 19.11, z_rated_after_Nm = 63.7;
  double x_rated_force_N = 932.2, z_rated_force_N = 1676.3;
  double x_peak_after_Nm = 57.3, z_peak_after_Nm = 191;
  double x_peak_force_N = 2795, z_peak_force_N = 5078.9;
  double x_max_after_rpm = 1667, z_max_after_rpm = 500;
};

// One foot's demand on one axis (x_axis: X, else Z), the sweep's input, from its replay.
AxisDemand DemandOf(const FootReplay& foot, bool x_axis);

// Step 3's inverse dynamics: each foot's force_x_N / force_z_N from its trajectory and load_*_N, with the
// rig's moving masses and friction (the Simbody gantry).
void ComputeActuatorForces(const profile::RigProfile& rig, double gravity_mps2, FootReplay& right, FootReplay& left);

// Runs steps 1-4. Throws forcebot::InputError for bad input (trial, profile, catalog, options).
SizeResult RunSizing(const SizeOptions& options);

// Step 5: writes sizing.json, sizing_right.csv, sizing_left.csv, sizing_candidates.csv and profile.yaml into
// options.out_dir (created).
// Returns the paths written. sizing.md, the summary for people, is a report: reports/pages/sizing_markdown.hpp.
std::vector<std::string> WriteSizingOutputs(const SizeResult& result);

// The sizing.json document (with the assumptions, each with its source and whether it was verified).
nlohmann::json SizingJson(const SizeResult& result);
// sizing_candidates.csv: one row per candidate of both axes (axis, rank, motor, gearbox, gear_ratio, passes,
// min_headroom), then per rule its utilisation (demand / limit) and passes (1/0); empty where it has no limit.
std::string CandidatesCsv(const SizeResult& result);

// The candidate the profile and the tables show on an axis: the selection, else the rig's own, else the closest.
const Candidate& Chosen(const AxisResult& axis);

// The CSV header of sizing_<foot>.csv (README.md, `forcebot size` outputs: one row per 1 kHz sample).
extern const char* const kSizingCsvHeader;

}  // namespace forcebot::sizing
