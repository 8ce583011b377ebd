// The shared report pieces on synthetic inputs with known answers: gait moments from stance flags, the
// cross-correlation delay (a known delay recovered), swing segments away from transitions, limit-label
// thinning on a real layout, model short names, strides, strip scenes.
#include <gtest/gtest.h>

#include <cmath>

#include "control/common/input_error.hpp"
#include "reports/pages/report_common.hpp"

namespace forcebot::report_jobs {
namespace {

namespace rp = forcebot::reports;

std::vector<bool> Flags(const std::string& s) {
  std::vector<bool> v;
  for (char c : s) v.push_back(c == '1');
  return v;
}

TEST(GaitMoments, LastWholeCycleAndItsMidpoints) {
  // Heel strikes at 2, 10 and 18; toe-offs at 6 and 14; the last whole cycle is 10..18.
  const auto m = FindGaitMoments(Flags("0011110000111100001111"));
  ASSERT_TRUE(m.found);
  EXPECT_EQ(m.heel_strike, 10u);
  EXPECT_EQ(m.toe_off, 14u);
  EXPECT_EQ(m.first, 10u);
  EXPECT_EQ(m.last, 18u);
  EXPECT_TRUE(m.whole);
  EXPECT_EQ(m.mid_stance, 12u);
  EXPECT_EQ(m.mid_swing, 16u);
}

TEST(GaitMoments, PartOfACycleWhenNoWholeOne) {
  // One heel strike (2) and its toe-off (6): the swing runs to the end of the record (9).
  const auto m = FindGaitMoments(Flags("0011110000"));
  ASSERT_TRUE(m.found);
  EXPECT_FALSE(m.whole);
  EXPECT_EQ(m.heel_strike, 2u);
  EXPECT_EQ(m.toe_off, 6u);
  EXPECT_EQ(m.last, 9u);
  EXPECT_EQ(m.mid_swing, 7u);
  // A toe-off then a heel strike (the record starts in stance): stance to the end.
  const auto b = FindGaitMoments(Flags("1110000111111"));
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.toe_off, 3u);
  EXPECT_EQ(b.heel_strike, 7u);
  EXPECT_EQ(b.mid_swing, 5u);
  EXPECT_EQ(b.mid_stance, 9u);
  EXPECT_EQ(b.last, 12u);
}

TEST(GaitMoments, NoCycle) {
  EXPECT_FALSE(FindGaitMoments(Flags("0011111")).found);    // one change only
  EXPECT_FALSE(FindGaitMoments(Flags("1111111")).found);    // standing
  EXPECT_FALSE(FindGaitMoments({}).found);
}

// A smooth random-looking command (sum of incommensurate sines) and the same signal k samples later.
std::vector<double> Signal(std::size_t n, double dt) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    v[i] = 0.6 * std::sin(2 * M_PI * 1.3 * t) + 0.3 * std::sin(2 * M_PI * 3.7 * t + 0.4) + 0.1 * std::sin(2 * M_PI * 7.1 * t);
  }
  return v;
}

TEST(EstimateDelay, RecoversAKnownDelayPerSegmentAndPooled) {
  const double dt = 1e-3;
  const std::size_t n = 4000, delay = 12;
  const auto c = Signal(n, dt);
  std::vector<double> m(n, 0.0);
  for (std::size_t i = delay; i < n; ++i) m[i] = c[i - delay];
  const DelayEstimate d = EstimateDelay(c, m, {{100, 1300}, {1500, 2500}, {2700, 3900}}, dt, 0.1);
  ASSERT_EQ(d.segments, 3u);
  EXPECT_NEAR(d.pooled_ms, 12.0, 0.3);
  EXPECT_GT(d.pooled_correlation, 0.99);
  for (double s : d.segment_ms) EXPECT_NEAR(s, 12.0, 0.3);
  EXPECT_NEAR(d.min_ms, 12.0, 0.3);
  EXPECT_NEAR(d.max_ms, 12.0, 0.3);
}

TEST(EstimateDelay, FractionalDelayByParabola) {
  // A first-order lag with time constant tau delays a slow signal by about tau: 5 ms here.
  const double dt = 1e-3, tau = 0.005;
  const std::size_t n = 3000;
  const auto c = Signal(n, dt);
  std::vector<double> m(n, 0.0);
  const double a = std::exp(-dt / tau);
  for (std::size_t i = 1; i < n; ++i) m[i] = a * m[i - 1] + (1 - a) * c[i - 1];
  const DelayEstimate d = EstimateDelay(c, m, {{200, 2900}}, dt, 0.1);
  ASSERT_EQ(d.segments, 1u);
  EXPECT_GT(d.pooled_ms, 4.5);
  EXPECT_LT(d.pooled_ms, 6.5);
}

