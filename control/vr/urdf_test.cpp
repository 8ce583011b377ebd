// The rig's URDF parsed by liburdfdom (an independent parser): the tree, the joint types and axes, limits equal
// to the profile's travel (the workspace), effort from a hand calculation of the drivetrain, masses.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"
#include "control/vr/urdf.hpp"

namespace forcebot::vr {
namespace {

TEST(RigUrdf, ParsesWithUrdfdomAndItsLimitsAreTheProfilesWorkspace) {
  const profile::RigProfile p =
      profile::LoadProfileOrThrow(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(RigUrdf(p));
  ASSERT_TRUE(model) << "liburdfdom refused the URDF";
  EXPECT_EQ(model->getRoot()->name, "world");
  for (const std::string foot : {"right", "left"}) {
    const auto jx = model->getJoint(foot + "_x");
    const auto jz = model->getJoint(foot + "_z");
    ASSERT_TRUE(jx && jz) << foot;
    EXPECT_EQ(jx->type, urdf::Joint::PRISMATIC);
    EXPECT_EQ(jz->type, urdf::Joint::PRISMATIC);
    EXPECT_DOUBLE_EQ(jx->axis.x, 1.0);
    EXPECT_DOUBLE_EQ(jz->axis.z, 1.0);
    // The workspace: 1.0 m of X centred on x_center, 0.5 m of Z (and exactly the axes' hard travel).
    EXPECT_NEAR(jx->limits->upper - jx->limits->lower, p.workspace.x_range_m, 1e-9);
    EXPECT_NEAR(0.5 * (jx->limits->upper + jx->limits->lower), p.workspace.x_center_m, 1e-9);
    EXPECT_NEAR(jz->limits->upper - jz->limits->lower, p.workspace.z_range_m, 1e-9);
    EXPECT_NEAR(jx->limits->lower, p.x.limits.min_m, 1e-9);
    EXPECT_NEAR(jz->limits->upper, p.z.limits.max_m, 1e-9);
    EXPECT_NEAR(jx->limits->velocity, p.x.limits.max_speed_mps, 1e-9);
    // Hand calculation (paper's X drivetrain): 19.1 N m x 3 x 0.97 x 2 pi / 0.1288 m = 2711.5 N.
    EXPECT_NEAR(jx->limits->effort, 19.1 * 3 * 0.97 * 2 * M_PI / 0.1288, 1.0);
    EXPECT_NEAR(model->getLink(foot + "_plate")->inertial->mass, p.z.mechanics.moving_mass_kg, 1e-9);
    EXPECT_NEAR(model->getLink(foot + "_x_carriage")->inertial->mass,
                p.x.mechanics.moving_mass_kg - p.z.mechanics.moving_mass_kg, 1e-9);
    EXPECT_EQ(jz->parent_link_name, foot + "_x_carriage");
  }
}

TEST(RigUrdf, AProfileWhoseXStageIsLighterThanItsZStageIsRefused) {
  profile::RigProfile p = profile::LoadProfileOrThrow(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
  p.x.mechanics.moving_mass_kg = p.z.mechanics.moving_mass_kg;
  EXPECT_THROW(RigUrdf(p), InputError);
}

}  // namespace
}  // namespace forcebot::vr
