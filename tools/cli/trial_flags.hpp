// The trial flags shared by size, replay, fit admittance and rig: which markers and GRF to read,
// the subject, the walking speed, and which markers define the platform point on each foot.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "design/mocap/trial.hpp"
#include "tools/cli/flag_bounds.hpp"

namespace forcebot::cli {

// The repository root, for the shipped data (data/...): baked in at build time.
inline std::string SourceDir() { return FORCEBOT_SOURCE_DIR; }

inline std::string DefaultTrialMarkers() {
  return SourceDir() + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
}
inline std::string DefaultTrialGrf() {
  return SourceDir() + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
}

struct TrialFlags {
  mocap::TrialOptions options;
  double subject_mass_kg = 0;  // 0: not given
  double speed_mps = 0;        // 0: not given
  std::string treadmill;       // "", "yes", "no"
};

inline void AddTrialFlags(CLI::App* cmd, TrialFlags& f) {
  cmd->add_option("--trial", f.options.markers_path, "marker trajectories (OpenSim .trc); default: the shipped subject01 treadmill trial")
      ->check(CLI::ExistingFile);
  cmd->add_option("--grf", f.options.grf_path, "ground reaction forces (.mot/.sto); default: the trial's own when --trial is not given");
  cmd->add_option("--subject-mass", f.subject_mass_kg, "subject mass [kg]; default: data/mocap/trials.yaml, else estimated from the GRF")
      ->check(bounds::SubjectMass());
  cmd->add_option("--speed", f.speed_mps, "walking speed [m/s]; default: from the pelvis (overground) or the stance foot (treadmill)")
      ->check(bounds::WalkingSpeed());
  cmd->add_option("--treadmill", f.treadmill, "yes|no: the lab frame is the treadmill frame; default: decided from the pelvis drift")
      ->check(CLI::IsMember({"yes", "no"}));
  cmd->add_option("--right-heel", f.options.right_heel, "right heel marker name");
  cmd->add_option("--right-toe", f.options.right_toe, "right toe marker name");
  cmd->add_option("--left-heel", f.options.left_heel, "left heel marker name");
  cmd->add_option("--left-toe", f.options.left_toe, "left toe marker name");
  cmd->add_option("--cutoff-hz", f.options.cutoff_hz, "marker low-pass cutoff [Hz] (zero-lag 4th-order Butterworth)")
      ->capture_default_str()
      ->check(bounds::CutoffHz());
  cmd->add_option("--max-gap", f.options.max_gap_s,
                  "longest gap in a used marker filled by a cubic spline [s]; longer gaps: that stretch is left out")
      ->capture_default_str();
  cmd->add_flag("--force", f.options.force,
                "run despite a failed plausibility check (marker speed, force file of another trial); the outputs say so");
}

// The options as the ingest wants them: defaults resolved, "not given" as std::nullopt.
inline mocap::TrialOptions ResolveTrialFlags(const TrialFlags& f) {
  mocap::TrialOptions o = f.options;
  if (o.markers_path.empty()) {
    o.markers_path = DefaultTrialMarkers();
    if (o.grf_path.empty()) o.grf_path = DefaultTrialGrf();
  }
  if (f.subject_mass_kg > 0) o.subject_mass_kg = f.subject_mass_kg;
  if (f.speed_mps > 0) o.speed_mps = f.speed_mps;
  if (f.treadmill == "yes") o.treadmill = true;
  if (f.treadmill == "no") o.treadmill = false;
  return o;
}

}  // namespace forcebot::cli
