// Synthetic rig logs for the fitting tests and the benchmark (not part of the library): walking-like velocity
// commands through a known velocity loop, one row per control cycle, in runtime::RigLogRow form.
// Inputs: SyntheticLogOptions (the true plant of each axis, noise, quantisation, gait timing, an optional
// standing stretch and fault window). Output: the rows (write them with runtime::WriteRigLogCsv).
//
// Commands per foot (the right foot starts in stance, the left half a gait cycle later):
//   stance: v_x* = -v_w (the belt slide), v_z* = 0
//   swing (s = progress 0..s_land): v_x* = -v_w + A g (1 - cos 2 pi s),  A = (travel + v_w T_sw) / T_sw
//                                   v_z* = g (h pi / T_sw) sin 2 pi s   (g: a random per-step scale, 1 +- 10 %)
//   the swing ends at s_land = 0.92, so heel strike steps the command back to the stance values;
//   plus a small random walk in swing (what force noise through an admittance adds), then a slew limit
//   |u(k) - u(k-1)| <= A_slew T (the controller's command slew limit).
// True plant, independent of the fit's recursion: substeps h = T / 100, the command of row k held from
// t_k + T_d on (evaluated at each substep's midpoint), exact first-order lag per substep
//   v <- K u_in + (v - K u_in) e^(-h / tau)
// Measurement: y(k) = q round((v(t_k) + sigma n) / q).
// Standing stretch [stand_from_s, stand_to_s): both feet in stance, commands 0, f_z,r + f_z,l = -m g + sway
// (low-passed noise), split between the feet with a slow shift. Fault window: fault = 3 and the drives are off
// (the platform decelerates at 5 m/s^2 whatever the command), so a fit that used those rows would be biased.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "control/runtime/rig_log.hpp"

