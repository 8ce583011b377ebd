// The bus clock of the CAN backend: the time every CAN protocol state machine is handed, on the same clock as the
// frames' receive stamps. Two implementations: CLOCK_MONOTONIC for the real rig (below) and the simulated
// clock of the in-memory buses (SimCanClock, sim_can_devices.hpp).
// Units: s.
#pragma once

#include <time.h>

namespace forcebot::can {

// Where bus time comes from. The protocol layer compares frame receive stamps with "now", so now must be on the
// frames' clock: CLOCK_MONOTONIC for SocketCAN (kernel stamps mapped, socketcan_bus.hpp), the simulated clock for
// MemoryBus (SimCanClock, sim_can_devices.hpp).
class BusClock {
 public:
  virtual ~BusClock() = default;
  // Slow path (Start, Stop): wait for the next cycle boundary and return the bus time then.
  virtual double Tick(double cycle_s) = 0;
  // Loop path: the bus time of the control cycle the loop runs at loop time loop_t_s. Never blocks, allocates
  // or throws (the simulated clock advances its devices here, which is not real-time code).
  virtual double AtLoopTime(double loop_t_s) noexcept = 0;
  // Loop path: the bus time now, for send stamps (the simulated clock: the bus time of the current cycle).
  virtual double Now() const noexcept = 0;
};

// CLOCK_MONOTONIC: Tick sleeps to absolute cycle deadlines (clock_nanosleep TIMER_ABSTIME), AtLoopTime reads the
// clock (the loop has just woken at its own deadline).
class MonotonicBusClock : public BusClock {
 public:
  double Tick(double cycle_s) override;
  double AtLoopTime(double loop_t_s) noexcept override;
  double Now() const noexcept override;

 private:
  timespec deadline_{};
  bool have_deadline_ = false;
};

}  // namespace forcebot::can
