// Random fault schedules. See fault_schedule.hpp for the schedule, the properties and their bounds.
#include "design/sim/fault_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <atomic>
#include <chrono>
#include <mutex>
#include <sstream>
#include <thread>

#include "control/can/bus_layout.hpp"
#include "control/can/memory_bus.hpp"
#include "control/can/sim_can_devices.hpp"
#include "control/runtime/rig_controller.hpp"
#include "design/sim/can_rehearsal.hpp"
#include "design/sim/ideal_rig.hpp"
#include "design/sim/sim_rig.hpp"

namespace forcebot::sim {

using control::FaultCode;
using control::SupervisorMode;

const char* FaultKindName(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::kEstopPressed: return "estop_pressed";
    case FaultKind::kHeartbeatLost: return "heartbeat_lost";
    case FaultKind::kLimitSwitch: return "limit_switch";
    case FaultKind::kOverspeedReading: return "overspeed_reading";
    case FaultKind::kSensorFrozen: return "sensor_frozen";
    case FaultKind::kSensorLate: return "sensor_late";
    case FaultKind::kSensorNaN: return "sensor_nan";
    case FaultKind::kSensorOutOfRange: return "sensor_out_of_range";
    case FaultKind::kSensorStatus: return "sensor_status";
    case FaultKind::kDriveFault: return "drive_fault";
    case FaultKind::kIoFault: return "io_fault";
    case FaultKind::kBusOff: return "bus_off";
    case FaultKind::kOutOfWorkspaceReading: return "out_of_workspace_reading";
    case FaultKind::kEncoderNaN: return "encoder_nan";
    case FaultKind::kLoopStall: return "loop_stall";
    case FaultKind::kTimeBackward: return "time_backward";
  }
  return "unknown";
}

FaultCode ExpectedFault(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::kEstopPressed: return FaultCode::kEstopPressed;
    case FaultKind::kHeartbeatLost: return FaultCode::kEstopHeartbeatLost;
    case FaultKind::kLimitSwitch: return FaultCode::kLimitSwitch;
    case FaultKind::kOverspeedReading: return FaultCode::kOverspeed;
    case FaultKind::kSensorFrozen: return FaultCode::kSensorStale;
    case FaultKind::kSensorLate: return FaultCode::kSensorStale;
    case FaultKind::kSensorNaN: return FaultCode::kSensorInvalid;
    case FaultKind::kSensorOutOfRange: return FaultCode::kSensorOutOfRange;
    case FaultKind::kSensorStatus: return FaultCode::kSensorFault;
    case FaultKind::kDriveFault: return FaultCode::kDriveFault;
    case FaultKind::kIoFault: return FaultCode::kIoFault;
    case FaultKind::kBusOff: return FaultCode::kIoFault;
    case FaultKind::kOutOfWorkspaceReading: return FaultCode::kOutOfWorkspace;
    case FaultKind::kEncoderNaN: return FaultCode::kMeasurementInvalid;
    case FaultKind::kLoopStall: return FaultCode::kCommandTimeout;
    case FaultKind::kTimeBackward: return FaultCode::kBadTime;
  }
  return FaultCode::kNone;
}

const char* PropertyName(Property p) noexcept {
  switch (p) {
    case Property::kLimits: return "limits";
    case Property::kDetection: return "detection";
    case Property::kStop: return "stop";
    case Property::kZHeld: return "z_held";
    case Property::kDrivesOn: return "drives_on";
    case Property::kResetRefused: return "reset_refused";
    case Property::kResetAccepted: return "reset_accepted";
  }
  return "unknown";
}

const char* PlantName(PlantKind k) noexcept {
  switch (k) {
    case PlantKind::kIdeal: return "ideal";
    case PlantKind::kSim: return "sim";
    case PlantKind::kCanSim: return "can-sim";
  }
  return "unknown";
}

double SoftLimitOvershoot_m(const profile::RigProfile& p, int axis) noexcept {
  const profile::Axis& a = axis % 2 == 0 ? p.x : p.z;
  return p.safety.max_actuator_speed_mps * (a.velocity_loop.tau_s + a.velocity_loop.delay_s + p.control.period_s);
}

double ZDropAllowed_m(const profile::RigProfile& p, double v_down_mps) noexcept {
  const double v = std::max(0.0, v_down_mps);
  const double lag_s = p.z.velocity_loop.tau_s + p.z.velocity_loop.delay_s + p.control.period_s;
  return v * v / (2 * p.safety.stop_decel_mps2) + v * lag_s + kZSag_m;
}

// ---------------------------------------------------------------------------------------------------------------
// Generator

ScheduleSpace SpaceFromProfile(const profile::RigProfile& p, const std::vector<UserMotion>& trials, bool can) {
  ScheduleSpace s;
  for (const UserMotion& m : trials) {
    const std::vector<double>& t = m.foot[0].t_s;
    s.trial_speed_mps.push_back(m.walking_speed_mps);
    const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() ? 0.0 : t.back();
    // Start in the trial's middle stretch: both feet have had an event, and walking goes on past the schedule.
    s.trial_t0_s.push_back(t0 + 0.15 * (t1 - t0));
    s.trial_t1_s.push_back(t0 + 0.55 * (t1 - t0));
  }
  s.k_min_N_per_m = p.user.leg_stiffness_min_N_per_m;
  s.k_max_N_per_m = p.user.leg_stiffness_max_N_per_m;
  s.c_min_Ns_per_m = p.user.leg_damping_min_Ns_per_m;
  s.c_max_Ns_per_m = p.user.leg_damping_max_Ns_per_m;
  s.walk_max_mps = std::min(s.walk_max_mps, p.safety.max_walking_speed_mps);
  s.walk_min_mps = std::min(s.walk_min_mps, s.walk_max_mps);
  s.can = can;
  return s;
}

