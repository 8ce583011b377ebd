// In-memory CAN bus with simulated devices and fault injection (see memory_bus.hpp).
#include "control/can/memory_bus.hpp"

#include <algorithm>
#include <utility>

namespace forcebot::can {

namespace {
bool Matches(const FrameFault& f, Direction dir, const CanFrame& frame) {
  if (f.direction != Direction::kBoth && f.direction != dir) return false;
  return (frame.id & f.mask) == (f.id & f.mask);
}
// A held (reordered) frame is released at the latest this long after it was due.
constexpr double kMaxHold_s = 0.01;
}  // namespace

MemoryBus::MemoryBus(std::string name, double bitrate_bps)
    : name_(std::move(name)), bitrate_bps_(bitrate_bps) {
  (void)bitrate_bps_;
}

void MemoryBus::Attach(SimDevice* device) { devices_.push_back(device); }

void MemoryBus::Enqueue(std::deque<Pending>& q, const CanFrame& f, double due_s) {
  Pending p{f, due_s, seq_++};
  p.frame.t_s = due_s;
  // Keep the queue sorted by due time, stable for equal times.
  auto it = std::upper_bound(q.begin(), q.end(), p,
                             [](const Pending& a, const Pending& b) { return a.due_s < b.due_s; });
  q.insert(it, p);
}

bool MemoryBus::ApplyFaults(Direction dir, const CanFrame& frame, double& due_s, bool& hold) {
  hold = false;
  for (auto& a : faults_) {
    if (now_s_ < a.f.from_t_s || !Matches(a.f, dir, frame)) continue;
    ++a.seen;
    if (a.seen <= a.f.skip) continue;
    if (a.f.count >= 0 && a.applied >= a.f.count) continue;
    ++a.applied;
    switch (a.f.kind) {
      case FrameFault::Kind::kDrop:
        ++stats_.rx_dropped;
        return false;
      case FrameFault::Kind::kDelay:
        due_s += a.f.delay_s;
        break;
      case FrameFault::Kind::kReorder:
        hold = true;
        break;
    }
  }
  return true;
}

bool MemoryBus::TryWrite(const CanFrame& frame) {
  if (state_ == BusState::kBusOff || state_ == BusState::kDown || frame.dlc > 8) {
    ++stats_.tx_refused;
    return false;
  }
  ++stats_.tx_frames;
  CanFrame f = frame;
  f.t_s = now_s_;
  if (trace_on_) trace_.push_back({f, true});
  double due = now_s_ + host_to_device_latency_s;
  bool hold = false;
  if (!ApplyFaults(Direction::kToDevices, f, due, hold)) return true;  // lost on the wire
  ++wire_by_dlc_[f.dlc];
  if (hold && !held_to_dev_valid_) {
    held_to_dev_ = Pending{f, due, 0};
    held_to_dev_valid_ = true;
    return true;
  }
  Enqueue(to_devices_, f, due);
  if (held_to_dev_valid_) {
    Enqueue(to_devices_, held_to_dev_.frame, std::max(due, held_to_dev_.due_s));
    held_to_dev_valid_ = false;
  }
  return true;
}

void MemoryBus::DeviceSend(const CanFrame& frame) {
  if (state_ == BusState::kBusOff || state_ == BusState::kDown) return;
  CanFrame f = frame;
  f.t_s = device_time_s_;
  if (trace_on_) trace_.push_back({f, false});
  double due = device_time_s_ + device_to_host_latency_s;
  bool hold = false;
  if (!ApplyFaults(Direction::kToHost, f, due, hold)) return;
  if (f.dlc <= 8) ++wire_by_dlc_[f.dlc];
  if (hold && !held_to_host_valid_) {
    held_to_host_ = Pending{f, due, 0};
    held_to_host_valid_ = true;
    return;
  }
  Enqueue(to_host_, f, due);
  if (held_to_host_valid_) {
    Enqueue(to_host_, held_to_host_.frame, std::max(due, held_to_host_.due_s));
    held_to_host_valid_ = false;
  }
}

bool MemoryBus::TryRead(CanFrame& out) {
  if (to_host_.empty() || to_host_.front().due_s > now_s_) return false;
  out = to_host_.front().frame;
  to_host_.pop_front();
  if (out.err) {
    ++stats_.error_frames;
  } else {
    ++stats_.rx_frames;
  }
  return true;
}

void MemoryBus::SetTime(double now_s) {
  now_s_ = std::max(now_s_, now_s);
  device_time_s_ = now_s_;
  if (held_to_host_valid_ && now_s_ > held_to_host_.due_s + kMaxHold_s) {
    Enqueue(to_host_, held_to_host_.frame, now_s_);
    held_to_host_valid_ = false;
  }
  if (held_to_dev_valid_ && now_s_ > held_to_dev_.due_s + kMaxHold_s) {
    Enqueue(to_devices_, held_to_dev_.frame, now_s_);
    held_to_dev_valid_ = false;
  }
  // Deliver due frames in order; a device's answer lands in to_host_, never in to_devices_.
  while (!to_devices_.empty() && to_devices_.front().due_s <= now_s_) {
    Pending p = to_devices_.front();
    to_devices_.pop_front();
    if (state_ == BusState::kBusOff || state_ == BusState::kDown) continue;
    // A device answers at the moment the frame reached it, not at the end of the interval.
    device_time_s_ = p.due_s;
    for (SimDevice* d : devices_) d->OnFrame(p.frame, p.due_s, *this);
  }
  device_time_s_ = now_s_;
  for (SimDevice* d : devices_) d->Tick(now_s_, *this);
}

void MemoryBus::QueueErrorFrame(uint32_t err_class, uint8_t d1) {
  CanFrame e;
  e.err = true;
  e.id = err_class;
  e.dlc = 8;
  e.data[1] = d1;
  Enqueue(to_host_, e, now_s_);
}

void MemoryBus::InjectBusOff(bool restart_fails) {
  if (state_ != BusState::kBusOff) ++stats_.bus_off_events;
  state_ = BusState::kBusOff;
  restart_fails_ = restart_fails;
  // Frames still in flight are lost.
  to_devices_.clear();
  to_host_.clear();
  held_to_dev_valid_ = held_to_host_valid_ = false;
  QueueErrorFrame(kErrBusOff, 0);
}

void MemoryBus::InjectErrorState(BusState state) {
  state_ = state;
  uint8_t d1 = 0;
  if (state == BusState::kErrorWarning) d1 = kErrCtrlTxWarning;
  if (state == BusState::kErrorPassive) d1 = kErrCtrlTxPassive;
  if (state == BusState::kErrorActive) d1 = kErrCtrlActive;
  QueueErrorFrame(kErrController, d1);
}

bool MemoryBus::Restart() {
  if (state_ != BusState::kBusOff) return state_ == BusState::kErrorActive;
  if (restart_fails_) return false;
  state_ = BusState::kErrorActive;
  ++stats_.restarts;
  QueueErrorFrame(kErrRestarted, 0);
  return true;
}

}  // namespace forcebot::can
