// The shared report pieces on synthetic inputs with known answers: gait moments from stance flags, limit-label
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
