// Small text helpers shared by the TRC and MOT/STO readers (not on any real-time path).
// Inputs: one line of a text file; outputs: trimmed fields and parsed numbers.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace forcebot::mocap::text {

// Strips spaces, tabs, CR and LF from both ends.
std::string_view Trim(std::string_view s);

// Splits on every tab; keeps empty fields (a TRC gap may be an empty field).
std::vector<std::string_view> SplitTabs(std::string_view s);

// Splits on runs of spaces/tabs; drops empty fields.
std::vector<std::string_view> SplitWhitespace(std::string_view s);

// Removes trailing empty (whitespace-only) fields, as left by trailing tabs.
void DropTrailingEmpty(std::vector<std::string_view>& fields);

// Parses a whole field as a double. "nan" / "NaN" / "-nan" give NaN (a gap); infinities and
// anything with trailing junk return false.
bool ParseDouble(std::string_view field, double& value);

bool IsBlank(std::string_view s);

// Removes a UTF-8 byte-order mark (EF BB BF) at the start of the line, if any.
void StripByteOrderMark(std::string& first_line);

// Every line of a text file, the byte-order mark stripped. Throws forcebot::InputError naming the file when it is
// not a readable regular file; what: "marker file (.trc)".
std::vector<std::string> ReadLines(const std::string& path, const std::string& what);

// A bound or a magnitude for a message, short ("1e+08", "1109", "0.5").
std::string Count(double v);

std::string Lower(std::string_view s);

// "a, b, c" (at most max_items, then "... (N in all)").
std::string JoinNames(const std::vector<std::string>& names, std::size_t max_items = 80);

}  // namespace forcebot::mocap::text
