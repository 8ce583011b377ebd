// The paper's controller configuration (section 4 and 6 of the ForceBot paper), as a transform of a rig profile:
// the hand-tuned admittance m_v = 8 kg, c_v = 4 N·s/m on both axes, integrated by forward Euler, no
// phase-scheduled transition gains, the pull-only toe-off rule (no toe-off on unloading), no push-off assist and
// no swing feed-forward. Everything else (drivetrain, limits, safety, sensors, user) stays the profile's, so a
// replay with `--controller paper` and one with the profile's own controller run on the same bed.
#pragma once

#include "control/profile/rig_profile.hpp"

namespace forcebot::replay {

constexpr double kPaperAdmittanceMass_kg = 8.0;
constexpr double kPaperAdmittanceDamping_Ns_per_m = 4.0;

profile::RigProfile WithPaperController(profile::RigProfile p);

}  // namespace forcebot::replay
