// Gait phase classification (per foot and both feet), 1 kHz. See gait_phase.hpp for inputs, outputs, units.
#include "control/core/gait_phase.hpp"

namespace forcebot::control {

Phase NextPhase(Phase phase, GaitEvents events) noexcept {
  if (phase == Phase::kStance) return events.lift ? Phase::kSwing : Phase::kStance;
  return events.strike ? Phase::kStance : Phase::kSwing;
}

void ResetFoot(GaitFootState& s, Phase phase, double t_s) noexcept {
  s = GaitFootState{};
  s.phase = phase;
  s.at_ground = phase == Phase::kStance;
  s.load_on = phase == Phase::kStance;
  s.last_change_t_s = t_s;
}

namespace {

// A hysteretic "x above threshold" condition: on when x > on_above, off when x < off_below (off_below <= on_above).
bool Hysteresis(bool on, double x, double on_above, double off_below) noexcept {
  if (!on && x > on_above) return true;
  if (on && x < off_below) return false;
  return on;
}

// Debounce: held_s = -1 while the condition is false; 0 at its onset; += dt while it stays true.
// Confirmed when held_s >= debounce_s (a 1e-9 s slack absorbs rounding in the sum of periods).
bool Debounce(bool condition, double& held_s, double& onset_t_s, double t_s, double dt_s, double debounce_s) noexcept {
  if (!condition) {
    held_s = -1.0;
    return false;
  }
  if (held_s < 0.0) {
    held_s = 0.0;
    onset_t_s = t_s;
  } else {
    held_s += dt_s;
  }
  return held_s >= debounce_s - 1.0e-9;
}

}  // namespace

// Conditions, with load L = -f_z and height above the virtual ground h = z - z_ground:
//   pull   : on when f_z > F_lift,      off when f_z < F_lift - H
//   load   : on when L > F_load,        off when L < F_load - H
//   unload : on when L < F_unload,      off when L > F_unload + H         (only if F_unload > 0)
//   ground : on when h <= tol,          off when h > tol + H_z
//   lift   = stance and (pull or unload), held debounce_s
//   strike = swing and load and ground,   held debounce_s
GaitEvents UpdateConditions(const GaitParams& p, GaitFootState& s, const GaitFootInput& in, double dt_s) noexcept {
  const double load_N = -in.force_z_N;
  const double h_m = in.z_m - in.ground_z_m;
  s.pull_on = Hysteresis(s.pull_on, in.force_z_N, p.swing_lift_force_N, p.swing_lift_force_N - p.force_hysteresis_N);
  s.load_on = Hysteresis(s.load_on, load_N, p.stance_load_force_N, p.stance_load_force_N - p.force_hysteresis_N);
  if (p.toe_off_unload_force_N > 0.0) {
    // "below" condition: the same hysteresis on -L.
    s.unload_on = Hysteresis(s.unload_on, -load_N, -p.toe_off_unload_force_N,
                             -(p.toe_off_unload_force_N + p.force_hysteresis_N));
  } else {
    s.unload_on = false;
  }
  // at ground is "h below a threshold": hysteresis on -h.
  s.at_ground = Hysteresis(s.at_ground, -h_m, -p.ground_contact_tolerance_m - 1.0e-12,
                           -(p.ground_contact_tolerance_m + p.ground_hysteresis_m));
  GaitEvents ev;
  const bool stance = s.phase == Phase::kStance;
  ev.lift = Debounce(stance && (s.pull_on || s.unload_on), s.lift_held_s, s.lift_onset_t_s, in.t_s, dt_s,
                     p.debounce_s);
  ev.strike = Debounce(!stance && s.load_on && s.at_ground, s.strike_held_s, s.strike_onset_t_s, in.t_s, dt_s,
                       p.debounce_s);
  return ev;
}

namespace {

GaitFootOutput Apply(GaitFootState& s, GaitEvents ev, double t_s) noexcept {
  GaitFootOutput out;
  const Phase before = s.phase;
  s.phase = NextPhase(before, ev);
  if (s.phase != before) {
    out.toe_off = before == Phase::kStance;
    out.heel_strike = before == Phase::kSwing;
    out.event_t_s = t_s;
    out.onset_t_s = out.toe_off ? s.lift_onset_t_s : s.strike_onset_t_s;
    s.last_change_t_s = t_s;
    s.lift_held_s = -1.0;
    s.strike_held_s = -1.0;
  }
  out.phase = s.phase;
  out.at_ground = s.at_ground;
  out.time_in_phase_s = t_s - s.last_change_t_s;
  return out;
}

}  // namespace

GaitFootOutput Step(const GaitParams& p, GaitFootState& s, const GaitFootInput& in, double dt_s) noexcept {
  return Apply(s, UpdateConditions(p, s, in, dt_s), in.t_s);
}

void ResetPair(GaitPairState& s, Phase phase, double t_s) noexcept {
  for (auto& f : s.foot) ResetFoot(f, phase, t_s);
}

// Both feet: each foot's events as above; then, with keep_last_stance_foot, a lift that would leave no foot
// in stance is held back (its condition keeps its debounce time, so it goes the step the other foot lands).
// support = {R in stance} x {L in stance} -> none / right / left / double.
GaitPairOutput Step(const GaitParams& p, GaitPairState& s, const GaitPairInput& in, double dt_s) noexcept {
  GaitPairOutput out;
  PerFoot<GaitEvents> ev{};
  for (Foot f : kFeet) ev[f] = UpdateConditions(p, s.foot[f], in.foot[f], dt_s);
  if (p.keep_last_stance_foot) {
    PerFoot<bool> stance_after{};
    for (Foot f : kFeet) stance_after[f] = NextPhase(s.foot[f].phase, ev[f]) == Phase::kStance;
    if (!stance_after[Foot::kRight] && !stance_after[Foot::kLeft]) {
      for (Foot f : kFeet) {
        if (s.foot[f].phase == Phase::kStance && ev[f].lift) {
          ev[f].lift = false;
          out.toe_off_held = true;
        }
      }
    }
  }
  for (Foot f : kFeet) out.foot[f] = Apply(s.foot[f], ev[f], in.foot[f].t_s);
  const bool r = out.foot[Foot::kRight].phase == Phase::kStance;
  const bool l = out.foot[Foot::kLeft].phase == Phase::kStance;
  out.support = r ? (l ? Support::kDouble : Support::kRightOnly) : (l ? Support::kLeftOnly : Support::kNone);
  out.fore_foot = in.foot[Foot::kLeft].x_m > in.foot[Foot::kRight].x_m ? Foot::kLeft : Foot::kRight;
  return out;
}

}  // namespace forcebot::control
