// Safety supervisor, 1 kHz. See supervisor.hpp for the rules, inputs, outputs and units.
#include "control/core/supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace forcebot::control {

const char* FaultName(FaultCode code) noexcept {
  switch (code) {
    case FaultCode::kNone: return "none";
    case FaultCode::kEstopPressed: return "estop_pressed";
    case FaultCode::kEstopHeartbeatLost: return "estop_heartbeat_lost";
    case FaultCode::kLimitSwitch: return "limit_switch";
    case FaultCode::kOverspeed: return "overspeed";
    case FaultCode::kSensorStale: return "sensor_stale";
    case FaultCode::kSensorInvalid: return "sensor_invalid";
    case FaultCode::kSensorOutOfRange: return "sensor_out_of_range";
    case FaultCode::kDriveFault: return "drive_fault";
    case FaultCode::kCommandTimeout: return "command_timeout";
    case FaultCode::kOutOfWorkspace: return "out_of_workspace";
    case FaultCode::kMeasurementInvalid: return "measurement_invalid";
    case FaultCode::kCommandInvalid: return "command_invalid";
    case FaultCode::kBadTime: return "bad_time";
    case FaultCode::kIoFault: return "io_fault";
    case FaultCode::kSensorFault: return "sensor_fault";
    case FaultCode::kVrLinkLost: return "vr_link_lost";
  }
  return "unknown";
}

const char* StopCauseName(StopCause c) noexcept {
  switch (c) {
    case StopCause::kNone: return "none";
    case StopCause::kOperator: return "operator";
    case StopCause::kSignal: return "signal";
    case StopCause::kEndOfRun: return "end_of_run";
    case StopCause::kVr: return "vr";
    case StopCause::kFault: return "fault";
  }
  return "unknown";
}

FaultCode FirstFault(FaultMask mask) noexcept {
  for (int c = 1; c < kNumFaultCodes; ++c) {
    if (mask & (1u << static_cast<unsigned>(c))) return static_cast<FaultCode>(c);
  }
  return FaultCode::kNone;
}

const char* ModeName(SupervisorMode m) noexcept {
  switch (m) {
    case SupervisorMode::kInactive: return "inactive";
    case SupervisorMode::kActive: return "active";
    case SupervisorMode::kStopping: return "stopping";
    case SupervisorMode::kHeld: return "held";
    case SupervisorMode::kJogging: return "jogging";
  }
  return "unknown";
}

SupervisorMode NextMode(SupervisorMode mode, SupervisorEvents e) noexcept {
  switch (mode) {
    case SupervisorMode::kInactive:
      if (e.fault || e.stop) return SupervisorMode::kStopping;
      return e.activate ? SupervisorMode::kActive : SupervisorMode::kInactive;
    case SupervisorMode::kActive:
      return e.fault || e.stop ? SupervisorMode::kStopping : SupervisorMode::kActive;
    case SupervisorMode::kStopping:
      return e.at_rest ? SupervisorMode::kHeld : SupervisorMode::kStopping;
    case SupervisorMode::kHeld:
      if (e.jog) return SupervisorMode::kJogging;
      return (!e.fault && e.reset) ? SupervisorMode::kInactive : SupervisorMode::kHeld;
    case SupervisorMode::kJogging:
      if (e.fault || e.stop) return SupervisorMode::kStopping;
      return e.jog_done ? SupervisorMode::kHeld : SupervisorMode::kJogging;
  }
  return SupervisorMode::kStopping;
}

