// libFuzzer target: the OpenSim MOT/STO table reader (design/mocap/mot.cpp) on arbitrary bytes.
#include <cstddef>
#include <cstdint>

#include "control/common/input_error.hpp"
#include "design/mocap/mot.hpp"
#include "tests/fuzz/memory_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    const forcebot::mocap::MotData mot = forcebot::mocap::ReadMot(forcebot::fuzz::AsMemoryFile(data, size));
    for (const auto& label : mot.labels) (void)mot.Column(label);
  } catch (const forcebot::InputError&) {
  }
  return 0;
}
