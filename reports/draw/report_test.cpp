// Tests of the report pages: every file the HTML names exists and is a valid, non-blank PNG of the size
// its figure asked for; the page is self-contained; Markdown and HTML carry the same table cells
// (marks included); bad input is an InputError naming what.
#include "reports/draw/report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "control/common/input_error.hpp"
#include "reports/draw/plot.hpp"

namespace forcebot::reports {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "forcebot_reports_report_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Figure SmallFigure() {
  Figure f;
  f.width_px = 640;
  f.height_px = 320;
  Panel p;
  p.x = {"time", "s"};
  p.y = {"force", "N"};
  p.lines.push_back({{0, 1, 2}, {0, 40, 10}, "interaction force"});
  p.limits.push_back({60, "peak 60 N"});
  f.panels = {p};
  return f;
}

Report SampleReport() {
  Report r("Sizing <test> & check");
  r.Section("Requirements")
      .Paragraph("Peaks at the gearbox output; unverified numbers are marked.")
      .KeyValues("Motor", {{"rated torque", "6.37", "N·m", "Omron catalogue"},
                           {"moving mass X", "44", "kg", "estimate from the paper's peak force", Mark::kUnverified}})
      .Table("Paper vs ours", {"quantity", "paper", "ours", "status"},
             {{"X torque [N·m]", "24.1", "22.7", {"within rated x3", Mark::kGood}},
              {"Z speed [rpm]", "403", {"221", Mark::kWarning}, {"table inconsistent | see text", Mark::kBad}},
              {"note <b>&", "−1.5", "n/a", ""}},
             "Ours: computed from the treadmill trial.")
      .Plot(SmallFigure(), "force.png", "Interaction force");
  r.Section("Renders").Picture(Image(64, 32, 200, 100, 50), "img/strip.png", "A strip").Warning("Z axis figures disagree.");
  return r;
}

// Cells of every table, in order: HTML <th>/<td> inner text without tags, entities decoded.
std::vector<std::string> HtmlCells(const std::string& html) {
  std::vector<std::string> out;
  static const std::regex cell(R"(<(td|th)[^>]*>(.*?)</(td|th)>)");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), cell); it != std::sregex_iterator(); ++it) {
    std::string t = std::regex_replace((*it)[2].str(), std::regex("<[^>]*>"), "");
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}}) {
      for (std::size_t p = 0; (p = t.find(from, p)) != std::string::npos; p += to.size()) t.replace(p, from.size(), to);
    }
    out.push_back(std::regex_replace(t, std::regex(R"(\s+)"), " "));
  }
  return out;
}

// Cells of every Markdown table except the --- rule rows, escapes removed, "_(mark)_" -> "mark".
std::vector<std::string> MarkdownCells(const std::string& md) {
  std::vector<std::string> out;
  std::istringstream in(md);
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != '|' || line.find("| --- |") != std::string::npos) continue;
    std::string cur;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '\\' && i + 1 < line.size()) {
        cur += line[++i];
      } else if (line[i] == '|') {
        cur = std::regex_replace(cur, std::regex(R"( _\((.*)\)_)"), " $1");
        out.push_back(std::regex_replace(std::regex_replace(cur, std::regex(R"(^\s+|\s+$)"), ""), std::regex(R"(\s+)"), " "));
        cur.clear();
      } else {
        cur += line[i];
      }
    }
  }
  return out;
}

TEST(Report, HtmlNamesOnlyFilesThatExistAndTheyAreValidPngs) {
  const fs::path dir = TempDir("html");
  const Report r = SampleReport();
  r.WriteHtml(dir.string());
  const fs::path page = dir / "report.html";
  ASSERT_TRUE(fs::exists(page));
  EXPECT_TRUE(MissingFiles(page.string()).empty());
  const std::vector<std::string> files = ReferencedFiles(ReadAll(page));
  ASSERT_EQ(files, (std::vector<std::string>{"force.png", "img/strip.png"}));
  const PngHeader plot = ReadPngHeader((dir / "force.png").string());
  ASSERT_TRUE(plot.valid) << plot.problem;
  EXPECT_EQ(plot.width, 640);
  EXPECT_EQ(plot.height, 320);
  EXPECT_GT(LumaVariance(ReadPng((dir / "force.png").string())), 200.0);
  const PngHeader strip = ReadPngHeader((dir / "img/strip.png").string());
  EXPECT_TRUE(strip.valid);
  EXPECT_EQ(strip.width, 64);
  // Removing a file is caught by the checker.
  fs::remove(dir / "img/strip.png");
  EXPECT_EQ(MissingFiles(page.string()), (std::vector<std::string>{"img/strip.png"}));
}

