// Tests of marker-set recognition: the three shipped sets, per-name overrides, requests in order,
// pelvis variants, and the errors listing what the file has.
#include "design/mocap/marker_set.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "control/common/input_error.hpp"

namespace forcebot::mocap {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(MarkerSet, RecognisesTheShippedSets) {
  const MarkerChoice s1 = ChooseMarkers({"R.ASIS", "L.ASIS", "V.Sacral", "R.Heel", "R.Toe.Tip", "L.Heel", "L.Toe.Tip"},
                                        {}, true, "f");
  EXPECT_EQ(s1.right_toe, "R.Toe.Tip");
  EXPECT_THAT(s1.pelvis, ElementsAre("R.ASIS", "L.ASIS", "V.Sacral"));
  const MarkerChoice raj = ChooseMarkers({"R.Heel", "R.Toe", "L.Heel", "L.Toe", "S2", "R.PSIS"}, {}, true, "f");
  EXPECT_EQ(raj.left_toe, "L.Toe");
  EXPECT_THAT(raj.pelvis, ElementsAre("S2", "R.PSIS"));
  // Subject4: lower-case r_, upper-case L_; pelvis r.ASIS matched whatever the case.
  const MarkerChoice s4 = ChooseMarkers({"r_calc", "r_toe", "L_calc", "L_toe", "r.ASIS", "L.PSIS"}, {}, true, "f");
  EXPECT_EQ(s4.right_heel, "r_calc");
  EXPECT_EQ(s4.left_heel, "L_calc");
  EXPECT_THAT(s4.pelvis, ElementsAre("r.ASIS", "L.PSIS"));
}

TEST(MarkerSet, OverridesPerNameAndInOrder) {
  MarkerRequest cli;
  cli.right_toe = "R.MT5";
  cli.source = "options";
  MarkerRequest manifest;
  manifest.right_toe = "R.Toe";
  manifest.left_toe = "L.MT5";
  manifest.source = "manifest";
  const MarkerChoice c = ChooseMarkers({"R.Heel", "R.Toe", "L.Heel", "L.Toe", "R.MT5", "L.MT5", "S2"},
                                       {cli, manifest}, true, "f");
  EXPECT_EQ(c.right_toe, "R.MT5");  // options win over the manifest
  EXPECT_EQ(c.left_toe, "L.MT5");   // manifest wins over the recognised set
  EXPECT_EQ(c.right_heel, "R.Heel");
}

TEST(MarkerSet, UnknownSetListsTheMarkers) {
  try {
    ChooseMarkers({"Foo", "Bar"}, {}, false, "x.trc");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("x.trc: no right heel marker recognised"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("Foo, Bar"));
  }
}

TEST(MarkerSet, RequestedMarkerMustExist) {
  MarkerRequest r;
  r.left_heel = "L.Calc";
  r.source = "options";
  try {
    ChooseMarkers({"R.Heel", "R.Toe", "L.Heel", "L.Toe", "S2"}, {r}, true, "x.trc");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("left heel marker 'L.Calc' (from options) not found"));
  }
}

TEST(MarkerSet, PelvisNeeded) {
  EXPECT_THROW(ChooseMarkers({"R.Heel", "R.Toe", "L.Heel", "L.Toe"}, {}, true, "x.trc"), InputError);
  EXPECT_NO_THROW(ChooseMarkers({"R.Heel", "R.Toe", "L.Heel", "L.Toe"}, {}, false, "x.trc"));
}

