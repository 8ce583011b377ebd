// Checks of a rig profile before a run drives anything with it (replay, rig), beyond the loader's per-key ranges
// (control/profile): the admittance gains of each axis must keep the closed loop stable for every user of the
// profile's user box. The check is the admittance fit's own closed-loop model (design/fit/admittance_fit.hpp,
// LinearAxisModel::Stability over the box corners, exact and whole-cycle delay), not a second one.
#pragma once

#include <string>

#include "control/profile/rig_profile.hpp"

namespace forcebot::cli {

// "" when every user in the box keeps each axis's loop stable; else what fails, naming the profile file, the
// axis, its gains, the worst user (k, c) and the pole modulus.
std::string AdmittanceInstability(const profile::RigProfile& p, const std::string& path);
// Throws forcebot::InputError (exit 2) with AdmittanceInstability's message when it is not "".
void CheckAdmittanceStable(const profile::RigProfile& p, const std::string& path);
// Loads `path` (InputError listing its problems) and runs the checks above.
void CheckProfileForRun(const std::string& path);

}  // namespace forcebot::cli
