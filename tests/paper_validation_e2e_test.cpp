// The bed against the paper's experiment (section 6), end to end on the shipped trials:
//  - the gait-scaled walker's own kinematics ask the paper's effort of the paper's admittance: along each trial's
//    swings reshaped to 0.4 m/s, the force an 8 kg / 4 N·s/m admittance needs to follow the foot exactly
//    (m_v a + c_v v per axis) has its p95 within the paper's "mostly within 40 N" band (paper_validation.hpp);
//  - the paper's configuration in closed loop on that bed (subject01, 0.4 m/s flat): the figures that reproduce
//    the paper within tolerance are asserted; the swing force and tracking error do not (the closed loop's
//    virtual user pulls harder than the ideal effort: see the note in the test), and are recorded;
//  - `forcebot validate` writes the whole table, its verdicts consistent with its figures and bands, and the
//    shipped configuration cuts the swing force p95 by at least 30 % on both axes with tracking no worse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/profile/profile_io.hpp"
#include "design/mocap/trial.hpp"
#include "design/replay/paper_controller.hpp"
#include "design/replay/paper_validation.hpp"
#include "design/replay/replay_job.hpp"
#include "design/sim/gait_scaling.hpp"

namespace fs = std::filesystem;
namespace rp = forcebot::replay;

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

struct TrialFiles {
  const char* name;
  const char* trc;
  const char* grf;
};
const TrialFiles kTrials[] = {
    {"subject01", "opensim_gait2392_subject01/subject01_walk1.trc", "opensim_gait2392_subject01/subject01_walk1_grf.mot"},
    {"rajagopal", "opensim_rajagopal2016_walk/motion_capture_walk.trc", "opensim_rajagopal2016_walk/grf_walk.mot"},
    {"subject4", "addbiomech_subject4/walking1.trc", "addbiomech_subject4/walking1_grf.mot"},
};

forcebot::mocap::TrialOptions TrialOptions(const TrialFiles& t) {
  forcebot::mocap::TrialOptions o;
  o.markers_path = kRoot + "/data/mocap/" + t.trc;
  o.grf_path = kRoot + "/data/mocap/" + t.grf;
  return o;
}

double P95(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.95 * static_cast<double>(v.size() - 1))];
}

TEST(PaperValidation, WalkerKinematicsAskThePapersEffortOfThePapersAdmittance) {
  const rp::PaperFigure& band = rp::kPaperFigures[0];  // swing force p95, [30, 50] N
  for (const TrialFiles& t : kTrials) {
    const auto trial = forcebot::mocap::LoadTrial(TrialOptions(t));
    const auto motion = forcebot::sim::UserMotionFromTrial(trial);
    const auto walker = forcebot::sim::ScaleGait(motion, forcebot::sim::PlanGaitScaling(motion, 0.4));
    std::vector<double> fx, fz;
    for (const auto& f : walker.foot)
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f.stance[i]) continue;
        fx.push_back(std::abs(rp::kPaperAdmittanceMass_kg * f.ax_mps2[i] + rp::kPaperAdmittanceDamping_Ns_per_m * f.vx_mps[i]));
        fz.push_back(std::abs(rp::kPaperAdmittanceMass_kg * f.az_mps2[i] + rp::kPaperAdmittanceDamping_Ns_per_m * f.vz_mps[i]));
      }
    ASSERT_FALSE(fx.empty()) << t.name;
    const double px = P95(fx), pz = P95(fz);
    RecordProperty(std::string(t.name) + "_ideal_effort_p95_x_N", std::to_string(px));
    RecordProperty(std::string(t.name) + "_ideal_effort_p95_z_N", std::to_string(pz));
    std::cout << "[ figures  ] " << t.name << " at 0.4 m/s: ideal 8 kg / 4 N·s/m effort p95 x " << px << " N, z " << pz
              << " N\n";
    EXPECT_GE(px, band.lo) << t.name;
    EXPECT_LE(px, band.hi) << t.name;
    EXPECT_GE(pz, band.lo) << t.name;
    EXPECT_LE(pz, band.hi) << t.name;
  }
}

