// One run of the controller on the CAN backend (see can_session.hpp).
#include "control/can/can_session.hpp"

#include <memory>

namespace forcebot::can {

CanSessionResult RunCanSession(CanRigBackend& backend, runtime::RigController& controller,
                               const CanSessionOptions& options, const std::atomic<bool>* stop_signal,
                               runtime::RigLog* log, const CycleObserver& observe) {
  CanSessionResult r;
  runtime::LoopOptions lo;
  lo.period_s = options.period_s;
  lo.duration_s = options.duration_s + options.max_stop_s + options.held_end_s + 10 * options.period_s;
  lo.realtime = options.realtime;
  auto timer = std::make_unique<runtime::StepTimer>();  // 400 kB: off the stack
  if (options.activate) controller.RequestActivate();
  auto cycle = [&](double t_s, const runtime::RigReadings& readings, runtime::RigCommands& commands) noexcept {
    const bool signalled = stop_signal && stop_signal->load(std::memory_order_relaxed);
    if (!r.stop_asked && (t_s >= options.duration_s || signalled)) {
      // A stop request is the controller's input: the supervisor's safe stop, its cause named.
      controller.RequestStop(signalled ? control::StopCause::kSignal : control::StopCause::kEndOfRun);
      r.stop_asked = true;
      r.stop_asked_t_s = t_s;
    }
    controller.Cycle(t_s, readings, commands);
    const control::ControllerOutput& out = controller.output();
    if (log) log->Append(runtime::MakeLogRow(readings, out));
    if (observe) observe(t_s, readings, commands, out);
    r.ever_active = r.ever_active || out.mode == control::SupervisorMode::kActive;
    if (out.mode == control::SupervisorMode::kHeld && r.held_t_s < 0) r.held_t_s = t_s;
    if (out.mode != control::SupervisorMode::kHeld) r.held_t_s = -1.0;  // (held is left only by a reset)
    if (r.held_t_s >= 0 && t_s - r.held_t_s >= options.held_end_s) return false;
    if (r.stop_asked && t_s - r.stop_asked_t_s > options.max_stop_s) return false;
    return true;
  };
  r.loop = runtime::RunLoop(backend, cycle, lo, *timer);
  r.fault = controller.output().fault;
  r.stop_cause = controller.output().stop_cause;
  r.cause_name = controller.output().cause_name;
  r.mode = controller.output().mode;
  r.reason = backend.Reason();
  return r;
}

}  // namespace forcebot::can
