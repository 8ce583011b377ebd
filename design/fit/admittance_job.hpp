// `forcebot fit admittance` as one library call: the swing reference from a trial's right foot (slowed K times),
// the admittance fit (admittance_fit.hpp) written as fit.json + profile.yaml (fit_io.hpp), then, unless
// verify is off, the closed-loop check of the fitted profile (closed_loop_check.hpp), merged into fit.json as
// "closed_loop_check". The CLI maps its flags to AdmittanceJobOptions, calls RunAdmittanceJob, prints the result.
#pragma once

#include <optional>
#include <string>

#include "design/fit/closed_loop_check.hpp"
#include "design/fit/fit_io.hpp"
#include "design/mocap/trial.hpp"

namespace forcebot::fit {

struct AdmittanceJobOptions {
  std::string profile_path;            // the rig profile (its velocity_loop: the identified plant)
  mocap::TrialOptions trial;           // the swing reference and the closed-loop walk
  double time_scale = 2.8;             // K: both are the trial K times slower (stretch), or at its speed / K (scaled)
  std::string bed = "stretch";         // stretch | scaled (design/sim/gait_scaling.hpp), for both
  bool verify = true;                  // the closed-loop check
  ClosedLoopCheckOptions check;        // its thresholds (trial, time_scale and runs_out_dir are set from the above)
  std::string out_dir = "out/fit";
};

struct AdmittanceJobResult {
  AdmittanceFitReport fit;
  std::optional<ClosedLoopCheck> check;  // empty: not verified (verify off, or no profile written)
  // Exit 0 when both axes are feasible and no fitted run oscillates; else the verdict is negative (exit 3).
  bool ok() const { return fit.fit.x.feasible && fit.fit.z.feasible && (!check || check->fitted_gains_ok); }
};

// Throws forcebot::InputError for a bad profile, trial, folder or option.
AdmittanceJobResult RunAdmittanceJob(const AdmittanceJobOptions& options);

}  // namespace forcebot::fit
