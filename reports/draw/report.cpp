// Report pages: one block list rendered twice, as self-contained HTML (inline CSS) and as Markdown.
#include "reports/draw/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "control/common/input_error.hpp"
#include "control/common/write_error.hpp"
#include "reports/draw/plot.hpp"

namespace forcebot::reports {
namespace {

namespace fs = std::filesystem;

std::string EscapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// Markdown: one line, table pipes escaped, emphasis, code, escape and HTML characters escaped
// (brackets are left alone: a link also needs "](", which report text does not write).
std::string EscapeMarkdown(const std::string& s, bool in_table) {
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r') {
      out += ' ';
    } else if (c == '|' && in_table) {
      out += "\\|";
    } else if (c == '*' || c == '_' || c == '`' || c == '\\' || c == '<' || c == '>') {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  return out;
}

const char* MarkClass(Mark m) {
  switch (m) {
    case Mark::kNone: return "";
    case Mark::kUnverified: return "m-unverified";
    case Mark::kWarning: return "m-warning";
    case Mark::kGood: return "m-good";
    case Mark::kBad: return "m-bad";
  }
  return "";
}

// A cell whose text starts like a number is right-aligned with tabular digits.
bool LooksNumeric(const std::string& t) {
  static const std::regex number(R"(^\s*(−|-|\+|≈|~|<|>|≤|≥)?\s*[0-9][0-9.,]*(\s*(e|E)[-+]?[0-9]+)?(\s.*)?$)");
  return std::regex_match(t, number);
}

std::string Slug(const std::string& heading, int index) {
  std::string s = "s" + std::to_string(index) + "-";
  for (char c : heading) {
    if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) {
      s += c;
    } else if (c >= 'A' && c <= 'Z') {
      s += static_cast<char>(c - 'A' + 'a');
    } else if (s.back() != '-') {
      s += '-';
    }
  }
  while (s.back() == '-') s.pop_back();
  return s;
}

void CheckFileName(const std::string& file) {
  static const std::regex ok(R"(^[A-Za-z0-9._-]+(/[A-Za-z0-9._-]+)*$)");
  if (!std::regex_match(file, ok) || file.find("..") != std::string::npos) {
    throw InputError("report: image file name \"" + file +
                     "\" must be a relative path of letters, digits, '.', '_', '-' and '/' (no '..')");
  }
}

constexpr const char* kCss = R"CSS(
:root { --ink: #1b1f24; --muted: #5b6470; --line: #d6dbe1; --head: #f1f4f7; }
* { box-sizing: border-box; }
body { margin: 0; background: #ffffff; color: var(--ink);
       font: 15px/1.5 "DejaVu Sans", "Liberation Sans", Helvetica, Arial, sans-serif; }
main { max-width: 1240px; margin: 0 auto; padding: 24px 32px 56px; }
h1 { font-size: 26px; margin: 0 0 12px; }
h2 { font-size: 20px; margin: 36px 0 10px; padding-bottom: 4px; border-bottom: 2px solid var(--line); }
h3 { font-size: 16px; margin: 22px 0 8px; }
p { margin: 8px 0; max-width: 60em; }
ul { margin: 6px 0 12px; padding-left: 22px; max-width: 60em; }
nav.toc { background: var(--head); border: 1px solid var(--line); border-radius: 4px; padding: 8px 16px;
          display: inline-block; min-width: 320px; }
nav.toc ol { margin: 4px 0; padding-left: 22px; }
nav.toc a { color: #0b5cad; text-decoration: none; }
table { border-collapse: collapse; margin: 6px 0 18px; font-size: 14px; }
caption { caption-side: top; text-align: left; font-weight: 600; padding: 4px 0 6px; }
th, td { border: 1px solid var(--line); padding: 4px 10px; vertical-align: top; text-align: left; }
th { background: var(--head); font-weight: 600; }
tr:nth-child(even) td { background: #fafbfc; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.kv th { white-space: nowrap; }
td.note { color: var(--muted); font-size: 13px; }
td.m-unverified, tr:nth-child(even) td.m-unverified { background: #fff3bf; }
td.m-warning, tr:nth-child(even) td.m-warning { background: #ffe2c4; }
td.m-good, tr:nth-child(even) td.m-good { background: #dcf2e2; }
td.m-bad, tr:nth-child(even) td.m-bad { background: #fbd6d6; }
.badge { display: inline-block; font-size: 11px; line-height: 16px; padding: 0 5px; margin-left: 6px;
         border-radius: 3px; border: 1px solid #8a8f96; color: #3b4046; background: #ffffff;
         white-space: nowrap; vertical-align: 1px; }
p.tnote { color: var(--muted); font-size: 13px; margin: -12px 0 18px; }
figure { margin: 12px 0 24px; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--line); }
figcaption { color: var(--muted); font-size: 13px; margin-top: 4px; }
div.note { border-left: 4px solid #0072b2; background: #eef6fb; padding: 8px 12px; margin: 12px 0; max-width: 60em; }
div.warning { border-left: 4px solid #d55e00; background: #fdf0e7; padding: 8px 12px; margin: 12px 0; max-width: 60em; }
div.note b, div.warning b { margin-right: 6px; }
)CSS";

std::string HtmlCell(const Cell& c, const char* tag) {
  std::string cls = MarkClass(c.mark);
  if (std::string(tag) == "td" && LooksNumeric(c.text)) cls += cls.empty() ? "num" : " num";
  std::string out = "<";
  out += tag;
  if (!cls.empty()) out += " class=\"" + cls + "\"";
  out += ">" + EscapeHtml(c.text);
  if (c.mark != Mark::kNone) out += " <span class=\"badge\">" + EscapeHtml(MarkText(c.mark)) + "</span>";
  out += "</";
  out += tag;
  out += ">";
  return out;
}

std::string MarkdownCell(const Cell& c) {
  std::string out = EscapeMarkdown(c.text, true);
  if (c.mark != Mark::kNone) out += " _(" + MarkText(c.mark) + ")_";
  return out.empty() ? " " : out;
}

Cell ValueCell(const KeyValue& kv) {
  return Cell(kv.unit.empty() ? kv.value : kv.value + " " + kv.unit, kv.mark);
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError("report: cannot write " + path.string());
  out << text;
  CloseChecked(out, path.string());
}

// A key-value block as an HTML table (the note column only when some entry has a note).
void HtmlKeyValues(std::ostream& h, const std::string& caption, const std::vector<KeyValue>& key_values) {
  bool notes = false;
  for (const auto& kv : key_values) notes = notes || !kv.note.empty();
  h << "<table class=\"kv\">\n";
  if (!caption.empty()) h << "<caption>" << EscapeHtml(caption) << "</caption>\n";
  h << "<tr><th>quantity</th><th>value</th>" << (notes ? "<th>source / note</th>" : "") << "</tr>\n";
  for (const auto& kv : key_values) {
    h << "<tr>" << HtmlCell(Cell(kv.key), "th") << HtmlCell(ValueCell(kv), "td");
    if (notes) h << "<td class=\"note\">" << EscapeHtml(kv.note) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
}

void HtmlTable(std::ostream& h, const std::string& caption, const std::vector<std::string>& header,
               const std::vector<std::vector<Cell>>& rows, const std::string& note) {
  h << "<table>\n";
  if (!caption.empty()) h << "<caption>" << EscapeHtml(caption) << "</caption>\n";
  h << "<tr>";
  for (const auto& c : header) h << "<th>" << EscapeHtml(c) << "</th>";
  h << "</tr>\n";
  for (const auto& row : rows) {
    h << "<tr>";
    for (const auto& c : row) h << HtmlCell(c, "td");
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (!note.empty()) h << "<p class=\"tnote\">" << EscapeHtml(note) << "</p>\n";
}

}  // namespace

std::string MarkText(Mark mark) {
  switch (mark) {
    case Mark::kNone: return "";
    case Mark::kUnverified: return "unverified";
    case Mark::kWarning: return "check";
    case Mark::kGood: return "ok";
    case Mark::kBad: return "over limit";
  }
  return "";
}

std::string FormatValue(double value, int significant) {
  if (std::isnan(value)) return "\u2014";
  if (std::isinf(value)) return value > 0 ? "\u221e" : "\u2212\u221e";
  significant = std::max(1, std::min(significant, 12));
  const double a = std::fabs(value);
  char buf[64];
  if (a != 0.0 && (a >= 1e7 || a < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.*e", significant - 1, a);
  } else {
    const int magnitude = a == 0.0 ? 0 : static_cast<int>(std::floor(std::log10(a)));
    const int decimals = std::max(0, significant - 1 - magnitude);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, a);
  }
  std::string s = buf;
  const bool zero = std::strtod(buf, nullptr) == 0.0;
  return (value < 0 && !zero) ? "\u2212" + s : s;
}

Report::Report(std::string title) : title_(std::move(title)) {
  if (title_.empty()) throw InputError("report: title is empty");
}

Report& Report::Section(const std::string& heading) {
  Block b{Block::kSection, heading, {}, {}, {}, {}, {}, {}, {}};
  int n = 0;
  for (const auto& x : blocks_) n += x.kind == Block::kSection ? 1 : 0;
  b.anchor = Slug(heading, n + 1);
  blocks_.push_back(std::move(b));
  return *this;
}

Report& Report::Subsection(const std::string& heading) {
  blocks_.push_back(Block{Block::kSubsection, heading, {}, {}, {}, {}, {}, {}, {}});
  return *this;
}

Report& Report::Paragraph(const std::string& text) {
  blocks_.push_back(Block{Block::kParagraph, text, {}, {}, {}, {}, {}, {}, {}});
  return *this;
}

Report& Report::Bullets(const std::vector<std::string>& items) {
  blocks_.push_back(Block{Block::kBullets, "", items, {}, {}, {}, {}, {}, {}});
  return *this;
}

Report& Report::KeyValues(const std::string& caption, const std::vector<KeyValue>& rows) {
  blocks_.push_back(Block{Block::kKeyValues, caption, {}, rows, {}, {}, {}, {}, {}});
  return *this;
}

Report& Report::Table(const std::string& caption, const std::vector<std::string>& header,
                      const std::vector<std::vector<Cell>>& rows, const std::string& note) {
  if (header.empty()) throw InputError("report: table \"" + caption + "\" has no header");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != header.size()) {
      throw InputError("report: table \"" + caption + "\" row " + std::to_string(r + 1) + " has " +
                       std::to_string(rows[r].size()) + " cells, the header has " + std::to_string(header.size()));
    }
  }
  blocks_.push_back(Block{Block::kTable, caption, header, {}, rows, note, {}, {}, {}});
  return *this;
}

Report& Report::Picture(const std::string& file, const std::string& caption) {
  CheckFileName(file);
  blocks_.push_back(Block{Block::kPicture, caption, {}, {}, {}, {}, file, {}, {}});
  return *this;
}

Report& Report::Picture(const Image& image, const std::string& file, const std::string& caption) {
  CheckFileName(file);
  if (image.Empty()) throw InputError("report: image for " + file + " is empty");
  blocks_.push_back(Block{Block::kPicture, caption, {}, {}, {}, {}, file, {image}, {}});
  return *this;
}

Report& Report::Plot(const Figure& figure, const std::string& file, const std::string& caption) {
  return Picture(Render(figure), file, caption);
}

Report& Report::Note(const std::string& text) {
  blocks_.push_back(Block{Block::kNote, text, {}, {}, {}, {}, {}, {}, {}});
  return *this;
}

Report& Report::Warning(const std::string& text) {
  blocks_.push_back(Block{Block::kWarning, text, {}, {}, {}, {}, {}, {}, {}});
  return *this;
}

std::vector<std::string> Report::Files() const {
  std::vector<std::string> out;
  for (const auto& b : blocks_) {
    if (b.kind == Block::kPicture) out.push_back(b.file);
  }
  return out;
}

std::string Report::Html() const {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>" << EscapeHtml(title_) << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n<main>\n"
    << "<h1>" << EscapeHtml(title_) << "</h1>\n";
  std::vector<const Block*> sections;
  for (const auto& b : blocks_) {
    if (b.kind == Block::kSection) sections.push_back(&b);
  }
  if (sections.size() >= 2) {
    h << "<nav class=\"toc\"><b>Contents</b>\n<ol>\n";
    for (const Block* s : sections) {
      h << "<li><a href=\"#" << s->anchor << "\">" << EscapeHtml(s->text) << "</a></li>\n";
    }
    h << "</ol>\n</nav>\n";
  }
  bool open_section = false;
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case Block::kSection:
        if (open_section) h << "</section>\n";
        h << "<section id=\"" << b.anchor << "\">\n<h2>" << EscapeHtml(b.text) << "</h2>\n";
        open_section = true;
        break;
      case Block::kSubsection:
        h << "<h3>" << EscapeHtml(b.text) << "</h3>\n";
        break;
      case Block::kParagraph:
        h << "<p>" << EscapeHtml(b.text) << "</p>\n";
        break;
      case Block::kBullets:
        h << "<ul>\n";
        for (const auto& item : b.items) h << "<li>" << EscapeHtml(item) << "</li>\n";
        h << "</ul>\n";
        break;
      case Block::kKeyValues:
        HtmlKeyValues(h, b.text, b.key_values);
        break;
      case Block::kTable:
        HtmlTable(h, b.text, b.items, b.rows, b.note);
        break;
      case Block::kPicture:
        h << "<figure><img src=\"" << EscapeHtml(b.file) << "\" alt=\"" << EscapeHtml(b.text) << "\">";
        if (!b.text.empty()) h << "<figcaption>" << EscapeHtml(b.text) << "</figcaption>";
        h << "</figure>\n";
        break;
      case Block::kNote:
        h << "<div class=\"note\"><b>Note</b>" << EscapeHtml(b.text) << "</div>\n";
        break;
      case Block::kWarning:
        h << "<div class=\"warning\"><b>Warning</b>" << EscapeHtml(b.text) << "</div>\n";
        break;
    }
  }
  if (open_section) h << "</section>\n";
  h << "</main>\n</body>\n</html>\n";
  return h.str();
}

std::string Report::Markdown() const {
  std::ostringstream m;
  m << "# " << EscapeMarkdown(title_, false) << "\n";
  auto table = [&](const std::vector<std::string>& header, const std::vector<std::vector<Cell>>& rows) {
    m << "\n|";
    for (const auto& c : header) m << " " << EscapeMarkdown(c, true) << " |";
    m << "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) m << " --- |";
    m << "\n";
    for (const auto& row : rows) {
      m << "|";
      for (const auto& c : row) m << " " << MarkdownCell(c) << " |";
      m << "\n";
    }
  };
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case Block::kSection:
        m << "\n## " << EscapeMarkdown(b.text, false) << "\n";
        break;
      case Block::kSubsection:
        m << "\n### " << EscapeMarkdown(b.text, false) << "\n";
        break;
      case Block::kParagraph:
        m << "\n" << EscapeMarkdown(b.text, false) << "\n";
        break;
      case Block::kBullets:
        m << "\n";
        for (const auto& item : b.items) m << "- " << EscapeMarkdown(item, false) << "\n";
        break;
      case Block::kKeyValues: {
        bool notes = false;
        for (const auto& kv : b.key_values) notes = notes || !kv.note.empty();
        if (!b.text.empty()) m << "\n**" << EscapeMarkdown(b.text, false) << "**\n";
        std::vector<std::vector<Cell>> rows;
        for (const auto& kv : b.key_values) {
          std::vector<Cell> row = {Cell(kv.key), ValueCell(kv)};
          if (notes) row.push_back(Cell(kv.note));
          rows.push_back(row);
        }
        std::vector<std::string> header = {"quantity", "value"};
        if (notes) header.push_back("source / note");
        table(header, rows);
        break;
      }
      case Block::kTable:
        if (!b.text.empty()) m << "\n**" << EscapeMarkdown(b.text, false) << "**\n";
        table(b.items, b.rows);
        if (!b.note.empty()) m << "\n_" << EscapeMarkdown(b.note, false) << "_\n";
        break;
      case Block::kPicture:
        m << "\n![" << EscapeMarkdown(b.text, false) << "](" << b.file << ")\n";
        if (!b.text.empty()) m << "\n_" << EscapeMarkdown(b.text, false) << "_\n";
        break;
      case Block::kNote:
        m << "\n> **Note:** " << EscapeMarkdown(b.text, false) << "\n";
        break;
      case Block::kWarning:
        m << "\n> **Warning:** " << EscapeMarkdown(b.text, false) << "\n";
        break;
    }
  }
  return m.str();
}

void Report::WriteImages(const std::string& dir) const {
  for (const auto& b : blocks_) {
    if (b.kind != Block::kPicture || b.image.empty()) continue;
    const fs::path path = fs::path(dir) / b.file;
    std::error_code ec;
    const std::string key = fs::weakly_canonical(path, ec).string();
    if (std::find(written_.begin(), written_.end(), key) != written_.end() && fs::exists(path)) continue;
    fs::create_directories(path.parent_path());
    WritePng(b.image.front(), path.string());
    written_.push_back(key);
  }
}

void Report::WriteHtml(const std::string& dir) const {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("report: cannot create " + dir + ": " + ec.message());
  WriteImages(dir);
  const fs::path page = fs::path(dir) / "report.html";
  WriteText(page, Html());
  const std::vector<std::string> missing = MissingFiles(page.string());
  if (!missing.empty()) {
    std::string list;
    for (const auto& f : missing) list += (list.empty() ? "" : ", ") + f;
    throw InputError("report: " + page.string() + " names files that do not exist: " + list);
  }
}

void Report::WriteMarkdown(const std::string& path) const {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("report: cannot create " + dir.string() + ": " + ec.message());
  WriteImages(dir.string());
  WriteText(p, Markdown());
  for (const auto& f : Files()) {
    if (!fs::exists(dir / f)) throw InputError("report: " + path + " names " + f + ", which does not exist");
  }
}

std::vector<std::string> ReferencedFiles(const std::string& html) {
  static const std::regex ref(R"re(\b(?:src|href)\s*=\s*"([^"]*)")re", std::regex::icase);
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator(); ++it) {
    std::string v = (*it)[1].str();
    for (std::size_t pos = 0; (pos = v.find("&amp;", pos)) != std::string::npos; ++pos) v.replace(pos, 5, "&");
    if (v.empty() || v[0] == '#') continue;
    static const std::regex scheme(R"(^[A-Za-z][A-Za-z0-9+.-]*:)");
    if (std::regex_search(v, scheme)) continue;  // http:, https:, data:, mailto:
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> MissingFiles(const std::string& html_path) {
  std::ifstream in(html_path, std::ios::binary);
  if (!in) throw InputError("MissingFiles: cannot read " + html_path);
  std::ostringstream text;
  text << in.rdbuf();
  const fs::path dir = fs::path(html_path).parent_path();
  std::vector<std::string> missing;
  for (const auto& f : ReferencedFiles(text.str())) {
    if (!fs::exists(dir / f)) missing.push_back(f);
  }
  return missing;
}

}  // namespace forcebot::reports
