// One axis's servo drive in cyclic synchronous velocity mode, as the simulated rig runs it: encoder ->
// velocity PI loop (2-DOF, set-point weighted) -> motor torque (peak-limited) -> current loop (first-order
// lag) -> actuator force on the slider through gear ratio, efficiency and travel per revolution.
// Rate: the plant's substep rate (10 kHz by default, see sim_rig.hpp). Inputs: velocity set-point (m/s),
// enable, true slider position (m). Outputs: actuator force (N), measured velocity (m/s), encoder position (m).
// Pure step: no allocation, no I/O, no exceptions.
//
// Drivetrain (linear units at the slider; N = gear ratio, p = travel per output rev, eta = efficiency):
//   k = 2 pi N / p                                      [rad of motor per m of travel]
//   F_act = eta k tau_m                                 (eta taken as a constant torque loss, both directions)
//   m_r = (J_motor + J_gear) k^2                        (reflected rotor + gearbox inertia, adds to the mass the
//                                                       drive accelerates; no gravity acts on it)
//
// Velocity loop (continuous design, applied at the substep rate; M = the inertia the drive is tuned for,
// M = inertia_scale (m_axis + m_r); n = fast-pole ratio, 4 by default):
//   F_cmd = M [ w_p (b r - v_m) + w_i I ],   I' = r - v_m,
//   w_p = (1 + n) / tau,   w_i = n / tau^2,   b = 1 / (1 + n).
// On the plant M v' = F (friction, gravity and load as disturbances) the loop poles are 1/tau and n/tau; the
// set-point weight b puts the command path's zero at n/tau and cancels the fast pole, so
//   v(s) / r(s) = 1 / (tau s + 1)        (gain 1, exactly the profile's first-order lag),
// while a constant disturbance force F_d is rejected by the integrator (static position stiffness
// M w_i = M n / tau^2: 38 kg, tau = 5 ms, n = 4 gives 6.1e6 N/m). The transport delay (whole control
// cycles) sits before this loop, in the sim's command line (sim_rig.hpp).
// The profile's velocity_loop.gain scales the set-point (r = gain v_cmd: e.g. a travel-per-rev mismatch
// between the controller's units and the drive's), so a fitted gain != 1 can be simulated; 1 by default.
// Discrete form per substep h:
//   r = clamp(gain v_cmd, +-v_max),  e = r - v_m
//   tau_cmd = clamp(F_cmd / (eta k), +-tau_peak);  I += e h unless tau_cmd is clamped and e pushes further
//   tau_m += (1 - exp(-h / tau_c)) (tau_cmd - tau_m)      (current loop, exact for a held tau_cmd)
//   encoder: counts = round(q / res), res = p / (N counts_per_rev);  v_m = (counts - counts_prev) res / h
// Disabled or faulted: tau_m = 0, I = 0 (no torque at all: a loaded Z axis falls).
#pragma once

#include <cstdint>

#include "control/common/health.hpp"
#include "control/profile/rig_profile.hpp"

namespace forcebot::sim {

// What a simulated drive with an injected fault reports (no EMCY code: the simulation has none).
inline constexpr Health kSimDriveFault{HealthLevel::kFault, 0, "sim_drive_fault"};

struct DriveOptions {
  double fast_pole_ratio = 4.0;       // n above
  double current_loop_tau_s = 2.5e-4; // torque (current) loop time constant; assumption (~640 Hz bandwidth)
  double inertia_scale = 1.0;         // the drive's inertia setting relative to the true m_axis + m_r (1 = exact)
};

struct DriveParams {
  double force_per_torque_N_per_Nm = 0;  // eta k
  double k_rad_per_m = 0;                // k = 2 pi N / p
  double reflected_mass_kg = 0;          // m_r
  double tuned_mass_kg = 0;              // M
  double peak_torque_Nm = 0;
  double max_speed_mps = 0;              // motor max speed at the slider
  double w_p_per_s = 0, w_i_per_s2 = 0, b = 1;
  double current_loop_tau_s = 0;
  double encoder_resolution_m = 0;
  double tau_s = 0;                      // the target closed-loop lag
  double gain = 1;                       // set-point gain (profile velocity_loop.gain)
};

// Builds the drive of one axis from the profile. moving_mass_kg is the gantry mass the axis moves.
// Throws forcebot::InputError naming the key ("axes.z.drivetrain.travel_per_rev_m = 0: must be > 0").
DriveParams DriveParamsFromAxis(const profile::Axis& axis, const char* axis_key, const DriveOptions& options);

struct DriveState {
  double integral_m = 0;        // I: integrated velocity error
  double torque_Nm = 0;         // actual motor torque (after the current loop)
  double torque_cmd_Nm = 0;     // last torque demand (after the peak limit)
  std::int64_t counts = 0;      // encoder, motor side
  double velocity_mps = 0;      // measured velocity v_m
  bool enabled = false;
  bool fault = false;
  bool saturated = false;       // last demand hit the peak torque
  double alpha_h_s = -1, alpha = 1;  // cached current-loop factor for substep alpha_h_s
};

// Resets the encoder to position q_m (velocity 0) and presets the integrator so the drive, enabled, holds a
// static force hold_N (what the actuator must push to keep the slider still; +z up).
void DriveReset(const DriveParams& p, DriveState& s, double q_m, double hold_N, bool enabled) noexcept;

// Reads the encoder at the true position q_m after a substep of h_s: updates counts and v_m.
void DriveMeasure(const DriveParams& p, DriveState& s, double q_m, double h_s) noexcept;

// One substep of the velocity loop and current loop; returns the actuator force (N) for the next substep.
// enable = false or s.fault: no torque. v_cmd_mps: the (already delayed) set-point.
double DriveStep(const DriveParams& p, DriveState& s, double v_cmd_mps, bool enable, double h_s) noexcept;

inline double DrivePosition_m(const DriveParams& p, const DriveState& s) {
  return static_cast<double>(s.counts) * p.encoder_resolution_m;
}

}  // namespace forcebot::sim