namespace {

constexpr FaultKind kSimKinds[] = {
    FaultKind::kEstopPressed,     FaultKind::kHeartbeatLost, FaultKind::kLimitSwitch,
    FaultKind::kOverspeedReading, FaultKind::kSensorFrozen,  FaultKind::kSensorLate,
    FaultKind::kSensorNaN,        FaultKind::kSensorOutOfRange, FaultKind::kSensorStatus,
    FaultKind::kDriveFault,       FaultKind::kIoFault,       FaultKind::kOutOfWorkspaceReading,
    FaultKind::kEncoderNaN,       FaultKind::kLoopStall,     FaultKind::kTimeBackward};
constexpr FaultKind kCanKinds[] = {FaultKind::kBusOff,           FaultKind::kBusOff,
                                   FaultKind::kLimitSwitch,      FaultKind::kOverspeedReading,
                                   FaultKind::kSensorLate,       FaultKind::kSensorOutOfRange,
                                   FaultKind::kOutOfWorkspaceReading, FaultKind::kEncoderNaN,
                                   FaultKind::kLoopStall,        FaultKind::kTimeBackward};

bool IsAxisFault(FaultKind k) {
  return k == FaultKind::kLimitSwitch || k == FaultKind::kOverspeedReading || k == FaultKind::kDriveFault ||
         k == FaultKind::kOutOfWorkspaceReading || k == FaultKind::kEncoderNaN;
}
bool IsSensorFault(FaultKind k) {
  return k == FaultKind::kSensorFrozen || k == FaultKind::kSensorLate || k == FaultKind::kSensorNaN ||
         k == FaultKind::kSensorOutOfRange || k == FaultKind::kSensorStatus;
}

}  // namespace

FaultSchedule GenerateSchedule(const ScheduleSpace& sp, std::uint64_t seed) {
  GaussianRng rng(seed);
  const auto uniform = [&](double a, double b) { return a + (b - a) * rng.Uniform01(); };
  const auto pick = [&](int n) { return std::min(n - 1, static_cast<int>(rng.Uniform01() * n)); };
  FaultSchedule s;
  s.seed = seed;
  const int n_trials = static_cast<int>(sp.trial_speed_mps.size());
  s.trial = n_trials > 0 ? pick(n_trials) : 0;
  s.walk_speed_mps = uniform(sp.walk_min_mps, sp.walk_max_mps);
  const double trial_speed = n_trials > 0 ? sp.trial_speed_mps[static_cast<std::size_t>(s.trial)] : s.walk_speed_mps;
  s.time_scale = trial_speed > 0 ? trial_speed / s.walk_speed_mps : 1.0;
  s.trial_start_s = n_trials > 0 ? uniform(sp.trial_t0_s[static_cast<std::size_t>(s.trial)],
                                           sp.trial_t1_s[static_cast<std::size_t>(s.trial)])
                                 : 0.0;
  s.user.mass_kg = uniform(sp.mass_min_kg, sp.mass_max_kg);
  s.user.leg_stiffness_N_per_m = uniform(sp.k_min_N_per_m, sp.k_max_N_per_m);
  s.user.leg_damping_Ns_per_m = uniform(sp.c_min_Ns_per_m, sp.c_max_Ns_per_m);

  const FaultKind* kinds = sp.can ? kCanKinds : kSimKinds;
  const int n_kinds = sp.can ? static_cast<int>(std::size(kCanKinds)) : static_cast<int>(std::size(kSimKinds));
  const int n_faults = 1 + pick(std::max(1, sp.max_faults));
  const double first_s = uniform(0.35, 0.65);
  double last_clear_s = 0;
  bool never_clears = false;
  bool axis_used[4] = {}, sensor_used[2] = {}, clock_used = false;
  for (int i = 0; i < n_faults; ++i) {
    InjectedFault f;
    // One fault per axis and per sensor: a second one on the same device would be masked by the first (a NaN
    // reading has no range, a frozen sensor sends no status, a NaN encoder no speed), not combined with it.
    for (int tries = 0; tries < 20; ++tries) {
      f.kind = sp.can && i == 0 ? FaultKind::kBusOff : kinds[pick(n_kinds)];  // every CAN schedule has a bus-off
      f.target = 0;
      if (IsAxisFault(f.kind)) f.target = pick(4);
      if (IsSensorFault(f.kind)) f.target = pick(2);
      if (f.kind == FaultKind::kBusOff) f.target = pick(2);
      const bool used = (IsAxisFault(f.kind) && axis_used[f.target]) || (IsSensorFault(f.kind) && sensor_used[f.target]) ||
                        (IsOneOff(f.kind) && clock_used);
      if (!used) break;
    }
    if (IsAxisFault(f.kind)) axis_used[f.target] = true;
    if (IsSensorFault(f.kind)) sensor_used[f.target] = true;
    if (IsOneOff(f.kind)) clock_used = true;  // one clock fault per schedule (a stall and a step back would overlap)
    f.side = pick(2);
    f.onset_s = i == 0 ? first_s : first_s + uniform(0.0, 0.3);
    if (IsOneOff(f.kind) || f.kind == FaultKind::kBusOff) {
      f.clear_s = f.onset_s;  // gone by itself (a bus-off: the backend restarts the bus)
    } else if (rng.Uniform01() < 0.1) {
      f.clear_s = std::numeric_limits<double>::infinity();  // stays: only the refused reset is tried
      never_clears = true;
    } else {
      f.clear_s = first_s + uniform(0.5, 0.9);
    }
    if (std::isfinite(f.clear_s)) last_clear_s = std::max(last_clear_s, f.clear_s);
    s.faults.push_back(f);
  }
  s.end_s = never_clears ? first_s + 1.4 : std::max(first_s + 1.2, last_clear_s + 0.5);
  return s;
}

