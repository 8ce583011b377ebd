// The simulated rig: the runtime's hardware seam (control/runtime/rig_backend.hpp) implemented by a plant
// (Simbody gantry per foot + reflected drivetrain inertia + end stops), four servo drives (drive.hpp), two
// force sensors on rubber layers (force_sensor.hpp) and a virtual user replaying a trial (virtual_user.hpp).
// Rate: Read(t) integrates the physics from the previous Read's time to t with the commands in force (at the
// plant substep, 10 kHz by default), then samples the sensors; Write stores the cycle's commands. A loop of
// Read -> step -> Write at the control rate is closed-loop. Neither allocates or throws; the construction
// (profile + trial, validated, InputError on bad input) allocates everything. Seeded, so a run is
// reproducible bit for bit. Units: m, m/s, N, s; rig axes (x forward, z up); foot 0 right, 1 left;
// axis index 2 foot + (0 x, 1 z).
//
// Plant per foot (two bodies per axis: the gantry's moving mass and the foot plate on the rubber layer):
//   (M + R) a = M a_g + F_act - f(v) + M M^-1_L (F_r + F_ext)       gantry, from Simbody (below)
//   m_p a_p   = F_user - F_r                                        foot plate (+ the leg share)
//   F_r       = k_r (p_p - q) + c_r (v_p - v)                       rubber layer = the force the sensor measures
//                                                                   (on the platform; standing: F_r,z < 0)
// M = diag(m_x, m_z) and a_g (gravity) as Simbody's forward dynamics gives them, R = diag(m_r,x, m_r,z)
// (reflected rotor + gearbox inertia, drive.hpp), f(v) the gantry's Coulomb (tanh-smoothed) + viscous
// friction, m_p = user.leg_mass_kg + foot_plate_mass_kg, k_r, c_r = profile sensor.stiffness/damping (the
// same in shear, x, as in compression, z: an assumption). The rubber rest state is p_p = q (the sensor is
// tared with nothing on the plate: no gravity on the plate body).
// Gantry path (PlantPath): kLinearFromSimbody (default) takes GantryModel::ForwardDynamics apart once at
// construction (unit actuator and load forces at v = 0, exact because the bodies only translate) into
// a = g0 + G (F_act - f(v)) + G_L F_load, G = (M + R)^-1, and checks it against Simbody at moving states;
// kSimbodyPerSubstep calls Simbody's forward dynamics every substep (a = G M a_Simbody; ~6 us per call, so
// ~120 us per cycle: for validation, not for replays).
// Integration: semi-implicit (symplectic) Euler, v += a h then q += v h, all bodies on the same h.
// Substep h = period / n, n = ceil(period / h_max), h_max = min(substep_s, tau_s / 50, 0.1 / w_r,
// 0.2 m_p / c_r): the velocity loop's fast pole (1 + n_p) / tau, the rubber resonance w_r = sqrt(k_r / m_p) and
// its damping all stay well inside the explicit method's range (w h <= 0.1). Profile defaults: h = 0.1 ms.
// End stops at the hard limits (axes.*.limits.min_m / max_m): inelastic (q clamped, velocity into the stop
// zeroed). Limit switches close limit_switch_travel_m before each stop.
// Commands: the command written at cycle k drives the servo from cycle k + d on, d = round(delay_s / period_s)
// (profile velocity_loop.delay_s); d = 0 means the command acts over the interval right after its Write.
// Before d commands have been written the drives hold at 0 velocity, enabled if start_enabled.
// E-stop receiver: a heartbeat every safety.estop_heartbeat_period_s from the start time unless stopped.
// The E-stop button is a signal to the controller here (it does not cut motor power).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_backend.hpp"
#include "design/sim/drive.hpp"
#include "design/sim/force_sensor.hpp"
#include "design/sim/user_motion.hpp"
#include "design/sim/virtual_user.hpp"

namespace forcebot::gantry {
class GantryModel;
}

