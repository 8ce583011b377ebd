// Random fault schedules: a property test of the real controller (control/runtime's RigController around
// control/core) against a simulated rig, with faults from the supervisor's catalog injected at random times and in
// random combinations, for random users and the shipped trials. Slow path (allocates; not the 1 kHz step).
//
// A schedule (GenerateSchedule, reproducible from its seed) is a short stretch of loop time starting mid-walk:
//   a trial (of the given list), a walking speed in [0.30, 0.50] m/s (time scale K = trial speed / it), a start
//   inside the trial, a user (mass 50-120 kg; leg stiffness and damping anywhere in the profile's user box), and
//   1-3 faults, the first at 0.35-0.65 s (after the controller has picked up the gait), the others within 0.3 s
//   of it. Each fault has an onset time and, unless it is a one-off (a loop stall, time going backwards, a bus-off
//   the backend recovers from), a clear time 0.5-0.9 s after the first onset (1 in 10 never clears). The loop activates at 0 s; once held, a reset is requested while a cause is
//   still present; after every cause has cleared (plus 0.15 s for a heartbeat to arrive), another. The run ends
//   0.1 s after that, or at 2.5 s.
// Where a fault enters (FaultKind): the plant itself (E-stop, heartbeat, limit switch, sensor frozen / NaN /
// status bits, drive fault with no torque, an I/O fault report, bus-off on a simulated CAN bus), the readings
// between the backend and the controller (a lying encoder: overspeed, out of workspace, NaN; a sensor reading out
// of range or late), or the loop's clock (a stall longer than the command timeout, time going backwards).
// kCommandInvalid has no entry: a NaN request can only come from inside the controller, whose inputs the other
// rules already judge; supervisor_test.cpp trips it.
//
// Properties checked on every cycle of every schedule (PropertyChecker, against the profile's stated limits and
// each rule's documented condition, not against the supervisor's own flags):
//   limits       every command |v_cmd| <= max_actuator_speed_mps, walk speed <= max_walking_speed_mps; no axis
//                with a working drive reaches a limit switch (kLimitSwitchTravel_m before its end stop; when the
//                trial places a foot beyond the soft limits at the start: no further out than it started +
//                SoftLimitOvershoot_m); how far past its soft limit an axis coasts is reported
//                (soft_overshoot_max_m); and, while the controller
//                moves it (active, or stopping with a non-zero command), below max_actuator_speed_mps + overspeed_margin_mps (plant readings,
//                before any corruption; on the CAN rehearsal the plant's truth behind the devices)
//   detection    for each fault, the first cycle k whose delivered input meets the rule's condition (its onset):
//                by cycle k + 1 (within 2 control cycles) the rule's bit is latched and the mode is stopping or held
//   stop         while stopping, no command grows in magnitude or changes by more than stop_decel_mps2 dt per
//                cycle (dt the time since the last cycle, at least T, at most command_timeout_s: the supervisor's
//                own cap after a stall), except onto the soft-limit braking curve sqrt(2 a d); while held every
//                command is 0 (a safe stop decelerates and holds)
//   z_held       Z never drops (ZDropAllowed_m below), for each foot whose Z drive works: from the stop's start,
//                z >= z0 - allowed, and the downward speed never exceeds v0 + kZSagSpeed_mps; v0 = the largest of
//                the downward speed at the stop's start and the downward commands of the 8 cycles before it (the
//                servo may still be converging to the commands in flight)
//   drives_on    every drive is commanded enabled on every cycle, and each working drive reads enabled
//   reset        a reset requested while an injected cause is present (its condition holds), a limit switch /
//                end stop is physically reached, the user really pushes beyond the sensor's range or drags an
//                axis beyond the overspeed limit, or the backend reports an I/O fault of its own is refused (held stays held); one requested once every injected
//                cause has cleared and nothing physical remains is accepted (held -> inactive)
// Z drop, physically: a platform moving down at v0 when the stop begins can at best brake over v0^2 / (2 a_stop);
// the servo follows the ramp one velocity-loop lag and transport delay late (v0 (tau + delay + T)); and a held
// velocity loop yields a little under the user's changing load (kZSag_m = 2 mm); a loop stall during the stop lets the
// drive run on at the set-point in force (at most v0) for the gap. More than the sum is a drop: the platform that
// carries the user's weight gave way. One fault per axis, per sensor and one clock fault per schedule (a second on
// the same device would be masked by the first, not combined with it).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "control/core/controller.hpp"
#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_backend.hpp"
#include "design/sim/user_motion.hpp"