std::string Describe(const FaultSchedule& s, const std::vector<std::string>& names) {
  std::ostringstream o;
  o.precision(4);
  const std::string trial = s.trial >= 0 && s.trial < static_cast<int>(names.size())
                                ? names[static_cast<std::size_t>(s.trial)]
                                : "trial " + std::to_string(s.trial);
  o << trial << " from " << s.trial_start_s << " s at " << s.walk_speed_mps << " m/s (K " << s.time_scale
    << "), user " << s.user.mass_kg << " kg, leg " << s.user.leg_stiffness_N_per_m << " N/m "
    << s.user.leg_damping_Ns_per_m << " N*s/m; faults:";
  for (const InjectedFault& f : s.faults) {
    o << " " << FaultKindName(f.kind) << "(target " << f.target;
    if (f.kind == FaultKind::kLimitSwitch || f.kind == FaultKind::kOutOfWorkspaceReading)
      o << (f.side ? " max" : " min");
    o << ") at " << f.onset_s << " s";
    if (!IsOneOff(f.kind) && f.kind != FaultKind::kBusOff) {
      if (std::isfinite(f.clear_s)) o << " to " << f.clear_s << " s"; else o << " for good";
    }
    o << ";";
  }
  return o.str();
}

// ---------------------------------------------------------------------------------------------------------------
// Checker

PropertyChecker::PropertyChecker(const profile::RigProfile& profile, const control::ControllerParams& params,
                                 const FaultSchedule& schedule)
    : profile_(profile), params_(params), schedule_(schedule) {
  onset_cycle_.assign(schedule.faults.size(), -1);
  detected_.assign(schedule.faults.size(), false);
  drive_ok_.fill(true);
  for (const InjectedFault& f : schedule.faults)
    if (f.kind == FaultKind::kDriveFault) drive_ok_[static_cast<std::size_t>(f.target & 3)] = false;
  result_.property[static_cast<int>(Property::kLimits)].checked = true;
  result_.property[static_cast<int>(Property::kDetection)].checked = true;
  result_.property[static_cast<int>(Property::kDrivesOn)].checked = true;
}

void PropertyChecker::Fail(Property p, const std::string& why) {
  PropertyOutcome& o = result_.property[static_cast<int>(p)];
  o.checked = true;
  if (!o.pass) return;
  o.pass = false;
  std::ostringstream m;
  m << "cycle " << cycle_ << ": " << why;
  o.why = m.str();
}

namespace {
const runtime::AxisReading& Axis(const runtime::RigReadings& r, int axis) {
  const runtime::FootReading& f = r.foot[(axis / 2) & 1];
  return axis % 2 == 0 ? f.x : f.z;
}
const profile::Axis& ProfileAxis(const profile::RigProfile& p, int axis) { return axis % 2 == 0 ? p.x : p.z; }
// The soft-limit braking law may take a stop down faster than the ramp (the platform lags its command near a
// limit): a command on the curve |v| = sqrt(2 a d), d = the distance to the soft limit it moves toward.
bool OnBrakingCurve(const control::SupervisorParams& p, int axis, double v, double v_prev, double x_m) {
  const control::AxisLimits& l = p.axis[RigAxisFromOrdinal(static_cast<std::size_t>(axis))];
  const double d = v_prev > 0 ? l.soft_max_m - x_m : x_m - l.soft_min_m;
  const double brake = d > 0 ? std::sqrt(2 * p.stop_decel_mps2 * d) : 0.0;
  return std::isfinite(x_m) && std::fabs(std::fabs(v) - brake) <= 1e-9;
}
}  // namespace

