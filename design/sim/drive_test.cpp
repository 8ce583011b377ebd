// Tests of the simulated servo drive (drive.hpp) on its own: drivetrain numbers from the profile, the
// gains' design identities, holding a preset force, no torque when disabled, the peak-torque limit and
// anti-windup, and the closed loop on an ideal mass (first-order response with gain 1).
#include "design/sim/drive.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/common/input_error.hpp"
#include "design/sim/test_fixtures.hpp"

namespace forcebot::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Drive, DrivetrainNumbersFromTheProfile) {
  const profile::RigProfile pr = testing::PaperProfile();
  const DriveParams x = DriveParamsFromAxis(pr.x, "x", DriveOptions{});
  const DriveParams z = DriveParamsFromAxis(pr.z, "z", DriveOptions{});
  // k = 2 pi N / p
  EXPECT_NEAR(x.k_rad_per_m, 2 * kPi * 3 / 0.1288, 1e-9);
  EXPECT_NEAR(z.k_rad_per_m, 2 * kPi * 10 / 0.2388, 1e-9);
  // Reflected inertia (J_motor + J_gear) k^2: X (2.2 + 3.25) e-4 * 146.35^2 = 11.67 kg, Z (2.2 + 2.57) e-4 * 263.1^2 = 33.0 kg.
  EXPECT_NEAR(x.reflected_mass_kg, 11.67, 0.02);
  EXPECT_NEAR(z.reflected_mass_kg, 33.03, 0.05);
  // Peak force eta k tau_peak: X 0.97 * 146.35 * 19.1 = 2711 N, Z 0.92 * 263.1 * 19.1 = 4623 N.
  EXPECT_NEAR(x.force_per_torque_N_per_Nm * x.peak_torque_Nm, 2711.4, 1.0);
  EXPECT_NEAR(z.force_per_torque_N_per_Nm * z.peak_torque_Nm, 4623.4, 1.0);
  // Motor max speed 5000 rpm at the slider: X 3.58 m/s, Z 1.99 m/s.
  EXPECT_NEAR(x.max_speed_mps, 5000.0 / 60 / 3 * 0.1288, 1e-9);
  EXPECT_NEAR(z.max_speed_mps, 5000.0 / 60 / 10 * 0.2388, 1e-9);
  EXPECT_NEAR(x.tuned_mass_kg, 28.3 + x.reflected_mass_kg, 1e-9);
  // Gains: poles 1/tau and n/tau -> w_p = (1+n)/tau, w_i = n/tau^2; b cancels the fast pole.
  EXPECT_NEAR(x.w_p_per_s, 5 / 0.005, 1e-9);
  EXPECT_NEAR(x.w_i_per_s2, 4 / (0.005 * 0.005), 1e-6);
  EXPECT_NEAR(x.b, 0.2, 1e-12);
  EXPECT_NEAR(x.encoder_resolution_m, 0.1288 / (3 * 8388608.0), 1e-18);
}

TEST(Drive, BadDrivetrainNamesTheKey) {
  profile::RigProfile pr = testing::PaperProfile();
  pr.z.drivetrain.travel_per_rev_m = 0;
  try {
    DriveParamsFromAxis(pr.z, "z", DriveOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("axes.z.drivetrain.travel_per_rev_m"), std::string::npos) << e.what();
  }
  pr = testing::PaperProfile();
  pr.x.drivetrain.gear_efficiency = 1.2;
  EXPECT_THROW(DriveParamsFromAxis(pr.x, "x", DriveOptions{}), InputError);
}

// An ideal slider of mass m under the drive, with a disturbance force; substep h; returns the final velocity.
struct MassPlant {
  double m, q = 0, v = 0;
  void Step(double f_N, double h) {
    v += f_N / m * h;
    q += v * h;
  }
};

TEST(Drive, HoldsThePresetForceAtRest) {
  const profile::RigProfile pr = testing::PaperProfile();
  const DriveParams p = DriveParamsFromAxis(pr.z, "z", DriveOptions{});
  DriveState s;
  const double hold_N = 950.0;  // e.g. gravity + a standing user
  DriveReset(p, s, 0.1, hold_N, true);
  MassPlant plant{p.tuned_mass_kg, 0.1, 0};
  const double h = 1e-4;
  for (int i = 0; i < 10000; ++i) {  // 1 s against a constant -950 N
    const double f = DriveStep(p, s, 0.0, true, h);
    plant.Step(f - hold_N, h);
    DriveMeasure(p, s, plant.q, h);
  }
  EXPECT_NEAR(plant.q, 0.1, 1e-6);
  EXPECT_NEAR(p.force_per_torque_N_per_Nm * s.torque_Nm, hold_N, 0.5);
}

