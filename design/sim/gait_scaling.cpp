// The gait-scaled slow walker: walk-ratio stride and cadence, the trial reshaped in space and time, its ground
// reaction forces scaled as the body's accelerations (equations in gait_scaling.hpp).
#include "design/sim/gait_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "control/common/input_error.hpp"

namespace forcebot::sim {

namespace {

[[noreturn]] void Fail(const std::string& what) { throw InputError("gait-scaled walker: " + what); }

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Whole phases of one foot: durations (s) of the cycles (heel strike to heel strike), the swings and stances
// with both ends inside the trial.
struct FootPhases {
  std::vector<double> cycles_s, swings_s, stances_s;
};

FootPhases Phases(const FootMotion& f) {
  FootPhases p;
  std::vector<double> strikes, offs;
  for (std::size_t i = 1; i < f.size(); ++i) {
    if (f.stance[i] && !f.stance[i - 1]) strikes.push_back(f.t_s[i]);
    if (!f.stance[i] && f.stance[i - 1]) offs.push_back(f.t_s[i]);
  }
  for (std::size_t k = 1; k < strikes.size(); ++k) p.cycles_s.push_back(strikes[k] - strikes[k - 1]);
  for (double off : offs) {
    const auto next = std::upper_bound(strikes.begin(), strikes.end(), off);
    if (next != strikes.end()) p.swings_s.push_back(*next - off);
  }
  for (double hs : strikes) {
    const auto next = std::upper_bound(offs.begin(), offs.end(), hs);
    if (next != offs.end()) p.stances_s.push_back(*next - hs);
  }
  return p;
}

// The vertical GRF of foot f at sample i with its dynamic part scaled (header): where both feet's vertical forces
// are known, the foot's share of the body weight plus k of its difference from it; elsewhere unchanged.
double ScaledGrfZ(const UserMotion& m, int f, std::size_t i, double weight_N, double k) {
  const FootMotion& self = m.foot[f];
  const FootMotion& other = m.foot[1 - f];
  const bool known = self.grf_valid[i] && (other.grf_valid[i] || !other.stance[i]);
  if (!known) return self.grf_z_N[i];
  const double total = self.grf_z_N[i] + (other.grf_valid[i] ? other.grf_z_N[i] : 0.0);
  if (!(total > 0.05 * weight_N)) return k * self.grf_z_N[i];  // unloaded (swing, both feet off): no share
  const double share = weight_N * self.grf_z_N[i] / total;
  return share + k * (self.grf_z_N[i] - share);
}

}  // namespace

double WalkRatio(double stride_m, double cycle_s) { return (0.5 * stride_m) / (120.0 / cycle_s); }

GaitAtSpeed GaitFromWalkRatio(double w, double v) {
  GaitAtSpeed g;
  g.speed_mps = v;
  g.step_m = std::sqrt(60.0 * w * v);
  g.stride_m = 2.0 * g.step_m;
  g.cadence_steps_per_min = std::sqrt(60.0 * v / w);
  g.cycle_s = 120.0 / g.cadence_steps_per_min;
  return g;
}

GaitScaling PlanGaitScaling(const UserMotion& m, double target_mps, double gravity_mps2) {
  ValidateUserMotion(m);
  const double v = m.walking_speed_mps;
  if (!(v > 0)) Fail("the trial's walking speed is 0: there is no stride to scale");
  char buf[200];
  if (!(std::isfinite(target_mps) && target_mps >= kGaitScaleMinSpeedMps && target_mps <= kGaitScaleMaxSpeedFraction * v)) {
    std::snprintf(buf, sizeof buf, "speed %.3g m/s: must be within %.2g .. %.3g m/s (%.2g x the trial's %.3g m/s)",
                  target_mps, kGaitScaleMinSpeedMps, kGaitScaleMaxSpeedFraction * v, kGaitScaleMaxSpeedFraction, v);
    Fail(buf);
  }
  std::vector<double> cycles, swings, stances;
  for (int f = 0; f < 2; ++f) {
    const FootPhases p = Phases(m.foot[f]);
    cycles.insert(cycles.end(), p.cycles_s.begin(), p.cycles_s.end());
    swings.insert(swings.end(), p.swings_s.begin(), p.swings_s.end());
    stances.insert(stances.end(), p.stances_s.begin(), p.stances_s.end());
  }
  // A short trial without a whole cycle of either foot: a whole stance and a whole swing make one.
  if (cycles.empty() && (stances.empty() || swings.empty()))
    Fail(m.source + ": no foot has two heel strikes or a whole stance and swing, so the trial has no gait cycle to scale");
  GaitScaling g;
  const double T = cycles.empty() ? MedianOf(stances) + MedianOf(swings) : MedianOf(cycles);
  g.source = {v, 0.5 * v * T, v * T, 120.0 / T, T};
  g.walk_ratio_m_per_step_per_min = WalkRatio(g.source.stride_m, T);
  g.target = GaitFromWalkRatio(g.walk_ratio_m_per_step_per_min, target_mps);
  g.time_rate = T / g.target.cycle_s;
  g.length_scale = g.target.stride_m / g.source.stride_m;
  g.force_x_scale = g.time_rate * g.time_rate * g.length_scale;
  g.force_z_dynamic_scale = (target_mps / v) * (target_mps / v);
  g.body_weight_N = m.subject_mass_kg * gravity_mps2;
  g.swing_source_s = swings.empty() ? 0.0 : MedianOf(swings);
  g.swing_target_s = g.swing_source_s / g.time_rate;
  g.stance_fraction = stances.empty() ? 0.0 : MedianOf(stances) / T;
  return g;
}

namespace {

// Where output sample j of a reshaping with time rate a reads the input (n_in samples): between input samples i
// and i + 1 at fraction fr; near is the nearer of the two (for flags).
struct InputAt {
  std::size_t i = 0, near = 0;
  double fr = 0;
};
InputAt InputSample(double a, std::size_t n_in, std::size_t j) {
  const double span = static_cast<double>(n_in - 1);
  const double pos = std::min(span, a * static_cast<double>(j));  // input samples
  InputAt at;
  at.i = std::min(static_cast<std::size_t>(pos), n_in - 2);
  at.fr = pos - static_cast<double>(at.i);
  at.near = at.fr < 0.5 ? at.i : at.i + 1;
  return at;
}

void CheckPlan(const GaitScaling& g) {
  if (!(std::isfinite(g.time_rate) && g.time_rate > 0 && std::isfinite(g.length_scale) && g.length_scale > 0))
    Fail("the plan's time rate and length scale must be > 0");
}

}  // namespace

std::size_t ScaledSampleCount(std::size_t n_in, const GaitScaling& g) {
  CheckPlan(g);
  if (n_in < 2) Fail("a point track needs >= 2 samples to scale, has " + std::to_string(n_in));
  return static_cast<std::size_t>(std::floor(static_cast<double>(n_in - 1) / g.time_rate + 1e-9)) + 1;
}

double ScalingCentre(const UserMotion& m) {
  double x_c = 0;
  for (int f = 0; f < 2; ++f)
    for (double x : m.foot[f].x_m) x_c += x;
  return x_c / (2.0 * static_cast<double>(m.foot[0].size()));
}

PointKinematics ReshapePoint(const PointKinematics& in, const GaitScaling& g, double x_c) {
  const std::size_t n_in = in.x_m.size();
  for (const auto* v : {&in.z_m, &in.vx_mps, &in.vz_mps, &in.ax_mps2, &in.az_mps2})
    if (v->size() != n_in) Fail("a point track's channels differ in length (" + std::to_string(v->size()) + " vs " +
                                std::to_string(n_in) + " samples)");
  const std::size_t n = ScaledSampleCount(n_in, g);
  const double a = g.time_rate, b = g.length_scale;
  PointKinematics o;
  for (auto* v : {&o.x_m, &o.z_m, &o.vx_mps, &o.vz_mps, &o.ax_mps2, &o.az_mps2}) v->resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const InputAt at = InputSample(a, n_in, j);
    const auto lerp = [&](const std::vector<double>& v) { return v[at.i] + at.fr * (v[at.i + 1] - v[at.i]); };
    o.x_m[j] = x_c + b * (lerp(in.x_m) - x_c);
    o.vx_mps[j] = a * b * lerp(in.vx_mps);
    o.ax_mps2[j] = a * a * b * lerp(in.ax_mps2);
    o.z_m[j] = lerp(in.z_m);
    o.vz_mps[j] = a * lerp(in.vz_mps);
    o.az_mps2[j] = a * a * lerp(in.az_mps2);
  }
  return o;
}

