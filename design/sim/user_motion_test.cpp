// Tests of the virtual user's motion (user_motion.hpp) and force law (virtual_user.hpp): placement on the
// rig (stance on ground_z_m, x centred), time scaling (t K, v / K, a / K^2), stance loads scaled to the user,
// the weight share where plates are missing, the impedance blend, sampling, validation errors.
#include "design/sim/user_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/common/input_error.hpp"
#include "design/sim/test_fixtures.hpp"
#include "design/sim/virtual_user.hpp"

namespace forcebot::sim {
namespace {

using testing::MakeSyntheticGait;
using testing::SyntheticGait;

PlacementParams Placement(double K) {
  PlacementParams p;
  p.x_center_m = 0.05;
  p.ground_z_m = 0.12;
  p.time_scale = K;
  p.user_mass_kg = 90;
  return p;
}

TEST(UserMotion, PlacementPutsStanceOnTheGroundAndCentresX) {
  SyntheticGait g;
  g.stance_z_m = 0.037;
  g.x_shift_m = 0.21;
  const UserMotion m = MakeSyntheticGait(g);
  const PlacedMotion pm = PlaceUserMotion(m, Placement(2.8));
  double x_min = 1e9, x_max = -1e9;
  for (int f = 0; f < 2; ++f) {
    const PlacedFoot& pf = pm.foot[f];
    int n_stance = 0;
    for (std::size_t i = 0; i < pm.n; ++i) {
      x_min = std::min(x_min, pf.x_m[i]);
      x_max = std::max(x_max, pf.x_m[i]);
      if (pf.stance[i]) {
        ++n_stance;
        EXPECT_NEAR(pf.z_m[i], 0.12, 1e-12);  // the synthetic stance is flat
      } else {
        EXPECT_GE(pf.z_m[i], 0.12 - 1e-12);
      }
    }
    EXPECT_GT(n_stance, 1000);
    EXPECT_NEAR(pf.stance_z_tm_m, 0.037, 1e-12);
    EXPECT_NEAR(pf.z_offset_m, 0.12 - 0.037, 1e-12);
  }
  // The synthetic stance foot slides at exactly the belt speed and leaves the ground at it, so its planned path
  // is the trajectory itself and centring the path centres the trajectory, up to toe-off falling between two
  // samples (the first swing sample is up to a dt past it: a velocity offset a dt, with this Hermite's 38 m/s^2
  // at toe-off < 3 mm over a complete swing; a swing cut by the trial's end is left out: it cannot land).
  EXPECT_NEAR(0.5 * (x_min + x_max), 0.05, 2e-3);
  double p_min = 1e9, p_max = -1e9;
  for (int f = 0; f < 2; ++f) {
    const double last_hs = pm.foot[f].heel_strike_s.back();
    for (std::size_t i = 0; i < pm.n; ++i) {
      p_min = std::min(p_min, pm.foot[f].x_path_m[i]);
      p_max = std::max(p_max, pm.foot[f].x_path_m[i]);
      if (i * pm.dt_s > last_hs && !pm.foot[f].stance[i]) continue;
      EXPECT_NEAR(pm.foot[f].x_path_m[i], pm.foot[f].x_m[i], 3e-3) << f << " " << i;
    }
  }
  EXPECT_NEAR(0.5 * (p_min + p_max), 0.05, 1e-12);
  // Both feet got the same x offset: their relative position is kept.
  EXPECT_NEAR(pm.foot[0].x_m[100] - pm.foot[1].x_m[100], m.foot[0].x_m[100] - m.foot[1].x_m[100], 1e-12);
}

TEST(UserMotion, TimeScalingSlowsTheTrial) {
  const UserMotion m = MakeSyntheticGait(SyntheticGait{});
  const double K = 2.8;
  const PlacedMotion pm = PlaceUserMotion(m, Placement(K));
  EXPECT_NEAR(pm.dt_s, K * 0.001, 1e-12);
  EXPECT_NEAR(pm.duration_s, K * 3.0, 1e-9);
  EXPECT_NEAR(pm.walking_speed_mps, 1.13 / K, 1e-12);  // 0.404 m/s
  for (std::size_t i : {std::size_t{10}, std::size_t{900}, std::size_t{2500}}) {
    EXPECT_NEAR(pm.foot[0].vx_mps[i], m.foot[0].vx_mps[i] / K, 1e-12);
    EXPECT_NEAR(pm.foot[1].az_mps2[i], m.foot[1].az_mps2[i] / (K * K), 1e-12);
  }
  // Stance foot slides back at the scaled speed; the phase timing stretches by K.
  const UserSample u = SampleFoot(pm, 0, K * 0.3);  // trial time 0.3 s: right foot in stance
  EXPECT_TRUE(u.stance);
  EXPECT_NEAR(u.vx_mps, -1.13 / K, 1e-9);
  ASSERT_FALSE(pm.foot[0].toe_off_s.empty());
  EXPECT_NEAR(pm.foot[0].toe_off_s[0], K * 0.66, K * 0.0011);  // 0.6 of the 1.1 s period
  ASSERT_FALSE(pm.foot[0].heel_strike_s.empty());
  EXPECT_NEAR(pm.foot[0].heel_strike_s[0], K * 1.1, K * 0.0011);
  // The GRF is not stretched in magnitude, only in time, and is scaled to the user: 90 / 72.6.
  const double s = 90.0 / 72.6;
  EXPECT_NEAR(pm.mass_scale, s, 1e-12);
  EXPECT_NEAR(pm.foot[0].load_z_N[300], -s * m.foot[0].grf_z_N[300], 1e-9);
  EXPECT_NEAR(pm.foot[0].load_x_N[300], -s * m.foot[0].grf_x_N[300], 1e-9);
}

TEST(UserMotion, SwingCarriesNoLoadAndTheImpedanceBlends) {
  const UserMotion m = MakeSyntheticGait(SyntheticGait{});
  const PlacedMotion pm = PlaceUserMotion(m, Placement(1.0));  // blend 0.03 s = 30 samples
  const PlacedFoot& pf = pm.foot[0];
  const auto to = static_cast<std::size_t>(std::llround(pf.toe_off_s[0] / pm.dt_s));
  const auto hs = static_cast<std::size_t>(std::llround(pf.heel_strike_s[0] / pm.dt_s));
  EXPECT_EQ(pf.stance[to - 1], 1);
  EXPECT_EQ(pf.stance[to], 0);
  EXPECT_EQ(pf.load_z_N[to + 5], 0.0);
  EXPECT_NEAR(pf.z_impedance_weight[to - 1], 0.0, 1e-12);  // stance: no vertical impedance
  EXPECT_NEAR(pf.z_impedance_weight[to + 14], 0.5, 0.02);  // halfway through the 30-sample fade-in
  EXPECT_NEAR(pf.z_impedance_weight[to + 40], 1.0, 1e-12);
  EXPECT_NEAR(pf.z_impedance_weight[hs + 14], 0.5, 0.02);  // and out again after heel strike
  EXPECT_NEAR(pf.z_impedance_weight[hs + 40], 0.0, 1e-12);
  EXPECT_NEAR(pf.swing_progress[to], 0.0, 0.01);
  EXPECT_NEAR(pf.swing_progress[hs - 1], 1.0, 0.01);
  EXPECT_NEAR(pf.swing_rate_per_s[to], 1.0 / 0.44, 0.01);  // swing 0.44 s
  EXPECT_NEAR(pf.landing_excess_m[to], 0.0, 1e-12);        // the synthetic foot lands flat on its stance height
}

TEST(UserMotion, MissingPlatesGiveTheWeightShare) {
  SyntheticGait g;
  g.plates = false;
  const UserMotion m = MakeSyntheticGait(g);
  PlacementParams pp = Placement(1.0);
  pp.gravity_mps2 = 9.81;
  const PlacedMotion pm = PlaceUserMotion(m, pp);
  const double W = 90 * 9.81;
  // Right foot stance 0 .. 0.66 s, left 0 .. 0.11 s and 0.55 .. 1.21 s: single support of the right foot
  // in 0.11 .. 0.55 s, double support 0.55 .. 0.66 s.
  EXPECT_NEAR(pm.foot[0].load_z_N[300], -W, 1e-9);        // single support
  EXPECT_NEAR(pm.foot[0].load_z_N[600], -W / 2, 1e-9);    // double support, no plates
  EXPECT_EQ(pm.foot[0].weight_share[300], 1);
  EXPECT_EQ(pm.foot[0].load_x_N[300], 0.0);
  // Ramped before toe-off (0.05 s): 10 samples before it the share is at 10 / 50.
  const auto to = static_cast<std::size_t>(std::llround(pm.foot[0].toe_off_s[0] / pm.dt_s));
  EXPECT_NEAR(pm.foot[0].load_z_N[to - 10], -W / 2 * 10.0 / 50.0, 1e-9);
  // ... and after the left heel strike (0.55 s).
  const auto hs = static_cast<std::size_t>(std::llround(pm.foot[1].heel_strike_s[0] / pm.dt_s));
  EXPECT_NEAR(pm.foot[1].load_z_N[hs + 9], -W / 2 * 10.0 / 50.0, 1e-9);
}

TEST(UserMotion, WeightShareAgainstAPlatedOtherFoot) {
  SyntheticGait g;
  UserMotion m = MakeSyntheticGait(g);
  // Remove the left plate only.
  for (std::size_t i = 0; i < m.foot[1].size(); ++i) {
    m.foot[1].grf_valid[i] = 0;
    m.foot[1].grf_x_N[i] = m.foot[1].grf_z_N[i] = 0;
  }
  const PlacedMotion pm = PlaceUserMotion(m, Placement(1.0));
  const double W = 90 * 9.81, s = 90 / 72.6;
  const std::size_t i = 620;  // double support: left = W - s grf_right
  ASSERT_TRUE(pm.foot[1].stance[i] && pm.foot[0].stance[i]);
  EXPECT_NEAR(pm.foot[1].load_z_N[i], -std::max(0.0, W - s * m.foot[0].grf_z_N[i]) * std::min(1.0, (i - 550 + 1) / 50.0), 1e-6);
}

TEST(UserMotion, SamplingInterpolatesAndHoldsAtTheEnd) {
  const UserMotion m = MakeSyntheticGait(SyntheticGait{});
  const PlacedMotion pm = PlaceUserMotion(m, Placement(2.0));
  const UserSample a = SampleFoot(pm, 1, 0.5 * pm.dt_s + 100 * pm.dt_s);
  EXPECT_NEAR(a.x_m, 0.5 * (pm.foot[1].x_m[100] + pm.foot[1].x_m[101]), 1e-12);
  const UserSample end = SampleFoot(pm, 0, pm.duration_s + 1.0);
  EXPECT_TRUE(end.ended);
  EXPECT_EQ(end.vx_mps, 0.0);
  EXPECT_EQ(end.x_m, pm.foot[0].x_m.back());
}

// The motion cut to its first n samples (both feet).
UserMotion Cut(UserMotion m, std::size_t n) {
  for (FootMotion& f : m.foot) {
    for (std::vector<double>* v : {&f.t_s, &f.x_m, &f.z_m, &f.vx_mps, &f.vz_mps, &f.ax_mps2, &f.az_mps2, &f.grf_x_N,
                                   &f.grf_z_N})
      v->resize(n);
    f.grf_valid.resize(n);
    f.stance.resize(n);
  }
  return m;
}

TEST(UserMotion, AfterTheTrialTheUserStandsWithTheWeightShared) {
  const UserMotion full = MakeSyntheticGait(SyntheticGait{});
  // Cut where the right foot swings and the left stands (the walk ends mid-step).
  std::size_t n = 0;
  for (std::size_t i = 1; i < full.foot[0].size(); ++i)
    if (!full.foot[0].stance[i] && full.foot[1].stance[i] && full.foot[0].z_m[i] > full.foot[0].z_m[0] + 0.02) {
      n = i + 1;
      break;
    }
  ASSERT_GT(n, 0u);
  const PlacedMotion pm = PlaceUserMotion(Cut(full, n), Placement(1.0));
  const double W = 90 * 9.81, T = pm.stand_settle_s, ground = 0.12;
  ASSERT_GT(T, 0.0);
  const double te = pm.duration_s;
  const UserSample last_left = SampleFoot(pm, 1, te);
  // Half-way through the set-down: the right foot still swings, unloaded; the left carries the weight's way.
  const UserSample r_half = SampleFoot(pm, 0, te + 0.5 * T), l_half = SampleFoot(pm, 1, te + 0.5 * T);
  EXPECT_TRUE(r_half.set_down);
  EXPECT_FALSE(r_half.stance);
  EXPECT_EQ(r_half.load_z_N, 0.0);
  EXPECT_TRUE(l_half.stance);
  EXPECT_NEAR(l_half.load_z_N, last_left.load_z_N + 0.5 * (-W - last_left.load_z_N), 1e-9);
  // The set-down reference: from where the swing ended to the ground, smoothly, x held.
  const UserLawParams law;
  const LandingState l;
  const FootRef z0 = UserReference(law, SampleFoot(pm, 0, te + 1e-9), l, ground, pm.walking_speed_mps, te + 1e-9);
  const FootRef zh = UserReference(law, r_half, l, ground, pm.walking_speed_mps, te + 0.5 * T);
  EXPECT_NEAR(zh.z_m, 0.5 * (z0.z_m + ground), 1e-6);  // S(1/2) = 1/2
  EXPECT_EQ(zh.vx_mps, 0.0);
  EXPECT_NEAR(zh.x_m, z0.x_m, 1e-12);
  EXPECT_NEAR(UserReference(law, SampleFoot(pm, 0, te + T - 1e-9), l, ground, 0.4, te + T - 1e-9).z_m, ground, 1e-6);
  // Once both are down and settled: both in stance, half the weight each, no horizontal load.
  for (int f = 0; f < 2; ++f) {
    const UserSample u = SampleFoot(pm, f, te + 2 * T + 0.1);
    EXPECT_TRUE(u.stance) << f;
    EXPECT_NEAR(u.load_z_N, -W / 2, 1e-9) << f;
    EXPECT_EQ(u.load_x_N, 0.0) << f;
    EXPECT_EQ(u.z_impedance_weight, f == 0 ? 0.0 : SampleFoot(pm, f, te).z_impedance_weight) << f;
  }
  // A standing foot's reference stops sliding with the belt at the walk's end.
  LandingState anchored;
  anchored.x_anchor_m = 0.2;
  anchored.t_anchor_s = te - 0.5;
  for (double t : {te + 0.1, te + 5.0}) {
    const FootRef r = UserReference(law, SampleFoot(pm, 1, t), anchored, ground, 0.4, t);
    EXPECT_NEAR(r.x_m, 0.2 - 0.4 * 0.5, 1e-12);
    EXPECT_EQ(r.vx_mps, 0.0);
  }
}

TEST(UserMotion, TrialStartDropsTheSamplesBefore) {
  const UserMotion m = MakeSyntheticGait(SyntheticGait{});
  PlacementParams p = Placement(1.0);
  p.trial_start_s = 0.7;  // right foot in swing
  const PlacedMotion pm = PlaceUserMotion(m, p);
  EXPECT_NEAR(pm.trial_start_s, 0.7, 1e-9);
  EXPECT_EQ(pm.n, m.foot[0].size() - 700);
  EXPECT_EQ(pm.foot[0].stance[0], 0);
}

TEST(UserMotion, ValidationNamesTheProblem) {
  UserMotion m = MakeSyntheticGait(SyntheticGait{});
  m.foot[1].vz_mps.pop_back();
  try {
    ValidateUserMotion(m);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("foot 1 (left) vz_mps"), std::string::npos) << e.what();
  }
  m = MakeSyntheticGait(SyntheticGait{});
  m.foot[0].t_s[50] += 0.0004;
  EXPECT_THROW(ValidateUserMotion(m), InputError);
  m = MakeSyntheticGait(SyntheticGait{});
  m.foot[0].grf_z_N[7] = std::nan("");
  EXPECT_THROW(ValidateUserMotion(m), InputError);
  m = MakeSyntheticGait(SyntheticGait{});
  m.subject_mass_kg = 0;
  EXPECT_THROW(ValidateUserMotion(m), InputError);
  m = MakeSyntheticGait(SyntheticGait{});
  EXPECT_THROW(PlaceUserMotion(m, Placement(0.0)), InputError);
}

TEST(VirtualUser, ForceLaw) {
  UserLawParams p{2000, 60, 1.2};
  UserSample s;
  s.load_x_N = 10;
  s.load_z_N = -300;
  s.z_impedance_weight = 0.25;
  const FootRef r{0.1, 0.2, 0.5, -0.1, 2, -1};
  const Vec2 f = UserForce(p, s, r, {0.09, 0.215}, {0.4, 0.0});
  EXPECT_NEAR(f.x, 2000 * 0.01 + 60 * 0.1 + 1.2 * 2 + 10, 1e-9);
  EXPECT_NEAR(f.z, 0.25 * (2000 * (0.2 - 0.215) + 60 * -0.1 + 1.2 * -1) - 300, 1e-9);
  // On the reference the only force left is the feed-forward for the leg share (+ the stance load).
  s.load_x_N = s.load_z_N = 0;
  s.z_impedance_weight = 1;
  const Vec2 on = UserForce(p, s, r, {r.x_m, r.z_m}, {r.vx_mps, r.vz_mps});
  EXPECT_NEAR(on.x, 1.2 * 2, 1e-12);
  EXPECT_NEAR(on.z, 1.2 * -1, 1e-12);
}

TEST(VirtualUser, ReferenceLiftsFromTheFootAndLandsOnTheGround) {
  const double ground = 0.1, belt = 0.4;
  const UserLawParams p;  // beta = 0.3
  UserSample s;
  s.z_m = 0.19;  // the trial's midpoint, 9 cm up at toe-off
  s.vz_mps = 0.2;
  s.az_mps2 = 1.0;
  s.stance = false;
  s.swing_rate_per_s = 1 / 1.2;
  s.landing_excess_m = 0.04;
  LandingState l;
  l.dz_takeoff_m = 0.1 - 0.19;  // A_z = -0.09 (the foot on the ground)
  s.swing_progress = 0;
  FootRef r = UserReference(p, s, l, ground, belt, 5.0);
  EXPECT_NEAR(r.z_m, 0.1, 1e-12);     // starts where the foot is
  EXPECT_NEAR(r.vz_mps, 0.2, 1e-12);  // blend velocity and acceleration 0 at the ends: the trial's
  EXPECT_NEAR(r.az_mps2, 1.0, 1e-12);
  s.swing_progress = 0.15;            // halfway through the take-off blend: u1 = 0.5, S = 0.5, S' = 30/16
  r = UserReference(p, s, l, ground, belt, 5.0);
  EXPECT_NEAR(r.z_m, 0.19 - 0.09 * 0.5, 1e-12);
  EXPECT_NEAR(r.vz_mps, 0.2 + 0.09 * 30.0 / 16.0 / 1.2 / 0.3, 1e-12);
  s.swing_progress = 0.5;             // mid-swing: the trial unchanged
  r = UserReference(p, s, l, ground, belt, 5.0);
  EXPECT_NEAR(r.z_m, 0.19, 1e-12);
  EXPECT_NEAR(r.vz_mps, 0.2, 1e-12);
  s.z_m = 0.14;  // landing: the midpoint 4 cm up (toe raised)
  s.swing_progress = 1;
  r = UserReference(p, s, l, ground, belt, 5.0);
  EXPECT_NEAR(r.z_m, 0.1, 1e-12);     // lands on the ground
  l.dz_land_m = 0.05;                 // a 5 cm step up
  r = UserReference(p, s, l, ground, belt, 5.0);
  EXPECT_NEAR(r.z_m, 0.15, 1e-12);
  s.stance = true;                    // stance: flat on the landing ground, no slip on the belt
  l.x_anchor_m = 0.31;
  l.t_anchor_s = 4.5;
  r = UserReference(p, s, l, ground, belt, 5.0);
  EXPECT_NEAR(r.z_m, 0.15, 1e-12);
  EXPECT_NEAR(r.x_m, 0.31 - belt * 0.5, 1e-12);
  EXPECT_EQ(r.vx_mps, -belt);
  EXPECT_EQ(r.vz_mps, 0.0);
  EXPECT_EQ(r.az_mps2, 0.0);
}

TEST(VirtualUser, ZBlendIsDifferentiable) {
  // vz_ref and az_ref are the time derivatives of z_ref (central differences over the whole swing).
  const UserLawParams p;
  LandingState l;
  l.dz_takeoff_m = -0.08;
  l.dz_land_m = 0.03;
  const double rate = 1 / 1.3, h = 1e-5;
  auto at = [&](double t) {
    UserSample s;
    s.stance = false;
    s.swing_rate_per_s = rate;
    s.swing_progress = t * rate;
    s.landing_excess_m = 0.045;
    s.z_m = 0.1 + 0.05 * std::sin(t);  // any trial motion
    s.vz_mps = 0.05 * std::cos(t);
    s.az_mps2 = -0.05 * std::sin(t);
    return UserReference(p, s, l, 0.1, 0.4, t);
  };
  for (double t = 0.01; t < 1.29; t += 0.01) {
    const FootRef r = at(t), lo = at(t - h), hi = at(t + h);
    EXPECT_NEAR(r.vz_mps, (hi.z_m - lo.z_m) / (2 * h), 1e-6) << t;
    EXPECT_NEAR(r.az_mps2, (hi.vz_mps - lo.vz_mps) / (2 * h), 1e-3) << t;  // O(h) at the window edges
  }
}

// The swing x plan on a trial whose midpoint rolls 0.1 m forward in late stance (as the real ones do), placed
// at K = 2.8, evaluated as the virtual user does with the foot leaving from the no-slip line (x_path).
struct XPlanRun {
  PlacedMotion pm;
  UserLawParams law;
  explicit XPlanRun(double roll_m) {
    testing::SyntheticGait g;
    g.roll_m = roll_m;
    PlacementParams pp = Placement(2.8);
    pm = PlaceUserMotion(testing::MakeSyntheticGait(g), pp);
  }
  // Reference of foot f at sim time t during the swing that starts at toe-off time t_to.
  FootRef At(int f, double t_to, double t) const {
    LandingState l;
    const auto j_to = static_cast<std::size_t>(std::llround(t_to / pm.dt_s));
    l.x_takeoff_m = pm.foot[f].x_path_m[j_to - 1] - pm.walking_speed_mps * 0.5 * pm.dt_s;  // where the line leaves
    return UserReference(law, SampleFoot(pm, f, t), l, 0.12, pm.walking_speed_mps, t);
  }
};

TEST(VirtualUser, SwingXLeavesTheBeltSmoothlyAndNeverOutrunsTheTrial) {
  const XPlanRun run(0.1);
  const PlacedFoot& pf = run.pm.foot[0];
  const double belt = run.pm.walking_speed_mps, K = 2.8;
  const double t_to = pf.toe_off_s.at(0), t_hs = pf.heel_strike_s.at(0);
  const auto j_to = static_cast<std::size_t>(std::llround(t_to / run.pm.dt_s));
  // The trial leaves the ground rolling forward (vx > 0); the plan's velocity starts at the belt's.
  EXPECT_GT(pf.vx_mps[j_to], 0.0);
  EXPECT_NEAR(pf.swing_vm_mps[j_to], -belt, 0.01);
  const double v_pk = pf.swing_vpk_mps[j_to];
  EXPECT_GT(v_pk * K, 1.0);  // the synthetic swing's peak, trial units
  double max_over = -1e9, max_dv = 0, t_dv = 0;
  FootRef prev = run.At(0, t_to, t_to + 1e-4);
  EXPECT_NEAR(prev.vx_mps, -belt, 0.01);  // velocity continuous with the stance's -v_belt
  // (the acceleration steps from the stance's 0 to the trial's own at toe-off: a feed-forward step m_leg a)
  EXPECT_NEAR(prev.ax_mps2, pf.ax_mps2[j_to], 0.2);
  const double h = 2e-4;
  for (double t = t_to + 1e-4 + h; t < t_hs - 2e-4; t += h) {
    const FootRef r = run.At(0, t_to, t);
    max_over = std::max(max_over, r.vx_mps - v_pk);
    // v is the derivative of x (up to the linear interpolation between samples, dt = 2.8 ms)
    const double dv = std::abs((r.x_m - prev.x_m) / h - 0.5 * (r.vx_mps + prev.vx_mps));
    if (dv > max_dv) {
      max_dv = dv;
      t_dv = t;
    }
    prev = r;
  }
  EXPECT_LT(max_over, 1e-9);  // never faster than the trial's own peak swing speed
  EXPECT_LT(max_dv, 0.01) << "at t = " << t_dv << " (toe-off " << t_to << ", heel strike " << t_hs << ")";
  // It lands where the trial lands.
  const auto j_hs = static_cast<std::size_t>(std::llround(t_hs / run.pm.dt_s));
  EXPECT_NEAR(run.At(0, t_to, t_hs - 0.5 * run.pm.dt_s).x_m, pf.x_m[j_hs], 2e-3);
  // The no-slip stance left the foot further back than the rolled midpoint: the swing travels further.
  EXPECT_LT(pf.x_path_m[j_to - 1], pf.x_m[j_to - 1] - 0.09);
}

TEST(VirtualUser, SwingXOfAGaitWithoutRollIsTheTrial) {
  const XPlanRun run(0.0);  // the synthetic stance slides at exactly the belt speed and the swing leaves at it
  const PlacedFoot& pf = run.pm.foot[1];
  const double t_to = pf.toe_off_s.at(0), t_hs = pf.heel_strike_s.at(0);
  for (double t = t_to + 0.01; t < t_hs - 0.01; t += 0.01) {
    const FootRef r = run.At(1, t_to, t);
    const UserSample s = SampleFoot(run.pm, 1, t);
    EXPECT_NEAR(r.x_m, s.x_m, 2e-3) << t;  // (toe-off between samples, as above)
    EXPECT_NEAR(r.vx_mps, s.vx_mps, 0.02) << t;
  }
}

TEST(VirtualUser, ModelJsonEchoesTheParameters) {
  UserModel um;
  um.active = true;
  um.leg_stiffness_N_per_m = 1234;
  um.time_scale = 2.8;
  const std::string j = UserModelJson(um);
  EXPECT_NE(j.find("\"leg_stiffness_N_per_m\": 1234"), std::string::npos) << j;
  EXPECT_NE(j.find("\"time_scale\": 2.8"), std::string::npos) << j;
}

}  // namespace
}  // namespace forcebot::sim