TEST(Drive, DisabledOrFaultedGivesNoTorque) {
  const profile::RigProfile pr = testing::PaperProfile();
  const DriveParams p = DriveParamsFromAxis(pr.z, "z", DriveOptions{});
  DriveState s;
  DriveReset(p, s, 0.1, 950.0, true);
  EXPECT_EQ(DriveStep(p, s, 0.5, false, 1e-4), 0.0);
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.torque_Nm, 0.0);
  EXPECT_EQ(s.integral_m, 0.0);
  s.fault = true;
  EXPECT_EQ(DriveStep(p, s, 0.5, true, 1e-4), 0.0);
  EXPECT_FALSE(s.enabled);
  s.fault = false;
  EXPECT_NE(DriveStep(p, s, 0.5, true, 1e-4), 0.0);
  EXPECT_TRUE(s.enabled);
}

TEST(Drive, IdealMassGivesFirstOrderLagWithUnitGain) {
  const profile::RigProfile pr = testing::PaperProfile();
  DriveOptions o;
  o.current_loop_tau_s = 0;  // ideal torque: the design's exact case
  const DriveParams p = DriveParamsFromAxis(pr.x, "x", o);
  DriveState s;
  DriveReset(p, s, 0, 0, true);
  MassPlant plant{p.tuned_mass_kg};
  const double h = 1e-5, r = 0.3, tau = pr.x.velocity_loop.tau_s;
  double t = 0, max_err = 0;
  for (int i = 0; i < 6000; ++i) {  // 60 ms
    const double f = DriveStep(p, s, r, true, h);
    plant.Step(f, h);
    DriveMeasure(p, s, plant.q, h);
    t += h;
    max_err = std::max(max_err, std::abs(plant.v - r * (1 - std::exp(-t / tau))));
  }
  EXPECT_LT(max_err, 0.01 * r);  // within 1 % of 1 - e^(-t / tau) all along
  EXPECT_NEAR(plant.v, r, 1e-4);
}

TEST(Drive, ProfileGainScalesTheSetPoint) {
  profile::RigProfile pr = testing::PaperProfile();
  pr.z.velocity_loop.gain = 0.9;
  const DriveParams p = DriveParamsFromAxis(pr.z, "z", DriveOptions{});
  DriveState s;
  DriveReset(p, s, 0.2, 0, true);
  MassPlant plant{p.tuned_mass_kg, 0.2, 0};
  for (int i = 0; i < 2000; ++i) {
    plant.Step(DriveStep(p, s, 0.5, true, 1e-4), 1e-4);
    DriveMeasure(p, s, plant.q, 1e-4);
  }
  EXPECT_NEAR(plant.v, 0.45, 1e-3);
  pr.z.velocity_loop.gain = 0;
  EXPECT_THROW(DriveParamsFromAxis(pr.z, "z", DriveOptions{}), InputError);
}

TEST(Drive, PeakTorqueCapsForceAndAntiWindupAvoidsOvershoot) {
  const profile::RigProfile pr = testing::PaperProfile();
  const DriveParams p = DriveParamsFromAxis(pr.x, "x", DriveOptions{});
  DriveState s;
  DriveReset(p, s, 0, 0, true);
  MassPlant plant{p.tuned_mass_kg};
  const double h = 1e-4, r = 3.0;
  double f_max = 0, v_max = 0;
  for (int i = 0; i < 3000; ++i) {
    const double f = DriveStep(p, s, r, true, h);
    f_max = std::max(f_max, std::abs(f));
    plant.Step(f, h);
    DriveMeasure(p, s, plant.q, h);
    v_max = std::max(v_max, plant.v);
  }
  EXPECT_LE(f_max, p.force_per_torque_N_per_Nm * p.peak_torque_Nm * (1 + 1e-12));
  EXPECT_GT(f_max, 0.99 * p.force_per_torque_N_per_Nm * p.peak_torque_Nm);  // the limit was reached
  EXPECT_NEAR(plant.v, r, 1e-3);
  EXPECT_LT(v_max, 1.02 * r);  // conditional integration: no wind-up overshoot
}

}  // namespace
}  // namespace forcebot::sim