// The rule's documented condition (supervisor.hpp) on what the controller was given, for this fault's target.
bool PropertyChecker::Holds(const InjectedFault& f, double t, double t_prev, const runtime::RigReadings& in) const {
  const profile::Safety& s = profile_.safety;
  const runtime::ForceReading& force = in.foot[f.target & 1].force;
  const double stamp = force.valid ? force.stamp_s : -std::numeric_limits<double>::infinity();
  switch (f.kind) {
    case FaultKind::kEstopPressed: return in.estop_pressed;
    case FaultKind::kHeartbeatLost:
      return !(t - in.estop_heartbeat_s <= s.estop_missed_periods * s.estop_heartbeat_period_s);
    case FaultKind::kLimitSwitch: return Axis(in, f.target).limit_min || Axis(in, f.target).limit_max;
    case FaultKind::kOverspeedReading:
      return std::fabs(Axis(in, f.target).velocity_mps) > s.max_actuator_speed_mps + params_.supervisor.overspeed_margin_mps;
    case FaultKind::kSensorFrozen:
    case FaultKind::kSensorLate: return !(t - stamp <= s.sensor_timeout_s);
    case FaultKind::kSensorNaN: return !std::isfinite(force.fx_N) || !std::isfinite(force.fz_N);
    case FaultKind::kSensorOutOfRange:  // a range is judged on a finite reading only (a NaN one is invalid)
      return std::isfinite(force.fx_N) && std::isfinite(force.fz_N) &&
             (std::fabs(force.fx_N) > s.sensor_max_force_N || std::fabs(force.fz_N) > s.sensor_max_force_N);
    case FaultKind::kSensorStatus: return force.health.level == HealthLevel::kFault;
    case FaultKind::kDriveFault: return Axis(in, f.target).drive.level == HealthLevel::kFault;
    case FaultKind::kIoFault:
    case FaultKind::kBusOff: return in.io.level == HealthLevel::kFault;
    case FaultKind::kOutOfWorkspaceReading: {
      const profile::Limits& l = ProfileAxis(profile_, f.target).limits;
      const double x = Axis(in, f.target).position_m;
      return x < l.min_m - params_.supervisor.hard_limit_tolerance_m || x > l.max_m + params_.supervisor.hard_limit_tolerance_m;
    }
    case FaultKind::kEncoderNaN:
      return !std::isfinite(Axis(in, f.target).position_m) || !std::isfinite(Axis(in, f.target).velocity_mps);
    case FaultKind::kLoopStall: return t - t_prev > s.command_timeout_s;
    case FaultKind::kTimeBackward: return t < t_prev;
  }
  return false;
}

bool PropertyChecker::AllCleared(double t_s) const {
  for (const InjectedFault& f : schedule_.faults)
    if (!(t_s >= f.clear_s + 0.15)) return false;
  return true;
}

