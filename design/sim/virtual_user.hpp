// The simulated rig's virtual user: the force one foot puts on its foot plate, from the placed trial
// (user_motion.hpp) and the foot's actual motion. Rate: every plant substep. Rig axes, m, m/s, N.
// Pure law: no allocation, no I/O, no exceptions. Also the echo of the user model for every output.
//
// The foot is strapped to the foot plate, which sits on the rubber layer over the sensor (sim_rig.hpp);
// p_foot, v_foot are that plate's position and velocity. The user's reference for the plate (FootRef) is the
// placed trial (user_motion.hpp) adapted to the rig, whose plate cannot pitch (passive heel lift only) and
// does not slip under the strapped forefoot:
//   stance: x_ref = x_hs - v_belt (t - t_hs), vx_ref = -v_belt, ax_ref = 0   (no-slip contact on the belt
//                   from where the foot landed: x_hs = x_foot at heel strike, v_belt = the trial's walking
//                   speed / K; the trial's heel-toe midpoint rolls forward ~0.1 m during heel-off, which
//                   the strapped foot does not)
//           z_ref = ground_z_m + dz_land, vz_ref = az_ref = 0          (flat on the ground it landed on)
//   swing:  x_ref = x_to + X_m + D G, vx_ref = v_m + D gn, ax_ref = a_m + D gdn   (the swing x plan, user_motion.hpp:
//           leaving the belt at -v_belt, the offset to the trial's velocity fading over the first beta of the swing,
//           covering the distance D = landing_x - x_to - X_m,total, clamped to +-W_g, where the foot is slower
//           than the trial's own peak swing speed v_pk, so vx_ref <= v_pk; x_to = x_foot at toe-off; x, vx, ax
//           continuous with the stance at toe-off; it lands where the trial lands)
//           z_ref = z_trial + A_z (1 - S(sigma / beta)) + B_z S((sigma - 1 + beta) / beta)  (vz, az: + the
//           blend's time derivatives), S(u) = 6u^5 - 15u^4 + 10u^3 on u clamped to [0, 1] (smootherstep: the
//           reference's acceleration stays continuous), sigma = swing progress, beta = swing_blend_fraction
//           (0.3: the first and last 30 % of the swing blend; the middle follows the trial unchanged)
//           A_z = z_foot(toe-off) - z_trial(toe-off) (the swing starts from where the foot is: the trial's
//                                                      midpoint is ~0.1 m up by toe-off, heel raised)
//           B_z = dz_land - landing_excess           (it lands on the ground: the midpoint is ~0.04 m up at the
//                                                      trial's heel strike, toe raised)
//           dz_land = landing ground z - ground_z_m (0 by default; the replay sets it for uneven / sloped ground)
// Force on the plate, per axis, with the sample's stance load L and vertical impedance weight (1 - w):
//   F_imp = K_leg (p_ref - p_foot) + C_leg (v_ref - v_foot) + m_leg a_ref
//   F_x   = F_imp,x + L_x                             (x: the leg keeps the foot with the body in stance too)
//   F_z   = (1 - w) F_imp,z + L_z                     (z: the GRF carries stance; the impedance fades out after
//                                                      heel strike and back in after toe-off)
// After the trial's last sample the user has stopped walking and stands (user_motion.hpp, SampleFoot): a stance
// foot's reference stops sliding (x_ref = x_hs - v_belt (t_end - t_hs), vx_ref = 0: a belt that keeps running
// stretches the leg), a foot still in swing is set down where it is, z_ref = z_end + (z_g - z_end) S(tau / T)
// over the set-down time T (vx_ref = 0), and lands in stance there.
// m_leg a_ref is the user's own feed-forward for the leg share that is coupled to the plate (m_leg is also
// part of the plate body's mass), so a platform that follows the reference exactly feels no leg force. No
// gravity acts on the leg share (the user carries their own leg; in stance its weight is inside the GRF).
// In stance a platform that slides slower or faster than the belt speed stretches the leg (F_x grows with the
// position error): the signal a walking-speed estimator sees.
#pragma once

#include <string>

#include "design/sim/user_motion.hpp"

namespace forcebot::sim {

struct Vec2 {
  double x = 0, z = 0;
};

struct UserLawParams {
  double leg_stiffness_N_per_m = 2000;
  double leg_damping_Ns_per_m = 60;
  double leg_mass_kg = 1.2;
  double swing_blend_fraction = 0.3;  // beta, in (0, 1]
};

// The user's reference for the plate (rig, m, m/s, m/s^2).
struct FootRef {
  double x_m = 0, z_m = 0, vx_mps = 0, vz_mps = 0, ax_mps2 = 0, az_mps2 = 0;
};

// Per foot, set at events: A captured at toe-off, the stance anchor at heel strike, the landing ground.
struct LandingState {
  double x_takeoff_m = 0;   // x_to: x_foot at toe-off (or at the start, starting in swing)
  double dz_takeoff_m = 0;  // A_z = z_foot(toe-off) - z_trial(toe-off)
  double x_anchor_m = 0;    // x_hs: x_foot at the last heel strike (or at the start, starting in stance)
  double t_anchor_s = 0;    // t_hs, sim time
  double dz_land_m = 0;     // landing ground z - ground_z_m
};

// The reference at sim time t_s for a sample of that time. belt_speed_mps = the trial's walking speed / K.
FootRef UserReference(const UserLawParams& p, const UserSample& sample, const LandingState& landing,
                      double ground_z_m, double belt_speed_mps, double t_s) noexcept;

// Force the user puts on the plate (rig axes): the sample gives the stance load and the impedance weight.
Vec2 UserForce(const UserLawParams& p, const UserSample& sample, const FootRef& ref, const Vec2& p_foot,
               const Vec2& v_foot) noexcept;

// Everything that shapes the virtual user and the plant it stands on, echoed into outputs (log.json,
// replay.json) so a result cannot hide a softened user.
struct UserModel {
  bool active = false;                  // false: no trial (forces only from SetUserForce)
  std::string source;                   // the trial
  std::string law;                      // the equations above, in one line
  double mass_kg = 0;                   // user (profile user.mass_kg)
  double subject_mass_kg = 0;
  double mass_scale = 1;                // GRF scale
  double leg_stiffness_N_per_m = 0, leg_damping_Ns_per_m = 0, leg_mass_kg = 0;
  double leg_stiffness_min_N_per_m = 0, leg_stiffness_max_N_per_m = 0;  // the profile's "any user" range
  double leg_damping_min_Ns_per_m = 0, leg_damping_max_Ns_per_m = 0;
  double foot_plate_mass_kg = 0;        // plate above the rubber (the plate body is leg_mass + this)
  double rubber_stiffness_N_per_m = 0, rubber_damping_Ns_per_m = 0;
  double time_scale = 1;
  double trial_start_s = 0, duration_s = 0;
  double walking_speed_trial_mps = 0, walking_speed_mps = 0;  // trial's, and scaled by 1 / K
  double x_offset_m = 0;
  double z_offset_m[2] = {0, 0};
  double stance_z_tm_m[2] = {0, 0};
  double stance_blend_trial_s = 0, weight_share_ramp_trial_s = 0;
  double swing_blend_fraction = 0;
  int weight_share_samples[2] = {0, 0}; // stance samples where no plate covered the foot
};

// The model as a JSON object (text), keys = the field names above with units.
std::string UserModelJson(const UserModel& model);

}  // namespace forcebot::sim