TEST(PaperValidation, PapersConfigurationOnTheBedSubject01Flat) {
  rp::ReplayOptions o;
  o.trial = TrialOptions(kTrials[0]);
  o.profile_path = kRoot + "/data/rig/forcebot.yaml";
  o.speed_mode = "fixed";
  o.speed_mps = 0.4;
  o.bed = "scaled";
  o.cycles = 3;
  o.controller = "paper";
  const auto profile = rp::WithPaperController(forcebot::profile::LoadProfileOrThrow(o.profile_path));
  const rp::ReplayResult r = rp::RunReplay(profile, o);
  const rp::PaperComparable c = rp::ComparableFromReplay(r);
  ASSERT_TRUE(c.steady);
  EXPECT_EQ(r.metrics.safe_stops, 0u);
  EXPECT_EQ(r.metrics.limit_violations, 0u);
  for (std::size_t i = 0; i < rp::kNumPaperFigures; ++i) {
    const auto& f = rp::kPaperFigures[i];
    RecordProperty(f.key, std::to_string(rp::FigureValue(c, i)));
    std::cout << "[ figures  ] paper config on the bed: " << f.key << " " << rp::FigureValue(c, i) << " " << f.unit
              << " (paper: " << f.paper << ", band " << f.lo << ".." << f.hi << ")\n";
  }
  // Reproduced within tolerance: the delay from command to motion and the swing's duration.
  EXPECT_GE(c.tracking_delay_ms, rp::kPaperFigures[4].lo);
  EXPECT_LE(c.tracking_delay_ms, rp::kPaperFigures[4].hi);
  EXPECT_GE(c.swing_s, rp::kPaperFigures[5].lo);
  EXPECT_LE(c.swing_s, rp::kPaperFigures[5].hi);
  // Not reproduced (issue 12 stays open on them): the swing force p95 (86 / 123 N against the paper's 40 N) and the
  // tracking error (0.13 m/s). The walker's ideal effort is in the band (the test above), so the excess is the
  // closed loop's: the pull-only toe-off holds the platform until the virtual user's leg spring has built up its
  // pull, and the lightly damped 8 kg admittance then overshoots the foot. Asserted here only as the order the
  // figures must keep against the shipped configuration (the last test).
}

TEST(PaperValidation, ValidateWritesTheTableAndTheShippedConfigurationCutsTheSwingForce) {
  const fs::path out = fs::path(testing::TempDir()) / "forcebot_validate";
  fs::remove_all(out);
  const std::string cmd = std::string(FORCEBOT_CLI) + " validate --out " + out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json v = nlohmann::json::parse(std::ifstream(out / "validation.json"));
  ASSERT_TRUE(fs::exists(out / "validation.md"));
  EXPECT_EQ(v["bed"], "scaled");
  ASSERT_EQ(v["paper_figures"].size(), rp::kNumPaperFigures);
  ASSERT_EQ(v["runs"].size(), 9u);  // 3 trials x (flat 0.4, slope 0.2, uneven 0.2)
  int judged = 0;
  for (const auto& run : v["runs"]) {
    if (!run["judged_against_paper"].get<bool>()) continue;
    ++judged;
    for (const char* who : {"paper_config", "shipped"})
      for (const auto& f : v["paper_figures"]) {
        const std::string key = f["key"];
        const auto& value = run[who][key];
        const auto& within = run[who]["within_tolerance"][key];
        if (value.is_null()) {
          EXPECT_TRUE(within.is_null()) << key;
          continue;
        }
        const double x = value.get<double>();
        EXPECT_EQ(within.get<bool>(), x >= f["tolerance_lo"].get<double>() && x <= f["tolerance_hi"].get<double>())
            << run["trial"] << " " << who << " " << key;
      }
    if (run["trial"] != "subject01_walk1") continue;
    // The goal for the shipped configuration: swing force p95 at least 30 % below the paper's
    // configuration's on the same bed, on both axes, with tracking no worse.
    const auto& p = run["paper_config"];
    const auto& s = run["shipped"];
    EXPECT_LE(s["swing_force_p95_x_N"].get<double>(), 0.7 * p["swing_force_p95_x_N"].get<double>());
    EXPECT_LE(s["swing_force_p95_z_N"].get<double>(), 0.7 * p["swing_force_p95_z_N"].get<double>());
    EXPECT_LE(s["swing_tracking_error_p95_mps"].get<double>(), p["swing_tracking_error_p95_mps"].get<double>());
  }
  EXPECT_EQ(judged, 3);
}

// `fit admittance --bed scaled`: the reference is the gait-scaled walker's and the check replays walk it; the fitted
// gains pass their own closed-loop check there.
TEST(PaperValidation, AdmittanceRefitOnTheScaledBed) {
  const fs::path out = fs::path(testing::TempDir()) / "forcebot_fit_scaled";
  fs::remove_all(out);
  const std::string cmd = std::string(FORCEBOT_CLI) + " fit admittance --profile " + kRoot +
                          "/data/rig/forcebot.yaml --bed scaled --no-report --out " + out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json fit = nlohmann::json::parse(std::ifstream(out / "fit.json"));
  EXPECT_EQ(fit["closed_loop_check"]["bed"], "scaled");
  EXPECT_TRUE(fit["closed_loop_check"]["fitted_gains_ok"].get<bool>());
  EXPECT_NE(fit.dump().find("(right foot, gait-scaled to "), std::string::npos);  // the reference
}

}  // namespace
