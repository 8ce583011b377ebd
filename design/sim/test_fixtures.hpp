// Test and benchmark helpers for design/sim: the paper's rig as a RigProfile built in code (the values of
// data/rig/forcebot.yaml, so the tests do not depend on the profile loader), and a synthetic treadmill gait
// (a UserMotion with known placement, speeds and loads), so tests need no files.
#pragma once

#include "control/profile/rig_profile.hpp"
#include "design/sim/user_motion.hpp"

namespace forcebot::sim::testing {

// The shipped profile's numbers (data/rig/forcebot.yaml, 2 kW Omron motors, X 3:1 / 0.1288 m, Z 10:1 /
// 0.2388 m, X 28.3 kg, Z 5.4 kg, tau 5 ms, delay 3 ms, 1 kHz).
profile::RigProfile PaperProfile();

// One stride per period_s, both feet (left half a period behind), 1 kHz, treadmill frame:
//   stance (phase < stance_fraction): x slides back at speed_mps from +A to -A, A = speed T_stance / 2,
//     z = stance_z_m; GRF z = subject m g 1.1 sin(pi s), GRF x = -0.2 m g sin(2 pi s), s = stance progress;
//   swing: x cubic Hermite from -A to +A with end velocities -speed, z = stance_z_m + lift (1 - cos 2 pi s) / 2.
//   x is shifted by x_shift_m (so placement has something to undo).
struct SyntheticGait {
  double duration_s = 3.0;
  double period_s = 1.1;
  double speed_mps = 1.13;
  double stance_fraction = 0.6;
  double lift_m = 0.08;
  double stance_z_m = 0.03;
  double x_shift_m = 0.12;
  double subject_mass_kg = 72.6;
  double t0_s = 0.0;
  bool plates = true;            // false: grf_valid = 0 everywhere (weight share)
  bool swing_only = false;       // true: stance flag 0 everywhere (and no GRF): a user swinging a leg
  // Heel-off roll: over the last quarter of stance the midpoint rolls forward by roll_m on top of the belt
  // motion, x += roll_m q^2 (q = 0 .. 1), so it leaves the ground with vx = -speed + 2 roll_m / (T_stance / 4)
  // as the real trials' heel-toe midpoints do (the swing then starts from there).
  double roll_m = 0.0;
};
UserMotion MakeSyntheticGait(const SyntheticGait& g);

}  // namespace forcebot::sim::testing
