// Trial -> virtual user's motion: validation, placement on the rig, time scaling, stance loads (see
// user_motion.hpp for the equations). Built once before the loop; SampleFoot runs per plant substep.
#include "design/sim/user_motion.hpp"

#include "control/common/stats.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "control/common/input_error.hpp"
#include "design/mocap/trial.hpp"

namespace forcebot::sim {

namespace {

const char* FootName(int f) { return f == 0 ? "0 (right)" : "1 (left)"; }

FootMotion FromTrack(const mocap::FootTrack& t) {
  FootMotion m;
  m.t_s = t.t_s;
  m.x_m = t.x_m;
  m.z_m = t.z_m;
  m.vx_mps = t.vx_mps;
  m.vz_mps = t.vz_mps;
  m.ax_mps2 = t.ax_mps2;
  m.az_mps2 = t.az_mps2;
  m.grf_x_N = t.grf_x_N;
  m.grf_z_N = t.grf_z_N;
  m.grf_valid = t.grf_valid;
  m.stance = t.stance;
  return m;
}

[[noreturn]] void Fail(const std::string& what) { throw InputError("user motion: " + what); }

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Median of the values (copy; n log n is fine before the loop).
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}


}  // namespace

Smoothstep5 Smootherstep(double u) noexcept {
  if (u <= 0) return {0, 0, 0};
  if (u >= 1) return {1, 0, 0};
  return {u * u * u * (10 + u * (-15 + 6 * u)), 30 * u * u * (1 - u) * (1 - u), 60 * u * (1 - u) * (1 - 2 * u)};
}

UserMotion UserMotionFromTrial(const mocap::Trial& trial) {
  UserMotion m;
  m.foot[0] = FromTrack(trial.right);
  m.foot[1] = FromTrack(trial.left);
  m.subject_mass_kg = trial.subject_mass_kg;
  m.walking_speed_mps = trial.walking_speed_mps;
  m.source = trial.markers_file;
  return m;
}

void ValidateUserMotion(const UserMotion& m) {
  if (!(std::isfinite(m.subject_mass_kg) && m.subject_mass_kg > 0))
    Fail("subject_mass_kg = " + Num(m.subject_mass_kg) + ": must be > 0");
  if (!(std::isfinite(m.walking_speed_mps) && m.walking_speed_mps >= 0))
    Fail("walking_speed_mps = " + Num(m.walking_speed_mps) + ": must be >= 0");
  const std::size_t n = m.foot[0].size();
  for (int f = 0; f < 2; ++f) {
    const FootMotion& fm = m.foot[f];
    const std::string foot = std::string("foot ") + FootName(f) + " ";
    if (fm.size() < 2) Fail(foot + "t_s has " + std::to_string(fm.size()) + " samples: need >= 2");
    if (fm.size() != n) Fail(foot + "t_s has " + std::to_string(fm.size()) + " samples, foot 0 has " + std::to_string(n));
    const struct {
      const char* name;
      const std::vector<double>* v;
    } channels[] = {{"x_m", &fm.x_m},         {"z_m", &fm.z_m},         {"vx_mps", &fm.vx_mps},
                    {"vz_mps", &fm.vz_mps},   {"ax_mps2", &fm.ax_mps2}, {"az_mps2", &fm.az_mps2},
                    {"grf_x_N", &fm.grf_x_N}, {"grf_z_N", &fm.grf_z_N}};
    for (const auto& c : channels) {
      if (c.v->size() != n)
        Fail(foot + c.name + " has " + std::to_string(c.v->size()) + " samples, t_s has " + std::to_string(n));
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite((*c.v)[i])) Fail(foot + c.name + "[" + std::to_string(i) + "] = " + Num((*c.v)[i]) + ": must be finite");
    }
    if (fm.grf_valid.size() != n)
      Fail(foot + "grf_valid has " + std::to_string(fm.grf_valid.size()) + " samples, t_s has " + std::to_string(n));
    if (fm.stance.size() != n)
      Fail(foot + "stance has " + std::to_string(fm.stance.size()) + " samples, t_s has " + std::to_string(n));
    const double dt = fm.t_s[1] - fm.t_s[0];
    if (!(std::isfinite(dt) && dt > 0)) Fail(foot + "t_s[1] - t_s[0] = " + Num(dt) + ": time must increase");
    for (std::size_t i = 0; i < n; ++i) {
      const double expect = fm.t_s[0] + static_cast<double>(i) * dt;
      if (!(std::abs(fm.t_s[i] - expect) <= 1e-6 * std::max(1.0, std::abs(expect)) + 1e-3 * dt))
        Fail(foot + "t_s[" + std::to_string(i) + "] = " + Num(fm.t_s[i]) + ": not on the uniform time base (expected " +
             Num(expect) + ")");
      if (f == 1 && std::abs(fm.t_s[i] - m.foot[0].t_s[i]) > 1e-3 * dt)
        Fail(foot + "t_s[" + std::to_string(i) + "] = " + Num(fm.t_s[i]) + ": differs from foot 0's " + Num(m.foot[0].t_s[i]));
    }
  }
}