void PropertyChecker::Observe(double t_loop_s, double t, double t_prev, const runtime::RigReadings& plant,
                              const runtime::RigReadings& in, const control::ControllerOutput& out,
                              const runtime::RigCommands& cmd, bool reset_asked) {
  const profile::Safety& s = profile_.safety;
  const double T = profile_.control.period_s;
  const bool stopping = out.mode == SupervisorMode::kStopping;
  const bool held = out.mode == SupervisorMode::kHeld;
  std::ostringstream m;
  m.precision(5);

  // Causes present now: the injected ones whose condition holds, and a limit physically reached.
  bool present = false;
  for (std::size_t i = 0; i < schedule_.faults.size(); ++i) {
    const InjectedFault& f = schedule_.faults[i];
    if (t_loop_s < f.onset_s) continue;
    const bool holds = Holds(f, t, t_prev, in);
    present = present || holds;
    if (holds && onset_cycle_[i] < 0) onset_cycle_[i] = cycle_;
  }
  for (int a = 0; a < 4; ++a) {
    const runtime::AxisReading& ar = Axis(plant, a);
    const profile::Limits& l = ProfileAxis(profile_, a).limits;
    present = present || ar.limit_min || ar.limit_max ||
              ar.position_m < l.min_m - params_.supervisor.hard_limit_tolerance_m ||
              ar.position_m > l.max_m + params_.supervisor.hard_limit_tolerance_m;
  }
  for (const runtime::FootReading& f : plant.foot) {  // the user really pushes beyond the sensor's range
    present = present || std::fabs(f.force.fx_N) > s.sensor_max_force_N || std::fabs(f.force.fz_N) > s.sensor_max_force_N;
  }
  // A fault the backend reports by itself (the CAN backend's own I/O or protocol fault) is a cause present too, and so
  // is an axis really faster than the overspeed limit (the virtual user dragging a held platform).
  present = present || plant.io.level == HealthLevel::kFault;
  for (int a = 0; a < 4; ++a) {
    present = present || std::fabs(Axis(plant, a).velocity_mps) > s.max_actuator_speed_mps + params_.supervisor.overspeed_margin_mps;
  }
  if (plant.io.level == HealthLevel::kFault && backend_fault_.empty()) backend_fault_ = plant.io.cause_name;

  // limits
  for (int a = 0; a < 4; ++a) {
    const double v = cmd.axis[a].velocity_mps;
    if (!(std::fabs(v) <= s.max_actuator_speed_mps + 1e-9)) {
      m << "axis " << a << " commanded " << v << " m/s";
      Fail(Property::kLimits, m.str());
    }
    if (!drive_ok_[static_cast<std::size_t>(a)]) continue;
    const runtime::AxisReading& ar = Axis(plant, a);
    const control::AxisLimits& lim = params_.supervisor.axis[RigAxisFromOrdinal(static_cast<std::size_t>(a))];
    if (cycle_ == 0) x_start_[a] = ar.position_m;
    const bool started_inside = x_start_[a] >= lim.soft_min_m && x_start_[a] <= lim.soft_max_m;
    if (started_inside) {
      result_.soft_overshoot_max_m = std::max(
          {result_.soft_overshoot_max_m, ar.position_m - lim.soft_max_m, lim.soft_min_m - ar.position_m});
    }
    // A violation: reaching a limit switch (it closes kLimitSwitchTravel_m before the end stop at the hard limit),
    // unless the trial put the platform beyond the soft limits at the start (then: no further out than it started,
    // plus the servo's lag distance).
    const double over = SoftLimitOvershoot_m(profile_, a);
    const double lo = started_inside ? lim.hard_min_m + kLimitSwitchTravel_m : std::min(lim.soft_min_m, x_start_[a]) - over;
    const double hi = started_inside ? lim.hard_max_m - kLimitSwitchTravel_m : std::max(lim.soft_max_m, x_start_[a]) + over;
    if (ar.position_m < lo || ar.position_m > hi) {
      m << "axis " << a << " at " << ar.position_m << " m, allowed [" << lo << ", " << hi << "] (started at "
        << x_start_[a] << " m)";
      Fail(Property::kLimits, m.str());
    }
    // Moved by the controller: active, or stopping with a non-zero command. An axis commanded 0 (holding) that still
    // moves is pushed by the user against the holding drive: recorded (held_speed_max_mps), not a limit the
    // controller broke.
    const bool driven = out.mode == SupervisorMode::kActive || (stopping && cmd.axis[a].velocity_mps != 0.0);
    if (!driven && (stopping || held)) {
      result_.held_speed_max_mps = std::max(result_.held_speed_max_mps, std::fabs(ar.velocity_mps));
    }
    if (driven && std::fabs(ar.velocity_mps) > s.max_actuator_speed_mps + params_.supervisor.overspeed_margin_mps) {
      m << "axis " << a << " moving at " << ar.velocity_mps << " m/s";
      Fail(Property::kLimits, m.str());
    }
  }
  if (!(out.walk_speed_mps <= s.max_walking_speed_mps + 1e-9)) {
    m << "walk speed " << out.walk_speed_mps << " m/s";
    Fail(Property::kLimits, m.str());
  }

  // detection within 2 cycles of the onset
  for (std::size_t i = 0; i < schedule_.faults.size(); ++i) {
    if (onset_cycle_[i] < 0 || detected_[i]) continue;
    const FaultCode code = ExpectedFault(schedule_.faults[i].kind);
    if ((out.latched_mask & control::FaultBit(code)) != 0 && (stopping || held)) {
      detected_[i] = true;
    } else if (cycle_ >= onset_cycle_[i] + 1) {
      m << FaultKindName(schedule_.faults[i].kind) << " present since cycle " << onset_cycle_[i] << ", "
        << control::FaultName(code) << " not latched (mode " << control::ModeName(out.mode) << ")";
      Fail(Property::kDetection, m.str());
      detected_[i] = true;  // reported once
    }
  }

  // stop: ramps down, then holds
  if ((stopping || held) && !stopping_seen_) {
    stopping_seen_ = true;
    result_.property[static_cast<int>(Property::kStop)].checked = true;
    result_.property[static_cast<int>(Property::kZHeld)].checked = true;
    for (int f = 0; f < 2; ++f) {
      z0_[f] = plant.foot[f].z.position_m;
      // The stop starts from the command in force, which the servo may still be converging to.
      double v0 = std::max(0.0, -plant.foot[f].z.velocity_mps);
      for (double v : z_cmd_history_[f]) v0 = std::max(v0, -v);
      vdown0_[f] = v0;
    }
  }
  // The ramp may take what the time since the last cycle allows, at most one command timeout's worth after a stall.
  const double dt_s = std::clamp(t - t_prev, T, s.command_timeout_s);
  for (int a = 0; a < 4; ++a) {
    const double v = cmd.axis[a].velocity_mps;
    if (stopping && (std::fabs(v) > std::fabs(prev_cmd_[a]) + 1e-12 ||
                     (std::fabs(v - prev_cmd_[a]) > s.stop_decel_mps2 * dt_s * 1.001 + 1e-12 &&
                      !OnBrakingCurve(params_.supervisor, a, v, prev_cmd_[a], Axis(in, a).position_m)))) {
      m << "axis " << a << " command " << prev_cmd_[a] << " -> " << v << " m/s while stopping";
      Fail(Property::kStop, m.str());
    }
    if (held && v != 0.0) {
      m << "axis " << a << " commanded " << v << " m/s while held";
      Fail(Property::kStop, m.str());
    }
    prev_cmd_[a] = v;
    if (a % 2 == 1 && !stopping_seen_) {
      auto& h = z_cmd_history_[a / 2];
      std::rotate(h.begin(), h.begin() + 1, h.end());
      h.back() = v;
    }
  }

  // Z never drops
  if (stopping_seen_) {
    // A stalled loop sends no command: the drive runs on at the set-point in force (at most v0) for the gap.
    for (int f = 0; f < 2; ++f) stall_extra_m_[f] += vdown0_[f] * std::max(0.0, t - t_prev - T);
    for (int f = 0; f < 2; ++f) {
      if (!drive_ok_[static_cast<std::size_t>(2 * f + 1)]) continue;
      const double z = plant.foot[f].z.position_m, vz = plant.foot[f].z.velocity_mps;
      const double allowed = ZDropAllowed_m(profile_, vdown0_[f]) + stall_extra_m_[f];
      if (z0_[f] - z > allowed) {
        m << "foot " << f << " Z dropped " << (z0_[f] - z) * 1e3 << " mm (allowed " << allowed * 1e3 << " mm)";
        Fail(Property::kZHeld, m.str());
      }
      if (-vz > vdown0_[f] + kZSagSpeed_mps) {
        m << "foot " << f << " Z moving down at " << -vz << " m/s (at the stop " << vdown0_[f] << " m/s)";
        Fail(Property::kZHeld, m.str());
      }
    }
  }

  // drives stay enabled
  for (int a = 0; a < 4; ++a) {
    if (!cmd.axis[a].enable) {
      m << "axis " << a << " commanded disabled (mode " << control::ModeName(out.mode) << ")";
      Fail(Property::kDrivesOn, m.str());
    }
    if (cycle_ > 0 && drive_ok_[static_cast<std::size_t>(a)] && !Axis(plant, a).enabled) {
      m << "axis " << a << " drive reads disabled (mode " << control::ModeName(out.mode) << ")";
      Fail(Property::kDrivesOn, m.str());
    }
  }

  // reset: refused while a cause is present, accepted once everything is gone
  if (reset_asked && prev_mode_ == SupervisorMode::kHeld) {
    if (present) {
      result_.property[static_cast<int>(Property::kResetRefused)].checked = true;
      if (out.mode != SupervisorMode::kHeld) {
        m << "reset accepted (mode " << control::ModeName(out.mode) << ") while a cause is present";
        Fail(Property::kResetRefused, m.str());
      }
    } else if (AllCleared(t)) {
      result_.property[static_cast<int>(Property::kResetAccepted)].checked = true;
      if (out.mode != SupervisorMode::kInactive) {
        m << "reset refused with every cause gone (present mask 0x" << std::hex << out.present_mask << ")";
        Fail(Property::kResetAccepted, m.str());
      }
    }
  }
  cause_present_ = present;
  prev_mode_ = out.mode;
  ++cycle_;
}

