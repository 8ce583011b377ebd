// The replay report on the shipped subject01 trial slowed to the paper's 0.4 m/s (time scale 2.8, 3 s of
// loop), run in-process (data/rig/forcebot.yaml), written to a temporary folder and checked: every image a
// valid PNG of its set size and not blank, every file the HTML names present, the HTML and Markdown tables
// cell for cell the same, every target judged from replay.json's own figures, the measured velocity delay
// consistent with the profile's velocity-loop model, the user model echoed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "control/common/input_error.hpp"
#include "reports/draw/report.hpp"
#include "reports/pages/replay_report.hpp"
#include "reports/pages/report_check.hpp"

namespace forcebot::report_jobs {
namespace {

namespace fs = std::filesystem;
namespace rp = forcebot::reports;

// The replay job of this suite: subject01 at 0.4 m/s (time scale 2.8), 3 s of loop.
struct ReplayReportJob {
  static constexpr const char* kName = "replay";
  static replay::ReplayResult Run(const std::string& out_dir) {
    replay::ReplayOptions o;
    o.trial.markers_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/mocap/opensim_gait2392_subject01/subject01_walk1.trc";
    o.trial.grf_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/mocap/opensim_gait2392_subject01/subject01_walk1_grf.mot";
    o.profile_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";
    o.time_scale = 2.8;
    o.duration_s = 3.0;
    o.out_dir = out_dir;
    return replay::RunReplay(o);
  }
  static RunReport Build(const replay::ReplayResult& r, const ReportOptions& ro) { return BuildReplayReport(r, ro); }
};
class ReplayReportTest : public testing::JobReportSuite<ReplayReportJob> {};

TEST_F(ReplayReportTest, WritesThePageTheMarkdownAndEveryImage) {
  ASSERT_GE(written_->size(), 2u);
  for (const auto& p : *written_) EXPECT_TRUE(fs::exists(p)) << p;
  // Tracking, force path, axes, speed, faults and the strip.
  EXPECT_EQ(report_->images.size(), 6u);
  EXPECT_EQ(steps_, kReplayReportSteps);
  EXPECT_TRUE(rp::MissingFiles(*dir_ + "/report.html").empty());
  EXPECT_EQ(rp::ReferencedFiles(testing::ReadText(*dir_ + "/report.html")), report_->page.Files());
}

TEST_F(ReplayReportTest, ImagesAreValidPngsOfTheirSetSizeAndNotBlank) { testing::ExpectImagesValid(*report_, *dir_); }

TEST_F(ReplayReportTest, HtmlAndMarkdownHaveTheSameTableCells) {
  const auto html = testing::HtmlTableCells(testing::ReadText(*dir_ + "/report.html"));
  const auto md = testing::MarkdownTableCells(testing::ReadText(*dir_ + "/report.md"));
  ASSERT_GT(html.size(), 100u);
  ASSERT_EQ(html.size(), md.size());
  for (std::size_t i = 0; i < html.size(); ++i) ASSERT_EQ(html[i], md[i]) << "cell " << i;
}

TEST_F(ReplayReportTest, TargetsAreJudgedFromTheMetrics) {
  const replay::ReplayMetrics& m = result_->metrics;
  const std::string html = testing::ReadText(*dir_ + "/report.html");
  const auto row = [&](const std::string& name) {
    const auto rows = testing::HtmlRowsStartingWith(html, name);
    EXPECT_EQ(rows.size(), 1u) << name;
    return rows.empty() ? std::vector<std::string>(4) : rows.front();
  };
  const auto mark = [](bool good) { return good ? std::string(" (ok)") : std::string(" (over limit)"); };
  const double pa = m.phase_agreement;
  const auto pa_row = row("phase agreement (both feet, against the GRF truth)");
  EXPECT_EQ(pa_row[1], rp::FormatValue(pa, 4) + mark(pa >= 0.95));
  EXPECT_EQ(pa_row[2], "≥ 0.950");
  for (const char* axis : {"x", "z"}) {
    const bool x = axis[0] == 'x';
    const double p95 = x ? m.swing_force_p95_N.x : m.swing_force_p95_N.z;
    const double peak = x ? m.swing_force_peak_N.x : m.swing_force_peak_N.z;
    EXPECT_EQ(row(std::string("swing force p95 |f_") + axis + "|")[1], rp::FormatValue(p95, 3) + " N" + mark(p95 <= 40));
    EXPECT_EQ(row(std::string("swing force peak |f_") + axis + "|")[1], rp::FormatValue(peak, 3) + " N" + mark(peak <= 60));
  }
  const double track = m.swing_tracking_error_p95_mps;
  const auto tr = testing::HtmlRowsStartingWith(html, "swing tracking error p95 (outside ±50 ms of transitions)");
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_EQ(tr[0][1], rp::FormatValue(track, 3) + " m/s" + mark(track <= 0.1));
  const auto lv = static_cast<double>(m.limit_violations);
  EXPECT_EQ(row("limit violations (cycles beyond travel)")[1], Count(lv) + mark(lv == 0));
  // Every judged row carries exactly one mark; rows without a target none.
  for (const MetricRow& r : ReplayMetricRows(*result_)) {
    const auto cells = testing::HtmlRowsStartingWith(html, r.name);
    ASSERT_EQ(cells.size(), 1u) << r.name;
    const bool ok = cells[0][1].find("(ok)") != std::string::npos;
    const bool over = cells[0][1].find("(over limit)") != std::string::npos;
    if (r.judged) {
      EXPECT_EQ(ok, r.good) << r.name;
      EXPECT_EQ(over, !r.good) << r.name;
    } else {
      EXPECT_FALSE(ok || over) << r.name;
    }
  }
}

TEST_F(ReplayReportTest, DelayAgreesWithTheVelocityLoopModel) {
  // The servo model is v = e^{-d s} / (tau s + 1) v_cmd: a slow command comes out about d + tau later.
  const auto& vl = result_->profile.x.velocity_loop;
  const double model_ms = 1e3 * (vl.delay_s + vl.tau_s);
  for (int foot = 0; foot < 2; ++foot) {
    const TrackingDelay d = EstimateTrackingDelay(*result_, foot);
    ASSERT_GT(d.x.segments, 0u);
    EXPECT_NEAR(d.x.pooled_ms, model_ms, 5.0) << "foot " << foot;
    EXPECT_GT(d.x.pooled_correlation, 0.9);
    for (double s : d.x.segment_ms) {
      EXPECT_GE(s, 0.0);
      EXPECT_LE(s, 150.0);
    }
  }
}

TEST_F(ReplayReportTest, UserModelIsEchoed) {
  const std::string md = testing::ReadText(*dir_ + "/report.md");
  const sim::UserModel& um = result_->user_model;
  ASSERT_TRUE(um.active);
  EXPECT_NE(md.find("| leg stiffness | " + ShortNumber(um.leg_stiffness_N_per_m) + " N/m |"), std::string::npos);
  EXPECT_NE(md.find("| leg damping | " + ShortNumber(um.leg_damping_Ns_per_m) + " N·s/m |"), std::string::npos);
  EXPECT_NE(md.find("| mass | " + ShortNumber(um.mass_kg) + " kg |"), std::string::npos);
}

TEST_F(ReplayReportTest, FiguresCarryTheRunsData) {
  // Force path: arrows in swing and in stance, at their stated scales, on the right foot's positions.
  const rp::Figure path = ReplayForcePathFigure(*result_, 0);
  ASSERT_EQ(path.panels.size(), 1u);
  ASSERT_EQ(path.panels[0].arrows.size(), 2u);
  EXPECT_DOUBLE_EQ(path.panels[0].arrows[0].length_per_unit, 0.002);
  EXPECT_DOUBLE_EQ(path.panels[0].arrows[1].length_per_unit, 0.0002);
  EXPECT_TRUE(path.panels[0].equal_scale);
  // Stance forces carry the user's weight: the mean stance arrow points down.
  double fz = 0;
  for (double v : path.panels[0].arrows[1].v) fz += v;
  EXPECT_LT(fz / static_cast<double>(path.panels[0].arrows[1].v.size()), -200.0);
  // Fault timeline: the four modes labelled; the mode line is the run's.
  const rp::Figure faults = ReplayFaultFigure(*result_);
  ASSERT_EQ(faults.panels[0].limits.size(), 4u);
  EXPECT_EQ(faults.panels[0].limits[1].label, "active");
  EXPECT_EQ(faults.panels[0].lines[0].y.size(), result_->rows.size());
  // Tracking: target and actual are the log's command and velocity.
  const rp::Figure tracking = ReplayTrackingFigure(*result_, 0);
  ASSERT_EQ(tracking.panels.size(), 3u);
  EXPECT_DOUBLE_EQ(tracking.panels[0].lines[0].y[100], result_->rows[100].r.vx_cmd_mps);
  EXPECT_DOUBLE_EQ(tracking.panels[1].lines[1].y[100], result_->rows[100].r.vz_mps);
  EXPECT_THROW(ReplayTrackingFigure(*result_, 2), InputError);
}

}  // namespace
}  // namespace forcebot::report_jobs
