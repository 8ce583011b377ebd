// The simulated CAN side of a whole rig, built from a bus layout: one MemoryBus per layout bus with a
// SimDrive per drive (same node ids), a SimAti per sensor (same base ids, a demo calibration and a fixed
// gauge zero offset per foot) and the SimEstop where the layout has one. RigIo runs on it unchanged; its
// wire traces can be written as a candump capture. For tests and for a simulated CAN backend.
// Not real-time code.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/can/bus_clock.hpp"
#include "control/can/bus_layout.hpp"
#include "control/can/memory_bus.hpp"
#include "control/can/sim_ati.hpp"
#include "control/can/sim_drive.hpp"
#include "control/can/sim_estop.hpp"

namespace forcebot::can {

class SimCanDevices {
 public:
  // Drive serials are serial_base + node id; device names "SimDrive <node>"; sensor serials "FT-R-001" /
  // "FT-L-002"; gauge zero offsets {120, -80, 300, -15, 44, -210} (right) and {-60, -80, 300, -15, 44, -210}
  // (left).
  explicit SimCanDevices(const BusLayout& layout, uint32_t serial_base = 1000);
  SimCanDevices(const SimCanDevices&) = delete;
  SimCanDevices& operator=(const SimCanDevices&) = delete;

  std::vector<CanBus*> Buses();
  MemoryBus& Bus(size_t i) { return *buses_[i]; }
  size_t NumBuses() const { return buses_.size(); }
  cia402::SimDrive& Drive(Foot f, Axis a);          // throws std::out_of_range if the layout has none
  ati::SimAti& Ati(Foot f);
  SimEstop* Estop() { return estop_.get(); }
  std::vector<cia402::SimDrive*> Drives();

  void SetTime(double t_s);                           // every bus
  void EnableTrace(bool on);
  // Every traced frame of every bus, in time order, as `candump -l` lines on the layout's interfaces.
  std::string CandumpCapture() const;

 private:
  BusLayout layout_;
  std::vector<std::unique_ptr<MemoryBus>> buses_;
  std::vector<std::unique_ptr<cia402::SimDrive>> drives_;
  std::vector<RigAxis> drive_key_;
  std::vector<std::unique_ptr<ati::SimAti>> atis_;
  std::vector<Foot> ati_foot_;
  std::unique_ptr<SimEstop> estop_;
};

// The simulated bus clock for the CAN backend (bus_clock.hpp): Tick advances every device of the SimCanDevices by one
// cycle; in the loop, bus time = loop time + an offset fixed at the first loop cycle after a Tick (so the loop's
// first cycle comes one cycle after the last slow-path one), and the devices advance to it. `before_step(t)` (if
// set) runs before the devices advance to bus time t: tests change wrenches and inject faults there.
// `after_step(t)` (if set) runs once the devices have taken every frame due by t (RPDOs applied at the SYNC):
// the CAN rehearsal advances its plant there.
// Not real-time code (the memory buses allocate).
class SimCanClock : public BusClock {
 public:
  explicit SimCanClock(SimCanDevices& rig, double t0_s = 0.0) : rig_(rig), t_s_(t0_s) {}
  double Tick(double cycle_s) override;
  double AtLoopTime(double loop_t_s) noexcept override;
  double Now() const noexcept override { return t_s_; }
  std::function<void(double)> before_step;
  std::function<void(double)> after_step;

 private:
  void Advance(double t_s) noexcept;
  SimCanDevices& rig_;
  double t_s_;
  double cycle_s_ = 0.001;
  double offset_s_ = 0.0;
  bool in_loop_ = false;
};

}  // namespace forcebot::can
