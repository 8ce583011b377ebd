// libFuzzer target: the candump log parser and the capture decoder (control/can/candump.cpp) on arbitrary text,
// against the shipped profile's bus layout.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "control/can/bus_layout.hpp"
#include "control/can/candump.hpp"
#include "control/common/input_error.hpp"

namespace {
const forcebot::can::BusLayout& Layout() {
  static const forcebot::can::BusLayout layout =
      forcebot::can::LoadBusLayout(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
  return layout;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const auto records = forcebot::can::ParseCandump(in, "fuzz.log");
    forcebot::can::DecodeOptions o;
    o.layout = &Layout();
    o.tare_seconds = size % 2 ? 0.01 : 0.0;
    const forcebot::can::DecodeResult r = forcebot::can::DecodeCandump(records, o);
    std::ostringstream sink;
    forcebot::can::WriteForcesCsv(r, sink);
    forcebot::can::WriteDrivesCsv(r, sink);
  } catch (const forcebot::InputError&) {
  }
  return 0;
}
