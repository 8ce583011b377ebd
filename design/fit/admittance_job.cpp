// `forcebot fit admittance` (see admittance_job.hpp).
#include "design/fit/admittance_job.hpp"

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/profile/profile_io.hpp"
#include "design/fit/swing_reference.hpp"
#include "design/sim/gait_scaling.hpp"

namespace forcebot::fit {

namespace {

// The fit's swing reference: the trial's right foot in swing (!stance), slowed K times (stretch), or the
// gait-scaled walker's right foot at the trial's speed / K (scaled, as replay --bed scaled walks it).
void UseTrialReference(const mocap::TrialOptions& trial_options, double time_scale, const std::string& bed,
                       AdmittanceFitOptions& o) {
  const mocap::Trial t = mocap::LoadTrial(trial_options);
  const std::string name = std::filesystem::path(t.markers_file).filename().string();
  const double dt_s = 1.0 / t.sample_rate_hz;
  std::ostringstream source;
  SwingReferencePair refs;
  const auto swing_of = [](const std::vector<std::uint8_t>& stance) {
    std::vector<std::uint8_t> swing(stance.size());
    for (std::size_t i = 0; i < swing.size(); ++i) swing[i] = stance[i] ? 0 : 1;
    return swing;
  };
  if (bed == "scaled") {
    const sim::UserMotion m = sim::UserMotionFromTrial(t);
    const sim::GaitScaling plan = sim::PlanGaitScaling(m, t.walking_speed_mps / time_scale);
    const sim::FootMotion right = sim::ScaleGait(m, plan).foot[0];
    refs = SwingReferencesFromTrack(right.vx_mps, right.vz_mps, swing_of(right.stance), dt_s, 0.3, name);
    source << name << " (right foot, " << sim::GaitScalingSummary(plan) << ")";
  } else {
    refs = SlowDown(SwingReferencesFromTrack(t.right.vx_mps, t.right.vz_mps, swing_of(t.right.stance), dt_s, 0.3, name),
                    time_scale);
    source << name << " (right foot, slowed " << time_scale << "x)";
  }
  o.reference_x = refs.x;
  o.reference_z = refs.z;
  o.source = source.str();
}

}  // namespace

AdmittanceJobResult RunAdmittanceJob(const AdmittanceJobOptions& options) {
  const profile::RigProfile p = profile::LoadProfileOrThrow(options.profile_path);
  AdmittanceFitOptions o;
  UseTrialReference(options.trial, options.time_scale, options.bed, o);
  AdmittanceJobResult r;
  r.fit = FitAdmittance(p, o, options.out_dir, options.profile_path);
  if (!options.verify || !r.fit.output.profile_written) return r;
  ClosedLoopCheckOptions co = options.check;
  co.trial = options.trial;
  co.time_scale = options.time_scale;
  co.bed = options.bed;
  co.runs_out_dir = options.out_dir;
  r.check = CheckClosedLoop(r.fit.profile, co);
  WriteFitJsonSections(options.out_dir, {{"closed_loop_check", ClosedLoopCheckJson(*r.check)}});
  return r;
}

}  // namespace forcebot::fit
