// End-to-end closed-loop replays: the real controller at 1 kHz against the simulated rig whose virtual
// user walks the shipped trials. Asserts the paper's section 6 measurements (phase, swing
// force, tracking, delay) and the walking speed and travel, measured from the log and the
// simulation's truth (never from the controller's own opinion of itself).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "design/replay/replay_job.hpp"

namespace fs = std::filesystem;
using forcebot::replay::ReplayOptions;
using forcebot::replay::ReplayResult;
using forcebot::replay::RunReplay;

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

struct TrialFiles {
  std::string name, trc, grf;
  double time_scale;  // slowed so the trial's walking speed fits the rig's 0.5 m/s walking cap
};

const TrialFiles kSubject01{"subject01", "data/mocap/opensim_gait2392_subject01/subject01_walk1.trc",
                            "data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot", 2.8};
const TrialFiles kTrials[] = {
    kSubject01,
    {"rajagopal", "data/mocap/opensim_rajagopal2016_walk/motion_capture_walk.trc",
     "data/mocap/opensim_rajagopal2016_walk/grf_walk.mot", 3.0},
    {"subject4", "data/mocap/addbiomech_subject4/walking1.trc", "data/mocap/addbiomech_subject4/walking1_grf.mot", 3.0},
};

void PrintTo(const TrialFiles& t, std::ostream* os) { *os << t.name; }

ReplayOptions Options(const TrialFiles& t) {
  ReplayOptions o;
  o.trial.markers_path = kRoot + "/" + t.trc;
  o.trial.grf_path = kRoot + "/" + t.grf;
  o.profile_path = kRoot + "/data/rig/forcebot.yaml";
  o.time_scale = t.time_scale;
  return o;
}

class ReplayAllTrials : public ::testing::TestWithParam<TrialFiles> {};

TEST_P(ReplayAllTrials, PhaseAgreementAndNoLimitViolation) {
  const ReplayResult r = RunReplay(Options(GetParam()));
  const auto& m = r.metrics;
  EXPECT_GE(m.phase_agreement, 0.95);
  EXPECT_EQ(m.limit_violations, 0u);
  EXPECT_EQ(m.safe_stops, 0u) << forcebot::control::FaultName(m.first_fault);
  EXPECT_EQ(m.heel_strikes_missed, 0u);
  // The run walks the whole (slowed or gait-scaled) trial, at least 2 s of it.
  EXPECT_GT(r.user_model.duration_s, 2.0);
  EXPECT_GE(static_cast<double>(r.loop.cycles) + 1.0, r.user_model.duration_s / r.profile.control.period_s);
  EXPECT_EQ(r.rows.size(), r.loop.cycles);
}

INSTANTIATE_TEST_SUITE_P(Shipped, ReplayAllTrials, ::testing::ValuesIn(kTrials),
                         [](const ::testing::TestParamInfo<TrialFiles>& param_info) { return param_info.param.name; });

// The paper's flat-ground levels reached by the shipped controller on the stretch bed (subject01 slowed 2.8 times
// to 0.4 m/s). The gait-scaled bed's figures, beside the paper's, are tests/paper_validation_e2e_test.cpp's.
TEST(ReplayPaperLevel, FlatGroundAt04MetresPerSecond) {
  ReplayOptions o = Options(kSubject01);
  o.bed = "stretch";
  const ReplayResult r = RunReplay(o);
  const auto& m = r.metrics;
  EXPECT_NEAR(m.walk_speed_true_mps, 0.4, 0.01);
  EXPECT_LE(m.swing_force_p95_N.x, 40.0);
  EXPECT_LE(m.swing_force_p95_N.z, 40.0);
  EXPECT_LE(m.swing_force_peak_N.x, 60.0);
  EXPECT_LE(m.swing_force_peak_N.z, 60.0);
  EXPECT_LE(m.swing_tracking_error_p95_mps, 0.1);
  EXPECT_EQ(m.limit_violations, 0u);
}

