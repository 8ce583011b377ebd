// The fit report pages, built in-process and written to a temporary folder, then checked: the admittance page
// from FitAdmittance on the shipped profile (data/rig/forcebot.yaml, a coarse 9 x 9 grid, no polish) with a
// closed-loop check of two runs (one oscillating); the plant page from FitPlantFromLog on a synthetic log with a
// known velocity loop. Every image a valid PNG of its set size and not blank, every file the HTML names present,
// the HTML and Markdown tables cell for cell the same, the tables carrying the fit's own figures, oscillation
// marked bad, the model overlay following the measured velocity, the feasibility boundary on a hand-made grid.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "control/profile/profile_io.hpp"
#include "design/fit/synthetic_log.hpp"
#include "reports/draw/report.hpp"
#include "reports/pages/fit_report.hpp"
#include "reports/pages/report_check.hpp"

namespace forcebot::report_jobs {
namespace {

namespace fs = std::filesystem;
namespace rp = forcebot::reports;

struct Pages {
  std::string dir;
  fit::AdmittanceFitReport adm;
  fit::ClosedLoopCheck check;
  std::optional<RunReport> adm_page;
  fit::PlantFitReport plant;
  runtime::RigLogTable log;
  std::optional<RunReport> plant_page;
  std::size_t steps = 0;
};

class FitReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    p_ = new Pages;
    p_->dir = (fs::temp_directory_path() / ("forcebot_fit_report_" + std::to_string(::getpid()))).string();
    try {
      const std::string profile_path = std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml";
      const profile::RigProfile profile = profile::LoadProfileOrThrow(profile_path);
      fit::AdmittanceFitOptions o;
      o.mass_points = o.damping_points = 9;
      o.polish = false;
      o.nominal_user_comparison = false;
      p_->adm = fit::FitAdmittance(profile, o, p_->dir + "/adm", profile_path);
      p_->check.time_scale = 2.8;
      p_->check.trial = "subject01_walk1.trc";
      p_->check.oscillation_rms_max_N = 10.0;
      p_->check.fitted_gains_ok = false;
      fit::ClosedLoopRun fitted_run, paper_run;
      fitted_run.gains = "fitted";
      fitted_run.user = "stiffest";
      fitted_run.leg_stiffness_N_per_m = 8000;
      fitted_run.leg_damping_Ns_per_m = 20;
      fitted_run.metrics.swing_force_p95_N = {21.5, 17.25};
      fitted_run.swing_force_fast_rms_N = 2.5;
      paper_run = fitted_run;
      paper_run.gains = "paper";
      paper_run.metrics.swing_force_p95_N = {55.5, 48.0};
      paper_run.swing_force_fast_rms_N = 14.5;
      paper_run.sustained_oscillation = true;
      paper_run.metrics.safe_stops = 1;
      paper_run.metrics.first_fault = control::FaultCode::kSensorOutOfRange;
      p_->check.runs = {fitted_run, paper_run};
      ReportOptions ro;
      ro.on_step = [] { ++p_->steps; };
      p_->adm_page = BuildFitAdmittanceReport(p_->adm, &p_->check, ro);
      WriteReportFiles(*p_->adm_page, p_->dir + "/adm");

      fit::testing::SyntheticLogOptions so;
      so.duration_s = 6.0;
      so.plant[0] = {1.0, 0.008, 0.004};
      so.plant[1] = {0.95, 0.012, 0.006};
      const std::string log_path = p_->dir + "/plant_log.csv";
      fs::create_directories(p_->dir);
      runtime::WriteRigLogCsv(fit::testing::MakeSyntheticLog(so), log_path);
      p_->plant = fit::FitPlantFromLog(log_path, {"r_x", "r_z"}, p_->dir + "/plant");
      p_->log = runtime::ReadRigLogCsv(log_path);
      p_->plant_page = BuildFitPlantReport(p_->plant, p_->log, ro);
      WriteReportFiles(*p_->plant_page, p_->dir + "/plant");
    } catch (const std::exception& e) {
      error_ = new std::string(e.what());
    }
  }
  void SetUp() override {
    if (error_) FAIL() << "setting up (fits, pages): " << *error_;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(p_->dir, ec);
    delete p_;
    delete error_;
  }
  static Pages* p_;
  static std::string* error_;
};
Pages* FitReportTest::p_ = nullptr;
std::string* FitReportTest::error_ = nullptr;

void ExpectSameTables(const std::string& dir) {
  const auto html = testing::HtmlTableCells(testing::ReadText(dir + "/report.html"));
  const auto md = testing::MarkdownTableCells(testing::ReadText(dir + "/report.md"));
  ASSERT_GT(html.size(), 20u);
  ASSERT_EQ(html.size(), md.size());
  for (std::size_t i = 0; i < html.size(); ++i) ASSERT_EQ(html[i], md[i]) << "cell " << i;
}

TEST_F(FitReportTest, AdmittancePageHasBothMapsAndEveryFile) {
  const std::string dir = p_->dir + "/adm";
  ASSERT_EQ(p_->adm_page->images.size(), 2u);  // x and z maps
  EXPECT_TRUE(rp::MissingFiles(dir + "/report.html").empty());
  EXPECT_TRUE(fs::exists(dir + "/report.md"));
  testing::ExpectImagesValid(*p_->adm_page, dir);
  ExpectSameTables(dir);
}

