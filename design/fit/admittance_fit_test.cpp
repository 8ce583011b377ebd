// Tests of the admittance gain fit (admittance_fit.hpp) on the shipped rig profile (data/rig/forcebot.yaml):
// the fitted gains checked independently at every corner of the user box, effort against the paper's gains (or
// the explanation why not), the forward-Euler bound, the pluggable evaluator, transition gains, the heat map and
// bad input.
#include "design/fit/admittance_fit.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "control/common/input_error.hpp"
#include "control/profile/profile_io.hpp"

namespace forcebot::fit {
namespace {

using control::Discretisation;

profile::RigProfile ShippedProfile() {
  return profile::LoadProfileOrThrow(std::string(FORCEBOT_SOURCE_DIR) + "/data/rig/forcebot.yaml");
}

class AdmittanceFitTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    profile_ = new profile::RigProfile(ShippedProfile());
    zoh_ = new AdmittanceFit(FitAdmittance(*profile_));
    AdmittanceFitOptions be;
    be.discretisation = "backward_euler";
    be_ = new AdmittanceFit(FitAdmittance(*profile_, be));
  }
  static void TearDownTestSuite() {
    delete profile_;
    delete zoh_;
    delete be_;
  }
  static profile::RigProfile* profile_;
  static AdmittanceFit* zoh_;
  static AdmittanceFit* be_;
};
profile::RigProfile* AdmittanceFitTest::profile_ = nullptr;
AdmittanceFit* AdmittanceFitTest::zoh_ = nullptr;
AdmittanceFit* AdmittanceFitTest::be_ = nullptr;

// Independent of LinearAxisModel: rebuild each corner's loop and check its poles.
void ExpectStableAtEveryCorner(const profile::RigProfile& p, const AxisAdmittanceFit& f, Discretisation d) {
  const UserBox b = UserBoxFromProfile(p);
  const double T = p.control.period_s;
  std::vector<std::pair<double, double>> sets = {{f.fitted.mass_kg, f.fitted.damping_Ns_per_m}};
  if (f.fitted.transition_window_s > 0) sets.push_back({f.fitted.transition_mass_kg, f.fitted.transition_damping_Ns_per_m});
  for (double k : {b.k_min_N_per_m, b.k_max_N_per_m})
    for (double c : {b.c_min_Ns_per_m, b.c_max_Ns_per_m})
      for (auto [m, cv] : sets)
        for (bool whole : {false, true}) {
          AxisLoopParams a = AxisLoopFromProfile(p, f.axis);
          a.leg_stiffness_N_per_m = k;
          a.leg_damping_Ns_per_m = c;
          const DiscreteAxisPlant plant = DiscretiseAxis(a, whole);
          const AdmittanceCoefficients co = CoefficientsOf(m, cv, d, T);
          const LoopStability s = AnalyseLoop(plant, co);
          SCOPED_TRACE(::testing::Message() << f.axis << " user k " << k << " c " << c << " gains " << m << " / " << cv
                                            << (whole ? " (whole-cycle delay)" : ""));
          EXPECT_GE(s.margin, f.required_margin);
          EXPECT_GE(s.min_damping_ratio, f.required_damping_ratio);
          AdmittanceCoefficients up = co;
          up.beta *= std::pow(10.0, f.required_gain_margin_dB / 20.0);
          EXPECT_GT(AnalyseLoop(plant, up).margin, 0.0);  // the gain margin holds
        }
}

TEST_F(AdmittanceFitTest, FittedGainsAreStableWithMarginAtEveryCornerOfTheUserBox) {
  for (const AxisAdmittanceFit* f : {&zoh_->x, &zoh_->z, &be_->x, &be_->z}) {
    SCOPED_TRACE(f->message);
    ASSERT_TRUE(f->feasible);
    ExpectStableAtEveryCorner(*profile_, *f,
                              f->discretisation == "zoh" ? Discretisation::kZoh : Discretisation::kBackwardEuler);
    EXPECT_GE(f->required_margin, 5e-4);
    EXPECT_GE(f->required_damping_ratio, 0.1);
    // The interior of the box too (5 x 5 grid), and the report's own figures agree with the requirement.
    EXPECT_GT(f->verification.stability_margin, 0.0);
    EXPECT_GE(f->stability.stability_margin, f->required_margin);
    EXPECT_GE(f->stability.gain_margin_dB, f->required_gain_margin_dB - 0.1);
    EXPECT_GT(f->stability.phase_margin_deg, 0.0);
    ASSERT_EQ(f->corner_swing_force_rms_N.size(), 4u);
    for (double e : f->corner_swing_force_rms_N) EXPECT_LT(e, 3 * f->effort.swing_force_rms_N);
  }
}

