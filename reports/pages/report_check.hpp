// Test helpers for the run reports (test code only): the table cells of an HTML page and of a Markdown
// page in document order, normalised so the two can be compared, the image checks every report test
// makes (a valid PNG of the size it was made at, not blank), and the suite that runs a job once and writes its
// report for the tests of its page.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <string>
#include <system_error>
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

// A test suite that runs one job in-process, builds its report page and writes it into a temporary folder, once
// for the whole suite (a job takes seconds). Job gives the job's name (the folder, the set-up message) and its two
// steps:
//   static constexpr const char* kName;                                // "replay"
//   static Result Run(const std::string& out_dir);                      // the job, writing into out_dir
//   static RunReport Build(const Result& result, const ReportOptions& options);
// A failure while setting up fails every test of the suite (instead of gtest skipping them).
template <typename Job>
class JobReportSuite : public ::testing::Test {
 protected:
  using Result = decltype(Job::Run(std::string()));

  static void SetUpTestSuite() {
    dir_ = new std::string((std::filesystem::temp_directory_path() /
                            ("forcebot_" + std::string(Job::kName) + "_report_" + std::to_string(::getpid())))
                               .string());
    try {
      result_ = new Result(Job::Run(*dir_));
      ReportOptions ro;
      ro.on_step = [] { ++steps_; };
      report_ = new RunReport(Job::Build(*result_, ro));
      written_ = new std::vector<std::string>(WriteReportFiles(*report_, *dir_));
    } catch (const std::exception& e) {
      setup_error_ = new std::string(e.what());
    }
  }
  void SetUp() override {
    if (setup_error_) FAIL() << "setting up (" << Job::kName << ", report): " << *setup_error_;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    std::filesystem::remove_all(*dir_, ec);
    delete written_;
    delete report_;
    delete result_;
    delete dir_;
    delete setup_error_;
  }

  static inline std::string* dir_ = nullptr;
  static inline Result* result_ = nullptr;
  static inline RunReport* report_ = nullptr;
  static inline std::vector<std::string>* written_ = nullptr;
  static inline std::size_t steps_ = 0;
  static inline std::string* setup_error_ = nullptr;
};

}  // namespace forcebot::report_jobs::testing
