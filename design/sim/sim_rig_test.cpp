// Tests of the simulated rig backend (sim_rig.hpp) through the runtime's seam, Read -> command -> Write at
// 1 kHz: the servo's step response (lag tau + transport delay, unit gain), the peak-torque limit, holding a
// standing user against gravity (and falling when disabled), the sensor's latency and static reading, a
// virtual user in swing feeling ~nothing from a platform that follows it, stance loads, the transitions,
// every fault injection, determinism, the Simbody plant path, and bad input.
#include "design/sim/sim_rig.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

#include "control/common/input_error.hpp"
#include "design/sim/test_fixtures.hpp"

namespace forcebot::sim {
namespace {

using testing::MakeSyntheticGait;
using testing::PaperProfile;
using testing::SyntheticGait;

constexpr double kG = 9.80665;
constexpr double kT = 0.001;

// Read -> controller -> Write at 1 kHz from t = 0.
struct Loop {
  SimRig& rig;
  double t = 0;
  long k = 0;
  runtime::RigReadings r;
  runtime::RigCommands c;
  explicit Loop(SimRig& s) : rig(s) {
    std::string err;
    EXPECT_TRUE(rig.Start(err)) << err;
    for (auto& a : c.axis) a = {0.0, true};
  }
  // One cycle: read at t, let `control` set the commands, write, advance.
  void Cycle(const std::function<void(Loop&)>& control = nullptr) {
    t = static_cast<double>(k) * kT;
    rig.Read(t, r);
    if (control) control(*this);
    c.t_s = t;
    rig.Write(t, c);
    ++k;
  }
};

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

// Step of v_step on one axis at cycle k0; returns the measured 63 % time after the step's Write and the
// final measured velocity (cycle k0 + 80).
struct StepResult {
  double t63_s, final_mps, before_delay_max_mps, after_delay_mps;
};
StepResult StepResponse(int axis, double v_step) {
  SimRig rig(PaperProfile());
  Loop loop(rig);
  const long k0 = 50;
  std::vector<double> v;  // measured velocity at each cycle from k0
  for (long i = 0; i < k0 + 81; ++i) {
    loop.Cycle([&](Loop& l) {
      const runtime::AxisReading& a = axis % 2 == 0 ? l.r.foot[axis / 2].x : l.r.foot[axis / 2].z;
      if (l.k >= k0) v.push_back(a.velocity_mps);
      l.c.axis[axis].velocity_mps = l.k >= k0 ? v_step : 0.0;
    });
  }
  StepResult s{};
  const double target = 0.632 * v_step;
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (v[i] >= target) {
      const double frac = (target - v[i - 1]) / (v[i] - v[i - 1]);
      s.t63_s = (static_cast<double>(i - 1) + frac) * kT;
      break;
    }
  }
  const int d = rig.delay_cycles(axis);
  for (int i = 0; i <= d; ++i) s.before_delay_max_mps = std::max(s.before_delay_max_mps, std::abs(v[static_cast<std::size_t>(i)]));
  s.after_delay_mps = v[static_cast<std::size_t>(d + 1)];
  s.final_mps = v.back();
  return s;
}

TEST(SimRigServo, StepResponseIsTheProfilesLagPlusDelay) {
  const profile::RigProfile pr = PaperProfile();
  for (int axis : {0, 1, 2, 3}) {
    const profile::Axis& ax = axis % 2 == 0 ? pr.x : pr.z;
    const double v_step = axis % 2 == 0 ? 0.3 : 0.2;
    const StepResult s = StepResponse(axis, v_step);
    const double expect = ax.velocity_loop.delay_s + ax.velocity_loop.tau_s;
    std::cout << "[ figures  ] axis " << axis << ": t63 " << s.t63_s * 1e3 << " ms (delay + tau = " << expect * 1e3
              << " ms), final " << s.final_mps / v_step * 100 << " % of the step\n";
    EXPECT_NEAR(s.t63_s, expect, 0.3 * ax.velocity_loop.tau_s) << axis;
    EXPECT_NEAR(s.final_mps, v_step, 0.02 * v_step) << axis;
    // Transport delay in whole cycles: nothing moves until the command's turn comes.
    EXPECT_LT(s.before_delay_max_mps, 0.01 * v_step) << axis;
    EXPECT_GT(s.after_delay_mps, 0.05 * v_step) << axis;
  }
}

TEST(SimRigServo, PeakTorqueCapsTheAcceleration) {
  const profile::RigProfile pr = PaperProfile();
  SimRig rig(pr);
  Loop loop(rig);
  const DriveParams& dx = rig.drive(0);
  const double f_max = dx.force_per_torque_N_per_Nm * dx.peak_torque_Nm;
  const double m_drive = pr.x.mechanics.moving_mass_kg + dx.reflected_mass_kg;
  const double v_step = 3.0;  // below the motor's 3.58 m/s at the slider
  loop.rig.PlacePlatform(0, -0.45, 0.1);
  double v_prev = 0, a_max = 0, v_max = 0;
  for (int i = 0; i < 200; ++i) {
    loop.Cycle([&](Loop& l) { l.c.axis[0].velocity_mps = l.k >= 10 ? v_step : 0.0; });
    const double v = rig.truth().foot[0].vx_mps;
    a_max = std::max(a_max, (v - v_prev) / kT);
    v_max = std::max(v_max, v);
    v_prev = v;
  }
  const double a_bound = f_max / m_drive;  // no friction, no plate: nothing can exceed it
  const double a_low = (f_max - pr.x.mechanics.coulomb_friction_N - pr.x.mechanics.viscous_friction_Ns_per_m * v_step) /
                       (m_drive + rig.plate_mass_kg());
  std::cout << "[ figures  ] X peak acceleration " << a_max << " m/s^2 (F_max / m = " << a_bound << ", with friction and plate "
            << a_low << "), overshoot " << (v_max / v_step - 1) * 100 << " %\n";
  EXPECT_LE(a_max, a_bound);
  EXPECT_GE(a_max, 0.95 * a_low);  // and it is the torque limit that caps it
  EXPECT_LT(v_max, 1.03 * v_step);
  EXPECT_NEAR(rig.truth().foot[0].vx_mps, v_step, 0.02 * v_step);
}

TEST(SimRigGravity, EnabledZHoldsAStandingUserDisabledItFalls) {
  const double load_N = -90 * kG;
  {
    SimRig rig(PaperProfile());
    Loop loop(rig);
    for (int i = 0; i < 100; ++i) loop.Cycle();
    rig.SetUserForce(0, 0, load_N);  // the user steps on: a 883 N step
    const double z0 = rig.truth().foot[0].z_m;
    double drift = 0;
    for (int i = 0; i < 1000; ++i) {
      loop.Cycle();
      drift = std::max(drift, std::abs(rig.truth().foot[0].z_m - z0));
    }
    std::cout << "[ figures  ] Z drift under a 90 kg step load, enabled, 0 m/s: " << drift * 1e3 << " mm over 1 s\n";
    EXPECT_LT(drift, 1e-3);
    EXPECT_TRUE(loop.r.foot[0].z.enabled);
    EXPECT_NEAR(rig.truth().foot[0].sensor_fz_N, load_N, 1.0);
  }
  {
    SimRig rig(PaperProfile());
    Loop loop(rig);
    for (int i = 0; i < 100; ++i) loop.Cycle();
    rig.SetUserForce(0, 0, load_N);
    const double z0 = rig.truth().foot[0].z_m;
    for (int i = 0; i < 100; ++i) loop.Cycle([](Loop& l) { l.c.axis[1].enable = false; });
    const double fell = z0 - rig.truth().foot[0].z_m;
    std::cout << "[ figures  ] Z disabled under 90 kg: fell " << fell * 1e3 << " mm in 0.1 s\n";
    EXPECT_GT(fell, 0.05);
    EXPECT_FALSE(loop.r.foot[0].z.enabled);
    for (int i = 0; i < 300; ++i) loop.Cycle([](Loop& l) { l.c.axis[1].enable = false; });
    EXPECT_NEAR(rig.truth().foot[0].z_m, 0.0, 1e-12);  // on the end stop
    EXPECT_TRUE(loop.r.foot[0].z.limit_min);
  }
}

TEST(SimRigSensor, ReadsTheRubberForceWithTheSetLatency) {
  profile::RigProfile pr = PaperProfile();
  pr.sensor.noise_N = 0;
  pr.sensor.quantisation_N = 0;
  pr.sensor.latency_cycles = 3;
  SimRig rig(pr);
  Loop loop(rig);
  std::vector<double> truth_fz, truth_fx;
  std::uint32_t seq = 0;
  for (int i = 0; i < 600; ++i) {
    const double t = i * kT;
    rig.SetUserForce(1, 40 * std::cos(9 * t), -400 - 200 * std::sin(2 * 3.14159265358979 * 2 * t));
    loop.Cycle();
    truth_fz.push_back(rig.truth().foot[1].sensor_fz_N);
    truth_fx.push_back(rig.truth().foot[1].sensor_fx_N);
    const runtime::ForceReading& f = loop.r.foot[1].force;
    if (i > 0) {
      EXPECT_EQ(f.seq, seq + 1);
    }
    seq = f.seq;
    EXPECT_NEAR(f.stamp_s, t - 3 * kT, 1e-12);
    if (i >= 3) {
      ASSERT_EQ(f.fz_N, truth_fz[static_cast<std::size_t>(i - 3)]) << i;
      ASSERT_EQ(f.fx_N, truth_fx[static_cast<std::size_t>(i - 3)]) << i;
    }
  }
  // A held force: after the rubber settles the sensor reads what the user applies.
  rig.SetUserForce(1, 25.0, -640.0);
  for (int i = 0; i < 200; ++i) loop.Cycle();
  EXPECT_NEAR(loop.r.foot[1].force.fz_N, -640.0, 0.5);
  EXPECT_NEAR(loop.r.foot[1].force.fx_N, 25.0, 0.5);
}

TEST(SimRigSensor, NoiseAndQuantisationFromTheProfile) {
  profile::RigProfile pr = PaperProfile();  // noise 0.5 N, quantisation 0.05 N
  SimRig rig(pr);
  Loop loop(rig);
  rig.SetUserForce(0, 0, -300);
  for (int i = 0; i < 300; ++i) loop.Cycle();
  double sum2 = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    loop.Cycle();
    const double e = loop.r.foot[0].force.fz_N - rig.truth().foot[0].sensor_fz_N;  // (truth moves little)
    sum2 += e * e;
    const double steps = loop.r.foot[0].force.fz_N / 0.05;
    ASSERT_NEAR(steps, std::round(steps), 1e-6);
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.05);
}

