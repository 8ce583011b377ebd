// The admittance law (control/core/admittance.hpp) differentiated by ceres::Jet, as the fit (design/fit) uses it:
// the derivatives with respect to the gains against the analytic step response and a finite difference. Here, not
// in control/core, because control/ links no Ceres.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "control/core/admittance.hpp"
#include "control/core/admittance_step_response.hpp"

namespace forcebot::control {
namespace {

using test::Analytic;
using test::AnalyticDc;
using test::AnalyticDm;

TEST(Admittance, DifferentiatesThroughTheTemplateWithCeresJet) {
  using J = ceres::Jet<double, 2>;  // d/dm, d/dc
  const double m = 8.0, c = 4.0, f = 10.0, T = 1e-3;
  const int n = 2500;
  AdmittanceParamsT<J> p;
  p.mass_kg = J(m, 0);
  p.damping_Ns_per_m = J(c, 1);
  AdmittanceStateT<J> s;
  for (int k = 0; k < n; ++k) Step(p, s, AdmittanceInputT<J>{J(f)}, T);
  EXPECT_NEAR(s.v_mps.a, Analytic(m, c, f, n * T), 1e-12);
  EXPECT_NEAR(s.v_mps.v[0], AnalyticDm(m, c, f, n * T), 1e-11);
  EXPECT_NEAR(s.v_mps.v[1], AnalyticDc(m, c, f, n * T), 1e-11);
  // The same through backward Euler against a central finite difference.
  p.discretisation = Discretisation::kBackwardEuler;
  AdmittanceStateT<J> sb;
  for (int k = 0; k < n; ++k) Step(p, sb, AdmittanceInputT<J>{J(f)}, T);
  auto run = [&](double cc) {
    AdmittanceParams q;
    q.mass_kg = m;
    q.damping_Ns_per_m = cc;
    q.discretisation = Discretisation::kBackwardEuler;
    AdmittanceState st;
    for (int k = 0; k < n; ++k) Step(q, st, AdmittanceInput{f}, T);
    return st.v_mps;
  };
  const double h = 1e-6;
  EXPECT_NEAR(sb.v_mps.v[1], (run(c + h) - run(c - h)) / (2 * h), 1e-7);
}

}  // namespace
}  // namespace forcebot::control
