// libFuzzer target: the rig profile loader and validator (control/profile/profile_io.cpp) on arbitrary YAML
// text. The loader reports problems in its result; it must not throw at all. A profile that loads is written
// back and reloaded: the round trip must load again and compare equal.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const forcebot::profile::LoadResult r = forcebot::profile::LoadProfileFromString(text, "fuzz.yaml");
  (void)forcebot::profile::FormatProblems(r.problems, "fuzz.yaml");
  if (!r.ok()) return 0;
  std::string again;
  try {
    again = forcebot::profile::ToYaml(r.profile);
  } catch (const forcebot::InputError&) {
    return 0;  // a provenance note naming a key the profile does not have: reported, not written
  }
  const forcebot::profile::LoadResult back = forcebot::profile::LoadProfileFromString(again, "again.yaml");
  if (!back.ok() || !forcebot::profile::ProfileDifferences(r.profile, back.profile).empty()) std::abort();
  return 0;
}