// A controller that knows the user's reference (the truth): the platform follows it exactly, except that the
// z axis can be held still. v_cmd = v_ref(t + d T) + tau a_ref(t + d T) + k_p (p_ref(t) - p(t)).
struct FollowTruth {
  bool hold_z = false;
  bool stance_slide = false;  // in the user's stance, z on the ground and x at -walking speed
  void operator()(Loop& l) const {
    const SimRig& rig = l.rig;
    const PlacedMotion& m = rig.motion();
    for (int f = 0; f < 2; ++f) {
      const double lead = rig.delay_cycles(2 * f) * kT;
      const FootRef now = rig.ReferenceAt(f, l.t);
      const FootRef ahead = rig.ReferenceAt(f, l.t + lead);
      const double tau = rig.drive(0).tau_s;
      const double kp = 20.0;
      const double ex = now.x_m - l.r.foot[f].x.position_m, ez = now.z_m - l.r.foot[f].z.position_m;
      double vx = ahead.vx_mps + tau * ahead.ax_mps2 + kp * ex;
      double vz = ahead.vz_mps + tau * ahead.az_mps2 + kp * ez;
      if (stance_slide && SampleFoot(m, f, l.t).stance) {
        vx = -m.walking_speed_mps + kp * ex;
        vz = kp * ez;
      }
      if (hold_z) vz = 0;
      l.c.axis[2 * f].velocity_mps = vx;
      l.c.axis[2 * f + 1].velocity_mps = vz;
    }
  }
};

