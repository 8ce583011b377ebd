// Safety supervisor: the last word on every command, run at the control rate (1 kHz default).
// Inputs: the requested velocity of the four axes (rig, m/s; indexed by RigAxis, control/common/rig_axes.hpp), their
// measured position (m) and velocity (m/s), limit switches and the drives' health; both force sensors' readings
// (N) and time stamps (s); the E-stop heartbeat time and button; activate / reset requests; time t_s.
// Outputs: the velocity command of each axis (m/s), the mode, the fault code (the first fault since the last
// reset, 0 = none), the stop cause (a request, named by who asked, or a fault), the device's named cause of a
// device fault, the first device warning present, and the masks of present / latched causes.
// Devices report their health (control/common/health.hpp); this supervisor alone judges it: a fault stops the rig,
// a warning is surfaced (SupervisorOutput::warning) and never stops it.
//
// Rules (each trips a fault unless said otherwise):
//   |v_cmd| <= V = min(max_actuator_speed_mps, the axis's max_speed_mps)  (clamp, no fault; the only speed clamp)
//   walk speed <= max_walking_speed_mps                    (clamp, LimitWalkSpeed, no fault)
//   soft limits: toward a limit at distance d, |v_cmd| <= sqrt(2 a_stop d)  (clamp, no fault)
//   |v_measured| > V + overspeed_margin_mps                -> kOverspeed
//   a limit switch                                         -> kLimitSwitch
//   position beyond a hard limit by hard_limit_tolerance_m  -> kOutOfWorkspace
//   E-stop button                                          -> kEstopPressed
//   no heartbeat for more than estop_missed_periods periods -> kEstopHeartbeatLost
//   force reading older than sensor_timeout_s               -> kSensorStale
//   force reading NaN / inf                                -> kSensorInvalid
//   |force| > sensor_max_force_N                           -> kSensorOutOfRange
//   a drive reports a fault (its Fault state, an EMCY)     -> kDriveFault  (the drive's cause named; a cause code
//                                                             that comes after the fault state names it then)
//   more than command_timeout_s between two steps          -> kCommandTimeout
//   position / velocity NaN                                -> kMeasurementInvalid
//   a requested command NaN / inf                          -> kCommandInvalid
//   time not finite or going backward                      -> kBadTime
//   the backend reports an I/O fault (bus off, node lost)   -> kIoFault   (the backend's cause named)
//   a force sensor reports a fault (e.g. an ATI status bit) -> kSensorFault (the sensor's cause named)
//   a VR heartbeat seen, then none for vr_heartbeat_timeout_s -> kVrLinkLost   (NaN heartbeat time: no VR side)
// A stop request (operator, signal, end of run, VR) makes the same safe stop without a fault: stop_cause names
// the request, nothing is latched, and a reset from held is accepted at once.
// A fault starts a SAFE STOP: every axis ramps its command to rest at stop_decel_mps2, then holds (velocity 0,
// drive enabled: Z never drops, the supervisor never asks for a disable). Faults are latched; the first one is
// kept as the reason; reset succeeds only in kHeld and only when no cause is present any more; it leads to
// kInactive, and motion needs an explicit activate.
// Limit-switch recovery (kJogging): held with only kLimitSwitch latched and present, a jog request for an axis whose
// switch is pressed, moving away from that switch (toward the workspace), starts the jog: that axis ramps (at
// stop_decel_mps2) to the requested speed capped at jog_speed_mps, the others hold, the fault stays latched. The jog
// ends once the switch has released and the axis has gone jog_margin_m past the release point (or after
// jog_max_travel_m without a release: a switch that does not open), ramping back to 0 and holding (kHeld): the
// cause is gone and a reset is accepted. Refused (jog_refused) in any other mode or fault state, for an axis whose
// switch is not pressed, or toward the switch. Any other cause during the jog starts the safe stop.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "control/common/health.hpp"
#include "control/core/types.hpp"