// The same walk with the paper's controller (hand-tuned 8 kg / 4 N·s/m, toe-off on an upward pull only,
// pure admittance in swing): what the shipped profile's fitted gains, unload toe-off and swing feed-forward
// buy. The paper's configuration must come out worse on both axes.
TEST(ReplayPaperLevel, ShippedControllerBeatsThePapersConfiguration) {
  auto paper = forcebot::profile::LoadProfileOrThrow(kRoot + "/data/rig/forcebot.yaml");
  for (auto* a : {&paper.x, &paper.z}) {
    a->admittance.mass_kg = 8.0;
    a->admittance.damping_Ns_per_m = 4.0;
  }
  paper.walking.toe_off_unload_force_N = 0.0;
  paper.walking.swing_feedforward_gain = 0.0;
  const ReplayOptions o = Options(kSubject01);
  const ReplayResult shipped = RunReplay(o);
  const ReplayResult theirs = RunReplay(paper, o);
  const auto& ms = shipped.metrics;
  const auto& mt = theirs.metrics;
  EXPECT_LT(ms.swing_force_p95_N.x, mt.swing_force_p95_N.x) << "x";
  EXPECT_LT(ms.swing_force_peak_N.x, mt.swing_force_peak_N.x) << "x";
  EXPECT_LT(ms.swing_force_p95_N.z, mt.swing_force_p95_N.z) << "z";
  EXPECT_LT(ms.swing_force_peak_N.z, mt.swing_force_peak_N.z) << "z";
  EXPECT_LE(ms.swing_tracking_error_p95_mps, mt.swing_tracking_error_p95_mps);
  EXPECT_GE(ms.phase_agreement, mt.phase_agreement);
}

// On the stretch bed (the gait-scaled walker's shorter steps at a lower cadence are not yet part of the estimator's
// law: it reads 0.45 m/s for a 0.40 m/s walker there).
TEST(ReplayDynamicSpeed, EstimateAndTravelWithinTenPercent) {
  ReplayOptions o = Options(kSubject01);
  o.bed = "stretch";
  o.speed_mode = "dynamic";
  const ReplayResult r = RunReplay(o);
  const auto& m = r.metrics;
  const double v_true = m.walk_speed_true_mps;
  EXPECT_NEAR(m.walk_speed_est_mps, v_true, 0.1 * v_true);
  const double d_true = m.travel_true_x_m;
  EXPECT_NEAR(m.travel_x_m, d_true, 0.1 * d_true);
  EXPECT_EQ(m.limit_violations, 0u);
}

TEST(ReplaySlope, TravelZIsSlopeTimesTravelX) {
  ReplayOptions o = Options(kSubject01);
  o.terrain = forcebot::replay::ParseTerrain("slope:5");
  const ReplayResult r = RunReplay(o);
  const auto& m = r.metrics;
  const double dx = m.travel_x_m, dz = m.travel_z_m;
  const double slope = std::tan(5.0 * M_PI / 180.0);
  ASSERT_GT(dx, 1.0);
  EXPECT_NEAR(dz, slope * dx, 0.1 * slope * dx);
  EXPECT_EQ(m.limit_violations, 0u);
}

TEST(ReplayUneven, EachStepReachesItsCommandedHeight) {
  const fs::path file = fs::temp_directory_path() / "forcebot_uneven_steps.txt";
  std::ofstream(file) << "# step heights above the ground, m\n0.00\n0.04\n-0.03\n0.06\n0.02\n-0.05\n";
  ReplayOptions o = Options(kSubject01);
  o.terrain = forcebot::replay::ParseTerrain("uneven:" + file.string());
  const ReplayResult r = RunReplay(o);
  const auto& m = r.metrics;
  ASSERT_GE(m.steps.size(), 3u);
  bool raised = false;
  for (const auto& s : m.steps) {
    EXPECT_LE(std::abs(s.error_m), 0.005) << "foot " << s.foot << " at " << s.t_s << " s";
    raised |= std::abs(s.ground_z_m - 0.1) > 0.01;
  }
  EXPECT_TRUE(raised) << "the steps must land on heights other than the flat ground";
  EXPECT_EQ(m.limit_violations, 0u);
}

