// One run of the real controller on the CAN backend, as `forcebot rig --backend can` runs it (and the tests, on
// simulated devices): the loop (control/runtime/loop.hpp) at the profile's period, readings -> RigController
// (control/core's controller and safety supervisor) -> commands, with the run's end made safe:
//   - at duration_s, or when *stop_signal turns true (SIGINT / SIGTERM), the controller gets a stop request
//     (StopCause kEndOfRun / kSignal: the supervisor ramps every axis to 0 and holds, drives enabled);
//   - any fault does the same by itself (the supervisor's safe stop);
//   - once the supervisor is held for held_end_s the loop ends; the caller then runs backend.Stop() (unload
//     wait, decelerate, hold, disable in order).
// Rate: the loop's, 1 kHz; the cycle allocates nothing (an observer, if given, is the caller's business).
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "control/can/can_backend.hpp"
#include "control/core/supervisor.hpp"
#include "control/runtime/loop.hpp"
#include "control/runtime/rig_controller.hpp"
#include "control/runtime/rig_log.hpp"

namespace forcebot::can {

struct CanSessionOptions {
  double period_s = 0.001;    // the profile's control.period_s (must equal the bus cycle)
  double duration_s = 10.0;   // loop time before the end-of-run safe stop
  bool activate = true;       // ask the controller to activate at the first cycle (a dry run: false)
  bool realtime = true;       // sleep to the deadlines (the rig) or run as fast as possible (tests)
  double held_end_s = 0.1;    // once held, keep cycling (holding) this long, then end the loop
  double max_stop_s = 3.0;    // after a stop request the loop ends by this time even if never held
};

struct CanSessionResult {
  runtime::LoopStats loop;
  control::FaultCode fault = control::FaultCode::kNone;  // the supervisor's first fault
  control::StopCause stop_cause = control::StopCause::kNone;  // why the run stopped (a request or a fault)
  const char* cause_name = "";     // a device fault's named cause (static, or the backend's buffer)
  control::SupervisorMode mode = control::SupervisorMode::kInactive;  // at the end
  bool ever_active = false;
  bool stop_asked = false;         // by the signal flag or the end of the run
  double stop_asked_t_s = -1.0;    // loop time of the request
  double held_t_s = -1.0;          // loop time the supervisor reached held
  std::string reason;              // the backend's I/O fault description at the end ("" if none)
};

using CycleObserver =
    std::function<void(double t_s, const runtime::RigReadings&, const runtime::RigCommands&, const control::ControllerOutput&)>;

CanSessionResult RunCanSession(CanRigBackend& backend, runtime::RigController& controller,
                               const CanSessionOptions& options, const std::atomic<bool>* stop_signal = nullptr,
                               runtime::RigLog* log = nullptr, const CycleObserver& observe = {});

}  // namespace forcebot::can
