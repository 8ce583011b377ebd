// libFuzzer target: the rig-log CSV reader (control/runtime/rig_log.cpp) on arbitrary bytes, with and without
// required columns.
#include <cstddef>
#include <cstdint>

#include "control/common/input_error.hpp"
#include "control/runtime/rig_log.hpp"
#include "tests/fuzz/memory_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  forcebot::runtime::RigLogReadOptions o;
  if (size % 2) o.required = {"t_s", "r_x_m", "r_vx_cmd_mps"};
  try {
    const auto table = forcebot::runtime::ReadRigLogCsv(forcebot::fuzz::AsMemoryFile(data, size), o);
    for (const auto& name : table.names) (void)table.Column(name);
  } catch (const forcebot::InputError&) {
  }
  return 0;
}
