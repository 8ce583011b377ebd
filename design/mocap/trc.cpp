// OpenSim TRC marker file reader (see trc.hpp). Offline.
#include "design/mocap/trc.hpp"

#include <cmath>
#include <sstream>

#include "control/common/input_error.hpp"
#include "design/mocap/text.hpp"

namespace forcebot::mocap {

using text::Trim;

std::vector<std::string> TrcData::MarkerNames() const {
  std::vector<std::string> names;
  names.reserve(markers.size());
  for (const auto& m : markers) names.push_back(m.name);
  return names;
}

int TrcData::FindMarker(const std::string& name) const {
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == name) return static_cast<int>(i);
  return -1;
}

const TrcMarker& TrcData::Marker(const std::string& name) const {
  const int i = FindMarker(name);
  if (i < 0)
    throw InputError(path + ": marker '" + name + "' not found; the file has: " +
                     text::JoinNames(MarkerNames()));
  return markers[static_cast<std::size_t>(i)];
}

std::size_t TrcData::GapCount(const std::string& name) const {
  const TrcMarker& m = Marker(name);
  std::size_t n = 0;
  for (std::size_t k = 0; k < frames(); ++k)
    if (std::isnan(m.x_m[k]) || std::isnan(m.y_m[k]) || std::isnan(m.z_m[k])) ++n;
  return n;
}

void TrcData::RequireNoGaps(const std::string& name) const {
  const TrcMarker& m = Marker(name);
  for (std::size_t k = 0; k < frames(); ++k) {
    if (std::isnan(m.x_m[k]) || std::isnan(m.y_m[k]) || std::isnan(m.z_m[k])) {
      throw InputError(path + ":" + std::to_string(line_of_frame[k]) + ": marker '" + name +
                       "' has a gap at frame " + std::to_string(frame_number[k]) + " (t = " +
                       std::to_string(t_s[k]) + " s; " + std::to_string(GapCount(name)) +
                       " gap frames in all); this marker is used, so it must be complete");
    }
  }
}

namespace {

std::string Where(const std::string& path, int line) { return path + ":" + std::to_string(line) + ": "; }

// Header counts are checked against these before any cast or allocation. A day of capture at 1 kHz is
// 8.64e7 frames and a full-body set with clusters has a few hundred markers, so both bounds are far above
// any real file and far below the range of a long.
constexpr double kMaxFrames = 1e8;
constexpr double kMaxMarkers = 1e5;
// A Frame# or coordinate beyond these is not a measurement: no lab is a kilometre across.
constexpr double kMaxFrameNumber = 1e12;
constexpr double kMaxCoordinate_m = 1e3;

// The header's keys and values (lines l_keys and l_vals, 0-based): DataRate and Units into d; the counts.
struct HeaderCounts {
  long frames = -1, markers = -1;  // -1: not given
};

HeaderCounts ReadHeaderValues(const std::string& path, const std::vector<std::string>& lines, std::size_t l_keys,
                              std::size_t l_vals, TrcData& d) {
  // Values may be padded with spaces and separated by extra tabs (Rajagopal): match by token order.
  const auto keys = text::SplitWhitespace(lines[l_keys]);
  const auto vals = text::SplitWhitespace(lines[l_vals]);
  const std::string where = Where(path, static_cast<int>(l_vals + 1));
  if (keys.size() != vals.size())
    throw InputError(where + "header has " + std::to_string(keys.size()) + " keys on line " +
                     std::to_string(l_keys + 1) + " but " + std::to_string(vals.size()) + " values");
  HeaderCounts counts;
  bool have_units = false;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::string key(keys[k]);
    const std::string val(vals[k]);
    double v = 0;
    if (key == "DataRate") {
      if (!text::ParseDouble(val, v) || !(v > 0))
        throw InputError(where + "DataRate '" + val + "' is not a positive number");
      d.data_rate_hz = v;
    } else if (key == "NumFrames" || key == "NumMarkers") {
      const bool frames = key == "NumFrames";
      const double max = frames ? kMaxFrames : kMaxMarkers;
      if (!text::ParseDouble(val, v) || !(v >= 0 && v <= max) || v != std::floor(v))
        throw InputError(where + key + " '" + val + "' is not a count of " + (frames ? "frames" : "markers") +
                         " (0 to " + text::Count(max) + ")");
      (frames ? counts.frames : counts.markers) = static_cast<long>(v);
    } else if (key == "Units") {
      have_units = true;
      d.units = val;
      if (val == "mm") d.metres_per_unit = 1e-3;
      else if (val == "cm") d.metres_per_unit = 1e-2;
      else if (val == "m") d.metres_per_unit = 1.0;
      else throw InputError(where + "unknown Units '" + val + "' (expected mm, cm or m)");
    }
  }
  if (!have_units) throw InputError(Where(path, static_cast<int>(l_keys + 1)) + "header has no Units field");
  return counts;
}

