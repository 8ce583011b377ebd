// The ideal-gantry rig: a light runtime::RigBackend for large property runs (the random fault schedules,
// fault_schedule.hpp), with the same virtual user (virtual_user.hpp) and the same fault-injection calls as the
// simulated rig (sim_rig.hpp), but no Simbody, no servo model and no rubber layer. Rate: one Read per control
// cycle, integrated at the control period (a gap is integrated period by period). Read/Write never allocate or
// throw; the constructor (profile + trial placement) allocates. Units: m, m/s, N, s; rig axes (x forward, z up).
//
// Each healthy axis follows its command through the profile's velocity loop, a first-order lag behind a
// transport delay of d = round(delay_s / period_s) cycles (gain = velocity_loop.gain):
//   v(k+1) = v(k) + (1 - e^(-T / tau)) (gain v_cmd(k - d) - v(k)),   q(k+1) = q(k) + T v(k+1)
// A faulted drive gives no torque, so its axis is limp: the user's force and gravity accelerate it alone
//   x: m_x a = F_user,x            z: m_z a = F_user,z - m_z g     (m = the axis's mechanics.moving_mass_kg)
// End stops at the hard limits (q clamped, velocity into the stop zeroed); the limit switches close
// limit_switch_travel_m before them. The foot plate is the platform (no rubber, no plate dynamics): the sensor reads
// the virtual user's force F_user = UserForce(ref, q, v) with the profile's sensor latency in whole cycles and no
// noise. E-stop heartbeat every estop_heartbeat_period_s unless stopped.
#pragma once

#include <cstdint>
#include <vector>

#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_backend.hpp"
#include "design/sim/force_sensor.hpp"
#include "design/sim/sim_rig.hpp"
#include "design/sim/user_motion.hpp"
#include "design/sim/virtual_user.hpp"

namespace forcebot::sim {

struct IdealRigOptions {
  double time_scale = 1.0;                 // K: the trial runs K times slower
  double trial_start_s = 0.0;              // trial time at loop time 0
  double limit_switch_travel_m = 0.002;    // a switch closes this far before its end stop
};

class IdealRig : public runtime::RigBackend {
 public:
  // Throws forcebot::InputError on a bad profile (non-positive period, lag, masses) or motion.
  IdealRig(const profile::RigProfile& profile, const UserMotion& motion, const IdealRigOptions& options);

  bool Start(std::string& error) override;
  void Read(double t_s, runtime::RigReadings& out) noexcept override;
  void Write(double t_s, const runtime::RigCommands& commands) noexcept override;
  void Stop() override {}

  // The same injection calls as SimRig (sim_rig.hpp).
  void StopHeartbeat() { hb_running_ = false; }
  void ResumeHeartbeat();
  void PressEstop(bool pressed) { estop_pressed_ = pressed; }
  void InjectSensorFault(int foot, SensorFault fault) { sensor_fault_[foot & 1] = fault; }
  void SetSensorStatus(int foot, std::uint32_t status) { sensor_status_[foot & 1] = status; }
  void InjectDriveFault(int axis, bool fault) { drive_fault_[axis & 3] = fault; }
  void ForceLimitSwitch(int axis, LimitSide side, bool pressed) {
    limit_override_[axis & 3][side == LimitSide::kMin ? 0 : 1] = pressed;
  }
  void InjectIoFault(std::uint16_t code, const char* cause_name);

 private:
  struct Foot {
    double q[2] = {0, 0}, v[2] = {0, 0};  // platform x, z
    LandingState landing;
    bool was_stance = false;
    double f_N[2] = {0, 0};               // the user's force on the platform at the last step
  };
  void Advance(double t_s) noexcept;       // one period ending at t_s
  const runtime::AxisCommand& ActiveCommand(int axis) const noexcept;

  profile::RigProfile profile_;
  IdealRigOptions options_;
  PlacedMotion motion_;
  UserLawParams law_;
  double period_s_ = 0.001, alpha_[2] = {1, 1}, gain_[2] = {1, 1}, mass_kg_[2] = {1, 1};
  double lim_min_[2] = {0, 0}, lim_max_[2] = {0, 0};
  int delay_[2] = {0, 0};
  std::size_t slots_ = 1;
  std::vector<runtime::AxisCommand> ring_;  // [slot * 4 + axis]
  std::uint64_t writes_ = 0;
  Foot foot_[2];
  int latency_ = 0;
  std::vector<runtime::ForceReading> sensor_ring_;  // [slot * 2 + foot], latency_ + 1 slots
  std::uint64_t samples_ = 0;
  runtime::ForceReading held_[2];          // what the host holds (a frozen sensor keeps it)
  std::uint32_t seq_ = 0;
  double t_s_ = 0;
  double hb_period_s_ = 0.1, hb_last_s_ = 0;
  bool hb_running_ = true, estop_pressed_ = false;
  SensorFault sensor_fault_[2] = {SensorFault::kNone, SensorFault::kNone};
  std::uint32_t sensor_status_[2] = {0, 0};
  bool drive_fault_[4] = {false, false, false, false};
  bool limit_override_[4][2] = {{false, false}, {false, false}, {false, false}, {false, false}};
  Health io_;
};

}  // namespace forcebot::sim
