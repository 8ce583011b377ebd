// Motor / gearbox sizing of one axis from the actuator demand the gantry replay produces.
// Offline. Input: per foot, the time series of actuator force [N], velocity [m/s] and acceleration [m/s^2]
// (uniformly sampled, 1 kHz from the replay) with the sample ranges of whole gait cycles; the catalog; the
// axis' stage (travel per output rev, moving mass). Output: every motor x gearbox ratio as a Candidate with
// its figures, the vendor sizing rules checked with margins, and why it fails; plus the motor-side series.
//
// Rules (each with its margin m, convention: PASS iff demand * (1 + m) <= limit):
//   peak_motor_torque   max |tau_m|                         <= motor momentary maximum     margin peak_torque
//   rms_motor_torque    sqrt(mean tau_m^2 over the cycles)  <= motor rated torque          margin rms_torque
//   peak_motor_speed    max |n_m|                           <= motor maximum speed         margin speed
//   inertia_ratio       J_load / J_rotor (see below)        <= motor family's allowable    margin inertia_ratio
//   gear_peak_torque    max |tau_o|                         <= gearbox peak output torque  margin peak_torque
//   gear_rms_torque     RMS tau_o over the cycles           <= gearbox rated output torque margin rms_torque
//   gear_input_speed    max |n_m|                           <= gearbox maximum input speed margin speed
// and, when the axis names its linear stage (AxisMechanics::stage), the stage's own limits:
//   stage_force         max_k |F_k| / F_max(|v_k|)  <= 1     (the action force row at that speed)  margin peak_torque
//   stage_drive_torque  max_k |tau_o,k| / T_max(|v_k|, stroke) <= 1 (the lower of the speed and the stroke row)
//                                                                                                   margin peak_torque
//   stage_speed         max |v|                             <= stage maximum speed         margin speed
//   stage_accel         max |a|                             <= stage maximum acceleration  margin accel
// (the speed-dependent rules report the worst sample's demand and the limit at its speed).
// (a gearbox rule with an infinite limit, i.e. direct drive, is not listed). Peaks are over the whole record;
// RMS over the union of the whole gait cycles given (the whole record when none are given, and the figures
// say so). The worse foot decides each rule. J_load = (m (p/2pi)^2 + J_o) / i^2 + J_g: the moving mass and
// output-side inertia reflected through the gear, plus the gearbox's own input inertia (load to the rotor).
// The motor torque is tau_m of drivetrain.hpp: the replay's force already contains m a of the moving mass,
// so only the rotor and gearbox inertia are added here (no double counting).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "control/profile/rig_profile.hpp"
#include "design/sizing/catalog.hpp"
#include "design/sizing/drivetrain.hpp"

