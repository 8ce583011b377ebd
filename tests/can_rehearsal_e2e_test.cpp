// End-to-end: the CAN rehearsal (`rig --backend can-sim`, design/sim/can_rehearsal.hpp) on the shipped subject01
// trial at the paper's 0.4 m/s, as fast as possible. The whole CAN backend (start-up, 1 kHz cycles, shutdown) runs
// against simulated devices with the simulated rig behind them. Checked against an independent reference: the same
// replay on the simulated rig directly (`--backend sim`), computed here; and against the bus planner's figures.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "design/replay/replay_job.hpp"

namespace {

const std::string kRoot = FORCEBOT_SOURCE_DIR;

forcebot::replay::ReplayOptions Subject01(forcebot::replay::ReplayOptions::Backend backend) {
  forcebot::replay::ReplayOptions o;
  o.trial.markers_path = kRoot + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
  o.trial.grf_path = kRoot + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
  o.profile_path = kRoot + "/data/rig/forcebot.yaml";
  o.time_scale = 2.8;
  o.backend = backend;
  return o;
}

TEST(CanRehearsal, WalksTheTrialLikeTheSimulatedRigThroughTheWholeCanBackend) {
  using Backend = forcebot::replay::ReplayOptions::Backend;
  const forcebot::replay::ReplayResult can = forcebot::replay::RunReplay(Subject01(Backend::kCanSim));
  const forcebot::replay::ReplayResult sim = forcebot::replay::RunReplay(Subject01(Backend::kSim));
  const nlohmann::json m = forcebot::replay::ReplayJson(can);
  const nlohmann::json ms = forcebot::replay::ReplayJson(sim);
  EXPECT_EQ(m["safe_stops"].get<int>(), 0) << m["fault_name"];
  EXPECT_EQ(m["limit_violations"].get<int>(), 0);
  EXPECT_EQ(m["heel_strikes_missed"].get<int>(), 0);
  EXPECT_EQ(can.rows.size(), sim.rows.size());
  // The CAN cycle reads what was measured at the previous SYNC: one period more latency than the direct
  // simulation, so the figures agree within a few percent, not bit for bit.
  EXPECT_NEAR(m["phase_agreement"].get<double>(), ms["phase_agreement"].get<double>(), 0.01);
  for (const char* axis : {"x", "z"}) {
    EXPECT_NEAR(m["swing_force_p95_N"][axis].get<double>(), ms["swing_force_p95_N"][axis].get<double>(), 4.0) << axis;
    EXPECT_NEAR(m["swing_force_peak_N"][axis].get<double>(), ms["swing_force_peak_N"][axis].get<double>(), 6.0) << axis;
  }
  EXPECT_NEAR(m["swing_tracking_error_p95_mps"].get<double>(), ms["swing_tracking_error_p95_mps"].get<double>(), 0.02);
  EXPECT_NEAR(m["travel_x_m"].get<double>(), m["travel_true_x_m"].get<double>(), 0.02);

  ASSERT_TRUE(can.can_report);
  const nlohmann::json& c = *can.can_report;
  EXPECT_EQ(m["stop_cause"].get<std::string>(), "none");  // the measured run never stopped
  EXPECT_EQ(c["end_of_run"]["stop_cause"].get<std::string>(), "end_of_run");
  EXPECT_EQ(c["stop_outcome"].get<std::string>(), "disabled");
  std::set<std::string> steps;
  for (const auto& st : c["startup_steps"]) {
    steps.insert(st["step"].get<std::string>());
    EXPECT_GE(st["duration_s"].get<double>(), 0.0);
  }
  for (const char* s : {"configuring", "starting", "taring", "enabling", "running"}) EXPECT_TRUE(steps.count(s)) << s;
  // The command computed from a reading leaves in the same SYNC period.
  const auto& l = c["force_to_command_latency_us"];
  EXPECT_GT(l["samples"].get<int>(), 1000);
  EXPECT_LT(l["p99"].get<double>(), 1000.0);
  EXPECT_GT(l["median"].get<double>(), 0.0);
  // Measured on the in-memory buses over the loop, against the plan's worst case.
  ASSERT_EQ(c["bus_load"].size(), 2u);
  for (const auto& b : c["bus_load"]) {
    EXPECT_NEAR(b["measured_load"].get<double>(), b["planned_load"].get<double>(), 0.02) << b["bus"];
    EXPECT_GT(b["frames"].get<int>(), 10000);
  }
}

}  // namespace
