// The rig vocabulary: fixed numeric values (they are log columns and mask bits), the axis order, the containers.
#include "control/common/rig_axes.hpp"

#include <gtest/gtest.h>

namespace forcebot {
namespace {

static_assert(Index(Foot::kRight) == 0 && Index(Foot::kLeft) == 1, "log columns r_* / l_* depend on it");
static_assert(Index(Axis::kX) == 0 && Index(Axis::kZ) == 1, "");

TEST(RigAxes, OrdinalListsRightThenLeftXThenZ) {
  std::size_t expected = 0;
  for (Foot f : kFeet) {
    for (Axis a : kAxes) {
      const RigAxis ra{f, a};
      EXPECT_EQ(ra.Ordinal(), expected);
      EXPECT_EQ(RigAxisFromOrdinal(expected), ra);
      ++expected;
    }
  }
  EXPECT_EQ(expected, kRigAxes.size());
  EXPECT_STREQ(RigAxisName(RigAxis{Foot::kLeft, Axis::kZ}), "left_z");
  EXPECT_STREQ(RigAxisName(RigAxis{Foot::kRight, Axis::kX}), "right_x");
  EXPECT_EQ(OtherFoot(Foot::kLeft), Foot::kRight);
  EXPECT_STREQ(FootPrefix(Foot::kLeft), "l");
}

TEST(RigAxes, ContainersIndexByEnumAndIterateInOrder) {
  PerFoot<double> f{{1.0, 2.0}};
  EXPECT_EQ(f[Foot::kRight], 1.0);
  EXPECT_EQ(f[Foot::kLeft], 2.0);
  double sum = 0.0;
  for (double v : f) sum += v;
  EXPECT_EQ(sum, 3.0);

  PerRigAxis<int> r{};
  for (RigAxis a : kRigAxes) r[a] = static_cast<int>(a.Ordinal()) * 10;
  EXPECT_EQ(r[Foot::kLeft][Axis::kX], 20);
  EXPECT_EQ(r[Foot::kRight][Axis::kZ], 10);
  r[Foot::kLeft][Axis::kZ] = -1;
  EXPECT_EQ((r[RigAxis{Foot::kLeft, Axis::kZ}]), -1);
}

}  // namespace
}  // namespace forcebot
