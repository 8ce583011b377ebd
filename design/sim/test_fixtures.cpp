// Test helpers for design/sim (see test_fixtures.hpp).
#include "design/sim/test_fixtures.hpp"

#include <cmath>
#include <cstddef>

namespace forcebot::sim::testing {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;
}  // namespace

profile::RigProfile PaperProfile() {
  profile::RigProfile p;
  p.generated_by = "design/sim test_fixtures.cpp (values of data/rig/forcebot.yaml)";
  p.workspace.x_center_m = 0.0;
  p.workspace.ground_z_m = 0.1;
  for (profile::Axis* a : {&p.x, &p.z}) {
    profile::Drivetrain& d = a->drivetrain;
    d.motor = "omron_r88m_1l2k030t";
    d.motor_rated_torque_Nm = 6.37;
    d.motor_peak_torque_Nm = 19.1;
    d.motor_max_speed_rpm = 5000;
    d.motor_rated_speed_rpm = 3000;
    d.motor_inertia_kgm2 = 2.2e-4;
    d.motor_torque_constant_Nm_per_A = 0.56;
    d.max_inertia_ratio = 10;
    d.encoder_counts_per_rev = 8388608;
    a->limits.soft_margin_m = 0.02;
    a->limits.max_speed_mps = 1.0;
    a->limits.max_accel_mps2 = 30;
    a->velocity_loop.gain = 1.0;
    a->velocity_loop.tau_s = 0.005;
    a->velocity_loop.delay_s = 0.003;
  }
  p.x.drivetrain.gear_ratio = 3;
  p.x.drivetrain.gear_efficiency = 0.97;
  p.x.drivetrain.gear_inertia_kgm2 = 3.25e-4;
  p.x.drivetrain.travel_per_rev_m = 0.1288;
  p.x.mechanics = {28.3, 50, 20};
  p.x.limits.min_m = -0.5;
  p.x.limits.max_m = 0.5;
  p.z.drivetrain.gear_ratio = 10;
  p.z.drivetrain.gear_efficiency = 0.92;
  p.z.drivetrain.gear_inertia_kgm2 = 2.57e-4;
  p.z.drivetrain.travel_per_rev_m = 0.2388;
  p.z.mechanics = {5.4, 40, 15};
  p.z.limits.min_m = 0.0;
  p.z.limits.max_m = 0.5;
  p.control.period_s = 0.001;
  p.sensor = {2.0e5, 500.0, 0.5, 0.05, 1};
  p.user.mass_kg = 90;
  p.user.leg_stiffness_N_per_m = 2000;
  p.user.leg_damping_Ns_per_m = 60;
  p.user.leg_mass_kg = 1.2;
  return p;
}

UserMotion MakeSyntheticGait(const SyntheticGait& g) {
  UserMotion m;
  m.subject_mass_kg = g.subject_mass_kg;
  m.walking_speed_mps = g.speed_mps;
  m.source = "synthetic gait (design/sim test_fixtures.cpp)";
  const double rate = 1000.0, T = g.period_s, fs = g.stance_fraction;
  const double t_st = fs * T, t_sw = (1 - fs) * T;
  const double A = g.speed_mps * t_st / 2;
  const auto n = static_cast<std::size_t>(std::llround(g.duration_s * rate)) + 1;
  for (int f = 0; f < 2; ++f) {
    FootMotion& fm = m.foot[f];
    const double offset = f == 0 ? 0.0 : 0.5;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = g.t0_s + static_cast<double>(i) / rate;
      const double cyc = (t - g.t0_s) / T + offset;
      const double phi = cyc - std::floor(cyc);
      double x, vx, ax, z = g.stance_z_m, vz = 0, az = 0, gz = 0, gx = 0;
      bool stance = phi < fs;
      if (stance) {
        const double s = phi / fs;
        x = A - 2 * A * s;
        vx = -g.speed_mps;
        ax = 0;
        if (s > 0.75) {  // heel-off roll
          const double q = (s - 0.75) / 0.25, dq = 1 / (0.25 * t_st);
          x += g.roll_m * q * q;
          vx += g.roll_m * 2 * q * dq;
          ax += g.roll_m * 2 * dq * dq;
        }
        gz = g.subject_mass_kg * kG * 1.1 * std::sin(kPi * s);
        gx = -0.2 * g.subject_mass_kg * kG * std::sin(2 * kPi * s);
      } else {
        // Cubic Hermite on s in [0, 1]: p0 = -A, p1 = A, m0 = m1 = -speed t_sw.
        const double s = (phi - fs) / (1 - fs);
        const double v_to = -g.speed_mps + g.roll_m * 2 / (0.25 * t_st);
        const double p0 = -A + g.roll_m, p1 = A, m0 = v_to * t_sw, m1 = -g.speed_mps * t_sw;
        const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
        const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
        x = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
        const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1, d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
        vx = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / t_sw;
        const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;
        ax = (e00 * p0 + e10 * m0 + e01 * p1 + e11 * m1) / (t_sw * t_sw);
        const double w = 2 * kPi / t_sw;
        z = g.stance_z_m + g.lift_m * (1 - std::cos(2 * kPi * s)) / 2;
        vz = g.lift_m * w * std::sin(2 * kPi * s) / 2;
        az = g.lift_m * w * w * std::cos(2 * kPi * s) / 2;
      }
      if (g.swing_only) {
        stance = false;
        gz = gx = 0;
      }
      fm.t_s.push_back(t);
      fm.x_m.push_back(x + g.x_shift_m);
      fm.z_m.push_back(z);
      fm.vx_mps.push_back(vx);
      fm.vz_mps.push_back(vz);
      fm.ax_mps2.push_back(ax);
      fm.az_mps2.push_back(az);
      fm.grf_x_N.push_back(g.plates ? gx : 0.0);
      fm.grf_z_N.push_back(g.plates ? gz : 0.0);
      fm.grf_valid.push_back(g.plates ? 1 : 0);
      fm.stance.push_back(stance ? 1 : 0);
    }
  }
  return m;
}

}  // namespace forcebot::sim::testing
