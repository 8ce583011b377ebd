// The closed-loop replay's figures (replay.json), as a struct: every reader (the CLI, the report page, the fit's
// closed-loop check, the tests) reads these fields, so a misspelt figure is a compile error, not a NaN. JSON
// exists only where replay.json is written (ReplayMetricsJson, and replay_job.cpp's ReplayJson around it).
//
// All figures are measured from the log and the simulation's truth, never from the controller's opinion of
// itself:
//   phase_agreement            fraction of cycles where the controller's phase equals the user's true phase
//                              (the trial's GRF-derived stance flag), both feet
//   heel_strike_latency_ms     per true heel strike, the time until the controller enters stance (median, max);
//                              heel_strikes_missed: true ones no controller strike answers within 0.5 s;
//                              heel_strikes_extra: controller strikes that answer no true one
//   swing_force_{p95,peak}_N   |f_x|, |f_z| measured by the sensor over the cycles the user is truly in swing
//                              (the user's effort to carry the platform); steady walking: each foot's swings from
//                              its second on; the *_all figures include the first, which starts from standing
//   swing_tracking_error_p95   |v_cmd - v| (2-D, m/s) in swing, outside +-transition_window_s of every phase
//                              change of that foot
//   transition_tracking_error_peak   the same, inside those windows (peak)
//   walk_speed_est_mps         mean of the estimate over the steady part (second half of the walk)
//   user_stop                  when the virtual user stops walking inside the run (the trial's end): the time from
//                              it until the belt (walk_speed_mps) is at rest for good, the belt's largest
//                              deceleration after it, and the rearmost platform x from then on
//   travel                     the controller's d_x, d_z against the truth (walking speed x time)
//   limit_violations           cycles with an axis beyond its hard travel
//   safe_stops                 times the supervisor left "active" for "stopping"
//   steps                      per landed step, the commanded ground height and the platform's mid-stance height
//                              (error must stay within 5 mm on flat and uneven terrain)
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "control/core/supervisor.hpp"
#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_log.hpp"

namespace forcebot::replay {

// One figure per rig axis.
struct XZ {
  double x = 0, z = 0;
};

// A landed step: per controller heel strike, the commanded ground and the platform's height over the middle
// third of that stance.
struct StepHeight {
  int foot = 0;  // 0 right, 1 left
  double t_s = 0;
  double ground_z_m = 0;
  double platform_z_m = 0;
  double error_m = 0;  // platform - ground
};

struct ReplayMetrics {
  double phase_agreement = 0;
  double heel_strike_latency_ms_median = 0;
  double heel_strike_latency_ms_max = 0;
  std::size_t heel_strikes_true = 0;
  std::size_t heel_strikes_missed = 0;
  std::size_t heel_strikes_extra = 0;  // controller heel strikes no true one answers

  XZ swing_force_p95_N, swing_force_peak_N;          // steady walking
  XZ swing_force_p95_all_N, swing_force_peak_all_N;  // every swing
  XZ swing_force_rms_N;                              // steady walking
  double swing_tracking_error_p95_mps = 0;
  double transition_tracking_error_peak_mps = 0;
  double transition_window_s = 0;

  double walk_speed_true_mps = 0;
  double walk_speed_est_mps = 0;
  double walk_speed_steady_from_s = 0, walk_speed_steady_to_s = 0;  // the window of walk_speed_est_mps
  double travel_x_m = 0, travel_z_m = 0;
  double travel_true_x_m = 0, travel_true_z_m = 0;

  // The user who stops (stopped = false: the walk lasts the whole run). to_rest_s < 0: the belt never rested.
  struct UserStop {
    bool stopped = false;
    double walk_end_s = 0, to_rest_s = -1, decel_max_mps2 = 0, rearmost_x_m = 0;
  } user_stop;

  std::size_t limit_violations = 0;
  std::size_t safe_stops = 0;
  control::FaultCode first_fault = control::FaultCode::kNone;  // the first non-zero fault code in the log

  std::vector<StepHeight> steps;
  double step_height_error_max_m = 0;  // worst |error| of the steps (0 on a slope: no target per step)
};

// What the figures are measured from: the run's log and, per cycle beside it, the truth and the controller.
struct ReplayTrace {
  const std::vector<runtime::RigLogRow>* rows = nullptr;
  const std::vector<std::uint8_t>* true_stance = nullptr;  // [2], per foot
  const std::vector<double>* ground_z_m = nullptr;         // [2], the controller's ground per foot
  const std::vector<int>* mode = nullptr;                  // control::SupervisorMode per cycle
  double period_s = 0.001;
  profile::Limits x_limits, z_limits;
  bool slope = false;  // slope terrain: the step heights carry no target
};

// The truth the simulation reports for the run (design/sim SimTruth at the end).
struct ReplayTruth {
  double walking_speed_mps = 0;
  double travel_x_m = 0, travel_z_m = 0;
  double walk_end_s = 1e300;  // the user walks until then (the trial's end) and stands after
};

// Measures every figure. transition_window_s: the half-width around phase changes excluded from the swing
// tracking figure.
ReplayMetrics MeasureReplay(const ReplayTrace& trace, const ReplayTruth& truth, double transition_window_s);

// The figures as replay.json writes them (the keys above; XZ as {x, z}; first_fault as `fault` and
// `fault_name`; steps with foot "right" / "left").
nlohmann::json ReplayMetricsJson(const ReplayMetrics& metrics);

}  // namespace forcebot::replay