FaultMask CheckFaults(const SupervisorParams& p, const SupervisorState& s, const SupervisorInput& in) noexcept {
  FaultMask m = 0;
  const double t = in.t_s;
  const bool time_ok = std::isfinite(t) && !(s.has_prev && t < s.t_prev_s);
  if (!time_ok) {
    m |= FaultBit(FaultCode::kBadTime);  // the age checks below mean nothing on a bad clock: skipped
  } else if (s.has_prev && t - s.t_prev_s > p.command_timeout_s) {
    m |= FaultBit(FaultCode::kCommandTimeout);
  }
  if (in.estop_pressed) m |= FaultBit(FaultCode::kEstopPressed);
  if (in.io.level == HealthLevel::kFault) m |= FaultBit(FaultCode::kIoFault);
  // Lost when age > missed * period; written so that a NaN heartbeat time (none yet) is lost too.
  if (time_ok && !(t - in.estop_heartbeat_t_s <= p.estop_missed_periods * p.estop_heartbeat_period_s)) {
    m |= FaultBit(FaultCode::kEstopHeartbeatLost);
  }
  if (time_ok && std::isfinite(in.vr_heartbeat_t_s) && t - in.vr_heartbeat_t_s > p.vr_heartbeat_timeout_s) {
    m |= FaultBit(FaultCode::kVrLinkLost);
  }
  for (const SupervisorSensorInput& sen : in.sensor) {
    if (!std::isfinite(sen.force_x_N) || !std::isfinite(sen.force_z_N)) {
      m |= FaultBit(FaultCode::kSensorInvalid);
    } else if (std::fabs(sen.force_x_N) > p.sensor_max_force_N || std::fabs(sen.force_z_N) > p.sensor_max_force_N) {
      m |= FaultBit(FaultCode::kSensorOutOfRange);
    }
    if (time_ok && !(t - sen.t_s <= p.sensor_timeout_s)) m |= FaultBit(FaultCode::kSensorStale);
    if (sen.health.level == HealthLevel::kFault) m |= FaultBit(FaultCode::kSensorFault);
  }
  for (RigAxis ax : kRigAxes) {
    const SupervisorAxisInput& a = in.axis[ax];
    const AxisLimits& lim = p.axis[ax];
    if (a.limit_min || a.limit_max) m |= FaultBit(FaultCode::kLimitSwitch);
    if (a.drive.level == HealthLevel::kFault) m |= FaultBit(FaultCode::kDriveFault);
    if (!std::isfinite(a.x_m) || !std::isfinite(a.v_mps)) {
      m |= FaultBit(FaultCode::kMeasurementInvalid);
    } else {
      if (std::fabs(a.v_mps) > AxisSpeedLimit(p, lim) + p.overspeed_margin_mps) m |= FaultBit(FaultCode::kOverspeed);
      if (a.x_m < lim.hard_min_m - p.hard_limit_tolerance_m || a.x_m > lim.hard_max_m + p.hard_limit_tolerance_m) {
        m |= FaultBit(FaultCode::kOutOfWorkspace);
      }
    }
    if (!std::isfinite(a.v_request_mps)) m |= FaultBit(FaultCode::kCommandInvalid);
  }
  return m;
}

double LimitWalkSpeed(const SupervisorParams& p, double walk_speed_mps) noexcept {
  if (!std::isfinite(walk_speed_mps)) return 0.0;
  return std::clamp(walk_speed_mps, 0.0, p.max_walking_speed_mps);
}

namespace {
double BrakeSpeed(double a_mps2, double d_m) noexcept { return d_m > 0.0 ? std::sqrt(2.0 * a_mps2 * d_m) : 0.0; }
}  // namespace

double AxisSpeedLimit(const SupervisorParams& p, const AxisLimits& lim) noexcept {
  return std::min(p.max_actuator_speed_mps, lim.max_speed_mps);
}

double LimitAxisCommand(const SupervisorParams& p, const AxisLimits& lim, double v_request_mps, double x_m) noexcept {
  if (!std::isfinite(v_request_mps) || !std::isfinite(x_m)) return 0.0;
  const double v_max = AxisSpeedLimit(p, lim);
  double v = std::clamp(v_request_mps, -v_max, v_max);
  v = std::min(v, BrakeSpeed(p.stop_decel_mps2, lim.soft_max_m - x_m));
  v = std::max(v, -BrakeSpeed(p.stop_decel_mps2, x_m - lim.soft_min_m));
  return v;
}

double StopRamp(double v_prev_mps, double decel_mps2, double dt_s) noexcept {
  if (!std::isfinite(v_prev_mps)) return 0.0;
  const double dv = decel_mps2 * dt_s;
  if (v_prev_mps > dv) return v_prev_mps - dv;
  if (v_prev_mps < -dv) return v_prev_mps + dv;
  return 0.0;
}

void ResetSupervisor(SupervisorState& s) noexcept { s = SupervisorState{}; }