UserMotion ScaleGait(const UserMotion& m, const GaitScaling& g) {
  ValidateUserMotion(m);
  CheckPlan(g);
  const std::vector<double>& t = m.foot[0].t_s;
  const std::size_t n_in = t.size();
  const double dt = t[1] - t[0], t0 = t[0];
  const std::size_t n = ScaledSampleCount(n_in, g);
  const double x_c = ScalingCentre(m);

  UserMotion out;
  out.subject_mass_kg = m.subject_mass_kg;
  out.walking_speed_mps = g.target.speed_mps;
  out.source = m.source + " (" + GaitScalingSummary(g) + ")";
  for (int f = 0; f < 2; ++f) {
    const FootMotion& in = m.foot[f];
    std::vector<double> grf_z(n_in);
    for (std::size_t i = 0; i < n_in; ++i) grf_z[i] = ScaledGrfZ(m, f, i, g.body_weight_N, g.force_z_dynamic_scale);
    FootMotion& o = out.foot[f];
    MoveKinematicsInto(ReshapePoint(KinematicsOf(in), g, x_c), o);
    for (auto* v : {&o.t_s, &o.grf_x_N, &o.grf_z_N}) v->resize(n);
    o.grf_valid.resize(n);
    o.stance.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const InputAt at = InputSample(g.time_rate, n_in, j);
      const auto lerp = [&](const std::vector<double>& v) { return v[at.i] + at.fr * (v[at.i + 1] - v[at.i]); };
      o.t_s[j] = t0 + static_cast<double>(j) * dt;
      o.grf_x_N[j] = g.force_x_scale * lerp(in.grf_x_N);
      o.grf_z_N[j] = lerp(grf_z);
      o.grf_valid[j] = in.grf_valid[at.near];
      o.stance[j] = in.stance[at.near];
    }
  }
  return out;
}

std::string GaitScalingSummary(const GaitScaling& g) {
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "gait-scaled to %.3f m/s: stride %.2f m, cycle %.2f s, swing %.2f s (trial %.3f m/s: stride %.2f m, "
                "cycle %.2f s, swing %.2f s)",
                g.target.speed_mps, g.target.stride_m, g.target.cycle_s, g.swing_target_s, g.source.speed_mps,
                g.source.stride_m, g.source.cycle_s, g.swing_source_s);
  return buf;
}

}  // namespace forcebot::sim