TEST_F(AdmittanceFitTest, NoSustainedOscillationInClosedLoopForTheStiffestAndSoftestUsers) {
  // Time domain, independent of the pole analysis: the swing with the fitted gains (transition schedule included),
  // then 3 s holding the end velocity; the force's swing over the last 0.5 s must have died out (the steady
  // damping force c_v v is constant there), while the paper's gains keep ringing for the stiff, lightly damped leg.
  const UserBox b = UserBoxFromProfile(*profile_);
  for (const AxisAdmittanceFit* f : {&zoh_->x, &zoh_->z}) {
    SwingReference ref = SyntheticSwing([&] {
      SwingShape s;
      s.walk_speed_mps = profile_->walking.speed_mps;
      return s;
    }(), f->axis, profile_->control.period_s);
    ref.v_ref_mps.resize(ref.v_ref_mps.size() + 3000, ref.v_ref_mps.back());
    for (double k : {b.k_min_N_per_m, b.k_max_N_per_m})
      for (double c : {b.c_min_Ns_per_m, b.c_max_Ns_per_m}) {
        AxisLoopParams a = AxisLoopFromProfile(*profile_, f->axis);
        a.leg_stiffness_N_per_m = k;
        a.leg_damping_Ns_per_m = c;
        const DiscreteAxisPlant plant = DiscretiseAxis(a);
        auto tail_ratio = [&](const GainSet& g) {
          std::vector<double> F;
          SimulateSwing(plant, ref, ToAdmittanceParams(g, Discretisation::kZoh), 0.1, &F);
          double swing = 0, lo = 1e300, hi = -1e300;
          for (std::size_t i = 0; i < F.size(); ++i) {
            if (i + 3000 < F.size()) swing = std::max(swing, std::fabs(F[i]));
            if (i + 500 >= F.size()) {
              lo = std::min(lo, F[i]);
              hi = std::max(hi, F[i]);
            }
          }
          return (hi - lo) / swing;
        };
        SCOPED_TRACE(::testing::Message() << f->axis << " user k " << k << " c " << c);
        EXPECT_LT(tail_ratio(f->fitted), 0.01);
        if (k == b.k_max_N_per_m && c == b.c_min_Ns_per_m) {
          EXPECT_GT(tail_ratio(f->paper), 1.0);
        }
      }
  }
}

TEST_F(AdmittanceFitTest, LowerEffortThanThePaperAtEqualOrBetterMarginOrTheReasonWhyNot) {
  for (const AxisAdmittanceFit* f : {&zoh_->x, &zoh_->z, &be_->x, &be_->z}) {
    SCOPED_TRACE(f->message);
    EXPECT_EQ(f->paper.mass_kg, 8.0);
    EXPECT_EQ(f->paper.damping_Ns_per_m, 4.0);
    // The paper's gains are evaluated on the same model and reported beside the fit.
    EXPECT_TRUE(std::isfinite(f->paper_effort.swing_force_rms_N));
    EXPECT_GE(f->stability.stability_margin, f->paper_stability.stability_margin);
    EXPECT_GE(f->stability.min_damping_ratio, f->paper_stability.min_damping_ratio);
    if (f->lower_effort_than_paper) {
      EXPECT_TRUE(f->margin_at_least_paper);
      EXPECT_TRUE(f->explanation.empty()) << f->explanation;
    } else {
      // Only possible when the paper's gains fail the requirements (they are a candidate of the search).
      const bool paper_fails = f->paper_stability.stability_margin < f->required_margin ||
                               f->paper_stability.min_damping_ratio < f->required_damping_ratio ||
                               f->paper_stability.margin_at_gain_margin <= 0;
      EXPECT_TRUE(paper_fails);
      EXPECT_NE(f->explanation.find("do not meet the requirements"), std::string::npos) << f->explanation;
    }
  }
  // On the shipped profile the paper's gains are unstable for the stiffest, least damped user of the box: the
  // loop's ~9 ms dead time feeds energy into an 8000 N/m leg with only 20 + 4 N s/m of damping.
  EXPECT_LT(zoh_->x.paper_stability.stability_margin, 0.0);
  EXPECT_EQ(zoh_->x.paper_stability.worst_k_N_per_m, 8000.0);
  EXPECT_EQ(zoh_->x.paper_stability.worst_c_Ns_per_m, 20.0);
}

