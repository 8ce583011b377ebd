// Input quoted in messages (not real-time): bytes from a file or a flag never reach the terminal raw.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace forcebot {

// A piece of the input as it may appear in a message: printable ASCII as is, any other byte (control, escape,
// binary, UTF-8) as \xNN, and at most max_chars of the input, then "...".
inline std::string Printable(std::string_view s, std::size_t max_chars = 60) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i == max_chars) return out + "...";
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
    }
  }
  return out;
}

}  // namespace forcebot