namespace {

// The first axis's drive fault report (ok if none).
Health DriveFault(const SupervisorInput& in) noexcept {
  for (RigAxis a : kRigAxes) {
    if (in.axis[a].drive.level == HealthLevel::kFault) return in.axis[a].drive;
  }
  return Health{};
}

// The named cause of a device fault: the sensor's, the drive's or the backend's own report; else the fault's name.
const char* CauseName(FaultCode first, const SupervisorInput& in) noexcept {
  if (first == FaultCode::kIoFault && in.io.level == HealthLevel::kFault) return in.io.cause_name;
  if (first == FaultCode::kDriveFault) {
    const Health d = DriveFault(in);
    if (d.level == HealthLevel::kFault && d.cause_name[0] != '\0') return d.cause_name;
  }
  if (first == FaultCode::kSensorFault) {
    for (const SupervisorSensorInput& sen : in.sensor) {
      if (sen.health.level == HealthLevel::kFault) return sen.health.cause_name;
    }
  }
  return FaultName(first);
}

// The first warning a device reports this step (ok if none).
Health FirstWarning(const SupervisorInput& in) noexcept {
  if (in.io.level == HealthLevel::kWarning) return in.io;
  for (const SupervisorSensorInput& sen : in.sensor) {
    if (sen.health.level == HealthLevel::kWarning) return sen.health;
  }
  for (RigAxis a : kRigAxes) {
    if (in.axis[a].drive.level == HealthLevel::kWarning) return in.axis[a].drive;
  }
  return Health{};
}

// Limit-switch recovery: may the jog in `in` start? (held, only kLimitSwitch latched and present, the axis's switch
// pressed, a finite velocity away from it). On yes, the jog's state is set up.
bool StartJog(const SupervisorParams& p, SupervisorState& s, const SupervisorInput& in, FaultMask present) noexcept {
  const FaultMask limit = FaultBit(FaultCode::kLimitSwitch);
  if (s.mode != SupervisorMode::kHeld || !in.jog_request) return false;
  if ((present & ~limit) != 0 || (s.latched_mask & ~limit) != 0) return false;
  const SupervisorAxisInput& a = in.axis[in.jog_axis];
  if (a.limit_min == a.limit_max || !std::isfinite(in.jog_v_mps) || !std::isfinite(a.x_m)) return false;
  const double away = a.limit_max ? -1.0 : 1.0;  // toward the workspace
  if (in.jog_v_mps * away <= 0.0) return false;
  s.jog_axis = in.jog_axis;
  s.jog_v_mps = away * std::min(std::fabs(in.jog_v_mps), p.jog_speed_mps);
  s.jog_start_m = a.x_m;
  s.jog_released = s.jog_ending = false;
  return true;
}

// The jogged axis's command: ramp to the jog speed; past the release point + margin (or the travel cap), ramp to 0.
double JogCommand(const SupervisorParams& p, SupervisorState& s, const SupervisorAxisInput& a, double dt_s) noexcept {
  const double v_prev = s.v_cmd_mps[s.jog_axis];
  if (!s.jog_released && !a.limit_min && !a.limit_max) {
    s.jog_released = true;
    s.jog_release_m = a.x_m;
  }
  if ((s.jog_released && std::fabs(a.x_m - s.jog_release_m) >= p.jog_margin_m) ||
      std::fabs(a.x_m - s.jog_start_m) >= p.jog_max_travel_m) {
    s.jog_ending = true;
  }
  if (s.jog_ending) return StopRamp(v_prev, p.stop_decel_mps2, dt_s);
  const double dv = p.stop_decel_mps2 * dt_s;
  return std::clamp(s.jog_v_mps, v_prev - dv, v_prev + dv);
}

}  // namespace

