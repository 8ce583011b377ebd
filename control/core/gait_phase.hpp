// Gait phase classification, per foot and for both feet, run at the control rate (1 kHz default).
// Inputs per foot: the vertical force measured on the platform force_z_N (rig z, N; a standing user gives
// force_z_N < 0, the load is -force_z_N), the platform height z_m and the virtual-ground height under the foot
// ground_z_m (rig z, m), the foot's x_m (to tell fore from rear), time t_s. Outputs: phase (stance / swing),
// the debounced events toe_off and heel_strike with their time, and for both feet the support state
// (double stance made explicit).
//
// The paper's rule (section 5): stance while the platform is on the virtual ground, swing above it; an upward
// force in stance past a threshold starts swing. Made robust here:
//   - every force condition has hysteresis (on past its threshold, off only force_hysteresis_N back),
//   - "at ground" has hysteresis in height (on at h <= tol, off at h > tol + ground_hysteresis_m),
//   - a condition must hold for debounce_s without a break before it changes the phase,
//   - heel strike is confirmed by force: a load past stance_load_force_N while at ground height,
//   - optional: toe-off on unloading (load below toe_off_unload_force_N) so the user need not pull,
//   - optional: the last foot in stance may not leave it (keep_last_stance_foot).
#pragma once

#include <array>
#include <cstdint>

#include "control/core/types.hpp"

namespace forcebot::control {

struct GaitParams {
  double swing_lift_force_N = 30.0;       // stance -> swing: force_z_N > this (an upward pull on the platform)
  double stance_load_force_N = 60.0;      // swing -> stance: -force_z_N > this at ground height
  double force_hysteresis_N = 5.0;        // a force condition turns off this far back from its threshold
  double toe_off_unload_force_N = 0.0;    // > 0: stance -> swing also when -force_z_N < this (no pull needed)
  double debounce_s = 0.02;               // a condition must hold this long, unbroken
  double ground_contact_tolerance_m = 0.005;  // at ground: z_m - ground_z_m <= this
  double ground_hysteresis_m = 0.005;     // no longer at ground: z_m - ground_z_m > tolerance + this
  bool keep_last_stance_foot = false;     // both feet: a toe-off that would leave no foot in stance waits
  Phase initial_phase = Phase::kStance;
};

// The debounced events that drive the phase machine.
struct GaitEvents {
  bool lift = false;    // toe-off condition confirmed (pull past swing_lift_force_N, or unloaded)
  bool strike = false;  // heel-strike condition confirmed (loaded past stance_load_force_N at ground height)
};

// The transition function of one foot:
//   stance --lift--> swing,   swing --strike--> stance,   anything else keeps the phase.
Phase NextPhase(Phase phase, GaitEvents events) noexcept;

struct GaitFootState {
  Phase phase = Phase::kStance;
  // Hysteretic conditions (each remembers whether it is on).
  bool pull_on = false;
  bool load_on = false;
  bool unload_on = false;
  bool at_ground = true;
  // Debounce: time the condition has held, unbroken, since its onset (negative: not holding).
  double lift_held_s = -1.0;
  double strike_held_s = -1.0;
  double lift_onset_t_s = 0.0;
  double strike_onset_t_s = 0.0;
  double last_change_t_s = 0.0;  // time of the last phase change
};

struct GaitFootInput {
  double force_z_N = 0.0;   // on the platform, rig z (a loaded foot: < 0)
  double z_m = 0.0;         // platform height, rig z
  double ground_z_m = 0.0;  // virtual-ground height under this foot (where it would land), rig z
  double x_m = 0.0;         // platform x, rig x (for fore / rear)
  double t_s = 0.0;
};

struct GaitFootOutput {
  Phase phase = Phase::kStance;
  bool toe_off = false;      // stance -> swing this step
  bool heel_strike = false;  // swing -> stance this step
  double event_t_s = 0.0;    // time of the event (the step that confirmed it), valid when an event is set
  double onset_t_s = 0.0;    // when its condition began (event_t_s - onset_t_s is the debounce latency)
  bool at_ground = true;
  double time_in_phase_s = 0.0;  // since the last phase change
};

// Sets a foot's state to a phase at time t_s (conditions cleared).
void ResetFoot(GaitFootState& s, Phase phase, double t_s) noexcept;

// Updates a foot's hysteretic conditions and debounce timers and returns the confirmed events; does not
// change the phase. (Step = UpdateConditions + NextPhase + bookkeeping.)
GaitEvents UpdateConditions(const GaitParams& p, GaitFootState& s, const GaitFootInput& in, double dt_s) noexcept;

// One foot, on its own.
GaitFootOutput Step(const GaitParams& p, GaitFootState& s, const GaitFootInput& in, double dt_s) noexcept;

// Both feet. Support: which feet are in stance. kDouble: the weight is shared, and the walking algorithm slides
// both stance feet at the same speed; kNone: no foot in stance (the user hangs on the handles or jumps).
enum class Support : std::uint8_t { kNone = 0, kRightOnly = 1, kLeftOnly = 2, kDouble = 3 };

inline const char* SupportName(Support s) noexcept {
  switch (s) {
    case Support::kNone: return "none";
    case Support::kRightOnly: return "right";
    case Support::kLeftOnly: return "left";
    case Support::kDouble: return "double";
  }
  return "unknown";
}

struct GaitPairState {
  PerFoot<GaitFootState> foot{};
};

struct GaitPairInput {
  PerFoot<GaitFootInput> foot{};
};

struct GaitPairOutput {
  PerFoot<GaitFootOutput> foot{};
  Support support = Support::kDouble;
  Foot fore_foot = Foot::kRight;  // the foot with the larger x (ties: right)
  bool toe_off_held = false;  // keep_last_stance_foot held a confirmed toe-off back this step
};

void ResetPair(GaitPairState& s, Phase phase, double t_s) noexcept;

GaitPairOutput Step(const GaitParams& p, GaitPairState& s, const GaitPairInput& in, double dt_s) noexcept;

}  // namespace forcebot::control
