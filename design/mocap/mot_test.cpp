// Tests of the MOT/STO reader: header variants of the shipped files (and of OpenSim STO), trailing
// tabs, columns by name, and each error path naming file, line and column.
#include "design/mocap/mot.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "control/common/input_error.hpp"
#include "design/mocap/test_files.hpp"

namespace forcebot::mocap {
namespace {

using ::testing::HasSubstr;
using testing::DataPath;
using testing::TempDir;

std::string ErrorOf(const std::string& path) {
  try {
    ReadMot(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Mot, Subject01StyleHeaderWithTrailingTabs) {
  TempDir d;
  const std::string p = d.Write("a.mot",
                                "a.mot\t\t\t\n"
                                "version=1\t\t\t\n"
                                "nRows=3\t\t\t\n"
                                "nColumns=3\t\t\t\n"
                                "inDegrees=yes\t\t\t\n"
                                "endheader\t\t\t\n"
                                "time\tf_vy\t1_f_vy\n"
                                "0\t1.5\t2\n"
                                "0.0017\t2.5\t3\n"
                                "0.0033\t3.5\t4\n");
  const MotData m = ReadMot(p);
  EXPECT_EQ(m.name, "a.mot");
  EXPECT_EQ(m.rows(), 3u);
  ASSERT_TRUE(m.in_degrees.has_value());
  EXPECT_TRUE(*m.in_degrees);
  EXPECT_DOUBLE_EQ(m.Column("1_f_vy")[2], 4.0);
  EXPECT_DOUBLE_EQ(m.time()[1], 0.0017);
  EXPECT_EQ(m.line_of_row[0], 8);
}

TEST(Mot, StoStyleHeaderDatarowsDatacolumnsNoName) {
  TempDir d;
  const std::string p = d.Write("a.sto",
                                "version=1\n"
                                "OpenSimVersion=4.1\n"
                                "datarows=2\n"
                                "datacolumns=2\n"
                                "inDegrees=no\n"
                                "endheader\n"
                                "time x\n"
                                "0.0 1\n"
                                "0.5 2\n");
  const MotData m = ReadMot(p);
  EXPECT_TRUE(m.name.empty());
  EXPECT_FALSE(*m.in_degrees);
  EXPECT_EQ(m.header.at("OpenSimVersion"), "4.1");
  EXPECT_DOUBLE_EQ(m.Column("x")[1], 2.0);
}

TEST(Mot, MissingColumnNamesFileAndColumns) {
  TempDir d;
  const MotData m = ReadMot(d.Write("a.mot", "nRows=2\nnColumns=2\nendheader\ntime\tx\n0\t1\n1\t2\n"));
  try {
    m.Column("ground_force_vy");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("a.mot: column 'ground_force_vy' not found"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("time, x"));
  }
}

TEST(Mot, ADirectoryIsNamedAsADirectory) {
  TempDir d;
  const std::string dir = d.Write("x.mot", "");
  std::filesystem::remove(dir);
  std::filesystem::create_directory(dir);
  const std::string msg = ErrorOf(dir);
  EXPECT_THAT(msg, HasSubstr("is a directory, expected a force file"));
  EXPECT_THAT(msg, ::testing::Not(HasSubstr("endheader")));
}

TEST(Mot, BadValueNamesLineAndColumn) {
  TempDir d;
  const std::string msg = ErrorOf(d.Write("a.mot", "nRows=2\nnColumns=2\nendheader\ntime\tx\n0\t1\n1\toops\n"));
  EXPECT_THAT(msg, HasSubstr("a.mot:6:"));
  EXPECT_THAT(msg, HasSubstr("column 'x'"));
  EXPECT_THAT(msg, HasSubstr("'oops'"));
}

TEST(Mot, NonIncreasingTimeNamesLine) {
  TempDir d;
  const std::string msg = ErrorOf(d.Write("a.mot", "endheader\ntime\tx\n0\t1\n1\t2\n0.5\t3\n"));
  EXPECT_THAT(msg, HasSubstr("a.mot:5:"));
  EXPECT_THAT(msg, HasSubstr("does not increase"));
}

TEST(Mot, RowWidthMismatch) {
  TempDir d;
  EXPECT_THAT(ErrorOf(d.Write("a.mot", "endheader\ntime\tx\n0\t1\n1\n")), HasSubstr("a.mot:4: row has 1 values, expected 2"));
}

TEST(Mot, HeaderCountsAreChecked) {
  TempDir d;
  EXPECT_THAT(ErrorOf(d.Write("a.mot", "nRows=5\nendheader\ntime\tx\n0\t1\n1\t2\n")),
              HasSubstr("a.mot:1: header says 5 rows but the file has 2"));
  EXPECT_THAT(ErrorOf(d.Write("b.mot", "nColumns=3\nendheader\ntime\tx\n0\t1\n1\t2\n")),
              HasSubstr("b.mot:3: header says 3 columns"));
}

TEST(Mot, NoEndheaderNoTimeMissingFile) {
  TempDir d;
  EXPECT_THAT(ErrorOf(d.Write("a.mot", "nRows=2\ntime\tx\n")), HasSubstr("a.mot: no 'endheader'"));
  EXPECT_THAT(ErrorOf(d.Write("b.mot", "x\n")), HasSubstr("b.mot: no 'endheader'"));
  EXPECT_THAT(ErrorOf(d.Write("c.mot", "endheader\nx\ty\n0\t1\n1\t2\n")), HasSubstr("c.mot:2: the first column must be 'time'"));
  EXPECT_THAT(ErrorOf(d.Path("none.mot")), HasSubstr("none.mot: cannot open"));
}

TEST(Mot, ShippedFiles) {
  const MotData s1 = ReadMot(DataPath("opensim_gait2392_subject01/subject01_walk1_grf.mot"));
  EXPECT_EQ(s1.rows(), 1501u);
  EXPECT_EQ(s1.labels.size(), 19u);
  EXPECT_TRUE(*s1.in_degrees);
  EXPECT_DOUBLE_EQ(s1.time().back(), 2.5);
  EXPECT_DOUBLE_EQ(s1.Column("ground_force_py")[0], -0.0075);

  const MotData raj = ReadMot(DataPath("opensim_rajagopal2016_walk/grf_walk.mot"));
  EXPECT_EQ(raj.rows(), 4778u);
  EXPECT_FALSE(*raj.in_degrees);
  EXPECT_DOUBLE_EQ(raj.time().back(), 2.3885);
  EXPECT_NEAR(raj.Column("ground_force_r_px")[0], 346.097838, 1e-9);  // COP junk where F = 0

  const MotData s4 = ReadMot(DataPath("addbiomech_subject4/walking1_grf.mot"));
  EXPECT_EQ(s4.rows(), 131u);
  EXPECT_FALSE(s4.in_degrees.has_value());
  EXPECT_EQ(s4.header.at("version"), "3");
  EXPECT_GE(s4.FindColumn("ground_force_2_vy"), 0);
}

// As OpenSim's Storage class writes a file (Storage::writeHeader / writeDescription): the name, the
// key=value lines, then the description as free text, then endheader.
TEST(Mot, OpenSimStorageHeaderWithDescription) {
  TempDir d;
  const std::string text =
      "\xEF\xBB\xBFsubject01_walk1_grf.mot\n"
      "version=1\n"
      "nRows=3\n"
      "nColumns=3\n"
      "inDegrees=no\n"
      "\n"
      "Units are S.I. units (second, meters, Newtons, ...)\n"
      "If the header above contains a line with 'inDegrees', this indicates whether rotational values are in "
      "degrees (yes) or radians (no).\n"
      "\n"
      "endheader\n"
      "time\tground_force_px\tground_force_vy\n"
      "0\tnan\t0\n"
      "0.01\t0.5\t300\n"
      "0.02\tNaN\t0\n";
  const MotData m = ReadMot(d.Write("a.mot", text));
  EXPECT_EQ(m.name, "subject01_walk1_grf.mot");
  ASSERT_EQ(m.description.size(), 2u);
  EXPECT_EQ(m.description[0], "Units are S.I. units (second, meters, Newtons, ...)");
  EXPECT_EQ(m.in_degrees, false);
  ASSERT_EQ(m.rows(), 3u);
  EXPECT_TRUE(std::isnan(m.Column("ground_force_px")[0]));
  EXPECT_DOUBLE_EQ(m.Column("ground_force_px")[1], 0.5);
  EXPECT_TRUE(std::isnan(m.Column("ground_force_px")[2]));
}

TEST(Mot, NanTimeAndHugeCountsAreErrors) {
  TempDir d;
  EXPECT_THAT(ErrorOf(d.Write("a.mot", "endheader\ntime\tx\n0\t1\nnan\t2\n")),
              HasSubstr("a.mot:4: column 'time': 'nan' is not a finite time"));
  EXPECT_THAT(ErrorOf(d.Write("b.mot", "nRows=1e30\nendheader\ntime\tx\n0\t1\n1\t2\n")),
              HasSubstr("b.mot:1: nRows='1e30' is not a count of rows (0 to 1e+09)"));
  EXPECT_THAT(ErrorOf(d.Write("c.mot", "nColumns=1e30\nendheader\ntime\tx\n0\t1\n1\t2\n")),
              HasSubstr("c.mot:1: nColumns='1e30' is not a count of columns"));
}

}  // namespace
}  // namespace forcebot::mocap
