// The fitted admittance gains checked in closed loop (`forcebot fit admittance`, unless --no-verify): full
// replays of a trial (design/replay: the real controller against the simulated rig) for the stiffest, softest
// and nominal users of the profile's user box, with the fitted gains and with the paper's, each judged for
// sustained oscillation. Offline, minutes at most; nothing here runs in the 1 kHz loop.
//
// Sustained oscillation: per swing and axis, the swing force's fast part hf = f - (f averaged over
// fast_force_window_s, centred). A centred average over T keeps sin(pi f T) / (pi f T) of a sine of frequency f,
// so hf keeps 1 minus that: with T = 100 ms, 14 % of a 3 Hz sine (at 0.4 m/s the gait's own swing force is
// 1-3 Hz), 36 % of a 5 Hz one and all of a 10 Hz ringing. The RMS of hf over every swing of both feet and axes above
// oscillation_rms_max_N, or any safe stop, counts as sustained oscillation. The 10 N default is a quarter of
// the paper's swing-force level (section 6: "mostly within 40 N"): a ringing that large is felt on top of the
// swing; it is not fitted to any trial.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_log.hpp"
#include "design/fit/admittance_fit.hpp"
#include "design/mocap/trial.hpp"
#include "design/replay/replay_metrics.hpp"

namespace forcebot::fit {

struct ClosedLoopCheckOptions {
  mocap::TrialOptions trial;           // the walk replayed (default in the CLI: the shipped subject01)
  double time_scale = 2.8;             // K: the trial K times slower (2.8: subject01 at the paper's 0.4 m/s)
  std::string bed = "stretch";         // replay --bed: stretch (the trial K times slower) | scaled (gait-scaled)
  double fast_force_window_s = 0.1;    // the centred moving average hf is taken against
  double oscillation_rms_max_N = 10.0; // RMS of hf above this: sustained oscillation (see above)
  GainSet paper{8.0, 4.0};             // the gains compared against (the paper's m_v, c_v; no transition gains)
  std::string runs_out_dir;            // non-empty: each run's log.csv, log.json, replay.json in
                                       // <runs_out_dir>/verify_<gains>_<user>
};

// One replay of the check.
struct ClosedLoopRun {
  std::string user;                    // stiffest | softest | nominal
  std::string gains;                   // fitted | paper
  double leg_stiffness_N_per_m = 0, leg_damping_Ns_per_m = 0;
  replay::ReplayMetrics metrics;
  double swing_force_fast_rms_N = 0;
  bool sustained_oscillation = false;
};

struct ClosedLoopCheck {
  double time_scale = 0;
  std::string bed;
  std::string trial;                   // the markers file
  double oscillation_rms_max_N = 0;
  std::vector<ClosedLoopRun> runs;     // per user corner: fitted, then paper
  bool fitted_gains_ok = false;        // no run with the fitted gains oscillates
};

// RMS of the swing force's fast part (above) over every swing (the controller's phase 0) of both feet and both
// axes; swings shorter than the window contribute nothing. 0 when there is none.
double SwingForceFastRms(const std::vector<runtime::RigLogRow>& rows, double period_s, double window_s);

// The verdict of one run: a safe stop, or a fast-force RMS above the limit.
bool SustainedOscillation(std::size_t safe_stops, double swing_force_fast_rms_N, double oscillation_rms_max_N);

// The replays for the profile's user corners (user.leg_stiffness_{max,min}_N_per_m with leg_damping_min, and the
// nominal user), with the profile's gains ("fitted") and the paper's. Throws forcebot::InputError for a bad
// trial or options.
ClosedLoopCheck CheckClosedLoop(const profile::RigProfile& fitted, const ClosedLoopCheckOptions& options);

// fit.json's "closed_loop_check" section.
nlohmann::json ClosedLoopCheckJson(const ClosedLoopCheck& check);

}  // namespace forcebot::fit
