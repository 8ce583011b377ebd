// Plausibility bounds for command-line values, as CLI11 checks: each runs on the flag's text, before CLI11 converts
// it (so no cast of 1e30 to an integer, no allocation sized by it). A value outside its bound is a parse error,
// exit 2, with the unit and the bound in the message:
//   --subject-mass: 72600 kg is outside 20..300 kg (a person's mass; was it given in grams?)
// Numbers in messages print in %g form (never the 309 digits of DBL_MAX).
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "control/common/printable.hpp"

namespace forcebot::cli {

inline std::string FormatG(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// The whole text as a finite double; false for anything else ("nan", "inf", "1.2.3", "", "5 kg").
inline bool ParseFinite(const std::string& text, double& v) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(v);
}

// A number in [lo, hi] (or (lo, hi] with lo_open) in `unit`; `what` says what the value is, for the message.
inline CLI::Validator Within(double lo, double hi, const std::string& unit, const std::string& what,
                             bool lo_open = false) {
  const std::string range = (lo_open ? "> " + FormatG(lo) + " and <= " : FormatG(lo) + "..") + FormatG(hi) + " " + unit;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (!ParseFinite(text, v)) return "'" + Printable(text) + "' is not a finite number (" + what + ", " + range + ")";
        const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
        if (!ok) return FormatG(v) + " " + unit + " is outside " + range + " (" + what + ")";
        return "";
      },
      range);
}

// A whole number in [lo, hi]: decimal digits only (no sign, no fraction, no exponent), checked before conversion
// (--seed -1 or 2^64 would wrap).
inline CLI::Validator WholeWithin(std::uint64_t lo, std::uint64_t hi, const std::string& what) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
        if (!digits || errno == ERANGE || v < lo || v > hi)
          return "'" + Printable(text) + "' is not a whole number in " + range + " (" + what + ")";
        return "";
      },
      range);
}

// The shared bounds (one place, so size, replay, rig and fit agree).
namespace bounds {
// A person on the rig or in the trial (the profile's user box and sizing rest on it).
inline CLI::Validator SubjectMass() { return Within(20, 300, "kg", "a person's mass in kg; was it given in grams?"); }
// Walking speeds over ground (a trial's, or the speed the rig walks its user at).
inline CLI::Validator WalkingSpeed() { return Within(0, 3, "m/s", "a walking speed, forward", true); }
inline CLI::Validator TimeScale() { return Within(0.1, 100, "", "how many times slower the trial runs"); }
// A run's loop time: > 0; the total cycle budget (the rig log's) is checked once the period is known.
inline CLI::Validator Duration() { return Within(0, 1e6, "s", "the loop time to run", true); }
inline CLI::Validator CutoffHz() { return Within(0.5, 100, "Hz", "the marker low-pass cutoff, below the trial's Nyquist rate"); }
inline CLI::Validator DesignMass() { return Within(20, 300, "kg", "the design user's mass"); }
inline CLI::Validator RampSeconds() { return Within(0, 1, "s", "the load ramp at stance transitions", true); }
inline CLI::Validator TareSeconds() { return Within(0, 60, "s", "the tare window at the start of the capture"); }
inline CLI::Validator Seed() { return WholeWithin(0, UINT64_MAX, "the sensor-noise seed"); }
}  // namespace bounds

}  // namespace forcebot::cli
