// The rig as URDF (`forcebot urdf`, and the `urdf` field of forcebot-vr/1's hello): a world link and, per foot,
// a rail (fixed), an X carriage on a prismatic joint <foot>_x along +x, and the Z carriage with the foot plate on a
// prismatic joint <foot>_z along +z. The joints' lower/upper limits are the profile's hard travel (axes.x.limits,
// axes.z.limits: the workspace), velocity the axis speed limit, effort the drivetrain's peak force
//   F = T_peak * ratio * efficiency * 2 pi / travel_per_rev.
// Masses: the Z link carries the Z stage's moving mass, the X link the rest of what the X stage moves
// (m_x - m_z). Rig frame = URDF frame: x forward, z up, y to the left; joint value = platform position (m).
// Geometry (boxes) is for display only and is not part of the profile.
#pragma once

#include <string>

#include "control/profile/rig_profile.hpp"

namespace forcebot::vr {

struct UrdfGeometry {
  double plate_length_m = 0.30, plate_width_m = 0.16, plate_thickness_m = 0.02;
  double foot_spacing_m = 0.30;          // between the two gantries' centre lines
  double rail_width_m = 0.08, rail_height_m = 0.06;
  double carriage_length_m = 0.20;
};

// Throws forcebot::InputError when the profile cannot give a URDF (X moving mass not above the Z one, a
// non-positive travel per revolution).
std::string RigUrdf(const profile::RigProfile& profile, const UrdfGeometry& geometry = {});

// Peak actuator force of an axis's drivetrain [N].
double PeakForce_N(const profile::Drivetrain& d) noexcept;

}  // namespace forcebot::vr
