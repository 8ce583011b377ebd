// `forcebot fit admittance` (see admittance_job.hpp).
#include "design/fit/admittance_job.hpp"

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/profile/profile_io.hpp"
#include "design/fit/swing_reference.hpp"

namespace forcebot::fit {

namespace {

// The fit's swing reference: the trial's right foot in swing (!stance), slowed K times.
void UseTrialReference(const mocap::TrialOptions& trial_options, double time_scale, AdmittanceFitOptions& o) {
  const mocap::Trial t = mocap::LoadTrial(trial_options);
  std::vector<std::uint8_t> swing(t.right.stance.size());
  for (std::size_t i = 0; i < swing.size(); ++i) swing[i] = t.right.stance[i] ? 0 : 1;
  const std::string name = std::filesystem::path(t.markers_file).filename().string();
  const SwingReferencePair refs = SlowDown(
      SwingReferencesFromTrack(t.right.vx_mps, t.right.vz_mps, swing, 1.0 / t.sample_rate_hz, 0.3, name), time_scale);
  o.reference_x = refs.x;
  o.reference_z = refs.z;
  std::ostringstream source;
  source << name << " (right foot, slowed " << time_scale << "x)";
  o.source = source.str();
}

}  // namespace

AdmittanceJobResult RunAdmittanceJob(const AdmittanceJobOptions& options) {
  const profile::RigProfile p = profile::LoadProfileOrThrow(options.profile_path);
  AdmittanceFitOptions o;
  UseTrialReference(options.trial, options.time_scale, o);
  AdmittanceJobResult r;
  r.fit = FitAdmittance(p, o, options.out_dir, options.profile_path);
  if (!options.verify || !r.fit.output.profile_written) return r;
  ClosedLoopCheckOptions co = options.check;
  co.trial = options.trial;
  co.time_scale = options.time_scale;
  co.runs_out_dir = options.out_dir;
  r.check = CheckClosedLoop(r.fit.profile, co);
  WriteFitJsonSections(options.out_dir, {{"closed_loop_check", ClosedLoopCheckJson(*r.check)}});
  return r;
}

}  // namespace forcebot::fit
