// The CAN rehearsal backend (`forcebot rig --backend can-sim`): the real rig's whole CAN backend (control/can's
// CanRigBackend: interface checks, node discovery, SDO configuration, PDO mapping, SYNC, heartbeats, sensor
// calibration read and tare, enable, 1 kHz cycles, shutdown) against the simulated ATI sensors, CiA 402 drives and
// E-stop on the in-memory buses (control/can's SimCanDevices), with the simulated rig (SimRig: Simbody plant, servo
// drives, rubber-layer sensors, virtual user) behind the simulated devices. It is a runtime::RigBackend, so the
// replay job runs it exactly as it runs the simulated rig.
//
// Per loop cycle at loop time t (bus time T = t + the clock's offset), inside CanRigBackend::Read:
//   1. the devices take the host's frames of the last cycle: the drives apply the RPDOs at the SYNC and answer with
//      TPDOs carrying the encoder as sampled at the previous cycle, the sensors answer READ_SG with the wrench
//      sampled then (that is the CANopen cycle: what the host reads at T was measured at the previous SYNC);
//   2. the plant is driven over the last period with each drive's commanded velocity (the target velocity in
//      Operation enabled, the quick-stop ramp, else 0; drive units -> rig: v_rig = direction * counts * m/count)
//      and sampled at t (SimRig::Write then SimRig::Read);
//   3. the samples become the devices' next answers: encoder counts = (x_rig - position_offset_m) / direction /
//      (m/count), limit switches on 0x60FD (swapped when direction = -1), the wrench in sensor axes
//      (AtiLayout::RigToSensor).
// Before the first loop cycle (start-up), after the loop (shutdown) and in a dry run the plant is frozen and the
// user is off the platforms (the sensors read zero load: the tare sees an empty platform, the shutdown's unload wait sees the
// user step off).
// Bus load: frames counted on each in-memory bus over the loop, each at the planner's worst-case length
// (bus_plan.hpp), beside the plan's figure.
// Not real-time code in the strict sense (the in-memory buses allocate); it runs at 1 kHz in real time on this
// machine's budget.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/can/bus_layout.hpp"
#include "control/can/can_backend.hpp"
#include "control/profile/rig_profile.hpp"
#include "control/runtime/rig_io.hpp"
#include "design/sim/sim_rig.hpp"

namespace forcebot::can {
class SimCanDevices;
class SimCanClock;
namespace cia402 {
class SimDrive;
}
namespace ati {
class SimAti;
}
}  // namespace forcebot::can

namespace forcebot::sim {

// One bus's load: planned (worst case, bus_plan.hpp) and measured on the in-memory bus over the loop.
using CanBusLoad = can::BusLoadReport;

class CanRehearsal : public runtime::RigBackend {
 public:
  // `plant` is not owned and must outlive this object; it is started by Start(). `layout` is the profile's `bus:`.
  // Throws InputError for a layout the CAN backend refuses (over budget, no E-stop, an axis without a drive...).
  CanRehearsal(const profile::RigProfile& profile, const can::BusLayout& layout, SimRig& plant, bool dry_run);
  ~CanRehearsal() override;
  CanRehearsal(const CanRehearsal&) = delete;
  CanRehearsal& operator=(const CanRehearsal&) = delete;

  bool Start(std::string& error) override;
  void Read(double t_s, runtime::RigReadings& out) noexcept override;
  void Write(double t_s, const runtime::RigCommands& commands) noexcept override;
  void Stop() override;

  can::CanRigBackend& backend() { return *backend_; }
  // Fault injection (fault schedules): the layout's bus `bus` goes bus-off now (its restart succeeds).
  void InjectBusOff(int bus);
  const can::CanRigBackend& backend() const { return *backend_; }
  // Per bus, valid after Stop().
  const std::vector<CanBusLoad>& bus_load() const { return bus_load_; }
  // The CAN backend's report (buses, nodes, tare, start-up steps, faults, shutdown, force-to-command latency) with
  // the measured bus load beside the plan, typed; Report() is can.json's content (can_json.hpp).
  can::CanReport TypedReport() const;
  nlohmann::json Report() const;

 private:
  struct AxisLink;
  struct SensorLink;
  void PlantStep() noexcept;
  void FeedDevices(bool user_on) noexcept;
  void MeasureBusLoad();

  can::BusLayout layout_;
  SimRig& plant_;
  bool dry_run_ = false;
  std::unique_ptr<can::SimCanDevices> devices_;
  std::unique_ptr<can::SimCanClock> clock_;
  std::unique_ptr<can::CanRigBackend> backend_;
  std::vector<AxisLink> axes_;
  std::vector<SensorLink> sensors_;
  runtime::RigReadings plant_readings_{};
  runtime::RigCommands plant_commands_{};
  bool running_ = false;    // the loop runs: the plant follows the drives, the user is on
  bool have_prev_ = false;  // the plant has been read once in the loop
  double loop_t_s_ = 0, prev_loop_t_s_ = 0;
  double load_t0_s_ = 0;    // bus time of the first loop cycle
  std::vector<std::vector<std::uint64_t>> wire0_;  // per bus, frames by dlc at the first loop cycle
  std::vector<CanBusLoad> bus_load_;
};

}  // namespace forcebot::sim