TEST_F(FitReportTest, AdmittanceTablesCarryTheFitsFigures) {
  const std::string html = testing::ReadText(p_->dir + "/adm/report.html");
  for (const auto* a : {&p_->adm.fit.x, &p_->adm.fit.z}) {
    const auto rows = testing::HtmlRowsStartingWith(html, "virtual mass m_v");
    ASSERT_EQ(rows.size(), 2u);
    const auto& row = rows[a->axis == 'x' ? 0 : 1];
    ASSERT_GE(row.size(), 3u);
    EXPECT_EQ(row[1], ShortNumber(a->fitted.mass_kg) + " kg");
    EXPECT_EQ(row[2], "8 kg");
  }
  // The paper's run oscillates: marked bad, and the fitted one good.
  const auto runs = testing::HtmlRowsStartingWith(html, "paper");
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_EQ(runs[0].size(), 9u);
  EXPECT_NE(runs[0][7].find("yes"), std::string::npos);
  EXPECT_NE(runs[0][7].find(rp::MarkText(rp::Mark::kBad)), std::string::npos);
  EXPECT_NE(runs[0][8].find("sensor_out_of_range"), std::string::npos);
  const auto fitted = testing::HtmlRowsStartingWith(html, "fitted");
  ASSERT_EQ(fitted.size(), 1u);
  EXPECT_NE(fitted[0][7].find(rp::MarkText(rp::Mark::kGood)), std::string::npos);
  EXPECT_EQ(fitted[0][4], "21.5 N");
}

TEST_F(FitReportTest, AdmittanceWithoutCheckSaysNotRun) {
  const RunReport page = BuildFitAdmittanceReport(p_->adm, nullptr);
  EXPECT_NE(page.page.Html().find("Not run"), std::string::npos);
}

TEST_F(FitReportTest, FeasibleBoundaryFollowsTheCellEdges) {
  fit::Heatmap h;
  h.mass_kg = {1, 10, 100};
  h.damping_Ns_per_m = {1, 10};
  h.feasible = {0, 1, 1, 0, 0, 1};  // row c = 1: m 10, 100 feasible; row c = 10: m 100
  h.swing_force_rms_N = h.stability_margin = h.min_damping_ratio = std::vector<double>(6, 1.0);
  const rp::LineSeries b = FeasibleBoundary(h);
  // Vertical edges at log m = 0.5 (row 0) and 1.5 (row 1); horizontal edge at log c = 0.5 over m = 10.
  ASSERT_EQ(b.x.size(), 9u);
  EXPECT_DOUBLE_EQ(b.x[0], 0.5);
  EXPECT_DOUBLE_EQ(b.y[0], -0.5);
  EXPECT_DOUBLE_EQ(b.y[1], 0.5);
  EXPECT_DOUBLE_EQ(b.x[3], 0.5);
  EXPECT_DOUBLE_EQ(b.x[4], 1.5);
  EXPECT_DOUBLE_EQ(b.y[3], 0.5);
  EXPECT_DOUBLE_EQ(b.x[6], 1.5);
  EXPECT_DOUBLE_EQ(b.y[6], 0.5);
  EXPECT_DOUBLE_EQ(b.y[7], 1.5);
}

TEST_F(FitReportTest, PlantPageHasAnOverlayPerAxisAndEveryFile) {
  const std::string dir = p_->dir + "/plant";
  ASSERT_EQ(p_->plant.axes.size(), 2u);
  EXPECT_EQ(p_->plant_page->images.size(), 2u);
  EXPECT_EQ(p_->steps, 4u);  // 2 maps + 2 overlays
  EXPECT_TRUE(rp::MissingFiles(dir + "/report.html").empty());
  testing::ExpectImagesValid(*p_->plant_page, dir);
  const auto html = testing::HtmlTableCells(testing::ReadText(dir + "/report.html"));
  const auto md = testing::MarkdownTableCells(testing::ReadText(dir + "/report.md"));
  ASSERT_GE(html.size(), 16u);  // header + 2 rows of 8
  EXPECT_EQ(html, md);
  const auto rows = testing::HtmlRowsStartingWith(testing::ReadText(dir + "/report.html"), "r_x");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0][4], rp::FormatValue(p_->plant.axes[0].nrmse, 3));
}

TEST_F(FitReportTest, ModelOverlayFollowsTheMeasuredVelocity) {
  for (const auto& a : p_->plant.axes) {
    ASSERT_TRUE(a.identifiable) << a.axis << ": " << a.message;
    const PlantOverlay ov = PlantOverlayOf(a, p_->log, 3.0);
    ASSERT_EQ(ov.t_s.size(), 3000u);
    double mean = 0, var = 0;
    for (double v : ov.measured_mps) mean += v;
    mean /= static_cast<double>(ov.measured_mps.size());
    for (double v : ov.measured_mps) var += (v - mean) * (v - mean);
    const double sd = std::sqrt(var / static_cast<double>(ov.measured_mps.size()));
    // The stretch moves (walking commands), and the model explains it: residual well under the signal.
    EXPECT_GT(sd, 0.05) << a.axis;
    EXPECT_LT(ov.rms_residual_mps, 0.1 * sd) << a.axis;
    // Not merely the command: the delay and lag leave the command further from the measurement.
    double cmd2 = 0;
    for (std::size_t i = 0; i < ov.t_s.size(); ++i) cmd2 += std::pow(ov.command_mps[i] - ov.measured_mps[i], 2);
    EXPECT_LT(ov.rms_residual_mps, std::sqrt(cmd2 / static_cast<double>(ov.t_s.size()))) << a.axis;
  }
}

}  // namespace
}  // namespace forcebot::report_jobs