TEST(SimRigUser, SwingUserFeelsNearlyNothingFromAPlatformThatFollows) {
  SyntheticGait g;
  g.swing_only = true;  // the whole stride under the leg impedance (no GRF)
  SimOptions o;
  o.time_scale = 2.8;
  std::vector<double> f_follow, f_held;
  for (bool follow : {true, false}) {
    SimRig rig(PaperProfile(), MakeSyntheticGait(g), o);
    Loop loop(rig);
    for (int i = 0; i < 4000; ++i) {
      loop.Cycle([&](Loop& l) {
        if (follow) {
          FollowTruth{}(l);
        } else {
          for (auto& a : l.c.axis) a.velocity_mps = 0;
        }
      });
      if (i < 500) continue;
      const runtime::ForceReading& fr = loop.r.foot[0].force;
      (follow ? f_follow : f_held).push_back(std::hypot(fr.fx_N, fr.fz_N));
    }
  }
  const double p95 = Percentile(f_follow, 0.95), peak = Percentile(f_follow, 1.0);
  std::cout << "[ figures  ] swing user, platform following: |f| p95 " << p95 << " N, peak " << peak
            << " N; platform held: p95 " << Percentile(f_held, 0.95) << " N\n";
  EXPECT_LT(p95, 5.0);
  EXPECT_LT(peak, 15.0);
  EXPECT_GT(Percentile(f_held, 0.95), 100.0);  // the same user against a still platform pulls hard
}

