// Which unverified numbers the sizing's selection rests on, and would it still pass if each were 20 % worse?
// Offline, after RunSizing. For each axis with a selected candidate, every unverified number that one of its
// checks reads (the motor's and gear stage's catalog figures, the axis' linear stage's, and the rig profile's
// moving masses, friction and travel per revolution) is made worse by `worse` (a fraction, 0.2), one at a
// time, and the selected candidate re-evaluated:
//   limits (torques, speeds, the inertia-ratio limit, the stage's rows):                 x (1 - worse)
//   efficiency: its loss (1 - eta) x (1 + worse)
//   moving mass and friction (forces re-computed by the gantry replay):                 x (1 + worse)
//   inertias and travel per revolution (they raise some figures and lower others):      the worse of x (1 -/+ worse)
// A number is listed only when the change moves some check's demand or limit. "Share of the headroom" is how
// much of the selection's smallest headroom (min over its checks of limit / demand - 1) the change uses up.
#pragma once

#include <string>
#include <vector>

#include "design/size_run/size_job.hpp"

namespace forcebot::sizing {


// (UnverifiedDependency is declared in size_job.hpp: RunSizing stores the list in SizeResult::unverified.)
std::vector<UnverifiedDependency> UnverifiedDependencies(const SizeResult& result, double worse = 0.2);

}  // namespace forcebot::sizing
