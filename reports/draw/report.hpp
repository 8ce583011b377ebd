// One report per run (size, fit, replay): a self-contained report.html (inline CSS, no scripts, no
// external fetches; images are PNG files beside it, referenced by relative name) and the same content as
// Markdown, both written from the same builder. Report time only.
//
//   Report r("Sizing: forcebot rig");
//   r.Section("Requirements").Paragraph("...")
//    .KeyValues("Peaks at the gearbox output", {{"X torque", "24.1", "N·m", "paper", Mark::kNone}})
//    .Table("Paper vs ours", {"quantity", "paper", "ours"}, {{"X torque [N·m]", "24.1", {"22.7", Mark::kGood}}})
//    .Plot(figure, "x_time.png", "X axis: torque and speed over two strides")
//    .Warning("moving masses are estimates");
//   r.WriteHtml(dir);                       // dir/report.html + dir/x_time.png
//   r.WriteMarkdown(dir + "/report.md");
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "reports/draw/image.hpp"

namespace forcebot::reports {

struct Figure;

// How a value is highlighted: in HTML by colour and a badge, in Markdown by the same badge text.
enum class Mark { kNone, kUnverified, kWarning, kGood, kBad };
// The badge text for a mark ("" for kNone): "unverified", "check", "ok", "over limit".
std::string MarkText(Mark mark);

struct Cell {
  std::string text;
  Mark mark = Mark::kNone;
  Cell() = default;
  Cell(const char* t) : text(t) {}                       // NOLINT: cells are written as string literals
  Cell(std::string t) : text(std::move(t)) {}            // NOLINT
  Cell(std::string t, Mark m) : text(std::move(t)), mark(m) {}
};

struct KeyValue {
  std::string key;
  std::string value;
  std::string unit;   // shown after the value
  std::string note;   // provenance or comment
  Mark mark = Mark::kNone;
};

class Report {
 public:
  explicit Report(std::string title);

  Report& Section(const std::string& heading);     // a top-level section (listed in the contents)
  Report& Subsection(const std::string& heading);
  Report& Paragraph(const std::string& text);
  Report& Bullets(const std::vector<std::string>& items);
  Report& KeyValues(const std::string& caption, const std::vector<KeyValue>& rows);
  // A data table; every row must have header.size() cells.
  Report& Table(const std::string& caption, const std::vector<std::string>& header,
                const std::vector<std::vector<Cell>>& rows, const std::string& note = "");
  // An image file that will already be in the report directory when the page is written.
  Report& Picture(const std::string& file, const std::string& caption);
  // An image the report writes into its directory under file.
  Report& Picture(const Image& image, const std::string& file, const std::string& caption);
  // A figure rendered now (MathGL) and written under file.
  Report& Plot(const Figure& figure, const std::string& file, const std::string& caption);
  Report& Note(const std::string& text);
  Report& Warning(const std::string& text);

  // The page as text (no files written).
  std::string Html() const;
  std::string Markdown() const;
  // The files the page names, relative to the report directory, in order of appearance.
  std::vector<std::string> Files() const;

  // Writes the report's own images into dir, then dir/report.html; creates dir. Throws InputError
  // (naming the files) if the written page names a file that does not exist.
  void WriteHtml(const std::string& dir) const;
  // Writes the report's own images beside path, then the Markdown page at path.
  void WriteMarkdown(const std::string& path) const;

 private:
  struct Block {
    enum Kind { kSection, kSubsection, kParagraph, kBullets, kKeyValues, kTable, kPicture, kNote, kWarning } kind;
    std::string text;                        // heading, paragraph, caption, note
    std::vector<std::string> items;          // bullets; table header
    std::vector<KeyValue> key_values;
    std::vector<std::vector<Cell>> rows;
    std::string note;                        // under a table
    std::string file;                        // picture
    std::vector<Image> image;                // 0 or 1: pixels the report writes itself
    std::string anchor;                      // section id
  };
  std::string title_;
  std::vector<Block> blocks_;
  mutable std::vector<std::string> written_;  // image paths already written (images never change)
  void WriteImages(const std::string& dir) const;
};

// File references (src="..." and href="..." that are not URLs, data: or #anchors) in an HTML text.
std::vector<std::string> ReferencedFiles(const std::string& html);
// The references of the HTML file at html_path that do not exist relative to its directory.
std::vector<std::string> MissingFiles(const std::string& html_path);

// Numbers for tables: significant digits, no exponent for ordinary magnitudes, a real minus sign.
std::string FormatValue(double value, int significant = 3);

}  // namespace forcebot::reports
