// The motion a virtual user replays: per foot the trial's platform reference point and ground reaction force
// (UserMotion, the trial's own clock and frame), and the same placed on the rig and time-scaled for the
// simulated rig (PlacedMotion). Built once before the loop (allocates); sampled per plant substep (no
// allocation). Units: m, m/s, m/s^2, N, s. Foot 0 = right, 1 = left. Rig axes: x forward, z up.
//
// Placement (rig from treadmill frame, one x offset for both feet so their relative position is kept):
//   x_rig = x_tm + x_off,    x_off = workspace.x_center_m - (min x_path + max x_path) / 2  (both feet, whole trial)
// where x_path is the path the platform will travel under the virtual user (virtual_user.hpp): in stance the
// no-slip line x_tm(heel strike) - v (tau - tau_hs) (the strapped foot moves with the belt from where it
// landed; the trial's heel-toe midpoint instead rolls ~0.1-0.2 m forward by toe-off), in swing the swing x plan
// below from the line's toe-off position: exactly the virtual user's reference when the platform follows it.
//   z_rig = z_tm + z_off_f,  z_off_f = workspace.ground_z_m - z_stance_f,
//   z_stance_f = median z_tm of foot f over its stance samples (5th percentile of z_tm if it has none)
// Time scaling by K (K > 1 slows the trial): sim time t = K (tau - tau_start), tau = trial time, so
//   p(t) = p_tm(tau_start + t / K),   v(t) = v_tm / K,   a(t) = a_tm / K^2,  walking speed / K;
// the GRF is not scaled by K (same body weight at any speed), it is scaled to the user's mass:
//   s = user_mass_kg / subject_mass_kg.
// Stance load on the foot plate (the force the foot puts on it = -GRF), per sample:
//   stance, plate:     L = -s (grf_x, grf_z)
//   stance, no plate:  L = (0, -r W_share),  W_share = m_user g - s grf_z,other if the other foot stands on a
//                      plate, m_user g / 2 if it stands without one, m_user g if it swings; r ramps 0 -> 1 over
//                      weight_share_ramp_trial_s after heel strike and 1 -> 0 before toe-off (not at the trial's
//                      ends), as the sizing load does
//   swing:             L = 0
// Vertical impedance weight (1 - w): w follows the stance flag through a rate limiter of slope
//   1 / stance_blend_trial_s (w = 1 in stance, 0 in swing, linear ramps after each event).
// Swing progress sigma = (j - a + 1/2) / (b - a) over a swing of samples [a, b) (toe-off between a - 1 and a,
// heel strike between b - 1 and b; a swing cut by the trial's start or end is timed as the trial's median
// complete swing, so its blends keep their pace), its rate d sigma / dt = 1 / ((b - a) dt), and the landing excess
// z_rig(b) - ground_z_m (how far above the ground the trial's reference point is at that heel strike; 0 if the
// trial ends in swing); 0 in stance. The virtual user uses them to land on the ground (virtual_user.hpp).
// Swing x plan (per swing, for the virtual user's x reference; virtual_user.hpp). With S(u) = smootherstep,
// u = sigma / beta (S = 1 throughout for a swing cut by the trial's start: no belt to leave):
//   v_m = vx_trial + (1 - S) c, c = -v - vx_trial(toe-off)   leaving the belt at its speed -v, the offset to
//                                                    the trial's own toe-off velocity fading out (0 for a trial
//                                                    that leaves at belt speed: then v_m = vx_trial)
//   a_m = ax_trial - S' du c                         its time derivative (du = d sigma/dt / beta)
//   X_m = integral of v_m from toe-off               (trapezoid), X_m,total to the heel strike
//   g   = S (v_pk - v_m), v_pk = max of vx_trial and v_m over the swing;  W_g = integral of g;  G = running integral / W_g
//   gn = g / W_g, gdn = (dg/dt) / W_g,  landing_x = x_rig at the heel strike (the last sample if cut)
// The user covers the distance D = landing_x - x_to - X_m,total left over (x_to = foot at toe-off) with the
// weight g: x = x_to + X_m + D G, vx = v_m + D gn <= v_pk (|D| <= W_g), ax = a_m + D gdn; x, vx and ax are
// continuous with the no-slip stance at toe-off (S = S' = S'' = 0 there).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace forcebot::mocap {
struct Trial;
}

