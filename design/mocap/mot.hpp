// OpenSim MOT / STO table reader (ground reaction forces and the like). Offline, not real-time.
// Input: a .mot/.sto path. Header variants: an optional name line, key=value lines (nRows or
// datarows, nColumns or datacolumns, version, inDegrees, DataType, OpenSimVersion, ...) and
// `endheader`; then a column-label line and numeric rows (tab or space separated, trailing tabs ok).
// Header lines that are not key=value (e.g. "Units are S.I. units (second, meters, Newtons, ...)", as
// OpenSim's Storage writes them) are kept as the description; a UTF-8 byte-order mark is skipped.
// Output: columns by name, values as written (no unit conversion); "nan" cells are kept as NaN (the
// caller decides where they are allowed). The first column must be time, finite, strictly increasing.
// nRows / nColumns are bounded before any cast. Errors are forcebot::InputError naming file, line and column.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace forcebot::mocap {

struct MotData {
  std::string path;
  std::string name;                              // the optional first header line
  std::vector<std::string> description;          // further free-text header lines (OpenSim's description)
  std::map<std::string, std::string> header;     // key=value lines, keys as written
  std::optional<bool> in_degrees;
  std::vector<std::string> labels;               // column labels, labels[0] is the time column
  std::vector<std::vector<double>> columns;      // columns[c][row]
  std::vector<int> line_of_row;                  // 1-based file line of each row

  std::size_t rows() const { return line_of_row.size(); }
  const std::vector<double>& time() const { return columns.front(); }
  int FindColumn(const std::string& label) const;  // -1 if absent
  // Throws InputError naming the file and listing the columns if absent.
  const std::vector<double>& Column(const std::string& label) const;
};

MotData ReadMot(const std::string& path);

}  // namespace forcebot::mocap
