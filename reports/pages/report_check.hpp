// Test helpers for the run reports (test code only): the table cells of an HTML page and of a Markdown
// page in document order, normalised so the two can be compared, and the image checks every report test
// makes (a valid PNG of the size it was made at, not blank).
#pragma once

#include <string>
#include <vector>

#include "reports/pages/report_common.hpp"

namespace forcebot::report_jobs::testing {

// Every <th>/<td> text, entities decoded, a mark badge written as "text (badge)".
std::vector<std::string> HtmlTableCells(const std::string& html);
// Every cell of every pipe table (separator rows skipped), Markdown escapes removed, "_(badge)_" as "(badge)".
std::vector<std::string> MarkdownTableCells(const std::string& markdown);

// The rows (cells in order) of HTML tables whose first cell is `first`.
std::vector<std::vector<std::string>> HtmlRowsStartingWith(const std::string& html, const std::string& first);

std::string ReadText(const std::string& path);

// Luma variance above which an image counts as not blank (a plot with lines and text is in the hundreds).
inline constexpr double kNotBlankLumaVariance = 50.0;

// Checks each image of the report in dir (gtest expectations): the PNG header is valid and says the
// spec's size, it decodes to that size, and its luma variance is above kNotBlankLumaVariance.
void ExpectImagesValid(const RunReport& report, const std::string& dir);

}  // namespace forcebot::report_jobs::testing
