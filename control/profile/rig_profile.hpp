// The rig profile: one YAML file that describes a ForceBot rig to every part of the toolchain.
// design/ writes it (sizing picks the drivetrain, fitting fills the gains), control/ reads it.
// Every number carries its unit in its key; the YAML keys are the field names below.
// Loading validates every field once (type, unit, bounds) and returns the list of problems,
// each naming the key path and why; nothing runs on a profile with a problem.
#pragma once

#include <string>
#include <vector>

namespace forcebot::profile {

// A number's provenance, as written beside it in the YAML (`<key>_source: "..."`, `<key>_verified: false`).
struct SourceNote {
  std::string key;     // full key path, e.g. "axes.x.mechanics.moving_mass_kg"
  std::string source;  // where the number comes from
  bool verified = false;
};

// Motor + gearbox + linear stage of one axis. Output = gearbox shaft.
//   output torque = actuator force * travel_per_rev_m / (2 pi);  output speed = v / travel_per_rev_m
struct Drivetrain {
  std::string motor;                    // catalog id, e.g. "omron_r88m_1l2k030t"
  double motor_rated_torque_Nm = 0;
  double motor_peak_torque_Nm = 0;      // momentary maximum
  double motor_max_speed_rpm = 0;
  double motor_rated_speed_rpm = 0;
  double motor_inertia_kgm2 = 0;        // rotor
  double motor_torque_constant_Nm_per_A = 0;
  double max_inertia_ratio = 0;         // load-to-rotor limit of the motor family
  std::string gearbox;                  // catalog id
  double gear_ratio = 1;                // motor rev per output rev
  double gear_efficiency = 1;
  double gear_inertia_kgm2 = 0;         // referred to the motor (input) side
  double travel_per_rev_m = 0;          // linear travel per output-shaft revolution
  std::string stage;                    // catalog id of the linear stage (data/catalog/linear_stages.yaml); "" = none
  double encoder_counts_per_rev = 8388608;  // 23-bit, motor side
};

// What the axis moves and what resists it (Coulomb + viscous friction).
struct Mechanics {
  double moving_mass_kg = 0;            // X: everything the X stage carries; Z: everything the Z stage carries
  double coulomb_friction_N = 0;
  double viscous_friction_Ns_per_m = 0;
};

// Travel, speed and acceleration limits of one axis, in the rig frame (x forward, z up).
struct Limits {
  double min_m = 0, max_m = 0;          // hard travel (limit switches sit here)
  double soft_margin_m = 0.02;          // soft limits lie this far inside the hard ones
  double max_speed_mps = 1.0;
  double max_accel_mps2 = 20.0;
};

// Velocity servo as the controller sees it: v(s)/v_cmd(s) = gain * e^(-delay s) / (tau s + 1).
struct VelocityLoop {
  double gain = 1.0;
  double tau_s = 0.005;
  double delay_s = 0.002;
  std::string provenance;               // "default", or "fit plant: <log> <date> nrmse=..."
};

// Admittance f -> v_d: m_v dv/dt + c_v v = f.
struct Admittance {
  double mass_kg = 8.0;                 // the paper's hand-tuned values are the defaults
  double damping_Ns_per_m = 4.0;
  // Optional phase-scheduled gains used within transition_window_s of a phase change (<= 0: off).
  double transition_mass_kg = 0;
  double transition_damping_Ns_per_m = 0;
  double transition_window_s = 0;
  std::string discretisation = "zoh";   // "zoh" (exact), "backward_euler", or "forward_euler" (the paper's)
  std::string provenance;
};

struct Axis {
  Drivetrain drivetrain;
  Mechanics mechanics;
  Limits limits;
  VelocityLoop velocity_loop;
  Admittance admittance;
};

struct Workspace {
  double x_range_m = 1.0;
  double z_range_m = 0.5;
  double x_center_m = 0.0;              // rig x of the workspace centre (treadmill-frame trajectories are centred here)
  double ground_z_m = 0.1;              // rig z of the flat virtual ground
  double margin_m = 0.02;               // a trajectory must stay this far inside the workspace
};

struct Walking {
  std::string speed_mode = "fixed";     // "fixed" or "dynamic"
  double speed_mps = 0.4;               // fixed mode
  double max_speed_mps = 0.5;
  double user_mass_kg = 70.0;           // lumped mass for the dynamic speed estimator
  double speed_bias_deadband_N = 5.0;   // |f_x| below this does not accelerate the estimate
  double speed_leak_per_s = 0.0;        // estimate decays toward 0 at this rate when no foot pushes
  double swing_lift_force_N = 30.0;     // upward force in stance that starts swing
  double stance_load_force_N = 60.0;    // downward force that confirms heel strike
  double debounce_s = 0.02;
  double ground_contact_tolerance_m = 0.005;
  // Toe-off also when the foot unloads: -f_z below this in stance (0: off, the paper's pull-only rule).
  double toe_off_unload_force_N = 0.0;
  // Push-off assist: at toe-off a feed-forward velocity (vx, vz) is added to the swing admittance, rising
  // and settling smoothly over the window (window 0: off).
  double push_off_assist_vx_mps = 0.0;
  double push_off_assist_vz_mps = 0.0;
  double push_off_assist_window_s = 0.0;
  // Swing feed-forward gain g (0: off): the x admittance's damping acts relative to the swing velocity the
  // last stance implies (control/core/walking.hpp).
  double swing_feedforward_gain = 0.0;
};

struct Safety {
  double max_actuator_speed_mps = 1.0;
  double max_walking_speed_mps = 0.5;
  double stop_decel_mps2 = 5.0;         // safe stop deceleration; braking distance v^2 / (2 a)
  double estop_heartbeat_period_s = 0.1;
  int estop_missed_periods = 2;         // heartbeat lost for more than this many periods -> stop
  double sensor_timeout_s = 0.005;
  double sensor_max_force_N = 2000.0;   // beyond this a reading is out of range
  double command_timeout_s = 0.01;
  double vr_heartbeat_timeout_s = 0.3;  // VR link (forcebot-vr/1): lost after this long without a heartbeat
};

// Force sensor with the rubber layer between it and the platform (for the simulated rig).
struct SensorModel {
  double stiffness_N_per_m = 2.0e5;
  double damping_Ns_per_m = 500.0;
  double noise_N = 0.5;                 // standard deviation
  double quantisation_N = 0.05;
  int latency_cycles = 1;
};

// The simulated rig's virtual user. Echoed into every output that used it.
struct VirtualUser {
  double mass_kg = 90.0;                // GRF is scaled to this mass
  double leg_stiffness_N_per_m = 2000.0;
  double leg_damping_Ns_per_m = 60.0;
  double leg_stiffness_min_N_per_m = 500.0;   // range "any user" must be stable for (fitting)
  double leg_stiffness_max_N_per_m = 8000.0;
  double leg_damping_min_Ns_per_m = 20.0;
  double leg_damping_max_Ns_per_m = 200.0;
  double leg_mass_kg = 1.2;             // foot + shank share coupled to the platform in swing
};

struct Control {
  double period_s = 0.001;
};

// The VR link (forcebot-vr/1, control/vr).
struct VrLinkSettings {
  // A file holding the token that a link on an address other than 127.0.0.1 needs (control/vr/token.hpp: owner-only
  // mode, first line). Relative to the profile's folder; "": none (FORCEBOT_VR_TOKEN may still give one, and wins).
  std::string token_file;
};

struct RigProfile {
  std::string name = "forcebot";
  std::string generated_by;             // "forcebot size 0.1.0 2026-12-13 ..." or "hand-written"
  double design_user_mass_kg = 90.0;
  Workspace workspace;
  Axis x, z;                            // identical on both gantries
  Control control;
  Walking walking;
  Safety safety;
  SensorModel sensor;
  VirtualUser user;
  VrLinkSettings vr;
  std::vector<SourceNote> sources;
  // The bus layout (`bus:` section) is read by control/can from the same file. The profile loader does not
  // interpret it; it keeps the section verbatim (re-emitted YAML, comments dropped) so that writing a
  // profile (sizing's profile.yaml) does not lose it. Empty when the file has no `bus:` section.
  std::string bus_yaml;
};

}  // namespace forcebot::profile
