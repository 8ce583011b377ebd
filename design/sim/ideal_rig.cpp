// The ideal-gantry rig. See ideal_rig.hpp for the model, rates and units.
#include "design/sim/ideal_rig.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "control/common/input_error.hpp"

namespace forcebot::sim {

namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kMaxAdvance_s = 10.0;  // a Read integrates at most this much (a longer gap is cut)

void RequirePositive(const char* key, double v) {
  if (std::isfinite(v) && v > 0) return;
  std::ostringstream msg;
  msg << "profile: " << key << " = " << v << ": must be > 0 (ideal rig)";
  throw InputError(msg.str());
}

}  // namespace

IdealRig::IdealRig(const profile::RigProfile& pr, const UserMotion& motion, const IdealRigOptions& o)
    : profile_(pr), options_(o) {
  RequirePositive("control.period_s", pr.control.period_s);
  RequirePositive("axes.x.velocity_loop.tau_s", pr.x.velocity_loop.tau_s);
  RequirePositive("axes.z.velocity_loop.tau_s", pr.z.velocity_loop.tau_s);
  RequirePositive("axes.x.mechanics.moving_mass_kg", pr.x.mechanics.moving_mass_kg);
  RequirePositive("axes.z.mechanics.moving_mass_kg", pr.z.mechanics.moving_mass_kg);
  RequirePositive("safety.estop_heartbeat_period_s", pr.safety.estop_heartbeat_period_s);
  RequirePositive("(ideal rig option) time_scale", o.time_scale);
  period_s_ = pr.control.period_s;
  const profile::Axis* axes[2] = {&pr.x, &pr.z};
  for (int a = 0; a < 2; ++a) {
    alpha_[a] = 1.0 - std::exp(-period_s_ / axes[a]->velocity_loop.tau_s);
    gain_[a] = axes[a]->velocity_loop.gain;
    mass_kg_[a] = axes[a]->mechanics.moving_mass_kg;
    lim_min_[a] = axes[a]->limits.min_m;
    lim_max_[a] = axes[a]->limits.max_m;
    delay_[a] = static_cast<int>(std::lround(std::max(0.0, axes[a]->velocity_loop.delay_s) / period_s_));
    if (delay_[a] > 1000) throw InputError("profile: axes.*.velocity_loop.delay_s: more than 1000 periods (ideal rig)");
  }
  slots_ = static_cast<std::size_t>(std::max(delay_[0], delay_[1])) + 1;
  ring_.assign(slots_ * 4, runtime::AxisCommand{0.0, true});
  latency_ = std::clamp(pr.sensor.latency_cycles, 0, 1000);
  sensor_ring_.assign(static_cast<std::size_t>(latency_ + 1) * 2, runtime::ForceReading{});
  hb_period_s_ = pr.safety.estop_heartbeat_period_s;
  law_.leg_stiffness_N_per_m = pr.user.leg_stiffness_N_per_m;
  law_.leg_damping_Ns_per_m = pr.user.leg_damping_Ns_per_m;
  law_.leg_mass_kg = pr.user.leg_mass_kg;
  PlacementParams pp;
  pp.x_center_m = pr.workspace.x_center_m;
  pp.ground_z_m = pr.workspace.ground_z_m;
  pp.time_scale = o.time_scale;
  pp.user_mass_kg = pr.user.mass_kg;
  pp.gravity_mps2 = kGravity_mps2;
  pp.trial_start_s = o.trial_start_s;
  pp.swing_blend_fraction = law_.swing_blend_fraction;
  motion_ = PlaceUserMotion(motion, pp);
}

bool IdealRig::Start(std::string& error) {
  error.clear();
  t_s_ = 0;
  writes_ = 0;
  samples_ = 0;
  seq_ = 0;
  hb_last_s_ = 0;
  std::fill(ring_.begin(), ring_.end(), runtime::AxisCommand{0.0, true});
  for (int fi = 0; fi < 2; ++fi) {
    Foot& f = foot_[fi];
    const UserSample s0 = SampleFoot(motion_, fi, 0.0);
    f.landing = LandingState{};
    f.landing.x_takeoff_m = s0.x_m;
    f.landing.x_anchor_m = s0.x_m;
    const FootRef r = UserReference(law_, s0, f.landing, profile_.workspace.ground_z_m, motion_.walking_speed_mps, 0.0);
    f.q[0] = std::clamp(r.x_m, lim_min_[0], lim_max_[0]);
    f.q[1] = std::clamp(r.z_m, lim_min_[1], lim_max_[1]);
    f.v[0] = f.v[1] = 0;
    f.landing.x_anchor_m = f.landing.x_takeoff_m = f.q[0];
    f.landing.dz_takeoff_m = f.q[1] - s0.z_m;
    f.was_stance = s0.stance;
    const Vec2 uf = UserForce(law_, s0, r, {r.x_m, r.z_m}, {r.vx_mps, r.vz_mps});
    f.f_N[0] = uf.x;
    f.f_N[1] = uf.z;
  }
  // The sensors have been streaming before the start: the delay line holds the start's force.
  for (std::size_t k = 0; k < sensor_ring_.size(); ++k) {
    runtime::ForceReading& r = sensor_ring_[k];
    const int fi = static_cast<int>(k % 2);
    r = runtime::ForceReading{};
    r.fx_N = foot_[fi].f_N[0];
    r.fz_N = foot_[fi].f_N[1];
    r.stamp_s = -period_s_ * static_cast<double>(latency_ + 1);
    r.valid = true;
  }
  for (int fi = 0; fi < 2; ++fi) held_[fi] = sensor_ring_[static_cast<std::size_t>(fi)];
  return true;
}