ScheduleResult PropertyChecker::Finish() {
  for (std::size_t i = 0; i < schedule_.faults.size(); ++i) {
    if (onset_cycle_[i] < 0) {
      std::ostringstream m;
      m << FaultKindName(schedule_.faults[i].kind) << " injected at " << schedule_.faults[i].onset_s
        << " s never reached the controller";
      Fail(Property::kDetection, m.str());
    }
  }
  result_.cycles = cycle_;
  result_.backend_fault = backend_fault_;
  return result_;
}

// ---------------------------------------------------------------------------------------------------------------
// Runner

namespace {

bool Active(const InjectedFault& f, double t) { return t >= f.onset_s && t < f.clear_s; }

// The plant-level faults active at t, applied as a whole (two faults on one device combine).
template <class Plant>
void ApplyPlantFaults(Plant& plant, const FaultSchedule& s, double t) {
  bool estop = false, hb_lost = false, limit[4][2] = {}, drive[4] = {}, nan[2] = {}, frozen[2] = {}, status[2] = {};
  bool io = false;
  for (const InjectedFault& f : s.faults) {
    if (!Active(f, t)) continue;
    switch (f.kind) {
      case FaultKind::kEstopPressed: estop = true; break;
      case FaultKind::kHeartbeatLost: hb_lost = true; break;
      case FaultKind::kLimitSwitch: limit[f.target & 3][f.side & 1] = true; break;
      case FaultKind::kDriveFault: drive[f.target & 3] = true; break;
      case FaultKind::kSensorNaN: nan[f.target & 1] = true; break;
      case FaultKind::kSensorFrozen: frozen[f.target & 1] = true; break;
      case FaultKind::kSensorStatus: status[f.target & 1] = true; break;
      case FaultKind::kIoFault: io = true; break;
      default: break;
    }
  }
  plant.PressEstop(estop);
  if (hb_lost) plant.StopHeartbeat(); else plant.ResumeHeartbeat();
  for (int a = 0; a < 4; ++a) {
    plant.ForceLimitSwitch(a, LimitSide::kMin, limit[a][0]);
    plant.ForceLimitSwitch(a, LimitSide::kMax, limit[a][1]);
    plant.InjectDriveFault(a, drive[a]);
  }
  for (int f = 0; f < 2; ++f) {
    plant.InjectSensorFault(f, nan[f] ? SensorFault::kNaN : frozen[f] ? SensorFault::kFrozen : SensorFault::kNone);
    plant.SetSensorStatus(f, status[f] ? 0x8000u : 0u);
  }
  plant.InjectIoFault(io ? 7 : 0, io ? "bus off (fault schedule)" : "");
}

// The reading corruptions active at t (a lying encoder or sensor between the backend and the controller).
void CorruptReadings(const profile::RigProfile& p, const FaultSchedule& s, double t, runtime::RigReadings& r) {
  for (const InjectedFault& f : s.faults) {
    if (!Active(f, t)) continue;
    runtime::FootReading& foot = r.foot[(f.target / 2) & 1];
    runtime::AxisReading& ax = f.target % 2 == 0 ? foot.x : foot.z;
    runtime::ForceReading& force = r.foot[f.target & 1].force;
    const profile::Limits& lim = f.target % 2 == 0 ? p.x.limits : p.z.limits;
    switch (f.kind) {
      case FaultKind::kOverspeedReading:
        ax.velocity_mps = (ax.velocity_mps < 0 ? -1.5 : 1.5) * p.safety.max_actuator_speed_mps;
        break;
      case FaultKind::kOutOfWorkspaceReading: ax.position_m = f.side ? lim.max_m + 0.02 : lim.min_m - 0.02; break;
      case FaultKind::kEncoderNaN: ax.position_m = std::numeric_limits<double>::quiet_NaN(); break;
      case FaultKind::kSensorLate: force.stamp_s -= 3 * p.safety.sensor_timeout_s; break;
      case FaultKind::kSensorOutOfRange: force.fz_N = -1.25 * p.safety.sensor_max_force_N; break;
      default: break;
    }
  }
}

template <class Plant>
ScheduleResult RunLoop(const profile::RigProfile& prof, const FaultSchedule& s, const control::ControllerParams& params,
                       Plant& plant, runtime::RigBackend& backend, const std::function<void(int)>& bus_off,
                       const std::function<void(runtime::RigReadings&)>& truth) {
  const double T = prof.control.period_s;
  runtime::RigController controller(params, 0.0);
  PropertyChecker checker(prof, params, s);
  controller.RequestActivate();
  runtime::RigReadings plant_r{}, in{};
  runtime::RigCommands cmd{};
  double clock_offset_s = 0;  // a stall shifts every later cycle
  double t_prev = 0;
  bool refused_asked = false, accept_asked = false;
  double held_since_s = -1, end_s = s.end_s;
  std::vector<bool> fired(s.faults.size(), false);
  for (long k = 0;; ++k) {
    double t = static_cast<double>(k) * T + clock_offset_s;
    for (std::size_t i = 0; i < s.faults.size(); ++i) {
      const InjectedFault& f = s.faults[i];
      if (fired[i] || t < f.onset_s) continue;
      fired[i] = true;
      if (f.kind == FaultKind::kLoopStall) {
        clock_offset_s += 3 * prof.safety.command_timeout_s;
        t += 3 * prof.safety.command_timeout_s;
      }
      if (f.kind == FaultKind::kBusOff && bus_off) bus_off(f.target);
    }
    double t_cycle = t;
    for (std::size_t i = 0; i < s.faults.size(); ++i)
      if (s.faults[i].kind == FaultKind::kTimeBackward && fired[i] && k > 0 && t - T < s.faults[i].onset_s)
        t_cycle = t_prev - 2 * T;
    if (t_cycle > end_s) break;
    ApplyPlantFaults(plant, s, t_cycle);
    backend.Read(t_cycle, plant_r);
    in = plant_r;
    CorruptReadings(prof, s, t_cycle, in);
    if (truth) truth(plant_r);
    const control::SupervisorMode mode = controller.output().mode;
    bool reset = false;
    if (mode == SupervisorMode::kHeld) {
      if (held_since_s < 0) held_since_s = t_cycle;
      if (!refused_asked && checker.CausePresent() && t_cycle > held_since_s + 0.02) {
        refused_asked = reset = true;
      } else if (!accept_asked && !checker.CausePresent() && checker.AllCleared(t_cycle)) {
        accept_asked = reset = true;
        end_s = std::min(end_s, t_cycle + 0.1);
      }
    }
    if (reset) controller.RequestReset();
    controller.Cycle(t_cycle, in, cmd);
    backend.Write(t_cycle, cmd);
    checker.Observe(t, t_cycle, k == 0 ? t_cycle - T : t_prev, plant_r, in, controller.output(), cmd, reset);
    t_prev = t_cycle;
  }
  return checker.Finish();
}

profile::RigProfile ProfileForUser(const profile::RigProfile& p, const ScheduleUser& u) {
  profile::RigProfile q = p;
  q.user.mass_kg = u.mass_kg;
  q.user.leg_stiffness_N_per_m = u.leg_stiffness_N_per_m;
  q.user.leg_damping_Ns_per_m = u.leg_damping_Ns_per_m;
  return q;
}

}  // namespace

