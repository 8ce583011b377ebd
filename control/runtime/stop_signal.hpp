// SIGINT / SIGTERM -> a stop request for a running rig (the default action would end the process with the drives
// moving and the outputs unwritten). The handler only stores into a lock-free atomic; the loop polls it and runs
// the safe stop (decelerate, hold), then the shutdown sequence, then the outputs are written.
#pragma once

#include <atomic>

namespace forcebot::runtime {

// Installs the handlers for SIGINT and SIGTERM (idempotent) and clears the request. Returns the flag to poll.
const std::atomic<bool>* InstallStopSignalHandlers();
// The signal that set the flag (SIGINT, SIGTERM), 0 if none.
int StopSignalNumber();

}  // namespace forcebot::runtime
