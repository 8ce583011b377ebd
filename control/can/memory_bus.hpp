// In-memory CAN bus: the host side is a CanBus, the far side is a set of simulated devices (SimAti,
// SimDrive, an E-stop receiver) that answer as the real ones do. Time is driven by the caller:
// SetTime(now_s) delivers every frame due by now_s to the devices (each answers at the frame's arrival
// time, so an answer to a frame written at t is readable at t + both latencies), then lets each device Tick.
// Frames written by the host reach the devices at t_write + host_to_device_latency_s; frames sent by a
// device reach the host at t_send + device_to_host_latency_s (the host sees that as its receive timestamp).
// Injectable faults (for the fault-path tests): drop, delay, reorder frames matching an id/mask, bus-off.
// Devices do not hear each other (no device in this project needs to). Not real-time code: it allocates.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "control/can/can_bus.hpp"

namespace forcebot::can {

class MemoryBus;

// A simulated node. OnFrame gets every frame the host writes (after the latency); Tick runs once per
// SetTime call after the deliveries. Both may answer through bus.DeviceSend().
class SimDevice {
 public:
  virtual ~SimDevice() = default;
  virtual void OnFrame(const CanFrame& frame, double t_s, MemoryBus& bus) = 0;
  virtual void Tick(double t_s, MemoryBus& bus) = 0;
};

enum class Direction : uint8_t { kToHost, kToDevices, kBoth };

struct FrameFault {
  enum class Kind : uint8_t { kDrop, kDelay, kReorder };
  Kind kind = Kind::kDrop;
  uint32_t id = 0;          // matches when (frame.id & mask) == (id & mask)
  uint32_t mask = 0x7FF;
  Direction direction = Direction::kToHost;
  int count = -1;           // how many frames it applies to (-1: all)
  int skip = 0;             // let this many matching frames pass first
  double delay_s = 0.0;     // kDelay: extra latency
  double from_t_s = 0.0;    // active from this bus time on
};

class MemoryBus : public CanBus {
 public:
  explicit MemoryBus(std::string name = "memory", double bitrate_bps = 1e6);

  // ---- wiring and time ----
  void Attach(SimDevice* device);            // not owned
  void SetTime(double now_s);                // deliver due frames to devices, tick devices
  double Now() const { return now_s_; }
  double host_to_device_latency_s = 0.0;
  double device_to_host_latency_s = 50e-6;

  // ---- host side (CanBus) ----
  bool TryRead(CanFrame& out) override;
  bool TryWrite(const CanFrame& frame) override;
  BusState State() const override { return state_; }
  BusStats Stats() const override { return stats_; }
  bool Restart() override;
  const char* Name() const override { return name_.c_str(); }

  // ---- device side ----
  void DeviceSend(const CanFrame& frame);    // stamped with the device clock (arrival time of the frame being answered)

  // ---- fault injection ----
  void AddFault(const FrameFault& fault) { faults_.push_back({fault, 0, 0}); }
  void ClearFaults() { faults_.clear(); }
  // Go bus-off now: writes are refused, nothing is delivered either way, an error frame
  // (CAN_ERR_BUSOFF) is queued for the host. If `restart_fails`, Restart() keeps failing.
  void InjectBusOff(bool restart_fails = false);
  // Error-passive / warning (an error frame with CAN_ERR_CRTL is queued for the host).
  void InjectErrorState(BusState state);

  // ---- observation ----
  // Every frame that went over the wire (both directions, after faults), with its wire time: for tests
  // and for writing candump captures.
  struct WireRecord {
    CanFrame frame;
    bool from_host = false;
  };
  void EnableTrace(bool on) { trace_on_ = on; }
  const std::vector<WireRecord>& Trace() const { return trace_; }
  // Host frames written since the last call (for tests that watch what the host sends).
  size_t PendingToHost() const { return to_host_.size(); }
  // Frames that went over the wire (both directions, after faults; error frames not counted), by data length
  // 0..8: with a frame-length rule (bus_plan.hpp) this gives the bus load measured on the wire.
  const uint64_t* WireFramesByDlc() const { return wire_by_dlc_; }

 private:
  struct Pending {
    CanFrame frame;
    double due_s;
    uint64_t seq;
  };
  struct ActiveFault {
    FrameFault f;
    int seen;
    int applied;
  };
  // Apply the fault rules to a frame entering the wire in `dir`. Returns false if dropped; may add delay;
  // may set `hold` (reorder: keep it back until the next frame in that direction).
  bool ApplyFaults(Direction dir, const CanFrame& frame, double& due_s, bool& hold);
  void Enqueue(std::deque<Pending>& q, const CanFrame& f, double due_s);
  void QueueErrorFrame(uint32_t err_class, uint8_t d1);

  std::string name_;
  double bitrate_bps_;
  double now_s_ = 0.0;
  double device_time_s_ = 0.0;  // the clock devices send with (delivery time inside SetTime)
  uint64_t seq_ = 0;
  BusState state_ = BusState::kErrorActive;
  bool restart_fails_ = false;
  BusStats stats_;
  std::vector<SimDevice*> devices_;
  std::deque<Pending> to_devices_;
  std::deque<Pending> to_host_;
  std::vector<ActiveFault> faults_;
  bool held_to_host_valid_ = false, held_to_dev_valid_ = false;
  Pending held_to_host_{}, held_to_dev_{};
  bool trace_on_ = false;
  std::vector<WireRecord> trace_;
  uint64_t wire_by_dlc_[9] = {};
};

}  // namespace forcebot::can