TEST(EstimateDelay, SkipsShortAndFlatSegments) {
  const double dt = 1e-3;
  const auto c = Signal(2000, dt);
  const std::vector<double> flat(2000, 0.3);
  // 100 samples < 4 x 100-sample lag range: skipped; a flat command: skipped.
  EXPECT_EQ(EstimateDelay(c, c, {{0, 100}}, dt, 0.1).segments, 0u);
  const DelayEstimate d = EstimateDelay(flat, flat, {{0, 2000}}, dt, 0.1);
  EXPECT_EQ(d.segments, 0u);
  EXPECT_TRUE(std::isnan(d.pooled_ms));
  EXPECT_THROW(EstimateDelay(c, flat, {{0, 10}}, 0.0), InputError);
}

TEST(Segments, AwayFromChanges) {
  // Changes at 3 (0->1) and 9 (1->0); window 1 removes 2..4 and 8..10.
  const auto s = SegmentsAwayFromChanges(Flags("000111111000000"), 1);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].first, 5u);
  EXPECT_EQ(s[0].second, 8u);
  EXPECT_TRUE(SegmentsAwayFromChanges(Flags("0000"), 2).empty());
  const auto all = SegmentsAwayFromChanges(Flags("1111"), 2);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].second, 4u);
}

TEST(ThinLimitLabels, ClearsTheLaterOfTwoCloseLabelsOnly) {
  rp::Figure f;
  f.width_px = 600;
  f.height_px = 300;
  rp::Panel p;
  p.x = {"time", "s"};
  p.y = {"torque", "N·m", 0, 100};
  p.lines.push_back({{0, 1}, {10, 20}, ""});
  p.limits = {{50, "first"}, {51, "second, 1 unit = ~2 px away"}, {90, "far"}};
  f.panels = {p};
  ThinLimitLabels(f);
  EXPECT_EQ(f.panels[0].limits[0].label, "first");
  EXPECT_EQ(f.panels[0].limits[1].label, "");
  EXPECT_EQ(f.panels[0].limits[2].label, "far");
}

TEST(ShortModel, FirstWordWithADigit) {
  EXPECT_EQ(ShortModel("R88M-1L2K030T (the paper's R88M-1L2K030TS2)", "x"), "R88M-1L2K030T");
  EXPECT_EQ(ShortModel("Stealth PV90 inline helical planetary, 1 stage", "x"), "PV90");
  EXPECT_EQ(ShortModel("direct drive (motor coupled)", "direct"), "direct");
}

TEST(ShortNumber, IntegersPlainOthersFourDigits) {
  EXPECT_EQ(ShortNumber(200000), "200000");
  EXPECT_EQ(ShortNumber(90), "90");
  EXPECT_EQ(ShortNumber(0.40447545), "0.4045");
  EXPECT_EQ(ShortNumber(-0.4762), "\u22120.4762");
  EXPECT_EQ(Count(7000.0), "7000");
}

TEST(Every, KeepsTheLastSample) {
  EXPECT_EQ(Every(std::vector<double>{0, 1, 2, 3, 4}, 2), (std::vector<double>{0, 2, 4}));
  EXPECT_EQ(Every(std::vector<double>{0, 1, 2, 3}, 2), (std::vector<double>{0, 2, 3}));
  EXPECT_EQ(Every(std::vector<bool>{true, false, false}, 5), (std::vector<bool>{true, false}));
}

TEST(StripScenes, FourMomentsWithTracesEndingAtThePlatform) {
  PlatformTrack r, l;
  const std::string flags = "00001111111100000000111111110000000011111111";
  for (std::size_t i = 0; i < flags.size(); ++i) {
    r.t_s.push_back(0.01 * static_cast<double>(i));
    r.x_m.push_back(0.01 * static_cast<double>(i) - 0.2);
    r.z_m.push_back(0.1 + (flags[i] == '0' ? 0.05 : 0.0));
    r.stance.push_back(flags[i] == '1');
  }
  l = r;
  const GaitMoments m = FindGaitMoments(r.stance);
  ASSERT_TRUE(m.found);
  const auto scenes = StripScenes(r, l, m, rp::GantryGeometry{}, 200, 120);
  ASSERT_EQ(scenes.size(), 4u);
  const std::size_t at[] = {m.heel_strike, m.mid_stance, m.toe_off, m.mid_swing};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(scenes[i].right.x_m, r.x_m[at[i]]);
    ASSERT_FALSE(scenes[i].right.trace_x_m.empty());
    EXPECT_DOUBLE_EQ(scenes[i].right.trace_x_m.back(), r.x_m[at[i]]);
    EXPECT_EQ(scenes[i].width_px, 200);
  }
  EXPECT_NE(scenes[0].label.find("heel strike"), std::string::npos);
  EXPECT_NE(scenes[3].label.find("mid-swing"), std::string::npos);
  EXPECT_THROW(SceneAt(r, PlatformTrack{}, 0, rp::GantryGeometry{}, 10, 1, 100, 100, ""), InputError);
}

}  // namespace
}  // namespace forcebot::report_jobs
