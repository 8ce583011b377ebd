// Rig profile I/O: load + validate a YAML rig profile (data/rig/forcebot.yaml, out/sizing/profile.yaml),
// write one back. Not real-time: called once at start-up, before any loop runs.
// Inputs: YAML text whose keys are the field names of RigProfile (rig_profile.hpp), units in every key.
// Outputs: the profile, every problem found (full key path, line, why) and a note for every default used.
//
// Rules the loader applies (a problem each, all collected, never a crash or a silent guess):
//   - YAML syntax errors, with line and column;
//   - a required key or section missing (axes.{x,z}.{drivetrain,mechanics,limits} and their values);
//   - an unknown key, with the nearest known key ("did you mean ..."); duplicate keys;
//   - a number of the wrong type, a number given as a string, NaN/inf, an integer with a fraction;
//   - bounds per field (masses > 0, 0 < efficiency <= 1, ratio >= 1, periods > 0, ...);
//   - enumerations (discretisation in {zoh, backward_euler, forward_euler}, speed_mode in {fixed, dynamic});
//   - consistency across fields (limits min < max, peak >= rated torque, walking speed <= its caps,
//     the forward-Euler admittance stability bound c T / m < 2 when discretisation is forward_euler, ...).
// Optional sections/keys (the header gives a documented default) may be omitted; each default used is
// listed in LoadResult::notes. `<key>_source: "..."` and `<key>_verified: true|false` beside a value are
// provenance notes, collected into RigProfile::sources. The `bus:` section is kept verbatim for control/can.
#pragma once

#include <string>
#include <vector>

#include "control/profile/rig_profile.hpp"

namespace forcebot::profile {

struct Problem {
  std::string key;      // full key path, e.g. "axes.z.drivetrain.gear_ratio"; empty for a YAML syntax error
  std::string message;  // why
  int line = 0;         // 1-based line in the file, 0 when unknown
  int column = 0;       // 1-based column, 0 when unknown
};

struct LoadResult {
  RigProfile profile;                 // meaningful only when problems is empty
  std::vector<Problem> problems;
  std::vector<std::string> notes;     // "walking: section absent; defaults used: ...", one per default used
  std::string path;                   // file path (or the name given to LoadProfileFromString)
  bool ok() const { return problems.empty(); }
};

LoadResult LoadProfile(const std::string& path);
LoadResult LoadProfileFromString(const std::string& yaml_text, const std::string& name);

// Loads and throws forcebot::InputError listing every problem (FormatProblems) if there is any.
RigProfile LoadProfileOrThrow(const std::string& path);

// The whole profile, every field, provenance notes beside their values, a header comment.
// Load(ToYaml(p)) reproduces p exactly (numbers are written in shortest round-trip form).
// Throws forcebot::InputError if a SourceNote names a key the profile does not have.
std::string ToYaml(const RigProfile& profile);
// Writes ToYaml(profile) to path; throws forcebot::WriteError naming the path and errno if it cannot.
void WriteProfile(const RigProfile& profile, const std::string& path);

// Validates a profile built in code (sizing, fitting) by the same rules as the loader.
std::vector<Problem> ValidateProfile(const RigProfile& profile);

// One line per problem: "path:line: key: message" ("path: key: message" when the line is unknown).
std::string FormatProblems(const std::vector<Problem>& problems, const std::string& path);

// Key paths (and "sources[<key>]") whose values differ between a and b; empty when equal in every field.
std::vector<std::string> ProfileDifferences(const RigProfile& a, const RigProfile& b);

}  // namespace forcebot::profile
