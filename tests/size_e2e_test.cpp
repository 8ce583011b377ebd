// End-to-end: the sizing job on the three shipped trials (real data), its outputs, and the CLI's
// exit codes on bad input. Figures are checked against physics and SOURCE.md, never against the
// code's own earlier output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/profile/profile_io.hpp"
#include "design/size_run/size_job.hpp"
#include "reports/pages/sizing_markdown.hpp"

namespace fs = std::filesystem;
using forcebot::sizing::RunSizing;
using forcebot::sizing::SizeOptions;
using forcebot::sizing::SizeResult;

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

struct TrialFiles {
  std::string name, trc, grf;
  double speed_mps;  // SOURCE.md
};

const TrialFiles kTrials[] = {
    {"subject01", "data/mocap/opensim_gait2392_subject01/subject01_walk1.trc",
     "data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot", 1.127},
    {"rajagopal", "data/mocap/opensim_rajagopal2016_walk/motion_capture_walk.trc",
     "data/mocap/opensim_rajagopal2016_walk/grf_walk.mot", 1.258},
    {"subject4", "data/mocap/addbiomech_subject4/walking1.trc", "data/mocap/addbiomech_subject4/walking1_grf.mot",
     1.273},
};

SizeOptions Options(const TrialFiles& t, const std::string& out) {
  SizeOptions o;
  o.trial.markers_path = kRoot + "/" + t.trc;
  o.trial.grf_path = kRoot + "/" + t.grf;
  o.profile_path = kRoot + "/data/rig/forcebot.yaml";
  o.catalog_dir = kRoot + "/data/catalog";
  o.out_dir = out;
  return o;
}