PlacedMotion PlaceUserMotion(const UserMotion& m, const PlacementParams& p) {
  ValidateUserMotion(m);
  if (!(std::isfinite(p.time_scale) && p.time_scale > 0)) Fail("time_scale = " + Num(p.time_scale) + ": must be > 0");
  if (!(std::isfinite(p.user_mass_kg) && p.user_mass_kg > 0)) Fail("user mass_kg = " + Num(p.user_mass_kg) + ": must be > 0");
  if (!(std::isfinite(p.stance_blend_trial_s) && p.stance_blend_trial_s >= 0))
    Fail("stance_blend_trial_s = " + Num(p.stance_blend_trial_s) + ": must be >= 0");
  if (!(std::isfinite(p.weight_share_ramp_trial_s) && p.weight_share_ramp_trial_s >= 0))
    Fail("weight_share_ramp_trial_s = " + Num(p.weight_share_ramp_trial_s) + ": must be >= 0");
  if (!(std::isfinite(p.swing_blend_fraction) && p.swing_blend_fraction > 0 && p.swing_blend_fraction <= 1))
    Fail("swing_blend_fraction = " + Num(p.swing_blend_fraction) + ": must be in (0, 1]");
  if (!std::isfinite(p.x_center_m) || !std::isfinite(p.ground_z_m) || !std::isfinite(p.trial_start_s))
    Fail("placement: x_center_m, ground_z_m and trial_start_s must be finite");

  const std::vector<double>& t = m.foot[0].t_s;
  const double dt_trial = t[1] - t[0];
  const std::size_t n_all = t.size();
  const double start_pos = std::round((p.trial_start_s - t[0]) / dt_trial);
  const std::size_t i0 =
      start_pos <= 0 ? 0 : std::min(static_cast<std::size_t>(start_pos), n_all - 2);
  const std::size_t n = n_all - i0;
  const double K = p.time_scale;

  PlacedMotion out;
  out.dt_s = K * dt_trial;
  out.n = n;
  out.duration_s = static_cast<double>(n - 1) * out.dt_s;
  out.time_scale = K;
  out.mass_scale = p.user_mass_kg / m.subject_mass_kg;
  out.trial_start_s = t[i0];
  out.walking_speed_mps = m.walking_speed_mps / K;
  out.weight_N = p.user_mass_kg * p.gravity_mps2;
  out.stand_settle_s = p.stand_settle_s;

  // Phase intervals [a, b) of constant stance flag per foot, in trial indices from i0.
  struct Interval {
    std::size_t a, b;
    bool stance, cut_start, cut_end;
  };
  std::vector<Interval> phases[2];
  std::vector<double> swing_lengths;  // complete swings, samples
  for (int f = 0; f < 2; ++f) {
    const FootMotion& fm = m.foot[f];
    std::size_t a = i0;
    while (a < n_all) {
      std::size_t b = a;
      while (b < n_all && (fm.stance[b] != 0) == (fm.stance[a] != 0)) ++b;
      phases[f].push_back({a, b, fm.stance[a] != 0, a == i0, b == n_all});
      if (!fm.stance[a] && a > i0 && b < n_all) swing_lengths.push_back(static_cast<double>(b - a));
      a = b;
    }
  }
  const double typical_swing = swing_lengths.empty() ? 0.0 : Median(swing_lengths);

  // Per swing (trial indices, trial units): progress sigma and its rate (a swing cut by the trial's start or
  // end is timed as a typical complete swing of the trial, so its blends keep their pace), and the x plan.
  const double v_belt = m.walking_speed_mps, beta = p.swing_blend_fraction;
  std::vector<double> sigma[2], rate_trial[2], xm[2], vm[2], am[2], G[2], gn[2], gdn[2], wg[2], xm_tot[2], land[2],
      vpk[2];
  for (int f = 0; f < 2; ++f) {
    const FootMotion& fm = m.foot[f];
    for (auto* v : {&sigma[f], &rate_trial[f], &xm[f], &vm[f], &am[f], &G[f], &gn[f], &gdn[f], &wg[f], &xm_tot[f],
                    &land[f], &vpk[f]})
      v->assign(n_all, 0.0);
    for (const Interval& iv : phases[f]) {
      if (iv.stance) continue;
      const double len = static_cast<double>(iv.b - iv.a);
      const double len_est = (iv.cut_start || iv.cut_end) ? std::max(len, typical_swing) : len;
      const double offset = iv.cut_start ? len_est - len : 0.0;
      const double rate = 1.0 / (len_est * dt_trial), du = rate / beta;
      // v_m = vx + (1 - S) c, c = -v - vx(toe-off): the belt's velocity at toe-off, the trial's after the blend.
      const double c = iv.cut_start ? 0.0 : -v_belt - fm.vx_mps[iv.a];  // (first swing sample: toe-off +- 1 sample)
      std::vector<double> g(iv.b - iv.a), dg(iv.b - iv.a), ds(iv.b - iv.a);
      double v_pk = -1e300;
      for (std::size_t i = iv.a; i < iv.b; ++i) {
        sigma[f][i] = (static_cast<double>(i - iv.a) + 0.5 + offset) / len_est;
        rate_trial[f][i] = rate;
        const Smoothstep5 b1 = iv.cut_start ? Smoothstep5{1, 0, 0} : Smootherstep(sigma[f][i] / beta);
        vm[f][i] = fm.vx_mps[i] + (1 - b1.s) * c;
        am[f][i] = fm.ax_mps2[i] - b1.ds * du * c;
        g[i - iv.a] = b1.s;  // S for now; g = S (v_pk - v_m) once v_pk is known
        ds[i - iv.a] = b1.ds * du;
        v_pk = std::max({v_pk, fm.vx_mps[i], vm[f][i]});
      }
      for (std::size_t i = iv.a; i < iv.b; ++i) {
        const double S = g[i - iv.a];
        g[i - iv.a] = S * (v_pk - vm[f][i]);
        dg[i - iv.a] = ds[i - iv.a] * (v_pk - vm[f][i]) - S * am[f][i];
        vpk[f][i] = v_pk;
      }
      // Running integrals (trapezoid from the first swing sample), to the heel strike at sample b.
      double X = 0, Gi = 0;
      for (std::size_t i = iv.a; i < iv.b; ++i) {
        if (i > iv.a) {
          X += 0.5 * (vm[f][i - 1] + vm[f][i]) * dt_trial;
          Gi += 0.5 * (g[i - 1 - iv.a] + g[i - iv.a]) * dt_trial;
        }
        xm[f][i] = X;
        G[f][i] = Gi;
      }
      const std::size_t last = iv.b - 1;
      const double X_total = iv.cut_end ? X : X + vm[f][last] * dt_trial;
      const double W = iv.cut_end ? Gi : Gi + g[last - iv.a] * dt_trial;
      const double landing = iv.cut_end ? fm.x_m[last] : fm.x_m[iv.b];
      for (std::size_t i = iv.a; i < iv.b; ++i) {
        G[f][i] = W > 0 ? G[f][i] / W : 0.0;
        gn[f][i] = W > 0 ? g[i - iv.a] / W : 0.0;
        gdn[f][i] = W > 0 ? dg[i - iv.a] / W : 0.0;
        wg[f][i] = W;
        xm_tot[f][i] = X_total;
        land[f][i] = landing;  // treadmill frame here; placed below
      }
    }
  }

  // The planned platform path in the treadmill frame (trial clock), per foot, as the virtual user makes it
  // (virtual_user.hpp): stance on the no-slip line from the heel strike (or the trial start); swing on the
  // x plan from the line's toe-off position, x_to + X_m + D G.
  std::vector<double> path_tm[2];
  for (int f = 0; f < 2; ++f) {
    const FootMotion& fm = m.foot[f];
    std::vector<double>& path = path_tm[f];
    path.assign(n_all - i0, 0.0);
    double line_end = fm.x_m[i0];  // the line's position at the last toe-off
    bool have_line = false;
    for (const Interval& iv : phases[f]) {
      if (iv.stance) {
        const double x_a = fm.x_m[iv.a], t_a = fm.t_s[iv.a];
        for (std::size_t i = iv.a; i < iv.b; ++i) path[i - i0] = x_a - v_belt * (fm.t_s[i] - t_a);
        line_end = x_a - v_belt * (fm.t_s[std::min(iv.b, n_all - 1)] - t_a);
        have_line = true;
      } else {
        const double x_to = have_line ? line_end : fm.x_m[iv.a];
        const double W = wg[f][iv.a];
        const double D = W > 1e-4 ? std::clamp(land[f][iv.a] - x_to - xm_tot[f][iv.a], -W, W) : 0.0;
        for (std::size_t i = iv.a; i < iv.b; ++i) path[i - i0] = x_to + xm[f][i] + D * G[f][i];
      }
    }
  }
  double x_min = path_tm[0][0], x_max = x_min;
  for (int f = 0; f < 2; ++f)
    for (double x : path_tm[f]) {
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
    }
  out.x_offset_m = p.x_center_m - 0.5 * (x_min + x_max);

  const double weight_N = p.user_mass_kg * p.gravity_mps2;
  const double s = out.mass_scale;
  const double blend_step = p.stance_blend_trial_s > 0 ? dt_trial / p.stance_blend_trial_s : 1.0;
  const double ramp_n = p.weight_share_ramp_trial_s / dt_trial;  // samples

  for (int f = 0; f < 2; ++f) {
    const FootMotion& fm = m.foot[f];
    const FootMotion& other = m.foot[1 - f];
    PlacedFoot& pf = out.foot[f];

    std::vector<double> stance_z;
    for (std::size_t i = i0; i < n_all; ++i)
      if (fm.stance[i]) stance_z.push_back(fm.z_m[i]);
    pf.stance_z_tm_m = stance_z.empty()
                           ? Quantile(std::vector<double>(fm.z_m.begin() + static_cast<std::ptrdiff_t>(i0), fm.z_m.end()), 0.05)
                           : Median(stance_z);
    pf.z_offset_m = p.ground_z_m - pf.stance_z_tm_m;

    for (auto* v : {&pf.x_m, &pf.z_m, &pf.vx_mps, &pf.vz_mps, &pf.ax_mps2, &pf.az_mps2, &pf.load_x_N, &pf.load_z_N,
                    &pf.z_impedance_weight, &pf.swing_progress, &pf.swing_rate_per_s, &pf.landing_excess_m,
                    &pf.x_path_m, &pf.swing_xm_m, &pf.swing_vm_mps, &pf.swing_am_mps2, &pf.swing_g, &pf.swing_gn_per_s,
                    &pf.swing_gdn_per_s2, &pf.swing_wg_m, &pf.swing_xm_total_m, &pf.landing_x_m, &pf.swing_vpk_mps})
      v->assign(n, 0.0);
    pf.stance.assign(n, 0);
    pf.weight_share.assign(n, 0);

    double w = fm.stance[i0] ? 1.0 : 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = i0 + j;
      pf.x_m[j] = fm.x_m[i] + out.x_offset_m;
      pf.z_m[j] = fm.z_m[i] + pf.z_offset_m;
      pf.vx_mps[j] = fm.vx_mps[i] / K;
      pf.vz_mps[j] = fm.vz_mps[i] / K;
      pf.ax_mps2[j] = fm.ax_mps2[i] / (K * K);
      pf.az_mps2[j] = fm.az_mps2[i] / (K * K);
      pf.x_path_m[j] = path_tm[f][j] + out.x_offset_m;
      pf.stance[j] = fm.stance[i] ? 1 : 0;
      pf.swing_progress[j] = sigma[f][i];
      pf.swing_rate_per_s[j] = rate_trial[f][i] / K;
      // x plan: distances unscaled, velocities / K, accelerations and gdn / K^2, gn / K.
      pf.swing_xm_m[j] = xm[f][i];
      pf.swing_vm_mps[j] = vm[f][i] / K;
      pf.swing_am_mps2[j] = am[f][i] / (K * K);
      pf.swing_g[j] = G[f][i];
      pf.swing_gn_per_s[j] = gn[f][i] / K;
      pf.swing_gdn_per_s2[j] = gdn[f][i] / (K * K);
      pf.swing_wg_m[j] = wg[f][i];
      pf.swing_xm_total_m[j] = xm_tot[f][i];
      pf.landing_x_m[j] = fm.stance[i] ? 0.0 : land[f][i] + out.x_offset_m;
      pf.swing_vpk_mps[j] = vpk[f][i] / K;
      if (j > 0 && pf.stance[j] != pf.stance[j - 1])
        (pf.stance[j] ? pf.heel_strike_s : pf.toe_off_s).push_back(static_cast<double>(j) * out.dt_s);
      const double target = pf.stance[j] ? 1.0 : 0.0;
      w = target > w ? std::min(target, w + blend_step) : std::max(target, w - blend_step);
      pf.z_impedance_weight[j] = 1.0 - w;
    }

    for (const Interval& iv : phases[f]) {
      const std::size_t a = iv.a - i0, b = iv.b - i0;  // output indices
      if (!iv.stance) {
        const double excess = iv.cut_end ? 0.0 : pf.z_m[b] - p.ground_z_m;
        for (std::size_t j = a; j < b; ++j) pf.landing_excess_m[j] = excess;
        continue;
      }
      for (std::size_t j = a; j < b; ++j) {
        const std::size_t i = i0 + j;
        if (fm.grf_valid[i]) {
          pf.load_x_N[j] = -s * fm.grf_x_N[i];
          pf.load_z_N[j] = -s * fm.grf_z_N[i];
        } else {
          double share_N = weight_N;
          if (other.stance[i]) share_N = other.grf_valid[i] ? std::max(0.0, weight_N - s * other.grf_z_N[i]) : 0.5 * weight_N;
          double r = 1.0;
          if (ramp_n > 0) {
            if (!iv.cut_start) r = std::min(r, static_cast<double>(j - a + 1) / ramp_n);
            if (!iv.cut_end) r = std::min(r, static_cast<double>(b - j) / ramp_n);
          }
          pf.load_x_N[j] = 0.0;
          pf.load_z_N[j] = -r * share_N;
          pf.weight_share[j] = 1;
        }
      }
    }
  }
  return out;
}

