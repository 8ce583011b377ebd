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
};

struct SpeedEstimatorState {
  double v_est_mps = 0.0;
  PerFoot<double> bias_x_N{};
  double standstill_s = 0.0;  // how long the standing condition has held
  bool standing = false;
};

struct SpeedEstimatorInput {
  PerFoot<double> force_x_N{};  // measured on each platform, rig x
  PerFoot<bool> stance{};
  bool heel_strike = false;   // some foot struck this step
  double feet_mid_x_m = 0.0;  // (x_fore + x_rear) / 2 at that heel strike
  bool enabled = true;        // false (the supervisor is not active): the estimate is reset to 0
};

struct SpeedEstimatorOutput {
  double walk_speed_mps = 0.0;   // the user's speed, >= 0 forward
  double platform_vx_mps = 0.0;  // stance platforms' x velocity, = -walk_speed_mps
  double grf_x_N = 0.0;          // f_grf,x after bias removal, before the deadband
  double accel_mps2 = 0.0;
  bool standing = false;
};

void ResetSpeed(SpeedEstimatorState& s) noexcept;

// fixed:   v = clamp(v_fixed, 0, v_max)
// dynamic: F = -sum_stance (f_x,i - b_i);  F_db = sign(F) max(|F| - db, 0);  a = F_db / m
//          v(k+1) = v(k) + a T;   if F_db = 0: v *= e^(-leak T);   if standing: v *= e^(-leak_s T)
//          at a heel strike: v += k_hs (x_mid - x_ref);   v = clamp(v, 0, v_max)
//          standing: b_i += (f_x,i - b_i) T / tau_b   for |f_x,i - b_i| < F_res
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
