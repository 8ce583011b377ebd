// OpenSim MOT / STO table reader (see mot.hpp). Offline.
#include "design/mocap/mot.hpp"

#include <cmath>

#include "control/common/input_error.hpp"
#include "design/mocap/text.hpp"

namespace forcebot::mocap {

using text::Trim;

int MotData::FindColumn(const std::string& label) const {
  for (std::size_t c = 0; c < labels.size(); ++c)
    if (labels[c] == label) return static_cast<int>(c);
  return -1;
}

const std::vector<double>& MotData::Column(const std::string& label) const {
  const int c = FindColumn(label);
  if (c < 0)
    throw InputError(path + ": column '" + label + "' not found; the file has: " + text::JoinNames(labels));
  return columns[static_cast<std::size_t>(c)];
}

namespace {

std::string Where(const std::string& path, int line) { return path + ":" + std::to_string(line) + ": "; }

// Checked before the cast: a day at 1 kHz is 8.64e7 rows, and no force file has 1e5 columns.
long ParseCount(const std::string& path, int line, const std::string& key, const std::string& value, double max,
                const char* unit) {
  double v = 0;
  if (!text::ParseDouble(value, v) || !(v >= 0 && v <= max) || v != std::floor(v))
    throw InputError(Where(path, line) + key + "='" + value + "' is not a count of " + unit + " (0 to " +
                     text::Count(max) + ")");
  return static_cast<long>(v);
}

// A key=value header line has a single-token key (OpenSim's own keys: nRows, version, inDegrees, ...);
// anything else is free text, which OpenSim's Storage keeps as the description.
bool IsKeyValue(std::string_view line, std::size_t eq) {
  if (eq == std::string_view::npos || eq == 0) return false;
  const std::string_view key = Trim(line.substr(0, eq));
  return !key.empty() && key.find_first_of(" \t") == std::string_view::npos;
}

// The header's counts and where they were given (0: not given).
struct MotHeader {
  long rows = -1, columns = -1;
  int rows_line = 0, columns_line = 0;
};

// The header up to and including 'endheader', from line i (0-based; left after it): name, description, key=value
// pairs and inDegrees into d.
MotHeader ReadMotHeader(const std::string& path, const std::vector<std::string>& lines, std::size_t& i, MotData& d) {
  MotHeader h;
  for (; i < lines.size(); ++i) {
    const std::string_view l = Trim(lines[i]);
    const int line_no = static_cast<int>(i + 1);
    if (l.empty()) continue;
    if (text::Lower(l) == "endheader") {
      ++i;
      return h;
    }
    const std::size_t eq = l.find('=');
    if (!IsKeyValue(l, eq)) {
      if (d.name.empty() && d.header.empty() && d.description.empty()) d.name = std::string(l);
      else d.description.emplace_back(l);
      continue;
    }
    const std::string key(Trim(l.substr(0, eq)));
    const std::string value(Trim(l.substr(eq + 1)));
    d.header[key] = value;
    const std::string k = text::Lower(key);
    if (k == "nrows" || k == "datarows") {
      h.rows = ParseCount(path, line_no, key, value, 1e9, "rows");
      h.rows_line = line_no;
    } else if (k == "ncolumns" || k == "datacolumns") {
      h.columns = ParseCount(path, line_no, key, value, 1e5, "columns");
      h.columns_line = line_no;
    } else if (k == "indegrees") {
      const std::string v = text::Lower(value);
      if (v == "yes" || v == "true") d.in_degrees = true;
      else if (v == "no" || v == "false") d.in_degrees = false;
      else throw InputError(Where(path, line_no) + "inDegrees='" + value + "' (expected yes or no)");
    }
  }
  throw InputError(path + ": no 'endheader' line (not an OpenSim .mot/.sto file?)");
}

std::vector<std::string_view> Fields(const std::string& line) {
  std::vector<std::string_view> f = line.find('\t') != std::string::npos ? text::SplitTabs(line)
                                                                        : text::SplitWhitespace(line);
  text::DropTrailingEmpty(f);
  return f;
}

// The column label line (line_no, 1-based) into d.labels: time first, as many as the header says.
void ReadLabels(const std::string& path, const std::string& line, int line_no, const MotHeader& h, MotData& d) {
  const std::vector<std::string_view> f = Fields(line);
  for (std::size_t c = 0; c < f.size(); ++c) {
    const std::string label(Trim(f[c]));
    if (label.empty())
      throw InputError(Where(path, line_no) + "column " + std::to_string(c + 1) + " has an empty label");
    d.labels.push_back(label);
  }
  if (d.labels.empty() || text::Lower(d.labels[0]) != "time")
    throw InputError(Where(path, line_no) + "the first column must be 'time' (found '" +
                     (d.labels.empty() ? std::string() : d.labels[0]) + "')");
  if (h.columns >= 0 && static_cast<std::size_t>(h.columns) != d.labels.size())
    throw InputError(Where(path, line_no) + "header says " + std::to_string(h.columns) + " columns (line " +
                     std::to_string(h.columns_line) + ") but the label line has " + std::to_string(d.labels.size()));
}

// One data row appended to d.columns: a value per label, the time finite and increasing.
void ReadMotRow(const std::string& path, const std::string& line, int line_no, int labels_line, MotData& d) {
  const std::size_t nc = d.labels.size();
  const std::vector<std::string_view> f = Fields(line);
  if (f.size() != nc)
    throw InputError(Where(path, line_no) + "row has " + std::to_string(f.size()) + " values, expected " +
                     std::to_string(nc) + " (one per column label on line " + std::to_string(labels_line) + ")");
  for (std::size_t c = 0; c < nc; ++c) {
    double v = 0;
    // nan is kept (OpenSim reads it: a centre of pressure while the foot is in the air); the user of
    // a column decides where it may be nan. The time column may not.
    if (!text::ParseDouble(f[c], v) || (c == 0 && std::isnan(v)))
      throw InputError(Where(path, line_no) + "column '" + d.labels[c] + "': '" + std::string(Trim(f[c])) +
                       (c == 0 ? "' is not a finite time" : "' is not a number (nor nan)"));
    d.columns[c].push_back(v);
  }
  const std::vector<double>& t = d.columns[0];
  if (t.size() >= 2 && !(t.back() > t[t.size() - 2]))
    throw InputError(Where(path, line_no) + "column '" + d.labels[0] + "': time " + std::string(Trim(f[0])) +
                     " does not increase (previous row, line " + std::to_string(d.line_of_row.back()) + ", has " +
                     std::to_string(t[t.size() - 2]) + ")");
  d.line_of_row.push_back(line_no);
}

}  // namespace

MotData ReadMot(const std::string& path) {
  const std::vector<std::string> lines = text::ReadLines(path, "force file (.mot/.sto)");
  MotData d;
  d.path = path;

  std::size_t i = 0;
  const MotHeader h = ReadMotHeader(path, lines, i, d);
  while (i < lines.size() && text::IsBlank(lines[i])) ++i;
  if (i >= lines.size()) throw InputError(path + ": no column label line after endheader");
  const int labels_line = static_cast<int>(i + 1);
  ReadLabels(path, lines[i], labels_line, h, d);
  ++i;
  d.columns.assign(d.labels.size(), {});
  for (; i < lines.size(); ++i)
    if (!text::IsBlank(lines[i])) ReadMotRow(path, lines[i], static_cast<int>(i + 1), labels_line, d);
  if (d.rows() < 2) throw InputError(path + ": fewer than 2 data rows");
  if (h.rows >= 0 && static_cast<std::size_t>(h.rows) != d.rows())
    throw InputError(Where(path, h.rows_line) + "header says " + std::to_string(h.rows) + " rows but the file has " +
                     std::to_string(d.rows()) + " (truncated file?)");
  return d;
}

}  // namespace forcebot::mocap
