// The sizing report on the shipped subject01 trial: the sizing job runs in-process (data/rig/forcebot.yaml,
// data/catalog), its report is written to a temporary folder, then the page is checked: every image a
// valid PNG of its set size and not blank, every file the HTML names present, the HTML and Markdown
// tables cell for cell the same, the unverified assumptions marked, and the figures' limit lines the
// catalog's numbers (with the RMS line agreeing with the sizing's own figure).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "reports/draw/report.hpp"
#include "reports/pages/report_check.hpp"
#include "reports/pages/sizing_report.hpp"

namespace forcebot::report_jobs {
namespace {

namespace fs = std::filesystem;
namespace rp = forcebot::reports;

// The sizing job of this suite: subject01, the shipped profile and catalog.
struct SizingReportJob {
  static constexpr const char* kName = "sizing";
  static sizing::SizeResult Run(const std::string& out_dir) {
    sizing::SizeOptions o;
    o.trial.markers_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
    o.trial.grf_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
    o.profile_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";
    o.catalog_dir = std::string(FORCEBOT_SOURCE_DIR) + "/data/catalog";
    o.out_dir = out_dir;
    return sizing::RunSizing(o);
  }
  static RunReport Build(const sizing::SizeResult& r, const ReportOptions& ro) { return BuildSizingReport(r, ro); }
};
class SizingReportTest : public testing::JobReportSuite<SizingReportJob> {};

TEST_F(SizingReportTest, WritesThePageTheMarkdownAndEveryImage) {
  ASSERT_GE(written_->size(), 2u);
  EXPECT_EQ(written_->at(0), *dir_ + "/report.html");
  EXPECT_EQ(written_->at(1), *dir_ + "/report.md");
  for (const auto& p : *written_) EXPECT_TRUE(fs::exists(p)) << p;
  // Four time figures, two envelope figures and the strip.
  EXPECT_EQ(report_->images.size(), 7u);
  EXPECT_EQ(steps_, kSizingReportSteps);
  EXPECT_TRUE(rp::MissingFiles(*dir_ + "/report.html").empty());
  const auto refs = rp::ReferencedFiles(testing::ReadText(*dir_ + "/report.html"));
  EXPECT_EQ(refs, report_->page.Files());
  // The Markdown names the same images.
  const std::string md = testing::ReadText(*dir_ + "/report.md");
  for (const auto& f : report_->page.Files()) EXPECT_NE(md.find("](" + f + ")"), std::string::npos) << f;
}

TEST_F(SizingReportTest, ImagesAreValidPngsOfTheirSetSizeAndNotBlank) {
  testing::ExpectImagesValid(*report_, *dir_);
  const ReportOptions defaults;
  for (const auto& spec : report_->images) {
    if (spec.file == "sizing_strip.png") {
      // 2 x 2 renders with 30 px captions and 8 px gaps.
      EXPECT_EQ(spec.width_px, 2 * defaults.strip_width_px + 8);
      EXPECT_EQ(spec.height_px, 2 * (defaults.strip_height_px + 30) + 8);
    } else {
      EXPECT_EQ(spec.width_px, defaults.figure_width_px) << spec.file;
    }
  }
}

TEST_F(SizingReportTest, HtmlAndMarkdownHaveTheSameTableCells) {
  const auto html = testing::HtmlTableCells(testing::ReadText(*dir_ + "/report.html"));
  const auto md = testing::MarkdownTableCells(testing::ReadText(*dir_ + "/report.md"));
  ASSERT_GT(html.size(), 200u);
  ASSERT_EQ(html.size(), md.size());
  for (std::size_t i = 0; i < html.size(); ++i) ASSERT_EQ(html[i], md[i]) << "cell " << i;
}

TEST_F(SizingReportTest, UnverifiedAssumptionsAreMarked) {
  const std::string html = testing::ReadText(*dir_ + "/report.html");
  const std::string md = testing::ReadText(*dir_ + "/report.md");
  const nlohmann::json list = sizing::SizingJson(*result_)["assumptions"];
  std::size_t unverified = 0;
  for (const auto& a : list) {
    std::string name = a["name"].get<std::string>();
    SCOPED_TRACE(name);
    // Catalog numbers are listed under their file's name, not its whole path.
    const auto colon = name.find(": ");
    if (colon != std::string::npos && name.rfind('/', colon) != std::string::npos) name = name.substr(name.rfind('/', colon) + 1);
    const auto rows = testing::HtmlRowsStartingWith(html, name);
    ASSERT_FALSE(rows.empty());
    const auto& row = rows.front();
    ASSERT_EQ(row.size(), 5u);
    if (!a["verified"].get<bool>()) {
      ++unverified;
      EXPECT_EQ(row[4], "no (unverified)");
      EXPECT_NE(row[1].find("(unverified)"), std::string::npos);
    } else {
      EXPECT_EQ(row[4], "yes");
      EXPECT_EQ(row[1].find("(unverified)"), std::string::npos);
    }
  }
  // The shipped rig description's moving masses are estimates: the list must hold some.
  EXPECT_GT(unverified, 0u);
  std::size_t md_marks = 0;
  for (std::size_t pos = 0; (pos = md.find("| no _(unverified)_ |", pos)) != std::string::npos; ++pos) ++md_marks;
  EXPECT_EQ(md_marks, unverified);
}

TEST_F(SizingReportTest, SummaryNamesTheSelectionAndTable1CarriesTheSizingFigures) {
  const std::string html = testing::ReadText(*dir_ + "/report.html");
  ASSERT_NE(result_->x.selected, nullptr);
  ASSERT_NE(result_->z.selected, nullptr);
  const auto row = testing::HtmlRowsStartingWith(html, "max torque |τ|");
  ASSERT_EQ(row.size(), 1u);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f N·m", result_->x.selected->figures.peak_out_torque_Nm);
  EXPECT_EQ(row[0][1], buf);
  EXPECT_EQ(row[0][2], "24.1 N·m");
  std::snprintf(buf, sizeof buf, "%.1f N·m", result_->z.selected->figures.peak_out_torque_Nm);
  EXPECT_EQ(row[0][4], buf);
  EXPECT_EQ(row[0][5], "40.3 N·m");
  // The closest failing candidates are listed with every reason they fail, marked.
  const ReportOptions defaults;
  for (const auto* a : {&result_->x, &result_->z}) {
    std::size_t listed = 0, failing = 0;
    for (const auto& c : a->sweep) {
      if (c.passes || failing++ >= defaults.candidates_shown) continue;
      std::string why;
      for (const auto& reason : c.reasons) why += (why.empty() ? "" : "; ") + reason;
      for (const auto& r : testing::HtmlRowsStartingWith(html, std::to_string(c.rank)))
        if (r.size() == 7 && r[6] == why + " (over limit)") {
          ++listed;
          break;
        }
    }
    EXPECT_EQ(listed, std::min(failing, defaults.candidates_shown)) << a->axis;
  }
}

TEST_F(SizingReportTest, TimeFigureLimitsAreTheCatalogsAndTheRmsLineIsTheSizingsFigure) {
  for (const std::string axis : {"x", "z"}) {
    SCOPED_TRACE(axis);
    const sizing::AxisResult& a = axis == "x" ? result_->x : result_->z;
    const sizing::Candidate& c = *a.selected;
    const sizing::Motor& m = *result_->catalog.FindMotor(c.motor);
    const rp::Figure motor = SizingTimeFigure(*result_, axis, true);
    ASSERT_EQ(motor.panels.size(), 4u);
    for (int foot = 0; foot < 2; ++foot) {
      const auto& tq = motor.panels[static_cast<std::size_t>(foot)].limits;
      ASSERT_EQ(tq.size(), 5u);
      EXPECT_DOUBLE_EQ(tq[0].y, m.peak_torque_Nm.value);
      EXPECT_DOUBLE_EQ(tq[1].y, m.rated_torque_Nm.value);
      EXPECT_DOUBLE_EQ(tq[2].y, -m.rated_torque_Nm.value);
      // The RMS line agrees with the sizing's per-foot RMS motor torque (computed independently there).
      EXPECT_NEAR(tq[4].y, c.per_foot[static_cast<std::size_t>(foot)].rms_motor_torque_Nm,
                  1e-9 + 1e-9 * std::abs(tq[4].y));
      const auto& sp = motor.panels[2 + static_cast<std::size_t>(foot)].limits;
      EXPECT_DOUBLE_EQ(sp[0].y, m.max_speed_rpm.value);
      // The drawn torque never exceeds the figure the sizing reports as the peak.
      double peak = 0;
      for (double v : motor.panels[static_cast<std::size_t>(foot)].lines[0].y) peak = std::max(peak, std::abs(v));
      EXPECT_LE(peak, c.figures.peak_motor_torque_Nm * (1 + 1e-9));
    }
    const rp::Figure out = SizingTimeFigure(*result_, axis, false);
    const sizing::GearStage& g = *result_->catalog.FindStage(c.gearbox, c.gear_ratio);
    EXPECT_NEAR(out.panels[0].limits[1].y, m.rated_torque_Nm.value * c.gear_ratio * g.efficiency.value, 1e-9);
    EXPECT_NEAR(out.panels[2].limits[0].y, m.max_speed_rpm.value / c.gear_ratio, 1e-9);
  }
}

TEST_F(SizingReportTest, EnvelopeFigureShowsTheSelectedAndThePapersDrivetrain) {
  for (const std::string axis : {"x", "z"}) {
    const sizing::AxisResult& a = axis == "x" ? result_->x : result_->z;
    const rp::Figure f = SizingEnvelopeFigure(*result_, axis);
    ASSERT_GE(f.panels.size(), 1u);
    ASSERT_LE(f.panels.size(), 4u);
    EXPECT_NE(f.panels[0].title.find("selected"), std::string::npos) << f.panels[0].title;
    if (a.paper && a.paper != a.selected) {
      ASSERT_GE(f.panels.size(), 2u);
      EXPECT_NE(f.panels[1].title.find("paper's drivetrain"), std::string::npos) << f.panels[1].title;
    }
  }
}

TEST_F(SizingReportTest, RenderOffLeavesANoteAndNoStrip) {
  ReportOptions o;
  o.render = false;
  const RunReport r = BuildSizingReport(*result_, o);
  EXPECT_EQ(r.images.size(), 6u);
  EXPECT_NE(r.page.Markdown().find("render strip was left out"), std::string::npos);
}

}  // namespace
}  // namespace forcebot::report_jobs
