// Gap filling in marker trajectories. Offline, on a whole record.
// Input: a TRC record (gaps are NaN), the markers the analysis uses, the longest gap to fill (s).
// A gap of at most max_gap_s is filled per coordinate with a natural cubic spline through the marker's
// valid frames around it (up to kSupport frames each side, at least 2 each side); a longer gap, or one
// at an end of the record or without that support, is left NaN and listed as long. The usable
// stretch is the longest run of frames in which every used marker is complete after filling.
// Output: the filled gaps (marker, start s, length s, frames), the long ones, and that stretch.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "design/mocap/trc.hpp"

namespace forcebot::mocap {

struct MarkerGap {
  std::string marker;
  double begin_s = 0;      // time of the first missing frame
  double length_s = 0;     // missing frames x frame period
  std::size_t frames = 0;  // missing frames
};

struct GapReport {
  std::vector<MarkerGap> filled, long_gaps;
  std::size_t first = 0, last = 0;  // usable frames [first, last]; last < first: none
};

GapReport FillGaps(TrcData& trc, const std::vector<std::string>& used, double max_gap_s);

}  // namespace forcebot::mocap
