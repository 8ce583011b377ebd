// Walking speed (paper section 5.1), vertical compensation (5.2) and travel, run at the control rate (1 kHz).
//
// Speed. Inputs: the x forces measured on the stance platforms force_x_N (rig x, N: the force the user's foot
// puts ON the platform), which feet are in stance, heel strikes. Output: walk_speed_mps (the user's intended
// speed, >= 0, forward) and the stance platforms' x velocity platform_vx_mps = -walk_speed_mps (eq. 9).
//
// Sign, thought through: the sensor reads the force of the foot on the platform, f. The ground reaction force on
// the user is its opposite, f_grf = -f (Newton 3). Pushing off, the foot pushes the platform backward (f_x < 0),
// the ground pushes the user forward (f_grf,x > 0) and the user's speed grows:
//   a_x(k) = f_grf,x(k) / m = -sum_{stance feet i} (f_x,i(k) - b_i) / m          (eq. 7; b_i: force bias)
//
// Vertical compensation. At each heel strike the fore / rear feet's positions give the slope
//   m_k = (z_f - z_r) / (x_f - x_r)                                             (eq. 11)
// and the stance platforms move along it, v_p,z = m_k v_p,x (eq. 10).
//
// Travel (eq. 12-13): d_x(k+1) = d_x(k) + v_p,x(k) T, d_z(k+1) = d_z(k) + v_p,z(k) T integrate the platform
// velocities, which are negative when the user walks forward / climbs. Reported as the user's travel:
//   travel_x_m = -d_x (> 0 forward),  travel_z_m = -d_z (> 0 climbing).
#pragma once

#include <array>
#include <cstdint>

#include "control/core/types.hpp"