TEST(Report, PageIsSelfContained) {
  const std::string html = SampleReport().Html();
  EXPECT_NE(html.find("<style>"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(html.find("Sizing &lt;test&gt; &amp; check"), std::string::npos);
  // Two sections: a contents list linking to their anchors.
  EXPECT_NE(html.find("href=\"#s1-requirements\""), std::string::npos);
  EXPECT_NE(html.find("id=\"s1-requirements\""), std::string::npos);
}

TEST(Report, MarkdownAndHtmlCarryTheSameTableCells) {
  const Report r = SampleReport();
  const std::vector<std::string> html = HtmlCells(r.Html());
  const std::vector<std::string> md = MarkdownCells(r.Markdown());
  EXPECT_EQ(html, md);
  // Spot checks that the comparison saw what matters: the unverified mark and the escaped pipe.
  EXPECT_NE(std::find(html.begin(), html.end(), "44 kg unverified"), html.end());
  EXPECT_NE(std::find(md.begin(), md.end(), "table inconsistent | see text over limit"), md.end());
  EXPECT_NE(std::find(md.begin(), md.end(), "note <b>&"), md.end());
  EXPECT_GE(html.size(), 4u * 4u + 2u * 3u);
}

TEST(Report, MarksAreHighlightedInBothFormats) {
  const Report r = SampleReport();
  const std::string html = r.Html(), md = r.Markdown();
  EXPECT_NE(html.find("class=\"m-unverified num\">44 kg <span class=\"badge\">unverified</span>"), std::string::npos);
  EXPECT_NE(html.find("td.m-unverified"), std::string::npos);  // styled
  EXPECT_NE(md.find("44 kg _(unverified)_"), std::string::npos);
  EXPECT_NE(html.find("<div class=\"warning\">"), std::string::npos);
  EXPECT_NE(md.find("> **Warning:** Z axis figures disagree."), std::string::npos);
}

TEST(Report, MarkdownIsWrittenWithItsImages) {
  const fs::path dir = TempDir("md");
  SampleReport().WriteMarkdown((dir / "summary.md").string());
  const std::string md = ReadAll(dir / "summary.md");
  EXPECT_NE(md.find("![Interaction force](force.png)"), std::string::npos);
  EXPECT_TRUE(ReadPngHeader((dir / "force.png").string()).valid);
  EXPECT_TRUE(ReadPngHeader((dir / "img/strip.png").string()).valid);
}

TEST(Report, MissingOrBadFilesAreInputErrors) {
  const fs::path dir = TempDir("missing");
  Report r("missing picture");
  r.Picture("not_there.png", "never written");
  try {
    r.WriteHtml(dir.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not_there.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.Picture("../outside.png", "x"), InputError);
  EXPECT_THROW(r.Picture("/abs.png", "x"), InputError);
  EXPECT_THROW(r.Picture("with space.png", "x"), InputError);
  EXPECT_THROW(r.Table("t", {"a", "b"}, {{"1"}}), InputError);
  EXPECT_THROW(Report(""), InputError);
}

TEST(Report, ReferencedFilesSkipsUrlsAndAnchors) {
  const std::string html =
      "<a href=\"#top\">x</a><img src=\"a.png\"><a href=\"https://example.org\">y</a>"
      "<img src=\"data:image/png;base64,AAAA\"><a href=\"sub/b&amp;c.png\">z</a>";
  EXPECT_EQ(ReferencedFiles(html), (std::vector<std::string>{"a.png", "sub/b&c.png"}));
}

TEST(Report, FormatValueUsesSignificantDigits) {
  EXPECT_EQ(FormatValue(24.123), "24.1");
  EXPECT_EQ(FormatValue(1351.4), "1351");
  EXPECT_EQ(FormatValue(0.5), "0.500");
  EXPECT_EQ(FormatValue(-6.37), "\u22126.37");
  EXPECT_EQ(FormatValue(0.000123), "1.23e-04");
  EXPECT_EQ(FormatValue(-0.0001), "\u22121.00e-04");
  EXPECT_EQ(FormatValue(-0.0004, 1), "\u22124e-04");
  EXPECT_EQ(FormatValue(0.0), "0.00");
  EXPECT_EQ(FormatValue(std::nan("")), "\u2014");
}

}  // namespace
}  // namespace forcebot::reports
