// Tests of the TRC reader: each format quirk of the shipped files and each error path, on small files
// written to a temp folder, plus the three shipped files' headers.
#include "design/mocap/trc.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>

#include "control/common/input_error.hpp"
#include "design/mocap/test_files.hpp"

namespace forcebot::mocap {
namespace {

using ::testing::HasSubstr;
using testing::DataPath;
using testing::TempDir;

// Two markers A, B; rows end with a trailing tab and line 6 is blank (as subject01's .trc).
std::string SmallTrc(const std::string& units = "mm", const std::string& rows_override = "") {
  std::string s =
      "PathFileType\t4\t(X/Y/Z)\tsmall.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
      "100.00\t100.00\t       3\t2\t" + units + "\t100.00\t1\t       3\n"
      "Frame#\tTime\tA\t\t\tB\t\t\t\n"
      "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\n"
      "\n";
  if (!rows_override.empty()) return s + rows_override;
  return s +
         "1\t0.000\t1000\t2000\t-3000\t10\t20\t30\t\n"
         "2\t0.010\t1100\t2000\t-3000\t11\t21\t31\t\n"
         "3\t0.020\t1200\t2000\t-3000\t12\t22\t32\t\n";
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadTrc(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}


TEST(Trc, ADirectoryIsNamedAsADirectory) {
  TempDir d;
  const std::string dir = d.Write("x.trc", "");
  std::filesystem::remove(dir);
  std::filesystem::create_directory(dir);
  EXPECT_THAT(ErrorOf(dir), HasSubstr("is a directory, expected a marker file"));
}

TEST(Trc, ReadsMillimetresWithTrailingTabsAndBlankLine) {
  TempDir d;
  const TrcData t = ReadTrc(d.Write("a.trc", SmallTrc("mm")));
  ASSERT_EQ(t.frames(), 3u);
  ASSERT_EQ(t.markers.size(), 2u);
  EXPECT_EQ(t.markers[0].name, "A");
  EXPECT_EQ(t.markers[1].name, "B");
  EXPECT_DOUBLE_EQ(t.metres_per_unit, 1e-3);
  EXPECT_DOUBLE_EQ(t.data_rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(t.t_s[2], 0.02);
  EXPECT_DOUBLE_EQ(t.Marker("A").x_m[1], 1.1);
  EXPECT_DOUBLE_EQ(t.Marker("A").z_m[0], -3.0);
  EXPECT_DOUBLE_EQ(t.Marker("B").z_m[2], 0.032);
  EXPECT_EQ(t.line_of_frame[0], 7);  // line 6 is blank
}

TEST(Trc, ReadsMetres) {
  TempDir d;
  const std::string rows =
      "1\t0.000\t1.000\t2.000\t-3.000\t10\t20\t30\t\n"
      "2\t0.010\t1.100\t2.000\t-3.000\t11\t21\t31\t\n"
      "3\t0.020\t1.200\t2.000\t-3.000\t12\t22\t32\t\n";
  const TrcData t = ReadTrc(d.Write("a.trc", SmallTrc("m", rows)));
  EXPECT_DOUBLE_EQ(t.Marker("A").x_m[1], 1.1);
  EXPECT_DOUBLE_EQ(t.Marker("B").y_m[0], 20.0);
}

TEST(Trc, MillimetresLabelledMetresAreImplausible) {
  // The same rows as the millimetre file, labelled m: 2000 m from the origin is no marker position.
  TempDir d;
  const std::string msg = ErrorOf(d.Write("a.trc", SmallTrc("m")));
  EXPECT_THAT(msg, HasSubstr("a.trc:7: column Y1 (marker 'A'): 2000 m is 2000 m from the lab origin"));
  EXPECT_THAT(msg, HasSubstr("is the Units field right?"));
}

TEST(Trc, HugeCellIsAnErrorNamingTheCell) {
  TempDir d;
  const std::string rows =
      "1\t0.000\t1\t2\t3\t4\t5\t6\n"
      "2\t0.010\t1\t2\t3\t1e30\t5\t6\n"
      "3\t0.020\t1\t2\t3\t4\t5\t6\n";
  const std::string msg = ErrorOf(d.Write("a.trc", SmallTrc("mm", rows)));
  EXPECT_THAT(msg, HasSubstr("a.trc:8: column X2 (marker 'B'): 1e30 mm is 1e+27 m from the lab origin"));
}

TEST(Trc, HeaderCountsAreBoundedBeforeAnyCast) {
  // 1e30 frames or markers, or a Frame# of 1e30, would overflow a cast to an integer (undefined
  // behaviour); each is an error naming the key and its unit.
  TempDir d;
  std::string s = SmallTrc();
  const std::string vals = "100.00\t100.00\t       3\t2\tmm";
  std::string frames = s, markers = s, frame_no = s;
  frames.replace(frames.find(vals), vals.size(), "100.00\t100.00\t1e30\t2\tmm");
  markers.replace(markers.find(vals), vals.size(), "100.00\t100.00\t3\t1e30\tmm");
  frame_no.replace(frame_no.find("2\t0.010"), 1, "1e30");
  EXPECT_THAT(ErrorOf(d.Write("f.trc", frames)), HasSubstr("f.trc:3: NumFrames '1e30' is not a count of frames (0 to 1e+08)"));
  EXPECT_THAT(ErrorOf(d.Write("m.trc", markers)), HasSubstr("m.trc:3: NumMarkers '1e30' is not a count of markers"));
  EXPECT_THAT(ErrorOf(d.Write("n.trc", frame_no)), HasSubstr("n.trc:8: column Frame#: '1e30' is not a frame number"));
}

TEST(Trc, ByteOrderMarkIsSkipped) {
  TempDir d;
  const TrcData t = ReadTrc(d.Write("a.trc", "\xEF\xBB\xBF" + SmallTrc()));
  EXPECT_EQ(t.frames(), 3u);
}

TEST(Trc, PaddedHeaderValuesWithDoubledTabs) {
  // Rajagopal's header: values padded with spaces and separated by two tabs.
  TempDir d;
  std::string s = SmallTrc();
  const std::string plain = "100.00\t100.00\t       3\t2\tmm\t100.00\t1\t       3\n";
  s.replace(s.find(plain), plain.size(), "  100.0\t\t  100.0\t\t    3\t\t     2\t\t mm\t  100.0\t      1\t    3\n");
  const TrcData t = ReadTrc(d.Write("a.trc", s));
  EXPECT_DOUBLE_EQ(t.metres_per_unit, 1e-3);
  EXPECT_EQ(t.frames(), 3u);
}

TEST(Trc, UnknownUnitsAreAnError) {
  TempDir d;
  const std::string msg = ErrorOf(d.Write("a.trc", SmallTrc("inch")));
  EXPECT_THAT(msg, HasSubstr("a.trc:3:"));
  EXPECT_THAT(msg, HasSubstr("unknown Units 'inch'"));
}

TEST(Trc, MissingFileIsAnError) {
  TempDir d;
  EXPECT_THAT(ErrorOf(d.Path("nope.trc")), HasSubstr("nope.trc: cannot open"));
}

TEST(Trc, NonIncreasingTimeNamesTheLine) {
  TempDir d;
  const std::string rows =
      "1\t0.000\t1\t2\t3\t4\t5\t6\n"
      "2\t0.010\t1\t2\t3\t4\t5\t6\n"
      "3\t0.010\t1\t2\t3\t4\t5\t6\n";
  const std::string msg = ErrorOf(d.Write("a.trc", SmallTrc("mm", rows)));
  EXPECT_THAT(msg, HasSubstr("a.trc:9:"));  // header 5 lines + blank line 6, rows on 7, 8, 9
  EXPECT_THAT(msg, HasSubstr("does not increase"));
  EXPECT_THAT(msg, HasSubstr("line 8"));
}

TEST(Trc, NanGapIsAllowedUntilTheMarkerIsUsed) {
  TempDir d;
  const std::string rows =
      "1\t0.000\t1\t2\t3\t4\t5\t6\t\n"
      "2\t0.010\t1\t2\t3\tnan\tnan\tnan\t\n"
      "3\t0.020\t1\t2\t3\t4\t5\t6\t\n";
  const TrcData t = ReadTrc(d.Write("a.trc", SmallTrc("mm", rows)));
  EXPECT_TRUE(std::isnan(t.Marker("B").x_m[1]));
  EXPECT_EQ(t.GapCount("B"), 1u);
  EXPECT_EQ(t.GapCount("A"), 0u);
  EXPECT_NO_THROW(t.RequireNoGaps("A"));
  try {
    t.RequireNoGaps("B");
    FAIL() << "no error for a gap in a used marker";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr("a.trc:8:"));
    EXPECT_THAT(msg, HasSubstr("marker 'B'"));
    EXPECT_THAT(msg, HasSubstr("frame 2"));
  }
}

TEST(Trc, EmptyFieldIsAGap) {
  TempDir d;
  const std::string rows =
      "1\t0.000\t1\t2\t3\t4\t5\t6\n"
      "2\t0.010\t\t\t\t4\t5\t6\n"
      "3\t0.020\t1\t2\t3\t4\t5\t6\n";
  const TrcData t = ReadTrc(d.Write("a.trc", SmallTrc("mm", rows)));
  EXPECT_EQ(t.GapCount("A"), 1u);
}

TEST(Trc, MissingMarkerListsTheAvailableOnes) {
  TempDir d;
  const TrcData t = ReadTrc(d.Write("a.trc", SmallTrc()));
  try {
    t.Marker("R.Heel");
    FAIL() << "no error for a missing marker";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr("'R.Heel' not found"));
    EXPECT_THAT(msg, HasSubstr("A, B"));
  }
}

TEST(Trc, BadNumberNamesLineAndColumn) {
  TempDir d;
  const std::string rows =
      "1\t0.000\t1\t2\t3\t4\t5\t6\n"
      "2\t0.010\t1\t2\t3\t4\tfive\t6\n"
      "3\t0.020\t1\t2\t3\t4\t5\t6\n";
  const std::string msg = ErrorOf(d.Write("a.trc", SmallTrc("mm", rows)));
  EXPECT_THAT(msg, HasSubstr("a.trc:8:"));
  EXPECT_THAT(msg, HasSubstr("Y2"));
  EXPECT_THAT(msg, HasSubstr("'B'"));
}

TEST(Trc, FrameCountMismatchIsANote) {
  // OpenSim ignores NumFrames and reads every row; so do we, with a note.
  TempDir d;
  const std::string rows =
      "1\t0.000\t1\t2\t3\t4\t5\t6\n"
      "2\t0.010\t1\t2\t3\t4\t5\t6\n";
  const TrcData t = ReadTrc(d.Write("a.trc", SmallTrc("mm", rows)));
  EXPECT_EQ(t.frames(), 2u);
  ASSERT_EQ(t.notes.size(), 1u);
  EXPECT_THAT(t.notes[0], HasSubstr("NumFrames 3 but the file has 2 data rows; all rows are read"));
}

TEST(Trc, TooManyColumnsIsAnError) {
  TempDir d;
  const std::string rows =
      "1\t0.000\t1\t2\t3\t4\t5\t6\t7\n"
      "2\t0.010\t1\t2\t3\t4\t5\t6\n"
      "3\t0.020\t1\t2\t3\t4\t5\t6\n";
  EXPECT_THAT(ErrorOf(d.Write("a.trc", SmallTrc("mm", rows))), HasSubstr("a.trc:7: row has 9 columns"));
}

TEST(Trc, NotATrcFile) {
  TempDir d;
  EXPECT_THAT(ErrorOf(d.Write("a.trc", "hello\n")), HasSubstr("a.trc:1: not a TRC file"));
}

TEST(Trc, ShippedFiles) {
  const TrcData s1 = ReadTrc(DataPath("opensim_gait2392_subject01/subject01_walk1.trc"));
  EXPECT_EQ(s1.frames(), 151u);
  EXPECT_EQ(s1.markers.size(), 41u);
  EXPECT_DOUBLE_EQ(s1.metres_per_unit, 1e-3);
  EXPECT_DOUBLE_EQ(s1.t_s.back(), 2.5);
  EXPECT_NEAR(s1.Marker("R.ASIS").x_m[0], 0.61724762, 1e-9);

  const TrcData raj = ReadTrc(DataPath("opensim_rajagopal2016_walk/motion_capture_walk.trc"));
  EXPECT_EQ(raj.frames(), 238u);
  EXPECT_EQ(raj.markers.size(), 41u);
  EXPECT_DOUBLE_EQ(raj.metres_per_unit, 1e-3);
  EXPECT_DOUBLE_EQ(raj.data_rate_hz, 100.0);

  const TrcData s4 = ReadTrc(DataPath("addbiomech_subject4/walking1.trc"));
  EXPECT_EQ(s4.frames(), 131u);
  EXPECT_EQ(s4.markers.size(), 51u);
  EXPECT_DOUBLE_EQ(s4.metres_per_unit, 1.0);
  // SOURCE.md: gaps only in r_thigh5 (121 frames), r_thigh3 (3), L_HJC (1).
  EXPECT_EQ(s4.GapCount("r_thigh5"), 121u);
  EXPECT_EQ(s4.GapCount("r_thigh3"), 3u);
  EXPECT_EQ(s4.GapCount("L_HJC"), 1u);
  std::size_t gappy = 0;
  for (const TrcMarker& m : s4.markers) gappy += s4.GapCount(m.name) > 0 ? 1 : 0;
  EXPECT_EQ(gappy, 3u);
  EXPECT_THROW(s4.RequireNoGaps("r_thigh5"), InputError);
}

}  // namespace
}  // namespace forcebot::mocap
