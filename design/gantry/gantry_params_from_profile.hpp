// The gantry model's parameters from a rig profile's mechanics (moving masses, friction), for every caller that
// builds a GantryModel from a profile (the sizing replay, the simulated rig). Header-only so design/gantry itself
// stays free of the profile.
#pragma once

#include "control/profile/rig_profile.hpp"
#include "design/gantry/gantry_model.hpp"

namespace forcebot::gantry {

inline GantryParams GantryParamsFromProfile(const profile::RigProfile& rig, double gravity_mps2) {
  GantryParams gp;
  gp.x_moving_mass_kg = rig.x.mechanics.moving_mass_kg;
  gp.z_moving_mass_kg = rig.z.mechanics.moving_mass_kg;
  gp.x_coulomb_N = rig.x.mechanics.coulomb_friction_N;
  gp.x_viscous_Ns_per_m = rig.x.mechanics.viscous_friction_Ns_per_m;
  gp.z_coulomb_N = rig.z.mechanics.coulomb_friction_N;
  gp.z_viscous_Ns_per_m = rig.z.mechanics.viscous_friction_Ns_per_m;
  gp.gravity_mps2 = gravity_mps2;
  return gp;
}

}  // namespace forcebot::gantry