// The marker name line (Frame#, Time, then one name per marker) into d.markers.
void ReadMarkerNames(const std::string& path, const std::string& line, int line_no, long num_markers, TrcData& d) {
  auto f = text::SplitTabs(line);
  if (f.size() < 2 || Trim(f[0]) != "Frame#" || Trim(f[1]) != "Time")
    throw InputError(Where(path, line_no) + "expected the marker name line to start with 'Frame#<tab>Time'");
  for (std::size_t k = 2; k < f.size(); ++k) {
    const std::string_view n = Trim(f[k]);
    if (n.empty()) continue;
    TrcMarker m;
    m.name = std::string(n);
    if (d.FindMarker(m.name) >= 0)
      throw InputError(Where(path, line_no) + "marker '" + m.name + "' appears twice");
    d.markers.push_back(std::move(m));
  }
  if (d.markers.empty()) throw InputError(Where(path, line_no) + "no marker names");
  if (num_markers >= 0 && static_cast<std::size_t>(num_markers) != d.markers.size())
    throw InputError(Where(path, line_no) + "header says NumMarkers " + std::to_string(num_markers) +
                     " but the name line has " + std::to_string(d.markers.size()));
}

// Marker m's coordinate c (0 x, 1 y, 2 z) of a data row in file units; NaN for a gap.
double ReadCoordinate(const std::string& path, int line_no, const std::vector<std::string_view>& f, std::size_t m,
                      int c, const TrcData& d) {
  const std::size_t col = 2 + 3 * m + static_cast<std::size_t>(c);
  // A short row or an empty field is a gap of this marker (some writers leave missing markers empty).
  if (col >= f.size() || Trim(f[col]).empty()) return std::nan("");
  const std::string column = "column " + std::string(1, "XYZ"[c]) + std::to_string(m + 1) + " (marker '" +
                             d.markers[m].name + "'): ";
  double v = 0;
  if (!text::ParseDouble(f[col], v))
    throw InputError(Where(path, line_no) + column + "'" + std::string(Trim(f[col])) + "' is not a number");
  if (!std::isnan(v) && !(std::fabs(v * d.metres_per_unit) <= kMaxCoordinate_m))
    throw InputError(Where(path, line_no) + column + std::string(Trim(f[col])) + " " + d.units + " is " +
                     text::Count(std::fabs(v * d.metres_per_unit)) + " m from the lab origin; a coordinate beyond " +
                     text::Count(kMaxCoordinate_m) + " m is not a marker position (is the Units field right?)");
  return v;
}