namespace forcebot::control {

enum class SpeedMode : std::uint8_t { kFixed = 0, kDynamic = 1 };

// ---------------------------------------------------------------------------------------------------------------
// A user who stops walking (both speed modes). Walking alternates the feet: every double stance ends with a
// toe-off. A double stance that outlasts what walking gives, or ground reaction forces that have taken the user's
// speed away since the last toe-off, mean the user has stopped, and the belt (the stance slide) is brought to rest
// within the deceleration limit and held there until the next toe-off.
//   d(k)    = both feet in stance ? d(k-1) + T : 0                       (time in this double stance)
//   D_ref   = the longest of the user's last kStopHistory double stances that ended in a toe-off (0: none yet)
//   T_stop  = clamp(k_ds D_ref, T_min, T_max)                            (how long means "stopped")
//   dv(k)   = toe-off ? 0 : dv(k-1) + F_grf,x T / m                      (the speed the GRF gave the user since the
//                                                                         last toe-off: the estimator's eq. 7)
//   stopped = d >= T_stop  or  (double stance and dv <= -beta v(k))   (the second latched until the next toe-off;
//             v(k) > 0; only in double stance: a user who stands has both feet down, and a single stance's own
//             braking is the swing's business)
//   v_belt(k) = clamp(stopped ? 0 : v(k), v_belt(k-1) - a T, v_belt(k-1) + a T)   (the first step: unlimited)
// v(k) is the walking speed asked for (the fixed speed, or the dynamic estimate, which is itself set to v_belt so
// it restarts from rest); a = belt_accel_mps2 = the profile's stop deceleration bounds the belt's acceleration in
// every case: the stop, the restart at the fixed speed, and a dynamic estimate that a hard push would swing faster.
// Where the thresholds come from (gait physiology, not the shipped trials):
//  - each of the two double supports of a gait cycle is ~10 % of it at free speed (Perry & Burnfield 2010, Gait
//    Analysis, 2nd ed., ch. 1) and grows as walking slows: ~0.2-0.4 s per double support at 0.2-0.5 m/s (Smith &
//    Lemaire 2018, "Temporal-spatial gait parameter models of very slow walking", Gait & Posture 61:125-129; Wu et
//    al. 2019, "Mechanics of very slow human walking", Sci. Rep. 9:18079). T_min = 0.5 s lies above that range;
//  - a walker slower still has longer double supports: the user's own (k_ds = 2 times the longest of the last
//    two) takes over, a margin far beyond the step-to-step variability of slow walking (stride-time CoV of a few
//    per cent at 40 % of the preferred speed: Beauchet et al. 2009, J. NeuroEng. Rehabil. 6:32);
//  - T_max = 1.0 s bounds how far the belt may carry a user who stands: v T_max (0.5 m at the 0.5 m/s cap, the
//    standstill time of the bias re-zero below).
//  - beta = 0.5: walking with the belt, the body's forward speed dips within a step only by the braking impulse,
//    a peak of ~0.1-0.2 body weight over ~0.1 s of the cycle at free speed (Winter 1991, The Biomechanics and
//    Motor Control of Human Gait, 2nd ed., ch. 4), about 0.15 m/s, and less when slower; a user who resists the belt
//    (stands while it runs) loses its whole speed. Half the belt speed lies far outside the walking dip.
constexpr int kStopHistory = 2;

struct UserStopParams {
  bool enabled = true;
  double min_double_stance_s = 0.5;   // T_min
  double max_double_stance_s = 1.0;   // T_max
  double own_double_stance_factor = 2.0;  // k_ds
  double speed_loss_fraction = 0.5;   // beta (0: off)
  double belt_accel_mps2 = 5.0;       // a (ParamsFromProfile: safety.stop_decel_mps2)
};

struct UserStopState {
  double double_stance_s = 0.0;                     // d
  std::array<double, kStopHistory> recent_s{};      // the last double stances that ended in a toe-off (0: none)
  int recent_next = 0;
  double speed_change_mps = 0.0;    // dv
  bool lost_speed = false;          // dv <= -beta v was seen since the last toe-off
  bool stopped = false;
  double belt_mps = 0.0;            // v_belt(k-1)
  bool has_belt = false;            // false: the first step after a reset (unlimited)
};

struct UserStopOutput {
  double belt_speed_mps = 0.0;  // v_belt
  double threshold_s = 0.0;     // T_stop in use
  bool stopped = false;
  bool limiting = false;        // the belt is below the asked speed (stopping, stopped or restarting)
};

// T_stop = clamp(k_ds D_ref, T_min, T_max) for this state.
double StopThreshold(const UserStopParams& p, const UserStopState& s) noexcept;

struct UserStopInput {
  bool double_stance = false;  // both feet in stance
  bool toe_off = false;        // some foot left the ground this step
  double grf_x_N = 0.0;        // F_grf,x: the ground reaction on the user, rig x, from the stance feet
  double user_mass_kg = 70.0;  // m
  double speed_mps = 0.0;      // v(k) >= 0, the speed asked for
};

UserStopOutput Step(const UserStopParams& p, UserStopState& s, const UserStopInput& in, double dt_s) noexcept;

inline const char* SpeedModeName(SpeedMode m) noexcept { return m == SpeedMode::kFixed ? "fixed" : "dynamic"; }

struct SpeedEstimatorParams {
  SpeedMode mode = SpeedMode::kFixed;
  double fixed_speed_mps = 0.4;
  double max_speed_mps = 0.5;        // the estimate stays in [0, max] (the rig walks forward only)
  double user_mass_kg = 70.0;        // lumped mass m
  double force_deadband_N = 5.0;     // soft deadband on the summed GRF: |F| <= db gives 0, beyond it F -/+ db
  double leak_per_s = 0.0;           // no push (inside the deadband): v decays as e^(-leak T) per step
  // Standing still: both feet in stance, unbroken, for standstill_time_s (walking double stance lasts 0.1-0.3 s;
  // the test is on the gait, not on v, which a bias may already have pushed up). Then the force bias b_i is
  // re-zeroed (first-order filter toward f_x,i, time constant bias_time_constant_s, only for residuals
  // |f_x,i - b_i| < bias_max_residual_N) and v leaks toward 0 at standstill_leak_per_s.
  double standstill_time_s = 1.0;
  double bias_time_constant_s = 0.5;
  double bias_max_residual_N = 20.0;
  double standstill_leak_per_s = 2.0;
  // Optional position term (0: off, the paper's pure force method): at each heel strike
  //   v += k_hs (x_mid - x_ref),  x_mid = (x_fore + x_rear) / 2,
  // the feet's midpoint being about under the user's centre of mass at heel strike: a user who drifts forward
  // in the rig (belt too slow) speeds it up.
  double heel_strike_position_gain_per_s = 0.0;
  double x_reference_m = 0.0;
  UserStopParams stop;  // the user who stops (above), both modes
};

struct SpeedEstimatorState {
  double v_est_mps = 0.0;
  PerFoot<double> bias_x_N{};
  double standstill_s = 0.0;  // how long the standing condition has held
  bool standing = false;
  UserStopState stop;
};

struct SpeedEstimatorInput {
  PerFoot<double> force_x_N{};  // measured on each platform, rig x
  PerFoot<bool> stance{};
  bool heel_strike = false;   // some foot struck this step
  bool toe_off = false;       // some foot left the ground this step (the user-stop law)
  double feet_mid_x_m = 0.0;  // (x_fore + x_rear) / 2 at that heel strike
  bool enabled = true;        // false (the supervisor is not active): the estimate is reset to 0
};

struct SpeedEstimatorOutput {
  double walk_speed_mps = 0.0;   // the user's speed, >= 0 forward
  double platform_vx_mps = 0.0;  // stance platforms' x velocity, = -walk_speed_mps
  double grf_x_N = 0.0;          // f_grf,x after bias removal, before the deadband
  double accel_mps2 = 0.0;
  bool standing = false;
  bool user_stopped = false;     // a double stance past the stop threshold: the belt brakes to rest and holds
  bool belt_limited = false;     // the stop law holds the belt below the speed asked (stopping or restarting)
};

void ResetSpeed(SpeedEstimatorState& s) noexcept;

// fixed:   v = clamp(v_fixed, 0, v_max)
// dynamic: F = -sum_stance (f_x,i - b_i);  F_db = sign(F) max(|F| - db, 0);  a = F_db / m
//          v(k+1) = v(k) + a T;   if F_db = 0: v *= e^(-leak T);   if standing: v *= e^(-leak_s T)
//          at a heel strike: v += k_hs (x_mid - x_ref);   v = clamp(v, 0, v_max)
//          standing: b_i += (f_x,i - b_i) T / tau_b   for |f_x,i - b_i| < F_res
// then, both modes: v = v_belt of the user-stop law (dynamic: v_est := v, the integrator restarts from the belt)
SpeedEstimatorOutput Step(const SpeedEstimatorParams& p, SpeedEstimatorState& s, const SpeedEstimatorInput& in,
                          double dt_s) noexcept;

// ---------------------------------------------------------------------------------------------------------------
enum class VerticalCompensation : std::uint8_t {
  kOff = 0,           // stance slides flat (flat and uneven terrain: the paper's uneven case has none)
  kEstimated = 1,     // m_k from the feet at each heel strike (the paper's method, works without terrain knowledge)
  kTerrainSlope = 2,  // the known slope of the terrain
};

struct SlopeParams {
  VerticalCompensation mode = VerticalCompensation::kOff;
  double terrain_slope = 0.0;          // used by kTerrainSlope
  double min_foot_separation_m = 0.1;  // |x_f - x_r| below this: m_k is not updated (keeps the last one)
  double max_abs_slope = 1.0;          // |m_k| clamp (45 degrees)
};

struct SlopeState {
  double slope = 0.0;  // m_k in use
  int updates = 0;     // heel strikes that updated m_k
};

struct SlopeInput {
  bool heel_strike = false;
  double x_fore_m = 0.0, z_fore_m = 0.0;  // the fore foot (larger x), rig
  double x_rear_m = 0.0, z_rear_m = 0.0;
};

struct SlopeOutput {
  double slope = 0.0;  // m used for the stance slide: v_p,z = m v_p,x
  bool updated = false;
};

// kEstimated, at a heel strike with |x_f - x_r| >= min sep:  m_k = clamp((z_f - z_r) / (x_f - x_r), -M, M)
SlopeOutput Step(const SlopeParams& p, SlopeState& s, const SlopeInput& in) noexcept;

// ---------------------------------------------------------------------------------------------------------------
struct TravelState {
  double d_x_m = 0.0;  // the paper's d_x: integral of the platform x velocity (negative walking forward)
  double d_z_m = 0.0;
};

struct TravelOutput {
  double travel_x_m = 0.0;  // the user's travel, = -d_x (> 0 forward)
  double travel_z_m = 0.0;  // = -d_z (> 0 climbing)
};

// d_x(k+1) = d_x(k) + v_p,x(k) T;   d_z(k+1) = d_z(k) + v_p,z(k) T
TravelOutput Step(TravelState& s, double platform_vx_mps, double platform_vz_mps, double dt_s) noexcept;

}  // namespace forcebot::control
