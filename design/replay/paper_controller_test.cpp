#include "design/replay/paper_controller.hpp"

#include <gtest/gtest.h>

#include "control/profile/profile_io.hpp"

namespace forcebot::replay {
namespace {

TEST(PaperController, SetsThePapersLawAndKeepsTheRig) {
  const profile::RigProfile shipped = profile::LoadProfileOrThrow(FORCEBOT_SOURCE_DIR "/data/rig/forcebot.yaml");
  const profile::RigProfile paper = WithPaperController(shipped);
  for (const profile::Axis* a : {&paper.x, &paper.z}) {
    EXPECT_EQ(a->admittance.mass_kg, 8.0);
    EXPECT_EQ(a->admittance.damping_Ns_per_m, 4.0);
    EXPECT_EQ(a->admittance.transition_window_s, 0.0);
    EXPECT_EQ(a->admittance.discretisation, "forward_euler");
  }
  EXPECT_EQ(paper.walking.toe_off_unload_force_N, 0.0);
  EXPECT_EQ(paper.walking.push_off_assist_window_s, 0.0);
  EXPECT_EQ(paper.walking.swing_feedforward_gain, 0.0);
  // The rig itself is untouched: the same bed for both controllers.
  EXPECT_EQ(paper.x.drivetrain.gear_ratio, shipped.x.drivetrain.gear_ratio);
  EXPECT_EQ(paper.safety.stop_decel_mps2, shipped.safety.stop_decel_mps2);
  EXPECT_EQ(paper.user.mass_kg, shipped.user.mass_kg);
  // The shipped profile is not the paper's configuration (else the comparison would compare nothing).
  EXPECT_NE(shipped.x.admittance.mass_kg, 8.0);
}

}  // namespace
}  // namespace forcebot::replay
