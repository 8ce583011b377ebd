// Test reference for the admittance law (admittance.hpp): the continuous step response of m dv/dt + c v = f from
// rest and its derivatives with respect to the gains, written from the equation (not from the code under test).
// Used by control/core/admittance_test.cpp and design/fit/admittance_jet_test.cpp.
#pragma once

#include <cmath>

namespace forcebot::control::test {

// v(t) = f / c (1 - e^(-t c / m))
inline double Analytic(double m, double c, double f, double t) { return f / c * (1.0 - std::exp(-t * c / m)); }

// d/dc of f/c (1 - e^(-tc/m)) = -f/c^2 (1 - e^(-tc/m)) + f/c (t/m) e^(-tc/m)
inline double AnalyticDc(double m, double c, double f, double t) {
  const double e = std::exp(-t * c / m);
  return -f / (c * c) * (1.0 - e) + f / c * (t / m) * e;
}

// d/dm = f/c e^(-tc/m) (-t c / m^2)
inline double AnalyticDm(double m, double c, double f, double t) {
  return -f / c * std::exp(-t * c / m) * t * c / (m * m);
}

}  // namespace forcebot::control::test
