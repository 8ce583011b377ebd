// Number formatting for the CAN backend's messages and reports (slow path only).
#pragma once

#include <cstdio>
#include <string>

namespace forcebot::can {

inline std::string FmtG(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

inline std::string FmtF(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

}  // namespace forcebot::can