namespace {

// After the trial (tau >= 0 since its end): the user stands (user_motion.hpp, SampleFoot). u holds the last sample.
void StandAfterTheEnd(const PlacedMotion& m, int foot, double tau_s, UserSample& u) noexcept {
  const double T = m.stand_settle_s;
  const double r1 = T > 0 ? std::clamp(tau_s / T, 0.0, 1.0) : 1.0;
  const double r2 = T > 0 ? std::clamp((tau_s - T) / T, 0.0, 1.0) : 1.0;
  const bool other_stance = m.foot[1 - (foot & 1)].stance[m.n - 1] != 0;
  const double half_N = 0.5 * m.weight_N;
  u.standing_s = tau_s;
  u.settle_s = T;
  if (u.stance) {
    // Last sample's load -> the standing share (alone or with the other foot) -> half the weight.
    const double share_N = other_stance ? half_N : m.weight_N;
    u.load_x_N *= 1.0 - r1;
    u.load_z_N += (-share_N - u.load_z_N) * r1 + (share_N - half_N) * r2;
    return;
  }
  u.set_down = tau_s < T;
  u.stance = !u.set_down;
  u.load_x_N = 0.0;
  u.load_z_N = -half_N * r2;
  u.z_impedance_weight *= 1.0 - r2;
}

}  // namespace