// One data row (Frame#, Time, 3 per marker) appended to d.
void ReadDataRow(const std::string& path, const std::string& l, int line_no, TrcData& d) {
  const std::size_t n_markers = d.markers.size();
  const std::size_t n_cols = 2 + 3 * n_markers;
  std::vector<std::string_view> f = l.find('\t') != std::string::npos ? text::SplitTabs(l) : text::SplitWhitespace(l);
  text::DropTrailingEmpty(f);
  if (f.size() > n_cols || f.size() < 2)
    throw InputError(Where(path, line_no) + "row has " + std::to_string(f.size()) + " columns, expected " +
                     std::to_string(n_cols) + " (Frame#, Time, 3 per marker)");
  double frame = 0, t = 0;
  if (!text::ParseDouble(f[0], frame) || !(std::fabs(frame) <= kMaxFrameNumber))
    throw InputError(Where(path, line_no) + "column Frame#: '" + std::string(Trim(f[0])) +
                     "' is not a frame number (a number of magnitude at most " + text::Count(kMaxFrameNumber) + ")");
  if (!text::ParseDouble(f[1], t) || std::isnan(t))
    throw InputError(Where(path, line_no) + "column Time: '" + std::string(Trim(f[1])) + "' is not a number");
  if (!d.t_s.empty() && !(t > d.t_s.back()))
    throw InputError(Where(path, line_no) + "time " + std::string(Trim(f[1])) +
                     " s does not increase (previous frame at line " + std::to_string(d.line_of_frame.back()) +
                     " has " + std::to_string(d.t_s.back()) + " s)");
  d.t_s.push_back(t);
  d.frame_number.push_back(static_cast<long>(frame));
  d.line_of_frame.push_back(line_no);
  for (std::size_t m = 0; m < n_markers; ++m) {
    double xyz[3];
    for (int c = 0; c < 3; ++c) xyz[c] = ReadCoordinate(path, line_no, f, m, c, d);
    d.markers[m].x_m.push_back(xyz[0] * d.metres_per_unit);
    d.markers[m].y_m.push_back(xyz[1] * d.metres_per_unit);
    d.markers[m].z_m.push_back(xyz[2] * d.metres_per_unit);
  }
}

}  // namespace

TrcData ReadTrc(const std::string& path) {
  const std::vector<std::string> lines = text::ReadLines(path, "marker file (.trc)");
  TrcData d;
  d.path = path;
  // Header: non-blank lines 1-5 (PathFileType; keys; values; names; X1 Y1 Z1 ...).
  std::size_t i = 0;
  auto next_nonblank = [&](const char* what) -> std::size_t {
    while (i < lines.size() && text::IsBlank(lines[i])) ++i;
    if (i >= lines.size()) throw InputError(path + ": file ends before the TRC header's " + std::string(what));
    return i++;
  };
  const std::size_t l_path = next_nonblank("PathFileType line");
  if (Trim(lines[l_path]).substr(0, 12) != "PathFileType")
    throw InputError(Where(path, static_cast<int>(l_path + 1)) +
                     "not a TRC file (first line should start with 'PathFileType')");
  const std::size_t l_keys = next_nonblank("DataRate/Units line");
  const std::size_t l_vals = next_nonblank("header values line");
  const HeaderCounts counts = ReadHeaderValues(path, lines, l_keys, l_vals, d);
  const std::size_t l_names = next_nonblank("marker name line");
  ReadMarkerNames(path, lines[l_names], static_cast<int>(l_names + 1), counts.markers, d);
  next_nonblank("X1/Y1/Z1 line");  // the coordinate labels carry nothing we need

  for (; i < lines.size(); ++i)
    if (!text::IsBlank(lines[i])) ReadDataRow(path, lines[i], static_cast<int>(i + 1), d);
  if (d.t_s.size() < 2) throw InputError(path + ": fewer than 2 data frames");
  // OpenSim ignores NumFrames and reads every row; so do we, and say so.
  if (counts.frames >= 0 && static_cast<std::size_t>(counts.frames) != d.t_s.size())
    d.notes.push_back(path + ": header says NumFrames " + std::to_string(counts.frames) + " but the file has " +
                      std::to_string(d.t_s.size()) + " data rows; all rows are read (as OpenSim does)");
  return d;
}

}  // namespace forcebot::mocap