TEST_F(AdmittanceFitTest, ThePaperGainsOnTheModelAreInThePapersForceRange) {
  // Paper sec. 6 at 0.4 m/s: swing forces mostly within 40 N, transient peaks of 60 N (x and z together).
  // Lower bound by hand: to follow the synthetic swing (axis_loop.hpp SwingShape: 0.87 s, 0.30 m travel at
  // 0.4 m/s, 0.10 m clearance) the user must at least accelerate the paper's 8 kg admittance mass, m_v
  // max|a_ref|: x A 2pi/T with A = (0.30 + 0.4 x 0.87) / 0.87, z (0.10 pi / 0.87) 2pi/0.87; the loop's lag
  // and the leg only add to it. Upper bound: the paper's 60 N transient peak, plus half for the model's
  // toe-off, which starts from rest with the loop's 9 ms dead time (the rig's figure is a measured mean).
  const double T = 0.87, a_x = (0.30 + 0.4 * T) / T * 2 * M_PI / T, a_z = 0.10 * M_PI / T * 2 * M_PI / T;
  for (const AxisAdmittanceFit* f : {&zoh_->x, &zoh_->z}) {
    SCOPED_TRACE(f->message);
    const double floor_N = 8.0 * (f == &zoh_->x ? a_x : a_z);
    EXPECT_GT(f->paper_effort.swing_force_peak_N, floor_N);
    EXPECT_LT(f->paper_effort.swing_force_peak_N, 1.5 * 60.0);
    EXPECT_LT(f->paper_effort.swing_force_rms_N, 60.0);
  }
}

TEST_F(AdmittanceFitTest, ForANominalUserAloneThePaperIsStableAndTheFitBeatsIt) {
  // The paper tuned on one pilot user: for the profile's nominal leg the paper's gains are stable, and the
  // same search for that user finds gains with less effort at a margin and damping at least the paper's.
  for (const AxisAdmittanceFit* f : {&zoh_->x, &zoh_->z}) {
    const NominalUserFit& n = f->nominal_user;
    ASSERT_TRUE(n.feasible);
    EXPECT_GT(n.paper_stability_margin, 0.0);
    EXPECT_LT(n.swing_force_rms_N, n.paper_swing_force_rms_N);
    EXPECT_GE(n.stability_margin, n.paper_stability_margin);
    EXPECT_GE(n.min_damping_ratio, n.paper_min_damping_ratio);
  }
  // Narrow the box to that user: the full fit (with refinement) must then beat the paper outright.
  profile::RigProfile p = *profile_;
  p.user.leg_stiffness_min_N_per_m = p.user.leg_stiffness_max_N_per_m = p.user.leg_stiffness_N_per_m;
  p.user.leg_damping_min_Ns_per_m = p.user.leg_damping_max_Ns_per_m = p.user.leg_damping_Ns_per_m;
  const AxisAdmittanceFit f = FitAdmittanceAxis(p, 'x', AdmittanceFitOptions{});
  SCOPED_TRACE(f.message);
  EXPECT_TRUE(f.lower_effort_than_paper);
  EXPECT_TRUE(f.margin_at_least_paper);
  EXPECT_LT(f.effort.swing_force_rms_N, 0.5 * f.paper_effort.swing_force_rms_N);
}

