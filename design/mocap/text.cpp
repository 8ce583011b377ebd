// Small text helpers shared by the TRC and MOT/STO readers (see text.hpp).
#include "design/mocap/text.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "control/common/input_error.hpp"
#include "control/common/input_file.hpp"

namespace forcebot::mocap::text {

namespace {
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
}  // namespace

std::string_view Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && IsSpace(s[b])) ++b;
  while (e > b && IsSpace(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::vector<std::string_view> SplitTabs(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t tab = s.find('\t', start);
    if (tab == std::string_view::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, tab - start));
    start = tab + 1;
  }
}

std::vector<std::string_view> SplitWhitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && IsSpace(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !IsSpace(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

void DropTrailingEmpty(std::vector<std::string_view>& fields) {
  while (!fields.empty() && Trim(fields.back()).empty()) fields.pop_back();
}

bool ParseDouble(std::string_view field, double& value) {
  const std::string_view t = Trim(field);
  if (t.empty()) return false;
  const std::string lower = Lower(t);
  if (lower == "nan" || lower == "-nan" || lower == "+nan") {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const std::string buf(t);
  char* end = nullptr;
  const double v = std::strtod(buf.c_str(), &end);
  if (end != buf.c_str() + buf.size()) return false;
  if (!std::isfinite(v)) return false;
  value = v;
  return true;
}

bool IsBlank(std::string_view s) { return Trim(s).empty(); }

void StripByteOrderMark(std::string& first_line) {
  if (first_line.compare(0, 3, "\xEF\xBB\xBF") == 0) first_line.erase(0, 3);
}

std::vector<std::string> ReadLines(const std::string& path, const std::string& what) {
  CheckInputFile(path, "a " + what);
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open " + what);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  if (!lines.empty()) StripByteOrderMark(lines.front());
  return lines;
}

std::string Count(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string JoinNames(const std::vector<std::string>& names, std::size_t max_items) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max_items; ++i) {
    if (i) out += ", ";
    out += names[i];
  }
  if (names.size() > max_items) out += ", ... (" + std::to_string(names.size()) + " in all)";
  return out;
}

}  // namespace forcebot::mocap::text
