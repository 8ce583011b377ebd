// `forcebot rig --backend can`: the real controller on the real gantries over SocketCAN. Reads the rig profile
// and its `bus:` layout, refuses a layout over its load budget, opens one raw CAN socket per bus of the layout,
// starts the rig (interfaces and bitrates checked, every node answers with its serial, configured, sensors tared
// with the user off the platforms, drives enabled; --dry-run stops before enabling), runs the controller at the
// profile's period in real time until --duration (0: until SIGINT / SIGTERM), and ends every run through the
// supervisor's safe stop (decelerate, hold), then the ordered shutdown (wait for the platforms to unload,
// disable in order). Writes DIR/can_report.json and DIR/log.csv (the rig log, first 120 s).
// Exit: 0 a clean run; 2 bad input or buses that cannot be opened (no AF_CAN, no such interface); 1 the start-up
// failed (nothing was enabled); 3 the run ended in a safe stop by a fault, or the drives were left holding.
#pragma once

#include <string>

#include "tools/cli/vr_session.hpp"

namespace forcebot::cli {

struct RigCanOptions {
  std::string profile;        // rig profile with a `bus:` section
  double duration_s = 0.0;    // loop time to run; 0: until a signal
  bool dry_run = false;       // everything but enabling the drives
  std::string out_dir = "out/rig";
  VrFlags vr;                 // --vr-listen: the VR link, hooked into the controller's cycle
};

int RunRigCan(const RigCanOptions& options);

}  // namespace forcebot::cli