TEST(ReplayTerrain, BadSpecsAreClearErrors) {
  EXPECT_THROW(forcebot::replay::ParseTerrain("hilly"), forcebot::InputError);
  EXPECT_THROW(forcebot::replay::ParseTerrain("slope:abc"), forcebot::InputError);
  EXPECT_THROW(forcebot::replay::ParseTerrain("slope:60"), forcebot::InputError);
  EXPECT_THROW(forcebot::replay::ParseTerrain("uneven:/nonexistent"), forcebot::InputError);
  const fs::path file = fs::temp_directory_path() / "forcebot_uneven_bad.txt";
  std::ofstream(file) << "0.01\nhigh\n";
  try {
    forcebot::replay::ParseTerrain("uneven:" + file.string());
    FAIL() << "a non-number step height must be refused";
  } catch (const forcebot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
}

TEST(ReplayOutputs, LogAndSidecarsAreWritten) {
  ReplayOptions o = Options(kSubject01);
  o.duration_s = 2.0;
  o.out_dir = (fs::temp_directory_path() / "forcebot_replay_outputs").string();
  const ReplayResult r = RunReplay(o);
  forcebot::replay::WriteReplayOutputs(r);
  std::ifstream f(o.out_dir + "/log.csv");
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header,
            "t_s,r_phase,r_fx_N,r_fz_N,r_x_m,r_z_m,r_vx_mps,r_vz_mps,r_vx_cmd_mps,r_vz_cmd_mps,l_phase,l_fx_N,l_fz_N,"
            "l_x_m,l_z_m,l_vx_mps,l_vz_mps,l_vx_cmd_mps,l_vz_cmd_mps,walk_speed_mps,travel_x_m,travel_z_m,fault,stop");
  const nlohmann::json replay = nlohmann::json::parse(std::ifstream(o.out_dir + "/replay.json"));
  for (const char* k : {"phase_agreement", "heel_strike_latency_ms_median", "swing_force_p95_N", "swing_force_peak_N",
                        "swing_tracking_error_p95_mps", "transition_tracking_error_peak_mps", "walk_speed_true_mps",
                        "walk_speed_est_mps", "travel_x_m", "travel_true_x_m", "travel_z_m", "limit_violations",
                        "safe_stops", "overruns", "cycles", "realtime_factor", "user_model"})
    EXPECT_TRUE(replay.contains(k)) << k;
  // The file carries the struct's figures, key for key.
  EXPECT_DOUBLE_EQ(replay["phase_agreement"].get<double>(), r.metrics.phase_agreement);
  EXPECT_DOUBLE_EQ(replay["swing_force_p95_N"]["x"].get<double>(), r.metrics.swing_force_p95_N.x);
  EXPECT_DOUBLE_EQ(replay["swing_force_peak_N"]["z"].get<double>(), r.metrics.swing_force_peak_N.z);
  EXPECT_DOUBLE_EQ(replay["travel_true_x_m"].get<double>(), r.metrics.travel_true_x_m);
  EXPECT_EQ(replay["safe_stops"].get<std::size_t>(), r.metrics.safe_stops);
  EXPECT_EQ(replay["cycles"].get<std::uint64_t>(), r.loop.cycles);
  EXPECT_EQ(replay["steps"].size(), r.metrics.steps.size());
  const nlohmann::json sidecar = nlohmann::json::parse(std::ifstream(o.out_dir + "/log.json"));
  for (const char* k : {"profile", "versions", "user_model"}) EXPECT_TRUE(sidecar.contains(k)) << k;
  EXPECT_EQ(replay["user_model"]["leg_stiffness_N_per_m"], sidecar["user_model"]["leg_stiffness_N_per_m"]);
}

}  // namespace
