// The torque-speed panel: operating points drawn where they belong (negative ones folded), the continuous and
// momentary regions filled in their colours and white beyond, the region tests against the envelope's corners
// worked by hand, and a bad envelope as an InputError.
#include "reports/pages/torque_speed_panel.hpp"

#include <gtest/gtest.h>

#include "control/common/input_error.hpp"
#include "reports/draw/image.hpp"
#include "reports/draw/plot_test_util.hpp"

namespace forcebot::reports {
namespace {

std::string TempPath(const std::string& name) { return testing::TempPath("forcebot_torque_speed_panel_test", name); }
using testing::ColourNear;
using testing::ExpectValidPng;

TEST(TorqueSpeedPanel, ShowsPointsAndRegionsWhereTheyBelong) {
  TorqueSpeedEnvelope e{"test motor", 6.37, 3000, 5000, 19.1, 3.0, kAuto, 12.0};
  OperatingPoints inside{{1000, -1500}, {3.0, -4.0}, "inside", colours::kVermillion, Marker::kSquare, 12};
  OperatingPoints beyond{{4500}, {17.0}, "beyond momentary", colours::kPurple, Marker::kCircle, 12};
  Figure f;
  f.width_px = 1000;
  f.height_px = 500;
  f.panels = {TorqueSpeedPanel(e, {inside, beyond}, "envelope")};
  const std::string path = TempPath("envelope.png");
  SavePng(f, path);
  ExpectValidPng(path, 1000, 500);
  const Image img = ReadPng(path);
  const PanelLayout L = Layout(f).at(0);
  // Operating points (negative ones folded to |speed|, |torque|).
  EXPECT_TRUE(ColourNear(img, L.PixelX(1000), L.PixelY(3.0), colours::kVermillion));
  EXPECT_TRUE(ColourNear(img, L.PixelX(1500), L.PixelY(4.0), colours::kVermillion));
  EXPECT_TRUE(ColourNear(img, L.PixelX(4500), L.PixelY(17.0), colours::kPurple));
  // Regions: continuous fill low and slow, momentary fill above rated torque, white beyond momentary.
  const Colour cont = Tint(colours::kBlue, 0.30), mom = Tint(colours::kOrange, 0.28);
  EXPECT_TRUE(ColourNear(img, L.PixelX(2300), L.PixelY(1.7), cont, 0, 12));
  EXPECT_TRUE(ColourNear(img, L.PixelX(2300), L.PixelY(13.3), mom, 0, 12));
  EXPECT_TRUE(ColourNear(img, L.PixelX(4800), L.PixelY(18.3), Colour{255, 255, 255}, 0, 6));
  EXPECT_TRUE(InsideContinuous(e, -1500, 4.0));
  EXPECT_FALSE(InsideContinuous(e, 4500, 6.0));  // rated torque falls to 3 N·m at 5000 rpm
  EXPECT_TRUE(InsideMomentary(e, 4500, 13.0));
  EXPECT_FALSE(InsideMomentary(e, 4500, 17.0));  // momentary falls from 19.1 at 3000 to 12 at 5000 rpm
  EXPECT_FALSE(InsideMomentary(e, 5100, 1.0));
}

TEST(TorqueSpeedPanel, BadEnvelopeIsAnInputError) {
  EXPECT_THROW(TorqueSpeedPanel(TorqueSpeedEnvelope{"bad", 10, 3000, 5000, 5}, {}, "t"), InputError);
}

}  // namespace
}  // namespace forcebot::reports