namespace forcebot::sizing {

// What one foot's actuator on this axis must do, sample by sample.
struct AxisDemand {
  std::string label;                 // "right" / "left" (used in reasons); may be empty
  std::vector<double> t_s, force_N, v_mps, a_mps2;
  // [begin, end) sample index ranges of whole gait cycles, for RMS. Empty -> whole record (said so).
  std::vector<std::pair<std::size_t, std::size_t>> cycles;
};

// The linear stage of the axis (from the rig profile).
struct AxisMechanics {
  double travel_per_rev_m = 0;       // travel per gearbox-output revolution
  double moving_mass_kg = 0;         // what the axis moves (for the inertia ratio only; m a is in the force)
  double output_inertia_kgm2 = 0;    // rotating stage parts not in the force (see DrivetrainParams)
  const LinearStage* stage = nullptr;  // the axis' linear stage (its four rules); nullptr: not checked
  double stroke_m = 0;               // the stage's stroke (for its stroke-dependent torque row)
};

// Sizing margins. Convention: a rule passes iff demand * (1 + margin) <= limit, i.e. the limit must exceed
// the demand by at least that fraction. workspace_m is a distance kept free at each end of the travel.
struct Margins {
  double peak_torque = 0.20;         // motor momentary maximum and gearbox peak output torque
  double rms_torque = 0.20;          // motor rated torque and gearbox rated output torque
  double speed = 0.10;               // motor and gearbox maximum speed
  double inertia_ratio = 0.0;        // the vendors' allowable ratio is already a guideline with margin
  double accel = 0.10;               // linear stage maximum acceleration
  double workspace_m = 0.02;         // trajectory must stay this far inside each end of the travel
};

// Figures of one candidate on one foot (or the worst over the feet: each field the max over them).
struct AxisFigures {
  double peak_force_N = 0;           // max |F|
  double peak_speed_mps = 0;         // max |v|
  double peak_accel_mps2 = 0;        // max |a|
  double peak_out_torque_Nm = 0;     // max |tau_o|  (gearbox output shaft)
  double rms_out_torque_Nm = 0;      // RMS tau_o over the cycles
  double peak_out_speed_rpm = 0;     // max |n_o|
  double peak_motor_torque_Nm = 0;   // max |tau_m|
  double rms_motor_torque_Nm = 0;    // RMS tau_m over the cycles
  double peak_motor_speed_rpm = 0;   // max |n_m|
  double inertia_ratio = 0;          // J_load / J_rotor
  // The stage's speed-dependent rules at their worst sample (0 when the axis names no stage):
  double stage_force_N = 0, stage_force_limit_N = 0;        // |F| there and the action force row at its speed
  double stage_torque_Nm = 0, stage_torque_limit_Nm = 0;    // |tau_o| there and the drive-shaft torque limit
  std::string rms_basis;             // "2 whole gait cycles, 2.210 s" or "whole record (no whole gait cycle given), 2.500 s"
};

struct RuleCheck {
  std::string rule;                  // "peak_motor_torque", ... (see the table above)
  std::string description;           // "peak motor torque"
  double demand = 0;                 // worst foot's figure
  double limit = 0;                  // catalog limit
  double margin = 0;                 // configured margin (fraction; metres for the workspace)
  double utilisation = 0;            // demand / limit
  bool passes = false;               // demand * (1 + margin) <= limit
  std::string unit;
  int foot = -1;                     // index into the per-foot demands of the worse foot (-1: n/a)
};

struct Candidate {
  std::string axis;                  // "x" / "z"
  std::string motor;                 // catalog motor id
  std::string gearbox;               // catalog gearbox id
  double gear_ratio = 1;
  AxisFigures figures;               // worst over the feet, field by field
  std::vector<AxisFigures> per_foot;
  std::vector<RuleCheck> checks;
  bool passes = false;               // every check passes
  std::vector<std::string> reasons;  // one per failing check, e.g.
      // "peak motor torque 21.30 N·m (right) x (1 + 0.20) = 25.56 N·m > limit 19.10 N·m, by 6.46 N·m"
  double min_margin = 0;             // min over checks of limit / demand - 1 (the headroom; >= margin when passing)
  int rank = 0;                      // 1-based position in the sweep's order
};

// The four motor-side series of the CSV, one value per sample.
struct MotorSeries {
  std::vector<double> out_torque_Nm, out_speed_rpm, motor_torque_Nm, motor_speed_rpm;
};

// Checks sizes (all series as long as t_s, non-empty), t_s strictly increasing, cycles inside the record
// with begin < end, values finite. Throws InputError naming `where` and the field.
void ValidateDemand(const AxisDemand& demand, const std::string& where);

// sqrt( sum_{k in U} x_k^2 / |U| ), U = union of the [begin, end) ranges (whole record if none).
// Overlapping ranges count each sample once. Throws InputError for a range outside x or begin >= end.
double RmsOverCycles(const std::vector<double>& x, const std::vector<std::pair<std::size_t, std::size_t>>& cycles);

// Drivetrain of a candidate on an axis.
DrivetrainParams MakeDrivetrain(const Motor& motor, const GearStage& stage, const AxisMechanics& mech);

// tau_o, n_o, tau_m, n_m for every sample (EvaluateDrivetrain applied sample by sample).
MotorSeries ComputeSeries(const AxisDemand& demand, const DrivetrainParams& drivetrain);

// Figures of one foot for one drivetrain (the stage figures too when `stage` is given).
AxisFigures ComputeFigures(const AxisDemand& demand, const DrivetrainParams& drivetrain, double moving_mass_kg,
                           const LinearStage* stage = nullptr, double stroke_m = 0);

// One candidate: figures per foot, every rule on the worse foot, reasons for each failure.
Candidate EvaluateCandidate(const std::string& axis, const std::vector<AxisDemand>& per_foot, const Motor& motor,
                            const Gearbox& gearbox, const GearStage& stage, const AxisMechanics& mech,
                            const Margins& margins);

// Every motor x gearbox ratio of the catalog, sized for the worse foot, in this order:
//   passing first: smallest motor first (rated power, then rated torque), then largest min_margin;
//   failing after: closest to passing first (smallest worst required/limit over the failing rules).
// Ranks are set 1..N. Throws InputError for no feet, an invalid demand or a non-positive travel/mass.
std::vector<Candidate> Sweep(const std::string& axis, const std::vector<AxisDemand>& per_foot,
                             const Catalog& catalog, double travel_per_rev_m, double moving_mass_kg,
                             const Margins& margins);
std::vector<Candidate> Sweep(const std::string& axis, const std::vector<AxisDemand>& per_foot,
                             const Catalog& catalog, const AxisMechanics& mech, const Margins& margins);

// First passing candidate of a sweep (the selection), or nullptr.
const Candidate* BestCandidate(const std::vector<Candidate>& sweep);
// The candidate with this motor, gearbox and ratio, or nullptr.
const Candidate* FindCandidate(const std::vector<Candidate>& sweep, const std::string& motor,
                               const std::string& gearbox, double gear_ratio);

// Workspace rule of one axis: required = (max - min) + 2 workspace_m <= limit (the travel).
// demand = max - min, margin = workspace_m (metres), passes as stated.
RuleCheck CheckWorkspace(const std::string& axis, double min_m, double max_m, double limit_m, const Margins& margins);

// The profile's drivetrain for a chosen candidate (catalog values copied in; encoder left at its default).
profile::Drivetrain ToProfileDrivetrain(const Catalog& catalog, const Candidate& candidate, double travel_per_rev_m);

// The catalog numbers a candidate's figures and checks rest on (motor, then gear stage), for the report's
// assumption list; filter on !verified for "every unverified number used".
std::vector<Quantity> NumbersUsed(const Catalog& catalog, const Candidate& candidate);

// Margins from YAML text: a map with any of peak_torque, rms_torque, speed, inertia_ratio, accel, workspace_m
// (each a number >= 0; unknown keys rejected); missing keys keep the defaults. Throws InputError naming where.
Margins MarginsFromYaml(const std::string& yaml_text, const std::string& where);

// "%.2f" below 100, "%.1f" below 1000, "%.0f" above: the number format of the reasons.
std::string FormatNumber(double x);

}  // namespace forcebot::sizing
