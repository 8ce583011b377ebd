// The closed-loop mocap replay (`forcebot replay`, and `forcebot rig --backend sim`): the real
// controller (control/core through control/runtime's RigController) at the profile's control rate
// against the simulated rig (design/sim), whose virtual user walks a real trial. Offline job: builds
// everything once, runs the loop (as fast as possible, or in real time), then measures.
//
// Metrics (replay.json), all from the log and the simulation's truth:
//   phase_agreement            fraction of cycles where the controller's phase equals the user's true
//                              phase (the trial's GRF-derived stance flag), both feet
//   heel_strike_latency_ms     per true heel strike, the time until the controller enters stance (median)
//   swing_force_{p95,peak}_N   |f_x|, |f_z| measured by the sensor over the cycles the user is truly in
//                              swing (the user's effort to carry the platform)
//   swing_tracking_error_p95   |v_cmd - v| (2-D, m/s) in swing, outside +-transition_window_s of every
//                              phase change of that foot
//   transition_tracking_error_peak   the same, inside those windows (peak)
//   walk_speed_est_mps         mean of the estimate over the steady part (second half of the run)
//   travel                     the controller's d_x, d_z against the truth (walking speed x time)
//   limit_violations           cycles with an axis beyond its hard travel or a limit switch pressed
//   safe_stops                 times the supervisor left "active" for "stopping"
//   step_heights               uneven terrain: per landed step, the commanded ground height and the
//                              platform's mid-stance height (error must stay within 5 mm)
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/profile/rig_profile.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_controller.hpp"
#include "control/runtime/rig_log.hpp"
#include "design/mocap/trial.hpp"
#include "design/sim/user_motion.hpp"

namespace forcebot::replay {

struct TerrainSpec {
  std::string kind = "flat";          // flat | slope | uneven
  double slope_deg = 0;
  std::vector<double> step_heights_m; // uneven: height of each step above the ground
  std::string source;                 // the --terrain argument
};

// "flat", "slope:DEG", "uneven:FILE" (FILE: one height in metres per line, '#' comments).
// Throws forcebot::InputError naming the argument, file and line.
TerrainSpec ParseTerrain(const std::string& spec);

struct ReplayOptions {
  mocap::TrialOptions trial;
  std::string profile_path;
  TerrainSpec terrain;
  std::string speed_mode;             // "" (the profile's), "fixed", "dynamic"
  double speed_mps = 0;               // fixed mode: 0 -> the trial's speed / time scale
  double time_scale = 1.0;            // K: the trial runs K times slower
  int cycles = 1;                     // > 1: the trial's first whole gait cycle (right heel strike to the next),
                                      // walked this many times end to end (steady walking, as in the paper)
  double duration_s = 0;              // 0: the trial's length x K
  bool realtime = false;              // true: sleep to wall-clock deadlines (forcebot rig --backend sim)
  double transition_window_s = 0.05;
  std::uint64_t seed = 1;
  std::string out_dir = "out/replay";
  runtime::CycleHook* hook = nullptr; // called in every controller cycle (the VR link, --vr-listen); not owned
};

struct ReplayResult {
  ReplayOptions options;
  profile::RigProfile profile;
  std::string trial_name;
  runtime::LoopStats loop;
  std::vector<runtime::RigLogRow> rows;
  nlohmann::json metrics;             // replay.json
  nlohmann::json sidecar;             // log.json
  // Per cycle, beside the log rows (for the metrics and the reports).
  std::vector<std::uint8_t> true_stance[2];
  std::vector<double> ground_z_m[2];
  std::vector<int> mode;
};

// The user motion of a trial; cycles > 1 repeats its first whole gait cycle (right heel strike to right
// heel strike) that many times. Positions get a linear drift correction per cycle so each repeat ends where
// the next begins (the residual, a few millimetres on a treadmill trial, is reported in `note`).
// Throws forcebot::InputError when the trial has no whole gait cycle.
sim::UserMotion MotionForReplay(const mocap::Trial& trial, int cycles, std::string* note);

// Runs the replay. Throws forcebot::InputError for bad input (trial, profile, terrain, options).
ReplayResult RunReplay(const ReplayOptions& options);

// log.csv, log.json, replay.json into options.out_dir. Returns the paths written.
std::vector<std::string> WriteReplayOutputs(const ReplayResult& result);

}  // namespace forcebot::replay