TEST(SimRigUser, StandingUserLoadsBothPlatesWithHisWeight) {
  UserMotion m;
  m.subject_mass_kg = 60;
  m.walking_speed_mps = 0;
  m.source = "standing";
  for (int f = 0; f < 2; ++f) {
    FootMotion& fm = m.foot[f];
    for (int i = 0; i < 2001; ++i) {
      fm.t_s.push_back(i * 0.001);
      fm.x_m.push_back(f == 0 ? 0.1 : -0.1);
      fm.z_m.push_back(0.05);
      for (auto* v : {&fm.vx_mps, &fm.vz_mps, &fm.ax_mps2, &fm.az_mps2, &fm.grf_x_N}) v->push_back(0.0);
      fm.grf_z_N.push_back(60 * 9.81 / 2);
      fm.grf_valid.push_back(1);
      fm.stance.push_back(1);
    }
  }
  SimRig rig(PaperProfile(), m, SimOptions{});
  Loop loop(rig);
  EXPECT_NEAR(rig.truth().foot[0].z_m, 0.1, 1e-12);  // stance placed on ground_z_m
  EXPECT_NEAR(rig.truth().foot[0].x_m, 0.1, 1e-12);
  for (int i = 0; i < 1500; ++i) loop.Cycle();
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(loop.r.foot[f].force.fz_N, -90 * 9.81 / 2, 3.0) << f;  // scaled to the 90 kg user
    EXPECT_NEAR(loop.r.foot[f].force.fx_N, 0, 3.0) << f;
    EXPECT_NEAR(loop.r.foot[f].z.position_m, 0.1, 1e-3) << f;
    EXPECT_TRUE(rig.truth().foot[f].stance);
  }
}