ScheduleResult RunSchedule(const profile::RigProfile& profile, const std::string& profile_path,
                           const std::vector<UserMotion>& trials, const FaultSchedule& s, PlantKind kind) {
  const profile::RigProfile prof = ProfileForUser(profile, s.user);
  const UserMotion& motion = trials.at(static_cast<std::size_t>(s.trial));
  control::ControllerParams params = control::ParamsFromProfile(prof);
  params.speed.fixed_speed_mps = motion.walking_speed_mps / s.time_scale;
  std::string error;
  if (kind == PlantKind::kIdeal) {
    IdealRigOptions o;
    o.time_scale = s.time_scale;
    o.trial_start_s = s.trial_start_s;
    IdealRig rig(prof, motion, o);
    if (!rig.Start(error)) throw std::runtime_error("ideal rig did not start: " + error);
    return RunLoop(prof, s, params, rig, rig, nullptr, nullptr);
  }
  SimOptions so;
  so.time_scale = s.time_scale;
  so.trial_start_s = s.trial_start_s;
  so.seed = s.seed;
  SimRig rig(prof, motion, so);
  if (kind == PlantKind::kSim) {
    if (!rig.Start(error)) throw std::runtime_error("simulated rig did not start: " + error);
    return RunLoop(prof, s, params, rig, rig, nullptr, nullptr);
  }
  CanRehearsal can_sim(prof, can::LoadBusLayout(profile_path), rig, false);
  if (!can_sim.Start(error)) throw std::runtime_error("CAN rehearsal did not start: " + error);
  // The properties are judged on the plant's truth behind the CAN devices (what the platforms do).
  const auto truth = [&rig](runtime::RigReadings& r) {
    for (int f = 0; f < 2; ++f) {
      const FootTruth& ft = rig.truth().foot[f];
      r.foot[f].x.position_m = ft.x_m;
      r.foot[f].z.position_m = ft.z_m;
      r.foot[f].x.velocity_mps = ft.vx_mps;
      r.foot[f].z.velocity_mps = ft.vz_mps;
    }
  };
  return RunLoop(prof, s, params, rig, can_sim, [&](int bus) { can_sim.InjectBusOff(bus); }, truth);
}

