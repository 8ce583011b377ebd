// The fitting commands' entry points and outputs (offline; tools/cli wires `forcebot fit plant | admittance |
// user-mass` to these). Each reads its input, fits, and writes into out_dir:
//   fit.json      the fit's results (merged into an existing fit.json of the same folder: each command replaces
//                 only its own sections, so `fit plant` then `fit admittance --out same` accumulate):
//                   plant:         {r_x: {gain, tau_s, delay_s, gain_std, tau_s_std, delay_s_std, nrmse,
//                                  identifiable, message, ...}, ...},  plant_source: {log, dt_s, date, ...}
//                   admittance:    {x: {mass_kg, damping_Ns_per_m, swing_force_rms_N, stability_margin,
//                                  paper_swing_force_rms_N, paper_stability_margin, ..., grid: {...}}, z: {...}},
//                                  admittance_source: {...}
//                   user_mass_kg, user_mass: {...}
//   profile.yaml  the base profile with the fitted values (profile::WriteProfile), each carrying provenance
//                 (velocity_loop.provenance / admittance.provenance and the `<key>_source` notes: the source log or
//                 trial, the date, the fit quality); validated (profile::ValidateProfile) before it is written and
//                 re-loaded after (LoadProfile(...).ok() and no field changed), so the controller loads it unchanged.
// The base profile: the one given, else the `profile` of the log's sidecar (log.json beside log.csv, as the
// replay writes it); with neither, fit.json is still written and says why profile.yaml is not.
// Bad input (missing columns, non-uniform time, NaN runs: runtime::ReadRigLogCsv; a profile with problems:
// profile::ValidateProfile; an unwritable folder) -> forcebot::InputError naming what is wrong and where.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "control/profile/rig_profile.hpp"
#include "design/fit/admittance_fit.hpp"
#include "design/fit/plant_id.hpp"
#include "design/fit/user_mass.hpp"

namespace forcebot::fit {

struct FitOutput {
  std::vector<std::string> written;       // paths
  bool profile_written = false;
  std::string profile_note;               // where the base profile came from, or why none was written
  std::vector<std::string> profile_changes;  // key paths changed in the profile
};

struct PlantFitReport {
  std::string log_path;
  double dt_s = 0;
  std::vector<PlantFit> axes;
  FitOutput output;
};

// `forcebot fit plant --log LOG.csv [--axes r_x,r_z,l_x,l_z] [--profile P] --out DIR`. axes empty: all four.
PlantFitReport FitPlantFromLog(const std::string& log_path, const std::vector<std::string>& axes,
                               const std::string& out_dir, const PlantFitOptions& options = {},
                               const std::string& profile_path = "");

struct UserMassReport {
  UserMassFit fit;
  FitOutput output;
};

// `forcebot fit user-mass --log LOG.csv [--profile P] --out DIR`: walking.user_mass_kg.
UserMassReport FitUserMassToDir(const std::string& log_path, const std::string& out_dir,
                                const UserMassOptions& options = {}, const std::string& profile_path = "");

struct AdmittanceFitReport {
  AdmittanceFit fit;
  FitOutput output;
  profile::RigProfile profile;            // the base profile with the fitted gains, as written to profile.yaml
};

// `forcebot fit admittance --profile P [--trial T ...] --out DIR`: axes.{x,z}.admittance. profile_path names the
// profile in the provenance (the profile itself is passed in, already loaded: LoadProfileOrThrow).
AdmittanceFitReport FitAdmittance(const profile::RigProfile& profile, const AdmittanceFitOptions& options,
                                  const std::string& out_dir, const std::string& profile_path = "");

// Merges these top-level sections into out_dir/fit.json (keeping the other sections of an existing one) and
// writes it. Returns its path.
std::string WriteFitJsonSections(const std::string& out_dir, const nlohmann::json& sections);

// The JSON of each result (the fit.json sections), for reports and tests.
nlohmann::json PlantFitJson(const PlantFit& fit);
nlohmann::json AdmittanceAxisJson(const AxisAdmittanceFit& fit);
nlohmann::json UserMassJson(const UserMassFit& fit);

// The profile with the fitted values and their provenance. Plant: per profile axis (x from r_x and l_x, z from
// r_z and l_z) the inverse-variance mean of the identifiable feet; an axis with none is left unchanged.
// Returns the key paths it changed. Throws forcebot::InputError when the result fails ValidateProfile.
std::vector<std::string> ApplyPlantFit(profile::RigProfile& profile, const std::vector<PlantFit>& fits,
                                       const std::string& source, const std::string& date);
std::vector<std::string> ApplyAdmittanceFit(profile::RigProfile& profile, const AdmittanceFit& fit,
                                            const std::string& source, const std::string& date);
std::vector<std::string> ApplyUserMassFit(profile::RigProfile& profile, const UserMassFit& fit,
                                          const std::string& date);

// Today's date (UTC), YYYY-MM-DD.
std::string TodayUtc();

}  // namespace forcebot::fit