namespace forcebot::sim {

enum class FaultKind : std::uint8_t {
  kEstopPressed,
  kHeartbeatLost,
  kLimitSwitch,          // a switch reads pressed (target axis, side)
  kOverspeedReading,     // the encoder reports 1.5 x the speed cap
  kSensorFrozen,         // no new readings (seq and stamp stop)
  kSensorLate,           // readings arrive with a stamp 3 sensor timeouts old
  kSensorNaN,
  kSensorOutOfRange,     // a reading of 1.25 x the sensor range
  kSensorStatus,         // a status bit (the sensor's own fault report)
  kDriveFault,           // the drive faults: no torque, drive_fault set (target axis)
  kIoFault,              // the backend reports an I/O fault (a bus off, as the simulated rig reports it)
  kBusOff,               // bus-off on a simulated CAN bus (CAN rehearsal only)
  kOutOfWorkspaceReading,  // the encoder reports a position 2 cm beyond the hard limit
  kEncoderNaN,
  kLoopStall,            // one cycle comes 3 command timeouts late (one-off)
  kTimeBackward,         // one cycle's time is 2 periods before the previous one (one-off)
};
constexpr int kNumFaultKinds = 16;
const char* FaultKindName(FaultKind kind) noexcept;
// The supervisor rule the fault must trip.
control::FaultCode ExpectedFault(FaultKind kind) noexcept;
// One-off faults have no clear time (they are gone the cycle after).
constexpr bool IsOneOff(FaultKind k) noexcept { return k == FaultKind::kLoopStall || k == FaultKind::kTimeBackward; }

struct InjectedFault {
  FaultKind kind = FaultKind::kEstopPressed;
  int target = 0;         // foot (sensor faults), axis 0..3 (axis faults), bus (bus-off)
  int side = 0;           // limit switch: 0 min, 1 max
  double onset_s = 0;     // loop time it is injected
  double clear_s = 0;     // loop time it is removed (+inf: never; one-offs: == onset)
};

struct ScheduleUser {
  double mass_kg = 90, leg_stiffness_N_per_m = 2000, leg_damping_Ns_per_m = 60;
};

struct FaultSchedule {
  std::uint64_t seed = 0;
  int trial = 0;                 // index into the trial list
  double walk_speed_mps = 0.4;
  double time_scale = 1;         // trial speed / walk speed
  double trial_start_s = 0;      // trial time at loop time 0
  ScheduleUser user;
  std::vector<InjectedFault> faults;
  double end_s = 2.5;            // the latest end
};

// What the generator draws from.
struct ScheduleSpace {
  std::vector<double> trial_speed_mps;     // per trial
  std::vector<double> trial_t0_s, trial_t1_s;  // per trial: the stretch a schedule may start in (trial time)
  double mass_min_kg = 50, mass_max_kg = 120;
  double k_min_N_per_m = 500, k_max_N_per_m = 8000, c_min_Ns_per_m = 20, c_max_Ns_per_m = 200;
  double walk_min_mps = 0.30, walk_max_mps = 0.50;
  int max_faults = 3;
  bool can = false;  // the CAN rehearsal: a bus-off first, then faults that reach it (limit switch, readings, clock)
};

// The profile's user box and the trials' speeds and durations.
ScheduleSpace SpaceFromProfile(const profile::RigProfile& profile, const std::vector<UserMotion>& trials, bool can);
FaultSchedule GenerateSchedule(const ScheduleSpace& space, std::uint64_t seed);
std::string Describe(const FaultSchedule& s, const std::vector<std::string>& trial_names);

enum class Property : std::uint8_t { kLimits, kDetection, kStop, kZHeld, kDrivesOn, kResetRefused, kResetAccepted };
constexpr int kNumProperties = 7;
const char* PropertyName(Property p) noexcept;

// How far past a soft limit a healthy axis may coast: its command obeys the braking law, and the servo catches up
// with it one lag and delay late, at most at the speed cap: V_max (tau + delay + T) (9 mm on the shipped profile).
double SoftLimitOvershoot_m(const profile::RigProfile& profile, int axis) noexcept;
// Where the simulated rigs' limit switches close: this far before the end stop at the hard limit.
constexpr double kLimitSwitchTravel_m = 0.002;
constexpr double kZSag_m = 0.002;
constexpr double kZSagSpeed_mps = 0.05;
// The Z drop allowed from a stop that begins with the platform moving down at v_down_mps (>= 0).
double ZDropAllowed_m(const profile::RigProfile& profile, double v_down_mps) noexcept;

struct PropertyOutcome {
  bool checked = false;  // the schedule exercised it (e.g. a refused reset needs a cause still present when held)
  bool pass = true;
  std::string why;       // the first violation
};

struct ScheduleResult {
  std::array<PropertyOutcome, kNumProperties> property{};
  long cycles = 0;
  // The fastest an axis moved while the controller commanded it 0 in a stop or hold (the user pushing it against
  // the holding drive; the virtual user walks on through the hold, which a person strapped in would not).
  double held_speed_max_mps = 0;
  double soft_overshoot_max_m = 0;  // furthest a working axis that started inside went past a soft limit
  std::string backend_fault;  // the first I/O fault the backend reported by itself ("" if none)
  bool pass() const {
    for (const auto& p : property)
      if (!p.pass) return false;
    return true;
  }
};

// Fed every cycle by the runner; judges the properties above.
class PropertyChecker {
 public:
  PropertyChecker(const profile::RigProfile& profile, const control::ControllerParams& params,
                  const FaultSchedule& schedule);
  // t_loop_s: the loop's own time (the schedule's clock); t_s: the time the controller was given (differs from
  // t_loop_s when the clock goes backwards); t_prev_s the previous cycle's; plant: the backend's readings;
  // delivered: what the controller got (after reading corruptions); reset_asked: a reset was requested this cycle.
  void Observe(double t_loop_s, double t_s, double t_prev_s, const runtime::RigReadings& plant, const runtime::RigReadings& delivered,
               const control::ControllerOutput& out, const runtime::RigCommands& cmd, bool reset_asked);
  // True while some injected fault's condition holds or a limit is physically reached (the last cycle observed).
  bool CausePresent() const { return cause_present_; }
  bool AllCleared(double t_s) const;
  ScheduleResult Finish();

