// The motor and gearbox catalog the sizing sweeps (data/catalog/motors.yaml, gearboxes.yaml).
// Offline, loaded once. Every number in those files is a map {value, source, verified}: the value in the
// unit its key names, where it comes from, and whether that source was actually read (true) or the value
// is an estimate (false, the source says what it was estimated from). Loading validates every entry and
// throws forcebot::InputError listing every problem as "file:line:column: key path: why".
#pragma once

#include <string>
#include <vector>

namespace forcebot::sizing {

// One catalog number with its provenance.
struct Quantity {
  double value = 0;
  std::string unit;      // from the key's suffix: "N·m", "rpm", "kg·m^2", "W", "N·m/A", "1"
  std::string source;
  bool verified = false;
  std::string file;      // catalog file it came from
  std::string key;       // full key, e.g. "motors[omron_r88m_1l2k030t].rotor_inertia_kgm2"
};

struct Motor {
  std::string id;        // [a-z0-9_]+, unique
  std::string maker, model, family;
  Quantity rated_power_W;
  Quantity rated_torque_Nm;          // continuous (RMS) limit
  Quantity peak_torque_Nm;           // momentary maximum
  Quantity rated_speed_rpm;
  Quantity max_speed_rpm;
  Quantity rotor_inertia_kgm2;
  Quantity torque_constant_Nm_per_A;
  Quantity max_inertia_ratio;        // allowable load-to-rotor inertia ratio (vendor guideline)
};

// One ratio of a gearbox family. Torque limits are at the output shaft; inertia at the input shaft.
// A limit may be .inf (no limit: the "direct" pseudo-gearbox).
struct GearStage {
  Quantity ratio;                    // motor rev per output rev, >= 1
  Quantity efficiency;               // (0, 1]
  Quantity input_inertia_kgm2;       // referred to the input (motor) shaft
  Quantity rated_output_torque_Nm;   // nominal (continuous) output torque, compared with the RMS
  Quantity peak_output_torque_Nm;    // maximum acceleration torque, compared with the peak
  Quantity max_input_speed_rpm;
};

struct Gearbox {
  std::string id;        // [a-z0-9_]+, unique
  std::string maker, model, kind;
  std::vector<GearStage> ratios;
};

// One row of a linear stage's speed- or stroke-dependent limit: the limit applies up to and including `up_to`
// (m/s for a speed row, m for a stroke row); rows are in strictly increasing `up_to`.
struct LimitRow {
  double up_to = 0;
  Quantity limit;
};

// A linear actuator (the stage an axis' gearbox drives), with its own limits from the maker's catalogue.
// Not swept: the rig profile names the stage of each axis (drivetrain.stage). Its input shaft is the
// gearbox output shaft of the sizing ("drive shaft" in the catalogues).
struct LinearStage {
  std::string id;        // [a-z0-9_]+, unique
  std::string maker, model, guide;
  Quantity travel_per_rev_m;         // linear motion per drive-shaft revolution
  Quantity no_load_torque_Nm;        // drive-shaft torque to move the empty carriage (static friction)
  Quantity max_speed_mps;
  Quantity max_accel_mps2;
  std::vector<LimitRow> max_force_by_speed;     // maximum action force [N] by carriage speed
  std::vector<LimitRow> max_torque_by_speed;    // maximum drive-shaft torque [N·m] by carriage speed
  std::vector<LimitRow> max_torque_by_stroke;   // ... by stroke [m] (may be empty: no stroke rows)
};

// The limit a row list gives at x >= 0: the first row with up_to >= x; past the last row, the last row's.
// (A step table read on the safe side: between two catalogue rows the higher speed's, lower, value.)
double RowLimit(const std::vector<LimitRow>& rows, double x);
// The drive-shaft torque limit at carriage speed |v| on a stage of this stroke: the lower of the speed row
// and the stroke row, as the catalogue says ("the lowest value of the speed or stroke-dependent torque").
double StageTorqueLimit_Nm(const LinearStage& stage, double speed_mps, double stroke_m);

struct Catalog {
  std::string motors_file, gearboxes_file, linear_stages_file;
  std::vector<Motor> motors;
  std::vector<Gearbox> gearboxes;
  std::vector<LinearStage> linear_stages;   // empty when the catalog was parsed without linear_stages.yaml

  const LinearStage* FindLinearStage(const std::string& id) const;

  const Motor* FindMotor(const std::string& id) const;
  const Gearbox* FindGearbox(const std::string& id) const;
  // The stage of gearbox `id` whose ratio equals `ratio` (within 1e-9), or nullptr.
  const GearStage* FindStage(const std::string& id, double ratio) const;
};

// Loads and validates both files. Throws InputError (missing file, YAML syntax, missing or unknown key,
// wrong type, value out of bounds, duplicate id or ratio), naming file, line, column and key.
Catalog LoadCatalog(const std::string& motors_path, const std::string& gearboxes_path);
// LoadCatalog(dir + "/motors.yaml", dir + "/gearboxes.yaml") plus dir + "/linear_stages.yaml".
Catalog LoadCatalogDir(const std::string& dir);
// The linear stages file alone (text; the name stands for the file in messages). Throws InputError.
std::vector<LinearStage> ParseLinearStages(const std::string& yaml, const std::string& name);
// Same, from YAML text; the names stand for the files in messages (used by tests).
Catalog ParseCatalog(const std::string& motors_yaml, const std::string& motors_name,
                     const std::string& gearboxes_yaml, const std::string& gearboxes_name);

// Every Quantity of one motor / stage, in declaration order (for assumption lists).
std::vector<const Quantity*> QuantitiesOf(const Motor& m);
std::vector<const Quantity*> QuantitiesOf(const GearStage& s);
std::vector<const Quantity*> QuantitiesOf(const LinearStage& s);   // scalars, then every row's limit

}  // namespace forcebot::sizing
