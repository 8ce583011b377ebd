// The simulated rig's virtual user on the shipped trials through the real ingest (design/mocap LoadTrial):
// the treadmill trial subject01 (72.6 kg, belt 1.13 m/s) placed on the rig at the paper's K = 2.8 (0.40 m/s),
// then for all three trials a closed loop with a controller that knows the user's reference (stance: z on
// the ground, x sliding at the walking speed; swing: follow the reference), checking that the sensors read
// the trial's GRF scaled to the 90 kg user in stance (the weight share where a plate is missing, as in the
// overground rajagopal2016 trial's left foot), little in swing, and that nothing reaches a limit switch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "design/mocap/trial.hpp"
#include "design/sim/sim_rig.hpp"
#include "design/sim/test_fixtures.hpp"

namespace forcebot::sim {
namespace {

constexpr double kT = 0.001;
constexpr double kK = 2.8;

struct TrialFiles {
  const char* name;
  const char* markers;
  const char* grf;
};
const TrialFiles kTrials[] = {
    {"subject01", "opensim_gait2392_subject01/subject01_walk1.trc", "opensim_gait2392_subject01/subject01_walk1_grf.mot"},
    {"rajagopal2016", "opensim_rajagopal2016_walk/motion_capture_walk.trc", "opensim_rajagopal2016_walk/grf_walk.mot"},
    {"addbiomech_subject4", "addbiomech_subject4/walking1.trc", "addbiomech_subject4/walking1_grf.mot"},
};

UserMotion Load(const TrialFiles& t) {
  mocap::TrialOptions o;
  const std::string dir = std::string(FORCEBOT_SOURCE_DIR) + "/data/mocap/";
  o.markers_path = dir + t.markers;
  o.grf_path = dir + t.grf;
  return UserMotionFromTrial(mocap::LoadTrial(o));
}

const UserMotion& Subject01() {
  static const UserMotion m = Load(kTrials[0]);
  return m;
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

TEST(SimTrial, Subject01PlacedOnTheRig) {
  const UserMotion& m = Subject01();
  ASSERT_NO_THROW(ValidateUserMotion(m));
  EXPECT_NEAR(m.subject_mass_kg, 72.6, 1e-9);
  const profile::RigProfile pr = testing::PaperProfile();
  PlacementParams pp;
  pp.x_center_m = pr.workspace.x_center_m;
  pp.ground_z_m = pr.workspace.ground_z_m;
  pp.time_scale = kK;
  pp.user_mass_kg = pr.user.mass_kg;
  pp.trial_start_s = m.foot[0].t_s[0];
  const PlacedMotion pm = PlaceUserMotion(m, pp);
  std::cout << "[ figures  ] subject01 at K = 2.8: walking speed " << pm.walking_speed_mps << " m/s, duration "
            << pm.duration_s << " s, x offset " << pm.x_offset_m << " m\n";
  EXPECT_NEAR(pm.walking_speed_mps, 1.13 / kK, 0.01);  // SOURCE.md: belt ~1.13 m/s -> ~0.40 m/s
  EXPECT_NEAR(pm.duration_s, kK * 2.5, 0.05);
  double x_min = 1e9, x_max = -1e9, mid_min = 1e9, mid_max = -1e9;
  for (int f = 0; f < 2; ++f) {
    const PlacedFoot& pf = pm.foot[f];
    std::vector<double> stance_z, swing_z;
    for (std::size_t i = 0; i < pm.n; ++i) {
      x_min = std::min(x_min, pf.x_path_m[i]);
      x_max = std::max(x_max, pf.x_path_m[i]);
      mid_min = std::min(mid_min, pf.x_m[i]);
      mid_max = std::max(mid_max, pf.x_m[i]);
      (pf.stance[i] ? stance_z : swing_z).push_back(pf.z_m[i]);
      EXPECT_EQ(pf.weight_share[i], 0);  // plates under both feet for the whole trial
      if (i > 0 && pf.stance[i] && pf.stance[i - 1]) {  // the planned stance path slides at the belt speed
        EXPECT_NEAR((pf.x_path_m[i] - pf.x_path_m[i - 1]) / pm.dt_s, -pm.walking_speed_mps, 1e-6);
      }
    }
    ASSERT_GT(stance_z.size(), 1000u);
    EXPECT_NEAR(Percentile(stance_z, 0.5), pr.workspace.ground_z_m, 1e-3) << f;  // stance sits on the ground
    const double clearance = Percentile(swing_z, 1.0) - pr.workspace.ground_z_m;
    std::cout << "[ figures  ] foot " << f << ": trial midpoint z in stance p5..p95 " << Percentile(stance_z, 0.05)
              << " .. " << Percentile(stance_z, 0.95) << " m, in swing up to " << clearance << " m above ground; "
              << pf.heel_strike_s.size() << " heel strikes, " << pf.toe_off_s.size() << " toe-offs\n";
    EXPECT_GT(clearance, 0.05);                                      // the swing foot lifts clear
    EXPECT_LT(clearance, pr.z.limits.max_m - pr.workspace.ground_z_m);  // and stays inside the Z travel
    EXPECT_GE(pf.heel_strike_s.size(), 2u);
  }
  std::cout << "[ figures  ] x: planned platform path " << x_min << " .. " << x_max << " m (" << x_max - x_min
            << " m), trial midpoint " << mid_min << " .. " << mid_max << " m (" << mid_max - mid_min << " m)\n";
  EXPECT_NEAR(0.5 * (x_min + x_max), pr.workspace.x_center_m, 1e-9);
  EXPECT_GT(x_min, pr.x.limits.min_m + pr.x.limits.soft_margin_m);  // inside the soft limits
  EXPECT_LT(x_max, pr.x.limits.max_m - pr.x.limits.soft_margin_m);
  EXPECT_GT(x_max - x_min, mid_max - mid_min);  // the no-slip stance travels further than the rolling midpoint
}

// Closed loop over a whole trial with the truth-following controller; figures in the struct.
struct LoopFigures {
  double stance_err_p95_N = 0, swing_p95_N = 0, swing_peak_N = 0, mean_total_fz_N = 0, swing_ref_max_m = 0;
  double swing_vx_over_peak_mps = -1e9;  // max over swing of vx_ref - the trial's peak swing vx
  int limit_hits = 0, weight_share_samples = 0;
  double path_min_m = 0, path_max_m = 0;  // the planned platform path in x (both feet)
};
LoopFigures RunTrial(const UserMotion& motion) {
  SimOptions o;
  o.time_scale = kK;
  const profile::RigProfile pr = testing::PaperProfile();
  SimRig rig(pr, motion, o);
  std::string err;
  EXPECT_TRUE(rig.Start(err));
  const PlacedMotion& m = rig.motion();
  runtime::RigReadings r;
  runtime::RigCommands c;
  for (auto& a : c.axis) a = {0.0, true};
  std::vector<double> stance_err, swing_force, total_fz;
  LoopFigures out;
  out.weight_share_samples = rig.user_model().weight_share_samples[0] + rig.user_model().weight_share_samples[1];
  out.path_min_m = 1e9;
  out.path_max_m = -1e9;
  for (const PlacedFoot& pf : m.foot)
    for (double x : pf.x_path_m) {
      out.path_min_m = std::min(out.path_min_m, x);
      out.path_max_m = std::max(out.path_max_m, x);
    }
  const auto cycles = static_cast<long>(m.duration_s / kT);
  for (long k = 0; k < cycles; ++k) {
    const double t = static_cast<double>(k) * kT;
    rig.Read(t, r);
    double fz_sum = 0;
    for (int f = 0; f < 2; ++f) {
      const runtime::FootReading& fr = r.foot[f];
      out.limit_hits += fr.x.limit_min + fr.x.limit_max + fr.z.limit_min + fr.z.limit_max;
      fz_sum += fr.force.fz_N;
      // Controller with the truth: swing follows the reference (delay and lag compensated), stance slides.
      const UserSample now = SampleFoot(m, f, t);
      const FootRef ref = rig.ReferenceAt(f, t), ahead = rig.ReferenceAt(f, t + rig.delay_cycles(2 * f) * kT);
      const double tau = rig.drive(0).tau_s, kp = 20.0;
      double vx = ahead.vx_mps + tau * ahead.ax_mps2 + kp * (ref.x_m - fr.x.position_m);
      double vz = ahead.vz_mps + tau * ahead.az_mps2 + kp * (ref.z_m - fr.z.position_m);
      if (now.stance) {
        vx = -m.walking_speed_mps + kp * (ref.x_m - fr.x.position_m);
        vz = kp * (ref.z_m - fr.z.position_m);
      } else {
        out.swing_ref_max_m = std::max(out.swing_ref_max_m, ref.z_m - pr.workspace.ground_z_m);
        out.swing_vx_over_peak_mps = std::max(out.swing_vx_over_peak_mps, ref.vx_mps - now.swing_vpk_mps);
      }
      c.axis[2 * f].velocity_mps = vx;
      c.axis[2 * f + 1].velocity_mps = vz;
      // Figures away from the transitions (+-50 ms of an event) and the start.
      const PlacedFoot& pf = m.foot[f];
      bool near_event = false;
      for (const auto* events : {&pf.heel_strike_s, &pf.toe_off_s})
        for (double e : *events) near_event = near_event || std::abs(t - e) < 0.05;
      if (t < 0.3 || near_event) continue;
      const UserSample lagged = SampleFoot(m, f, t - pr.sensor.latency_cycles * kT);
      if (now.stance && lagged.stance) stance_err.push_back(std::abs(fr.force.fz_N - lagged.load_z_N));
      if (!now.stance) swing_force.push_back(std::hypot(fr.force.fx_N, fr.force.fz_N));
    }
    if (t > 0.3) total_fz.push_back(fz_sum);
    c.t_s = t;
    rig.Write(t, c);
  }
  for (double v : total_fz) out.mean_total_fz_N += v;
  out.mean_total_fz_N /= static_cast<double>(total_fz.size());
  out.stance_err_p95_N = Percentile(stance_err, 0.95);
  out.swing_p95_N = Percentile(swing_force, 0.95);
  out.swing_peak_N = Percentile(swing_force, 1.0);
  return out;
}

TEST(SimTrial, ShippedTrialsClosedLoopReadTheScaledGrf) {
  const profile::RigProfile pr = testing::PaperProfile();
  const double W = pr.user.mass_kg * 9.81;
  for (const TrialFiles& t : kTrials) {
    const LoopFigures f = RunTrial(t.name == kTrials[0].name ? Subject01() : Load(t));
    std::cout << "[ figures  ] " << t.name << " K 2.8, truth-following controller: stance |fz - scaled GRF| p95 "
              << f.stance_err_p95_N << " N, swing |f| p95 " << f.swing_p95_N << " N, peak " << f.swing_peak_N
              << " N, swing reference up to " << f.swing_ref_max_m << " m above ground, mean total fz "
              << f.mean_total_fz_N << " N (user weight " << W << " N), weight-share samples " << f.weight_share_samples
              << ", planned x path " << f.path_min_m << " .. " << f.path_max_m << " m, limit switch readings "
              << f.limit_hits << ", swing vx_ref - trial peak <= "
              << f.swing_vx_over_peak_mps << " m/s\n";
    // A platform path inside the soft limits reaches no limit switch. One that is not (rajagopal2016: an
    // overground stride at 1.26 m/s, ~1 m of no-slip stance travel) must be longer than the soft range: the
    // controller slides v T_stance in every stance, whatever the user model, so that is the trial's, not the sim's.
    const double soft_min = pr.x.limits.min_m + pr.x.limits.soft_margin_m, soft_max = pr.x.limits.max_m - pr.x.limits.soft_margin_m;
    if (f.path_min_m > soft_min && f.path_max_m < soft_max) {
      EXPECT_EQ(f.limit_hits, 0) << t.name;
    } else {
      EXPECT_GT(f.path_max_m - f.path_min_m, soft_max - soft_min) << t.name;
    }
    EXPECT_LT(f.stance_err_p95_N, 0.05 * W) << t.name;  // the sensor reads the stance load (rubber dynamics aside)
    EXPECT_LT(f.swing_p95_N, 10.0) << t.name;           // and little in swing when the platform follows
    EXPECT_GT(f.swing_ref_max_m, 0.03) << t.name;       // the swing foot lifts clear of the ground
    EXPECT_LT(f.swing_vx_over_peak_mps, 0.01) << t.name; // and never asks for more speed than the trial had
    // The scaled GRF (or weight share) carries the 90 kg user's weight on average (trials are a few strides:
    // body accelerations do not average out exactly).
    EXPECT_NEAR(f.mean_total_fz_N, -W, 0.1 * W) << t.name;
  }
}

}  // namespace
}  // namespace forcebot::sim