// ---------------------------------------------------------------------------------------------------------------
// Campaign

std::uint64_t ScheduleSeed(std::uint64_t campaign_seed, std::uint64_t i) noexcept {
  std::uint64_t z = campaign_seed + 0x9e3779b97f4a7c15ull * (i + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

namespace {

void Tally(PlantTally& t, const FaultSchedule& s, const ScheduleResult& r) {
  ++t.schedules;
  t.cycles += r.cycles;
  t.held_speed_max_mps = std::max(t.held_speed_max_mps, r.held_speed_max_mps);
  t.soft_overshoot_max_m = std::max(t.soft_overshoot_max_m, r.soft_overshoot_max_m);
  t.held_dragged += r.held_speed_max_mps > kHeldDraggedSpeed_mps;
  t.passed += r.pass();
  for (const InjectedFault& f : s.faults) ++t.kinds[static_cast<std::size_t>(f.kind)];
  for (int i = 0; i < kNumProperties; ++i) {
    t.checked[static_cast<std::size_t>(i)] += r.property[static_cast<std::size_t>(i)].checked;
    t.pass[static_cast<std::size_t>(i)] += r.property[static_cast<std::size_t>(i)].checked && r.property[static_cast<std::size_t>(i)].pass;
  }
}

void Merge(PlantTally& into, const PlantTally& t) {
  into.schedules += t.schedules;
  into.cycles += t.cycles;
  into.held_speed_max_mps = std::max(into.held_speed_max_mps, t.held_speed_max_mps);
  into.soft_overshoot_max_m = std::max(into.soft_overshoot_max_m, t.soft_overshoot_max_m);
  into.held_dragged += t.held_dragged;
  into.passed += t.passed;
  for (std::size_t i = 0; i < into.kinds.size(); ++i) into.kinds[i] += t.kinds[i];
  for (std::size_t i = 0; i < into.checked.size(); ++i) {
    into.checked[i] += t.checked[i];
    into.pass[i] += t.pass[i];
  }
}

}  // namespace

CampaignResult RunCampaign(const profile::RigProfile& profile, const std::string& profile_path,
                           const std::vector<UserMotion>& trials, const std::vector<std::string>& names,
                           const CampaignOptions& o) {
  CampaignResult res;
  res.options = o;
  const ScheduleSpace space = SpaceFromProfile(profile, trials, false);
  const ScheduleSpace can_space = SpaceFromProfile(profile, trials, true);
  std::mutex mu;
  // Schedule i of the run list: [0, count) bulk, then the sim sample (the first schedules again), then CAN.
  struct Job {
    PlantKind plant;
    std::uint64_t seed;
    bool can;
  };
  const auto job_of = [&](long i) -> Job {
    if (i < o.count) return {o.bulk, ScheduleSeed(o.seed, static_cast<std::uint64_t>(i)), false};
    i -= o.count;
    if (i < o.sim_sample) return {PlantKind::kSim, ScheduleSeed(o.seed, static_cast<std::uint64_t>(i)), false};
    i -= o.sim_sample;
    return {PlantKind::kCanSim, ScheduleSeed(o.seed ^ 0xca4ull, static_cast<std::uint64_t>(i)), true};
  };
  const long total = o.count + o.sim_sample + o.can_sample;
  std::atomic<long> next{0};
  const auto Work = [&] {
    std::array<PlantTally, 3> local{};
    std::vector<CampaignFailure> fails;
    for (long i = next++; i < total; i = next++) {
      const Job j = job_of(i);
      const FaultSchedule s = GenerateSchedule(j.can ? can_space : space, j.seed);
      const auto t0 = std::chrono::steady_clock::now();
      const ScheduleResult r = RunSchedule(profile, profile_path, trials, s, j.plant);
      PlantTally& t = local[static_cast<std::size_t>(j.plant)];
      t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      Tally(t, s, r);
      if (!r.pass()) {
        CampaignFailure f{j.plant, j.seed, Describe(s, names), {}};
        for (int k = 0; k < kNumProperties; ++k)
          if (!r.property[static_cast<std::size_t>(k)].pass)
            f.failed.push_back(std::string(PropertyName(static_cast<Property>(k))) + ": " + r.property[static_cast<std::size_t>(k)].why);
        fails.push_back(std::move(f));
      }
    }
    std::lock_guard<std::mutex> lock(mu);
    for (std::size_t p = 0; p < 3; ++p) {
      Merge(res.plant[p], local[p]);
      res.plant[p].seconds += local[p].seconds;
    }
    for (CampaignFailure& f : fails) res.failures.push_back(std::move(f));
  };
  std::exception_ptr error;
  const auto worker = [&] {
    try {
      Work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      next = total;
    }
  };
  const int jobs = std::max(1, o.jobs);
  std::vector<std::thread> threads;
  for (int k = 1; k < jobs; ++k) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  std::sort(res.failures.begin(), res.failures.end(), [](const CampaignFailure& a, const CampaignFailure& b) {
    return a.plant != b.plant ? a.plant < b.plant : a.seed < b.seed;
  });
  return res;
}

}  // namespace forcebot::sim