TEST(SimRigUser, ToeOffPullsUpAndHeelStrikeLoadsSmoothly) {
  SimOptions o;
  o.time_scale = 2.8;
  SimRig rig(PaperProfile(), MakeSyntheticGait(SyntheticGait{}), o);
  Loop loop(rig);
  const PlacedFoot& right = rig.motion().foot[0];
  const double to = right.toe_off_s.at(0), hs = right.heel_strike_s.at(0);
  double fz_after_to = 0, fz_after_hs = 0, max_jump = 0, prev = 0;
  const FollowTruth follow_x{true, false};  // z held at the ground, x follows
  while (loop.t < hs + 0.4) {
    loop.Cycle(follow_x);
    const double fz = rig.truth().foot[0].sensor_fz_N;
    if (loop.k > 1) max_jump = std::max(max_jump, std::abs(fz - prev));
    prev = fz;
    if (std::abs(loop.t - (to + 0.2)) < 0.5 * kT) fz_after_to = fz;
    if (std::abs(loop.t - (hs + 0.2)) < 0.5 * kT) fz_after_hs = fz;
  }
  std::cout << "[ figures  ] right foot, z held: fz " << fz_after_to << " N 0.2 s after toe-off, " << fz_after_hs
            << " N 0.2 s after heel strike; largest change per cycle " << max_jump << " N\n";
  EXPECT_GT(fz_after_to, 20.0);                // the leg pulls the plate up (18 mm lift by then: ~37 N)
  EXPECT_LT(fz_after_hs, -0.3 * 90 * 9.81);    // the stance load builds
  EXPECT_LT(max_jump, 25.0);                   // no jumps at the transitions
}

TEST(SimRigUser, TruthExposesPhaseSpeedAndTravel) {
  SimOptions o;
  o.time_scale = 2.8;
  const UserMotion m = MakeSyntheticGait(SyntheticGait{});
  SimRig rig(PaperProfile(), m, o);
  Loop loop(rig);
  for (int i = 0; i < 2000; ++i) {
    loop.Cycle(FollowTruth{false, true});
    const auto j = static_cast<std::size_t>(std::floor(loop.t / 2.8 / 0.001 + 1e-9));
    ASSERT_EQ(rig.truth().foot[1].stance, m.foot[1].stance[j] != 0) << loop.t;
  }
  EXPECT_NEAR(rig.truth().walking_speed_mps, 1.13 / 2.8, 1e-12);
  EXPECT_NEAR(rig.truth().travel_x_m, 1.13 / 2.8 * loop.t, 1e-9);
  EXPECT_TRUE(rig.has_user());
  EXPECT_NE(rig.UserModelJson().find("\"time_scale\": 2.8"), std::string::npos);
  EXPECT_NE(rig.UserModelJson().find("\"grf_mass_scale\""), std::string::npos);
}

TEST(SimRigFaults, HeartbeatAndEstop) {
  SimRig rig(PaperProfile());
  Loop loop(rig);
  while (loop.t < 0.35 - 1e-9) loop.Cycle();
  EXPECT_NEAR(loop.r.estop_heartbeat_s, 0.3, 1e-12);
  EXPECT_FALSE(loop.r.estop_pressed);
  rig.StopHeartbeat();
  while (loop.t < 1.0 - 1e-9) loop.Cycle();
  EXPECT_NEAR(loop.r.estop_heartbeat_s, 0.3, 1e-12);
  rig.ResumeHeartbeat();
  loop.Cycle();
  EXPECT_NEAR(loop.r.estop_heartbeat_s, 1.0, 1e-12);
  rig.PressEstop(true);
  loop.Cycle();
  EXPECT_TRUE(loop.r.estop_pressed);
  EXPECT_TRUE(loop.r.foot[0].z.enabled);  // a signal to the controller: the drives keep holding
}

TEST(SimRigFaults, SensorFrozenAndNaN) {
  SimRig rig(PaperProfile());
  Loop loop(rig);
  for (int i = 0; i < 10; ++i) loop.Cycle();
  rig.InjectSensorFault(0, SensorFault::kFrozen);
  loop.Cycle();
  const runtime::ForceReading frozen = loop.r.foot[0].force;
  const std::uint32_t seq_other = loop.r.foot[1].force.seq;
  for (int i = 0; i < 10; ++i) loop.Cycle();
  EXPECT_EQ(loop.r.foot[0].force.seq, frozen.seq);
  EXPECT_EQ(loop.r.foot[0].force.stamp_s, frozen.stamp_s);
  EXPECT_EQ(loop.r.foot[1].force.seq, seq_other + 10);  // the other sensor runs on
  rig.InjectSensorFault(0, SensorFault::kNaN);
  loop.Cycle();
  EXPECT_TRUE(std::isnan(loop.r.foot[0].force.fz_N));
  rig.InjectSensorFault(0, SensorFault::kNone);
  rig.SetSensorStatus(1, 7);
  loop.Cycle();
  loop.Cycle();
  EXPECT_TRUE(std::isfinite(loop.r.foot[0].force.fz_N));
  EXPECT_EQ(loop.r.foot[1].force.status, 7u);
}