// Four (and more) naming styles: dotted OpenSim, underscored with long side words, Vicon Plug-in Gait
// codes with the side glued on, camel case, side suffixes, and OpenCap's mixed-case prefixes.
TEST(MarkerSet, RecognisesNamingStyles) {
  struct Style {
    std::vector<std::string> names;
    std::string rh, rt, lh, lt;
  };
  const Style styles[] = {
      {{"R.Heel", "R.Toe.Tip", "R.Toe.Lat", "R.Toe.Med", "L.Heel", "L.Toe.Tip", "L.Toe.Lat", "L.Toe.Med", "V.Sacral"},
       "R.Heel", "R.Toe.Tip", "L.Heel", "L.Toe.Tip"},
      {{"R_Heel", "R_Toe_Tip", "L_Heel", "L_Toe_Tip", "L_PSIS", "R_PSIS"}, "R_Heel", "R_Toe_Tip", "L_Heel", "L_Toe_Tip"},
      {{"RHEE", "RTOE", "LHEE", "LTOE", "RASI", "LASI", "SACR", "RANK", "LANK"}, "RHEE", "RTOE", "LHEE", "LTOE"},
      {{"RightHeel", "RightToe", "LeftHeel", "LeftToe", "Sacrum"}, "RightHeel", "RightToe", "LeftHeel", "LeftToe"},
      {{"heel_r", "toe_r", "heel_l", "toe_l", "asis_r", "asis_l"}, "heel_r", "toe_r", "heel_l", "toe_l"},
      {{"r_calc", "r_toe", "L_calc", "L_toe", "r_calc_study", "r_toe_study", "r.ASIS"}, "r_calc", "r_toe", "L_calc",
       "L_toe"},
      {{"right-heel", "RIGHT-TOE", "left heel", "Left.Toe", "s2"}, "right-heel", "RIGHT-TOE", "left heel", "Left.Toe"},
  };
  for (const Style& st : styles) {
    const MarkerChoice c = ChooseMarkers(st.names, {}, true, "f.trc");
    EXPECT_EQ(c.right_heel, st.rh) << st.names.front();
    EXPECT_EQ(c.right_toe, st.rt) << st.names.front();
    EXPECT_EQ(c.left_heel, st.lh) << st.names.front();
    EXPECT_EQ(c.left_toe, st.lt) << st.names.front();
    EXPECT_FALSE(c.pelvis.empty()) << st.names.front();
    EXPECT_THAT(c.right_heel_source, HasSubstr("recognised from its name"));
  }
}

TEST(MarkerSet, PelvisNamesAnyCaseAndSeparator) {
  const MarkerChoice c = ChooseMarkers({"R.Heel", "R.Toe", "L.Heel", "L.Toe", "r.asis", "L_ASIS", "RPSI", "V.Sacral",
                                        "S2", "R.Knee", "L_HJC", "r_sh2"},
                                       {}, true, "f");
  EXPECT_THAT(c.pelvis, ElementsAre("r.asis", "L_ASIS", "RPSI", "V.Sacral", "S2"));
}

TEST(MarkerSet, ToeFallsBackToTheMetatarsalMidpoint) {
  const MarkerChoice c = ChooseMarkers({"R.Heel", "R.MT1", "R.MT5", "L_calc", "L_1meta", "L_5meta", "S2"}, {}, false, "f");
  ASSERT_EQ(c.virtual_markers.size(), 2u);
  EXPECT_EQ(c.right_toe, "R.MT1+R.MT5 midpoint");
  EXPECT_EQ(c.virtual_markers[0].a, "R.MT1");
  EXPECT_EQ(c.virtual_markers[0].b, "R.MT5");
  EXPECT_EQ(c.virtual_markers[1].a, "L_1meta");
  EXPECT_EQ(c.virtual_markers[1].b, "L_5meta");
  EXPECT_THAT(c.right_toe_source, HasSubstr("midpoint of the first and fifth metatarsal"));
}

TEST(MarkerSet, AmbiguousSetListsTheCandidates) {
  try {
    ChooseMarkers({"R.Heel", "RHEE", "R.Toe", "L.Heel", "L.Toe"}, {}, false, "x.trc");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("x.trc: ambiguous marker set: 2 markers name the right heel (R.Heel, RHEE)"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("--right-heel"));
  }
  // A flag settles it.
  MarkerRequest r;
  r.right_heel = "RHEE";
  r.source = "options";
  EXPECT_EQ(ChooseMarkers({"R.Heel", "RHEE", "R.Toe", "L.Heel", "L.Toe"}, {r}, false, "x.trc").right_heel, "RHEE");
}

TEST(MarkerSet, ClassifiesTokens) {
  EXPECT_THAT(MarkerTokens("R.Toe.Tip"), ElementsAre("r", "toe", "tip"));
  EXPECT_THAT(MarkerTokens("RightHeel"), ElementsAre("right", "heel"));
  EXPECT_THAT(MarkerTokens("r_5meta"), ElementsAre("r", "5", "meta"));
  EXPECT_EQ(ClassifyMarker("RHEE").side, 'R');
  EXPECT_EQ(ClassifyMarker("RHEE").part, MarkerRole::Part::kHeel);
  EXPECT_EQ(ClassifyMarker("L.Toe.Lat").part, MarkerRole::Part::kMeta5);
  EXPECT_EQ(ClassifyMarker("R.Ankle").part, MarkerRole::Part::kNone);
  EXPECT_EQ(ClassifyMarker("r_calc_study").rank, 1);
  EXPECT_EQ(ClassifyMarker("Top.Head").part, MarkerRole::Part::kNone);
}

}  // namespace
}  // namespace forcebot::mocap
