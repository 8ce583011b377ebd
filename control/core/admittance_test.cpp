// Tests of the admittance law (admittance.hpp): exactness of the ZOH form, the forward-Euler stability bound,
// limits, bumpless gain scheduling, and differentiation through the template with a dual number (the same under
// ceres::Jet is design/fit/admittance_jet_test.cpp: control/ links no Ceres).
#include "control/core/admittance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "control/core/admittance_step_response.hpp"

namespace forcebot::control {
namespace {

using test::Analytic;
using test::AnalyticDc;
using test::AnalyticDm;


AdmittanceParams Gains(double m, double c, Discretisation d) {
  AdmittanceParams p;
  p.mass_kg = m;
  p.damping_Ns_per_m = c;
  p.discretisation = d;
  return p;
}

TEST(Admittance, ZohStepResponseIsExactAtAnyPeriod) {
  // The paper's gains, a unit force: v(t) = 1/c (1 - e^(-t c / m)), final value 0.25 m/s, time constant 2 s.
  // The recursion is exact; what is left is rounding: a double state near v_ss stops moving once its step
  // g |v_ss - v| (g = 1 - e^(-cT/m)) is under half an ulp, i.e. within ulp(v_ss) / (2 g) of v_ss: 0.6e-12 at
  // T = 0.1 ms for 0.25 m/s. So 1e-12 holds from 0.1 ms up.
  const double m = 8.0, c = 4.0, f = 1.0;
  for (double T : {1e-4, 2.5e-4, 1e-3, 4e-3, 0.05, 0.5, 2.0, 7.0}) {
    AdmittanceParams p = Gains(m, c, Discretisation::kZoh);
    AdmittanceState s;
    const int n = static_cast<int>(std::ceil(20.0 / T));  // 10 time constants
    double worst = 0.0;
    for (int k = 1; k <= n; ++k) {
      const double v = Step(p, s, AdmittanceInput{f}, T).v_mps;
      worst = std::max(worst, std::fabs(v - Analytic(m, c, f, k * T)));
    }
    EXPECT_LT(worst, 1e-12) << "T = " << T;
  }
}

TEST(Admittance, ZohWithoutDampingIsAPureMass) {
  // c -> 0: v(k) = v(k-1) + T f / m exactly.
  const double m = 8.0, f = 3.0, T = 1e-3;
  AdmittanceParams p = Gains(m, 0.0, Discretisation::kZoh);
  AdmittanceState s;
  for (int k = 1; k <= 5000; ++k) {
    const double v = Step(p, s, AdmittanceInput{f}, T).v_mps;
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_NEAR(v, k * T * f / m, 1e-12);
  }
  // A tiny damping is continuous with the c = 0 limit (no 0/0, no jump).
  AdmittanceParams q = Gains(m, 1e-13, Discretisation::kZoh);
  AdmittanceState sq;
  for (int k = 1; k <= 5000; ++k) Step(q, sq, AdmittanceInput{f}, T);
  EXPECT_NEAR(sq.v_mps, s.v_mps, 1e-12);
}

TEST(Admittance, BackwardEulerFollowsItsRecursionAndSettlesAtFOverC) {
  const double m = 8.0, c = 4.0, f = 10.0, T = 0.01;
  AdmittanceParams p = Gains(m, c, Discretisation::kBackwardEuler);
  AdmittanceState s;
  const double v1 = Step(p, s, AdmittanceInput{f}, T).v_mps;
  EXPECT_NEAR(v1, T * f / (m + c * T), 1e-15);
  double prev = v1;
  for (int k = 2; k <= 5000; ++k) {
    const double v = Step(p, s, AdmittanceInput{f}, T).v_mps;
    ASSERT_GE(v, prev);  // monotone, no overshoot
    ASSERT_LE(v, f / c + 1e-12);
    prev = v;
  }
  EXPECT_NEAR(prev, f / c, 1e-6);
  // Slower than exact (numerical damping of backward Euler): below the analytic response at every step.
  AdmittanceState s2;
  for (int k = 1; k <= 200; ++k) {
    const double v = Step(p, s2, AdmittanceInput{f}, T).v_mps;
    ASSERT_LT(v, Analytic(m, c, f, k * T));
  }
}

TEST(Admittance, ForwardEulerIsThePaperEquation) {
  // v(k) = (f(k) - c v(k-1)) T / m + v(k-1)   (paper eq. 6)
  const double m = 8.0, c = 4.0, T = 1e-3;
  AdmittanceParams p = Gains(m, c, Discretisation::kForwardEuler);
  AdmittanceState s;
  double v_prev = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double f = 20.0 * std::sin(0.1 * k);
    const double v = Step(p, s, AdmittanceInput{f}, T).v_mps;
    ASSERT_NEAR(v, (f - c * v_prev) * T / m + v_prev, 1e-15);
    v_prev = v;
  }
}

// Largest |v - f/c| after n steps, and how many times v - f/c changed sign.
struct Response {
  double final_error;
  int sign_changes;
};
Response RunStep(Discretisation d, double m, double c, double T, int n) {
  AdmittanceParams p = Gains(m, c, d);
  AdmittanceState s;
  const double f = 10.0;
  int changes = 0;
  double last_sign = -1.0;  // v starts below f / c
  double err = -f / c;
  for (int k = 0; k < n; ++k) {
    err = Step(p, s, AdmittanceInput{f}, T).v_mps - f / c;
    if (std::fabs(err) > 1e-9 && (err > 0) != (last_sign > 0)) {  // rounding-level errors carry no sign
      ++changes;
      last_sign = err;
    }
  }
  return {std::fabs(err), changes};
}

TEST(Admittance, ForwardEulerRingsAboveOneAndDivergesAboveTwoWhileZohDoesNot) {
  const double c = 4.0, T = 1e-3;
  // c T / m = 1.5: forward Euler alternates around f / c (pole at -0.5) but converges.
  {
    const double m = c * T / 1.5;
    const Response fe = RunStep(Discretisation::kForwardEuler, m, c, T, 40);
    const Response zoh = RunStep(Discretisation::kZoh, m, c, T, 40);
    EXPECT_GE(fe.sign_changes, 10);
    EXPECT_LT(fe.final_error, 1e-6);
    EXPECT_EQ(zoh.sign_changes, 0);
    EXPECT_LT(zoh.final_error, 1e-12);
  }
  // c T / m = 2.5: forward Euler diverges (pole at -1.5), ZOH still settles without overshoot.
  {
    const double m = c * T / 2.5;
    const Response fe = RunStep(Discretisation::kForwardEuler, m, c, T, 40);
    const Response zoh = RunStep(Discretisation::kZoh, m, c, T, 40);
    const Response be = RunStep(Discretisation::kBackwardEuler, m, c, T, 40);
    EXPECT_GT(fe.final_error, 1e5);
    EXPECT_EQ(zoh.sign_changes, 0);
    EXPECT_LT(zoh.final_error, 1e-12);
    EXPECT_EQ(be.sign_changes, 0);
    EXPECT_LT(be.final_error, 1e-6);
  }
  // c T / m = 0.5: all three settle monotonically.
  {
    const double m = c * T / 0.5;
    EXPECT_EQ(RunStep(Discretisation::kForwardEuler, m, c, T, 200).sign_changes, 0);
  }
}

TEST(Admittance, AccelerationLimitHoldsAndDoesNotWindUp) {
  AdmittanceParams p = Gains(8.0, 4.0, Discretisation::kZoh);
  p.max_accel_mps2 = 20.0;
  AdmittanceState s;
  const double T = 1e-3;
  double prev = 0.0;
  bool saw_accel = false;
  for (int k = 0; k < 3000; ++k) {
    const double f = (k < 2000) ? ((k / 100) % 2 ? -400.0 : 400.0) : 0.0;  // +-400 N square wave, then release
    const AdmittanceOutput o = Step(p, s, AdmittanceInput{f}, T);
    ASSERT_LE(std::fabs(o.v_mps - prev), 20.0 * T + 1e-12);
    saw_accel = saw_accel || o.accel_limited;
    prev = o.v_mps;
  }
  EXPECT_TRUE(saw_accel);
  // No wind-up: the state keeps the limited value, so released after a limited step, v decays from it at once.
  AdmittanceState w;
  const AdmittanceOutput held = Step(p, w, AdmittanceInput{400.0}, T);  // 400 N / 8 kg = 50 m/s^2 > 20
  ASSERT_TRUE(held.accel_limited);
  ASSERT_DOUBLE_EQ(w.v_mps, 20.0 * T);
  const double v1 = Step(p, w, AdmittanceInput{0.0}, T).v_mps;
  EXPECT_NEAR(v1, std::exp(-4.0 * T / 8.0) * 20.0 * T, 1e-15);
}

TEST(Admittance, TransitionGainsOnlyInsideTheWindow) {
  AdmittanceParams p = Gains(8.0, 4.0, Discretisation::kZoh);
  p.transition_mass_kg = 2.0;
  p.transition_damping_Ns_per_m = 40.0;
  p.transition_window_s = 0.05;
  AdmittanceState s;
  EXPECT_TRUE(Step(p, s, AdmittanceInput{10.0, 0.0}, 1e-3).transition_gains);
  EXPECT_TRUE(Step(p, s, AdmittanceInput{10.0, 0.049}, 1e-3).transition_gains);
  EXPECT_FALSE(Step(p, s, AdmittanceInput{10.0, 0.05}, 1e-3).transition_gains);
  p.transition_window_s = 0.0;  // off
  EXPECT_FALSE(Step(p, s, AdmittanceInput{10.0, 0.0}, 1e-3).transition_gains);
  // Inside the window the response is that of the transition gains: f / c_t (1 - e^(-t c_t / m_t)).
  p.transition_window_s = 1e9;
  AdmittanceState t;
  for (int k = 1; k <= 100; ++k) Step(p, t, AdmittanceInput{10.0, 0.0}, 1e-3);
  EXPECT_NEAR(t.v_mps, Analytic(2.0, 40.0, 10.0, 0.1), 1e-12);
}

TEST(Admittance, GainSwitchIsBumpless) {
  // Run to steady state on the normal gains, then switch to very different transition gains: v must not jump;
  // its first step is the ZOH step of the new gains from the kept state.
  AdmittanceParams p = Gains(8.0, 4.0, Discretisation::kZoh);
  p.transition_mass_kg = 1.0;
  p.transition_damping_Ns_per_m = 40.0;
  p.transition_window_s = 0.1;
  const double T = 1e-3, f = 8.0;
  AdmittanceState s;
  for (int k = 0; k < 40000; ++k) Step(p, s, AdmittanceInput{f, 1.0}, T);
  const double v_a = s.v_mps;
  ASSERT_NEAR(v_a, f / 4.0, 1e-6);
  const double v_b = Step(p, s, AdmittanceInput{f, 0.0}, T).v_mps;
  const double a = 40.0 * T / 1.0;
  EXPECT_NEAR(v_b, std::exp(-a) * v_a + (1.0 - std::exp(-a)) * f / 40.0, 1e-14);
  // The jump between the two steady states is 1.8 m/s; one step moves less than 5 % of it.
  EXPECT_LT(std::fabs(v_b - v_a), 0.05 * std::fabs(f / 4.0 - f / 40.0));
  // And back after the window: continuous again.
  double prev = v_b;
  for (int k = 1; k < 300; ++k) {
    const double v = Step(p, s, AdmittanceInput{f, k * T}, T).v_mps;
    ASSERT_LT(std::fabs(v - prev), 0.05 * 1.8);
    prev = v;
  }
}

// A minimal forward-mode dual number: enough arithmetic for the admittance template (a stand-in for a Jet).
struct Dual {
  double a = 0.0;  // value
  double d = 0.0;  // derivative
  Dual() = default;
  explicit Dual(double v, double dv = 0.0) : a(v), d(dv) {}
};
Dual operator+(Dual x, Dual y) { return Dual(x.a + y.a, x.d + y.d); }
Dual operator-(Dual x, Dual y) { return Dual(x.a - y.a, x.d - y.d); }
Dual operator*(Dual x, Dual y) { return Dual(x.a * y.a, x.d * y.a + x.a * y.d); }
Dual operator/(Dual x, Dual y) { return Dual(x.a / y.a, (x.d * y.a - x.a * y.d) / (y.a * y.a)); }
Dual operator-(Dual x) { return Dual(-x.a, -x.d); }
Dual operator+(Dual x, double y) { return Dual(x.a + y, x.d); }
Dual operator-(Dual x, double y) { return Dual(x.a - y, x.d); }
Dual operator-(double x, Dual y) { return Dual(x - y.a, -y.d); }
Dual operator*(Dual x, double y) { return Dual(x.a * y, x.d * y); }
Dual operator*(double x, Dual y) { return Dual(x * y.a, x * y.d); }
Dual operator/(double x, Dual y) { return Dual(x / y.a, -x * y.d / (y.a * y.a)); }
bool operator>(Dual x, double y) { return x.a > y; }
bool operator<(Dual x, double y) { return x.a < y; }
Dual exp(Dual x) { return Dual(std::exp(x.a), std::exp(x.a) * x.d); }
Dual expm1(Dual x) { return Dual(std::expm1(x.a), std::exp(x.a) * x.d); }


TEST(Admittance, DifferentiatesThroughTheTemplateWithADualNumber) {
  const double m = 8.0, c = 4.0, f = 10.0, T = 1e-3;
  const int n = 1500;
  AdmittanceParamsT<Dual> p;
  p.mass_kg = Dual(m);
  p.damping_Ns_per_m = Dual(c, 1.0);  // seed d/dc
  AdmittanceStateT<Dual> s;
  for (int k = 0; k < n; ++k) Step(p, s, AdmittanceInputT<Dual>{Dual(f)}, T);
  EXPECT_NEAR(s.v_mps.a, Analytic(m, c, f, n * T), 1e-12);
  EXPECT_NEAR(s.v_mps.d, AnalyticDc(m, c, f, n * T), 1e-11);
}

}  // namespace
}  // namespace forcebot::control
