// Gap filling in marker trajectories (see gaps.hpp). Offline.
#include "design/mocap/gaps.hpp"

#include <algorithm>
#include <cmath>

#include "design/mocap/resample.hpp"

namespace forcebot::mocap {

namespace {

// Frames each side of a gap that carry the spline: enough for the curvature of a swinging foot
// (at 100 Hz, 0.1 s each side), few enough that the spline stays local.
constexpr std::size_t kSupport = 10;

bool Missing(const TrcMarker& m, std::size_t k) {
  return std::isnan(m.x_m[k]) || std::isnan(m.y_m[k]) || std::isnan(m.z_m[k]);
}

// Fills frames [a, b) of m if the support allows; returns false if it does not.
bool FillOne(const std::vector<double>& t, TrcMarker& m, std::size_t a, std::size_t b) {
  std::vector<double> ts;
  std::vector<std::size_t> idx;
  const std::size_t lo = a > kSupport ? a - kSupport : 0;
  const std::size_t hi = std::min(t.size(), b + kSupport);
  std::size_t before = 0, after = 0;
  for (std::size_t k = lo; k < hi; ++k) {
    if (k >= a && k < b) continue;
    if (Missing(m, k)) continue;
    ts.push_back(t[k]);
    idx.push_back(k);
    (k < a ? before : after) += 1;
  }
  if (before < 2 || after < 2) return false;
  std::vector<double> gap_t(t.begin() + static_cast<long>(a), t.begin() + static_cast<long>(b));
  for (std::vector<double>* c : {&m.x_m, &m.y_m, &m.z_m}) {
    std::vector<double> ys;
    for (std::size_t k : idx) ys.push_back((*c)[k]);
    const SplineSamples s = CubicSplineResample(ts, ys, gap_t);
    for (std::size_t k = a; k < b; ++k) (*c)[k] = s.value[k - a];
  }
  return true;
}

}  // namespace

GapReport FillGaps(TrcData& trc, const std::vector<std::string>& used, double max_gap_s) {
  GapReport r;
  const std::size_t n = trc.frames();
  const double dt = (trc.t_s.back() - trc.t_s.front()) / static_cast<double>(n - 1);
  std::vector<std::uint8_t> bad(n, 0);
  for (const std::string& name : used) {
    TrcMarker& m = trc.markers[static_cast<std::size_t>(trc.FindMarker(name))];
    for (std::size_t k = 0; k < n;) {
      if (!Missing(m, k)) {
        ++k;
        continue;
      }
      std::size_t e = k;
      while (e < n && Missing(m, e)) ++e;
      const MarkerGap g{name, trc.t_s[k], static_cast<double>(e - k) * dt, e - k};
      const bool short_gap = g.length_s <= max_gap_s + 1e-9;
      if (short_gap && FillOne(trc.t_s, m, k, e)) {
        r.filled.push_back(g);
      } else {
        r.long_gaps.push_back(g);
        for (std::size_t j = k; j < e; ++j) bad[j] = 1;
      }
      k = e;
    }
  }
  // Longest run of good frames.
  std::size_t best_a = 1, best_b = 0;
  for (std::size_t k = 0; k < n;) {
    if (bad[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e < n && !bad[e]) ++e;
    if (best_b < best_a || e - k > best_b + 1 - best_a) {
      best_a = k;
      best_b = e - 1;
    }
    k = e;
  }
  r.first = best_a;
  r.last = best_b;
  return r;
}

}  // namespace forcebot::mocap