namespace forcebot::sim {

enum class PlantPath { kLinearFromSimbody, kSimbodyPerSubstep };
enum class LimitSide { kMin, kMax };

struct SimOptions {
  double time_scale = 1.0;                 // K: the trial runs K times slower
  std::uint64_t seed = 1;                  // sensor noise
  double substep_s = 1e-4;                 // upper bound of the plant substep (see h_max)
  DriveOptions drive;
  double foot_plate_mass_kg = 0.3;         // PLA base + straps above the rubber (assumption, not measured)
  double stance_blend_trial_s = 0.03;      // vertical impedance fade at the events, trial time
  double weight_share_ramp_trial_s = 0.05; // weight-share ramp where no plate covers a stance foot, trial time
  double swing_blend_fraction = 0.3;       // share of the swing at each end over which the reference blends
  double trial_start_s = std::numeric_limits<double>::quiet_NaN();  // trial time at start_t_s (NaN: first sample)
  double start_t_s = 0.0;                  // loop time of Start (the first Read should come at this time)
  double limit_switch_travel_m = 0.002;    // a switch closes this far before its end stop
  bool start_enabled = true;               // drives hold (enabled, 0 velocity) until the first commands act
  PlantPath plant = PlantPath::kLinearFromSimbody;
  double coulomb_smoothing_mps = 0.002;    // gantry friction tanh(v / v_s)
};

// Everything the simulation knows (the truth), at the time of the last Read.
struct FootTruth {
  double x_m = 0, z_m = 0, vx_mps = 0, vz_mps = 0;              // platform (gantry sliders)
  double plate_x_m = 0, plate_z_m = 0, plate_vx_mps = 0, plate_vz_mps = 0;  // foot plate (the user's foot)
  double user_fx_N = 0, user_fz_N = 0;      // force the user puts on the plate (virtual user + SetUserForce)
  double sensor_fx_N = 0, sensor_fz_N = 0;  // rubber force on the platform (the sensor's true input)
  double actuator_fx_N = 0, actuator_fz_N = 0;
  double torque_x_Nm = 0, torque_z_Nm = 0;  // motor torque
  double ref_x_m = 0, ref_z_m = 0, ref_vx_mps = 0, ref_vz_mps = 0;  // the user's reference (incl. landing offset)
  bool stance = false;                      // the user's true phase (the trial's stance flag)
  bool weight_share = false;                // stance load from the weight share (no plate)
};

struct SimTruth {
  double t_s = 0;
  FootTruth foot[2];
  double walking_speed_mps = 0;   // the trial's speed / K (constant; 0 without a trial)
  double travel_x_m = 0;          // walking_speed_mps * (t - start); the trial is on flat ground: travel_z = 0
  double travel_z_m = 0;
  bool trial_ended = false;       // past the trial's last sample (the user stands still at it)
  std::uint64_t substeps = 0;     // plant substeps so far
};

class SimRig : public runtime::RigBackend {
 public:
  // No virtual user: the plates carry only SetUserForce. Throws forcebot::InputError on a bad profile/options.
  explicit SimRig(const profile::RigProfile& profile, const SimOptions& options = SimOptions());
  // A virtual user replaying `motion` (empty: as above). Throws forcebot::InputError.
  SimRig(const profile::RigProfile& profile, const UserMotion& motion, const SimOptions& options);
  ~SimRig() override;
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  bool Start(std::string& error) override;
  void Read(double t_s, runtime::RigReadings& out) noexcept override;
  void Write(double t_s, const runtime::RigCommands& commands) noexcept override;
  void Stop() override;

  // --- Set-up and fault injection (tests, scenarios). Safe between Reads; none allocates. ---
  void PlacePlatform(int foot, double x_m, double z_m);        // before Start: where it starts; after: teleport
  void SetUserForce(int foot, double fx_N, double fz_N);        // extra force on the foot plate (manual user)
  void SetExternalForce(int foot, double fx_N, double fz_N);   // push on the platform itself (e.g. into a stop)
  void SetLandingHeight(int foot, double ground_z_m);          // ground z the foot lands on next (terrain)
  void StopHeartbeat();                                        // the E-stop receiver goes silent
  void ResumeHeartbeat();
  void PressEstop(bool pressed);
  void InjectSensorFault(int foot, SensorFault fault);
  void SetSensorStatus(int foot, std::uint32_t status);
  void InjectDriveFault(int axis, bool fault);                 // fault: no torque, drive_fault, not enabled
  void ForceLimitSwitch(int axis, LimitSide side, bool pressed);  // switch reads pressed whatever the position
  void InjectIoFault(std::uint16_t code, const char* cause_name);  // a fault of the I/O, static name; 0 clears