UserSample SampleFoot(const PlacedMotion& m, int foot, double t_s) noexcept {
  UserSample u;
  const PlacedFoot& f = m.foot[foot];
  if (m.n == 0) return u;
  std::size_t i = 0;
  double frac = 0;
  bool held = false;
  if (!(t_s > 0)) {
    i = 0;
    held = t_s < 0;
  } else {
    const double pos = t_s / m.dt_s;
    if (pos >= static_cast<double>(m.n - 1)) {
      i = m.n - 1;
      held = true;
      u.ended = pos > static_cast<double>(m.n - 1);
    } else {
      i = static_cast<std::size_t>(pos);
      frac = pos - static_cast<double>(i);
    }
  }
  const std::size_t k = i + 1 < m.n ? i + 1 : i;
  const auto lerp = [&](const std::vector<double>& v) { return v[i] + frac * (v[k] - v[i]); };
  u.x_m = lerp(f.x_m);
  u.z_m = lerp(f.z_m);
  if (!held) {
    u.vx_mps = lerp(f.vx_mps);
    u.vz_mps = lerp(f.vz_mps);
    u.ax_mps2 = lerp(f.ax_mps2);
    u.az_mps2 = lerp(f.az_mps2);
  }
  u.load_x_N = lerp(f.load_x_N);
  u.load_z_N = lerp(f.load_z_N);
  u.z_impedance_weight = lerp(f.z_impedance_weight);
  u.swing_progress = f.stance[i] ? 0.0 : (f.stance[k] ? f.swing_progress[i] : lerp(f.swing_progress));
  u.swing_rate_per_s = f.swing_rate_per_s[i];
  u.landing_excess_m = f.landing_excess_m[i];
  if (!f.stance[i]) {
    // Within one swing interpolate; on its last sample hold (the next one is stance).
    const auto swing = [&](const std::vector<double>& v) { return f.stance[k] ? v[i] : lerp(v); };
    const double into_last = f.stance[k] ? frac * m.dt_s : 0.0;  // on the last sample: extrapolate X and G
    u.swing_xm_m = swing(f.swing_xm_m) + into_last * f.swing_vm_mps[i];
    u.swing_vm_mps = held ? 0.0 : swing(f.swing_vm_mps);
    u.swing_am_mps2 = held ? 0.0 : swing(f.swing_am_mps2);
    u.swing_g = swing(f.swing_g) + into_last * f.swing_gn_per_s[i];
    u.swing_gn_per_s = held ? 0.0 : swing(f.swing_gn_per_s);
    u.swing_gdn_per_s2 = held ? 0.0 : swing(f.swing_gdn_per_s2);
    u.swing_wg_m = f.swing_wg_m[i];
    u.swing_xm_total_m = f.swing_xm_total_m[i];
    u.landing_x_m = f.landing_x_m[i];
    u.swing_vpk_mps = f.swing_vpk_mps[i];
  }
  u.stance = f.stance[i] != 0;
  u.walk_end_s = m.duration_s;
  if (u.ended) StandAfterTheEnd(m, foot, t_s - m.duration_s, u);
  return u;
}

}  // namespace forcebot::sim
