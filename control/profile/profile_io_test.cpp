// Tests of the rig profile loader/validator/writer on the shipped data/rig/forcebot.yaml: it loads clean and
// matches the paper and SOURCES.md; write/load round trips exactly; every validation rule trips on a small
// edit of the real file, naming the key path and line; unknown keys get a suggestion; defaults are noted.
#include "control/profile/profile_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"

namespace forcebot::profile {
namespace {

const std::string kShipped = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";
constexpr double kPi = 3.14159265358979323846;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

RigProfile Shipped() { return LoadProfileOrThrow(kShipped); }

// ---- editing the canonical text (ToYaml's 2-space layout) by key path ----

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

size_t Indent(const std::string& l) { return l.find_first_not_of(' '); }

bool IsContent(const std::string& l) {
  const size_t i = Indent(l);
  return i != std::string::npos && l[i] != '#';
}

// Index of the line holding the key at `path`, or -1.
int FindKey(const std::vector<std::string>& lines, const std::string& path) {
  std::vector<std::string> stack;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!IsContent(lines[i])) continue;
    const size_t ind = Indent(lines[i]);
    stack.resize(ind / 2);
    stack.push_back(lines[i].substr(ind, lines[i].find(':') - ind));
    std::string p;
    for (const std::string& k : stack) p += (p.empty() ? "" : ".") + k;
    if (p == path) return static_cast<int>(i);
  }
  return -1;
}

int LineOf(const std::string& text, const std::string& path) { return FindKey(SplitLines(text), path) + 1; }

std::string SetValue(const std::string& text, const std::string& path, const std::string& value) {
  std::vector<std::string> lines = SplitLines(text);
  const int i = FindKey(lines, path);
  EXPECT_GE(i, 0) << path;
  if (i < 0) return text;
  lines[i] = lines[i].substr(0, lines[i].find(':')) + (value.empty() ? ":" : ": " + value);
  return JoinLines(lines);
}

// Removes the key (with its subtree and its provenance notes).
std::string RemoveKey(const std::string& text, const std::string& path) {
  std::vector<std::string> lines = SplitLines(text);
  for (const std::string& p : {path, path + "_source", path + "_verified"}) {
    const int i = FindKey(lines, p);
    if (i < 0) continue;
    const size_t ind = Indent(lines[i]);
    size_t end = i + 1;
    while (end < lines.size() && (!IsContent(lines[end]) || Indent(lines[end]) > ind)) ++end;
    lines.erase(lines.begin() + i, lines.begin() + end);
  }
  EXPECT_LT(FindKey(lines, path), 0);
  return JoinLines(lines);
}

// Inserts `line` (no indentation) as a sibling right after the scalar key at `path`.
std::string InsertAfter(const std::string& text, const std::string& path, const std::string& line) {
  std::vector<std::string> lines = SplitLines(text);
  const int i = FindKey(lines, path);
  EXPECT_GE(i, 0) << path;
  lines.insert(lines.begin() + i + 1, std::string(Indent(lines[i]), ' ') + line);
  return JoinLines(lines);
}

const Problem* FindProblem(const LoadResult& r, const std::string& key) {
  for (const Problem& p : r.problems) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

std::string Dump(const LoadResult& r) { return FormatProblems(r.problems, r.path); }

bool HasSource(const RigProfile& p, const std::string& key, bool* verified = nullptr) {
  for (const SourceNote& s : p.sources) {
    if (s.key == key) {
      if (verified) *verified = s.verified;
      return !s.source.empty();
    }
  }
  return false;
}

// ---- the shipped profile ----

TEST(HostileProfile, DeepNestingIsRefusedBeforeParsingWithItsPlace) {
  const LoadResult r = LoadProfileFromString("control:\n  x: " + std::string(100000, '['), "deep.yaml");
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].message.find("nested deeper than 64 levels"), std::string::npos) << r.problems[0].message;
  EXPECT_EQ(r.problems[0].line, 2);
  EXPECT_EQ(r.problems[0].column, 6 + 64);
  // Brackets inside quotes and comments do not count.
  const LoadResult q = LoadProfileFromString("a: '" + std::string(100, '[') + "' # " + std::string(100, '{') + "\n", "q.yaml");
  for (const Problem& p : q.problems) EXPECT_EQ(p.message.find("nested deeper"), std::string::npos) << p.message;
}

TEST(HostileProfile, ADirectoryIsNamedAsADirectory) {
  const LoadResult r = LoadProfile(FORCEBOT_SOURCE_DIR "/data/rig");
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_NE(r.problems[0].message.find("is a directory, expected a rig profile"), std::string::npos)
      << r.problems[0].message;
}

TEST(ShippedProfile, LoadsWithNoProblemsAndNoDefaults) {
  const LoadResult r = LoadProfile(kShipped);
  EXPECT_TRUE(r.ok()) << Dump(r);
  EXPECT_TRUE(r.notes.empty()) << "the shipped profile should give every field; defaults used: " << r.notes.size()
                               << (r.notes.empty() ? "" : " first: " + r.notes.front());
  // The CAN bus layout (control/can reads it) is carried verbatim.
  EXPECT_NE(r.profile.bus_yaml.find("bitrate_bps"), std::string::npos);
}