const runtime::AxisCommand& IdealRig::ActiveCommand(int axis) const noexcept {
  static const runtime::AxisCommand kHold{0.0, true};
  const auto d = static_cast<std::uint64_t>(delay_[axis % 2]);
  if (writes_ < d + 1) return kHold;
  return ring_[static_cast<std::size_t>((writes_ - 1 - d) % slots_) * 4 + static_cast<std::size_t>(axis)];
}

void IdealRig::Write(double /*t_s*/, const runtime::RigCommands& commands) noexcept {
  const std::size_t slot = static_cast<std::size_t>(writes_ % slots_);
  for (std::size_t a = 0; a < 4; ++a) ring_[slot * 4 + a] = commands.axis[a];
  ++writes_;
}

void IdealRig::Advance(double t_s) noexcept {
  const double T = period_s_;
  for (int fi = 0; fi < 2; ++fi) {
    Foot& f = foot_[fi];
    const UserSample s = SampleFoot(motion_, fi, t_s);
    if (f.was_stance && !s.stance) {  // toe-off: the swing starts from where the foot is
      f.landing.x_takeoff_m = f.q[0];
      f.landing.dz_takeoff_m = f.q[1] - s.z_m;
    } else if (!f.was_stance && s.stance) {  // heel strike: the foot stays where it landed
      f.landing.x_anchor_m = f.q[0];
      f.landing.t_anchor_s = t_s;
    }
    f.was_stance = s.stance;
    const FootRef ref = UserReference(law_, s, f.landing, profile_.workspace.ground_z_m, motion_.walking_speed_mps, t_s);
    const Vec2 uf = UserForce(law_, s, ref, {f.q[0], f.q[1]}, {f.v[0], f.v[1]});
    f.f_N[0] = uf.x;
    f.f_N[1] = uf.z;
    for (int a = 0; a < 2; ++a) {
      const int axis = 2 * fi + a;
      const runtime::AxisCommand& c = ActiveCommand(axis);
      if (c.enable && !drive_fault_[axis]) {
        f.v[a] += alpha_[a] * (gain_[a] * c.velocity_mps - f.v[a]);
      } else {  // no torque: the user's force and gravity move the axis
        f.v[a] += T * (f.f_N[a] / mass_kg_[a] - (a == 1 ? kGravity_mps2 : 0.0));
      }
      f.q[a] += T * f.v[a];
      if (f.q[a] < lim_min_[a]) { f.q[a] = lim_min_[a]; f.v[a] = std::max(0.0, f.v[a]); }
      if (f.q[a] > lim_max_[a]) { f.q[a] = lim_max_[a]; f.v[a] = std::min(0.0, f.v[a]); }
    }
  }
  // The sensors sample the force of this period; the host holds the sample of latency_ periods ago.
  const std::size_t slots = static_cast<std::size_t>(latency_ + 1);
  const std::size_t slot = static_cast<std::size_t>(samples_ % slots);
  for (int fi = 0; fi < 2; ++fi) {
    runtime::ForceReading& r = sensor_ring_[slot * 2 + static_cast<std::size_t>(fi)];
    r.fx_N = foot_[fi].f_N[0];
    r.fz_N = foot_[fi].f_N[1];
    r.stamp_s = t_s;
    r.valid = true;
  }
  ++samples_;
  const std::size_t oldest = static_cast<std::size_t>(samples_ % slots);
  for (int fi = 0; fi < 2; ++fi) {
    if (sensor_fault_[fi] == SensorFault::kFrozen) continue;  // no new readings: seq and stamp stop
    runtime::ForceReading r = sensor_ring_[oldest * 2 + static_cast<std::size_t>(fi)];
    r.seq = ++seq_;
    if (sensor_fault_[fi] == SensorFault::kNaN) r.fx_N = r.fz_N = std::numeric_limits<double>::quiet_NaN();
    r.status = sensor_status_[fi];
    r.health = r.status != 0 ? Health{HealthLevel::kFault, static_cast<std::uint16_t>(r.status), "sim_sensor_status"}
                             : Health{};
    held_[fi] = r;
  }
}

void IdealRig::Read(double t_s, runtime::RigReadings& out) noexcept {
  out.t_s = t_s;
  if (t_s > t_s_) {
    double t = std::max(t_s_, t_s - kMaxAdvance_s);
    while (t + 0.5 * period_s_ < t_s) {
      t += period_s_;
      Advance(t);
    }
    t_s_ = t_s;
  }
  if (hb_running_) hb_last_s_ = std::floor(t_s / hb_period_s_ + 1e-9) * hb_period_s_;
  for (int fi = 0; fi < 2; ++fi) {
    runtime::FootReading& r = out.foot[fi];
    r.force = held_[fi];
    for (int a = 0; a < 2; ++a) {
      runtime::AxisReading& ar = a == 0 ? r.x : r.z;
      const int axis = 2 * fi + a;
      ar.position_m = foot_[fi].q[a];
      ar.velocity_mps = foot_[fi].v[a];
      ar.limit_min = ar.position_m <= lim_min_[a] + options_.limit_switch_travel_m || limit_override_[axis][0];
      ar.limit_max = ar.position_m >= lim_max_[a] - options_.limit_switch_travel_m || limit_override_[axis][1];
      ar.drive = drive_fault_[axis] ? kSimDriveFault : Health{};
      ar.enabled = ActiveCommand(axis).enable && !drive_fault_[axis];
    }
  }
  out.estop_heartbeat_s = hb_last_s_;
  out.estop_pressed = estop_pressed_;
  out.io = io_;
}

void IdealRig::ResumeHeartbeat() { hb_running_ = true; }

void IdealRig::InjectIoFault(std::uint16_t code, const char* cause_name) {
  io_ = code == 0 ? Health{} : Health{HealthLevel::kFault, code, cause_name ? cause_name : "injected"};
}

}  // namespace forcebot::sim