  // --- Truth and model ---
  const SimTruth& truth() const { return truth_; }
  const UserModel& user_model() const { return user_model_; }
  std::string UserModelJson() const;
  bool has_user() const { return has_user_; }
  const PlacedMotion& motion() const { return motion_; }       // empty (n = 0) without a user
  // The user's reference for the foot plate at loop time t_s, with the foot's current landing state (the
  // toe-off offset is fixed at each toe-off, so a future t past the next toe-off is an estimate).
  FootRef ReferenceAt(int foot, double t_s) const noexcept;
  double period_s() const { return period_s_; }
  double substep_s() const { return h_nominal_s_; }
  int delay_cycles(int axis) const { return delay_cycles_[axis % 2]; }  // command transport delay d
  const DriveParams& drive(int axis) const { return drive_params_[axis % 2]; }
  double plate_mass_kg() const { return plate_mass_kg_; }
  // Force the drive must push on each axis to hold the platform still at rest under a plate force
  // (rig axes; +z up): from the plant's linear form.
  Vec2 HoldForce(const Vec2& plate_force_N) const;

 private:
  struct FootState {
    Vec2 q, v;                 // platform
    Vec2 p, u;                 // foot plate
    DriveState drive[2];
    Vec2 user_extra_N, external_N;
    LandingState landing;
    bool was_stance = false;
    UserSample sample;         // the trial at the last substep
    FootRef ref;               // the user's reference at the last substep
    Vec2 user_force_N, actuator_N;
  };

  void Build(const profile::RigProfile& profile, const UserMotion& motion);
  void Substep(double t_s, double h_s) noexcept;
  Vec2 RubberForce(const FootState& f) const noexcept;
  void ResetFoot(int foot, double x_m, double z_m, bool prime_sensor);
  void UpdateTruth(double t_s) noexcept;
  FootRef Reference(const FootState& f, const UserSample& s, double t_rel_s) const noexcept;
  const runtime::AxisCommand& ActiveCommand(int axis) const noexcept;

  profile::RigProfile profile_;
  SimOptions options_;
  bool has_user_ = false;
  PlacedMotion motion_;
  UserModel user_model_;
  UserLawParams law_;
  std::unique_ptr<gantry::GantryModel> gantry_;
  // Linear form a = g0 + G (F_act - f(v)) + GL F_load; M_s the Simbody mass matrix (for the Simbody path).
  double g0_[2] = {0, 0}, G_[2][2] = {{0, 0}, {0, 0}}, GL_[2][2] = {{0, 0}, {0, 0}}, GMs_[2][2] = {{0, 0}, {0, 0}};
  double mr_[2][2] = {{0, 0}, {0, 0}};  // M + R
  DriveParams drive_params_[2];
  std::vector<ForceSensorSim> sensors_;
  FootState foot_[2];
  double start_xz_[2][2] = {{0, 0}, {0, 0}};
  bool placed_[2] = {false, false};

  double period_s_ = 0.001, h_nominal_s_ = 1e-4;
  int delay_cycles_[2] = {0, 0};                // x, z
  std::size_t ring_slots_ = 1;                  // max delay + 1
  std::vector<runtime::AxisCommand> cmd_ring_;  // [slot * 4 + axis]
  std::uint64_t writes_ = 0;
  runtime::AxisCommand initial_cmd_;

  double plate_mass_kg_ = 1.5, k_rubber_ = 2e5, c_rubber_ = 500;
  double limit_min_[2] = {0, 0}, limit_max_[2] = {0, 0};
  bool started_ = false;
  double t_prev_s_ = 0;
  std::uint64_t substeps_ = 0;
  // E-stop and faults
  double hb_period_s_ = 0.1;
  bool hb_running_ = true;
  double hb_last_s_ = 0;
  bool estop_pressed_ = false;
  bool drive_fault_[4] = {false, false, false, false};
  int limit_override_[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};  // 0 none, 1 pressed
  Health io_health_;
  SimTruth truth_;
};

}  // namespace forcebot::sim
