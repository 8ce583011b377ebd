// OpenSim TRC marker file reader. Offline (file ingest), not real-time.
// Input: a .trc path. Output: frame times (s) and each marker's x, y, z in metres in the file's
// own (lab) frame; gaps ("nan" or an empty field) are NaN. Units come from the header's Units field
// (mm, cm or m; anything else is an error). Tolerates trailing tabs, blank lines, padded header values,
// a UTF-8 byte-order mark and a NumFrames that disagrees with the rows (a note, as OpenSim ignores it).
// Header counts, Frame# and coordinates are bounded before any cast (see trc.cpp).
// Errors are forcebot::InputError naming "file:line".
#pragma once

#include <string>
#include <vector>

namespace forcebot::mocap {

struct TrcMarker {
  std::string name;
  std::vector<double> x_m, y_m, z_m;  // lab frame, metres; NaN in a gap
};

struct TrcData {
  std::string path;
  double data_rate_hz = 0;            // as the header states it
  std::string units;                  // as the header states it ("mm", "m", ...)
  double metres_per_unit = 1.0;
  std::vector<double> t_s;            // strictly increasing
  std::vector<long> frame_number;     // the Frame# column
  std::vector<int> line_of_frame;     // 1-based line in the file of each frame
  std::vector<TrcMarker> markers;
  std::vector<std::string> notes;     // what the reader tolerated (a NumFrames mismatch), in words

  std::size_t frames() const { return t_s.size(); }
  std::vector<std::string> MarkerNames() const;
  // -1 if absent.
  int FindMarker(const std::string& name) const;
  // Throws InputError listing the available markers if absent.
  const TrcMarker& Marker(const std::string& name) const;
  // Throws InputError naming the marker, the frame and the file line of its first gap.
  void RequireNoGaps(const std::string& name) const;
  // Number of frames with a gap in this marker.
  std::size_t GapCount(const std::string& name) const;
};

TrcData ReadTrc(const std::string& path);

}  // namespace forcebot::mocap