TEST(ShippedProfile, NumbersMatchThePaper) {
  const RigProfile p = Shipped();
  EXPECT_DOUBLE_EQ(p.workspace.x_range_m, 1.0);
  EXPECT_DOUBLE_EQ(p.workspace.z_range_m, 0.5);
  EXPECT_DOUBLE_EQ(p.design_user_mass_kg, 90.0);
  for (const Axis* a : {&p.x, &p.z}) {
    EXPECT_DOUBLE_EQ(a->drivetrain.motor_rated_torque_Nm, 6.37);
    EXPECT_DOUBLE_EQ(a->drivetrain.motor_peak_torque_Nm, 19.1);
    EXPECT_DOUBLE_EQ(a->drivetrain.motor_torque_constant_Nm_per_A, 0.56);
    EXPECT_DOUBLE_EQ(a->drivetrain.motor_rated_speed_rpm, 3000);
    EXPECT_DOUBLE_EQ(a->drivetrain.motor_max_speed_rpm, 5000);
    // The paper's hand-tuned 8 kg / 4 N s/m are replaced by fitted gains (forcebot fit admittance), which
    // must say so in their provenance.
    EXPECT_NE(a->admittance.provenance.find("fit admittance"), std::string::npos);
    EXPECT_GT(a->admittance.mass_kg, 0.5);
    EXPECT_LT(a->admittance.mass_kg, 8.0);
    EXPECT_EQ(a->admittance.discretisation, "zoh");
    EXPECT_DOUBLE_EQ(a->limits.max_speed_mps, 1.0);
    EXPECT_GE(a->limits.max_accel_mps2, 26.75);  // the mocap peaks of Table 1
    EXPECT_DOUBLE_EQ(a->drivetrain.encoder_counts_per_rev, 8388608.0);
  }
  EXPECT_DOUBLE_EQ(p.x.drivetrain.gear_ratio, 3.0);
  EXPECT_DOUBLE_EQ(p.z.drivetrain.gear_ratio, 10.0);
  // Travel per output revolution: X from Table 1's rated torque and force after the gear, 2 pi T / F; Z the
  // OSP-E32BHD's 240 mm per drive-shaft revolution (Parker PDE2600PNUK p. 310), within 0.6 % of Table 1's.
  EXPECT_NEAR(p.x.drivetrain.travel_per_rev_m, 2 * kPi * 19.11 / 932.2, 1e-4);
  EXPECT_DOUBLE_EQ(p.z.drivetrain.travel_per_rev_m, 0.240);
  EXPECT_NEAR(p.z.drivetrain.travel_per_rev_m, 2 * kPi * 63.7 / 1676.3, 0.006 * 0.240);
  // Table 1's after-gear max speed: motor max / ratio.
  EXPECT_NEAR(p.x.drivetrain.motor_max_speed_rpm / p.x.drivetrain.gear_ratio, 1667, 0.5);
  EXPECT_NEAR(p.z.drivetrain.motor_max_speed_rpm / p.z.drivetrain.gear_ratio, 500, 0.5);
  // Workspace = hard travel.
  EXPECT_DOUBLE_EQ(p.x.limits.max_m - p.x.limits.min_m, p.workspace.x_range_m);
  EXPECT_DOUBLE_EQ(p.z.limits.max_m - p.z.limits.min_m, p.workspace.z_range_m);
  EXPECT_DOUBLE_EQ(p.control.period_s, 0.001);
  EXPECT_DOUBLE_EQ(p.safety.max_actuator_speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(p.safety.max_walking_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(p.safety.estop_heartbeat_period_s, 0.1);
  EXPECT_EQ(p.safety.estop_missed_periods, 2);
  EXPECT_EQ(p.walking.speed_mode, "fixed");
  EXPECT_DOUBLE_EQ(p.walking.speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(p.walking.max_speed_mps, 0.5);
  EXPECT_LE(p.user.leg_stiffness_min_N_per_m, p.user.leg_stiffness_N_per_m);
  EXPECT_GE(p.user.leg_stiffness_max_N_per_m, p.user.leg_stiffness_N_per_m);
}

TEST(ShippedProfile, FactsCarryProvenance) {
  const RigProfile p = Shipped();
  const std::vector<std::string> need_source = {
      "drivetrain.motor_inertia_kgm2", "drivetrain.gear_efficiency", "drivetrain.gear_inertia_kgm2",
      "drivetrain.travel_per_rev_m",   "drivetrain.gear_ratio",      "drivetrain.max_inertia_ratio",
      "mechanics.moving_mass_kg",      "mechanics.coulomb_friction_N", "mechanics.viscous_friction_Ns_per_m",
      "drivetrain.motor_peak_torque_Nm"};
  {
    bool verified = true;
    ASSERT_TRUE(HasSource(p, "axes.x.drivetrain.travel_per_rev_m", &verified));
    EXPECT_FALSE(verified) << "X's travel is derived from Table 1";
  }
  for (const char* axis : {"axes.x.", "axes.z."}) {
    for (const std::string& k : need_source) EXPECT_TRUE(HasSource(p, axis + k)) << axis + k;
    // Estimates and derived numbers must not claim to be verified (Z's travel is read in Parker's catalogue).
    for (const std::string& k : {std::string("mechanics.moving_mass_kg"), std::string("drivetrain.motor_inertia_kgm2"),
                                 std::string("mechanics.coulomb_friction_N"), std::string("drivetrain.motor_max_speed_rpm")}) {
      bool verified = true;
      ASSERT_TRUE(HasSource(p, axis + k, &verified)) << axis + k;
      EXPECT_FALSE(verified) << axis + k;
    }
  }
  for (const char* k : {"workspace.x_range_m", "control.period_s", "safety.estop_heartbeat_period_s",
                        "sensor.stiffness_N_per_m", "user.leg_stiffness_N_per_m", "design_user_mass_kg"}) {
    EXPECT_TRUE(HasSource(p, k)) << k;
  }
}

// SOURCES.md lists each component with its estimated mass; forcebot.yaml's moving masses are their sums.
TEST(ShippedProfile, MovingMassesAreTheSumOfTheComponentsInSourcesMd) {
  std::istringstream in(ReadFile(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/SOURCES.md"));
  double z = 0, x_only = 0;
  int rows = 0;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("| Z |", 0) != 0 && l.rfind("| X |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream row(l);
    for (std::string c; std::getline(row, c, '|');) cells.push_back(c);
    ASSERT_GE(cells.size(), 4u) << l;
    const double m = std::stod(cells[3]);
    (l[2] == 'Z' ? z : x_only) += m;
    ++rows;
  }
  ASSERT_GE(rows, 10);
  const RigProfile p = Shipped();
  EXPECT_NEAR(p.z.mechanics.moving_mass_kg, z, 1e-9);
  EXPECT_NEAR(p.x.mechanics.moving_mass_kg, z + x_only, 1e-9);
}

// ---- round trip ----

void ExpectSameAxis(const Axis& a, const Axis& b, const std::string& n) {
  SCOPED_TRACE(n);
  const Drivetrain &da = a.drivetrain, &db = b.drivetrain;
  EXPECT_EQ(da.motor, db.motor);
  EXPECT_EQ(da.motor_rated_torque_Nm, db.motor_rated_torque_Nm);
  EXPECT_EQ(da.motor_peak_torque_Nm, db.motor_peak_torque_Nm);
  EXPECT_EQ(da.motor_max_speed_rpm, db.motor_max_speed_rpm);
  EXPECT_EQ(da.motor_rated_speed_rpm, db.motor_rated_speed_rpm);
  EXPECT_EQ(da.motor_inertia_kgm2, db.motor_inertia_kgm2);
  EXPECT_EQ(da.motor_torque_constant_Nm_per_A, db.motor_torque_constant_Nm_per_A);
  EXPECT_EQ(da.max_inertia_ratio, db.max_inertia_ratio);
  EXPECT_EQ(da.gearbox, db.gearbox);
  EXPECT_EQ(da.gear_ratio, db.gear_ratio);
  EXPECT_EQ(da.gear_efficiency, db.gear_efficiency);
  EXPECT_EQ(da.gear_inertia_kgm2, db.gear_inertia_kgm2);
  EXPECT_EQ(da.travel_per_rev_m, db.travel_per_rev_m);
  EXPECT_EQ(da.encoder_counts_per_rev, db.encoder_counts_per_rev);
  EXPECT_EQ(a.mechanics.moving_mass_kg, b.mechanics.moving_mass_kg);
  EXPECT_EQ(a.mechanics.coulomb_friction_N, b.mechanics.coulomb_friction_N);
  EXPECT_EQ(a.mechanics.viscous_friction_Ns_per_m, b.mechanics.viscous_friction_Ns_per_m);
  EXPECT_EQ(a.limits.min_m, b.limits.min_m);
  EXPECT_EQ(a.limits.max_m, b.limits.max_m);
  EXPECT_EQ(a.limits.soft_margin_m, b.limits.soft_margin_m);
  EXPECT_EQ(a.limits.max_speed_mps, b.limits.max_speed_mps);
  EXPECT_EQ(a.limits.max_accel_mps2, b.limits.max_accel_mps2);
  EXPECT_EQ(a.velocity_loop.gain, b.velocity_loop.gain);
  EXPECT_EQ(a.velocity_loop.tau_s, b.velocity_loop.tau_s);
  EXPECT_EQ(a.velocity_loop.delay_s, b.velocity_loop.delay_s);
  EXPECT_EQ(a.velocity_loop.provenance, b.velocity_loop.provenance);
  EXPECT_EQ(a.admittance.mass_kg, b.admittance.mass_kg);
  EXPECT_EQ(a.admittance.damping_Ns_per_m, b.admittance.damping_Ns_per_m);
  EXPECT_EQ(a.admittance.transition_mass_kg, b.admittance.transition_mass_kg);
  EXPECT_EQ(a.admittance.transition_damping_Ns_per_m, b.admittance.transition_damping_Ns_per_m);
  EXPECT_EQ(a.admittance.transition_window_s, b.admittance.transition_window_s);
  EXPECT_EQ(a.admittance.discretisation, b.admittance.discretisation);
  EXPECT_EQ(a.admittance.provenance, b.admittance.provenance);
}

// Written out field by field, independently of the loader's schema, so a field the schema forgot fails here.
void ExpectSameProfile(const RigProfile& a, const RigProfile& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.generated_by, b.generated_by);
  EXPECT_EQ(a.design_user_mass_kg, b.design_user_mass_kg);
  EXPECT_EQ(a.workspace.x_range_m, b.workspace.x_range_m);
  EXPECT_EQ(a.workspace.z_range_m, b.workspace.z_range_m);
  EXPECT_EQ(a.workspace.x_center_m, b.workspace.x_center_m);
  EXPECT_EQ(a.workspace.ground_z_m, b.workspace.ground_z_m);
  EXPECT_EQ(a.workspace.margin_m, b.workspace.margin_m);
  ExpectSameAxis(a.x, b.x, "x");
  ExpectSameAxis(a.z, b.z, "z");
  EXPECT_EQ(a.control.period_s, b.control.period_s);
  const Walking &wa = a.walking, &wb = b.walking;
  EXPECT_EQ(wa.speed_mode, wb.speed_mode);
  EXPECT_EQ(wa.speed_mps, wb.speed_mps);
  EXPECT_EQ(wa.max_speed_mps, wb.max_speed_mps);
  EXPECT_EQ(wa.user_mass_kg, wb.user_mass_kg);
  EXPECT_EQ(wa.speed_bias_deadband_N, wb.speed_bias_deadband_N);
  EXPECT_EQ(wa.speed_leak_per_s, wb.speed_leak_per_s);
  EXPECT_EQ(wa.swing_lift_force_N, wb.swing_lift_force_N);
  EXPECT_EQ(wa.stance_load_force_N, wb.stance_load_force_N);
  EXPECT_EQ(wa.debounce_s, wb.debounce_s);
  EXPECT_EQ(wa.ground_contact_tolerance_m, wb.ground_contact_tolerance_m);
  EXPECT_EQ(wa.toe_off_unload_force_N, wb.toe_off_unload_force_N);
  EXPECT_EQ(wa.push_off_assist_vx_mps, wb.push_off_assist_vx_mps);
  EXPECT_EQ(wa.push_off_assist_vz_mps, wb.push_off_assist_vz_mps);
  EXPECT_EQ(wa.push_off_assist_window_s, wb.push_off_assist_window_s);
  EXPECT_EQ(wa.swing_feedforward_gain, wb.swing_feedforward_gain);
  const Safety &sa = a.safety, &sb = b.safety;
  EXPECT_EQ(sa.max_actuator_speed_mps, sb.max_actuator_speed_mps);
  EXPECT_EQ(sa.max_walking_speed_mps, sb.max_walking_speed_mps);
  EXPECT_EQ(sa.stop_decel_mps2, sb.stop_decel_mps2);
  EXPECT_EQ(sa.estop_heartbeat_period_s, sb.estop_heartbeat_period_s);
  EXPECT_EQ(sa.estop_missed_periods, sb.estop_missed_periods);
  EXPECT_EQ(sa.sensor_timeout_s, sb.sensor_timeout_s);
  EXPECT_EQ(sa.sensor_max_force_N, sb.sensor_max_force_N);
  EXPECT_EQ(sa.command_timeout_s, sb.command_timeout_s);
  EXPECT_EQ(a.sensor.stiffness_N_per_m, b.sensor.stiffness_N_per_m);
  EXPECT_EQ(a.sensor.damping_Ns_per_m, b.sensor.damping_Ns_per_m);
  EXPECT_EQ(a.sensor.noise_N, b.sensor.noise_N);
  EXPECT_EQ(a.sensor.quantisation_N, b.sensor.quantisation_N);
  EXPECT_EQ(a.sensor.latency_cycles, b.sensor.latency_cycles);
  const VirtualUser &ua = a.user, &ub = b.user;
  EXPECT_EQ(ua.mass_kg, ub.mass_kg);
  EXPECT_EQ(ua.leg_stiffness_N_per_m, ub.leg_stiffness_N_per_m);
  EXPECT_EQ(ua.leg_damping_Ns_per_m, ub.leg_damping_Ns_per_m);
  EXPECT_EQ(ua.leg_stiffness_min_N_per_m, ub.leg_stiffness_min_N_per_m);
  EXPECT_EQ(ua.leg_stiffness_max_N_per_m, ub.leg_stiffness_max_N_per_m);
  EXPECT_EQ(ua.leg_damping_min_Ns_per_m, ub.leg_damping_min_Ns_per_m);
  EXPECT_EQ(ua.leg_damping_max_Ns_per_m, ub.leg_damping_max_Ns_per_m);
  EXPECT_EQ(ua.leg_mass_kg, ub.leg_mass_kg);
  EXPECT_EQ(a.bus_yaml, b.bus_yaml);
  ASSERT_EQ(a.sources.size(), b.sources.size());
  for (size_t i = 0; i < a.sources.size(); ++i) {
    EXPECT_EQ(a.sources[i].key, b.sources[i].key);
    EXPECT_EQ(a.sources[i].source, b.sources[i].source);
    EXPECT_EQ(a.sources[i].verified, b.sources[i].verified);
  }
  EXPECT_TRUE(ProfileDifferences(a, b).empty());
}

// Every field moved off its shipped (and header-default) value, still within its bounds, written out by hand:
// a field the schema forgot would come back at its default and fail the comparison.
void Bump(double& v) { v = v == 0 ? 0.001 : v * 1.01; }
void BumpAxis(Axis& a) {
  Drivetrain& d = a.drivetrain;
  d.motor += "_b";
  for (double* v : {&d.motor_rated_torque_Nm, &d.motor_peak_torque_Nm, &d.motor_max_speed_rpm, &d.motor_rated_speed_rpm,
                    &d.motor_inertia_kgm2, &d.motor_torque_constant_Nm_per_A, &d.max_inertia_ratio, &d.gear_ratio,
                    &d.gear_efficiency, &d.gear_inertia_kgm2, &d.travel_per_rev_m, &d.encoder_counts_per_rev,
                    &a.mechanics.moving_mass_kg, &a.mechanics.coulomb_friction_N, &a.mechanics.viscous_friction_Ns_per_m,
                    &a.limits.min_m, &a.limits.max_m, &a.limits.soft_margin_m, &a.limits.max_speed_mps,
                    &a.limits.max_accel_mps2, &a.velocity_loop.gain, &a.velocity_loop.tau_s, &a.velocity_loop.delay_s,
                    &a.admittance.mass_kg, &a.admittance.damping_Ns_per_m, &a.admittance.transition_mass_kg,
                    &a.admittance.transition_damping_Ns_per_m, &a.admittance.transition_window_s}) {
    Bump(*v);
  }
  d.gearbox += "_b";
  a.velocity_loop.provenance += " (b)";
  a.admittance.discretisation = "backward_euler";
  a.admittance.provenance += " (b)";
}
RigProfile Bumped() {
  RigProfile p = Shipped();
  p.name += "_b";
  p.generated_by += " (b)";
  BumpAxis(p.x);
  BumpAxis(p.z);
  Workspace& w = p.workspace;
  Walking& k = p.walking;
  Safety& s = p.safety;
  SensorModel& n = p.sensor;
  VirtualUser& u = p.user;
  for (double* v : {&p.design_user_mass_kg, &w.x_range_m, &w.z_range_m, &w.x_center_m, &w.ground_z_m, &w.margin_m,
                    &p.control.period_s, &k.speed_mps, &k.max_speed_mps, &k.user_mass_kg, &k.speed_bias_deadband_N,
                    &k.speed_leak_per_s, &k.swing_lift_force_N, &k.stance_load_force_N, &k.debounce_s,
                    &k.ground_contact_tolerance_m, &k.toe_off_unload_force_N, &k.push_off_assist_vx_mps,
                    &k.push_off_assist_vz_mps, &k.push_off_assist_window_s, &k.swing_feedforward_gain,
                    &s.max_actuator_speed_mps, &s.max_walking_speed_mps,
                    &s.stop_decel_mps2, &s.estop_heartbeat_period_s, &s.sensor_timeout_s, &s.sensor_max_force_N,
                    &s.command_timeout_s, &n.stiffness_N_per_m, &n.damping_Ns_per_m, &n.noise_N, &n.quantisation_N,
                    &u.mass_kg, &u.leg_stiffness_N_per_m, &u.leg_damping_Ns_per_m, &u.leg_stiffness_min_N_per_m,
                    &u.leg_stiffness_max_N_per_m, &u.leg_damping_min_Ns_per_m, &u.leg_damping_max_Ns_per_m,
                    &u.leg_mass_kg}) {
    Bump(*v);
  }
  k.speed_mode = "dynamic";
  s.estop_missed_periods += 1;
  n.latency_cycles += 1;
  p.bus_yaml = "interface: can1";
  p.vr.token_file = "/etc/forcebot/vr.token";
  for (SourceNote& src : p.sources) {
    src.source += " (b)";
    src.verified = !src.verified;
  }
  return p;
}

TEST(RoundTrip, EveryFieldMovedOffItsDefaultComesBack) {
  const RigProfile p = Bumped();
  EXPECT_FALSE(ProfileDifferences(p, Shipped()).empty());
  const LoadResult r = LoadProfileFromString(ToYaml(p), "bumped.yaml");
  ExpectSameProfile(p, r.profile);
}

TEST(RoundTrip, ShippedProfileFieldByField) {
  const RigProfile p = Shipped();
  const LoadResult r = LoadProfileFromString(ToYaml(p), "written.yaml");
  ASSERT_TRUE(r.ok()) << Dump(r);
  EXPECT_TRUE(r.notes.empty());
  ExpectSameProfile(p, r.profile);
  EXPECT_GE(p.sources.size(), 40u);
}

TEST(RoundTrip, AwkwardValuesSurviveExactly) {
  RigProfile p = Shipped();
  p.name = "rig \"A\": #1\nsecond line\ttab \\ back, caf\xc3\xa9";
  p.generated_by = "forcebot size 0.1.0 2026-12-13 --trial data/x.trc";
  p.x.drivetrain.motor_inertia_kgm2 = 1.0 / 3.0 * 1e-4;
  p.z.mechanics.moving_mass_kg = 0.1 + 0.2;
  p.workspace.x_center_m = -1e-300;
  p.sensor.stiffness_N_per_m = 123456789.123456789;
  p.sensor.noise_N = 0.0;
  p.safety.estop_missed_periods = 7;
  p.x.velocity_loop.provenance = "fit plant: log.csv 2026-12-13 nrmse=0.031";
  p.z.admittance.discretisation = "backward_euler";
  p.walking.speed_mode = "dynamic";
  p.sources.push_back({"workspace.margin_m", "a 'quoted' \"source\": with # and\nnewline", true});
  const LoadResult r = LoadProfileFromString(ToYaml(p), "written.yaml");
  ASSERT_TRUE(r.ok()) << Dump(r);
  EXPECT_EQ(r.profile.name, p.name);
  EXPECT_EQ(r.profile.x.drivetrain.motor_inertia_kgm2, 1.0 / 3.0 * 1e-4);
  EXPECT_EQ(r.profile.z.mechanics.moving_mass_kg, 0.1 + 0.2);
  EXPECT_EQ(r.profile.workspace.x_center_m, -1e-300);
  // The loader lists sources in file order; compare as a set.
  auto sorted = [](std::vector<SourceNote> v) {
    std::sort(v.begin(), v.end(), [](const SourceNote& a, const SourceNote& b) { return a.key < b.key; });
    return v;
  };
  RigProfile expect = p, got = r.profile;
  expect.sources = sorted(expect.sources);
  got.sources = sorted(got.sources);
  ExpectSameProfile(expect, got);
}

TEST(RoundTrip, DifferencesNameTheChangedKey) {
  const RigProfile a = Shipped();
  RigProfile b = a;
  b.z.mechanics.moving_mass_kg += 1e-12;
  b.sources[0].verified = !b.sources[0].verified;
  const std::vector<std::string> d = ProfileDifferences(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0], "axes.z.mechanics.moving_mass_kg");
  EXPECT_EQ(d[1], "sources[" + a.sources[0].key + "]");
}

TEST(RoundTrip, WriteProfileToFileAndBack) {
  const RigProfile p = Shipped();
  const std::string path = testing::TempDir() + "/profile_io_test_written.yaml";
  WriteProfile(p, path);
  const std::string text = ReadFile(path);
  EXPECT_EQ(text.rfind("# ForceBot rig profile", 0), 0u) << "header comment first";
  EXPECT_NE(text.find("moving_mass_kg_source: "), std::string::npos);
  const LoadResult r = LoadProfile(path);
  ASSERT_TRUE(r.ok()) << Dump(r);
  ExpectSameProfile(p, r.profile);
  std::remove(path.c_str());
}

// A relative vr.token_file is beside the profile (wherever the command runs); an absolute one stays as written.
TEST(RoundTrip, TokenFileIsResolvedBesideTheProfile) {
  RigProfile p = Shipped();
  p.vr.token_file = "vr.token";
  const std::string path = testing::TempDir() + "/profile_io_test_token.yaml";
  WriteProfile(p, path);
  const std::string dir = path.substr(0, path.rfind('/') + 1);
  EXPECT_EQ(LoadProfileOrThrow(path).vr.token_file, dir + "vr.token");
  p.vr.token_file = "/etc/forcebot/vr.token";
  WriteProfile(p, path);
  EXPECT_EQ(LoadProfileOrThrow(path).vr.token_file, "/etc/forcebot/vr.token");
  std::remove(path.c_str());
}

TEST(RoundTrip, WriteProfileToAnUnwritablePathThrowsNamingIt) {
  const std::string path = testing::TempDir() + "/no/such/dir/profile.yaml";
  try {
    WriteProfile(Shipped(), path);
    FAIL() << "expected WriteError";
  } catch (const WriteError& e) {  // exit 1 at the CLI, naming the file and errno
    EXPECT_EQ(e.error, ENOENT);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(RoundTrip, ToYamlRejectsAProvenanceNoteForAnUnknownKey) {
  RigProfile p = Shipped();
  p.sources.push_back({"axes.x.mechanics.moving_mass", "typo", false});
  EXPECT_THROW(ToYaml(p), InputError);
  const std::vector<Problem> v = ValidateProfile(p);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].message.find("axes.x.mechanics.moving_mass"), std::string::npos);
}

TEST(RoundTrip, BusSectionIsKeptVerbatimAndNotValidated) {
  const std::string bus = "bus:\n  interface: can0\n  bitrate_bps: 1000000\n  nodes:\n    - {id: 1, kind: cia402}\n";
  RigProfile without_bus = Shipped();
  without_bus.bus_yaml.clear();
  const LoadResult r = LoadProfileFromString(ToYaml(without_bus) + bus, "with_bus.yaml");
  ASSERT_TRUE(r.ok()) << Dump(r);
  EXPECT_NE(r.profile.bus_yaml.find("can0"), std::string::npos);
  const LoadResult again = LoadProfileFromString(ToYaml(r.profile), "again.yaml");
  ASSERT_TRUE(again.ok()) << Dump(again);
  EXPECT_EQ(again.profile.bus_yaml, r.profile.bus_yaml);
}

// ---- validation ----

struct Case {
  std::string edit_key;      // key whose value is replaced
  std::string value;         // the new YAML value text
  std::string problem_key;   // key path the problem must name
  std::string why;           // substring of its message
  size_t problems;           // how many problems the edit causes in all
};

TEST(Validation, EachRuleTripsNamingKeyPathAndLine) {
  const std::string base = ToYaml(Shipped());
  const std::vector<Case> cases = {
      {"axes.x.mechanics.moving_mass_kg", "-1", "axes.x.mechanics.moving_mass_kg", "must be > 0", 1},
      {"axes.x.mechanics.moving_mass_kg", "0", "axes.x.mechanics.moving_mass_kg", "must be > 0", 1},
      {"axes.z.mechanics.coulomb_friction_N", "-0.1", "axes.z.mechanics.coulomb_friction_N", ">= 0", 1},
      {"axes.x.drivetrain.gear_efficiency", "1.2", "axes.x.drivetrain.gear_efficiency", "in (0, 1]", 1},
      {"axes.x.drivetrain.gear_efficiency", "0", "axes.x.drivetrain.gear_efficiency", "in (0, 1]", 1},
      {"axes.z.drivetrain.gear_ratio", "0.5", "axes.z.drivetrain.gear_ratio", ">= 1", 1},
      {"axes.z.drivetrain.travel_per_rev_m", "0", "axes.z.drivetrain.travel_per_rev_m", "> 0", 1},
      {"axes.x.drivetrain.motor_inertia_kgm2", "-2e-4", "axes.x.drivetrain.motor_inertia_kgm2", "> 0", 1},
      {"design_user_mass_kg", "-90", "design_user_mass_kg", "> 0", 1},
      {"control.period_s", "0", "control.period_s", "in [1e-04, 0.1]", 1},
      {"control.period_s", "0.5", "control.period_s", "in [1e-04, 0.1]", 1},
      // Blamed on the key that is wrong (not on a value computed from it, as delay_s / period_s cycles).
      {"control.period_s", "1e-9", "control.period_s", "in [1e-04, 0.1]", 1},
      {"axes.x.velocity_loop.tau_s", "0", "axes.x.velocity_loop.tau_s", "in [1e-04, 1]", 1},
      {"axes.x.velocity_loop.tau_s", "1e-300", "axes.x.velocity_loop.tau_s", "in [1e-04, 1]", 1},
      {"axes.z.velocity_loop.gain", "50", "axes.z.velocity_loop.gain", "in [0.1, 10]", 1},
      {"axes.z.velocity_loop.delay_s", "2", "axes.z.velocity_loop.delay_s", "in [0, 0.5]", 1},
      {"safety.estop_heartbeat_period_s", "-0.1", "safety.estop_heartbeat_period_s", "in (0, 1]", 1},
      // Safety-relevant values against their physical ranges (issue 11: these were accepted).
      {"safety.stop_decel_mps2", "1e-9", "safety.stop_decel_mps2", "in [0.5, 50]", 1},
      {"safety.stop_decel_mps2", "1000", "safety.stop_decel_mps2", "in [0.5, 50]", 1},
      {"axes.x.admittance.mass_kg", "1e308", "axes.x.admittance.mass_kg", "in (0, 1000]", 1},
      {"axes.z.admittance.damping_Ns_per_m", "1e9", "axes.z.admittance.damping_Ns_per_m", "in (0, 1e+05]", 1},
      {"axes.x.limits.max_speed_mps", "30", "axes.x.limits.max_speed_mps", "in (0, 3]", 1},
      {"safety.max_actuator_speed_mps", "100", "safety.max_actuator_speed_mps", "in (0, 3]", 1},
      // ... and against each other: a safe stop from the axis's top speed must end within half its travel.
      {"safety.stop_decel_mps2", "0.6", "safety.stop_decel_mps2", "more than half the x travel (0.5 m)", 1},
      {"axes.x.admittance.discretisation", "\"tustin\"", "axes.x.admittance.discretisation",
       "one of zoh, backward_euler, forward_euler", 1},
      {"walking.speed_mode", "\"dynamc\"", "walking.speed_mode", "did you mean 'dynamic'", 1},
      {"axes.z.drivetrain.gear_ratio", "\"10\"", "axes.z.drivetrain.gear_ratio", "number given as a string", 1},
      {"axes.z.drivetrain.gear_ratio", "ten", "axes.z.drivetrain.gear_ratio", "not a number", 1},
      {"axes.z.drivetrain.gear_ratio", "[10, 3]", "axes.z.drivetrain.gear_ratio", "expected a number", 1},
      {"axes.z.drivetrain.gear_ratio", ".nan", "axes.z.drivetrain.gear_ratio", "finite", 1},
      {"axes.z.drivetrain.gear_ratio", "", "axes.z.drivetrain.gear_ratio", "no value given", 1},
      {"safety.estop_missed_periods", "2.5", "safety.estop_missed_periods", "integer", 1},
      {"safety.estop_missed_periods", "0", "safety.estop_missed_periods", ">= 1", 1},
      {"sensor.latency_cycles", "-1", "sensor.latency_cycles", ">= 0", 1},
      {"axes.x.drivetrain.motor", "\"\"", "axes.x.drivetrain.motor", "must not be empty", 1},
      {"axes.x.drivetrain.motor", "{a: 1}", "axes.x.drivetrain.motor", "expected a string", 1},
      {"axes.x.limits.min_m", "0.6", "axes.x.limits.max_m", "greater than min_m", 1},
      {"axes.z.limits.soft_margin_m", "0.3", "axes.z.limits.soft_margin_m", "half the travel", 1},
      {"axes.x.limits.max_speed_mps", "1.5", "axes.x.limits.max_speed_mps", "safety.max_actuator_speed_mps", 1},
      {"axes.x.drivetrain.motor_peak_torque_Nm", "5", "axes.x.drivetrain.motor_peak_torque_Nm",
       "motor_rated_torque_Nm", 1},
      {"axes.z.drivetrain.motor_max_speed_rpm", "2000", "axes.z.drivetrain.motor_max_speed_rpm",
       "motor_rated_speed_rpm", 1},
      {"walking.speed_mps", "0.6", "walking.speed_mps", "walking.max_speed_mps", 1},
      {"walking.max_speed_mps", "0.8", "walking.max_speed_mps", "safety.max_walking_speed_mps", 1},
      {"safety.max_walking_speed_mps", "1.2", "safety.max_walking_speed_mps", "safety.max_actuator_speed_mps", 1},
      {"workspace.ground_z_m", "0.49", "workspace.ground_z_m", "z soft limits", 1},
      {"workspace.x_center_m", "0.7", "workspace.x_center_m", "x soft limits", 1},
      {"user.leg_stiffness_N_per_m", "9000", "user.leg_stiffness_N_per_m", "leg_stiffness_max_N_per_m", 1},
      {"user.leg_damping_Ns_per_m", "10", "user.leg_damping_Ns_per_m", "leg_damping_min_Ns_per_m", 1},
      {"axes.x.admittance.transition_window_s", "0.05", "axes.x.admittance.transition_mass_kg",
       "transition_window_s > 0", 2},
      {"axes.x.mechanics.moving_mass_kg_verified", "maybe", "axes.x.mechanics.moving_mass_kg_verified",
       "true or false", 1},
      {"axes.x.mechanics.moving_mass_kg_verified", "\"false\"", "axes.x.mechanics.moving_mass_kg_verified",
       "true or false", 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.edit_key + ": " + c.value);
    const std::string text = SetValue(base, c.edit_key, c.value);
    const LoadResult r = LoadProfileFromString(text, "bad.yaml");
    const Problem* p = FindProblem(r, c.problem_key);
    ASSERT_NE(p, nullptr) << Dump(r);
    EXPECT_NE(p->message.find(c.why), std::string::npos) << p->message;
    EXPECT_EQ(p->line, LineOf(text, c.problem_key)) << Dump(r);
    EXPECT_EQ(r.problems.size(), c.problems) << Dump(r);
  }
}

TEST(Validation, ForwardEulerStabilityBoundOnlyWhenForwardEuler) {
  const std::string base = ToYaml(Shipped());
  auto with = [&](const char* disc, const char* m, const char* c) {
    std::string t = SetValue(base, "axes.x.admittance.discretisation", disc);
    t = SetValue(t, "axes.x.admittance.mass_kg", m);
    return LoadProfileFromString(SetValue(t, "axes.x.admittance.damping_Ns_per_m", c), "fe.yaml");
  };
  // c T / m = 4000 * 0.001 / 1 = 4 >= 2: unstable.
  const LoadResult bad = with("forward_euler", "1", "4000");
  const Problem* p = FindProblem(bad, "axes.x.admittance.discretisation");
  ASSERT_NE(p, nullptr) << Dump(bad);
  EXPECT_NE(p->message.find("c T / m"), std::string::npos) << p->message;
  EXPECT_NE(p->message.find("= 4 must be < 2"), std::string::npos) << p->message;
  // 1.5: stable but rings -> a note, not a problem.
  const LoadResult rings = with("forward_euler", "1", "1500");
  EXPECT_TRUE(rings.ok()) << Dump(rings);
  ASSERT_EQ(rings.notes.size(), 1u);
  EXPECT_NE(rings.notes[0].find("rings"), std::string::npos);
  // The same gains discretised exactly are fine; the paper's gains are fine in forward Euler.
  EXPECT_TRUE(with("zoh", "1", "4000").ok());
  EXPECT_TRUE(with("forward_euler", "8", "4").ok());
  // The control period is part of the bound: 0.1 s with the paper's gains gives 0.05, still stable.
  const std::string slow = SetValue(SetValue(base, "axes.z.admittance.discretisation", "forward_euler"),
                                    "axes.z.admittance.mass_kg", "0.1");
  const LoadResult r = LoadProfileFromString(SetValue(slow, "control.period_s", "0.1"), "slow.yaml");
  ASSERT_NE(FindProblem(r, "axes.z.admittance.discretisation"), nullptr) << Dump(r);  // 4 * 0.1 / 0.1 = 4
}

TEST(Validation, UnknownKeysAreProblemsWithTheNearestKnownKey) {
  const std::string base = ToYaml(Shipped());
  struct U { std::string after, line, key, hint; };
  const std::vector<U> cases = {
      {"axes.x.drivetrain.gear_ratio_verified", "gear_ration: 3", "axes.x.drivetrain.gear_ration", "'gear_ratio'"},
      {"axes.x.drivetrain.gear_ratio_verified", "gear_ratio_sorce: \"x\"", "axes.x.drivetrain.gear_ratio_sorce",
       "'gear_ratio_source'"},
      {"design_user_mass_kg_verified", "walkng: 1", "walkng", "'walking'"},
      {"walking.debounce_s", "Debounce_S: 0.1", "walking.Debounce_S", "'debounce_s'"},
      {"axes.z.mechanics.moving_mass_kg_verified", "zzzzzzzzzzzz: 1", "axes.z.mechanics.zzzzzzzzzzzz",
       "known keys here: moving_mass_kg, coulomb_friction_N, viscous_friction_Ns_per_m"},
  };
  for (const U& c : cases) {
    SCOPED_TRACE(c.line);
    const std::string text = InsertAfter(base, c.after, c.line);
    const LoadResult r = LoadProfileFromString(text, "typo.yaml");
    ASSERT_EQ(r.problems.size(), 1u) << Dump(r);
    EXPECT_EQ(r.problems[0].key, c.key);
    EXPECT_NE(r.problems[0].message.find("unknown key"), std::string::npos) << r.problems[0].message;
    EXPECT_NE(r.problems[0].message.find(c.hint), std::string::npos) << r.problems[0].message;
    EXPECT_EQ(r.problems[0].line, LineOf(text, c.after) + 1);
  }
}

TEST(Validation, DuplicateKeyIsAProblem) {
  const std::string base = ToYaml(Shipped());
  const std::string text = InsertAfter(base, "axes.z.drivetrain.gear_ratio_verified", "gear_ratio: 12");
  const LoadResult r = LoadProfileFromString(text, "dup.yaml");
  const Problem* p = FindProblem(r, "axes.z.drivetrain.gear_ratio");
  ASSERT_NE(p, nullptr) << Dump(r);
  EXPECT_NE(p->message.find("duplicate key (first given on line " + std::to_string(LineOf(base, "axes.z.drivetrain.gear_ratio"))),
            std::string::npos)
      << p->message;
}

TEST(Validation, YamlSyntaxErrorHasLineAndColumn) {
  const std::string base = ToYaml(Shipped());
  const std::string text = InsertAfter(base, "design_user_mass_kg_verified", "  over_indented: 1");
  const int bad_line = LineOf(base, "design_user_mass_kg_verified") + 1;
  const LoadResult r = LoadProfileFromString(text, "syntax.yaml");
  ASSERT_EQ(r.problems.size(), 1u) << Dump(r);
  EXPECT_TRUE(r.problems[0].key.empty());
  EXPECT_NE(r.problems[0].message.find("YAML syntax error"), std::string::npos);
  EXPECT_EQ(r.problems[0].line, bad_line);
  EXPECT_GT(r.problems[0].column, 0);
  EXPECT_EQ(Dump(r).rfind("syntax.yaml:" + std::to_string(bad_line) + ":", 0), 0u) << Dump(r);
}

TEST(Validation, MissingRequiredSectionsAndKeys) {
  const std::string base = ToYaml(Shipped());
  for (const char* section : {"axes.z.mechanics", "axes.x.drivetrain", "axes.x.limits", "axes.z", "axes"}) {
    SCOPED_TRACE(section);
    const LoadResult r = LoadProfileFromString(RemoveKey(base, section), "missing.yaml");
    const Problem* p = FindProblem(r, section);
    ASSERT_NE(p, nullptr) << Dump(r);
    EXPECT_EQ(p->message, "missing required section");
    EXPECT_EQ(r.problems.size(), 1u) << Dump(r);  // no cascade from rules that use the missing section
  }
  for (const char* key : {"axes.x.drivetrain.travel_per_rev_m", "axes.z.mechanics.moving_mass_kg",
                          "axes.z.limits.max_m", "axes.x.drivetrain.motor"}) {
    SCOPED_TRACE(key);
    const LoadResult r = LoadProfileFromString(RemoveKey(base, key), "missing.yaml");
    const Problem* p = FindProblem(r, key);
    ASSERT_NE(p, nullptr) << Dump(r);
    EXPECT_EQ(p->message, "missing required key");
    EXPECT_EQ(r.problems.size(), 1u) << Dump(r);
  }
  const LoadResult empty = LoadProfileFromString("", "empty.yaml");
  EXPECT_FALSE(empty.ok());
}

TEST(Validation, ProvenanceNotesMustComeInPairs) {
  const std::string base = ToYaml(Shipped());
  std::vector<std::string> lines = SplitLines(base);
  lines.erase(lines.begin() + FindKey(lines, "axes.x.mechanics.moving_mass_kg_verified"));
  const LoadResult r = LoadProfileFromString(JoinLines(lines), "pairs.yaml");
  ASSERT_EQ(r.problems.size(), 1u) << Dump(r);
  EXPECT_EQ(r.problems[0].key, "axes.x.mechanics.moving_mass_kg_source");
  EXPECT_NE(r.problems[0].message.find("_verified"), std::string::npos);
}

TEST(Validation, ValidateProfileChecksAProfileBuiltInCode) {
  EXPECT_TRUE(ValidateProfile(Shipped()).empty());
  const std::vector<Problem> v = ValidateProfile(RigProfile{});  // header defaults: no drivetrain, no mass
  auto has = [&](const std::string& k) {
    return std::any_of(v.begin(), v.end(), [&](const Problem& p) { return p.key == k && p.line == 0; });
  };
  EXPECT_TRUE(has("axes.x.drivetrain.motor"));
  EXPECT_TRUE(has("axes.z.mechanics.moving_mass_kg"));
  EXPECT_TRUE(has("axes.x.drivetrain.travel_per_rev_m"));
  EXPECT_TRUE(has("axes.x.limits.max_m"));
}

// ---- defaults ----

TEST(Defaults, AHandWrittenProfileMayOmitDocumentedDefaultsAndEachIsNoted) {
  const RigProfile shipped = Shipped();
  const std::vector<std::string> omitted = {
      "name", "generated_by", "design_user_mass_kg", "workspace", "axes.x.drivetrain.encoder_counts_per_rev",
      "axes.x.velocity_loop", "axes.z.limits.soft_margin_m", "axes.z.admittance", "control", "walking", "safety",
      "sensor", "user"};  // in schema order, the order of the notes
  std::string text = ToYaml(shipped);
  for (const std::string& k : omitted) text = RemoveKey(text, k);
  const LoadResult r = LoadProfileFromString(text, "hand.yaml");
  ASSERT_TRUE(r.ok()) << Dump(r);
  ASSERT_EQ(r.notes.size(), omitted.size());
  for (size_t i = 0; i < omitted.size(); ++i) {
    EXPECT_EQ(r.notes[i].rfind(omitted[i] + ": ", 0), 0u) << r.notes[i];
    EXPECT_NE(r.notes[i].find("default"), std::string::npos) << r.notes[i];
  }
  EXPECT_NE(std::find(r.notes.begin(), r.notes.end(),
                      "walking: section absent; defaults used: speed_mode=\"fixed\", speed_mps=0.4, max_speed_mps=0.5, "
                      "user_mass_kg=70, speed_bias_deadband_N=5, speed_leak_per_s=0, swing_lift_force_N=30, "
                      "stance_load_force_N=60, debounce_s=0.02, ground_contact_tolerance_m=0.005, toe_off_unload_force_N=0, "
                      "push_off_assist_vx_mps=0, push_off_assist_vz_mps=0, push_off_assist_window_s=0, "
                      "swing_feedforward_gain=0"),
            r.notes.end());
  // The loaded values are the header's defaults where omitted, the file's elsewhere.
  const RigProfile d;
  RigProfile expect = shipped;
  expect.name = d.name;
  expect.generated_by = d.generated_by;
  expect.design_user_mass_kg = d.design_user_mass_kg;
  expect.workspace = d.workspace;
  expect.control = d.control;
  expect.walking = d.walking;
  expect.safety = d.safety;
  expect.sensor = d.sensor;
  expect.user = d.user;
  expect.x.velocity_loop = VelocityLoop{};
  expect.z.admittance = Admittance{};
  expect.x.drivetrain.encoder_counts_per_rev = Drivetrain{}.encoder_counts_per_rev;
  expect.z.limits.soft_margin_m = Limits{}.soft_margin_m;
  std::vector<SourceNote> kept;
  for (const SourceNote& s : shipped.sources) {
    bool gone = false;
    for (const std::string& k : omitted) gone = gone || s.key == k || s.key.rfind(k + ".", 0) == 0;
    if (!gone) kept.push_back(s);
  }
  expect.sources = kept;
  ExpectSameProfile(expect, r.profile);
}

// ---- reporting ----

TEST(Reporting, FormatProblemsGivesOneLinePerProblem) {
  const std::vector<Problem> ps = {{"axes.x.drivetrain.gear_ratio", "must be >= 1 (got 0.5)", 12, 7},
                                   {"axes.z", "missing required section", 0, 0},
                                   {"", "YAML syntax error: illegal map value", 3, 5}};
  EXPECT_EQ(FormatProblems(ps, "rig.yaml"),
            "rig.yaml:12: axes.x.drivetrain.gear_ratio: must be >= 1 (got 0.5)\n"
            "rig.yaml: axes.z: missing required section\n"
            "rig.yaml:3:5: YAML syntax error: illegal map value\n");
}

TEST(Reporting, LoadProfileOrThrowListsEveryProblem) {
  std::string text = SetValue(ToYaml(Shipped()), "axes.x.drivetrain.gear_efficiency", "2");
  text = SetValue(text, "walking.speed_mode", "running");
  const std::string path = testing::TempDir() + "/profile_io_test_bad.yaml";
  std::ofstream(path) << text;
  try {
    LoadProfileOrThrow(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 problem(s)"), std::string::npos) << what;
    EXPECT_NE(what.find(path + ":" + std::to_string(LineOf(text, "axes.x.drivetrain.gear_efficiency")) +
                        ": axes.x.drivetrain.gear_efficiency: must be in (0, 1]"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("walking.speed_mode: must be one of fixed, dynamic"), std::string::npos) << what;
  }
  std::remove(path.c_str());
  try {
    LoadProfileOrThrow("/nonexistent/rig.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rig.yaml: cannot open rig profile"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace forcebot::profile