namespace forcebot::fit::testing {

struct TruePlant {
  double gain = 1.0, tau_s = 0.005, delay_s = 0.003;
};

struct SyntheticLogOptions {
  double duration_s = 10.0;
  double dt_s = 0.001;
  TruePlant plant[4];                        // r_x, r_z, l_x, l_z
  bool excite[4] = {true, true, true, true}; // false: this axis's command stays 0
  double noise_mps = 0.003;
  double quantisation_mps = 0.001;
  double walk_speed_mps = 0.4;
  double stance_s = 0.85, swing_s = 0.55;
  double swing_travel_m = 0.35, clearance_m = 0.12;
  double slew_mps2 = 20.0;
  double swing_random_walk_mps = 2e-4;       // per cycle
  double stand_from_s = -1, stand_to_s = -1; // standing stretch (none by default)
  double user_mass_kg = 80.0;
  double sway_N = 5.0;                       // std of the standing force fluctuation
  double fault_from_s = -1, fault_to_s = -1; // fault window (none by default)
  std::uint64_t seed = 1;
};

// The random streams of a log, drawn in a fixed order (commands, then measurements, then forces).
struct SyntheticRandom {
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  std::uniform_real_distribution<double> uni{-1.0, 1.0};
  explicit SyntheticRandom(std::uint64_t seed) : rng(seed) {}
  double Normal() { return normal(rng); }
  double Uniform() { return uni(rng); }
};

// The commands u[axis][row] (axes r_x, r_z, l_x, l_z) and each foot's phase[foot][row] (1 stance, 0 swing).
inline void MakeSyntheticCommands(const SyntheticLogOptions& o, std::size_t N, SyntheticRandom& rnd,
                                  std::vector<double> (&u)[4], std::vector<int> (&phase)[2]) {
  const double T = o.dt_s;
  const double Tc = o.stance_s + o.swing_s;
  const double A = (o.swing_travel_m + o.walk_speed_mps * o.swing_s) / o.swing_s;
  const double s_land = 0.92;
  for (auto& c : u) c.assign(N, 0.0);
  for (auto& p : phase) p.assign(N, 1);
  double step_scale[2] = {1.0, 1.0};
  int step_index[2] = {-1, -1};
  double walk[4] = {0, 0, 0, 0};
  for (std::size_t k = 0; k < N; ++k) {
    const double t = static_cast<double>(k) * T;
    const bool standing = t >= o.stand_from_s && t < o.stand_to_s;
    for (int foot = 0; foot < 2; ++foot) {
      const double tc = std::fmod(t + (foot == 0 ? 0.0 : 0.5 * Tc), Tc);
      const int idx = static_cast<int>(std::floor((t + (foot == 0 ? 0.0 : 0.5 * Tc)) / Tc));
      double tx = -o.walk_speed_mps, tz = 0.0;
      int ph = 1;
      const double s = (tc - o.stance_s) / o.swing_s;
      if (!standing && tc >= o.stance_s && s < s_land) {
        if (idx != step_index[foot]) {
          step_index[foot] = idx;
          step_scale[foot] = 1.0 + 0.1 * rnd.Uniform();
          walk[2 * foot] = walk[2 * foot + 1] = 0;
        }
        ph = 0;
        walk[2 * foot] += o.swing_random_walk_mps * rnd.Normal();
        walk[2 * foot + 1] += o.swing_random_walk_mps * rnd.Normal();
        tx = -o.walk_speed_mps + A * step_scale[foot] * (1.0 - std::cos(2 * M_PI * s)) + walk[2 * foot];
        tz = step_scale[foot] * (o.clearance_m * M_PI / o.swing_s) * std::sin(2 * M_PI * s) + walk[2 * foot + 1];
      }
      if (standing) tx = 0.0;
      phase[foot][k] = ph;
      const double target[2] = {tx, tz};
      for (int ax = 0; ax < 2; ++ax) {
        const int i = 2 * foot + ax;
        const double prev = k > 0 ? u[i][k - 1] : (ax == 0 ? -o.walk_speed_mps : 0.0);
        const double want = o.excite[i] ? target[ax] : 0.0;
        u[i][k] = prev + std::clamp(want - prev, -o.slew_mps2 * T, o.slew_mps2 * T);
        if (!o.excite[i]) u[i][k] = 0.0;
      }
    }
  }
}

// The true plant of one axis driven by u, and its measurement per row (noise, quantisation, the fault window).
inline std::vector<double> MeasureSyntheticAxis(const SyntheticLogOptions& o, const TruePlant& p,
                                                const std::vector<double>& u, SyntheticRandom& rnd) {
  const double T = o.dt_s;
  const int M = 100;
  const double h = T / M;
  const std::size_t N = u.size();
  std::vector<double> y(N, 0.0);
  double v = p.gain * u[0];
  for (std::size_t k = 0; k < N; ++k) {
    const double t = static_cast<double>(k) * T;
    double meas = v + o.noise_mps * rnd.Normal();
    if (o.quantisation_mps > 0) meas = o.quantisation_mps * std::round(meas / o.quantisation_mps);
    y[k] = meas;
    const bool fault = t >= o.fault_from_s && t < o.fault_to_s;
    for (int j = 0; j < M; ++j) {
      const double tm = t + (j + 0.5) * h;
      if (fault) {
        const double dv = 5.0 * h;
        v = std::fabs(v) <= dv ? 0.0 : v - std::copysign(dv, v);
        continue;
      }
      const long src = static_cast<long>(std::floor((tm - p.delay_s) / T));
      const double uin = u[static_cast<std::size_t>(std::clamp(src, 0L, static_cast<long>(k)))];
      v = p.gain * uin + (v - p.gain * uin) * std::exp(-h / p.tau_s);
    }
  }
  return y;
}

inline std::vector<runtime::RigLogRow> MakeSyntheticLog(const SyntheticLogOptions& o) {
  const double T = o.dt_s;
  const std::size_t N = static_cast<std::size_t>(std::llround(o.duration_s / T));
  const double g = 9.80665;
  SyntheticRandom rnd(o.seed);
  std::vector<double> u[4];
  std::vector<int> phase[2];
  MakeSyntheticCommands(o, N, rnd, u, phase);
  std::vector<double> y[4];
  for (int i = 0; i < 4; ++i) y[i] = N > 0 ? MeasureSyntheticAxis(o, o.plant[i], u[i], rnd) : std::vector<double>{};
  // Rows: positions integrated, forces from the phase (stance: a share of the weight).
  std::vector<runtime::RigLogRow> rows(N);
  double x[4] = {0, 0.1, 0, 0.1};
  double sway = 0;
  const double sway_a = std::exp(-T / 0.2);
  for (std::size_t k = 0; k < N; ++k) {
    const double t = static_cast<double>(k) * T;
    runtime::RigLogRow& r = rows[k];
    r.t_s = t;
    sway = sway_a * sway + std::sqrt(1 - sway_a * sway_a) * o.sway_N * rnd.Normal();
    const bool standing = t >= o.stand_from_s && t < o.stand_to_s;
    const double W = o.user_mass_kg * g;
    runtime::RigLogFoot* f[2] = {&r.r, &r.l};
    const double share_r = standing ? 0.5 + 0.1 * std::sin(2 * M_PI * 0.2 * t) : 0.5;
    for (int foot = 0; foot < 2; ++foot) {
      runtime::RigLogFoot& ft = *f[foot];
      ft.phase = phase[foot][k];
      ft.vx_cmd_mps = u[2 * foot][k];
      ft.vz_cmd_mps = u[2 * foot + 1][k];
      ft.vx_mps = y[2 * foot][k];
      ft.vz_mps = y[2 * foot + 1][k];
      ft.x_m = x[2 * foot];
      ft.z_m = x[2 * foot + 1];
      const bool both = phase[0][k] == 1 && phase[1][k] == 1;
      const double share = standing ? (foot == 0 ? share_r : 1 - share_r) : (both ? 0.5 : 1.0);
      ft.fz_N = ft.phase == 1 ? -share * W + share * sway : -5.0 + 2.0 * rnd.Normal();
      ft.fx_N = ft.phase == 1 ? 0.05 * ft.fz_N * std::sin(2 * M_PI * t) : 10.0 * std::sin(2 * M_PI * 2 * t);
      x[2 * foot] += ft.vx_mps * T;
      x[2 * foot + 1] += ft.vz_mps * T;
    }
    r.walk_speed_mps = standing ? 0.0 : o.walk_speed_mps;
    r.fault = (t >= o.fault_from_s && t < o.fault_to_s) ? 3 : 0;
  }
  return rows;
}

}  // namespace forcebot::fit::testing