std::string TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("forcebot_size_e2e_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

std::vector<std::vector<double>> ReadCsv(const std::string& path, std::string& header) {
  std::ifstream f(path);
  std::getline(f, header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

class SizeAllTrials : public ::testing::TestWithParam<TrialFiles> {};

TEST_P(SizeAllTrials, PhysicalBoundsAndWorkspace) {
  const TrialFiles& t = GetParam();
  const SizeResult r = RunSizing(Options(t, TempDir(t.name)));
  EXPECT_NEAR(r.trial.walking_speed_mps, t.speed_mps, 0.03 * t.speed_mps);
  // The paper's workspace holds a walking trial with margin.
  EXPECT_TRUE(r.x.workspace.passes) << r.x.workspace.demand;
  EXPECT_TRUE(r.z.workspace.passes) << r.z.workspace.demand;
  EXPECT_GT(r.x.workspace.demand, 0.5);   // a step is more than half a metre of treadmill-frame travel
  EXPECT_LT(r.x.workspace.demand, 0.96);
  EXPECT_GT(r.z.workspace.demand, 0.08);  // foot clearance plus heel rise
  EXPECT_LT(r.z.workspace.demand, 0.35);
  for (const auto* a : {&r.x, &r.z}) {
    ASSERT_FALSE(a->sweep.empty());
    const auto& f = a->sweep.front().figures;  // force/speed/accel figures are drivetrain-independent
    EXPECT_LT(f.peak_speed_mps, 4.0);
    EXPECT_LT(f.peak_accel_mps2, 80.0);
    EXPECT_GT(f.peak_speed_mps, a->axis == "x" ? 1.5 : 0.4);
  }
  // Z carries the design user in stance: at least the static weight, at most ~1.5 body weights + inertia.
  const double weight_N = 90 * 9.80665 + r.rig.z.mechanics.moving_mass_kg * 9.80665;
  const double z_peak = r.z.sweep.front().figures.peak_force_N;
  EXPECT_GT(z_peak, weight_N);
  EXPECT_LT(z_peak, 1.6 * weight_N);
  // Each axis has a passing drivetrain, or else its closest candidate fails only on the linear stage's
  // acceleration, whose X limit is an unverified stand-in (the HMRB-18 catalogue was not found): the faster
  // overground walker (1.26 m/s) puts 38 m/s^2 on the foot, over 40 m/s^2 / 1.1.
  for (const auto* a : {&r.x, &r.z}) {
    if (a->selected) continue;
    const auto& closest = a->sweep.front();
    for (const auto& chk : closest.checks) {
      if (chk.passes) continue;
      EXPECT_EQ(chk.rule, "stage_accel") << a->axis << ": fails on " << chk.rule;
      ASSERT_NE(a->mechanics.stage, nullptr);
      EXPECT_FALSE(a->mechanics.stage->max_accel_mps2.verified) << a->axis;
    }
  }
  EXPECT_TRUE(r.z.selected != nullptr);
}

INSTANTIATE_TEST_SUITE_P(Shipped, SizeAllTrials, ::testing::ValuesIn(kTrials),
                         [](const ::testing::TestParamInfo<TrialFiles>& param_info) { return param_info.param.name; });

// Each CSV row satisfies the replay's equations with the profile's masses and friction:
//   force_x = m_x a_x - load_x + f_x(v_x),  force_z = m_z (a_z + g) - load_z + f_z(v_z)
// and the drivetrain's: out_torque = force * p / 2pi, out_speed = 60 v / p, motor_speed = ratio * out_speed.
TEST(SizeOutputs, CsvRowsObeyThePhysics) {
  const std::string out = TempDir("csv");
  const SizeResult r = RunSizing(Options(kTrials[0], out));
  forcebot::sizing::WriteSizingOutputs(r);
  const auto& mx = r.rig.x.mechanics;
  const auto& mz = r.rig.z.mechanics;
  const double g = 9.80665, vs = 0.002;  // gantry default Coulomb smoothing
  const double px = r.rig.x.drivetrain.travel_per_rev_m;
  for (const char* foot : {"right", "left"}) {
    std::string header;
    const auto rows = ReadCsv(out + "/sizing_" + std::string(foot) + ".csv", header);
    EXPECT_EQ(header, forcebot::sizing::kSizingCsvHeader);
    ASSERT_GT(rows.size(), 2000u);  // 2.5 s at 1 kHz
    EXPECT_NEAR(rows[1][0] - rows[0][0], 0.001, 1e-6);
    double worst_x = 0, worst_z = 0;
    for (const auto& c : rows) {
      ASSERT_EQ(c.size(), 19u);
      const double fx = mx.moving_mass_kg * c[5] - c[7] + mx.coulomb_friction_N * std::tanh(c[3] / vs) +
                        mx.viscous_friction_Ns_per_m * c[3];
      const double fz = mz.moving_mass_kg * (c[6] + g) - c[8] + mz.coulomb_friction_N * std::tanh(c[4] / vs) +
                        mz.viscous_friction_Ns_per_m * c[4];
      worst_x = std::max(worst_x, std::abs(fx - c[9]));
      worst_z = std::max(worst_z, std::abs(fz - c[10]));
      EXPECT_NEAR(c[11], c[9] * px / (2 * M_PI), 2e-3);
      EXPECT_NEAR(c[13], 60 * c[3] / px, 0.05);
      EXPECT_NEAR(c[17], r.x.selected->gear_ratio * c[13], 0.1);
    }
    // CSV rounding bounds the residual: 5e-4 N on forces and loads, 5e-6 m/s^2 x mass, and 5e-7 m/s
    // on velocity through the Coulomb term's steepest slope F_c / v_s.
    EXPECT_LT(worst_x, 2e-3 + mx.coulomb_friction_N * 5e-7 / vs) << foot;
    EXPECT_LT(worst_z, 2e-3 + mz.coulomb_friction_N * 5e-7 / vs) << foot;
  }
}

// The motor-torque columns against a hand computation with the catalog's own efficiency and inertias (read
// here from data/catalog, not from the job): for tau_o = F p / 2pi and alpha_m = 2pi i a / p,
//   motoring (tau_o v >= 0):  tau_m = tau_o / (i eta) + (J_m + J_g) alpha_m
//   generating:               tau_m = tau_o eta / i   + (J_m + J_g) alpha_m
TEST(SizeOutputs, MotorTorqueColumnsMatchAHandComputationWithTheCatalogsEfficiencyAndInertias) {
  const std::string out = TempDir("motor");
  const SizeResult r = RunSizing(Options(kTrials[0], out));
  forcebot::sizing::WriteSizingOutputs(r);
  const auto catalog = forcebot::sizing::LoadCatalogDir(kRoot + "/data/catalog");
  struct Axis {
    const forcebot::sizing::Candidate* c;
    double p;
    int force, v, a, torque;  // CSV columns
  };
  const Axis axes[] = {{r.x.selected, r.rig.x.drivetrain.travel_per_rev_m, 9, 3, 5, 15},
                       {r.z.selected, r.rig.z.drivetrain.travel_per_rev_m, 10, 4, 6, 16}};
  for (const Axis& ax : axes) {
    ASSERT_NE(ax.c, nullptr);
    const auto* m = catalog.FindMotor(ax.c->motor);
    const auto* g = catalog.FindStage(ax.c->gearbox, ax.c->gear_ratio);
    ASSERT_TRUE(m && g);
    const double i = g->ratio.value, eta = g->efficiency.value;
    const double j = m->rotor_inertia_kgm2.value + g->input_inertia_kgm2.value;
    ASSERT_LT(eta, 1.0) << "a lossless gearbox would not test the efficiency";
    ASSERT_GT(g->input_inertia_kgm2.value, 0.0);
    for (const char* foot : {"right", "left"}) {
      std::string header;
      const auto rows = ReadCsv(out + "/sizing_" + std::string(foot) + ".csv", header);
      double worst = 0, peak = 0;
      int compared = 0;
      for (const auto& c : rows) {
        const double tau_o = c[ax.force] * ax.p / (2 * M_PI);
        if (std::abs(c[ax.v]) < 1e-5 || std::abs(c[ax.force]) < 0.01) continue;  // motoring flips within rounding
        const bool motoring = tau_o * c[ax.v] >= 0;
        const double hand = (motoring ? tau_o / (i * eta) : tau_o * eta / i) + j * 2 * M_PI * i * c[ax.a] / ax.p;
        worst = std::max(worst, std::abs(hand - c[ax.torque]));
        peak = std::max(peak, std::abs(hand));
        ++compared;
      }
      EXPECT_GT(compared, 2000) << foot;
      // CSV rounding: force 5e-4 N and acceleration 5e-6 m/s^2 through the gear, torque printed to 5e-6 N·m.
      EXPECT_LT(worst, 2e-5) << foot << " axis with p " << ax.p;
      EXPECT_GT(peak, 1.0) << foot;
    }
  }
}

TEST(SizeOutputs, JsonHasTheContractKeysAndProfileLoads) {
  const std::string out = TempDir("json");
  const SizeResult r = RunSizing(Options(kTrials[0], out));
  forcebot::sizing::WriteSizingOutputs(r);
  std::ifstream f(out + "/sizing.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  for (const char* k : {"markers_file", "grf_file", "subject_mass_kg", "walking_speed_mps", "speed_source", "duration_s"})
    EXPECT_TRUE(j["trial"].contains(k)) << k;
  for (const char* k : {"design_mass_kg", "load_model", "workspace", "axes", "candidates", "assumptions"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"x_range_m", "z_range_m", "limit_x_m", "limit_z_m", "fits"})
    EXPECT_TRUE(j["workspace"].contains(k)) << k;
  for (const char* axis : {"x", "z"})
    for (const char* k : {"foot", "moving_mass_kg", "friction_N", "viscous_Ns_per_m", "travel_per_rev_m", "gear_ratio",
                          "gear_efficiency", "gear_inertia_kgm2", "motor", "motor_inertia_kgm2",
                          "motor_rated_torque_Nm", "motor_peak_torque_Nm", "motor_max_speed_rpm", "peak_force_N",
                          "peak_speed_mps", "peak_accel_mps2", "peak_out_torque_Nm", "rms_out_torque_Nm",
                          "peak_out_speed_rpm", "peak_motor_torque_Nm", "rms_motor_torque_Nm",
                          "peak_motor_speed_rpm", "inertia_ratio", "passes"})
      EXPECT_TRUE(j["axes"][axis].contains(k)) << axis << "." << k;
  ASSERT_FALSE(j["candidates"].empty());
  for (const char* k : {"axis", "motor", "gear_ratio", "passes", "reasons", "peak_motor_torque_Nm"})
    EXPECT_TRUE(j["candidates"][0].contains(k)) << k;
  bool unverified = false;
  for (const auto& a : j["assumptions"]) {
    for (const char* k : {"name", "value", "unit", "source", "verified"}) EXPECT_TRUE(a.contains(k)) << k;
    unverified |= !a["verified"].get<bool>();
  }
  EXPECT_TRUE(unverified) << "the moving masses are estimates and must be listed as unverified";
  // Every failing candidate says why.
  for (const auto& c : j["candidates"])
    if (!c["passes"].get<bool>()) {
      EXPECT_FALSE(c["reasons"].empty());
    }
  // The profile written for control/ loads cleanly and carries the selected drivetrain.
  const auto loaded = forcebot::profile::LoadProfile(out + "/profile.yaml");
  EXPECT_TRUE(loaded.ok()) << forcebot::profile::FormatProblems(loaded.problems, loaded.path);
  EXPECT_EQ(loaded.profile.x.drivetrain.motor, r.x.selected->motor);
  EXPECT_DOUBLE_EQ(loaded.profile.z.drivetrain.gear_ratio, r.z.selected->gear_ratio);
  // The Markdown (reports/pages/sizing_markdown, written beside the outputs) names the paper's figures beside ours.
  forcebot::report_jobs::WriteSizingMarkdown(r, out);
  std::ifstream md(out + "/sizing.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("24.1 N·m"), std::string::npos);
  EXPECT_NE(text.str().find("**unverified**"), std::string::npos);
}

// The linear stages' own limits are judged in every candidate, and the selection lists the unverified numbers it
// rests on with the 20 %-worse check.
TEST(SizeOutputs, StageRulesInEveryCandidateAndTheUnverifiedDependencies) {
  const std::string out = TempDir("stage");
  const SizeResult r = RunSizing(Options(kTrials[0], out));
  forcebot::sizing::WriteSizingOutputs(r);
  std::ifstream f(out + "/sizing.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_FALSE(j["candidates"].empty());
  for (const auto& c : j["candidates"]) {
    int stage_rules = 0;
    for (const auto& chk : c["checks"]) {
      const std::string rule = chk["rule"];
      if (rule.rfind("stage_", 0) == 0) {
        ++stage_rules;
        EXPECT_GT(chk["limit"].get<double>(), 0.0) << rule;
      }
    }
    EXPECT_EQ(stage_rules, 4) << c["axis"] << " " << c["motor"] << " " << c["gearbox"];
  }
  // Z's stage is the OSP-E32BHD: its drive-shaft torque demand is the gearbox-output torque, its limit 71 N·m
  // (Parker PDE2600PNUK p. 310) while the stage stays under 1 m/s.
  for (const auto& chk : j["axes"]["z"]["checks"]) {
    if (chk["rule"] == "stage_drive_torque") {
      EXPECT_NEAR(chk["demand"].get<double>(), j["axes"]["z"]["peak_out_torque_Nm"].get<double>(), 1e-9);
      if (j["axes"]["z"]["peak_speed_mps"].get<double>() <= 1.0) {
        EXPECT_DOUBLE_EQ(chk["limit"].get<double>(), 71.0);
      }
    }
  }
  // The candidates CSV: one row per candidate, the stage rules as columns.
  std::ifstream csv(out + "/sizing_candidates.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"stage_force_utilisation", "stage_drive_torque_utilisation", "stage_speed_utilisation",
                          "stage_accel_utilisation"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, j["candidates"].size());
  // Unverified dependencies: the moving masses are estimates and move every force, so each axis lists its own;
  // a 20 % heavier carriage cannot improve the headroom.
  bool mass_x = false, mass_z = false;
  for (const auto& d : j["unverified_dependencies"]) {
    const std::string name = d["name"];
    mass_x |= name == "rig profile: axes.x.mechanics.moving_mass_kg";
    mass_z |= name == "rig profile: axes.z.mechanics.moving_mass_kg";
    if (name.find("moving_mass_kg") != std::string::npos) {
      EXPECT_NEAR(d["worse_value"].get<double>(), 1.2 * d["value"].get<double>(), 1e-9);
      EXPECT_LE(d["headroom_worse"].get<double>(), d["headroom"].get<double>() + 1e-12);
    }
    EXPECT_FALSE(d["source"].get<std::string>().empty()) << name;
  }
  EXPECT_TRUE(mass_x);
  EXPECT_TRUE(mass_z);
}

// The paper's load model: the design weight in stance, nothing in swing.
TEST(SizeOutputs, RampLoadModelCarriesTheDesignWeightInStance) {
  SizeOptions o = Options(kTrials[0], TempDir("ramp"));
  o.load.model = forcebot::sizing::LoadModel::kRamp;
  const SizeResult r = RunSizing(o);
  const double weight_N = 90 * 9.80665;
  double min_load = 0;
  for (std::size_t i = 0; i < r.right.load_z_N.size(); ++i) {
    if (!r.right.stance[i]) {
      EXPECT_EQ(r.right.load_z_N[i], 0.0);
    }
    min_load = std::min(min_load, r.right.load_z_N[i]);
    EXPECT_EQ(r.right.load_x_N[i], 0.0);
  }
  EXPECT_NEAR(min_load, -weight_N, 1e-6);
}

int RunCli(const std::string& args) {
  const std::string cmd = std::string(FORCEBOT_CLI) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SizeCli, BadInputExitsTwo) {
  const std::string out = TempDir("cli");
  EXPECT_EQ(RunCli("size --trial /nonexistent.trc --out " + out), 2);
  EXPECT_EQ(RunCli("size --profile /nonexistent.yaml --out " + out), 2);
  EXPECT_EQ(RunCli("size --load-model nonsense --out " + out), 2);
  EXPECT_EQ(RunCli("size --right-heel NoSuchMarker --out " + out), 2);
  EXPECT_EQ(RunCli("size --out " + out), 0);
  EXPECT_TRUE(fs::exists(out + "/sizing.json"));
}

}  // namespace
