// Tests of the gait phase classification (gait_phase.hpp): the transition function over every state x event,
// thresholds, hysteresis, debounce, heel strike confirmed by force at ground height, double stance, and the
// classifier run on the real GRF of the shipped treadmill trial (data/mocap/opensim_gait2392_subject01).
#include "control/core/gait_phase.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "control/core/test_grf.hpp"

namespace forcebot::control {
namespace {

constexpr double kT = 1e-3;
constexpr double kGround = 0.1;

TEST(GaitPhase, NextPhaseOverEveryStateAndEvent) {
  struct Row {
    Phase from;
    bool lift, strike;
    Phase to;
  };
  const Row table[] = {
      {Phase::kStance, false, false, Phase::kStance}, {Phase::kStance, true, false, Phase::kSwing},
      {Phase::kStance, false, true, Phase::kStance},  {Phase::kStance, true, true, Phase::kSwing},
      {Phase::kSwing, false, false, Phase::kSwing},   {Phase::kSwing, true, false, Phase::kSwing},
      {Phase::kSwing, false, true, Phase::kStance},   {Phase::kSwing, true, true, Phase::kStance},
  };
  for (const Row& r : table) {
    EXPECT_EQ(NextPhase(r.from, GaitEvents{r.lift, r.strike}), r.to)
        << PhaseName(r.from) << " lift=" << r.lift << " strike=" << r.strike;
  }
}

struct OneFoot {
  GaitParams p;
  GaitFootState s;
  double t = 0.0;
  explicit OneFoot(Phase start) { ResetFoot(s, start, 0.0); }
  GaitFootOutput Run(double fz, double z, double seconds, int* changes = nullptr) {
    GaitFootOutput o;
    const int n = static_cast<int>(std::lround(seconds / kT));
    for (int k = 0; k < n; ++k) {
      t += kT;
      o = Step(p, s, GaitFootInput{fz, z, kGround, 0.0, t}, kT);
      if (changes && (o.toe_off || o.heel_strike)) ++*changes;
      if (o.toe_off || o.heel_strike) last_event = o;
    }
    return o;
  }
  GaitFootOutput last_event;
};

TEST(GaitPhase, ToeOffNeedsAnUpwardPullHeldForTheDebounceTime) {
  OneFoot f(Phase::kStance);
  f.Run(-400.0, kGround, 0.5);
  EXPECT_EQ(f.s.phase, Phase::kStance);
  // Below the threshold (29 N up): stays in stance however long.
  f.Run(29.0, kGround, 1.0);
  EXPECT_EQ(f.s.phase, Phase::kStance);
  // 40 N up for 19 ms: not yet; at 20 ms held (the 21st sample): swing.
  const double onset = f.t + kT;
  f.Run(40.0, kGround, 0.020);
  EXPECT_EQ(f.s.phase, Phase::kStance);
  const GaitFootOutput o = f.Run(40.0, kGround, 0.001);
  EXPECT_EQ(o.phase, Phase::kSwing);
  EXPECT_TRUE(o.toe_off);
  EXPECT_NEAR(o.onset_t_s, onset, 1e-12);
  EXPECT_NEAR(o.event_t_s - o.onset_t_s, 0.020, 1e-9);
}

TEST(GaitPhase, ShortSpikesAndBrokenConditionsDoNotChangeThePhase) {
  OneFoot f(Phase::kStance);
  int changes = 0;
  // 100 N pulls of 15 ms every 30 ms, falling back to the weight in between: never 20 ms unbroken.
  for (int i = 0; i < 30; ++i) {
    f.Run(100.0, kGround, 0.015, &changes);
    f.Run(-300.0, kGround, 0.015, &changes);
  }
  EXPECT_EQ(changes, 0);
  EXPECT_EQ(f.s.phase, Phase::kStance);
}

TEST(GaitPhase, HysteresisKeepsANoisyForceNearTheThresholdFromChattering) {
  // A pull hovering at the threshold, 30 +- 4 N (1 ms noise): with hysteresis 5 N the condition holds once on,
  // so it confirms once; without hysteresis the noise breaks the debounce over and over and the toe-off comes
  // late (or never).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::vector<double> force(2000);
  for (double& x : force) x = 30.0 + u(rng);
  auto run = [&](double hysteresis_N, double& toe_off_t) {
    OneFoot f(Phase::kStance);
    f.p.force_hysteresis_N = hysteresis_N;
    int changes = 0;
    toe_off_t = -1.0;
    for (double x : force) {
      const GaitFootOutput o = f.Run(x, kGround, kT, &changes);
      if (o.toe_off && toe_off_t < 0) toe_off_t = o.event_t_s;
    }
    return changes;
  };
  double t_hyst = 0.0, t_none = 0.0;
  EXPECT_EQ(run(5.0, t_hyst), 1);
  EXPECT_GT(t_hyst, 0.0);
  EXPECT_LT(t_hyst, 0.05);  // confirmed ~20 ms after the first sample above 30 N
  run(0.0, t_none);
  EXPECT_TRUE(t_none < 0.0 || t_none > t_hyst + 0.05) << "no-hysteresis toe-off at " << t_none;

  // Heel strike: a load hovering at 60 +- 4 N at ground height, in swing: one strike, no chatter back.
  OneFoot g(Phase::kSwing);
  int changes = 0;
  for (double x : force) g.Run(-(x + 30.0), kGround, kT, &changes);
  EXPECT_EQ(changes, 1);
  EXPECT_EQ(g.s.phase, Phase::kStance);
}

TEST(GaitPhase, HeelStrikeIsConfirmedByLoadAtGroundHeight) {
  // Loaded but above the ground (5 cm): no strike.
  OneFoot f(Phase::kSwing);
  f.Run(-300.0, kGround + 0.05, 0.5);
  EXPECT_EQ(f.s.phase, Phase::kSwing);
  // At the ground but lightly loaded (40 N): no strike.
  f.Run(-40.0, kGround, 0.5);
  EXPECT_EQ(f.s.phase, Phase::kSwing);
  // Within the contact tolerance (4 mm above) and loaded past 60 N for 20 ms: stance.
  const double onset = f.t + kT;
  const GaitFootOutput o = f.Run(-100.0, kGround + 0.004, 0.021);
  EXPECT_EQ(o.phase, Phase::kStance);
  EXPECT_TRUE(f.last_event.heel_strike);
  EXPECT_NEAR(f.last_event.onset_t_s, onset, 1e-12);
  EXPECT_NEAR(f.last_event.event_t_s, onset + 0.020, 1e-9);
}

TEST(GaitPhase, GroundContactHasHeightHysteresis) {
  OneFoot f(Phase::kSwing);
  f.Run(0.0, kGround + 0.0049, 0.01);
  EXPECT_TRUE(f.s.at_ground);
  f.Run(0.0, kGround + 0.009, 0.01);  // tolerance 5 mm + hysteresis 5 mm: still at ground
  EXPECT_TRUE(f.s.at_ground);
  f.Run(0.0, kGround + 0.0101, 0.01);
  EXPECT_FALSE(f.s.at_ground);
  f.Run(0.0, kGround + 0.007, 0.01);  // coming down: not yet
  EXPECT_FALSE(f.s.at_ground);
  f.Run(0.0, kGround + 0.005, 0.01);
  EXPECT_TRUE(f.s.at_ground);
  // Below the virtual ground counts as at ground.
  f.Run(0.0, kGround - 0.01, 0.01);
  EXPECT_TRUE(f.s.at_ground);
}

TEST(GaitPhase, UnloadToeOffIsOptional) {
  // Off (default): a foot that is merely unloaded stays in stance.
  OneFoot off(Phase::kStance);
  off.Run(-5.0, kGround, 0.5);
  EXPECT_EQ(off.s.phase, Phase::kStance);
  // On at 20 N: the load falling below 20 N for the debounce time starts swing without a pull.
  OneFoot on(Phase::kStance);
  on.p.toe_off_unload_force_N = 20.0;
  on.Run(-300.0, kGround, 0.2);
  EXPECT_EQ(on.s.phase, Phase::kStance);
  on.Run(-25.0, kGround, 0.2);  // above the unload threshold
  EXPECT_EQ(on.s.phase, Phase::kStance);
  on.Run(-15.0, kGround, 0.025);
  EXPECT_EQ(on.s.phase, Phase::kSwing);
}

GaitPairOutput RunPair(const GaitParams& p, GaitPairState& s, double& t, double fz_r, double fz_l, double z_r,
                       double z_l, double x_r, double x_l, double seconds, int* toe_offs = nullptr) {
  GaitPairOutput o;
  const int n = static_cast<int>(std::lround(seconds / kT));
  for (int k = 0; k < n; ++k) {
    t += kT;
    GaitPairInput in;
    in.foot[Foot::kRight] = GaitFootInput{fz_r, z_r, kGround, x_r, t};
    in.foot[Foot::kLeft] = GaitFootInput{fz_l, z_l, kGround, x_l, t};
    o = Step(p, s, in, kT);
    if (toe_offs) *toe_offs += o.foot[Foot::kRight].toe_off + o.foot[Foot::kLeft].toe_off;
  }
  return o;
}

TEST(GaitPhase, PairReportsSupportAndForeFoot) {
  GaitParams p;
  GaitPairState s;
  ResetPair(s, Phase::kStance, 0.0);
  double t = 0.0;
  GaitPairOutput o = RunPair(p, s, t, -350.0, -350.0, kGround, kGround, 0.2, -0.2, 0.1);
  EXPECT_EQ(o.support, Support::kDouble);
  EXPECT_EQ(o.fore_foot, Foot::kRight);
  o = RunPair(p, s, t, 40.0, -700.0, kGround, kGround, 0.2, -0.2, 0.05);  // right pulls up
  EXPECT_EQ(o.support, Support::kLeftOnly);
  EXPECT_EQ(o.foot[Foot::kRight].phase, Phase::kSwing);
  o = RunPair(p, s, t, 0.0, -700.0, kGround + 0.1, kGround, -0.3, 0.1, 0.05);  // right swings past the left
  EXPECT_EQ(o.fore_foot, Foot::kLeft);
  o = RunPair(p, s, t, -700.0, 40.0, kGround + 0.1, kGround, -0.3, 0.1, 0.05);  // left lifts, right in the air
  EXPECT_EQ(o.support, Support::kNone);
  o = RunPair(p, s, t, -700.0, 0.0, kGround, kGround + 0.1, 0.3, -0.1, 0.05);
  EXPECT_EQ(o.support, Support::kRightOnly);
}

TEST(GaitPhase, KeepLastStanceFootHoldsAToeOffUntilTheOtherFootLands) {
  GaitParams p;
  p.keep_last_stance_foot = true;
  GaitPairState s;
  ResetPair(s, Phase::kStance, 0.0);
  double t = 0.0;
  RunPair(p, s, t, 40.0, -700.0, kGround, kGround, 0.0, 0.0, 0.05);  // right goes to swing
  ASSERT_EQ(s.foot[Foot::kRight].phase, Phase::kSwing);
  // The left (the only stance foot) pulls while the right is in the air: held in stance.
  GaitPairOutput o = RunPair(p, s, t, 0.0, 40.0, kGround + 0.1, kGround, 0.0, 0.0, 0.2);
  EXPECT_EQ(o.foot[Foot::kLeft].phase, Phase::kStance);
  EXPECT_TRUE(o.toe_off_held);
  // The right lands (load at ground); after its debounce both are in stance for a step, and the held left toe-off
  // goes on the following step.
  int toe_offs = 0;
  o = RunPair(p, s, t, -300.0, 40.0, kGround, kGround, 0.0, 0.0, 0.021, &toe_offs);
  EXPECT_EQ(o.foot[Foot::kRight].phase, Phase::kStance);
  o = RunPair(p, s, t, -300.0, 40.0, kGround, kGround, 0.0, 0.0, 0.001, &toe_offs);
  EXPECT_EQ(o.foot[Foot::kLeft].phase, Phase::kSwing);
  EXPECT_EQ(toe_offs, 1);
  // Without the option the same pull does leave no foot in stance.
  GaitParams q;
  GaitPairState s2;
  ResetPair(s2, Phase::kStance, 0.0);
  double t2 = 0.0;
  RunPair(q, s2, t2, 40.0, -700.0, kGround, kGround, 0.0, 0.0, 0.05);
  o = RunPair(q, s2, t2, 0.0, 40.0, kGround + 0.1, kGround, 0.0, 0.0, 0.05);
  EXPECT_EQ(o.support, Support::kNone);
}

// Real data: the vertical GRF of the subject01 treadmill trial, resampled to 1 kHz, as the force on the platform
// (f_z = -GRF_y), platform at ground height (a treadmill). Real GRF has no pull, so the unload toe-off is on
// (20 N). Truth: GRF_y > 20 N (data/mocap/SOURCE.md's onset).
struct TrialEvents {
  PerFoot<std::vector<double>> on, off;
};

TEST(GaitPhase, RealTreadmillGrfAgreesWithTheForcePlateTruth) {
  const std::vector<test::GrfSample> grf = test::ReadSubject01Grf();
  ASSERT_GT(grf.size(), 1000u);
  for (double noise_N : {0.0, 8.0}) {
    GaitParams p;
    p.toe_off_unload_force_N = 20.0;
    GaitPairState s;
    ResetPair(s, Phase::kStance, 0.0);
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, noise_N > 0 ? noise_N : 1.0);
    TrialEvents truth, got;
    PerFoot<bool> prev_truth{{true, true}};
    PerFoot<Phase> prev_phase{{Phase::kStance, Phase::kStance}};
    int agree = 0, total = 0;
    const double t_end = grf.back().t_s;
    for (int k = 1; k * kT <= t_end; ++k) {
      const double t = k * kT;
      const test::GrfSample g = test::GrfAt(grf, t);
      GaitPairInput in;
      for (Foot i : kFeet) {
        const double n = noise_N > 0 ? noise(rng) : 0.0;
        in.foot[i] = GaitFootInput{-(g.fy_N[i] + n), kGround, kGround, 0.0, t};
      }
      const GaitPairOutput o = Step(p, s, in, kT);
      for (Foot i : kFeet) {
        const bool tr = g.fy_N[i] > 20.0;
        if (tr != prev_truth[i]) (tr ? truth.on[i] : truth.off[i]).push_back(t);
        prev_truth[i] = tr;
        if (o.foot[i].phase != prev_phase[i]) {
          (o.foot[i].heel_strike ? got.on[i] : got.off[i]).push_back(t);
        }
        prev_phase[i] = o.foot[i].phase;
        agree += (o.foot[i].phase == Phase::kStance) == tr;
        ++total;
      }
    }
    const double agreement = static_cast<double>(agree) / total;
    std::printf("subject01 GRF, noise %.0f N: phase agreement %.4f\n", noise_N, agreement);
    EXPECT_GE(agreement, 0.95) << "noise " << noise_N;
    for (Foot i : kFeet) {
      // The trial: right heel strikes at 0.618, 1.853 s, left at 1.247, 2.460 s (data/mocap/SOURCE.md).
      ASSERT_EQ(got.on[i].size(), truth.on[i].size()) << FootName(i) << " noise " << noise_N;
      ASSERT_EQ(got.off[i].size(), truth.off[i].size()) << FootName(i) << " noise " << noise_N;
      for (std::size_t e = 0; e < truth.on[i].size(); ++e) {
        const double lag = got.on[i][e] - truth.on[i][e];
        std::printf("  %s foot heel strike at %.3f s (truth %.3f s): lag %.1f ms\n", FootName(i), got.on[i][e], truth.on[i][e],
                    1e3 * lag);
        EXPECT_GE(lag, 0.020 - 1e-9);  // never before the debounce
        EXPECT_LE(lag, 0.045) << "heel strike lag, " << FootName(i);
      }
      for (std::size_t e = 0; e < truth.off[i].size(); ++e) {
        const double lag = got.off[i][e] - truth.off[i][e];
        EXPECT_GE(lag, 0.0);
        EXPECT_LE(lag, 0.045) << "toe-off lag, " << FootName(i);
      }
    }
    EXPECT_EQ(truth.on[Foot::kRight].size(), 2u);
    EXPECT_EQ(truth.on[Foot::kLeft].size(), 2u);
  }
  // Without the unload option the real (pull-free) GRF never starts a swing: the paper's rule needs the user to
  // pull the platform up, which is why the push-off assist and the unload toe-off exist.
  GaitParams p;
  GaitPairState s;
  ResetPair(s, Phase::kStance, 0.0);
  int toe_offs = 0;
  for (int k = 1; k * kT <= grf.back().t_s; ++k) {
    const test::GrfSample g = test::GrfAt(grf, k * kT);
    GaitPairInput in;
    for (Foot i : kFeet) in.foot[i] = GaitFootInput{-g.fy_N[i], kGround, kGround, 0.0, k * kT};
    const GaitPairOutput o = Step(p, s, in, kT);
    toe_offs += o.foot[Foot::kRight].toe_off + o.foot[Foot::kLeft].toe_off;
  }
  EXPECT_EQ(toe_offs, 0);
}

}  // namespace
}  // namespace forcebot::control
