// Where the VR link's token comes from (server.hpp: any address other than 127.0.0.1 needs one): the environment
// variable FORCEBOT_VR_TOKEN if it is set, else the file the rig profile names in vr.token_file. The file holds the
// token on its first line and must be readable by its owner only (mode 0600 or 0400, as ssh asks of a key), so a
// token is never in a file others can read and never in a profile that is copied into outputs. A token is at
// least kMinVrTokenChars printable ASCII characters without spaces (a shorter one is guessable). Offline (start-up).
#pragma once

#include <cstddef>
#include <string>

namespace forcebot::vr {

constexpr std::size_t kMinVrTokenChars = 16;

struct VrToken {
  std::string token;   // empty: none given
  std::string source;  // "FORCEBOT_VR_TOKEN", the file's path, or ""
};

// env_value: getenv("FORCEBOT_VR_TOKEN") (nullptr: unset). token_file: the profile's vr.token_file ("": none).
// Throws forcebot::InputError naming the variable or the file: unreadable, readable by group or others, empty,
// too short, or with characters outside printable ASCII.
VrToken ResolveVrToken(const char* env_value, const std::string& token_file);

}  // namespace forcebot::vr