TEST(SimRigFaults, DriveFaultDropsTorque) {
  SimRig rig(PaperProfile());
  Loop loop(rig);
  rig.SetUserForce(1, 0, -600);
  for (int i = 0; i < 100; ++i) loop.Cycle();
  const double z0 = rig.truth().foot[1].z_m;
  rig.InjectDriveFault(3, true);  // left Z
  for (int i = 0; i < 50; ++i) loop.Cycle();
  EXPECT_EQ(loop.r.foot[1].z.drive.level, HealthLevel::kFault);
  EXPECT_STREQ(loop.r.foot[1].z.drive.cause_name, "sim_drive_fault");
  EXPECT_FALSE(loop.r.foot[1].z.enabled);
  EXPECT_EQ(rig.truth().foot[1].torque_z_Nm, 0.0);
  EXPECT_LT(rig.truth().foot[1].z_m, z0 - 0.01);  // no torque: the loaded platform sinks
  EXPECT_EQ(loop.r.foot[0].z.drive.level, HealthLevel::kOk);
  rig.InjectDriveFault(3, false);
  loop.Cycle();
  EXPECT_EQ(loop.r.foot[1].z.drive.level, HealthLevel::kOk);
  EXPECT_TRUE(loop.r.foot[1].z.enabled);
}

TEST(SimRigFaults, LimitSwitchesAndEndStops) {
  SimRig rig(PaperProfile());
  rig.PlacePlatform(0, 0.4, 0.1);
  Loop loop(rig);
  // Driven into the max end: the switch closes 2 mm before the stop, the stop holds the platform.
  bool switch_seen_before_stop = false;
  for (int i = 0; i < 600; ++i) {
    loop.Cycle([](Loop& l) { l.c.axis[0].velocity_mps = 0.5; });
    if (loop.r.foot[0].x.limit_max && rig.truth().foot[0].x_m < 0.5) switch_seen_before_stop = true;
  }
  EXPECT_TRUE(switch_seen_before_stop);
  EXPECT_TRUE(loop.r.foot[0].x.limit_max);
  EXPECT_FALSE(loop.r.foot[0].x.limit_min);
  EXPECT_NEAR(rig.truth().foot[0].x_m, 0.5, 1e-12);
  EXPECT_NEAR(loop.r.foot[0].x.position_m, 0.5, 1e-6);
  // Pushed from outside with the drive off: the other foot's platform ends on its min stop.
  rig.SetExternalForce(1, -400, 0);
  for (int i = 0; i < 1500; ++i) loop.Cycle([](Loop& l) { l.c.axis[2].enable = false; });
  EXPECT_TRUE(loop.r.foot[1].x.limit_min);
  EXPECT_NEAR(rig.truth().foot[1].x_m, -0.5, 1e-12);
  // A stuck switch.
  rig.ForceLimitSwitch(1, LimitSide::kMax, true);
  loop.Cycle();
  EXPECT_TRUE(loop.r.foot[0].z.limit_max);
  rig.ForceLimitSwitch(1, LimitSide::kMax, false);
  loop.Cycle();
  EXPECT_FALSE(loop.r.foot[0].z.limit_max);
  rig.InjectIoFault(17, "bus off (injected)");
  loop.Cycle();
  EXPECT_EQ(loop.r.io.level, HealthLevel::kFault);
  EXPECT_EQ(loop.r.io.cause, 17u);
  EXPECT_STREQ(loop.r.io.cause_name, "bus off (injected)");
}