TEST_F(AdmittanceFitTest, HeatMapIsCompleteAndConsistent) {
  const AxisAdmittanceFit& f = zoh_->x;
  const Heatmap& H = f.grid;
  ASSERT_EQ(H.mass_kg.size(), 25u);
  ASSERT_EQ(H.damping_Ns_per_m.size(), 25u);
  const std::size_t n = 25 * 25;
  ASSERT_EQ(H.swing_force_rms_N.size(), n);
  ASSERT_EQ(H.stability_margin.size(), n);
  ASSERT_EQ(H.min_damping_ratio.size(), n);
  ASSERT_EQ(H.feasible.size(), n);
  double best_feasible = 1e300;
  std::size_t unstable = 0, feasible = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (H.feasible[i]) {
      ++feasible;
      EXPECT_GE(H.stability_margin[i], f.required_margin);
      EXPECT_GE(H.min_damping_ratio[i], f.required_damping_ratio);
      best_feasible = std::min(best_feasible, H.swing_force_rms_N[i]);
    }
    unstable += H.stability_margin[i] < 0;
  }
  // The map shows a boundary: both stable and unstable regions, and a feasible set.
  EXPECT_GT(unstable, 10u);
  EXPECT_GT(feasible, 10u);
  EXPECT_LT(unstable + feasible, n);
  // The refinement never ends above the best feasible grid point.
  EXPECT_LE(f.effort.swing_force_rms_N, best_feasible + 1e-9);
  EXPECT_GT(f.evaluations, static_cast<int>(n));
}

TEST_F(AdmittanceFitTest, TransitionGainsAreOfferedOnlyWhenTheyPay) {
  for (const AxisAdmittanceFit* f : {&zoh_->x, &zoh_->z}) {
    const TransitionOffer& t = f->transition;
    SCOPED_TRACE(t.message);
    EXPECT_GT(t.candidates, 0);
    if (t.offered) {
      EXPECT_GE(t.reduction, 0.15);
      EXPECT_LE(t.peak_with_N, 0.85 * t.peak_without_N);
      EXPECT_LE(t.rms_with_N, 1.05 * t.rms_without_N);
      EXPECT_GT(f->fitted.transition_window_s, 0.0);
      EXPECT_GT(f->fitted.transition_mass_kg, 0.0);
      EXPECT_NE(t.message.find("offered"), std::string::npos);
    } else {
      EXPECT_EQ(f->fitted.transition_window_s, 0.0);
      EXPECT_NE(t.message.find("do not pay"), std::string::npos);
    }
  }
  // Demanding an impossible reduction: never offered, and the message says so.
  AdmittanceFitOptions o;
  o.transition_min_peak_reduction = 0.99;
  o.mass_points = o.damping_points = 9;
  const AxisAdmittanceFit f = FitAdmittanceAxis(*profile_, 'x', o);
  EXPECT_FALSE(f.transition.offered);
  EXPECT_NE(f.transition.message.find("do not pay"), std::string::npos) << f.transition.message;
}

TEST(AdmittanceFit, ForwardEulerStaysWithinItsBoundAndAboveItIsUnstable) {
  const profile::RigProfile p = ShippedProfile();
  AdmittanceFitOptions o;
  o.discretisation = "forward_euler";
  o.mass_min_kg = 0.01;  // reach c T / m > 2 inside the grid
  o.mass_points = o.damping_points = 15;
  const AxisAdmittanceFit f = FitAdmittanceAxis(p, 'x', o);
  SCOPED_TRACE(f.message);
  const double T = p.control.period_s;
  ASSERT_TRUE(f.feasible);
  EXPECT_EQ(f.discretisation, "forward_euler");
  EXPECT_LE(f.fitted.damping_Ns_per_m * T / f.fitted.mass_kg, 1.0);
  std::size_t above = 0;
  for (std::size_t ic = 0; ic < f.grid.damping_Ns_per_m.size(); ++ic)
    for (std::size_t im = 0; im < f.grid.mass_kg.size(); ++im) {
      const std::size_t i = ic * f.grid.mass_kg.size() + im;
      const double r = f.grid.damping_Ns_per_m[ic] * T / f.grid.mass_kg[im];
      if (r > 1.0) {
        EXPECT_FALSE(f.grid.feasible[i]);
      }
      if (r > 2.0) {
        ++above;
        EXPECT_LT(f.grid.stability_margin[i], 0.0) << "c T / m = " << r;
      }
    }
  EXPECT_GT(above, 0u);
}