 private:
  void Fail(Property p, const std::string& why);
  bool Holds(const InjectedFault& f, double t_s, double t_prev_s, const runtime::RigReadings& in) const;

  profile::RigProfile profile_;
  control::ControllerParams params_;
  FaultSchedule schedule_;
  ScheduleResult result_;
  std::vector<long> onset_cycle_;   // per fault: the cycle its condition first held (-1: not yet)
  std::vector<bool> detected_;
  std::array<bool, 4> drive_ok_{};  // never drive-faulted in this schedule
  long cycle_ = 0;
  bool stopping_seen_ = false;
  double z0_[2] = {0, 0}, vdown0_[2] = {0, 0};
  double prev_cmd_[4] = {0, 0, 0, 0};
  double x_start_[4] = {0, 0, 0, 0};
  double stall_extra_m_[2] = {0, 0};  // Z travel a stalled loop allows during the stop (v0 x the gap beyond T)
  std::array<std::array<double, 8>, 2> z_cmd_history_{};  // Z commands before the stop, per foot
  control::SupervisorMode prev_mode_ = control::SupervisorMode::kInactive;
  bool cause_present_ = false;
  std::string backend_fault_;  // the first I/O fault the backend reported by itself (ScheduleResult::backend_fault)
};

enum class PlantKind { kIdeal, kSim, kCanSim };
const char* PlantName(PlantKind k) noexcept;

// Runs one schedule: the plant built for its user and trial, the real controller through RigController at the
// profile's period, faults injected on time, resets requested as above, every cycle judged.
// Throws forcebot::InputError for a bad profile or layout (CAN rehearsal).
ScheduleResult RunSchedule(const profile::RigProfile& profile, const std::string& profile_path,
                           const std::vector<UserMotion>& trials, const FaultSchedule& schedule, PlantKind plant);

// A campaign: `count` schedules on the bulk plant (seeds drawn from `seed`), a sample of `sim_sample` of the same
// schedules re-run on the simulated rig and `can_sample` CAN schedules (bus-off and the faults that reach the CAN
// rehearsal) on the CAN rehearsal, over `jobs` threads. Each schedule's own seed replays it (RunSchedule on
// GenerateSchedule(space, seed)).
struct CampaignOptions {
  long count = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;
  PlantKind bulk = PlantKind::kIdeal;
  long sim_sample = 0;
  long can_sample = 0;
};

struct CampaignFailure {
  PlantKind plant = PlantKind::kIdeal;
  std::uint64_t seed = 0;
  std::string description;
  std::vector<std::string> failed;  // "property: why"
};

// A held axis moving faster than this (the supervisor's rest speed x 5) counts as dragged by the user.
constexpr double kHeldDraggedSpeed_mps = 0.1;

struct PlantTally {
  long schedules = 0, cycles = 0, passed = 0;
  long held_dragged = 0;           // schedules with held_speed_max_mps > kHeldDraggedSpeed_mps
  double held_speed_max_mps = 0;   // over all schedules
  double soft_overshoot_max_m = 0; // over all schedules
  std::array<long, kNumFaultKinds> kinds{};     // faults injected, by kind
  std::array<long, kNumProperties> checked{}, pass{};
  double seconds = 0;                           // wall time of this plant's runs
};

struct CampaignResult {
  CampaignOptions options;
  std::array<PlantTally, 3> plant{};            // by PlantKind
  std::vector<CampaignFailure> failures;        // every failing schedule
};

// The seed of schedule i of a campaign seeded with `seed` (splitmix64 of seed + i: distinct, reproducible).
std::uint64_t ScheduleSeed(std::uint64_t campaign_seed, std::uint64_t i) noexcept;
CampaignResult RunCampaign(const profile::RigProfile& profile, const std::string& profile_path,
                           const std::vector<UserMotion>& trials, const std::vector<std::string>& trial_names,
                           const CampaignOptions& options);

}  // namespace forcebot::sim
