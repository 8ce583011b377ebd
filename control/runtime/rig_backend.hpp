// The one hardware seam of the runtime: what a rig backend reads every control cycle and what it is
// told to do. Two backends implement it: the simulated rig (design/sim: Simbody plant + virtual user)
// and the real rig over SocketCAN (control/can). The controller above it does not know which.
// Rate: one Read and one Write per control cycle (1 kHz). Read/Write never block, never allocate,
// never throw; time comes in as an argument. Start/Stop are slow-path (before/after the loop).
// Units: m, m/s, N, N·m, s. Frame: rig axes (x forward, z up). Foot 0 = right, 1 = left;
// axis index = 2 * foot + (0 for x, 1 for z).
#pragma once

#include <cstdint>
#include <string>

#include "control/common/health.hpp"

namespace forcebot::runtime {

struct AxisReading {
  double position_m = 0;        // platform position along the axis, rig frame
  double velocity_mps = 0;      // measured (encoder) velocity
  bool limit_min = false;       // limit switch at the low end of travel pressed
  bool limit_max = false;       // limit switch at the high end pressed
  Health drive;                 // the servo drive's own report: a fault (its Fault state, EMCY) names its cause
  bool enabled = false;         // the drive is in "operation enabled"
};

// The force/torque sensor under one platform: what the user puts ON the platform, rig axes
// (a standing user gives fz_N < 0). Tared on the host before the loop starts.
struct ForceReading {
  double fx_N = 0, fy_N = 0, fz_N = 0;
  double tx_Nm = 0, ty_Nm = 0, tz_Nm = 0;
  double stamp_s = 0;           // when this reading was taken (sensor clock mapped to loop time)
  std::uint32_t seq = 0;        // increments with every new reading (stale detection)
  std::uint32_t status = 0;     // sensor status word as received (for the log), 0 = healthy
  Health health;                // the sensor's own verdict on this reading (its status bits, typed)
  bool valid = false;           // a reading has been received at all
};

struct FootReading {
  AxisReading x, z;
  ForceReading force;
};


struct RigReadings {
  double t_s = 0;
  FootReading foot[2];
  double estop_heartbeat_s = 0; // time of the last E-stop receiver heartbeat
  bool estop_pressed = false;
  Health io;                    // the backend's own I/O (bus off, node lost, SDO abort, ...), with a named cause
};

struct AxisCommand {
  double velocity_mps = 0;      // velocity set-point for the drive's velocity loop
  bool enable = false;          // keep the drive enabled (holding) - a safe stop keeps this true
};

struct RigCommands {
  double t_s = 0;
  AxisCommand axis[4];
};

class RigBackend {
 public:
  virtual ~RigBackend() = default;
  // Slow path: bring the hardware (or simulation) to a state where Read/Write may run. False + reason on failure.
  virtual bool Start(std::string& error) = 0;
  // Fills `out` with the state at loop time t_s (the simulation advances its physics up to t_s here).
  virtual void Read(double t_s, RigReadings& out) noexcept = 0;
  // Sends the commands computed in the cycle that began at t_s.
  virtual void Write(double t_s, const RigCommands& commands) noexcept = 0;
  // Slow path: after the loop. The loop has already brought every axis to rest and holding.
  virtual void Stop() = 0;
};

}  // namespace forcebot::runtime
