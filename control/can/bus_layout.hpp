// The rig's CAN bus layout: the `bus:` section of the rig profile YAML (schema in default_bus.yaml).
// Which buses exist (interface, bitrate, control cycle), which nodes sit on each (CiA 402 drives with
// their PDO maps, ATI NETCANOEM sensors with their poll rate), SYNC, the host heartbeat and the E-stop
// receiver's heartbeat frame. Loaded once at start-up (allocates, throws forcebot::InputError naming
// file:line:column and key); the 1 kHz path only reads the resulting structs.
// Units: bitrate_bps in bit/s, every time in s, ids as 11-bit CAN identifiers / CANopen node ids.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "control/common/rig_axes.hpp"

namespace YAML {
class Node;
}

namespace forcebot::can {

// A CiA 402 / CiA 301 object that may appear in a PDO map.
struct PdoObjectInfo {
  const char* name;   // the YAML spelling
  uint16_t index;
  uint8_t sub;
  uint8_t bits;
};
// The mappable objects this project uses: controlword 0x6040, target_velocity 0x60FF, statusword 0x6041,
// position_actual 0x6064, velocity_actual 0x606C, digital_inputs 0x60FD, mode_display 0x6061.
const PdoObjectInfo* FindPdoObject(const std::string& name);
const PdoObjectInfo* FindPdoObject(uint16_t index, uint8_t sub);

struct PdoLayout {
  int number = 1;                    // PDO number 1..4 (COB-ID 0x180/0x200 + 0x100 (number-1) + node)
  std::vector<const PdoObjectInfo*> objects;
  int every_cycles = 1;              // TPDO: transmission type n (every n-th SYNC); RPDO: host sends every n cycles
  int Bytes() const;                 // sum of the mapped sizes
};

struct DriveLayout {
  std::string name;                  // e.g. "right_x"
  int node_id = 0;                   // 1..127
  Foot foot = Foot::kRight;
  Axis axis = Axis::kX;
  std::vector<PdoLayout> rpdo;       // host -> drive
  std::vector<PdoLayout> tpdo;       // drive -> host
  double heartbeat_period_s = 0.1;   // drive's producer time (0x1017)
  double heartbeat_timeout_s = 0.25; // host-side consumer time for this drive
  double emcy_budget_hz = 10.0;      // EMCY frames budgeted in the worst case
  int quick_stop_option = 6;         // 0x605A (6: quick-stop ramp, stay in Quick stop active = hold)
  int abort_connection_option = 3;   // 0x6007 (3: quick stop when the host's heartbeat is lost)
  int pdo_timeout_cycles = 5;        // a cyclic TPDO missing this many cycles -> pdo_timeout
  // Drive -> rig axis: x_rig_m = direction * x_drive_m + position_offset_m, v_rig = direction * v_drive, and
  // with direction -1 the negative limit switch (0x60FD bit 0) is the rig's upper one.
  int direction = 1;                 // +1: increasing encoder counts move the platform toward +rig axis
  double position_offset_m = 0.0;    // rig position at encoder count 0 (after homing / the drive's 0x607C)
  // Which TPDO carries an object (nullptr if unmapped), and the RPDO for host commands.
  const PdoLayout* TpdoWith(uint16_t index) const;
  const PdoLayout* RpdoWith(uint16_t index) const;
};

struct AtiLayout {
  std::string name;                  // e.g. "right_ft"
  int base_id = 0;                   // 0..0x7F; frame ids base_id << 4 | opcode
  Foot foot = Foot::kRight;
  int poll_every_cycles = 1;         // READ_SG request every n control cycles
  int calibration = 0;               // active calibration index 0..15
  // Sensor frame -> rig frame (rig: x forward, z up, y = z cross x, i.e. to the user's left):
  //     F_rig[i] = rig_sign[i] * F_sensor[rig_from[i]],   T_rig[i] = rig_sign[i] * T_sensor[rig_from[i]]
  // YAML `rig_axes: [+x, +y, +z]` lists, for rig x, y, z, the signed sensor axis along it. It must be a proper
  // rotation (a signed permutation with determinant +1), so torques map like forces. The ATI reports the load
  // applied to the sensor's tool side; mounted tool side up under the platform a standing user reads F_z < 0.
  int rig_from[3] = {0, 1, 2};
  int rig_sign[3] = {1, 1, 1};
  // Wrench in sensor axes -> rig axes, and back (for simulated sensors).
  void SensorToRig(const double s[6], double r[6]) const;
  void RigToSensor(const double r[6], double s[6]) const;
};

struct EstopLayout {
  bool present = false;
  uint32_t id = 0;                   // 11-bit id of the E-stop receiver's heartbeat frame
  int dlc = 1;                       // byte 0: 0 = run, anything else = stop pressed
  double period_s = 0.1;             // 10 Hz
  int missed_periods = 2;            // lost after this many periods without a frame
};

struct BusEntry {
  std::string name;                  // e.g. "right"
  std::string interface;             // e.g. "can0"
  double bitrate_bps = 1e6;
  double cycle_s = 0.001;
  bool sync = true;
  uint32_t sync_id = 0x080;
  int sync_every_cycles = 1;
  std::vector<DriveLayout> drives;
  std::vector<AtiLayout> ati;
  EstopLayout estop;
  int line = 0;                      // YAML line of the entry (1-based), for messages
};

struct BusLayout {
  std::vector<BusEntry> buses;
  double load_limit = 0.8;           // refuse a bus whose worst-case load is above this
  int host_node_id = 0x7F;           // the host's heartbeat id 0x700 + host_node_id
  double host_heartbeat_period_s = 0.05;
  double host_heartbeat_timeout_s = 0.15;  // consumer time the drives get in 0x1016
  std::string origin;                // file name (for messages)

  const BusEntry* FindBus(const std::string& name_or_interface) const;
};

// Parse the `bus:` mapping. `origin` names the file in errors. Throws InputError.
BusLayout ParseBusLayout(const YAML::Node& bus_section, const std::string& origin);
// Parse a YAML document that has a top-level `bus:` key (a rig profile, or default_bus.yaml).
BusLayout ParseBusLayoutText(const std::string& yaml_text, const std::string& origin);
BusLayout LoadBusLayout(const std::string& path);

// Consistency checks beyond the schema: duplicate node ids / names, colliding frame ids on a bus,
// each (foot, axis) driven once, one ATI per foot, at most one E-stop. Returns problems (empty = fine).
std::vector<std::string> ValidateBusLayout(const BusLayout& layout);

}  // namespace forcebot::can