SupervisorOutput Step(const SupervisorParams& p, SupervisorState& s, const SupervisorInput& in) noexcept {
  SupervisorOutput out;
  const FaultMask present = CheckFaults(p, s, in);
  double dt_s = 0.0;
  if (s.has_prev && std::isfinite(in.t_s) && in.t_s > s.t_prev_s) dt_s = in.t_s - s.t_prev_s;
  // Ramps are bounded by what one command period can carry even after a stall (no jump to 0 after a gap).
  dt_s = std::min(dt_s, p.command_timeout_s);
  if (std::isfinite(in.t_s)) {
    s.t_prev_s = in.t_s;
    s.has_prev = true;
  }

  if (present != 0) {
    if (s.first_fault == FaultCode::kNone) {
      s.first_fault = FirstFault(present);
      s.cause_name = CauseName(s.first_fault, in);
      s.cause_coded = s.first_fault == FaultCode::kDriveFault && DriveFault(in).cause != 0;
    }
    // A drive's Fault state often comes a frame before its EMCY: the code, once it comes, names the stop.
    if (s.first_fault == FaultCode::kDriveFault && !s.cause_coded && DriveFault(in).cause != 0) {
      s.cause_name = DriveFault(in).cause_name;
      s.cause_coded = true;
    }
    s.latched_mask |= present;
  }
  // at rest: every command already 0, and settled (every |v| small, or 0 commanded for settle_timeout_s).
  bool commands_zero = true;
  bool settled = true;
  for (RigAxis ax : kRigAxes) {
    commands_zero = commands_zero && s.v_cmd_mps[ax] == 0.0;
    const double v = in.axis[ax].v_mps;
    settled = settled && std::isfinite(v) && std::fabs(v) < p.rest_speed_mps;
  }
  s.rest_s = (s.mode == SupervisorMode::kStopping && commands_zero) ? s.rest_s + dt_s : 0.0;

  SupervisorEvents ev;
  ev.fault = present != 0;
  ev.activate = in.activate_request;
  ev.reset = in.reset_request;
  ev.stop = IsStopRequest(in.stop_request);
  ev.at_rest = commands_zero && (settled || s.rest_s >= p.settle_timeout_s);
  const bool jogging = s.mode == SupervisorMode::kJogging;
  if (jogging) ev.fault = (present & ~FaultBit(FaultCode::kLimitSwitch)) != 0;  // the jogged switch is expected
  ev.jog_done = jogging && s.jog_ending && s.v_cmd_mps[s.jog_axis] == 0.0;
  ev.jog = StartJog(p, s, in, present);
  out.jog_refused = in.jog_request && !ev.jog;
  const SupervisorMode before = s.mode;
  s.mode = NextMode(before, ev);
  out.reset_refused = in.reset_request && before == SupervisorMode::kHeld && present != 0;
  if (before == SupervisorMode::kHeld && s.mode == SupervisorMode::kInactive) {
    s.first_fault = FaultCode::kNone;
    s.latched_mask = 0;
    s.stop_cause = StopCause::kNone;
    s.cause_name = "";
  }
  // The stop's cause is what began it: a fault wins over a request made in the same step.
  if (s.mode == SupervisorMode::kStopping && before != SupervisorMode::kStopping) {
    s.stop_cause = ev.fault ? StopCause::kFault : in.stop_request;
  }

  for (RigAxis k : kRigAxes) {
    const SupervisorAxisInput& a = in.axis[k];
    double v = 0.0;
    switch (s.mode) {
      case SupervisorMode::kActive:
        v = LimitAxisCommand(p, p.axis[k], a.v_request_mps, a.x_m);
        out.clamped[k] = v != a.v_request_mps;
        break;
      case SupervisorMode::kStopping: {
        // Ramp to rest; the soft-limit law still applies (it only ever brings |v| down), but only from a position
        // inside the hard limits: one beyond them (kOutOfWorkspace: a lying encoder, or an end stop that holds the
        // axis anyway) would turn the ramp into a step to 0.
        v = StopRamp(s.v_cmd_mps[k], p.stop_decel_mps2, dt_s);
        const AxisLimits& hard = p.axis[k];
        if (std::isfinite(a.x_m) && a.x_m >= hard.hard_min_m - p.hard_limit_tolerance_m &&
            a.x_m <= hard.hard_max_m + p.hard_limit_tolerance_m) {
          const double lim = LimitAxisCommand(p, p.axis[k], v, a.x_m);
          if (std::fabs(lim) < std::fabs(v)) v = lim;
        }
        break;
      }
      case SupervisorMode::kJogging:
        v = k == s.jog_axis ? JogCommand(p, s, a, dt_s) : 0.0;
        break;
      case SupervisorMode::kInactive:
      case SupervisorMode::kHeld:
        v = 0.0;  // hold: velocity 0 with the drive enabled
        break;
    }
    s.v_cmd_mps[k] = v;
    out.v_cmd_mps[k] = v;
  }
  out.mode = s.mode;
  out.fault = s.first_fault;
  out.stop_cause = s.stop_cause;
  out.cause_name = s.first_fault == FaultCode::kNone ? "" : s.cause_name;
  out.warning = FirstWarning(in);
  out.present_mask = present;
  out.latched_mask = s.latched_mask;
  out.motion_allowed = s.mode == SupervisorMode::kActive;
  return out;
}

}  // namespace forcebot::control
