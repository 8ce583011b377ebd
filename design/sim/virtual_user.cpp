// The virtual user's force law (per plant substep) and the echo of its model (virtual_user.hpp).
#include "design/sim/virtual_user.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace forcebot::sim {

FootRef UserReference(const UserLawParams& p, const UserSample& s, const LandingState& l, double ground_z_m,
                      double belt_speed_mps, double t_s) noexcept {
  if (s.stance) {
    // On the belt from the landing point while walking; from the walk's end on it stands (the slide stops).
    const double t_slide_s = std::max(0.0, std::min(t_s, s.walk_end_s) - l.t_anchor_s);
    return FootRef{l.x_anchor_m - belt_speed_mps * t_slide_s, ground_z_m + l.dz_land_m,
                   t_s < s.walk_end_s ? -belt_speed_mps : 0.0, 0.0, 0.0, 0.0};
  }
  const double beta = p.swing_blend_fraction, du = s.swing_rate_per_s / beta;
  const Smoothstep5 b1 = Smootherstep(s.swing_progress / beta), b2 = Smootherstep((s.swing_progress - 1 + beta) / beta);
  FootRef r;
  // x: the swing x plan from where the foot left the belt, x = x_to + X_m + D G, D = clamp(landing - x_to -
  // X_m,total, -W_g, W_g) (user_motion.hpp): vx = v_m + D gn <= v_pk, ax = a_m + D gdn.
  const double W = s.swing_wg_m;
  const double D = W > 1e-4 ? std::clamp(s.landing_x_m - l.x_takeoff_m - s.swing_xm_total_m, -W, W) : 0.0;
  r.x_m = l.x_takeoff_m + s.swing_xm_m + D * s.swing_g;
  r.vx_mps = s.swing_vm_mps + D * s.swing_gn_per_s;
  r.ax_mps2 = s.swing_am_mps2 + D * s.swing_gdn_per_s2;
  // z = z_trial + A_z (1 - S(u1)) + B_z S(u2)
  const double Az = l.dz_takeoff_m, Bz = l.dz_land_m - s.landing_excess_m;
  r.z_m = s.z_m + Az * (1 - b1.s) + Bz * b2.s;
  r.vz_mps = s.vz_mps + (-Az * b1.ds + Bz * b2.ds) * du;
  r.az_mps2 = s.az_mps2 + (-Az * b1.dds + Bz * b2.dds) * du * du;
  if (s.set_down && s.settle_s > 0) {
    // The walk has ended in swing: the foot is set down where it is, z = z_end + (z_g - z_end) S(tau / T).
    const Smoothstep5 d = Smootherstep(s.standing_s / s.settle_s);
    const double dz = ground_z_m + l.dz_land_m - r.z_m;
    r.z_m += dz * d.s;
    r.vz_mps = dz * d.ds / s.settle_s;
    r.az_mps2 = dz * d.dds / (s.settle_s * s.settle_s);
    r.vx_mps = 0.0;
    r.ax_mps2 = 0.0;
  }
  return r;
}

Vec2 UserForce(const UserLawParams& p, const UserSample& s, const FootRef& r, const Vec2& p_foot,
               const Vec2& v_foot) noexcept {
  const double imp_x = p.leg_stiffness_N_per_m * (r.x_m - p_foot.x) + p.leg_damping_Ns_per_m * (r.vx_mps - v_foot.x) +
                       p.leg_mass_kg * r.ax_mps2;
  const double imp_z = p.leg_stiffness_N_per_m * (r.z_m - p_foot.z) + p.leg_damping_Ns_per_m * (r.vz_mps - v_foot.z) +
                       p.leg_mass_kg * r.az_mps2;
  return {imp_x + s.load_x_N, s.z_impedance_weight * imp_z + s.load_z_N};
}

std::string UserModelJson(const UserModel& m) {
  nlohmann::json j;
  j["active"] = m.active;
  j["source"] = m.source;
  j["law"] = m.law;
  j["mass_kg"] = m.mass_kg;
  j["subject_mass_kg"] = m.subject_mass_kg;
  j["grf_mass_scale"] = m.mass_scale;
  j["leg_stiffness_N_per_m"] = m.leg_stiffness_N_per_m;
  j["leg_damping_Ns_per_m"] = m.leg_damping_Ns_per_m;
  j["leg_mass_kg"] = m.leg_mass_kg;
  j["leg_stiffness_range_N_per_m"] = {m.leg_stiffness_min_N_per_m, m.leg_stiffness_max_N_per_m};
  j["leg_damping_range_Ns_per_m"] = {m.leg_damping_min_Ns_per_m, m.leg_damping_max_Ns_per_m};
  j["foot_plate_mass_kg"] = m.foot_plate_mass_kg;
  j["rubber_stiffness_N_per_m"] = m.rubber_stiffness_N_per_m;
  j["rubber_damping_Ns_per_m"] = m.rubber_damping_Ns_per_m;
  j["time_scale"] = m.time_scale;
  j["trial_start_s"] = m.trial_start_s;
  j["duration_s"] = m.duration_s;
  j["walking_speed_trial_mps"] = m.walking_speed_trial_mps;
  j["walking_speed_mps"] = m.walking_speed_mps;
  j["x_offset_m"] = m.x_offset_m;
  j["z_offset_m"] = {m.z_offset_m[0], m.z_offset_m[1]};
  j["stance_z_tm_m"] = {m.stance_z_tm_m[0], m.stance_z_tm_m[1]};
  j["stance_blend_trial_s"] = m.stance_blend_trial_s;
  j["weight_share_ramp_trial_s"] = m.weight_share_ramp_trial_s;
  j["swing_blend_fraction"] = m.swing_blend_fraction;
  j["weight_share_samples"] = {m.weight_share_samples[0], m.weight_share_samples[1]};
  return j.dump(2);
}

}  // namespace forcebot::sim
