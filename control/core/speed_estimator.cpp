// Walking speed, vertical compensation and travel, 1 kHz. See speed_estimator.hpp for inputs, outputs, signs.
#include "control/core/speed_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace forcebot::control {

double StopThreshold(const UserStopParams& p, const UserStopState& s) noexcept {
  double d_ref_s = 0.0;
  for (double d : s.recent_s) d_ref_s = std::max(d_ref_s, d);
  return std::clamp(p.own_double_stance_factor * d_ref_s, p.min_double_stance_s, p.max_double_stance_s);
}

UserStopOutput Step(const UserStopParams& p, UserStopState& s, const UserStopInput& in, double dt_s) noexcept {
  UserStopOutput out;
  const double speed_mps = in.speed_mps;
  out.threshold_s = StopThreshold(p, s);
  if (!p.enabled) {
    out.belt_speed_mps = speed_mps;
    return out;
  }
  // dv = the speed the GRF gave the user since the last toe-off; losing beta v of it latches until a toe-off.
  if (in.toe_off) {
    s.speed_change_mps = 0.0;
    s.lost_speed = false;
  } else if (in.user_mass_kg > 0.0 && std::isfinite(in.grf_x_N)) {
    s.speed_change_mps += in.grf_x_N * dt_s / in.user_mass_kg;
  }
  if (in.double_stance && p.speed_loss_fraction > 0.0 && speed_mps > 0.0 &&
      s.speed_change_mps <= -p.speed_loss_fraction * speed_mps)
    s.lost_speed = true;
  if (in.double_stance) {
    s.double_stance_s += dt_s;
  } else {
    // The double stance ended in a toe-off: a walking one joins the history (a stop does not).
    if (s.double_stance_s > 0.0 && !s.stopped) {
      s.recent_s[static_cast<std::size_t>(s.recent_next)] = s.double_stance_s;
      s.recent_next = (s.recent_next + 1) % kStopHistory;
    }
    s.double_stance_s = 0.0;
  }
  s.stopped = (in.double_stance && s.double_stance_s >= out.threshold_s) || s.lost_speed;
  // v_belt(k) = clamp(stopped ? 0 : v, v_belt(k-1) - a T, v_belt(k-1) + a T)
  const double target_mps = s.stopped ? 0.0 : speed_mps;
  const double dv = p.belt_accel_mps2 * dt_s;
  s.belt_mps = s.has_belt ? std::clamp(target_mps, s.belt_mps - dv, s.belt_mps + dv) : target_mps;
  s.has_belt = true;
  out.belt_speed_mps = s.belt_mps;
  out.stopped = s.stopped;
  out.limiting = s.belt_mps < speed_mps;
  return out;
}

void ResetSpeed(SpeedEstimatorState& s) noexcept {
  s.v_est_mps = 0.0;
  s.standstill_s = 0.0;
  s.standing = false;
  s.stop = UserStopState{};
  // The bias is a property of the sensors, not of the walk: it is kept.
}

