// Tests of the MathGL figures: each plot type writes a valid PNG of the set size that is not blank, and
// the pixels say what the data says (points where they belong, arrows ending where the force points, contours on the level set); bad input is an
// InputError; legends and limit labels keep off the data.
#include "reports/draw/plot.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "control/common/input_error.hpp"
#include "reports/draw/plot_test_util.hpp"

namespace forcebot::reports {
namespace {

std::string TempPath(const std::string& name) { return testing::TempPath("forcebot_reports_plot_test", name); }
using testing::ColourNear;
using testing::ExpectValidPng;

Panel SinePanel() {
  Panel p;
  p.title = "sine";
  p.x = {"time", "s"};
  p.y = {"torque", "N·m"};
  LineSeries l;
  for (int k = 0; k <= 400; ++k) {
    l.x.push_back(0.005 * k);
    l.y.push_back(10 * std::sin(0.005 * k * 6.28318));
  }
  l.label = "torque";
  p.lines.push_back(l);
  return p;
}

TEST(Plot, LineFigureIsAValidNonBlankPngOfTheSetSize) {
  Figure f;
  f.width_px = 900;
  f.height_px = 420;
  f.title = "one panel";
  Panel p = SinePanel();
  p.bands = BandsWhere({0, 0.5, 1.0, 1.5, 2.0}, {true, true, false, false, true}, "stance");
  p.limits.push_back({6.37, "rated 6.37 N·m"});
  p.markers.push_back({1.0, "toe-off"});
  f.panels = {p};
  const std::string path = TempPath("line.png");
  SavePng(f, path);
  ExpectValidPng(path, 900, 420);
}

TEST(Plot, RenderedLineLiesWhereTheLayoutSays) {
  Figure f;
  f.width_px = 800;
  f.height_px = 400;
  Panel p = SinePanel();
  p.lines[0].colour = colours::kVermillion;
  p.lines[0].width_px = 3;
  p.legend = LegendPlace::kNone;
  f.panels = {p};
  const Image img = Render(f);
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, 400);
  const PanelLayout L = Layout(f).at(0);
  // Top row first: the sine's peak (t = 0.25 s) is near the top of the box, its trough near the bottom.
  EXPECT_TRUE(ColourNear(img, L.PixelX(0.25), L.PixelY(10.0), colours::kVermillion, 3));
  EXPECT_TRUE(ColourNear(img, L.PixelX(0.75), L.PixelY(-10.0), colours::kVermillion, 3));
  EXPECT_FALSE(ColourNear(img, L.PixelX(0.25), L.PixelY(-10.0), colours::kVermillion, 3));
  EXPECT_LT(L.PixelY(10.0), L.PixelY(-10.0));
}

TEST(Plot, QuiverArrowsPointTheWayTheForceDoes) {
  Panel p;
  p.title = "force along the path";
  p.x = {"x", "m"};
  p.y = {"z", "m"};
  p.equal_scale = true;
  p.lines.push_back({{-0.3, 0.3}, {0.1, 0.1}, "path", colours::kBlue, 2});
  ArrowSeries a;
  a.x = {-0.2, 0.2};
  a.y = {0.1, 0.1};
  a.u = {0, 100};
  a.v = {-100, 0};
  a.length_per_unit = 0.001;  // 100 N -> 0.1 m
  a.label = "force";
  a.key_value = 50;
  a.key_label = "50 N";
  a.colour = colours::kOrange;
  p.arrows.push_back(a);
  Figure f;
  f.width_px = 900;
  f.height_px = 450;
  f.panels = {p};
  const Image img = Render(f);
  const PanelLayout L = Layout(f).at(0);
  // Equal scale: one metre is as long in x as in z.
  const double px_per_m_x = (L.right_px - L.left_px) / (L.x_max - L.x_min);
  const double px_per_m_y = (L.bottom_px - L.top_px) / (L.y_max - L.y_min);
  EXPECT_NEAR(px_per_m_x, px_per_m_y, 0.01 * px_per_m_x);
  // The downward arrow ends 0.1 m below its base, the forward one 0.1 m ahead; nothing orange upward.
  EXPECT_TRUE(ColourNear(img, L.PixelX(-0.2), L.PixelY(0.0), colours::kOrange, 3, 60));
  EXPECT_TRUE(ColourNear(img, L.PixelX(0.3), L.PixelY(0.1), colours::kOrange, 3, 60));
  EXPECT_FALSE(ColourNear(img, L.PixelX(-0.2), L.PixelY(0.2), colours::kOrange, 3, 60));
  EXPECT_GT(LumaVariance(img), 200.0);
}

TEST(Plot, HeatMapColoursFollowTheValueAndTheBoldContourFollowsTheLevel) {
  HeatMap h;
  for (int i = 0; i <= 20; ++i) h.x.push_back(i);
  for (int j = 0; j <= 10; ++j) h.y.push_back(2.0 * j);
  for (double y : h.y) {
    for (double x : h.x) h.z.push_back(x - y);  // zero on the diagonal y = x
  }
  h.value_name = "margin";
  h.value_unit = "-";
  h.bold_levels = {0.0};
  h.bold_label = "margin = 0";
  h.contour_levels = {-10, 10};
  Panel p;
  p.x = {"m_{v}", "kg"};
  p.y = {"c_{v}", "N·s/m"};
  p.heat_map = h;
  p.points.push_back({{15}, {5}, "fitted", colours::kSkyBlue, Marker::kCircle, 12});
  Figure f;
  f.width_px = 900;
  f.height_px = 500;
  f.panels = {p};
  const std::string path = TempPath("heat.png");
  SavePng(f, path);
  ExpectValidPng(path, 900, 500);
  const Image img = ReadPng(path);
  const PanelLayout L = Layout(f).at(0);
  auto luma = [&](double x, double y) {
    const std::uint8_t* q = img.At(L.PixelX(x), L.PixelY(y));
    return 0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2];
  };
  // viridis: low values dark, high values bright.
  EXPECT_LT(luma(1, 18), luma(19, 1) - 100);
  // The bold level-0 contour runs along y = x.
  for (double x : {4.0, 8.0, 12.0}) EXPECT_TRUE(ColourNear(img, L.PixelX(x), L.PixelY(x), Colour{0, 0, 0}, 2, 60)) << x;
  EXPECT_TRUE(ColourNear(img, L.PixelX(15), L.PixelY(5), colours::kSkyBlue, 2, 30));
}