TEST(AdmittanceFit, APluggableEvaluatorDrivesTheSearch) {
  const profile::RigProfile p = ShippedProfile();
  AdmittanceFitOptions o;
  int calls = 0;
  // A bowl with its minimum at (4 kg, 100 N s/m), a point that is stable for the whole box.
  o.effort_x = [&calls](const GainSet& g) {
    ++calls;
    EffortResult e;
    const double a = std::log(g.mass_kg / 4.0), b = std::log(g.damping_Ns_per_m / 100.0);
    e.swing_force_rms_N = 10.0 + 5.0 * a * a + 3.0 * b * b;
    e.swing_force_peak_N = 2 * e.swing_force_rms_N;
    e.transition_force_peak_N = e.swing_force_peak_N;
    e.transition_force_rms_N = e.swing_force_rms_N;
    return e;
  };
  const AxisAdmittanceFit f = FitAdmittanceAxis(p, 'x', o);
  SCOPED_TRACE(f.message);
  EXPECT_GT(calls, 625);
  EXPECT_NE(f.method.find("pluggable evaluator"), std::string::npos) << f.method;
  EXPECT_NEAR(f.fitted.mass_kg, 4.0, 0.2);
  EXPECT_NEAR(f.fitted.damping_Ns_per_m, 100.0, 5.0);
  EXPECT_NEAR(f.effort.swing_force_rms_N, 10.0, 0.01);
  const double a = std::log(2.0), b = std::log(25.0);
  EXPECT_NEAR(f.paper_effort.swing_force_rms_N, 10.0 + 5 * a * a + 3 * b * b, 1e-9);
}

TEST(AdmittanceFit, BadProfileIsRefusedNamingTheKey) {
  profile::RigProfile p = ShippedProfile();
  p.user.leg_stiffness_min_N_per_m = 9000;  // above the max (8000)
  try {
    FitAdmittance(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("user.leg_stiffness"), std::string::npos) << e.what();
  }
  p = ShippedProfile();
  p.x.velocity_loop.tau_s = -0.005;
  try {
    FitAdmittance(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("axes.x.velocity_loop.tau_s"), std::string::npos) << e.what();
  }
  AdmittanceFitOptions o;
  o.discretisation = "tustin";
  try {
    FitAdmittanceAxis(ShippedProfile(), 'z', o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tustin"), std::string::npos) << e.what();
  }
  o = AdmittanceFitOptions{};
  o.mass_points = 1;
  EXPECT_THROW(FitAdmittanceAxis(ShippedProfile(), 'x', o), InputError);
}

TEST(AdmittanceFit, AGivenReferenceIsResampledAndUsed) {
  const profile::RigProfile p = ShippedProfile();
  AdmittanceFitOptions o;
  o.mass_points = o.damping_points = 9;
  o.refine = false;
  SwingShape slow;
  slow.swing_s = 1.4;
  o.reference_z = SyntheticSwing(slow, 'z', 0.0005);  // at 2 kHz: resampled to the 1 kHz model
  o.reference_z.source = "test reference";
  const AxisAdmittanceFit given = FitAdmittanceAxis(p, 'z', o);
  o.reference_z = SwingReference{};
  const AxisAdmittanceFit synth = FitAdmittanceAxis(p, 'z', o);
  EXPECT_EQ(given.reference_source, "test reference");
  EXPECT_NE(synth.reference_source, given.reference_source);
  // A slower swing needs less force for the same gains.
  EXPECT_LT(given.paper_effort.swing_force_rms_N, synth.paper_effort.swing_force_rms_N);
}

}  // namespace
}  // namespace forcebot::fit
