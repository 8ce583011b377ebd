// libFuzzer target: the OpenSim TRC marker reader (design/mocap/trc.cpp) on arbitrary bytes.
// A clean InputError is the expected answer to bad input; any other exception, a crash or a sanitizer report
// is a finding.
#include <cstddef>
#include <cstdint>

#include "control/common/input_error.hpp"
#include "design/mocap/trc.hpp"
#include "tests/fuzz/memory_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  try {
    const forcebot::mocap::TrcData trc = forcebot::mocap::ReadTrc(forcebot::fuzz::AsMemoryFile(data, size));
    for (const auto& m : trc.markers) (void)trc.GapCount(m.name);
  } catch (const forcebot::InputError&) {
  }
  return 0;
}
