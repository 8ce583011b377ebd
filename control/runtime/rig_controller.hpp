// The controller as the loop runs it: the hardware seam's readings in, the controller's pure step
// (control/core) in the middle, the drives' commands out, and one rig-log row per cycle. The same
// object runs against the simulated rig (replay) and the real one (rig --backend can).
// Rate: once per control period. Cycle() never allocates, blocks or throws.
#pragma once

#include <atomic>
#include <limits>

#include "control/core/controller.hpp"
#include "control/runtime/rig_backend.hpp"
#include "control/runtime/rig_log.hpp"

namespace forcebot::runtime {

// Readings -> controller input (no allocation, no judgement). A force reading that never arrived (valid = false)
// is passed on with a stamp of -inf, so the supervisor's sensor watchdog (stale) trips on it. The sensor's health
// and the backend's I/O health are passed on as they are: the supervisor judges them.
void ToControllerInput(const RigReadings& readings, control::ControllerInput& in) noexcept;

// Controller output -> drive commands. Every drive stays enabled while the loop runs: a safe stop
// decelerates and holds (Z never drops); disabling is the shutdown sequence's job, after the hold.
void ToRigCommands(const control::ControllerOutput& out, RigCommands& commands) noexcept;

// One log row from the cycle's readings and output.
RigLogRow MakeLogRow(const RigReadings& readings, const control::ControllerOutput& out) noexcept;

// A slow-path peer's window on the loop (the VR link, control/vr): called inside Cycle, before the step (it may set
// the VR inputs of `in` and ask for a new terrain slope) and after it (it may publish the output). Both run at the
// control rate: no lock, no allocation, no blocking call, no throw. Attach (slow path, outside the loop) tells the
// hook which controller it serves (nullptr: none any more), so its own slow path can make the controller's requests
// (RequestStop) directly.
class RigController;
struct CycleRequests {
  double slope_deg = std::numeric_limits<double>::quiet_NaN();  // a new world slope from here on (0: flat)
};
class CycleHook {
 public:
  virtual ~CycleHook() = default;
  virtual void Attach(RigController* controller) noexcept = 0;
  virtual void BeforeStep(double t_s, control::ControllerInput& in, CycleRequests& requests) noexcept = 0;
  virtual void AfterStep(double t_s, const RigReadings& readings, const control::ControllerOutput& out) noexcept = 0;
};

class RigController {
 public:
  RigController(const control::ControllerParams& params, double t0_s);
  ~RigController();
  RigController(const RigController&) = delete;
  RigController& operator=(const RigController&) = delete;

  // One cycle at loop time t_s: readings -> step -> commands. Returns true (keep looping).
  bool Cycle(double t_s, const RigReadings& readings, RigCommands& commands) noexcept;

  // Requests from the slow path (operator, VR link, signal handler); taken at the next cycle.
  void RequestActivate() noexcept { activate_.store(true, std::memory_order_relaxed); }
  void RequestReset() noexcept { reset_.store(true, std::memory_order_relaxed); }
  // A stop request (operator, signal handler: one atomic store, async-signal-safe; end of run; VR): the
  // supervisor's safe stop with this cause. The first request until the next cycle wins.
  void RequestStop(control::StopCause cause) noexcept {
    stop_.store(static_cast<std::uint8_t>(cause), std::memory_order_relaxed);
  }
  // Limit-switch recovery (operator): jog `axis` off its pressed switch at v_mps (away from it; the supervisor
  // caps the speed and refuses anything its rules do not allow, see supervisor.hpp). Taken at the next cycle.
  void RequestJog(RigAxis axis, double v_mps) noexcept {
    jog_v_mps_.store(v_mps, std::memory_order_relaxed);
    jog_axis_.store(static_cast<int>(axis.Ordinal()), std::memory_order_release);
  }
  // A next-step height from the VR engine (metres above the ground); taken at the next cycle.
  void SetNextStepHeight(double h_m) noexcept { next_step_height_m_.store(h_m, std::memory_order_relaxed); }

  // Slow path, before the loop: the hook called in every Cycle (nullptr: none), attached to this controller until
  // another hook is set or the controller ends. Not owned.
  void SetHook(CycleHook* hook) noexcept;

  const control::ControllerOutput& output() const noexcept { return out_; }
  const control::ControllerParams& params() const noexcept { return params_; }
  const control::ControllerInput& last_input() const noexcept { return in_; }

 private:
  control::ControllerParams params_;
  control::ControllerState state_;
  control::ControllerInput in_{};
  control::ControllerOutput out_{};
  std::atomic<bool> activate_{false}, reset_{false};
  std::atomic<std::uint8_t> stop_{0};
  std::atomic<int> jog_axis_{-1};  // RigAxis::Ordinal() of a pending jog request, -1: none
  std::atomic<double> jog_v_mps_{0.0};
  std::atomic<double> next_step_height_m_;
  CycleHook* hook_ = nullptr;
  control::Terrain base_terrain_;  // the terrain the params were built with (a VR slope is rebased on it)
  void ApplySlope(double slope_deg) noexcept;
};

}  // namespace forcebot::runtime