namespace forcebot::control {

enum class FaultCode : std::uint8_t {
  kNone = 0,
  kEstopPressed = 1,
  kEstopHeartbeatLost = 2,
  kLimitSwitch = 3,
  kOverspeed = 4,
  kSensorStale = 5,
  kSensorInvalid = 6,
  kSensorOutOfRange = 7,
  kDriveFault = 8,
  kCommandTimeout = 9,
  kOutOfWorkspace = 10,
  kMeasurementInvalid = 11,
  kCommandInvalid = 12,
  kBadTime = 13,
  kIoFault = 14,
  kSensorFault = 15,
  kVrLinkLost = 16,
};
constexpr int kNumFaultCodes = 17;

// "none", "estop_pressed", ... (for logs); "unknown" for a value outside the enum.
const char* FaultName(FaultCode code) noexcept;

// Why the rig stops (or stopped): a request, named by who asked, or a fault (FaultCode names it). A stop request
// is an input, like activate and reset.
enum class StopCause : std::uint8_t { kNone = 0, kOperator = 1, kSignal = 2, kEndOfRun = 3, kVr = 4, kFault = 5 };
// "none", "operator", "signal", "end_of_run", "vr", "fault"; "unknown" outside the enum.
const char* StopCauseName(StopCause cause) noexcept;
// A request is one of kOperator .. kVr (kNone and kFault are not requests).
constexpr bool IsStopRequest(StopCause c) noexcept { return c != StopCause::kNone && c != StopCause::kFault; }

using FaultMask = std::uint32_t;
constexpr FaultMask FaultBit(FaultCode c) noexcept { return c == FaultCode::kNone ? 0u : (1u << static_cast<unsigned>(c)); }
// The lowest-numbered code in a mask (the reported one when several trip in the same step); kNone for 0.
FaultCode FirstFault(FaultMask mask) noexcept;

// Lifecycle: inactive (readable, no motion) -> active -> stopping -> held -> (reset) inactive.
enum class SupervisorMode : std::uint8_t { kInactive = 0, kActive = 1, kStopping = 2, kHeld = 3, kJogging = 4 };

const char* ModeName(SupervisorMode m) noexcept;

struct SupervisorEvents {
  bool fault = false;     // some cause present this step
  bool activate = false;  // activation requested
  bool reset = false;     // reset requested (only counts when no cause is present)
  bool at_rest = false;   // every axis command is 0 (and the axes have settled)
  bool stop = false;      // a stop request (not a fault: nothing latches)
  bool jog = false;       // an accepted jog request (held, only the limit switch latched and present)
  bool jog_done = false;  // the jog has ended (its axis back at rest past the release margin)
};

// The transition function (faults win over everything; reset needs no fault present):
//   inactive: fault or stop -> stopping; activate -> active
//   active:   fault or stop -> stopping
//   stopping: at rest -> held                      (whether or not a cause is still present)
//   held:     reset and no fault -> inactive       (a fault keeps held); jog -> jogging
//   jogging:  fault (other than the jogged limit switch) or stop -> stopping; jog done -> held
SupervisorMode NextMode(SupervisorMode mode, SupervisorEvents events) noexcept;

struct AxisLimits {
  double hard_min_m = -0.5, hard_max_m = 0.5;  // where the limit switches sit
  double soft_min_m = -0.48, soft_max_m = 0.48;
  // This axis's own speed cap (profile axes.<x|z>.limits.max_speed_mps); max_actuator_speed_mps applies too.
  double max_speed_mps = std::numeric_limits<double>::infinity();
};


struct SupervisorParams {
  double max_actuator_speed_mps = 1.0;
  double overspeed_margin_mps = 0.1;   // a measured speed above max + margin is a fault (servo overshoot < margin)
  double max_walking_speed_mps = 0.5;
  double stop_decel_mps2 = 5.0;        // safe stop ramp and the soft-limit braking law
  double estop_heartbeat_period_s = 0.1;
  int estop_missed_periods = 2;
  double sensor_timeout_s = 0.005;
  double sensor_max_force_N = 2000.0;
  double command_timeout_s = 0.01;
  double vr_heartbeat_timeout_s = 0.3; // VR link lost after this long without a heartbeat (once one was seen)
  double hard_limit_tolerance_m = 0.005;
  double rest_speed_mps = 0.02;        // stopping -> held: commands 0 and every |v| below this ...
  double settle_timeout_s = 0.5;       // ... or commands 0 for this long
  double jog_speed_mps = 0.02;         // limit-switch recovery: the jog's speed cap (a slow, deliberate move)
  double jog_margin_m = 0.005;         // ... it goes on this far past the switch's release point
  double jog_max_travel_m = 0.05;      // ... and ends after this travel without a release (a switch stuck closed)
  PerRigAxis<AxisLimits> axis{};
};

struct SupervisorAxisInput {
  double v_request_mps = 0.0;  // from the walking algorithm
  double x_m = 0.0;            // measured position (rig)
  double v_mps = 0.0;          // measured velocity
  bool limit_min = false;      // limit switch at hard_min_m
  bool limit_max = false;
  Health drive;                // the servo drive's own report (its Fault state, EMCY), typed by the backend
};

struct SupervisorSensorInput {
  double force_x_N = 0.0;
  double force_z_N = 0.0;
  double t_s = 0.0;  // time stamp of the reading (same clock as t_s)
  Health health;     // what the sensor says about its reading (its status word, typed by the backend)
};

struct SupervisorInput {
  double t_s = 0.0;
  PerRigAxis<SupervisorAxisInput> axis{};
  PerFoot<SupervisorSensorInput> sensor{};
  double estop_heartbeat_t_s = 0.0;  // time of the last heartbeat (NaN: none yet)
  bool estop_pressed = false;
  Health io;                         // the hardware backend's own I/O (bus, nodes, protocol)
  double vr_heartbeat_t_s = std::numeric_limits<double>::quiet_NaN();  // last VR heartbeat (NaN: no VR side)
  bool activate_request = false;
  bool reset_request = false;
  StopCause stop_request = StopCause::kNone;  // a request (IsStopRequest) makes a safe stop
  bool jog_request = false;          // limit-switch recovery: jog jog_axis off its switch
  RigAxis jog_axis{};
  double jog_v_mps = 0.0;            // ... its requested velocity (sign = direction; capped at jog_speed_mps)
};

struct SupervisorState {
  SupervisorMode mode = SupervisorMode::kInactive;
  FaultCode first_fault = FaultCode::kNone;
  FaultMask latched_mask = 0;
  StopCause stop_cause = StopCause::kNone;  // why the current stop began (cleared by a reset)
  const char* cause_name = "";              // the device's named cause when first_fault is a device fault
  bool cause_coded = false;                 // ... and it came with the device's cause code (not 0)
  PerRigAxis<double> v_cmd_mps{};  // the last command out (the stop ramp starts from it)
  double t_prev_s = 0.0;
  bool has_prev = false;
  double rest_s = 0.0;  // how long every command has been 0 while stopping
  RigAxis jog_axis{};              // the jog (kJogging): axis, target velocity, start, release point, ending
  double jog_v_mps = 0.0, jog_start_m = 0.0, jog_release_m = 0.0;
  bool jog_released = false, jog_ending = false;
};

struct SupervisorOutput {
  PerRigAxis<double> v_cmd_mps{};
  SupervisorMode mode = SupervisorMode::kInactive;
  FaultCode fault = FaultCode::kNone;  // the first latched fault (the reason of a fault stop)
  StopCause stop_cause = StopCause::kNone;  // why the rig is stopping / held (kNone while it is not)
  const char* cause_name = "";         // the device's named cause of a device fault (I/O, sensor, drive)
  Health warning;                      // the first device warning present this step (never stops the rig)
  FaultMask present_mask = 0;          // causes present this step
  FaultMask latched_mask = 0;          // every cause since the last reset
  bool motion_allowed = false;         // active: the requests pass (clamped)
  PerRigAxis<bool> clamped{};  // a speed or soft-limit clamp changed the request
  bool reset_refused = false;          // a reset was asked while a cause is present
  bool jog_refused = false;            // a jog was asked that the rules above do not allow
};

// Causes present in this input (does not change the state except through the time it reads).
FaultMask CheckFaults(const SupervisorParams& p, const SupervisorState& s, const SupervisorInput& in) noexcept;

// V: the speed an axis may be commanded, min(max_actuator_speed_mps, the axis's max_speed_mps).
double AxisSpeedLimit(const SupervisorParams& p, const AxisLimits& lim) noexcept;

// clamp(v_walk, 0, max_walking_speed_mps).
double LimitWalkSpeed(const SupervisorParams& p, double walk_speed_mps) noexcept;

// The active-mode command law of one axis:
//   v = clamp(v_req, -V, V)                     (V = AxisSpeedLimit)
//   v <= sqrt(2 a (soft_max - x))  (0 at / past the limit),  v >= -sqrt(2 a (x - soft_min))
double LimitAxisCommand(const SupervisorParams& p, const AxisLimits& lim, double v_request_mps, double x_m) noexcept;

// Stop ramp of one axis: v(k) = v(k-1) - sign(v(k-1)) min(|v(k-1)|, a T).
double StopRamp(double v_prev_mps, double decel_mps2, double dt_s) noexcept;

void ResetSupervisor(SupervisorState& s) noexcept;

SupervisorOutput Step(const SupervisorParams& p, SupervisorState& s, const SupervisorInput& in) noexcept;

}  // namespace forcebot::control
