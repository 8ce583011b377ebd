// A trial reshaped to another walking speed for sizing (`size --walking-speed`, a manifest's
// population.walking_speeds_mps): the design user walks at that speed with the stride and cadence the subject's
// walk ratio gives there, by the same law and reshaping as the replay's gait-scaled walker
// (design/sim/gait_scaling.hpp: Sekiya & Nagasaki 1998 for stride and cadence, Hof 1996 for positions, times and
// forces). Every foot channel, the heel and toe markers, the gait events and the walking speed are reshaped; the
// subject and the segment analysed stay. Offline (allocates).
#pragma once

#include <string>

#include "design/mocap/trial.hpp"
#include "design/sim/gait_scaling.hpp"

namespace forcebot::sizing {

struct SpeedScaling {
  bool applied = false;
  sim::GaitScaling plan;                   // the trial's gait and the walker's (source, target), a, b
  std::string summary;                     // in words, for notes and reports
};

// Throws forcebot::InputError naming the trial when the speed is outside what the law covers
// (design/sim/gait_scaling.hpp: 0.1 m/s to 1.5 times the trial's own) or the trial has no gait cycle.
mocap::Trial ScaleTrialToSpeed(const mocap::Trial& trial, double target_speed_mps, SpeedScaling& scaling);

}  // namespace forcebot::sizing