SpeedEstimatorOutput Step(const SpeedEstimatorParams& p, SpeedEstimatorState& s, const SpeedEstimatorInput& in,
                          double dt_s) noexcept {
  SpeedEstimatorOutput out;
  if (!in.enabled) {
    ResetSpeed(s);
    return out;
  }
  if (p.mode == SpeedMode::kFixed) {
    s.v_est_mps = std::clamp(p.fixed_speed_mps, 0.0, p.max_speed_mps);
    s.standing = false;
    s.standstill_s = 0.0;
  } else {
    // F = -sum_stance (f_x,i - b_i): the ground reaction force on the user, rig x.
    double f_grf_N = 0.0;
    for (Foot f : kFeet) {
      if (in.stance[f]) f_grf_N -= in.force_x_N[f] - s.bias_x_N[f];
    }
    out.grf_x_N = f_grf_N;
    // Soft deadband: F_db = sign(F) max(|F| - db, 0).
    const double mag = std::fabs(f_grf_N) - p.force_deadband_N;
    const double f_db_N = mag > 0.0 ? std::copysign(mag, f_grf_N) : 0.0;
    out.accel_mps2 = f_db_N / p.user_mass_kg;
    s.v_est_mps += out.accel_mps2 * dt_s;
    if (f_db_N == 0.0 && p.leak_per_s > 0.0) s.v_est_mps *= std::exp(-p.leak_per_s * dt_s);

    // Standing still: double stance, unbroken, for standstill_time_s.
    const bool still_now = in.stance[Foot::kRight] && in.stance[Foot::kLeft];
    s.standstill_s = still_now ? s.standstill_s + dt_s : 0.0;
    s.standing = still_now && s.standstill_s >= p.standstill_time_s;
    if (s.standing) {
      // Re-zero the bias: b_i += (f_x,i - b_i) T / tau_b for small residuals.
      const double k = p.bias_time_constant_s > 0.0 ? std::min(1.0, dt_s / p.bias_time_constant_s) : 1.0;
      for (Foot f : kFeet) {
        const double r = in.force_x_N[f] - s.bias_x_N[f];
        if (std::fabs(r) < p.bias_max_residual_N) s.bias_x_N[f] += k * r;
      }
      if (p.standstill_leak_per_s > 0.0) s.v_est_mps *= std::exp(-p.standstill_leak_per_s * dt_s);
    }
    if (in.heel_strike && p.heel_strike_position_gain_per_s != 0.0) {
      s.v_est_mps += p.heel_strike_position_gain_per_s * (in.feet_mid_x_m - p.x_reference_m);
    }
    s.v_est_mps = std::clamp(s.v_est_mps, 0.0, p.max_speed_mps);
    if (!std::isfinite(s.v_est_mps)) s.v_est_mps = 0.0;
  }
  // The user who stops: the belt brakes to rest (dynamic: the estimate with it, so it restarts from rest).
  UserStopInput stop_in;
  stop_in.double_stance = in.stance[Foot::kRight] && in.stance[Foot::kLeft];
  stop_in.toe_off = in.toe_off;
  for (Foot f : kFeet)
    if (in.stance[f]) stop_in.grf_x_N -= in.force_x_N[f] - s.bias_x_N[f];
  stop_in.user_mass_kg = p.user_mass_kg;
  stop_in.speed_mps = s.v_est_mps;
  const UserStopOutput stop = Step(p.stop, s.stop, stop_in, dt_s);
  if (p.mode == SpeedMode::kDynamic) s.v_est_mps = stop.belt_speed_mps;
  out.user_stopped = stop.stopped;
  out.belt_limited = stop.limiting;
  out.standing = s.standing;
  out.walk_speed_mps = stop.belt_speed_mps;
  out.platform_vx_mps = -stop.belt_speed_mps;
  return out;
}

SlopeOutput Step(const SlopeParams& p, SlopeState& s, const SlopeInput& in) noexcept {
  SlopeOutput out;
  switch (p.mode) {
    case VerticalCompensation::kOff:
      s.slope = 0.0;
      break;
    case VerticalCompensation::kTerrainSlope:
      s.slope = p.terrain_slope;
      break;
    case VerticalCompensation::kEstimated:
      if (in.heel_strike) {
        const double dx = in.x_fore_m - in.x_rear_m;
        const double dz = in.z_fore_m - in.z_rear_m;
        if (std::fabs(dx) >= p.min_foot_separation_m && std::isfinite(dz)) {
          s.slope = std::clamp(dz / dx, -p.max_abs_slope, p.max_abs_slope);
          ++s.updates;
          out.updated = true;
        }
      }
      break;
  }
  out.slope = s.slope;
  return out;
}

TravelOutput Step(TravelState& s, double platform_vx_mps, double platform_vz_mps, double dt_s) noexcept {
  s.d_x_m += platform_vx_mps * dt_s;
  s.d_z_m += platform_vz_mps * dt_s;
  return TravelOutput{-s.d_x_m, -s.d_z_m};
}

}  // namespace forcebot::control
