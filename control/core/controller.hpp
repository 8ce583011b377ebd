// The combined control step for both feet, run at the control rate (profile control.period_s, 1 kHz default):
// gait phase -> heel-strike bookkeeping (terrain step, slope) -> walking speed -> walking algorithm per foot ->
// safety supervisor -> travel.
// Inputs (ControllerInput): per foot the force measured on the platform (rig x/z, N; a standing user gives
// force_z_N < 0) and its time stamp, the platform position (rig, m) and velocity (m/s), limit switches, the drives'
// and the sensor's health; the E-stop heartbeat time and button; the backend's I/O health; activate /
// reset / stop requests; an optional next-step height from VR; time t_s (s).
// Outputs (ControllerOutput): per foot the velocity commands (m/s, after the supervisor), phase and events; the
// walking speed (m/s, >= 0 forward), the user's travel (m, > 0 forward / up), the slope in use, the mode and the
// fault code (0 = none), the stop cause and a device's named cause, the first device warning.
// Parameters are built once from the rig profile (ParamsFromProfile); the state is preallocated; the step
// allocates nothing, throws nothing, reads no clock.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "control/core/gait_phase.hpp"
#include "control/core/speed_estimator.hpp"
#include "control/core/supervisor.hpp"
#include "control/core/types.hpp"
#include "control/core/walking.hpp"
#include "control/profile/rig_profile.hpp"

namespace forcebot::control {

struct ControllerParams {
  double period_s = 0.001;  // nominal; the step uses the measured t_s difference
  GaitParams gait;
  WalkingParams walking;
  SpeedEstimatorParams speed;
  SlopeParams slope;
  SupervisorParams supervisor;
  Terrain terrain;
};

struct FootMeasurement {
  double force_x_N = 0.0;  // on the platform, rig x
  double force_z_N = 0.0;  // on the platform, rig z (standing: < 0)
  double sensor_t_s = 0.0; // time stamp of the force reading
  double x_m = 0.0, z_m = 0.1;          // platform position, rig
  double vx_mps = 0.0, vz_mps = 0.0;    // platform velocity, rig
  bool limit_x_min = false, limit_x_max = false;
  bool limit_z_min = false, limit_z_max = false;
  PerAxis<Health> drive_health;         // each drive's own report (a fault names its cause, e.g. its EMCY code)
  Health sensor_health;                 // the force sensor's own report on this reading
};

struct ControllerInput {
  double t_s = 0.0;
  PerFoot<FootMeasurement> foot{};
  double estop_heartbeat_t_s = 0.0;  // time of the last E-stop heartbeat (NaN: none yet)
  bool estop_pressed = false;
  Health io;                         // the backend's I/O: a fault (bus off, node lost) names its cause
  bool activate_request = false;
  bool reset_request = false;
  StopCause stop_request = StopCause::kNone;  // a stop request (operator, signal, end of run, VR)
  bool jog_request = false;          // limit-switch recovery request (supervisor.hpp) for jog_axis
  RigAxis jog_axis{};
  double jog_v_mps = 0.0;            // ... requested velocity (away from the pressed switch)
  // Optional (VR): height above terrain.ground_z_m of the next step landed; NaN: from the terrain table.
  double next_step_height_m = std::numeric_limits<double>::quiet_NaN();
  // Optional (VR): the loop time of the VR side's last heartbeat (NaN: no VR side). Its stop is stop_request kVr.
  double vr_heartbeat_t_s = std::numeric_limits<double>::quiet_NaN();
};

struct FootOutput {
  double vx_cmd_mps = 0.0;      // to the drives (after the supervisor)
  double vz_cmd_mps = 0.0;
  double vx_request_mps = 0.0;  // from the walking algorithm (before the supervisor)
  double vz_request_mps = 0.0;
  Phase phase = Phase::kStance;
  bool heel_strike = false;
  bool toe_off = false;
  double event_t_s = 0.0;  // time of this step's event (when heel_strike or toe_off)
  double onset_t_s = 0.0;  // when its condition began
  double time_in_phase_s = 0.0;  // since the foot's last phase change
  double ground_z_m = 0.0; // the virtual ground: stance, under the foot; swing, where it will land
};

struct ControllerOutput {
  PerFoot<FootOutput> foot{};
  Support support = Support::kDouble;
  double walk_speed_mps = 0.0;   // user's speed, >= 0 forward
  double platform_vx_mps = 0.0;  // the stance slide, the belt (-walk speed while active, braked at the rear limit)
  double slope = 0.0;            // m_k in use: v_p,z = m_k v_p,x
  double travel_x_m = 0.0;       // user's travel, > 0 forward
  double travel_z_m = 0.0;       // > 0 climbing
  bool standing = false;         // the speed estimator sees a user standing still
  bool user_stopped = false;     // the user stopped walking (speed_estimator.hpp): the belt brakes to rest, holds
  FaultCode fault = FaultCode::kNone;
  StopCause stop_cause = StopCause::kNone;  // why the rig is stopping / held
  const char* cause_name = "";              // a device fault's named cause (static)
  Health warning;                           // the first device warning this cycle (never stops the rig)
  SupervisorMode mode = SupervisorMode::kInactive;
  FaultMask present_mask = 0;
  FaultMask latched_mask = 0;
  int step_index = 0;  // heel strikes so far
  double dt_s = 0.0;   // the period this step used
};

struct ControllerState {
  GaitPairState gait;
  PerFoot<WalkingFootState> walking{};
  SpeedEstimatorState speed;
  SlopeState slope;
  TravelState travel;
  SupervisorState supervisor;
  int step_index = 0;  // heel strikes so far (both feet); the next landing is step step_index
  double t_prev_s = 0.0;
  bool has_prev = false;
};

// The state at time t0_s: both feet in params.gait.initial_phase, on the ground, supervisor inactive.
ControllerState MakeState(const ControllerParams& p, double t0_s = 0.0) noexcept;

// One control cycle.
ControllerOutput Step(const ControllerParams& p, ControllerState& s, const ControllerInput& in) noexcept;

// Maps a (validated) rig profile to the controller's parameters. What the profile does not carry keeps the
// defaults above (force hysteresis, hold gain, push-off assist, bias re-zero, overspeed margin...).
// Throws forcebot::InputError for a string field it does not know (admittance discretisation, speed mode):
// never a silent default. Not for the 1 kHz loop.
ControllerParams ParamsFromProfile(const profile::RigProfile& profile);

// Terrain set-up (outside the loop). Each sets terrain and the matching vertical compensation:
//   flat:   no compensation;
//   slope:  a world slope tan(deg) (walking.hpp, Terrain), compensation estimated at heel strikes (paper 5.2);
//   uneven: per-step heights above ground (the paper's uneven case: no compensation). Throws InputError when
//           count exceeds kMaxTerrainSteps or a height is not finite.
void UseFlatTerrain(ControllerParams& p) noexcept;
void UseSlopeTerrain(ControllerParams& p, double slope_deg) noexcept;
void UseUnevenTerrain(ControllerParams& p, const double* heights_m, int count, bool repeat);

}  // namespace forcebot::control