TEST(SimRig, DeterministicForASeed) {
  SimOptions o;
  o.time_scale = 2.8;
  const UserMotion m = MakeSyntheticGait(SyntheticGait{});
  std::vector<double> runs[3];
  const std::uint64_t seeds[3] = {5, 5, 6};
  for (int r = 0; r < 3; ++r) {
    o.seed = seeds[r];
    SimRig rig(PaperProfile(), m, o);
    Loop loop(rig);
    for (int i = 0; i < 500; ++i) {
      loop.Cycle(FollowTruth{false, true});
      runs[r].push_back(loop.r.foot[0].force.fz_N);
      runs[r].push_back(loop.r.foot[1].x.position_m);
    }
  }
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_NE(runs[0], runs[2]);
}

TEST(SimRig, RestartReproducesTheRun) {
  SimOptions o;
  o.time_scale = 2.8;
  SimRig rig(PaperProfile(), MakeSyntheticGait(SyntheticGait{}), o);
  std::vector<double> runs[2];
  for (auto& run : runs) {
    Loop loop(rig);  // Start again
    for (int i = 0; i < 300; ++i) {
      loop.Cycle(FollowTruth{false, true});
      run.push_back(loop.r.foot[0].force.fz_N);
      run.push_back(loop.r.foot[1].z.position_m);
    }
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(SimRig, SimbodyPlantPathMatchesTheLinearForm) {
  SimOptions o;
  o.time_scale = 2.8;
  const UserMotion m = MakeSyntheticGait(SyntheticGait{});
  SimRig lin(PaperProfile(), m, o);
  o.plant = PlantPath::kSimbodyPerSubstep;
  SimRig full(PaperProfile(), m, o);
  Loop a(lin), b(full);
  double max_dq = 0, max_dv = 0;
  for (int i = 0; i < 300; ++i) {
    a.Cycle(FollowTruth{false, true});
    b.Cycle(FollowTruth{false, true});
    for (int f = 0; f < 2; ++f) {
      max_dq = std::max({max_dq, std::abs(lin.truth().foot[f].x_m - full.truth().foot[f].x_m),
                         std::abs(lin.truth().foot[f].z_m - full.truth().foot[f].z_m)});
      max_dv = std::max({max_dv, std::abs(lin.truth().foot[f].vx_mps - full.truth().foot[f].vx_mps),
                         std::abs(lin.truth().foot[f].vz_mps - full.truth().foot[f].vz_mps)});
    }
  }
  EXPECT_LT(max_dq, 1e-8);
  EXPECT_LT(max_dv, 1e-6);
  EXPECT_GT(std::abs(lin.truth().foot[0].x_m - lin.truth().foot[0].plate_x_m) +
                std::abs(lin.truth().foot[0].vx_mps), 0.0);  // it did move
}

TEST(SimRig, SubstepAndDelayFromTheProfile) {
  profile::RigProfile pr = PaperProfile();
  SimRig rig(pr);
  EXPECT_NEAR(rig.substep_s(), 1e-4, 1e-15);  // tau / 50 = 0.1 ms
  EXPECT_EQ(rig.delay_cycles(0), 3);
  pr.x.velocity_loop.tau_s = 0.002;
  pr.z.velocity_loop.delay_s = 0.0014;
  SimRig rig2(pr);
  EXPECT_NEAR(rig2.substep_s(), 0.001 / 25, 1e-15);
  EXPECT_EQ(rig2.delay_cycles(1), 1);
}

TEST(SimRig, BadInputIsAnInputError) {
  profile::RigProfile pr = PaperProfile();
  pr.sensor.stiffness_N_per_m = 0;
  try {
    SimRig rig(pr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor.stiffness_N_per_m"), std::string::npos) << e.what();
  }
  pr = PaperProfile();
  pr.z.limits.max_m = -1;
  EXPECT_THROW(SimRig{pr}, InputError);
  UserMotion m = MakeSyntheticGait(SyntheticGait{});
  m.foot[0].stance.pop_back();
  EXPECT_THROW(SimRig(PaperProfile(), m, SimOptions{}), InputError);
  SimOptions o;
  o.time_scale = -1;
  EXPECT_THROW(SimRig(PaperProfile(), MakeSyntheticGait(SyntheticGait{}), o), InputError);
}

}  // namespace
}  // namespace forcebot::sim
