// The loop side of the VR link (forcebot-vr/1): what the 1 kHz loop shares with the WebSocket server thread.
//   loop -> server: a state snapshot per cycle through a triple buffer (one writer, one reader, wait-free; the
//                   reader always gets the latest whole snapshot), heel strikes and toe-offs in a ring inside it.
//   server -> loop: terrain and contact inputs through a bounded single-producer single-consumer queue; the
//                   heartbeat as a counter (never dropped, never queued). A stop is the controller's own request,
//                   RigController::RequestStop(StopCause::kVr), made from the server thread (one atomic store).
// VrLink implements runtime::CycleHook, so it runs inside RigController::Cycle for every backend (sim, can, ...).
// Rate: BeforeStep / AfterStep once per control cycle: no lock, no allocation, no syscall (the publish stamp is
// CLOCK_MONOTONIC through the vDSO). The server-side calls run on the server thread only.
// Units: m, m/s, N, s (loop time t_s; mono_s = CLOCK_MONOTONIC seconds). Foot 0 = right, 1 = left.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <mutex>
#include <vector>

#include "control/runtime/rig_controller.hpp"

namespace forcebot::vr {

// Triple buffer: the writer fills Back() and Publish()es it; the reader calls Update() (true when a newer value
// was published) and reads Front(). Exactly one writer thread and one reader thread.
template <class T>
class TripleBuffer {
 public:
  T& Back() noexcept { return slots_[back_]; }
  void Publish() noexcept { back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex; }
  bool Update() noexcept {
    if (!(middle_.load(std::memory_order_relaxed) & kFresh)) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  const T& Front() const noexcept { return slots_[front_]; }

 private:
  static constexpr unsigned kFresh = 4u, kIndex = 3u;
  std::array<T, 3> slots_{};
  std::atomic<unsigned> middle_{1};
  unsigned back_ = 0, front_ = 2;
};

// Bounded SPSC queue of trivially copyable T (capacity N - 1). TryPush on the producer thread, TryPop on the
// consumer thread; neither blocks nor allocates.
template <class T, std::size_t N>
class SpscQueue {
  static_assert((N & (N - 1)) == 0, "N must be a power of two");

 public:
  bool TryPush(const T& v) noexcept {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t - head_.load(std::memory_order_acquire) >= N - 1) return false;
    items_[t & (N - 1)] = v;
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  bool TryPop(T& v) noexcept {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h == tail_.load(std::memory_order_acquire)) return false;
    v = items_[h & (N - 1)];
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

 private:
  std::array<T, N> items_{};
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

enum class InputKind : std::uint8_t { kStepHeight, kSlope, kContact };

// A VR input for the loop (already validated by the server against the profile's limits).
struct VrInput {
  InputKind kind = InputKind::kStepHeight;
  std::uint8_t foot = 0;        // kStepHeight, kContact
  bool contact = false;         // kContact
  double value = 0;             // kStepHeight: m above the flat virtual ground; kSlope: degrees
  double vr_t_s = 0;            // kContact: the VR side's time of the contact change
};

enum class EventKind : std::uint8_t { kHeelStrike, kToeOff };
struct GaitEvent {
  std::uint8_t foot = 0;
  EventKind kind = EventKind::kHeelStrike;
  double t_s = 0;
};

struct FootSnapshot {
  double x_m = 0, z_m = 0, vx_mps = 0, vz_mps = 0;  // platform, rig frame
  double fx_N = 0, fz_N = 0;                        // measured force on the platform
  bool stance = true;
  double next_step_height_m = std::numeric_limits<double>::quiet_NaN();  // the VR height in use (NaN: none)
};

struct VrSnapshot {
  static constexpr std::size_t kEventRing = 32;
  std::uint64_t seq = 0;        // control cycles published so far
  double t_s = 0;               // loop time of the cycle
  double mono_s = 0;            // CLOCK_MONOTONIC when it was published (latency reference)
  std::array<FootSnapshot, 2> feet{};
  double walk_speed_mps = 0, travel_x_m = 0, travel_z_m = 0;
  std::uint8_t fault = 0;       // control::FaultCode of the first latched fault (0 none)
  std::uint8_t stop_cause = 0;  // control::StopCause of the current stop (0 none)
  std::uint8_t mode = 0;        // control::SupervisorMode
  std::uint64_t event_count = 0;                // events ever published; the last kEventRing are in the ring
  std::array<GaitEvent, kEventRing> events{};   // events[i % kEventRing] is event i
};

// A VR input as the loop took it (for the log): terrain with the loop time it takes effect from, contact beside
// the rig's own detection.
struct InputRecord {
  double t_s = 0;               // loop time it was taken
  InputKind kind = InputKind::kContact;
  std::uint8_t foot = 0;
  double value = 0;             // kStepHeight: m; kSlope: deg
  double vr_t_s = 0;            // kContact: the VR side's stamp
  bool vr_contact = false;      // kContact: what the VR side says
  bool rig_stance = false;      // the rig's gait phase of that foot at that cycle
};

class VrLink final : public runtime::CycleHook {
 public:
  // input_capacity: records kept for the log (preallocated here; more are counted as dropped).
  explicit VrLink(std::size_t input_capacity = 100000);

  // --- loop side (RigController::Cycle, or a log player) ---
  void BeforeStep(double t_s, control::ControllerInput& in, runtime::CycleRequests& requests) noexcept override;
  void AfterStep(double t_s, const runtime::RigReadings& readings, const control::ControllerOutput& out) noexcept override;
  // Slow path (RigController::SetHook and its end): the controller a stop goes to.
  void Attach(runtime::RigController* controller) noexcept override;

  // --- server side ---
  bool PushInput(const VrInput& input) noexcept { return inputs_.TryPush(input); }  // false: queue full
  void Heartbeat() noexcept { heartbeats_.fetch_add(1, std::memory_order_relaxed); }
  // The VR side's stop: the controller's safe stop with cause kVr (before a controller is attached, kept for it).
  void RequestStop() noexcept;
  // The latest snapshot, if one newer than the last call was published.
  const VrSnapshot* TakeSnapshot() noexcept { return snapshots_.Update() ? &snapshots_.Front() : nullptr; }

  // --- after the loop ---
  const std::vector<InputRecord>& inputs() const noexcept { return records_; }
  std::uint64_t inputs_dropped() const noexcept { return records_dropped_; }

 private:
  SpscQueue<VrInput, 256> inputs_;
  std::atomic<std::uint64_t> heartbeats_{0};
  std::mutex controller_mutex_;             // Attach vs the server's RequestStop (never taken by the loop)
  runtime::RigController* controller_ = nullptr;
  bool stop_pending_ = false;               // a stop before any controller was attached
  TripleBuffer<VrSnapshot> snapshots_;
  // loop-side state
  std::uint64_t heartbeats_seen_ = 0;
  double heartbeat_t_s_ = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 2> step_height_m_{std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::quiet_NaN()};
  std::array<bool, 2> stance_{true, true};
  std::array<double, 2> time_in_phase_s_{0, 0};
  bool link_lost_ = false;
  std::uint64_t seq_ = 0, event_count_ = 0;
  std::array<GaitEvent, VrSnapshot::kEventRing> events_{};
  std::vector<InputRecord> records_;
  std::uint64_t records_dropped_ = 0;
};

}  // namespace forcebot::vr
