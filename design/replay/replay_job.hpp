// The closed-loop mocap replay (`forcebot replay`, and `forcebot rig --backend sim`): the real
// controller (control/core through control/runtime's RigController) at the profile's control rate
// against the simulated rig (design/sim), whose virtual user walks a real trial. Offline job: builds
// everything once, runs the loop (as fast as possible, or in real time), then measures.
//
// The figures (replay.json) are a typed ReplayMetrics (replay_metrics.hpp); JSON only where the outputs are
// written (WriteReplayOutputs, ReplayJson, LogSidecarJson).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "control/core/supervisor.hpp"
#include "control/profile/rig_profile.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_log.hpp"
#include "design/mocap/trial.hpp"
#include "design/replay/replay_metrics.hpp"
#include "design/sim/gait_scaling.hpp"
#include "design/sim/user_motion.hpp"
#include "design/sim/virtual_user.hpp"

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
  std::string profile_path;           // RunReplay(options) loads it; with a profile given, only its name in log.json
  TerrainSpec terrain;
  std::string speed_mode;             // "" (the profile's), "fixed", "dynamic"
  double speed_mps = 0;               // fixed mode: 0 -> the trial's speed / time scale
  double time_scale = 1.0;            // K: the trial runs K times slower (stretch), or walks at its speed / K (scaled)
  // The virtual user's walk at the run's speed (the speed given, else the trial's / K): "scaled" (the trial
  // reshaped to the stride, cadence and forces of a walker at that speed, design/sim/gait_scaling.hpp) or
  // "stretch" (the trial K times slower in time: stride and GRF kept).
  std::string bed = "scaled";
  int cycles = 1;                     // > 1: the trial's first whole gait cycle (right heel strike to the next),
                                      // walked this many times end to end (steady walking, as in the paper)
  double duration_s = 0;              // 0: the trial's length x K
  bool realtime = false;              // true: sleep to wall-clock deadlines (forcebot rig --backend sim)
  // The backend the loop runs on: the simulated rig itself (sim), or the CAN rehearsal (can-sim: the real CAN
  // backend against simulated devices with the simulated rig behind them, design/sim/can_rehearsal.hpp; its run
  // ends as the rig's does, by a stop request, the supervisor's safe stop and the CAN shutdown sequence, after
  // the measured duration).
  enum class Backend { kSim, kCanSim };
  Backend backend = Backend::kSim;
  bool dry_run = false;               // can-sim: start up to Ready to switch on, never enable, never activate
  const std::atomic<bool>* stop = nullptr;  // polled every cycle: true -> the safe stop, the run ends once held
  double transition_window_s = 0.05;
  // Whose controller ran: "profile" (the profile's own gains and laws) or "paper" (WithPaperController,
  // paper_controller.hpp); with controller_note, e.g. why a paper run was let through the stability check.
  std::string controller = "profile";
  std::string controller_note;
  std::uint64_t seed = 1;
  std::string out_dir = "out/replay";
};

// The trial as the replay read it (replay.json `trial`).
struct ReplayTrial {
  std::string markers_file, grf_file;
  double walking_speed_mps = 0;
  double subject_mass_kg = 0;
};

// A commanded walking speed (--walk-speed, 0: not given) must match the speed the virtual user walks at, the
// trial's speed / time scale, within max(kSpeedToleranceMinMps, kSpeedToleranceFraction of it); else InputError.
constexpr double kSpeedToleranceFraction = 0.10, kSpeedToleranceMinMps = 0.03;
void CheckCommandedSpeed(double commanded_mps, double trial_speed_mps, double time_scale);

// The bed's name checked ("scaled" or "stretch"; else InputError naming --bed), and the speed the virtual user walks
// at: the commanded speed for the scaled bed (the trial's / K when none is given), the trial's / K for the stretch.
void CheckBed(const std::string& bed);
double UserSpeedMps(const ReplayOptions& options, double trial_speed_mps);

struct ReplayResult {
  ReplayOptions options;
  profile::RigProfile profile;
  std::string trial_name;             // the markers file's name
  ReplayTrial trial;
  runtime::LoopStats loop;
  std::vector<runtime::RigLogRow> rows;
  std::size_t dropped_rows = 0;       // log rows the log's capacity could not hold
  ReplayMetrics metrics;              // replay.json's figures
  std::string speed_mode;             // "fixed" | "dynamic", as run
  double speed_cmd_mps = 0;           // the fixed walking speed commanded
  std::string gait_cycles_note;       // cycles > 1: the repeated cycle and its end-to-start mismatch
  sim::UserModel user_model;          // the virtual user as simulated (echoed into replay.json and log.json)
  sim::GaitScaling gait_scaling;      // bed "scaled": the reshaping (echoed as `bed` into replay.json and log.json)
  // The measured run's first stop (none in a good run): its typed cause and a device fault's named cause.
  control::StopCause stop_cause = control::StopCause::kNone;
  std::string fault_cause;
  std::shared_ptr<const nlohmann::json> can_report;  // can.json (can-sim; null otherwise)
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

// How many of the trial's first whole gait cycle (MotionForReplay) cover trial_s seconds of trial time: 1 when the
// trial itself is long enough (or has no whole gait cycle), else enough repeats, at most 100. A --duration beyond
// the slowed trial walks these repeats instead of freezing the user at the trial's last sample (where a
// fixed-speed stance slide would drag the standing feet to the rear limit).
int CyclesToFill(const mocap::Trial& trial, double trial_s);

// Runs the replay with this profile (options.profile_path only names it in log.json). Throws
// forcebot::InputError for bad input (trial, terrain, options).
ReplayResult RunReplay(const profile::RigProfile& profile, const ReplayOptions& options);
// The same with the profile loaded from options.profile_path (InputError naming the file and key when it is bad).
ReplayResult RunReplay(const ReplayOptions& options);

// replay.json: the figures (ReplayMetricsJson) with the run's context (trial, terrain, speed, gains, loop
// statistics, user model).
nlohmann::json ReplayJson(const ReplayResult& result);
// log.json: the log's sidecar (format, columns, period, backend, versions, the profile as YAML, user model, ...).
nlohmann::json LogSidecarJson(const ReplayResult& result);

// log.csv, log.json, replay.json (and can.json for can-sim) into options.out_dir. Returns the paths written.
std::vector<std::string> WriteReplayOutputs(const ReplayResult& result);

}  // namespace forcebot::replay
