// Admittance law of one axis, run at the control rate (1 kHz default).
// Input: the force measured on the platform, force_N (rig axis, N). Output: the desired platform velocity
// v_mps (m/s). Continuous law (paper eq. 1-4): m_v dv/dt + c_v v = f, i.e. Y_v(s) = 1 / (m_v s + c_v).
// Templated on the scalar type T so the fitting code (Ceres Jets) differentiates exactly what the rig runs;
// the parameters that a fit may vary (mass, damping) are T, the limits and switches are double.
// Speed is not clamped here: the safety supervisor alone limits each axis's speed (supervisor.hpp).
// No allocation, no exceptions, no clock: the step is handed dt_s.
#pragma once

#include <cmath>
#include <cstdint>

namespace forcebot::control {

// How the continuous admittance is turned into a difference equation.
enum class Discretisation : std::uint8_t {
  kZoh = 0,            // exact for a force held constant over the period (default; stable for any T)
  kBackwardEuler = 1,  // implicit; stable for any T, slightly over-damped
  kForwardEuler = 2,   // the paper's eq. 6; stable only for c T / m < 2 and rings above 1 (comparison only)
};

inline const char* DiscretisationName(Discretisation d) noexcept {
  switch (d) {
    case Discretisation::kZoh: return "zoh";
    case Discretisation::kBackwardEuler: return "backward_euler";
    case Discretisation::kForwardEuler: return "forward_euler";
  }
  return "unknown";
}

template <typename T>
struct AdmittanceParamsT {
  T mass_kg = T(8.0);            // m_v > 0 (the paper's hand-tuned 8 kg)
  T damping_Ns_per_m = T(4.0);   // c_v >= 0 (the paper's 4 N s/m); 0 is a pure virtual mass
  // Phase-scheduled gains, used while time_since_phase_change_s < transition_window_s.
  // Off when the window is <= 0 or transition_mass_kg <= 0. Switching keeps the state v (bumpless).
  T transition_mass_kg = T(0.0);
  T transition_damping_Ns_per_m = T(0.0);
  double transition_window_s = 0.0;
  Discretisation discretisation = Discretisation::kZoh;
  double max_accel_mps2 = 0.0;   // |v(k) - v(k-1)| <= max_accel T; <= 0: none
};

template <typename T>
struct AdmittanceStateT {
  T v_mps = T(0.0);  // v(k-1): the last (limited) output. Kept across gain changes: this is what makes them bumpless.
};

template <typename T>
struct AdmittanceInputT {
  T force_N = T(0.0);                        // f(k), on the platform, along the axis
  double time_since_phase_change_s = 1.0e9;  // selects the scheduled gains
};

template <typename T>
struct AdmittanceOutputT {
  T v_mps = T(0.0);
  bool accel_limited = false;
  bool transition_gains = false;  // the scheduled (transition) gains were used this step
};

using AdmittanceParams = AdmittanceParamsT<double>;
using AdmittanceState = AdmittanceStateT<double>;
using AdmittanceInput = AdmittanceInputT<double>;
using AdmittanceOutput = AdmittanceOutputT<double>;

// True when the scheduled (transition) gains apply for this input.
template <typename T>
bool UsesTransitionGains(const AdmittanceParamsT<T>& p, double time_since_phase_change_s) noexcept {
  return p.transition_window_s > 0.0 && p.transition_mass_kg > 0.0 &&
         time_since_phase_change_s < p.transition_window_s;
}

// One step of the admittance. With m = m_v, c = c_v, T = dt_s, f = f(k):
//   ZOH (exact):      a = c T / m
//                     v(k) = e^(-a) v(k-1) + (1 - e^(-a)) f / c
//                     where (1 - e^(-a)) / c = -expm1(-a) / c -> T / m as c -> 0 (then v(k) = v(k-1) + T f / m)
//   backward Euler:   m (v(k) - v(k-1)) / T + c v(k) = f   =>   v(k) = (m v(k-1) + T f) / (m + c T)
//   forward Euler:    v(k) = v(k-1) + T (f - c v(k-1)) / m            (paper eq. 6)
// then the acceleration limit, and the state keeps the limited value (no wind-up):
//   v(k) = clamp(v(k), v(k-1) - A T, v(k-1) + A T)
template <typename T>
AdmittanceOutputT<T> Step(const AdmittanceParamsT<T>& p, AdmittanceStateT<T>& s, const AdmittanceInputT<T>& in,
                          double dt_s) noexcept {
  using std::exp;
  using std::expm1;
  AdmittanceOutputT<T> out;
  out.transition_gains = UsesTransitionGains(p, in.time_since_phase_change_s);
  const T m = out.transition_gains ? p.transition_mass_kg : p.mass_kg;
  const T c = out.transition_gains ? p.transition_damping_Ns_per_m : p.damping_Ns_per_m;
  const T v_prev = s.v_mps;
  const T f = in.force_N;
  T v = v_prev;
  switch (p.discretisation) {
    case Discretisation::kZoh: {
      const T a = c * dt_s / m;
      // For a below 1e-12 the series (T/m)(1 - a/2) is exact to double precision and has no 0/0 at c = 0.
      const T gain = (a > 1.0e-12) ? T(-expm1(-a) / c) : T((dt_s / m) * (1.0 - a * 0.5));
      v = exp(-a) * v_prev + gain * f;
      break;
    }
    case Discretisation::kBackwardEuler:
      v = (m * v_prev + dt_s * f) / (m + c * dt_s);
      break;
    case Discretisation::kForwardEuler:
      v = v_prev + dt_s * (f - c * v_prev) / m;
      break;
  }
  if (p.max_accel_mps2 > 0.0) {
    const double dv_max = p.max_accel_mps2 * dt_s;
    if (v - v_prev > dv_max) {
      v = v_prev + dv_max;
      out.accel_limited = true;
    } else if (v - v_prev < -dv_max) {
      v = v_prev - dv_max;
      out.accel_limited = true;
    }
  }
  s.v_mps = v;
  out.v_mps = v;
  return out;
}

}  // namespace forcebot::control