namespace forcebot::sim {

// One foot of a trial on a uniform time base (the trial's own clock), treadmill frame, rig axes.
struct FootMotion {
  std::vector<double> t_s;
  std::vector<double> x_m, z_m, vx_mps, vz_mps, ax_mps2, az_mps2;
  std::vector<double> grf_x_N, grf_z_N;   // ground on foot, subject's mass
  std::vector<std::uint8_t> grf_valid;    // 1 where a plate covers the foot
  std::vector<std::uint8_t> stance;       // 1 in stance
  std::size_t size() const { return t_s.size(); }
};

struct UserMotion {
  FootMotion foot[2];                     // [0] right, [1] left, same time base
  double subject_mass_kg = 0;
  double walking_speed_mps = 0;           // the trial's walking (belt) speed
  std::string source;                     // where it came from ("subject01_walk1.trc", "synthetic ...")
  bool empty() const { return foot[0].size() == 0 && foot[1].size() == 0; }
};

// Copies the feet (right -> 0, left -> 1), subject mass, walking speed and file name of a loaded trial.
UserMotion UserMotionFromTrial(const mocap::Trial& trial);

// Throws forcebot::InputError naming the first problem ("user motion: foot 1 (left) vz_mps has 99 samples,
// t_s has 100"): both feet the same uniform, increasing time base with >= 2 samples; every vector that
// length; values finite; subject_mass_kg > 0; walking_speed_mps >= 0.
void ValidateUserMotion(const UserMotion& motion);

struct PlacementParams {
  double x_center_m = 0.0;        // workspace.x_center_m
  double ground_z_m = 0.1;        // workspace.ground_z_m
  double time_scale = 1.0;        // K
  double user_mass_kg = 90.0;
  double gravity_mps2 = 9.81;     // for the weight share
  double trial_start_s = 0.0;     // trial time that sim time 0 maps to (clamped into the trial)
  double stance_blend_trial_s = 0.03;
  double weight_share_ramp_trial_s = 0.05;
  double swing_blend_fraction = 0.3;  // beta (virtual_user.hpp), for x_path
  // After the trial the user stands: the last foot set down and the weight shared within this time, each
  // (assumption: about a slow walk's double support, 0.2-0.4 s; speed_estimator.hpp cites the figures).
  double stand_settle_s = 0.3;
};

// One foot placed on the rig, sim time base t_i = i dt_s.
struct PlacedFoot {
  std::vector<double> x_m, z_m, vx_mps, vz_mps, ax_mps2, az_mps2;
  std::vector<double> load_x_N, load_z_N;     // stance load on the foot plate (standing: load_z < 0)
  std::vector<double> z_impedance_weight;     // 1 - w
  std::vector<double> swing_progress;         // 0 .. 1 in swing
  std::vector<double> swing_rate_per_s;       // d progress / dt in swing
  std::vector<double> landing_excess_m;       // trial z above ground at the swing's closing heel strike
  // Swing x plan (above), 0 in stance:
  std::vector<double> swing_xm_m, swing_vm_mps, swing_am_mps2;   // X_m, v_m, a_m
  std::vector<double> swing_g, swing_gn_per_s, swing_gdn_per_s2; // G, gn, gdn
  std::vector<double> swing_wg_m, swing_xm_total_m, landing_x_m, swing_vpk_mps;  // per swing
  std::vector<std::uint8_t> stance;
  std::vector<std::uint8_t> weight_share;     // 1 where the load is the weight share (no plate)
  std::vector<double> x_path_m;               // the planned platform path in x (rig), see above
  std::vector<double> heel_strike_s, toe_off_s;  // sim time of each event inside the trial
  double stance_z_tm_m = 0;                   // z_stance_f
  double z_offset_m = 0;                      // z_off_f
};

struct PlacedMotion {
  double dt_s = 0;              // sample spacing in sim time (K / rate)
  std::size_t n = 0;            // samples per foot
  double duration_s = 0;        // (n - 1) dt_s
  double time_scale = 1;
  double mass_scale = 1;        // s
  double x_offset_m = 0;
  double trial_start_s = 0;
  double walking_speed_mps = 0; // trial speed / K
  double weight_N = 0;          // W = user_mass_kg g (the standing share after the end)
  double stand_settle_s = 0.3;  // T (PlacementParams)
  PlacedFoot foot[2];
};

// Throws forcebot::InputError (ValidateUserMotion, and time_scale > 0, user_mass_kg > 0, ramps >= 0).
PlacedMotion PlaceUserMotion(const UserMotion& motion, const PlacementParams& params);

// The placed reference of one foot at sim time t_s (linear interpolation; stance and weight flags of the
// sample at or before t). Before 0: the first sample; after the end: the last one, held still (v = a = 0), and
// the user has stopped walking and stands (tau = t - duration, T = stand_settle_s):
//   a foot in stance at the end stays in stance (virtual_user.hpp: its reference stops sliding with the belt);
//   a foot in swing at the end is set down where it is over T (virtual_user.hpp) and is in stance from tau = T;
//   the stance load goes, linearly over T, from the last sample's to the standing share (0, -W / n_stance),
//   W = m_user g, n_stance the feet in stance at the end; once the last foot is down, over the next T, to
//   (0, -W / 2) on each foot; the set-down foot's vertical impedance weight fades out over that same T.
// Smootherstep S(u) = 6u^5 - 15u^4 + 10u^3 on u clamped to [0, 1] and its first two derivatives in u.
struct Smoothstep5 {
  double s = 0, ds = 0, dds = 0;
};
Smoothstep5 Smootherstep(double u) noexcept;

struct UserSample {
  double x_m = 0, z_m = 0, vx_mps = 0, vz_mps = 0, ax_mps2 = 0, az_mps2 = 0;
  double load_x_N = 0, load_z_N = 0;
  double z_impedance_weight = 1;
  double swing_progress = 0, swing_rate_per_s = 0, landing_excess_m = 0;
  double swing_xm_m = 0, swing_vm_mps = 0, swing_am_mps2 = 0, swing_g = 0, swing_gn_per_s = 0, swing_gdn_per_s2 = 0;
  double swing_wg_m = 0, swing_xm_total_m = 0, landing_x_m = 0, swing_vpk_mps = 0;
  bool stance = false;
  bool ended = false;
  // The user's walk ends at walk_end_s (the trial's end; +inf: never); standing_s = t - walk_end_s once it has
  // ended (< 0 before), settle_s = the set-down time T. The virtual user reads them (virtual_user.hpp).
  double walk_end_s = std::numeric_limits<double>::infinity();
  double standing_s = -1.0;
  double settle_s = 0.0;
  bool set_down = false;  // in swing at the end: this foot is being set down (standing_s < settle_s)
};
UserSample SampleFoot(const PlacedMotion& motion, int foot, double t_s) noexcept;

}  // namespace forcebot::sim
