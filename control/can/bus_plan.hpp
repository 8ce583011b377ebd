// Bus-load planning: from a BusLayout, every frame each bus carries per control cycle, its worst-case
// length with bit stuffing, the bits per cycle and the load; a check that refuses a bus above the load
// limit (80 % default) and says which frames to move or slow; a text report (JSON: can_json.hpp).
// Worst-case bits of an 11-bit classic data frame with n data bytes (stuff bits counted at their maximum
// over the 34 + 8n stuffable bits, fixed-form fields and 3-bit interframe space included):
//     bits(n) = 8 n + 47 + floor((34 + 8 n - 1) / 4)
// bits per cycle = sum over frames of bits(dlc) * per_cycle;  load = bits per cycle / (bitrate_bps * cycle_s).
// Runs once at start-up (allocates); not in the 1 kHz path.
#pragma once

#include <string>
#include <vector>

#include "control/can/bus_layout.hpp"

namespace forcebot::can {

// Worst-case length in bits of an 11-bit classic frame with `dlc` data bytes (0..8).
int WorstCaseFrameBits(int dlc);

struct PlannedFrame {
  std::string name;      // "sync", "right_x rpdo1", "right_ft read_sg reply A", ...
  std::string owner;     // the device ("sync", "host", "right_x", "right_ft", "estop")
  uint32_t id = 0;
  int dlc = 0;
  double per_cycle = 0;  // frames per control cycle (0.5 = every other cycle)
  int worst_bits = 0;    // WorstCaseFrameBits(dlc)
  double BitsPerCycle() const { return worst_bits * per_cycle; }
};

struct BusPlanEntry {
  std::string name, interface;
  double bitrate_bps = 0, cycle_s = 0;
  std::vector<PlannedFrame> frames;
  double worst_bits_per_cycle = 0;
  double load = 0;       // fraction of the bus (1.0 = full)
};

struct BusPlan {
  std::vector<BusPlanEntry> buses;
  double load_limit = 0.8;
};

BusPlan PlanBuses(const BusLayout& layout);

struct PlanCheck {
  bool ok = true;
  std::vector<std::string> problems;     // "bus right (can0): worst-case load 85.3 % is over the 80 % limit"
  std::vector<std::string> suggestions;  // "poll ATI right_ft every 2 cycles (right: 85.3 % -> 70.0 %)"
};
// Check every bus against layout.load_limit (or `limit` if > 0) and, for each bus over it, suggest changes
// that each alone bring it under: move a sensor or drive to another bus (if that bus stays under), poll a
// sensor less often, send a PDO less often.
PlanCheck CheckPlan(const BusLayout& layout, double limit = -1);
// CheckPlan at the layout's limit; over it, throws InputError naming layout.origin, every problem and suggestion
// ("<origin>: the bus layout is over its load budget, the rig does not start: ...").
void RequireWithinBudget(const BusLayout& layout);

// The plan as JSON: PlanToJson in can_json.hpp (the edge).
// A table per bus for the terminal.
std::string PlanToText(const BusPlan& plan);

}  // namespace forcebot::can
