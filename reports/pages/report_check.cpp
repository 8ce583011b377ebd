// Test helpers for the run reports: table cells of HTML and Markdown pages, image checks.
#include "reports/pages/report_check.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "reports/draw/image.hpp"

namespace forcebot::report_jobs::testing {

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::string DecodeEntities(std::string s) {
  const std::pair<const char*, const char*> map[] = {{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"},
                                                     {"&amp;", "&"}};
  for (const auto& [from, to] : map) {
    for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += std::string(to).size())
      s.replace(pos, std::string(from).size(), to);
  }
  return s;
}

std::string HtmlCellText(const std::string& inner) {
  static const std::regex badge(R"re(\s*<span class="badge">([^<]*)</span>)re");
  std::string t = std::regex_replace(inner, badge, " ($1)");
  return Trim(DecodeEntities(t));
}

}  // namespace

std::vector<std::string> HtmlTableCells(const std::string& html) {
  static const std::regex cell(R"re(<(td|th)(?:\s[^>]*)?>([\s\S]*?)</\1>)re");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), cell); it != std::sregex_iterator(); ++it)
    out.push_back(HtmlCellText((*it)[2].str()));
  return out;
}

std::vector<std::vector<std::string>> HtmlRowsStartingWith(const std::string& html, const std::string& first) {
  static const std::regex row(R"re(<tr>([\s\S]*?)</tr>)re");
  std::vector<std::vector<std::string>> out;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator(); ++it) {
    const auto cells = HtmlTableCells((*it)[1].str());
    if (!cells.empty() && cells.front() == first) out.push_back(cells);
  }
  return out;
}

std::vector<std::string> MarkdownTableCells(const std::string& markdown) {
  std::vector<std::string> out;
  std::istringstream in(markdown);
  std::string line;
  static const std::regex separator(R"(^\|(\s*-+\s*\|)+\s*$)");
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '|' || std::regex_match(line, separator)) continue;
    // Split on pipes that are not escaped; drop the empty piece before the first and after the last pipe.
    std::vector<std::string> cells;
    std::string cur;
    for (std::size_t i = 1; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '\\' && i + 1 < line.size()) {
        cur += line[++i];  // an escaped character stands for itself
      } else if (c == '|') {
        cells.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    for (auto& c : cells) {
      static const std::regex badge(R"(\s*_\(([^)]*)\)_\s*$)");
      c = Trim(std::regex_replace(c, badge, " ($1)"));
      out.push_back(c);
    }
  }
  return out;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void ExpectImagesValid(const RunReport& report, const std::string& dir) {
  EXPECT_EQ(report.images.size(), report.page.Files().size());
  for (const ImageSpec& spec : report.images) {
    SCOPED_TRACE(spec.file);
    const std::string path = dir + "/" + spec.file;
    const reports::PngHeader h = reports::ReadPngHeader(path);
    ASSERT_TRUE(h.valid) << h.problem;
    EXPECT_EQ(h.width, spec.width_px);
    EXPECT_EQ(h.height, spec.height_px);
    const reports::Image img = reports::ReadPng(path);
    EXPECT_EQ(img.width, spec.width_px);
    EXPECT_EQ(img.height, spec.height_px);
    EXPECT_GT(reports::LumaVariance(img), kNotBlankLumaVariance);
  }
}

}  // namespace forcebot::report_jobs::testing
