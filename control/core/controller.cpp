// The combined 1 kHz control step for both feet and its parameter mapping. See controller.hpp.
#include "control/core/controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "control/common/input_error.hpp"

namespace forcebot::control {

ControllerState MakeState(const ControllerParams& p, double t0_s) noexcept {
  ControllerState s;
  ResetPair(s.gait, p.gait.initial_phase, t0_s);
  for (auto& w : s.walking) {
    w = WalkingFootState{};
    w.z_ref_m = p.terrain.ground_z_m;
  }
  ResetSupervisor(s.supervisor);
  s.t_prev_s = t0_s;
  s.has_prev = false;
  return s;
}

namespace {

double Finite(double v) noexcept { return std::isfinite(v) ? v : 0.0; }

// Where the next landing's virtual ground is, for a foot at x: the VR height if given, else the terrain (whose
// slope lives in the world: it needs the travel so far).
double NextGround(const ControllerParams& p, const ControllerState& s, double next_step_height_m, double x_m) noexcept {
  if (std::isfinite(next_step_height_m)) return p.terrain.ground_z_m + next_step_height_m;
  return GroundZ(p.terrain, s.step_index, x_m, -s.travel.d_x_m, -s.travel.d_z_m);
}

double BrakeSpeed(double a_mps2, double d_m) noexcept { return d_m > 0.0 ? std::sqrt(2.0 * a_mps2 * d_m) : 0.0; }

}  // namespace

ControllerOutput Step(const ControllerParams& p, ControllerState& s, const ControllerInput& in) noexcept {
  ControllerOutput out;
  // The laws get a sane period even when time misbehaves (the supervisor faults on it).
  double dt_s = s.has_prev ? in.t_s - s.t_prev_s : p.period_s;
  if (!std::isfinite(dt_s) || dt_s < 0.0) dt_s = 0.0;
  dt_s = std::min(dt_s, 10.0 * p.period_s);
  if (std::isfinite(in.t_s)) {
    s.t_prev_s = in.t_s;
    s.has_prev = true;
  }
  out.dt_s = dt_s;
  const bool active = s.supervisor.mode == SupervisorMode::kActive;

  // Measurements as the laws see them: non-finite values read as 0 (the supervisor faults on them).
  PerFoot<FootMeasurement> m{};
  for (Foot k : kFeet) {
    const FootMeasurement& r = in.foot[k];
    FootMeasurement& c = m[k];
    c = r;
    c.force_x_N = Finite(r.force_x_N);
    c.force_z_N = Finite(r.force_z_N);
    c.x_m = Finite(r.x_m);
    c.z_m = Finite(r.z_m);
    c.vx_mps = Finite(r.vx_mps);
    c.vz_mps = Finite(r.vz_mps);
  }

  // 1. Gait phase. The ground a foot is judged against: stance, its virtual ground; swing, where it would land.
  GaitPairInput gin;
  for (Foot k : kFeet) {
    GaitFootInput& g = gin.foot[k];
    g.force_z_N = m[k].force_z_N;
    g.z_m = m[k].z_m;
    g.x_m = m[k].x_m;
    g.t_s = in.t_s;
    g.ground_z_m = s.gait.foot[k].phase == Phase::kStance ? s.walking[k].z_ref_m
                                                          : NextGround(p, s, in.next_step_height_m, m[k].x_m);
  }
  const GaitPairOutput gait = Step(p.gait, s.gait, gin, dt_s);
  out.support = gait.support;

  // 2. Heel strikes: the landing ground of step k (k counts heel strikes of both feet), and the slope from the
  //    fore / rear feet (each at its virtual ground: the striking foot where it landed, a stance foot its z_ref).
  PerFoot<double> landing_z{};
  PerFoot<double> foot_z{};
  bool any_strike = false;
  for (Foot k : kFeet) {
    foot_z[k] = gait.foot[k].phase == Phase::kStance ? s.walking[k].z_ref_m : m[k].z_m;
    if (gait.foot[k].heel_strike) {
      landing_z[k] = NextGround(p, s, in.next_step_height_m, m[k].x_m);
      foot_z[k] = landing_z[k];
      ++s.step_index;
      any_strike = true;
    }
  }
  const Foot fore = gait.fore_foot;
  const Foot rear = OtherFoot(fore);
  SlopeInput slope_in;
  slope_in.heel_strike = any_strike;
  slope_in.x_fore_m = m[fore].x_m;
  slope_in.z_fore_m = foot_z[fore];
  slope_in.x_rear_m = m[rear].x_m;
  slope_in.z_rear_m = foot_z[rear];
  const SlopeOutput slope = Step(p.slope, s.slope, slope_in);
  out.slope = slope.slope;

  // 3. Walking speed (only while active; otherwise reset to 0), limited by the supervisor.
  SpeedEstimatorInput spin;
  for (Foot k : kFeet) {
    spin.force_x_N[k] = m[k].force_x_N;
    spin.stance[k] = gait.foot[k].phase == Phase::kStance;
    spin.toe_off = spin.toe_off || gait.foot[k].toe_off;
  }
  spin.heel_strike = any_strike;
  spin.feet_mid_x_m = 0.5 * (slope_in.x_fore_m + slope_in.x_rear_m);
  spin.enabled = active;
  const SpeedEstimatorOutput speed = Step(p.speed, s.speed, spin, dt_s);
  out.standing = speed.standing;
  out.user_stopped = speed.user_stopped;
  const double walk_speed_mps = LimitWalkSpeed(p.supervisor, speed.walk_speed_mps);
  // One belt for every stance foot, braked by the stance foot nearest the rear soft limit, so feet sharing the
  // weight never slide apart:  v_b = max(-v_walk, max_{stance i} -sqrt(2 a_b (x_i - x_min)))
  double belt_vx_mps = -walk_speed_mps;
  for (Foot k : kFeet) {
    if (gait.foot[k].phase != Phase::kStance) continue;
    belt_vx_mps = std::max(belt_vx_mps, -BrakeSpeed(p.walking.brake_decel_mps2, m[k].x_m - p.walking.soft_limits.x_min_m));
  }

  // 4. Walking algorithm per foot: both stance feet get the same belt velocity (double stance shares it).
  SupervisorInput sup;
  sup.t_s = in.t_s;
  sup.estop_heartbeat_t_s = in.estop_heartbeat_t_s;
  sup.estop_pressed = in.estop_pressed;
  sup.io = in.io;
  sup.vr_heartbeat_t_s = in.vr_heartbeat_t_s;
  sup.activate_request = in.activate_request;
  sup.reset_request = in.reset_request;
  sup.stop_request = in.stop_request;
  sup.jog_request = in.jog_request;
  sup.jog_axis = in.jog_axis;
  sup.jog_v_mps = in.jog_v_mps;
  for (Foot k : kFeet) {
    const GaitFootOutput& g = gait.foot[k];
    WalkingFootInput w;
    w.phase = g.phase;
    w.heel_strike = g.heel_strike;
    w.toe_off = g.toe_off;
    w.force_x_N = m[k].force_x_N;
    w.force_z_N = m[k].force_z_N;
    w.x_m = m[k].x_m;
    w.z_m = m[k].z_m;
    w.vx_mps = m[k].vx_mps;
    w.vz_mps = m[k].vz_mps;
    w.stance_vx_mps = belt_vx_mps;
    w.stance_slope = slope.slope;
    w.ground_z_m = g.heel_strike ? landing_z[k] : NextGround(p, s, in.next_step_height_m, m[k].x_m);
    const WalkingFootOutput wo = Step(p.walking, s.walking[k], w, dt_s);
    FootOutput& fo = out.foot[k];
    fo.vx_request_mps = wo.vx_cmd_mps;
    fo.vz_request_mps = wo.vz_cmd_mps;
    fo.phase = g.phase;
    fo.heel_strike = g.heel_strike;
    fo.toe_off = g.toe_off;
    fo.event_t_s = g.event_t_s;
    fo.onset_t_s = g.onset_t_s;
    fo.time_in_phase_s = g.time_in_phase_s;
    fo.ground_z_m = g.phase == Phase::kStance ? wo.z_ref_m : w.ground_z_m;

    const FootMeasurement& r = in.foot[k];  // the supervisor sees the raw measurements
    SupervisorAxisInput& ax = sup.axis[k][Axis::kX];
    ax.v_request_mps = wo.vx_cmd_mps;
    ax.x_m = r.x_m;
    ax.v_mps = r.vx_mps;
    ax.limit_min = r.limit_x_min;
    ax.limit_max = r.limit_x_max;
    ax.drive = r.drive_health[Axis::kX];
    SupervisorAxisInput& az = sup.axis[k][Axis::kZ];
    az.v_request_mps = wo.vz_cmd_mps;
    az.x_m = r.z_m;
    az.v_mps = r.vz_mps;
    az.limit_min = r.limit_z_min;
    az.limit_max = r.limit_z_max;
    az.drive = r.drive_health[Axis::kZ];
    sup.sensor[k].force_x_N = r.force_x_N;
    sup.sensor[k].force_z_N = r.force_z_N;
    sup.sensor[k].t_s = r.sensor_t_s;
    sup.sensor[k].health = r.sensor_health;
  }

  // 5. The supervisor has the last word; what went out is fed back to the walking states (no wind-up).
  const SupervisorOutput so = Step(p.supervisor, s.supervisor, sup);
  for (Foot k : kFeet) {
    FootOutput& fo = out.foot[k];
    fo.vx_cmd_mps = so.v_cmd_mps[k][Axis::kX];
    fo.vz_cmd_mps = so.v_cmd_mps[k][Axis::kZ];
    AcceptCommand(s.walking[k], fo.vx_cmd_mps, fo.vz_cmd_mps);
  }

  // 6. Travel (eqs 12-13) from the stance slide while active: v_p,x = the belt (-v_walk unless braked at the
  //    rear limit), v_p,z = m_k v_p,x.
  const bool moving = so.mode == SupervisorMode::kActive;
  const double vpx = moving ? belt_vx_mps : 0.0;
  const TravelOutput travel = Step(s.travel, vpx, slope.slope * vpx, dt_s);
  out.walk_speed_mps = moving ? walk_speed_mps : 0.0;
  out.platform_vx_mps = vpx;
  out.travel_x_m = travel.travel_x_m;
  out.travel_z_m = travel.travel_z_m;
  out.fault = so.fault;
  out.stop_cause = so.stop_cause;
  out.cause_name = so.cause_name;
  out.warning = so.warning;
  out.mode = so.mode;
  out.present_mask = so.present_mask;
  out.latched_mask = so.latched_mask;
  out.step_index = s.step_index;
  return out;
}

namespace {

Discretisation ParseDiscretisation(const std::string& v, const char* key) {
  if (v == "zoh") return Discretisation::kZoh;
  if (v == "backward_euler") return Discretisation::kBackwardEuler;
  if (v == "forward_euler") return Discretisation::kForwardEuler;
  throw InputError(std::string("rig profile: ") + key + ": unknown discretisation \"" + v +
                   "\" (expected zoh, backward_euler or forward_euler)");
}

AdmittanceParams MapAdmittance(const profile::Axis& a, const char* key) {
  AdmittanceParams p;
  p.mass_kg = a.admittance.mass_kg;
  p.damping_Ns_per_m = a.admittance.damping_Ns_per_m;
  p.transition_mass_kg = a.admittance.transition_mass_kg;
  p.transition_damping_Ns_per_m = a.admittance.transition_damping_Ns_per_m;
  p.transition_window_s = a.admittance.transition_window_s;
  p.discretisation = ParseDiscretisation(a.admittance.discretisation, key);
  p.max_accel_mps2 = a.limits.max_accel_mps2;
  return p;
}

AxisLimits MapLimits(const profile::Limits& l) {
  AxisLimits a;
  a.hard_min_m = l.min_m;
  a.hard_max_m = l.max_m;
  a.soft_min_m = l.min_m + l.soft_margin_m;
  a.soft_max_m = l.max_m - l.soft_margin_m;
  a.max_speed_mps = l.max_speed_mps;
  return a;
}

}  // namespace

ControllerParams ParamsFromProfile(const profile::RigProfile& prof) {
  ControllerParams p;
  p.period_s = prof.control.period_s;
  const profile::Safety& safety = prof.safety;

  // Gait.
  p.gait.swing_lift_force_N = prof.walking.swing_lift_force_N;
  p.gait.stance_load_force_N = prof.walking.stance_load_force_N;
  p.gait.debounce_s = prof.walking.debounce_s;
  p.gait.ground_contact_tolerance_m = prof.walking.ground_contact_tolerance_m;
  p.gait.ground_hysteresis_m = prof.walking.ground_contact_tolerance_m;
  p.gait.toe_off_unload_force_N = prof.walking.toe_off_unload_force_N;
  p.walking.swing_feedforward_gain = prof.walking.swing_feedforward_gain;
  p.walking.assist.enabled = prof.walking.push_off_assist_window_s > 0;
  p.walking.assist.vx_mps = prof.walking.push_off_assist_vx_mps;
  p.walking.assist.vz_mps = prof.walking.push_off_assist_vz_mps;
  if (p.walking.assist.enabled) p.walking.assist.window_s = prof.walking.push_off_assist_window_s;

  // Walking.
  p.walking.admittance_x = MapAdmittance(prof.x, "axes.x.admittance.discretisation");
  p.walking.admittance_z = MapAdmittance(prof.z, "axes.z.admittance.discretisation");
  const AxisLimits lx = MapLimits(prof.x.limits);
  const AxisLimits lz = MapLimits(prof.z.limits);
  p.walking.soft_limits = WorkspaceBox{lx.soft_min_m, lx.soft_max_m, lz.soft_min_m, lz.soft_max_m};
  p.walking.brake_decel_mps2 = safety.stop_decel_mps2;
  p.walking.landing_decel_mps2 = prof.z.limits.max_accel_mps2;
  p.walking.command_accel_x_mps2 = prof.x.limits.max_accel_mps2;
  p.walking.command_accel_z_mps2 = prof.z.limits.max_accel_mps2;

  // Speed.
  if (prof.walking.speed_mode == "fixed") {
    p.speed.mode = SpeedMode::kFixed;
  } else if (prof.walking.speed_mode == "dynamic") {
    p.speed.mode = SpeedMode::kDynamic;
  } else {
    throw InputError("rig profile: walking.speed_mode: unknown mode \"" + prof.walking.speed_mode +
                     "\" (expected fixed or dynamic)");
  }
  p.speed.fixed_speed_mps = prof.walking.speed_mps;
  p.speed.max_speed_mps = std::min(prof.walking.max_speed_mps, safety.max_walking_speed_mps);
  p.speed.user_mass_kg = prof.walking.user_mass_kg;
  p.speed.force_deadband_N = prof.walking.speed_bias_deadband_N;
  p.speed.leak_per_s = prof.walking.speed_leak_per_s;
  p.speed.x_reference_m = prof.workspace.x_center_m;
  p.speed.stop.belt_accel_mps2 = safety.stop_decel_mps2;  // a user who stops: the belt within the stop deceleration

  // Supervisor.
  SupervisorParams& sp = p.supervisor;
  sp.max_actuator_speed_mps = safety.max_actuator_speed_mps;
  sp.max_walking_speed_mps = safety.max_walking_speed_mps;
  sp.stop_decel_mps2 = safety.stop_decel_mps2;
  sp.estop_heartbeat_period_s = safety.estop_heartbeat_period_s;
  sp.estop_missed_periods = safety.estop_missed_periods;
  sp.sensor_timeout_s = safety.sensor_timeout_s;
  sp.sensor_max_force_N = safety.sensor_max_force_N;
  sp.command_timeout_s = safety.command_timeout_s;
  sp.vr_heartbeat_timeout_s = safety.vr_heartbeat_timeout_s;
  for (Foot f : kFeet) {
    sp.axis[f][Axis::kX] = lx;
    sp.axis[f][Axis::kZ] = lz;
  }

  // Terrain: flat at the profile's ground.
  p.terrain = Terrain{};
  p.terrain.ground_z_m = prof.workspace.ground_z_m;
  p.terrain.x_center_m = prof.workspace.x_center_m;
  UseFlatTerrain(p);
  return p;
}

void UseFlatTerrain(ControllerParams& p) noexcept {
  p.terrain.kind = TerrainKind::kFlat;
  p.terrain.slope = 0.0;
  p.slope.mode = VerticalCompensation::kOff;
  p.slope.terrain_slope = 0.0;
}

void UseSlopeTerrain(ControllerParams& p, double slope_deg) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  p.terrain.kind = TerrainKind::kSlope;
  p.terrain.slope = std::tan(slope_deg * kPi / 180.0);
  p.slope.mode = VerticalCompensation::kEstimated;
  p.slope.terrain_slope = p.terrain.slope;
}

void UseUnevenTerrain(ControllerParams& p, const double* heights_m, int count, bool repeat) {
  if (count < 0 || count > kMaxTerrainSteps) {
    throw InputError("uneven terrain: " + std::to_string(count) + " step heights, at most " +
                     std::to_string(kMaxTerrainSteps) + " fit the controller's table");
  }
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(heights_m[i])) {
      throw InputError("uneven terrain: step " + std::to_string(i) + " height is not a finite number");
    }
    p.terrain.step_height_m[static_cast<std::size_t>(i)] = heights_m[i];
  }
  p.terrain.kind = TerrainKind::kUneven;
  p.terrain.step_count = count;
  p.terrain.repeat = repeat;
  p.terrain.slope = 0.0;
  p.slope.mode = VerticalCompensation::kOff;
  p.slope.terrain_slope = 0.0;
}

}  // namespace forcebot::control