TEST(Plot, StackedPanelsShareTheirLeftEdge) {
  Figure f;
  f.width_px = 900;
  f.height_px = 700;
  Panel a = SinePanel();
  Panel b = SinePanel();
  for (double& v : b.lines[0].y) v *= 1000;  // wider tick labels
  f.panels = {a, b};
  const auto L = Layout(f);
  EXPECT_EQ(L[0].left_px, L[1].left_px);
  EXPECT_EQ(L[0].right_px, L[1].right_px);
  EXPECT_LT(L[0].bottom_px, L[1].top_px);
}

TEST(Plot, LegendGoesInsideOnlyWhenACornerIsFree) {
  Figure f;
  f.width_px = 1000;
  f.height_px = 450;
  Panel sparse;
  sparse.x = {"x", "m"};
  sparse.y = {"y", "m"};
  sparse.lines.push_back({{0, 1}, {0, 0.1}, "low line", colours::kBlue, 2});
  sparse.lines.push_back({{0, 1}, {0, 1}, "", colours::kGrey, 1});  // diagonal: top-left stays free
  f.panels = {sparse};
  const PanelLayout inside = Layout(f).at(0);
  Panel dense = SinePanel();  // the sine crosses every corner region
  for (int k = 0; k < 4; ++k) dense.lines.push_back({{0, 2}, {k % 2 ? -10.0 : 10.0, k % 2 ? 10.0 : -10.0}, "x" + std::to_string(k)});
  f.panels = {dense};
  const PanelLayout outside = Layout(f).at(0);
  // With the legend inside, the axes reach close to the right edge; outside, a legend column is left.
  EXPECT_GT(inside.right_px, f.width_px - 40);
  EXPECT_LT(outside.right_px, f.width_px - 100);
}

TEST(Plot, BadInputIsAnInputErrorNamingWhat) {
  Figure f;
  Panel p = SinePanel();
  p.y.unit = "";
  f.panels = {p};
  try {
    Render(f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("torque"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unit"), std::string::npos) << e.what();
  }
  p = SinePanel();
  p.lines[0].y.pop_back();
  f.panels = {p};
  EXPECT_THROW(Render(f), InputError);
  f.panels = {};
  EXPECT_THROW(Render(f), InputError);
  f.panels = {SinePanel()};
  f.width_px = 10;
  EXPECT_THROW(Render(f), InputError);
  HeatMap h;
  h.x = {0, 1};
  h.y = {0, 1};
  h.z = {1, 2, 3};
  h.value_unit = "N";
  p = SinePanel();
  p.heat_map = h;
  f.width_px = 800;
  f.panels = {p};
  EXPECT_THROW(Render(f), InputError);
}

TEST(Plot, BandsWhereCoversTheFlaggedSpans) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6};
  const std::vector<bool> on = {true, true, false, false, true, true, true};
  const auto bands = BandsWhere(t, on, "stance");
  ASSERT_EQ(bands.size(), 2u);
  EXPECT_DOUBLE_EQ(bands[0].x0, 0.0);
  EXPECT_DOUBLE_EQ(bands[0].x1, 1.5);
  EXPECT_DOUBLE_EQ(bands[1].x0, 3.5);
  EXPECT_DOUBLE_EQ(bands[1].x1, 6.0);
  EXPECT_THROW(BandsWhere({0, 1}, {true}, "x"), InputError);
}

TEST(Plot, CaptionBandHasText) {
  const Image band = TextBand("heel strike", 320, 30);
  EXPECT_EQ(band.width, 320);
  EXPECT_EQ(band.height, 30);
  EXPECT_GT(LumaVariance(band), 100.0);
}

TEST(Plot, ATypicalFigureTakesWellUnderHalfASecond) {
  Figure f;
  f.width_px = 1200;
  f.height_px = 500;
  f.panels = {SinePanel(), SinePanel()};
  Render(f);  // the first call per thread loads MathGL's font
  const auto t0 = std::chrono::steady_clock::now();
  SavePng(f, TempPath("timed.png"));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 500.0);
}

}  // namespace
}  // namespace forcebot::reports
